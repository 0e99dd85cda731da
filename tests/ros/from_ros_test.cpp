// What a ROS node makes of the drivers' messages (from_ros.hpp) is what adit-ros made of
// adit's samples (sensor_messages.hpp, setpoints.hpp): each round trip holds, to the
// millimetre the 16UC1 image keeps; what a node cannot use is refused with why.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "from_ros.hpp"
#include "sensor_messages.hpp"
#include "setpoints.hpp"

using namespace adit;
using namespace adit::ros_bridge;

namespace {

autonomy::DepthImage depth3x1() {
  autonomy::DepthImage d;
  d.t_us = 2500000;
  d.seq = 12;
  d.width = 3, d.height = 1;
  d.fx = 200, d.fy = 201, d.cx = 1.5, d.cy = 0.5;
  d.depth_m = {1.2344f, std::numeric_limits<float>::quiet_NaN(), 8.0f};
  return d;
}

}  // namespace

TEST(FromRos, DepthRoundTripsToTheMillimetre) {
  const autonomy::DepthImage d = depth3x1();
  Eigen::Isometry3d T_BC = Eigen::Isometry3d::Identity();
  T_BC.translation() = Eigen::Vector3d(0.1, 0, 0);
  const auto info = cameraInfo(d.t_us, frames::kDepthOptical, d.width, d.height, d.fx, d.fy, d.cx, d.cy);
  const DepthOrWhy back = fromDepth(depthImage(d), info, T_BC, 0.25, 9.0);
  ASSERT_TRUE(back.image) << back.why;
  const autonomy::DepthImage& b = *back.image;
  EXPECT_EQ(b.t_us, d.t_us);
  EXPECT_EQ(b.seq, d.seq);  // the mapper's every-nth-frame choice rides on it
  EXPECT_EQ(b.fx, 200);
  EXPECT_EQ(b.fy, 201);
  EXPECT_EQ(b.cx, 1.5);
  EXPECT_NEAR(b.depth_m[0], 1.234f, 1e-6);
  EXPECT_TRUE(std::isnan(b.depth_m[1]));  // no return stays no return
  EXPECT_NEAR(b.depth_m[2], 8.0f, 1e-6);
  EXPECT_EQ(b.max_range_m, 9.0);
  EXPECT_TRUE(b.T_BC.isApprox(T_BC));
}

TEST(FromRos, DepthIn32FC1MetresAndWhatIsRefused) {
  const autonomy::DepthImage d = depth3x1();
  const auto info = cameraInfo(d.t_us, frames::kDepthOptical, 3, 1, d.fx, d.fy, d.cx, d.cy);
  sensor_msgs::Image m = depthImage(d);
  m.encoding = "32FC1";
  m.step = 12;
  m.data.resize(12);
  const float z[3] = {2.5f, 0.0f, std::numeric_limits<float>::quiet_NaN()};
  std::memcpy(m.data.data(), z, 12);
  const DepthOrWhy f = fromDepth(m, info, Eigen::Isometry3d::Identity(), 0.25, 9.0);
  ASSERT_TRUE(f.image) << f.why;
  EXPECT_EQ(f.image->depth_m[0], 2.5f);
  EXPECT_TRUE(std::isnan(f.image->depth_m[1]));
  m.encoding = "rgb8";
  EXPECT_NE(fromDepth(m, info, Eigen::Isometry3d::Identity(), 0.25, 9.0).why.find("rgb8"), std::string::npos);
  sensor_msgs::Image short_one = depthImage(d);
  short_one.data.pop_back();
  EXPECT_NE(fromDepth(short_one, info, Eigen::Isometry3d::Identity(), 0.25, 9.0).why.find("not a dense"),
            std::string::npos);
  const auto other = cameraInfo(d.t_us, frames::kDepthOptical, 4, 1, d.fx, d.fy, d.cx, d.cy);
  EXPECT_NE(fromDepth(depthImage(d), other, Eigen::Isometry3d::Identity(), 0.25, 9.0).why.find("camera_info"),
            std::string::npos);
}

TEST(FromRos, LocalPositionIsTheEstimateBack) {
  autonomy::StateEstimate x;
  x.p_WB = {1, 2, 3};
  x.v_WB = {0.5, -0.1, 0.2};
  x.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d(0.1, 0.2, 1.0).normalized()));
  x.w_WB_B = {0.01, -0.02, 0.3};
  geometry_msgs::TwistStamped v;  // as adit-ros publishes velocity_local: angular rate in `map`
  put(v.twist.linear, x.v_WB);
  put(v.twist.angular, x.q_WB * x.w_WB_B);
  const autonomy::StateEstimate b = fromLocalPosition(poseStamped(4000000, x.p_WB, x.q_WB), v);
  EXPECT_EQ(b.t_us, 4000000u);
  EXPECT_TRUE(b.p_WB.isApprox(x.p_WB));
  EXPECT_TRUE(b.v_WB.isApprox(x.v_WB));
  EXPECT_TRUE(b.q_WB.isApprox(x.q_WB, 1e-12));
  EXPECT_TRUE(b.w_WB_B.isApprox(x.w_WB_B, 1e-12));
}

TEST(FromRos, DetectionsRoundTripInTheirOwnFrame) {
  autonomy::DetectionSample s;
  s.t_us = 77;
  s.T_BC.translation() = Eigen::Vector3d(0.1, 0.0, 0.05);
  autonomy::Detection d;
  d.azimuth_rad = 0.15, d.elevation_rad = -0.05, d.range_m = 3.5, d.height_m = 1.8, d.confidence = 0.7;
  s.detections = {d};
  const autonomy::DetectionSample b = fromDetections(personDetections(s, frames::kColorOptical, s.T_BC), s.T_BC);
  ASSERT_EQ(b.detections.size(), 1u);
  EXPECT_EQ(b.t_us, 77u);
  EXPECT_NEAR(b.detections[0].azimuth_rad, 0.15, 1e-6);
  EXPECT_NEAR(b.detections[0].elevation_rad, -0.05, 1e-6);
  EXPECT_NEAR(b.detections[0].range_m, 3.5, 1e-5);
  EXPECT_NEAR(b.detections[0].confidence, 0.7, 1e-6);
}

TEST(FromRos, SetpointsRoundTripThroughSetpointRaw) {
  autonomy::Setpoint p;
  p.p_WB = {3, 1, 1.2};
  p.v_ff_WB = {0.4, 0, 0};
  p.a_ff_WB = {0.1, 0, 0};
  p.yaw_rad = 0.5;
  autonomy::StateEstimate x;
  auto back = fromPositionTarget(*toPositionTarget(p, 10), x);
  ASSERT_TRUE(back.setpoint) << back.why;
  EXPECT_EQ(back.setpoint->form, autonomy::SetpointForm::Position);
  EXPECT_TRUE(back.setpoint->p_WB.isApprox(p.p_WB));
  EXPECT_TRUE(back.setpoint->v_ff_WB.isApprox(p.v_ff_WB));
  EXPECT_TRUE(back.setpoint->a_ff_WB.isApprox(p.a_ff_WB));
  EXPECT_NEAR(back.setpoint->yaw_rad, 0.5, 1e-6);
  autonomy::Setpoint v;
  v.form = autonomy::SetpointForm::Velocity;
  v.v_ff_WB = {0, 0.3, -0.1};
  v.yaw_rate_radps = -0.2;
  back = fromPositionTarget(*toPositionTarget(v, 10), x);
  ASSERT_TRUE(back.setpoint) << back.why;
  EXPECT_EQ(back.setpoint->form, autonomy::SetpointForm::Velocity);
  EXPECT_TRUE(back.setpoint->v_ff_WB.isApprox(v.v_ff_WB));
  EXPECT_NEAR(back.setpoint->yaw_rate_radps, -0.2, 1e-6);
  autonomy::Setpoint a;
  a.form = autonomy::SetpointForm::Attitude;
  EXPECT_FALSE(toPositionTarget(a, 10));
}
