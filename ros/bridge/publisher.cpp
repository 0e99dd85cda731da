#include "publisher.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <mavros_msgs/ExtendedState.h>
#include <mavros_msgs/State.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/BatteryState.h>
#include <sensor_msgs/Imu.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>

#include "sensor_messages.hpp"

namespace adit::ros_bridge {

namespace {

// MAVROS's rates for what the flight controller streams (PX4's default MAVLink streams on a
// companion link): local position 30 Hz, heartbeat (state) 1 Hz and on a change.
constexpr std::uint64_t kLocalPositionPeriodUs = 33333, kStatePeriodUs = 1000000;
const std::string kMissionMode = "AUTO.MISSION";

// Pose in `map`, twist in base_link (FLU), as MAVROS's local_position/odom.
nav_msgs::Odometry odometryOf(const geometry_msgs::PoseStamped& pose, const Eigen::Quaterniond& q_WB,
                              const Eigen::Vector3d& v_WB, const Eigen::Vector3d& w_WB_B) {
  nav_msgs::Odometry o;
  o.header = pose.header;
  o.child_frame_id = frames::kBase;
  o.pose.pose = pose.pose;
  put(o.twist.twist.linear, q_WB.conjugate() * v_WB);
  put(o.twist.twist.angular, w_WB_B);
  return o;
}

// Each sensor topic's configured rate as a parameter, /adit/rates/TOPIC (Hz), for nodes
// and tests that check what they receive (`rostopic hz`). Not /clock: measured in its own
// time, by a node whose clock is that topic, its rate says more of the node than of it.
// Collected into one tree and set in one call, so a node that reads /adit/rates as soon as
// it exists never sees half of them.
void declareRate(XmlRpc::XmlRpcValue& rates, const std::string& topic, double hz) {
  if (hz <= 0.0) return;
  XmlRpc::XmlRpcValue* node = &rates;
  std::size_t from = 1;  // topics start with '/'
  for (std::size_t slash; (slash = topic.find('/', from)) != std::string::npos; from = slash + 1)
    node = &(*node)[topic.substr(from, slash - from)];
  (*node)[topic.substr(from)] = hz;
}

}  // namespace

Publisher::Publisher(ros::NodeHandle& nh, const autonomy::CompanionConfig& config, const BridgeOptions& options)
    : config_(config), options_(options) {
  // Queues hold about a second of each topic at its rate (twice the IMU's and T265's), so a
  // subscriber that keeps up on average loses nothing to the bursts of lockstep and fast time.
  clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 100);
  state_ = nh.advertise<mavros_msgs::State>("/mavros/state", 10, true);
  extended_ = nh.advertise<mavros_msgs::ExtendedState>("/mavros/extended_state", 10, true);
  pose_ = nh.advertise<geometry_msgs::PoseStamped>("/mavros/local_position/pose", 30);
  velocity_ = nh.advertise<geometry_msgs::TwistStamped>("/mavros/local_position/velocity_local", 30);
  odom_ = nh.advertise<nav_msgs::Odometry>("/mavros/local_position/odom", 30);
  imu_ = nh.advertise<sensor_msgs::Imu>("/mavros/imu/data", 1000);
  battery_ = nh.advertise<sensor_msgs::BatteryState>("/mavros/battery", 10);
  tf_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 300);
  tf_static_ = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  if (config.vio_rate_hz > 0) t265_ = nh.advertise<nav_msgs::Odometry>("/camera/odom/sample", 400);
  if (config.depth.enabled) {
    depth_ = nh.advertise<sensor_msgs::Image>("/camera/depth/image_rect_raw", 30);
    depth_info_ = nh.advertise<sensor_msgs::CameraInfo>("/camera/depth/camera_info", 30);
    if (options.points) points_ = nh.advertise<sensor_msgs::PointCloud2>("/camera/depth/color/points", 30);
  }
  if (config.rgb.enabled) {
    color_ = nh.advertise<sensor_msgs::Image>("/camera/color/image_raw", 30);
    color_info_ = nh.advertise<sensor_msgs::CameraInfo>("/camera/color/camera_info", 30);
  }
  if (config.detector_rate_hz > 0) {
    detections_ = nh.advertise<adit_msgs::PersonDetections>("/adit/person_detections", 30);
    detections_frame_ = config.rgb.enabled ? frames::kColorOptical : frames::kDepthOptical;
    T_B_detections_ = config.rgb.enabled ? config.rgb.T_BC : config.depth.T_BC;
  }
  XmlRpc::XmlRpcValue rates;
  declareRate(rates, "/mavros/imu/data", config.imu_rate_hz);
  declareRate(rates, "/mavros/battery", config.battery_rate_hz);
  for (const char* t :
       {"/mavros/local_position/pose", "/mavros/local_position/velocity_local", "/mavros/local_position/odom"})
    declareRate(rates, t, 1e6 / kLocalPositionPeriodUs);
  declareRate(rates, "/camera/odom/sample", config.vio_rate_hz);
  if (config.depth.enabled)
    for (const char* t : {"/camera/depth/image_rect_raw", "/camera/depth/camera_info"})
      declareRate(rates, t, config.depth.rate_hz);
  if (config.depth.enabled && options.points) declareRate(rates, "/camera/depth/color/points", config.depth.rate_hz);
  if (config.rgb.enabled)
    for (const char* t : {"/camera/color/image_raw", "/camera/color/camera_info"})
      declareRate(rates, t, config.rgb.rate_hz);
  declareRate(rates, "/adit/person_detections", config.detector_rate_hz);
  if (config.ground_truth) {
    declareRate(rates, "/adit/ground_truth/pose", 1e6 / kLocalPositionPeriodUs);
    declareRate(rates, "/adit/ground_truth/odom", 1e6 / kLocalPositionPeriodUs);
    truth_pose_ = nh.advertise<geometry_msgs::PoseStamped>("/adit/ground_truth/pose", 30);
    truth_odom_ = nh.advertise<nav_msgs::Odometry>("/adit/ground_truth/odom", 30);
  }
  ros::param::set("/adit/rates", rates);
  tf2_msgs::TFMessage s;
  s.transforms = staticTransforms(config);
  tf_static_.publish(s);
}

void Publisher::step(const autonomy::CompanionInput& in, const Px4Modes& modes) {
  rosgraph_msgs::Clock c;
  c.clock = stamp(in.t_us);
  clock_.publish(c);
  mavros(in, modes);
  realsense(in);
  if (in.t_us >= next_pos_us_) {  // on the 30 Hz grid (exchanges are 10 ms apart: 40, 30, 30 ms ...)
    next_pos_us_ = std::max(next_pos_us_, in.t_us - in.t_us % kLocalPositionPeriodUs) + kLocalPositionPeriodUs;
    localPosition(in);
  }
}

void Publisher::mavros(const autonomy::CompanionInput& in, const Px4Modes& modes) {
  for (const autonomy::ImuSample& s : in.imu) {
    sensor_msgs::Imu m;
    m.header.stamp = stamp(s.t_us);
    m.header.frame_id = frames::kBase;
    put(m.orientation, in.x.q_WB);
    put(m.angular_velocity, s.gyro_B);
    put(m.linear_acceleration, s.accel_B);
    imu_.publish(m);
  }
  for (const autonomy::BatterySample& s : in.battery) {
    sensor_msgs::BatteryState m;
    m.header.stamp = stamp(s.t_us);
    m.voltage = static_cast<float>(s.voltage_V);
    m.current = static_cast<float>(-s.current_A);  // ROS: negative while discharging
    m.percentage = static_cast<float>(in.status.battery_remaining);
    m.present = true;
    battery_.publish(m);
  }
  // While the scenario's own steps fly (takeoff, go_to, land: no autonomy step runs), PX4
  // flies its mission, AUTO.MISSION; the node's mode shows once an autonomy step hands over.
  const std::string& mode = in.status.offboard ? modes.mode() : kMissionMode;
  const std::string state_key =
      mode + (in.status.armed ? "/armed" : "/disarmed") + (in.status.landed ? "/landed" : "/flying");
  if (in.t_us < next_state_us_ && state_key == last_state_) return;
  next_state_us_ = in.t_us + kStatePeriodUs;
  last_state_ = state_key;
  mavros_msgs::State s;
  s.header.stamp = stamp(in.t_us);
  s.connected = true;
  s.armed = in.status.armed;
  s.guided = true;
  s.mode = mode;
  s.system_status = in.status.armed ? 4 : 3;  // MAV_STATE_ACTIVE, MAV_STATE_STANDBY
  state_.publish(s);
  mavros_msgs::ExtendedState e;
  e.header.stamp = s.header.stamp;
  e.vtol_state = mavros_msgs::ExtendedState::VTOL_STATE_MC;
  e.landed_state = in.status.landed ? mavros_msgs::ExtendedState::LANDED_STATE_ON_GROUND
                                    : mavros_msgs::ExtendedState::LANDED_STATE_IN_AIR;
  extended_.publish(e);
}

void Publisher::realsense(const autonomy::CompanionInput& in) {
  tf2_msgs::TFMessage tf;
  for (const autonomy::VioSample& v : in.vio) {
    t265_.publish(t265Odometry(v));
    tf.transforms.push_back(t265Transform(v));
  }
  if (!tf.transforms.empty()) tf_.publish(tf);
  for (const autonomy::StampedDepth& d : in.depth) {
    const autonomy::DepthImage& im = d.image;
    depth_.publish(depthImage(im));
    depth_info_.publish(cameraInfo(im.t_us, frames::kDepthOptical, im.width, im.height, im.fx, im.fy, im.cx, im.cy));
    if (options_.points) points_.publish(depthPoints(im));
  }
  for (const autonomy::StampedColor& c : in.rgb) {
    const autonomy::ColorImage& im = c.image;
    color_.publish(colorImage(im));
    color_info_.publish(cameraInfo(im.t_us, frames::kColorOptical, im.width, im.height, im.fx, im.fy, im.cx, im.cy));
  }
  for (const autonomy::StampedDetections& d : in.detections)
    detections_.publish(personDetections(d.sample, detections_frame_, T_B_detections_));
}

void Publisher::localPosition(const autonomy::CompanionInput& in) {
  const autonomy::StateEstimate& x = in.x;
  const geometry_msgs::PoseStamped p = poseStamped(in.t_us, x.p_WB, x.q_WB);
  pose_.publish(p);
  geometry_msgs::TwistStamped v;
  v.header = p.header;
  put(v.twist.linear, x.v_WB);
  put(v.twist.angular, x.q_WB * x.w_WB_B);
  velocity_.publish(v);
  odom_.publish(odometryOf(p, x.q_WB, x.v_WB, x.w_WB_B));
  tf2_msgs::TFMessage tf;
  tf.transforms.push_back(stampedTransform(frames::kOdom, frames::kBase, isometry(x.p_WB, x.q_WB), in.t_us));
  tf_.publish(tf);
  if (config_.ground_truth && in.has_truth) {
    const autonomy::GroundTruth& g = in.truth;
    const geometry_msgs::PoseStamped gp = poseStamped(in.t_us, g.p_WB, g.q_WB);
    truth_pose_.publish(gp);
    // The truth carries no angular rate: the odometry's twist is linear only.
    truth_odom_.publish(odometryOf(gp, g.q_WB, g.v_WB, Eigen::Vector3d::Zero()));
  }
}

}  // namespace adit::ros_bridge
