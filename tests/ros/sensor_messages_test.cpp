// adit's samples as the real drivers' messages: the L515's depth image in 16UC1 millimetres
// with 0 for no return, its camera_info and point cloud at the pixel centres the mapper
// reads, the RGB image, the T265's odometry, the detector's people in a named optical frame,
// and the camera transforms that put each optical frame where T_BC says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "sensor_messages.hpp"

using namespace adit;
using namespace adit::ros_bridge;

namespace {

autonomy::DepthImage depth2x2() {
  autonomy::DepthImage d;
  d.t_us = 1234567;
  d.seq = 7;
  d.width = 2, d.height = 2;
  d.fx = d.fy = 100.0, d.cx = 1.0, d.cy = 1.0;
  d.depth_m = {1.2344f, std::numeric_limits<float>::quiet_NaN(), 70.0f, 0.0005f};
  return d;
}

std::uint16_t at(const sensor_msgs::Image& m, int i) { return m.data[2 * i] | m.data[2 * i + 1] << 8; }

Eigen::Isometry3d tf(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).toRotationMatrix();
  return T;
}

}  // namespace

TEST(SensorMessages, DepthIs16UC1MillimetresWithZeroForNoReturn) {
  const sensor_msgs::Image m = depthImage(depth2x2());
  EXPECT_EQ(m.encoding, "16UC1");
  EXPECT_EQ(m.step, 4u);
  EXPECT_EQ(m.is_bigendian, 0);
  EXPECT_EQ(m.header.frame_id, "camera_depth_optical_frame");
  EXPECT_EQ(m.header.stamp, ros::Time(1, 234567000));
  EXPECT_EQ(m.header.seq, 7u);
  EXPECT_EQ(at(m, 0), 1234);  // rounded millimetres
  EXPECT_EQ(at(m, 1), 0);     // no return
  EXPECT_EQ(at(m, 2), 0);     // beyond 65.535 m: no value the type can hold
  EXPECT_EQ(at(m, 3), 1);
}

TEST(SensorMessages, CameraInfoAndPointsAgreeWithTheMapper) {
  const autonomy::DepthImage d = depth2x2();
  const sensor_msgs::CameraInfo c = cameraInfo(d.t_us, frames::kDepthOptical, 2, 2, d.fx, d.fy, d.cx, d.cy);
  EXPECT_EQ(c.K[0], 100.0);
  EXPECT_EQ(c.K[2], 1.0);
  EXPECT_EQ(c.P[10], 1.0);
  const sensor_msgs::PointCloud2 p = depthPoints(d);
  ASSERT_EQ(p.width, 3u);  // the NaN pixel left out
  EXPECT_EQ(p.point_step, 12u);
  EXPECT_EQ(p.row_step, 36u);
  float xyz[3];
  std::memcpy(xyz, p.data.data(), sizeof xyz);  // pixel (0, 0): its centre at (0.5, 0.5)
  EXPECT_FLOAT_EQ(xyz[0], static_cast<float>((0.5 - 1.0) / 100.0 * 1.2344f));
  EXPECT_FLOAT_EQ(xyz[1], static_cast<float>((0.5 - 1.0) / 100.0 * 1.2344f));
  EXPECT_FLOAT_EQ(xyz[2], 1.2344f);
  EXPECT_EQ(depthPoints(d, 2).width, 1u);  // every other pixel: (0, 0) only
}

TEST(SensorMessages, ColorIsRgb8) {
  autonomy::ColorImage c;
  c.width = 1, c.height = 2;
  c.rgb = {1, 2, 3, 4, 5, 6};
  const sensor_msgs::Image m = colorImage(c);
  EXPECT_EQ(m.encoding, "rgb8");
  EXPECT_EQ(m.step, 3u);
  EXPECT_EQ(m.data, c.rgb);
  EXPECT_EQ(m.header.frame_id, "camera_color_optical_frame");
}

TEST(SensorMessages, T265OdometryTwistIsInItsPoseFrame) {
  autonomy::VioSample v;
  v.p_WB = {1, 2, 3};
  v.v_WB = {0, 1, 0};
  v.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const nav_msgs::Odometry o = t265Odometry(v);
  EXPECT_EQ(o.header.frame_id, "camera_odom_frame");
  EXPECT_EQ(o.child_frame_id, "camera_pose_frame");
  EXPECT_NEAR(o.twist.twist.linear.x, 1.0, 1e-12);  // flying +y while facing +y: forward
  EXPECT_NEAR(o.twist.twist.linear.y, 0.0, 1e-12);
  EXPECT_EQ(o.pose.covariance[0], 0.1);
  v.tracking = false;
  EXPECT_GT(t265Odometry(v).pose.covariance[0], 1e5);  // lost: no confidence
}

TEST(SensorMessages, CameraTransformsPutTheOpticalFramesAtT_BC) {
  autonomy::CameraInfo depth, rgb;
  depth.enabled = rgb.enabled = true;
  // A camera 0.1 m ahead pitched 20 degrees down; its colour sensor 2 cm to the left.
  Eigen::Matrix3d R_opt;
  R_opt << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  depth.T_BC.linear() = Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix() * R_opt;
  depth.T_BC.translation() = Eigen::Vector3d(0.1, 0.0, 0.05);
  rgb.T_BC = depth.T_BC;
  rgb.T_BC.translation() += Eigen::Vector3d(0.0, 0.02, 0.0);
  const auto ts = cameraTransforms(depth, rgb);
  ASSERT_EQ(ts.size(), 5u);
  std::map<std::string, std::pair<std::string, Eigen::Isometry3d>> parent;
  for (const auto& t : ts) parent[t.child_frame_id] = {t.header.frame_id, tf(t.transform)};
  const auto inBase = [&parent](std::string f) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    while (f != "base_link") {
      const auto& [up, T_up] = parent.at(f);
      T = T_up * T;
      f = up;
    }
    return T;
  };
  EXPECT_TRUE(inBase("camera_depth_optical_frame").isApprox(depth.T_BC, 1e-12));
  EXPECT_TRUE(inBase("camera_color_optical_frame").isApprox(rgb.T_BC, 1e-12));
  // camera_link looks along the depth camera's axis: its x is the optical z.
  EXPECT_TRUE(inBase("camera_link").linear().col(0).isApprox(depth.T_BC.linear().col(2), 1e-12));
}

TEST(SensorMessages, DetectionsAreMovedIntoTheNamedFrame) {
  autonomy::DetectionSample s;
  s.t_us = 5;
  autonomy::Detection d;
  d.azimuth_rad = 0.2, d.elevation_rad = -0.1, d.range_m = 4.0, d.height_m = 1.7, d.confidence = 0.9;
  s.detections = {d};
  s.T_BC.translation() = Eigen::Vector3d(0.0, 0.0, 0.0);
  auto m = personDetections(s, frames::kDepthOptical, s.T_BC);  // its own frame: the angles unchanged
  ASSERT_EQ(m.detections.size(), 1u);
  EXPECT_EQ(m.header.frame_id, "camera_depth_optical_frame");
  EXPECT_NEAR(m.detections[0].azimuth, 0.2, 1e-6);
  EXPECT_NEAR(m.detections[0].elevation, std::atan2(std::tan(-0.1), 1.0), 1e-6);
  EXPECT_NEAR(m.detections[0].range, 4.0, 1e-6);
  EXPECT_LT(m.detections[0].position.x, 0.0);  // left of the axis: negative x (x right)
  EXPECT_GT(m.detections[0].position.y, 0.0);  // below: positive y (y down)
  Eigen::Isometry3d T_BF = s.T_BC;
  T_BF.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);  // a frame 1 m further back along the axis
  T_BF.translation() = s.T_BC.linear() * Eigen::Vector3d(0.0, 0.0, -1.0);
  m = personDetections(s, frames::kColorOptical, T_BF);
  EXPECT_GT(m.detections[0].range, 4.9);
  EXPECT_FLOAT_EQ(m.detections[0].height, 1.7f);
}
