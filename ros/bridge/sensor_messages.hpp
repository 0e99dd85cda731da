#pragma once
// adit's samples as the ROS messages the real drivers publish: the RealSense L515's depth
// (16UC1 millimetres, 0 for no return) and colour images with their camera_info and point
// cloud, the T265's odometry, the person detector's output (adit_msgs), and the REP 105
// transforms, with RealSense's frame names. Pure (no node): tests/ros/sensor_messages_test.cpp.
#include <adit_msgs/PersonDetections.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include <string>
#include <vector>

#include "autonomy/companion.hpp"

namespace adit::ros_bridge {

// The frames (REP 105 and the realsense2_camera driver's names).
namespace frames {
inline const std::string kMap = "map", kOdom = "odom", kBase = "base_link";
inline const std::string kCameraLink = "camera_link";
inline const std::string kDepth = "camera_depth_frame", kDepthOptical = "camera_depth_optical_frame";
inline const std::string kColor = "camera_color_frame", kColorOptical = "camera_color_optical_frame";
inline const std::string kT265Odom = "camera_odom_frame", kT265Pose = "camera_pose_frame";
}  // namespace frames

ros::Time stamp(std::uint64_t t_us);
void put(geometry_msgs::Point& p, const Eigen::Vector3d& v);
void put(geometry_msgs::Vector3& p, const Eigen::Vector3d& v);
void put(geometry_msgs::Quaternion& q, const Eigen::Quaterniond& e);
void put(geometry_msgs::Transform& t, const Eigen::Isometry3d& T);

Eigen::Isometry3d isometry(const Eigen::Vector3d& p, const Eigen::Quaterniond& q);
geometry_msgs::PoseStamped poseStamped(std::uint64_t t_us, const Eigen::Vector3d& p_W,
                                       const Eigen::Quaterniond& q_W);  // in `map`
geometry_msgs::TransformStamped stampedTransform(const std::string& parent, const std::string& child,
                                                 const Eigen::Isometry3d& T_parent_child, std::uint64_t t_us);

// The camera's static transforms under base_link, as the driver's URDF lays them out:
// base_link -> camera_link (x forward, at the depth camera) -> camera_depth_frame ->
// camera_depth_optical_frame, and camera_link -> camera_color_frame ->
// camera_color_optical_frame when the RGB camera is on. T_BC are the optical frames.
std::vector<geometry_msgs::TransformStamped> cameraTransforms(const autonomy::CameraInfo& depth,
                                                              const autonomy::CameraInfo& rgb);

// Everything /tf_static carries: the camera transforms, and, with no localisation of adit's
// own, map -> odom (identity) and, when the T265 runs, odom -> camera_odom_frame (identity:
// adit's VIO reports the body in the world). adit-ros publishes it; adit run --bag records it.
std::vector<geometry_msgs::TransformStamped> staticTransforms(const autonomy::CompanionConfig& config);

// 16UC1, millimetres rounded, 0 where there is no return (NaN) or the depth is beyond 65.535 m.
sensor_msgs::Image depthImage(const autonomy::DepthImage& d);
sensor_msgs::CameraInfo cameraInfo(std::uint64_t t_us, const std::string& frame, int width, int height, double fx,
                                   double fy, double cx, double cy);
// x, y, z (float32, m) in the depth optical frame, one point per pixel with a return, every
// `stride`th pixel in each direction (1: all).
sensor_msgs::PointCloud2 depthPoints(const autonomy::DepthImage& d, int stride = 1);
sensor_msgs::Image colorImage(const autonomy::ColorImage& c);  // rgb8
// The tracking camera's odometry: pose in camera_odom_frame (adit's VIO reports the body in
// the world, so it coincides with `odom`), twist in camera_pose_frame (the body's FLU).
nav_msgs::Odometry t265Odometry(const autonomy::VioSample& v);
geometry_msgs::TransformStamped t265Transform(const autonomy::VioSample& v);  // camera_odom_frame -> camera_pose_frame
// In the optical frame `frame` at T_BF in the body: the sample's own camera (its T_BC) may
// be another, and its points are moved into `frame`.
adit_msgs::PersonDetections personDetections(const autonomy::DetectionSample& s, const std::string& frame,
                                             const Eigen::Isometry3d& T_BF);

}  // namespace adit::ros_bridge
