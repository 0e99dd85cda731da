#include "from_ros.hpp"

#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "sensor_messages.hpp"

namespace adit::ros_bridge {

using Msg = mavros_msgs::PositionTarget;

std::uint64_t micros(const ros::Time& t) {
  return static_cast<std::uint64_t>(t.sec) * 1000000u + static_cast<std::uint64_t>(t.nsec / 1000u);
}

DepthOrWhy fromDepth(const sensor_msgs::Image& m, const sensor_msgs::CameraInfo& info, const Eigen::Isometry3d& T_BC,
                     double min_range_m, double max_range_m) {
  DepthOrWhy r;
  const bool mm = m.encoding == sensor_msgs::image_encodings::TYPE_16UC1;
  const bool metres = m.encoding == sensor_msgs::image_encodings::TYPE_32FC1;
  if (!mm && !metres) {
    r.why = "depth encoding '" + m.encoding + "': expected 16UC1 (mm) or 32FC1 (m)";
    return r;
  }
  const std::size_t px = static_cast<std::size_t>(m.width) * m.height, bytes = mm ? 2 : 4;
  if (m.width == 0 || m.height == 0 || m.step != m.width * bytes || m.data.size() != px * bytes || m.is_bigendian) {
    r.why = "depth image " + std::to_string(m.width) + "x" + std::to_string(m.height) + ", step " +
            std::to_string(m.step) + ", " + std::to_string(m.data.size()) + " bytes: not a dense little-endian image";
    return r;
  }
  if (info.width != m.width || info.height != m.height || !(info.K[0] > 0) || !(info.K[4] > 0)) {
    r.why = "camera_info " + std::to_string(info.width) + "x" + std::to_string(info.height) +
            " does not describe the depth image";
    return r;
  }
  autonomy::DepthImage d;
  d.t_us = micros(m.header.stamp);
  d.seq = m.header.seq;
  d.width = static_cast<int>(m.width);
  d.height = static_cast<int>(m.height);
  d.fx = info.K[0], d.cx = info.K[2], d.fy = info.K[4], d.cy = info.K[5];
  d.min_range_m = min_range_m;
  d.max_range_m = max_range_m;
  d.T_BC = T_BC;
  d.depth_m.resize(px);
  const float none = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < px; ++i) {
    float z;
    if (mm) {
      const std::uint16_t v = static_cast<std::uint16_t>(m.data[2 * i] | m.data[2 * i + 1] << 8);
      z = v == 0 ? none : 0.001f * static_cast<float>(v);
    } else {
      std::memcpy(&z, &m.data[4 * i], 4);
      if (!(z > 0.0f) || !std::isfinite(z)) z = none;
    }
    d.depth_m[i] = z;
  }
  r.image = std::move(d);
  return r;
}

autonomy::StateEstimate fromLocalPosition(const geometry_msgs::PoseStamped& pose,
                                          const geometry_msgs::TwistStamped& velocity) {
  autonomy::StateEstimate x;
  x.t_us = micros(pose.header.stamp);
  x.p_WB = {pose.pose.position.x, pose.pose.position.y, pose.pose.position.z};
  const auto& q = pose.pose.orientation;
  x.q_WB = Eigen::Quaterniond(q.w, q.x, q.y, q.z);
  x.q_WB = x.q_WB.norm() > 0.5 ? x.q_WB.normalized() : Eigen::Quaterniond::Identity();
  x.v_WB = {velocity.twist.linear.x, velocity.twist.linear.y, velocity.twist.linear.z};
  const Eigen::Vector3d w_W(velocity.twist.angular.x, velocity.twist.angular.y, velocity.twist.angular.z);
  x.w_WB_B = x.q_WB.conjugate() * w_W;  // velocity_local's angular rate is in `map`
  return x;
}

autonomy::DetectionSample fromDetections(const adit_msgs::PersonDetections& m, const Eigen::Isometry3d& T_BF) {
  autonomy::DetectionSample s;
  s.t_us = micros(m.header.stamp);
  s.T_BC = T_BF;
  for (const adit_msgs::PersonDetection& p : m.detections) {
    autonomy::Detection d;
    d.azimuth_rad = p.azimuth;
    d.elevation_rad = p.elevation;
    d.range_m = p.range;
    d.height_m = p.height;
    d.confidence = p.confidence;
    s.detections.push_back(d);
  }
  return s;
}

std::optional<mavros_msgs::PositionTarget> toPositionTarget(const autonomy::Setpoint& sp, std::uint64_t t_us) {
  if (sp.form == autonomy::SetpointForm::Attitude) return std::nullopt;
  Msg m;
  m.header.stamp = stamp(t_us);
  m.header.frame_id = frames::kMap;
  m.coordinate_frame = Msg::FRAME_LOCAL_NED;  // MAVROS: ENU here, NED to PX4
  put(m.velocity, sp.v_ff_WB);
  put(m.acceleration_or_force, sp.a_ff_WB);
  if (sp.form == autonomy::SetpointForm::Position) {
    put(m.position, sp.p_WB);
    m.yaw = static_cast<float>(sp.yaw_rad);
    m.type_mask = Msg::IGNORE_YAW_RATE;
  } else {
    m.yaw_rate = static_cast<float>(sp.yaw_rate_radps);
    m.type_mask = Msg::IGNORE_PX | Msg::IGNORE_PY | Msg::IGNORE_PZ | Msg::IGNORE_YAW;
  }
  return m;
}

}  // namespace adit::ros_bridge
