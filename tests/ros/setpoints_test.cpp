// MAVROS's setpoint topics as PX4 takes them: a pose's position and yaw, cmd_vel's velocity
// and yaw rate, and PositionTarget's type mask and frames; what PX4 drops is dropped with a
// reason. And a velocity setpoint with a yaw turns at PX4's yaw loop's rate (Px4Modes).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "px4_modes.hpp"
#include "setpoints.hpp"

using namespace adit;
using autonomy::SetpointForm;
using Msg = mavros_msgs::PositionTarget;

namespace {

constexpr std::uint16_t kIgnoreV = Msg::IGNORE_VX | Msg::IGNORE_VY | Msg::IGNORE_VZ;
constexpr std::uint16_t kIgnoreA = Msg::IGNORE_AFX | Msg::IGNORE_AFY | Msg::IGNORE_AFZ;
constexpr std::uint16_t kIgnoreP = Msg::IGNORE_PX | Msg::IGNORE_PY | Msg::IGNORE_PZ;

autonomy::StateEstimate facing(double yaw, Eigen::Vector3d p = {1.0, 2.0, 3.0}) {
  autonomy::StateEstimate x;
  x.p_WB = p;
  x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return x;
}

Msg target(std::uint16_t mask, std::uint8_t frame = Msg::FRAME_LOCAL_NED) {
  Msg m;
  m.type_mask = mask;
  m.coordinate_frame = frame;
  m.position.x = 4.0, m.position.y = 0.5, m.position.z = 1.5;
  m.velocity.x = 1.0, m.velocity.y = 0.0, m.velocity.z = 0.2;
  m.yaw = 0.3f;
  m.yaw_rate = 0.1f;
  return m;
}

}  // namespace

TEST(Setpoints, APoseIsAPositionAndItsYaw) {
  geometry_msgs::PoseStamped m;
  m.pose.position.x = 1.0, m.pose.position.y = -2.0, m.pose.position.z = 1.5;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  m.pose.orientation.w = q.w(), m.pose.orientation.z = q.z();
  const auto s = ros_bridge::fromPose(m);
  ASSERT_TRUE(s.setpoint);
  EXPECT_EQ(s.setpoint->form, SetpointForm::Position);
  EXPECT_EQ(s.setpoint->p_WB, Eigen::Vector3d(1.0, -2.0, 1.5));
  EXPECT_NEAR(s.setpoint->yaw_rad, 0.7, 1e-12);
  m.pose.orientation = {};  // all zero, as a node that never set it sends: yaw 0
  EXPECT_EQ(ros_bridge::fromPose(m).setpoint->yaw_rad, 0.0);
  m.pose.position.z = std::numeric_limits<double>::quiet_NaN();
  const auto bad = ros_bridge::fromPose(m);
  EXPECT_FALSE(bad.setpoint);
  EXPECT_NE(bad.why.find("finite"), std::string::npos) << bad.why;
}

TEST(Setpoints, CmdVelIsAVelocityAndAYawRate) {
  geometry_msgs::TwistStamped m;
  m.twist.linear.x = 0.5, m.twist.linear.z = -0.2, m.twist.angular.z = 0.3;
  const auto s = ros_bridge::fromTwist(m);
  ASSERT_TRUE(s.setpoint);
  EXPECT_EQ(s.setpoint->form, SetpointForm::Velocity);
  EXPECT_EQ(s.setpoint->v_ff_WB, Eigen::Vector3d(0.5, 0.0, -0.2));
  EXPECT_EQ(s.setpoint->yaw_rate_radps, 0.3);
}

TEST(Setpoints, PositionTargetPositionWithFeedForward) {
  const auto x = facing(0.0);
  auto s = ros_bridge::fromPositionTarget(target(kIgnoreV | kIgnoreA | Msg::IGNORE_YAW_RATE), x);
  ASSERT_TRUE(s.setpoint) << s.why;
  EXPECT_EQ(s.setpoint->form, SetpointForm::Position);
  EXPECT_EQ(s.setpoint->p_WB, Eigen::Vector3d(4.0, 0.5, 1.5));
  EXPECT_EQ(s.setpoint->v_ff_WB, Eigen::Vector3d::Zero());
  EXPECT_NEAR(s.setpoint->yaw_rad, 0.3, 1e-6);
  s = ros_bridge::fromPositionTarget(target(kIgnoreA | Msg::IGNORE_YAW | Msg::IGNORE_YAW_RATE), facing(1.0));
  ASSERT_TRUE(s.setpoint) << s.why;
  EXPECT_EQ(s.setpoint->v_ff_WB, Eigen::Vector3d(1.0, 0.0, 0.2));  // the velocity as feed-forward
  EXPECT_NEAR(s.setpoint->yaw_rad, 1.0, 1e-12);                    // yaw ignored: the current one kept
}

TEST(Setpoints, PositionTargetVelocityAloneAndItsYaw) {
  auto s = ros_bridge::fromPositionTarget(target(kIgnoreP | kIgnoreA | Msg::IGNORE_YAW), facing(0.0));
  ASSERT_TRUE(s.setpoint) << s.why;
  EXPECT_EQ(s.setpoint->form, SetpointForm::Velocity);
  EXPECT_EQ(s.setpoint->v_ff_WB, Eigen::Vector3d(1.0, 0.0, 0.2));
  EXPECT_NEAR(s.setpoint->yaw_rate_radps, 0.1, 1e-6);
  EXPECT_FALSE(s.velocity_yaw_rad);
  // With a yaw instead of a rate: held by Px4Modes, which steers to it at PX4's yaw loop's rate.
  s = ros_bridge::fromPositionTarget(target(kIgnoreP | kIgnoreA | Msg::IGNORE_YAW_RATE), facing(0.0));
  ASSERT_TRUE(s.velocity_yaw_rad);
  EXPECT_NEAR(*s.velocity_yaw_rad, 0.3, 1e-6);
  ros_bridge::Px4Modes modes;
  modes.setpoint(0, *s.setpoint, s.velocity_yaw_rad);
  ASSERT_TRUE(modes.setMode("OFFBOARD", 0));
  autonomy::CompanionInput in;
  in.x = facing(0.2);
  const auto out = modes.step(in);
  ASSERT_TRUE(out.has_setpoint);
  EXPECT_NEAR(out.setpoint.yaw_rate_radps, 2.8 * 0.1, 1e-6);  // MC_YAW_P x the error
  in.x = facing(-1.0);
  EXPECT_NEAR(modes.step(in).setpoint.yaw_rate_radps, 0.7854, 1e-9);  // capped at MC_YAWRATE_MAX
}

TEST(Setpoints, BodyFramesTurnByTheYawAndOffsetsAddThePosition) {
  const auto x = facing(M_PI / 2);  // facing +y
  auto s = ros_bridge::fromPositionTarget(target(kIgnoreP | kIgnoreA | Msg::IGNORE_YAW, Msg::FRAME_BODY_NED), x);
  ASSERT_TRUE(s.setpoint) << s.why;
  EXPECT_TRUE(s.setpoint->v_ff_WB.isApprox(Eigen::Vector3d(0.0, 1.0, 0.2), 1e-12)) << s.setpoint->v_ff_WB.transpose();
  s = ros_bridge::fromPositionTarget(target(kIgnoreV | kIgnoreA | Msg::IGNORE_YAW_RATE, Msg::FRAME_LOCAL_OFFSET_NED),
                                     x);
  EXPECT_TRUE(s.setpoint->p_WB.isApprox(Eigen::Vector3d(5.0, 2.5, 4.5))) << s.setpoint->p_WB.transpose();
  EXPECT_NEAR(s.setpoint->yaw_rad, 0.3, 1e-6);
  s = ros_bridge::fromPositionTarget(target(kIgnoreV | kIgnoreA | Msg::IGNORE_YAW_RATE, Msg::FRAME_BODY_OFFSET_NED), x);
  EXPECT_TRUE(s.setpoint->p_WB.isApprox(Eigen::Vector3d(0.5, 6.0, 4.5))) << s.setpoint->p_WB.transpose();
  EXPECT_NEAR(s.setpoint->yaw_rad, M_PI / 2 + 0.3, 1e-6);  // relative to the heading
}

TEST(Setpoints, WhatPx4DropsIsDroppedWithAReason) {
  const auto x = facing(0.0);
  const auto why = [&x](std::uint16_t mask, std::uint8_t frame = Msg::FRAME_LOCAL_NED) {
    const auto s = ros_bridge::fromPositionTarget(target(mask, frame), x);
    EXPECT_FALSE(s.setpoint);
    return s.why;
  };
  EXPECT_NE(why(kIgnoreP | kIgnoreV).find("acceleration alone"), std::string::npos);
  EXPECT_NE(why(Msg::FORCE).find("FORCE"), std::string::npos);
  EXPECT_NE(why(Msg::IGNORE_PZ | kIgnoreV | kIgnoreA).find("some axes"), std::string::npos);
  EXPECT_NE(why(kIgnoreV | kIgnoreA, 3).find("coordinate_frame 3"), std::string::npos);
  Msg m = target(kIgnoreV | kIgnoreA);
  m.yaw = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(ros_bridge::fromPositionTarget(m, x).setpoint);
}
