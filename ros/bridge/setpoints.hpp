#pragma once
// MAVROS's setpoint topics as the flight controller's setpoints: what PX4 makes of
// /mavros/setpoint_position/local (PoseStamped), /mavros/setpoint_velocity/cmd_vel
// (TwistStamped) and /mavros/setpoint_raw/local (PositionTarget, its type mask and frame).
// All in MAVROS's ENU `map` frame. Pure (no node): tests/ros/setpoints_test.cpp.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <mavros_msgs/PositionTarget.h>

#include <optional>
#include <string>

#include "autonomy/state_estimate.hpp"

namespace adit::ros_bridge {

// A setpoint, or nothing and why (a non-finite field, a type mask PX4 refuses, an unknown
// frame): PX4 drops such a message and keeps the last setpoint.
struct SetpointOrWhy {
  std::optional<autonomy::Setpoint> setpoint;
  // A velocity setpoint with a yaw to hold (not a rate): Px4Modes turns it into the rate
  // PX4's yaw loop would command, each exchange.
  std::optional<double> velocity_yaw_rad;
  std::string why;
};

// Position and yaw (from the orientation; identity or zero quaternion: yaw 0).
SetpointOrWhy fromPose(const geometry_msgs::PoseStamped& m);
// Linear velocity in `map`, angular.z as the yaw rate (MAVROS's cmd_vel in its default frame).
SetpointOrWhy fromTwist(const geometry_msgs::TwistStamped& m);
// PX4's rules for SET_POSITION_TARGET_LOCAL_NED: a position (with velocity and acceleration
// as feed-forward where not ignored), or a velocity alone; yaw or yaw rate where not ignored
// (neither: keep the current yaw). FRAME_LOCAL_NED is `map`; the BODY frames turn vectors by
// the vehicle's yaw (`x` is its estimate now); the OFFSET frames add its position.
// Acceleration alone and FORCE are refused, as this airframe's PX4 does.
SetpointOrWhy fromPositionTarget(const mavros_msgs::PositionTarget& m, const autonomy::StateEstimate& x);

}  // namespace adit::ros_bridge
