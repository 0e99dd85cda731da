// Relocalising against the start map: the fit across and in height, and the portal's edges
// along, on a synthetic corridor whose open end is the portal (x = 0).
#include "autonomy/map_align.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "synthetic_map.hpp"

using namespace adit::autonomy;
using adit::test::Corridor;
using adit::test::makeCorridor;

namespace {

struct View {
  std::vector<Eigen::Vector3d> pts;
  std::vector<bool> border;
};

// What a depth camera at `eye` looking along yaw sees of the map (rays to the first occupied
// voxel, 6 m at most), 15 x 9 rays over hfov x 50 degrees, moved by -drift (the estimate's
// frame when the estimate is off by drift). The outermost columns are flagged as the border.
void look(const octomap::OcTree& map, const Eigen::Vector3d& eye, double yaw, double hfov, const Eigen::Vector3d& drift,
          View& v) {
  for (int i = 0; i < 15; ++i)
    for (int j = 0; j < 9; ++j) {
      const double a = yaw + hfov * (i / 14.0 - 0.5), e = 0.87 * (j / 8.0 - 0.5);
      const octomap::point3d o(eye.x(), eye.y(), eye.z());
      const octomap::point3d dir(std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e));
      octomap::point3d hit;
      if (!map.castRay(o, dir, hit, true, 6.0)) continue;
      v.pts.push_back(Eigen::Vector3d(hit.x(), hit.y(), hit.z()) - drift);
      v.border.push_back(i == 0 || i == 14);
    }
}

constexpr double kPi = 3.14159265358979323846;

}  // namespace

// Drifted 0.35 m to the right and 0.2 m up, and 0.3 m along: the fit puts the points back
// across and in height to a few centimetres and leaves along alone when told to.
TEST(MapAlign, TheFitFindsTheDriftAcrossAndInHeight) {
  Corridor c;
  c.x0_m = 0.0;
  const auto map = makeCorridor(c);
  const Eigen::Vector3d eye(1.0, 0.0, 1.0), drift(0.3, -0.35, 0.2);
  View v;
  for (const double yaw : {2 * kPi / 3, 0.0, -2 * kPi / 3}) look(*map, eye, yaw, 1.2, drift, v);
  ASSERT_GT(v.pts.size(), 200u);
  MapAlignDef def;
  def.hold_W = Eigen::Vector3d::UnitX();
  const MapAlignment a = alignToMap(*map, v.pts, def);
  EXPECT_DOUBLE_EQ(a.t_W.x(), 0.0);
  EXPECT_NEAR(a.t_W.y(), -0.35, 0.03);  // the points sat 0.35 m right of the walls: back left
  EXPECT_NEAR(a.t_W.z(), 0.2, 0.03);
  EXPECT_LT(a.rms_after_m, 0.5 * a.rms_before_m);  // not 0: the portal is 0.3 m off, held

  EXPECT_GT(a.inliers, 0.9 * a.points);
  // Undrifted, the fit moves nothing (the prior holds where the surfaces do not pull).
  View still;
  for (const double yaw : {2 * kPi / 3, 0.0, -2 * kPi / 3}) look(*map, eye, yaw, 1.2, Eigen::Vector3d::Zero(), still);
  EXPECT_LT(alignToMap(*map, still.pts, def).t_W.norm(), 0.03);
  // Nothing to match against: no correction.
  octomap::OcTree empty(0.1);
  EXPECT_EQ(alignToMap(empty, v.pts, def).t_W, Eigen::Vector3d::Zero());
  EXPECT_EQ(alignToMap(*map, {}, def).t_W, Eigen::Vector3d::Zero());
}

// Along the tunnel only the portal pins the position: the side walls begin there, in the
// map and in the views turned 30 degrees past square to them. A view that ends before the
// wall does gives no start (its border is not the portal).
TEST(MapAlign, TheSideWallsBeginAtThePortal) {
  Corridor c;
  c.x0_m = 0.0;
  const auto map = makeCorridor(c);
  const Eigen::Vector3d home(1.0, 0.0, 1.0), along = Eigen::Vector3d::UnitX();
  const WallStarts then = wallStarts(occupiedNear(*map, home, 5.0), {}, home, 0.0, along);
  EXPECT_NEAR(then.left_m, -0.95, 1e-9);  // the first wall voxel's centre, x = 0.05
  EXPECT_NEAR(then.right_m, -0.95, 1e-9);
  for (const double d : {-0.4, 0.0, 0.25}) {
    View v;
    for (const double yaw : {2 * kPi / 3, -2 * kPi / 3}) look(*map, home, yaw, 1.2, Eigen::Vector3d(d, 0, 0), v);
    const WallStarts now = wallStarts(v.pts, v.border, home, 0.0, along);
    EXPECT_NEAR(then.left_m - now.left_m, d, 0.1) << d;
    EXPECT_NEAR(then.right_m - now.right_m, d, 0.1) << d;
  }
  // Square to the walls with a narrow view from 2 m in: the view ends before the wall does.
  View narrow;
  for (const double yaw : {kPi / 2, -kPi / 2}) look(*map, Eigen::Vector3d(2.5, 0, 1), yaw, 0.8, {0, 0, 0}, narrow);
  const WallStarts none = wallStarts(narrow.pts, narrow.border, home, 0.0, along);
  EXPECT_TRUE(std::isnan(none.left_m));
  EXPECT_TRUE(std::isnan(none.right_m));
}
