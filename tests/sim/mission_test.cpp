#include "sim/mission.hpp"

#include <gtest/gtest.h>

using namespace adit;

namespace {
MissionStepDef step(StepKind k) {
  MissionStepDef s;
  s.kind = k;
  return s;
}
}  // namespace

TEST(Mission, TakeoffArmsSpoolsUpThenClimbsWithALimitedJerk) {
  MissionStepDef t = step(StepKind::Takeoff);
  t.height_m = 1.0;
  MissionExecutor m({t}, Eigen::Vector3d::Zero(), 0.0);
  autonomy::StateEstimate x;
  autonomy::Setpoint sp = m.update(0.0, x);
  EXPECT_TRUE(sp.armed);
  EXPECT_EQ(sp.p_WB.z(), 0.0);
  sp = m.update(0.4, x);  // still spooling up
  EXPECT_EQ(sp.p_WB.z(), 0.0);
  sp = m.update(0.7, x);  // 0.2 s into the climb, the acceleration rising at 2 m/s^3
  EXPECT_NEAR(sp.p_WB.z(), 2.0 * 0.2 * 0.2 * 0.2 / 6.0, 1e-12);
  EXPECT_NEAR(sp.v_ff_WB.z(), 0.5 * 2.0 * 0.2 * 0.2, 1e-12);
  EXPECT_NEAR(sp.a_ff_WB.z(), 2.0 * 0.2, 1e-12);
  sp = m.update(100.0, x);
  EXPECT_NEAR(sp.p_WB.z(), 1.0, 1e-12);
  EXPECT_EQ(sp.v_ff_WB.z(), 0.0);
  EXPECT_FALSE(m.done());  // the vehicle has not climbed
}

TEST(Mission, TakeoffInGustsEndsFiveSecondsAfterTheClimbOnceNearTheHeight) {
  MissionStepDef t = step(StepKind::Takeoff);
  t.height_m = 1.0;
  MissionExecutor m({t}, Eigen::Vector3d::Zero(), 0.0);
  autonomy::StateEstimate x;
  x.p_WB = Eigen::Vector3d(0, 0, 0.9);  // airborne, 10 cm low and never still
  x.v_WB = Eigen::Vector3d(0.3, 0, 0);
  m.update(0.0, x);
  m.update(10.0, x);  // the climb's setpoint has arrived
  m.update(14.9, x);
  EXPECT_FALSE(m.done());
  m.update(15.0, x);
  EXPECT_TRUE(m.done());
  MissionExecutor grounded({t}, Eigen::Vector3d::Zero(), 0.0);
  autonomy::StateEstimate g;  // still on the ground
  grounded.update(0.0, g);
  grounded.update(10.0, g);
  grounded.update(60.0, g);
  EXPECT_FALSE(grounded.done());
}

TEST(Mission, GoToMovesTheSetpointAlongTheLineAndFinishesOnArrival) {
  MissionStepDef g = step(StepKind::GoTo);
  g.target_W = Eigen::Vector3d(4, 0, 0);
  g.speed_mps = 0.5;
  MissionExecutor m({g}, Eigen::Vector3d::Zero(), 0.0);
  autonomy::StateEstimate x;
  m.update(0.0, x);
  EXPECT_GT(m.update(0.3, x).a_ff_WB.x(), 0.0);  // speeding up: the profile's acceleration fed forward
  const autonomy::Setpoint mid = m.update(5.0, x);
  EXPECT_GT(mid.p_WB.x(), 0.0);
  EXPECT_LT(mid.p_WB.x(), 4.0);
  EXPECT_NEAR(mid.v_ff_WB.x(), 0.5, 1e-12);
  EXPECT_NEAR(mid.a_ff_WB.x(), 0.0, 1e-12);  // cruising
  x.p_WB = Eigen::Vector3d(4, 0, 0);
  x.v_WB = Eigen::Vector3d(0.3, 0, 0);  // at the target but still moving: not done
  m.update(30.0, x);
  EXPECT_FALSE(m.done());
  x.v_WB.setZero();
  m.update(30.01, x);
  EXPECT_TRUE(m.done());
  EXPECT_EQ(m.statesEntered(), std::vector<std::string>{"GoTo"});
}

TEST(Mission, HoldKeepsThePointForItsDuration) {
  MissionStepDef h = step(StepKind::Hold);
  h.duration_s = 2.0;
  MissionExecutor m({h}, Eigen::Vector3d(1, 2, 0), 0.0);
  autonomy::StateEstimate x;
  m.update(0.0, x);
  ASSERT_TRUE(m.driftReference(x.p_WB).has_value());
  EXPECT_EQ(*m.driftReference(x.p_WB), Eigen::Vector3d(1, 2, 0));
  m.update(1.9, x);
  EXPECT_FALSE(m.done());
  m.update(2.0, x);
  EXPECT_TRUE(m.done());
}

TEST(Mission, HoldMeasuresDriftOnlyAfterItsSettleTime) {
  MissionStepDef h = step(StepKind::Hold);
  h.duration_s = 2.0;
  h.settle_s = 1.0;
  MissionExecutor m({h}, Eigen::Vector3d(1, 2, 0), 0.0);
  autonomy::StateEstimate x;
  m.update(0.0, x);
  EXPECT_FALSE(m.driftReference(x.p_WB).has_value());
  m.update(1.0, x);
  EXPECT_TRUE(m.driftReference(x.p_WB).has_value());
  m.update(2.9, x);
  EXPECT_FALSE(m.done());
  m.update(3.0, x);
  EXPECT_TRUE(m.done());
}

TEST(Mission, AMeasuredGoToGivesTheClosestPointOfItsLine) {
  MissionStepDef g = step(StepKind::GoTo);
  g.target_W = Eigen::Vector3d(5, 0, 0);
  g.measure_drift = true;
  MissionExecutor m({g}, Eigen::Vector3d(0, 0, 0), 0.0);
  autonomy::StateEstimate x;
  m.update(0.0, x);
  const auto r = m.driftReference(Eigen::Vector3d(2, 0.3, 0.1));
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR((*r - Eigen::Vector3d(2, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((*m.driftReference(Eigen::Vector3d(7, 1, 0)) - Eigen::Vector3d(5, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(Mission, LandDisarmsOnceTheVehicleStopsDescending) {
  MissionExecutor m({step(StepKind::Land)}, Eigen::Vector3d::Zero(), 0.0);
  autonomy::StateEstimate x;  // sits still at z = 0
  autonomy::Setpoint sp;
  for (double t = 0; t < 5.0 && !m.done(); t += 0.01) sp = m.update(t, x);
  EXPECT_TRUE(m.done());
  EXPECT_TRUE(m.landed());
  EXPECT_FALSE(sp.armed);
  EXPECT_EQ(m.statesEntered().back(), "Landed");
}
