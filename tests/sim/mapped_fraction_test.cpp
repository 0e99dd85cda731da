// mapped_fraction's witness: a prop is looked for where the frames that saw it put it.
#include "sim/mapped_fraction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace adit;

namespace {

// A 2 x 1 m sheet 2 m ahead of a camera at the origin (height 0.5) that looks along +y.
PropDef sheet() {
  PropDef p;
  p.name = "plywood";
  p.p_W = Eigen::Vector3d(0, 2, 0);
  p.size_m = Eigen::Vector3d(2, 0.05, 1);
  return p;
}

Eigen::Isometry3d cameraLookingAlongY(const Eigen::Vector3d& p_W) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(1, 0, 0);   // x right
  R.col(1) = Eigen::Vector3d(0, 0, -1);  // y down
  R.col(2) = Eigen::Vector3d(0, 1, 0);   // z forward
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = p_W;
  return T;
}

// Every pixel at z-depth `z` (the sheet's plane, seen square on), or NaN.
autonomy::DepthImage frame(float z, int stride = 1) {
  autonomy::DepthImage d;
  d.width = 64, d.height = 48;
  d.fx = d.fy = 40.0, d.cx = 32.0, d.cy = 24.0;
  d.max_range_m = 9.0;
  d.pixel_stride = stride;
  d.depth_m.assign(static_cast<std::size_t>(d.width) * d.height, std::numeric_limits<float>::quiet_NaN());
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u)
      if (d.measured(u, v)) d.depth_m[static_cast<std::size_t>(v) * d.width + u] = z;
  return d;
}

// A map holding the sheet 0.3 m behind where it is (a map built 0.3 m off in y).
int shiftedMap(const Eigen::Vector3d& p) { return std::abs(p.y() - 2.3) < 0.05 ? 1 : 0; }

const Eigen::Isometry3d kTrue = cameraLookingAlongY({0, 0, 0.5});
const Eigen::Isometry3d kEst = cameraLookingAlongY({0, 0.3, 0.5});

TEST(PropWitness, FindsTheSheetWhereTheFramesThatSawItPutIt) {
  PropWitness w(sheet(), 0.1, 8.0);
  ASSERT_GT(w.samples(), 100u);
  EXPECT_EQ(w.fraction(shiftedMap), 0.0);  // at its true place, nothing
  w.observe(kTrue, kEst, frame(2.0f));
  EXPECT_EQ(w.fraction(shiftedMap), 1.0);
  EXPECT_NEAR(w.placed(0).front().y(), 2.3, 1e-9);
}

TEST(PropWitness, ATrueMapCountsWithoutAnyFrame) {
  const PropWitness w(sheet(), 0.1, 8.0);
  EXPECT_EQ(w.fraction([](const Eigen::Vector3d& p) { return std::abs(p.y() - 2.0) < 0.05 ? 1 : 0; }), 1.0);
}

TEST(PropWitness, OnlyFramesWithAReturnOnTheSheetWithinRangePlaceIt) {
  PropWitness w(sheet(), 0.1, 8.0);
  w.observe(kTrue, kEst, frame(std::numeric_limits<float>::quiet_NaN()));  // steel: no return
  w.observe(kTrue, kEst, frame(1.2f));                                     // something in front
  const Eigen::Isometry3d away = kTrue * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY());
  w.observe(away, away, frame(2.0f));  // looking the other way
  EXPECT_EQ(w.fraction(shiftedMap), 0.0);
  PropWitness near(sheet(), 0.1, 1.5);  // the mapper takes returns up to 1.5 m
  near.observe(kTrue, kEst, frame(2.0f));
  EXPECT_EQ(near.fraction(shiftedMap), 0.0);
}

TEST(PropWitness, ADivergedEstimatePlacesNothing) {
  PropWitness w(sheet(), 0.1, 8.0);
  Eigen::Isometry3d lost = kEst;
  lost.translation().x() = std::numeric_limits<double>::quiet_NaN();
  w.observe(kTrue, lost, frame(2.0f));
  EXPECT_TRUE(w.placed(0).empty());
}

TEST(PropWitness, ReadsTheNearestPixelOfTheFramesGrid) {
  PropWitness w(sheet(), 0.1, 8.0);
  w.observe(kTrue, kEst, frame(2.0f, 8));  // only every 8th pixel measured, the rest NaN
  EXPECT_EQ(w.fraction(shiftedMap), 1.0);
}

TEST(PropWitness, KeepsAPlaceOnceACell) {
  PropWitness w(sheet(), 0.1, 8.0);
  w.observe(kTrue, kEst, frame(2.0f));
  w.observe(kTrue, cameraLookingAlongY({0.02, 0.31, 0.5}), frame(2.0f));  // the same cell
  EXPECT_EQ(w.placed(0).size(), 1u);
  w.observe(kTrue, cameraLookingAlongY({0, 0.45, 0.5}), frame(2.0f));
  EXPECT_EQ(w.placed(0).size(), 2u);
}

TEST(PropWitness, AMissingMapFileIsNotAnEmptyMap) {
  const PropWitness w(sheet(), 0.1, 8.0);
  EXPECT_TRUE(std::isnan(w.fraction(std::string("/nonexistent/map.bt"))));
}

// End to end with the onboard mapper: a frame inserted at an estimate 0.3 m off maps the
// sheet 0.3 m off; the world frame misses it, the witness finds it.
TEST(PropWitness, FindsWhatTheMapperMappedOnADriftedEstimate) {
  autonomy::MapperDef def;
  def.every_nth_frame = 1;
  def.pixel_stride = 1;
  autonomy::Mapper mapper(def);
  autonomy::DepthImage d = frame(2.0f);
  d.T_BC = kTrue;  // the body at the origin, the camera on it
  autonomy::StateEstimate x;
  x.p_WB = Eigen::Vector3d(0, 0.3, 0);
  ASSERT_TRUE(mapper.insert(d, x, {}, 0.0));
  PropWitness w(sheet(), def.resolution_m, def.max_range_m);
  EXPECT_LT(w.fraction(mapper), 0.1);
  w.observe(kTrue, kEst, d);
  EXPECT_GT(w.fraction(mapper), 0.95);
}

}  // namespace
