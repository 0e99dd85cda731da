#include "autonomy/mapper.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>

using namespace adit::autonomy;

namespace {

// A 64 x 48 depth image from a camera at the origin looking along world +x (optical frame:
// z forward, x right, y down), every pixel reading `z` (NaN: no return).
DepthImage frame(float z) {
  DepthImage d;
  d.width = 64;
  d.height = 48;
  d.fx = d.fy = 40.0;
  d.cx = 32.0;
  d.cy = 24.0;
  d.max_range_m = 9.0;
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitY();
  R.col(1) = -Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  d.T_B_C = Eigen::Isometry3d(R);
  d.depth_m.assign(64 * 48, z);
  return d;
}

MapperDef everyFrame() {
  MapperDef m;
  m.every_nth_frame = 1;
  m.pixel_stride = 2;
  return m;
}

}  // namespace

TEST(Mapper, WallAtKnownDepthIsOccupiedThereAndFreeBefore) {
  Mapper m(everyFrame());
  for (int i = 0; i < 3; ++i) m.insert(frame(3.0f), StateEstimate{});
  EXPECT_EQ(m.occupancy({3.02, 0.0, 0.0}), 1);
  EXPECT_EQ(m.occupancy({1.5, 0.0, 0.0}), 0);
  EXPECT_EQ(m.occupancy({5.0, 0.0, 0.0}), -1);  // behind the wall: never seen
}

TEST(Mapper, NoReturnCarvesFreeSpaceUpToItsRangeOnly) {
  MapperDef def = everyFrame();
  def.free_range_m = 4.0;
  Mapper m(def);
  for (int i = 0; i < 3; ++i) m.insert(frame(3.0f), StateEstimate{});
  ASSERT_EQ(m.occupancy({3.02, 0.0, 0.0}), 1);
  // The wall goes (a person walked away): frames with no return clear the ghost.
  for (int i = 0; i < 10; ++i) m.insert(frame(std::numeric_limits<float>::quiet_NaN()), StateEstimate{});
  EXPECT_EQ(m.occupancy({3.02, 0.0, 0.0}), 0);
  EXPECT_EQ(m.occupancy({6.0, 0.0, 0.0}), -1);  // beyond the carving range nothing is known
}

TEST(Mapper, UsesTheEstimatedPose) {
  Mapper m(everyFrame());
  StateEstimate x;
  x.p_WB = Eigen::Vector3d(10, 2, 1);
  x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));  // facing +y
  for (int i = 0; i < 3; ++i) m.insert(frame(2.0f), x);
  EXPECT_EQ(m.occupancy({10.0, 4.02, 1.0}), 1);
  EXPECT_EQ(m.occupancy({12.02, 2.0, 1.0}), -1);
}

TEST(Mapper, InsertsEveryNthFrame) {
  MapperDef def;
  def.every_nth_frame = 3;
  Mapper m(def);
  int inserted = 0;
  for (int i = 0; i < 9; ++i) {
    DepthImage d = frame(3.0f);
    d.seq = static_cast<std::uint64_t>(i);  // frames 0, 3 and 6
    EXPECT_EQ(m.takesFrame(d.seq), i % 3 == 0);
    inserted += m.insert(d, StateEstimate{});
  }
  EXPECT_EQ(inserted, 3);
  EXPECT_EQ(m.framesInserted(), 3);
}

TEST(Mapper, WritesABinaryTreeThatOctomapReadsBack) {
  Mapper m(everyFrame());
  m.insert(frame(3.0f), StateEstimate{});
  const std::string path =
      (std::filesystem::temp_directory_path() / ("adit_map_" + std::to_string(::getpid()) + ".bt")).string();
  m.write(path);
  octomap::OcTree back(0.1);
  ASSERT_TRUE(back.readBinary(path));
  EXPECT_EQ(back.getResolution(), m.tree().getResolution());
  EXPECT_EQ(back.getNumLeafNodes(), m.tree().getNumLeafNodes());
  EXPECT_GT(back.getNumLeafNodes(), 100u);
}
