#include "engine/actors.hpp"

#include <gtest/gtest.h>

using namespace adit;

namespace {
PathDef line(PathMode mode) {
  PathDef p;
  p.points = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 0, 0)};
  p.speed_mps = 1.0;
  p.mode = mode;
  return p;
}
}  // namespace

TEST(Actors, WalksAtItsSpeedAfterTheStartDelay) {
  PathDef p = line(PathMode::Once);
  p.start_delay_s = 2.0;
  EXPECT_NEAR(poseOnPath(p, 1.0).p_W.x(), 0.0, 1e-12);
  EXPECT_NEAR(poseOnPath(p, 5.0).p_W.x(), 3.0, 1e-12);
  EXPECT_NEAR(poseOnPath(p, 5.0).v_W.x(), 1.0, 1e-12);
  EXPECT_NEAR(poseOnPath(p, 50.0).p_W.x(), 10.0, 1e-12);
  EXPECT_EQ(poseOnPath(p, 50.0).v_W.norm(), 0.0);
}

TEST(Actors, BackAndForthTurnsAround) {
  const PathDef p = line(PathMode::BackAndForth);
  EXPECT_NEAR(poseOnPath(p, 13.0).p_W.x(), 7.0, 1e-12);
  EXPECT_NEAR(poseOnPath(p, 13.0).v_W.x(), -1.0, 1e-12);
  EXPECT_NEAR(poseOnPath(p, 21.0).p_W.x(), 1.0, 1e-12);
}

TEST(Actors, LoopClosesThePolygon) {
  PathDef p;
  p.points = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 0, 0), Eigen::Vector3d(4, 3, 0)};
  p.speed_mps = 1.0;
  EXPECT_NEAR(pathLength(p), 12.0, 1e-12);
  const Eigen::Vector3d q = poseOnPath(p, 9.5).p_W;  // 2.5 m back along the closing edge
  EXPECT_NEAR(q.x(), 2.0, 1e-9);
  EXPECT_NEAR(q.y(), 1.5, 1e-9);
  EXPECT_NEAR(poseOnPath(p, 12.0 + 1.0).p_W.x(), 1.0, 1e-9);
}

TEST(Actors, TwoPointLoopWalksTheLineBothWays) {
  const PathDef p = line(PathMode::Loop);
  EXPECT_NEAR(poseOnPath(p, 12.0).p_W.x(), 8.0, 1e-12);
}
