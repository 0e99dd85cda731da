#pragma once
// Everything adit-ros publishes, under the real drivers' names: MAVROS (PX4's state, local
// position, IMU, battery), the RealSense L515 (depth and colour images, camera_info, the point
// cloud) and T265 (odometry), the person detector (adit_msgs), /tf and /tf_static (REP 105),
// /clock, and with the scenario's ground truth on, /adit/ground_truth/*. docs/ros.md has the
// table.
#include <ros/ros.h>

#include <cstdint>
#include <string>

#include "autonomy/companion.hpp"
#include "options.hpp"
#include "px4_modes.hpp"

namespace adit::ros_bridge {

class Publisher {
 public:
  Publisher(ros::NodeHandle& nh, const autonomy::CompanionConfig& config, const BridgeOptions& options);
  void step(const autonomy::CompanionInput& in, const Px4Modes& modes);  // one exchange's messages

 private:
  void mavros(const autonomy::CompanionInput& in, const Px4Modes& modes);
  void realsense(const autonomy::CompanionInput& in);
  void localPosition(const autonomy::CompanionInput& in);

  autonomy::CompanionConfig config_;
  BridgeOptions options_;
  ros::Publisher clock_, state_, extended_, pose_, velocity_, odom_, imu_, battery_;
  ros::Publisher depth_, depth_info_, points_, color_, color_info_, t265_, detections_;
  ros::Publisher tf_, tf_static_, truth_pose_, truth_odom_;
  std::string detections_frame_;
  Eigen::Isometry3d T_B_detections_ = Eigen::Isometry3d::Identity();
  std::uint64_t next_pos_us_ = 0, next_state_us_ = 0;
  std::string last_state_;
};

}  // namespace adit::ros_bridge
