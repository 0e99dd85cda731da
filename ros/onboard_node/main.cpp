// adit-onboard-ros: adit's onboard stack (the people tracker, the mapper and the
// tunnel-inspection planner: autonomy::OnboardStack) as a ROS 1 node, in the form that would
// fly the real drone with the real drivers. It subscribes to what MAVROS and the RealSense
// driver publish (local position, state, the depth image and its camera_info, the static tf
// of the camera, the person detector's output), flies through /mavros/setpoint_raw/local and
// MAVROS's arming, set_mode and land services, and reports the planner's states on
// /adit/mission_state. It knows nothing of adit's world: against adit it talks to adit-ros,
// which it cannot tell from the drone's drivers. docs/ros.md.
//
// Parameters (private): ~seed (1: the planner's random stream), ~depth_min_range_m (0.25),
// ~depth_max_range_m (9.0: the L515's), ~map_path (default $ADIT_RUN_DIR/map.bt when adit runs
// it, else none): where the map is written when the node ends; and the stack's own settings
// under ~planner/, ~mapping/, ~tracker/ and ~onboard/ (~planner/cruise_speed_mps is the
// stack's planner.cruise_speed_mps), numbers, checked as the stack checks a scenario's.
#include <adit_msgs/PersonDetections.h>
#include <mavros_msgs/CommandBool.h>
#include <mavros_msgs/CommandTOL.h>
#include <mavros_msgs/ExtendedState.h>
#include <mavros_msgs/PositionTarget.h>
#include <mavros_msgs/SetMode.h>
#include <mavros_msgs/State.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/geometry.hpp"
#include "autonomy/mapper.hpp"
#include "autonomy/onboard_stack.hpp"
#include "from_ros.hpp"
#include "sensor_messages.hpp"

using namespace adit;
using namespace adit::ros_bridge;

namespace {

// The static transforms as they come (child -> parent and pose), and a frame's pose in base_link.
class StaticFrames {
 public:
  void add(const tf2_msgs::TFMessage& m) {
    for (const auto& t : m.transforms) {
      const auto& r = t.transform.rotation;
      const auto& p = t.transform.translation;
      parent_[t.child_frame_id] = {t.header.frame_id,
                                   isometry({p.x, p.y, p.z}, Eigen::Quaterniond(r.w, r.x, r.y, r.z))};
    }
  }
  std::optional<Eigen::Isometry3d> inBase(std::string f) const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int i = 0; f != frames::kBase; ++i) {
      const auto it = parent_.find(f);
      if (it == parent_.end() || i > 32) return std::nullopt;
      T = it->second.second * T;
      f = it->second.first;
    }
    return T;
  }

 private:
  std::map<std::string, std::pair<std::string, Eigen::Isometry3d>> parent_;
};

// The stack's settings among the node's private parameters: ~planner/X -> planner.X, likewise
// mapping/, tracker/ and onboard/. A value that is not a number stops the node, naming it.
std::vector<std::pair<std::string, double>> stackParameters(const ros::NodeHandle& pnh) {
  std::vector<std::string> names;
  ros::param::getParamNames(names);
  std::vector<std::pair<std::string, double>> out;
  const std::string ns = pnh.getNamespace() + "/";
  for (const std::string& full : names) {
    if (full.rfind(ns, 0) != 0) continue;
    std::string name = full.substr(ns.size());
    const auto slash = name.find('/');
    if (slash == std::string::npos) continue;
    const std::string group = name.substr(0, slash);
    if (group != "planner" && group != "mapping" && group != "tracker" && group != "onboard") continue;
    name[slash] = '.';
    double v = 0.0;
    if (!pnh.getParam(full, v)) {
      bool b = false;
      int i = 0;
      if (pnh.getParam(full, b))
        v = b ? 1.0 : 0.0;
      else if (pnh.getParam(full, i))
        v = i;
      else
        throw std::runtime_error(full + ": expected a number");
    }
    out.emplace_back(name, v);
  }
  return out;
}

class OnboardNode {
 public:
  explicit OnboardNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    pnh.param("seed", seed_, 1);
    pnh.param("depth_min_range_m", min_range_m_, 0.25);
    pnh.param("depth_max_range_m", max_range_m_, 9.0);
    const char* run_dir = std::getenv("ADIT_RUN_DIR");
    pnh.param("map_path", map_path_,
              run_dir != nullptr && *run_dir != '\0' ? std::string(run_dir) + "/map.bt" : std::string());
    parameters_ = stackParameters(pnh);
    autonomy::onboardDefFrom(parameters_);  // a bad setting stops the node now, naming it
    subs_ = {
        nh.subscribe("/mavros/state", 10, &OnboardNode::onState, this),
        nh.subscribe("/mavros/extended_state", 10, &OnboardNode::onExtended, this),
        nh.subscribe("/mavros/local_position/pose", 10, &OnboardNode::onPose, this),
        nh.subscribe("/mavros/local_position/velocity_local", 10, &OnboardNode::onVelocity, this),
        nh.subscribe("/camera/depth/image_rect_raw", 30, &OnboardNode::onDepth, this),
        nh.subscribe("/camera/depth/camera_info", 30, &OnboardNode::onDepthInfo, this),
        nh.subscribe("/adit/person_detections", 30, &OnboardNode::onDetections, this),
        nh.subscribe("/tf_static", 10, &OnboardNode::onStaticTf, this),
    };
    setpoints_ = nh.advertise<mavros_msgs::PositionTarget>("/mavros/setpoint_raw/local", 10);
    states_ = nh.advertise<std_msgs::String>("/adit/mission_state", 100);
    arming_ = nh.serviceClient<mavros_msgs::CommandBool>("/mavros/cmd/arming");
    set_mode_ = nh.serviceClient<mavros_msgs::SetMode>("/mavros/set_mode");
    land_ = nh.serviceClient<mavros_msgs::CommandTOL>("/mavros/cmd/land");
  }

  // One exchange with the stack (100 Hz, PX4's position loop); false once it has flown,
  // finished and is back on the ground, disarmed.
  bool step();
  void writeMap() const {
    if (!stack_ || !stack_->mapper() || map_path_.empty()) return;
    stack_->mapper()->write(map_path_);
    ROS_INFO("adit-onboard-ros: map written to %s", map_path_.c_str());
  }

 private:
  void onState(const mavros_msgs::State& m) { state_ = m; }
  void onExtended(const mavros_msgs::ExtendedState& m) { landed_ = m.landed_state == m.LANDED_STATE_ON_GROUND; }
  void onPose(const geometry_msgs::PoseStamped& m) { pose_ = m; }
  void onVelocity(const geometry_msgs::TwistStamped& m) { velocity_ = m; }
  void onDepthInfo(const sensor_msgs::CameraInfo& m) { depth_info_ = m; }
  void onStaticTf(const tf2_msgs::TFMessage& m) { frames_.add(m); }
  void onDepth(const sensor_msgs::Image& m);
  void onDetections(const adit_msgs::PersonDetections& m);
  std::optional<autonomy::StateEstimate> estimate() const {
    if (!pose_ || !velocity_) return std::nullopt;
    return fromLocalPosition(*pose_, *velocity_);
  }
  void command(autonomy::VehicleCommand c);

  std::vector<std::pair<std::string, double>> parameters_;  // the stack's settings
  int seed_ = 1;
  double min_range_m_ = 0.25, max_range_m_ = 9.0;
  std::string map_path_;
  std::vector<ros::Subscriber> subs_;
  ros::Publisher setpoints_, states_;
  ros::ServiceClient arming_, set_mode_, land_;
  mavros_msgs::State state_;
  bool landed_ = true;
  std::optional<geometry_msgs::PoseStamped> pose_;
  std::optional<geometry_msgs::TwistStamped> velocity_;
  std::optional<sensor_msgs::CameraInfo> depth_info_;
  StaticFrames frames_;
  std::unique_ptr<autonomy::OnboardStack> stack_;
  autonomy::CompanionInput in_;
  std::optional<autonomy::Setpoint> setpoint_;
  ros::Time streaming_since_, last_mode_request_;
  bool flew_ = false, landing_ = false;
};

void OnboardNode::onDepth(const sensor_msgs::Image& m) {
  const auto x = estimate();
  const auto T_BC = frames_.inBase(m.header.frame_id);
  if (!x || !depth_info_ || !T_BC) return;  // not yet: the first pose, camera_info and tf_static
  DepthOrWhy d = fromDepth(m, *depth_info_, *T_BC, min_range_m_, max_range_m_);
  if (!d.image) {
    ROS_WARN_THROTTLE(5.0, "adit-onboard-ros: depth image dropped: %s", d.why.c_str());
    return;
  }
  in_.depth.push_back({std::move(*d.image), *x, true});
}

void OnboardNode::onDetections(const adit_msgs::PersonDetections& m) {
  const auto x = estimate();
  const auto T_BF = frames_.inBase(m.header.frame_id);
  if (x && T_BF) in_.detections.push_back({fromDetections(m, *T_BF), *x, true});
}

void OnboardNode::command(autonomy::VehicleCommand c) {
  if (c == autonomy::VehicleCommand::Arm || c == autonomy::VehicleCommand::Disarm) {
    mavros_msgs::CommandBool s;
    s.request.value = c == autonomy::VehicleCommand::Arm;
    if (s.request.value != state_.armed && !arming_.call(s)) ROS_WARN("adit-onboard-ros: arming did not answer");
  } else if (c == autonomy::VehicleCommand::Land) {
    mavros_msgs::CommandTOL s;
    if (!land_.call(s)) ROS_WARN("adit-onboard-ros: land did not answer");
  }
}

bool OnboardNode::step() {
  const auto x = estimate();
  if (!x || !state_.connected) return true;
  const ros::Time now = ros::Time::now();
  if (!stack_) {  // PX4's home: where the vehicle stands when the node starts
    autonomy::CompanionConfig config;
    config.parameters = parameters_;
    config.seed = static_cast<std::uint64_t>(seed_);
    config.home_W = x->p_WB;
    config.home_yaw_rad = yawOf(x->q_WB);
    stack_ = std::make_unique<autonomy::OnboardStack>(config);
    streaming_since_ = now;
  }
  // Setpoints stream all along (PX4 refuses OFFBOARD without them): the stack's, else hold here.
  autonomy::Setpoint sp = setpoint_.value_or(autonomy::Setpoint{});
  if (!setpoint_) sp.p_WB = x->p_WB, sp.yaw_rad = yawOf(x->q_WB);
  if (const auto m = toPositionTarget(sp, micros(now))) setpoints_.publish(*m);
  // OFFBOARD after a second of setpoints, asked again each second until it shows (while the
  // scenario's own steps fly, PX4's mode is AUTO.MISSION).
  if (!landing_ && state_.mode != "OFFBOARD" && (now - streaming_since_).toSec() > 1.0 &&
      (now - last_mode_request_).toSec() > 1.0) {
    mavros_msgs::SetMode s;
    s.request.custom_mode = "OFFBOARD";
    set_mode_.call(s);
    last_mode_request_ = now;
  }
  in_.t_us = micros(now);
  in_.x = *x;
  in_.status.armed = state_.armed;
  in_.status.landed = landed_;
  in_.status.offboard = state_.mode == "OFFBOARD";
  in_.status.estimate_valid = true;
  const autonomy::CompanionOutput out = stack_->exchange(in_);
  in_.clearSamples();
  if (out.has_setpoint) setpoint_ = out.setpoint;
  command(out.command);
  for (const std::string& s : out.states_entered) {
    std_msgs::String m;
    m.data = s;
    states_.publish(m);
  }
  flew_ = flew_ || (state_.armed && !landed_);
  if (out.finished && !landing_) {  // the planner is done: land where it stopped
    landing_ = true;
    command(autonomy::VehicleCommand::Land);
  }
  return !(landing_ && flew_ && !state_.armed);
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "adit_onboard");
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<OnboardNode> made;
  try {
    made = std::make_unique<OnboardNode>(nh, pnh);
  } catch (const std::exception& e) {
    ROS_FATAL("adit-onboard-ros: %s", e.what());
    return 2;
  }
  OnboardNode& node = *made;
  ros::Rate rate(100);  // in simulated time when use_sim_time is set
  while (ros::ok()) {
    ros::spinOnce();
    if (!node.step()) break;
    rate.sleep();
  }
  try {
    node.writeMap();
  } catch (const std::exception& e) {
    ROS_ERROR("adit-onboard-ros: %s", e.what());
    return 1;
  }
  return 0;
}
