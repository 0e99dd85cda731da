#include "autonomy/path_follower.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace adit::autonomy;

namespace {
// The vehicle is wherever the setpoint says (a perfect controller).
struct Kinematic {
  Kinematic() { x.p_WB = {0, 0, 1}; }
  StateEstimate x;
  double t = 0.0;
  Setpoint step(PathFollower& f, double dt = 0.01) {
    const Setpoint sp = f.update(t, x);
    x.p_WB = sp.p_WB;
    x.q_WB = Eigen::AngleAxisd(sp.yaw_rad, Eigen::Vector3d::UnitZ());
    t += dt;
    return sp;
  }
};
}  // namespace

TEST(PathFollower, FliesThePathAtCruiseSpeedAndFinishesAtItsEnd) {
  PathFollower f(0.3, 0.3);
  Kinematic k;
  f.followPath({{0, 0, 1}, {3, 0, 1}}, true, 0.0);
  double v_max = 0.0;
  Eigen::Vector3d last = k.x.p_WB;
  while (!f.done() && k.t < 60) {
    k.step(f);
    v_max = std::max(v_max, (k.x.p_WB - last).norm() / 0.01);
    last = k.x.p_WB;
  }
  EXPECT_TRUE(f.done());
  EXPECT_LT((k.x.p_WB - Eigen::Vector3d(3, 0, 1)).norm(), 1e-9);
  EXPECT_NEAR(v_max, 0.3, 0.01);
  EXPECT_NEAR(k.t, 3.0 / 0.3 + 0.6, 0.6);  // cruise plus the ramps
}

TEST(PathFollower, TurnsToFaceALegBeforeFlyingIt) {
  PathFollower f(0.3, 0.3);
  Kinematic k;
  f.setYaw(0.0);
  f.followPath({{0, 0, 1}, {0, 2, 1}}, true, 0.0);  // a leg to the left: yaw +90 deg first
  for (int i = 0; i < 200; ++i) k.step(f);          // 2 s: still turning, not moving
  EXPECT_LT(k.x.p_WB.y(), 1e-9);
  EXPECT_NEAR(f.yaw(), 0.6, 0.02);
  while (!f.done() && k.t < 60) k.step(f);
  EXPECT_NEAR(f.yaw(), M_PI / 2, 1e-9);
}

TEST(PathFollower, LooksAroundAtTheYawRateAndComesBackToItsHeading) {
  PathFollower f(0.3, 0.3);
  Kinematic k;
  f.turn({1, 2, 1}, 0.2, {-M_PI / 2, M_PI, -M_PI / 2});
  double yaw_min = 1e9, yaw_max = -1e9;
  while (!f.done() && k.t < 60) {
    k.step(f);
    yaw_min = std::min(yaw_min, f.yaw()), yaw_max = std::max(yaw_max, f.yaw());
  }
  EXPECT_NEAR(k.t, 2 * M_PI / 0.3, 0.05);  // 360 deg of turning at 0.3 rad/s
  EXPECT_NEAR(yaw_min, 0.2 - M_PI / 2, 1e-9);
  EXPECT_NEAR(yaw_max, 0.2 + M_PI / 2, 1e-9);
  EXPECT_NEAR(f.yaw(), 0.2, 1e-9);
  EXPECT_EQ(k.x.p_WB, Eigen::Vector3d(1, 2, 1));
}

TEST(PathFollower, PauseHoldsAndResumeFliesOnFromWhereTheVehicleIs) {
  PathFollower f(0.3, 0.3);
  Kinematic k;
  f.followPath({{0, 0, 1}, {4, 0, 1}}, false, 0.0);
  for (int i = 0; i < 500; ++i) k.step(f);
  f.pause(k.x.p_WB);
  const Eigen::Vector3d held = k.x.p_WB;
  for (int i = 0; i < 500; ++i) k.step(f);
  EXPECT_EQ(k.x.p_WB, held);
  EXPECT_FALSE(f.done());
  f.resume(k.x.p_WB);
  while (!f.done() && k.t < 60) k.step(f);
  EXPECT_LT((k.x.p_WB - Eigen::Vector3d(4, 0, 1)).norm(), 1e-9);
}
