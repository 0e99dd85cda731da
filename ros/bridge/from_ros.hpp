#pragma once
// The other way: what a ROS node receives from the real drivers (or adit-ros) as adit's
// samples, for adit's onboard stack as a ROS node (ros/onboard_node), and its setpoints as
// MAVROS takes them. The inverses of sensor_messages.hpp: tests/ros/from_ros_test.cpp holds
// each round trip.
#include <adit_msgs/PersonDetections.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <mavros_msgs/PositionTarget.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <optional>
#include <string>

#include "autonomy/companion.hpp"

namespace adit::ros_bridge {

std::uint64_t micros(const ros::Time& t);

// A depth image: 16UC1 millimetres (0: no return, as the RealSense driver) or 32FC1 metres
// (NaN or 0: none), with its camera_info's intrinsics (K) and the optical frame's pose in
// base_link. Nothing, and why, for another encoding or a size that does not match.
struct DepthOrWhy {
  std::optional<autonomy::DepthImage> image;
  std::string why;
};
DepthOrWhy fromDepth(const sensor_msgs::Image& m, const sensor_msgs::CameraInfo& info, const Eigen::Isometry3d& T_BC,
                     double min_range_m, double max_range_m);

// MAVROS's local position (pose and velocity_local, both in `map`) as the estimate.
autonomy::StateEstimate fromLocalPosition(const geometry_msgs::PoseStamped& pose,
                                          const geometry_msgs::TwistStamped& velocity);

// The detector's people, in the optical frame at T_BF in base_link.
autonomy::DetectionSample fromDetections(const adit_msgs::PersonDetections& m, const Eigen::Isometry3d& T_BF);

// A setpoint for /mavros/setpoint_raw/local: Position (with its velocity and acceleration
// feed-forward and its yaw) or Velocity (with its yaw rate). Nothing for the Attitude form,
// which MAVROS sends on another topic (setpoint_raw/attitude) this bridge does not take.
std::optional<mavros_msgs::PositionTarget> toPositionTarget(const autonomy::Setpoint& sp, std::uint64_t t_us);

}  // namespace adit::ros_bridge
