#include "sensor_messages.hpp"

#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstring>

namespace adit::ros_bridge {

ros::Time stamp(std::uint64_t t_us) {
  return ros::Time(static_cast<std::uint32_t>(t_us / 1000000), static_cast<std::uint32_t>(t_us % 1000000) * 1000);
}

void put(geometry_msgs::Point& p, const Eigen::Vector3d& v) { p.x = v.x(), p.y = v.y(), p.z = v.z(); }
void put(geometry_msgs::Vector3& p, const Eigen::Vector3d& v) { p.x = v.x(), p.y = v.y(), p.z = v.z(); }
void put(geometry_msgs::Quaternion& q, const Eigen::Quaterniond& e) {
  q.w = e.w(), q.x = e.x(), q.y = e.y(), q.z = e.z();
}
void put(geometry_msgs::Transform& t, const Eigen::Isometry3d& T) {
  put(t.translation, Eigen::Vector3d(T.translation()));
  put(t.rotation, Eigen::Quaterniond(T.linear()).normalized());
}

Eigen::Isometry3d isometry(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = p;
  return T;
}

geometry_msgs::PoseStamped poseStamped(std::uint64_t t_us, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_W) {
  geometry_msgs::PoseStamped m;
  m.header.stamp = stamp(t_us);
  m.header.frame_id = frames::kMap;
  put(m.pose.position, p_W);
  put(m.pose.orientation, q_W);
  return m;
}

geometry_msgs::TransformStamped stampedTransform(const std::string& parent, const std::string& child,
                                                 const Eigen::Isometry3d& T_parent_child, std::uint64_t t_us) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp(t_us);
  t.header.frame_id = parent;
  t.child_frame_id = child;
  put(t.transform, T_parent_child);
  return t;
}

namespace {

// An optical frame (z forward, x right, y down) in its camera's x-forward frame (x forward,
// y left, z up), as realsense2_camera publishes camera_*_frame -> camera_*_optical_frame.
Eigen::Isometry3d opticalInCamera() {
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  return T;
}

}  // namespace

std::vector<geometry_msgs::TransformStamped> cameraTransforms(const autonomy::CameraInfo& depth,
                                                              const autonomy::CameraInfo& rgb) {
  const Eigen::Isometry3d T_CO = opticalInCamera();
  const Eigen::Isometry3d T_BL = depth.T_BC * T_CO.inverse();  // camera_link: the depth camera, x forward
  std::vector<geometry_msgs::TransformStamped> out = {
      stampedTransform(frames::kBase, frames::kCameraLink, T_BL, 0),
      stampedTransform(frames::kCameraLink, frames::kDepth, Eigen::Isometry3d::Identity(), 0),
      stampedTransform(frames::kDepth, frames::kDepthOptical, T_CO, 0)};
  if (rgb.enabled) {
    out.push_back(stampedTransform(frames::kCameraLink, frames::kColor, T_BL.inverse() * rgb.T_BC * T_CO.inverse(), 0));
    out.push_back(stampedTransform(frames::kColor, frames::kColorOptical, T_CO, 0));
  }
  return out;
}

std::vector<geometry_msgs::TransformStamped> staticTransforms(const autonomy::CompanionConfig& config) {
  std::vector<geometry_msgs::TransformStamped> out = cameraTransforms(config.depth, config.rgb);
  out.push_back(stampedTransform(frames::kMap, frames::kOdom, Eigen::Isometry3d::Identity(), 0));
  if (config.vio_rate_hz > 0)
    out.push_back(stampedTransform(frames::kOdom, frames::kT265Odom, Eigen::Isometry3d::Identity(), 0));
  return out;
}

sensor_msgs::Image depthImage(const autonomy::DepthImage& d) {
  sensor_msgs::Image m;
  m.header.stamp = stamp(d.t_us);
  m.header.seq = static_cast<std::uint32_t>(d.seq);
  m.header.frame_id = frames::kDepthOptical;
  m.width = static_cast<std::uint32_t>(d.width);
  m.height = static_cast<std::uint32_t>(d.height);
  m.encoding = sensor_msgs::image_encodings::TYPE_16UC1;
  m.is_bigendian = 0;
  m.step = m.width * 2;
  m.data.resize(static_cast<std::size_t>(m.step) * m.height);
  for (std::size_t i = 0; i < d.depth_m.size() && 2 * i + 1 < m.data.size(); ++i) {
    const float z = d.depth_m[i];
    const double mm = std::isfinite(z) && z > 0.0f ? std::round(1000.0 * z) : 0.0;
    const std::uint16_t v = mm >= 1.0 && mm <= 65535.0 ? static_cast<std::uint16_t>(mm) : 0;
    m.data[2 * i] = static_cast<std::uint8_t>(v & 0xff);  // little-endian, as the driver on x86 and ARM
    m.data[2 * i + 1] = static_cast<std::uint8_t>(v >> 8);
  }
  return m;
}

sensor_msgs::CameraInfo cameraInfo(std::uint64_t t_us, const std::string& frame, int width, int height, double fx,
                                   double fy, double cx, double cy) {
  sensor_msgs::CameraInfo c;
  c.header.stamp = stamp(t_us);
  c.header.frame_id = frame;
  c.width = static_cast<std::uint32_t>(width);
  c.height = static_cast<std::uint32_t>(height);
  c.distortion_model = "plumb_bob";  // rectified: no distortion
  c.D = {0.0, 0.0, 0.0, 0.0, 0.0};
  c.K = {fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0};
  c.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  c.P = {fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return c;
}

sensor_msgs::PointCloud2 depthPoints(const autonomy::DepthImage& d, int stride) {
  sensor_msgs::PointCloud2 m;
  m.header.stamp = stamp(d.t_us);
  m.header.seq = static_cast<std::uint32_t>(d.seq);
  m.header.frame_id = frames::kDepthOptical;
  for (const char* name : {"x", "y", "z"}) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = static_cast<std::uint32_t>(4 * m.fields.size());
    f.datatype = sensor_msgs::PointField::FLOAT32;
    f.count = 1;
    m.fields.push_back(f);
  }
  m.point_step = 12;
  m.is_bigendian = false;
  m.is_dense = true;  // no-return pixels are left out
  m.height = 1;
  stride = std::max(stride, 1);
  std::vector<float> xyz;
  for (int v = 0; v < d.height; v += stride)
    for (int u = 0; u < d.width; u += stride) {
      const float z = d.depth_m[static_cast<std::size_t>(v) * d.width + u];
      if (!std::isfinite(z) || z <= 0.0f) continue;
      xyz.push_back(static_cast<float>((u + 0.5 - d.cx) / d.fx * z));  // pixel centres, as the mapper reads them
      xyz.push_back(static_cast<float>((v + 0.5 - d.cy) / d.fy * z));
      xyz.push_back(z);
    }
  m.width = static_cast<std::uint32_t>(xyz.size() / 3);
  m.row_step = m.width * m.point_step;
  m.data.resize(xyz.size() * sizeof(float));
  if (!xyz.empty()) std::memcpy(m.data.data(), xyz.data(), m.data.size());
  return m;
}

sensor_msgs::Image colorImage(const autonomy::ColorImage& c) {
  sensor_msgs::Image m;
  m.header.stamp = stamp(c.t_us);
  m.header.seq = static_cast<std::uint32_t>(c.seq);
  m.header.frame_id = frames::kColorOptical;
  m.width = static_cast<std::uint32_t>(c.width);
  m.height = static_cast<std::uint32_t>(c.height);
  m.encoding = sensor_msgs::image_encodings::RGB8;
  m.is_bigendian = 0;
  m.step = m.width * 3;
  m.data = c.rgb;
  return m;
}

nav_msgs::Odometry t265Odometry(const autonomy::VioSample& v) {
  nav_msgs::Odometry o;
  o.header.stamp = stamp(v.t_us);
  o.header.frame_id = frames::kT265Odom;
  o.child_frame_id = frames::kT265Pose;
  put(o.pose.pose.position, v.p_WB);
  put(o.pose.pose.orientation, v.q_WB);
  put(o.twist.twist.linear, v.q_WB.conjugate() * v.v_WB);
  // The driver's confidence: a lost track reports a large covariance (0.1 when tracking well).
  const double var = v.tracking ? 0.1 : 1e6;
  for (int i = 0; i < 6; ++i) o.pose.covariance[7 * i] = o.twist.covariance[7 * i] = var;
  return o;
}

geometry_msgs::TransformStamped t265Transform(const autonomy::VioSample& v) {
  return stampedTransform(frames::kT265Odom, frames::kT265Pose, isometry(v.p_WB, v.q_WB), v.t_us);
}

adit_msgs::PersonDetections personDetections(const autonomy::DetectionSample& s, const std::string& frame,
                                             const Eigen::Isometry3d& T_BF) {
  adit_msgs::PersonDetections m;
  m.header.stamp = stamp(s.t_us);
  m.header.frame_id = frame;
  const Eigen::Isometry3d T_FC = T_BF.inverse() * s.T_BC;
  for (const autonomy::Detection& d : s.detections) {
    adit_msgs::PersonDetection p;
    const Eigen::Vector3d p_F = T_FC * (autonomy::direction_C(d) * d.range_m);
    put(p.position, p_F);
    // The angles as seen from `frame` (the same as the sample's when its camera is `frame`).
    p.azimuth = static_cast<float>(std::atan2(-p_F.x(), p_F.z()));
    p.elevation = static_cast<float>(std::atan2(-p_F.y(), p_F.z()));
    p.range = static_cast<float>(p_F.norm());
    p.height = static_cast<float>(d.height_m);
    p.confidence = static_cast<float>(d.confidence);
    m.detections.push_back(p);
  }
  return m;
}

}  // namespace adit::ros_bridge
