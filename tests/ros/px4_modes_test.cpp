// PX4's offboard rules as adit-ros applies them: OFFBOARD refused until setpoints stream,
// the node's setpoints flown in OFFBOARD, a stream that stops for more than 0.5 s held
// where the vehicle is and then landed, and a node's task done once it flew and disarmed.
#include <gtest/gtest.h>

#include "px4_modes.hpp"

using namespace adit;
using ros_bridge::Px4Modes;

namespace {

autonomy::CompanionInput stepAt(double t_s, bool armed = true, bool landed = false) {
  autonomy::CompanionInput in;
  in.t_us = static_cast<std::uint64_t>(t_s * 1e6 + 0.5);
  in.x.p_WB = {1.0, 2.0, 1.5};
  in.status.armed = armed;
  in.status.landed = landed;
  return in;
}

autonomy::Setpoint at(double z) {
  autonomy::Setpoint sp;
  sp.p_WB = {0.0, 0.0, z};
  return sp;
}

std::uint64_t us(double t_s) { return static_cast<std::uint64_t>(t_s * 1e6 + 0.5); }

}  // namespace

TEST(Px4Modes, OffboardNeedsAStreamAndFliesItsSetpoints) {
  Px4Modes m;
  EXPECT_FALSE(m.setMode("OFFBOARD", us(1.0)));
  EXPECT_EQ(m.mode(), "AUTO.LOITER");
  m.setpoint(us(1.0), at(1.5));
  EXPECT_TRUE(m.setMode("OFFBOARD", us(1.2)));
  m.arm(true);
  const autonomy::CompanionOutput out = m.step(stepAt(1.2, false, true));
  EXPECT_EQ(out.command, autonomy::VehicleCommand::Arm);
  ASSERT_TRUE(out.has_setpoint);
  EXPECT_EQ(out.setpoint.p_WB.z(), 1.5);
  EXPECT_EQ(m.step(stepAt(1.21)).command, autonomy::VehicleCommand::None);  // a command is sent once
  EXPECT_FALSE(m.setMode("ACRO", us(1.3)));                                 // not a mode a companion may ask for here
  EXPECT_EQ(m.mode(), "OFFBOARD");
}

TEST(Px4Modes, AStreamThatStopsIsHeldThenLanded) {
  Px4Modes m;
  m.setpoint(us(0.0), at(1.5));
  ASSERT_TRUE(m.setMode("OFFBOARD", us(0.1)));
  EXPECT_TRUE(m.step(stepAt(0.5)).has_setpoint);
  autonomy::CompanionOutput out = m.step(stepAt(0.51));  // 0.51 s without a new setpoint
  EXPECT_EQ(m.mode(), "AUTO.LOITER");
  ASSERT_TRUE(out.has_setpoint);
  EXPECT_EQ(out.setpoint.p_WB, Eigen::Vector3d(1.0, 2.0, 1.5));  // held where it is
  out = m.step(stepAt(2.50));
  EXPECT_EQ(out.command, autonomy::VehicleCommand::None);
  out = m.step(stepAt(2.52));  // 2 s of holding: land
  EXPECT_EQ(out.command, autonomy::VehicleCommand::Land);
  EXPECT_EQ(m.mode(), "AUTO.LAND");
}

TEST(Px4Modes, TheNodesTaskIsDoneWhenItHasFlownAndDisarmed) {
  Px4Modes m;
  EXPECT_FALSE(m.step(stepAt(0.1, false, true)).finished);  // not flown yet
  EXPECT_FALSE(m.step(stepAt(1.0, true, false)).finished);
  m.land();
  EXPECT_EQ(m.step(stepAt(2.0, true, false)).command, autonomy::VehicleCommand::Land);
  EXPECT_FALSE(m.step(stepAt(5.0, true, true)).finished);  // down, still armed
  EXPECT_TRUE(m.step(stepAt(6.0, false, true)).finished);
}
