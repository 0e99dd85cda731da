// adit-ros: the twin as PX4 + MAVROS + RealSense to any ROS 1 node. A companion client (the
// protocol of docs/external-autonomy.md) that publishes what MAVROS and the RealSense driver
// publish for the real drone (publisher.hpp), stamped in simulated time on /clock, and turns
// the node's setpoints and service calls into the companion's actions through PX4's mode
// rules (px4_modes.hpp). `adit run --ros` starts it. It uses the ROS master at
// $ROS_MASTER_URI, or starts roscore there itself (master.hpp). docs/ros.md.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <mavros_msgs/CommandBool.h>
#include <mavros_msgs/CommandTOL.h>
#include <mavros_msgs/PositionTarget.h>
#include <mavros_msgs/SetMode.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <thread>

#include "master.hpp"
#include "options.hpp"
#include "protocol/codec.hpp"
#include "publisher.hpp"
#include "px4_modes.hpp"
#include "setpoints.hpp"

using namespace adit;
using ros_bridge::SetpointOrWhy;

namespace {

// What a node asks of the vehicle, as MAVROS takes it: setpoints on the three setpoint topics
// and the arming, mode and land services, each handed to PX4's rules at the simulated time
// of the step. A setpoint PX4 would drop is dropped, with a warning in the bridge's log.
struct Requests {
  ros::Subscriber position, velocity, raw, states;
  ros::ServiceServer arming, set_mode, land;
  std::uint64_t setpoints = 0, refused = 0;  // how many came, taken and dropped
  std::uint64_t last_t_us = 0;               // the simulated time of the last one
  std::vector<std::string> states_entered;   // from /adit/mission_state since the last exchange

  Requests(ros::NodeHandle& nh, ros_bridge::Px4Modes& modes, const autonomy::CompanionInput& now) {
    const auto take = [this, &modes, &now](const SetpointOrWhy& s) {
      last_t_us = now.t_us;
      if (!s.setpoint) {
        ++refused;
        ROS_WARN_THROTTLE(1.0, "adit-ros: setpoint dropped: %s", s.why.c_str());
        return;
      }
      ++setpoints;
      modes.setpoint(now.t_us, *s.setpoint, s.velocity_yaw_rad);
    };
    position = nh.subscribe<geometry_msgs::PoseStamped>(
        "/mavros/setpoint_position/local", 10,
        [take](const geometry_msgs::PoseStamped::ConstPtr& m) { take(ros_bridge::fromPose(*m)); });
    velocity = nh.subscribe<geometry_msgs::TwistStamped>(
        "/mavros/setpoint_velocity/cmd_vel", 10,
        [take](const geometry_msgs::TwistStamped::ConstPtr& m) { take(ros_bridge::fromTwist(*m)); });
    raw = nh.subscribe<mavros_msgs::PositionTarget>("/mavros/setpoint_raw/local", 10,
                                                    [take, &now](const mavros_msgs::PositionTarget::ConstPtr& m) {
                                                      take(ros_bridge::fromPositionTarget(*m, now.x));
                                                    });
    // A stack's own states (its FSM), one message per state entered, for the report's
    // mission_states and the scenario's states_in_order: adit's evaluation channel.
    // A name the protocol would refuse (empty, too long, a control character) is dropped here.
    states = nh.subscribe<std_msgs::String>("/adit/mission_state", 100, [this](const std_msgs::String::ConstPtr& m) {
      const std::string& n = m->data;
      const bool ok = !n.empty() && n.size() <= protocol::kMaxNameChars &&
                      std::none_of(n.begin(), n.end(), [](unsigned char c) { return c < 0x20 || c == 0x7f; });
      if (ok && states_entered.size() < 1000) states_entered.push_back(n);
    });
    arming = nh.advertiseService<mavros_msgs::CommandBool::Request, mavros_msgs::CommandBool::Response>(
        "/mavros/cmd/arming", [&modes](mavros_msgs::CommandBool::Request& q, mavros_msgs::CommandBool::Response& r) {
          modes.arm(q.value);
          r.success = true;
          r.result = 0;  // MAV_RESULT_ACCEPTED
          return true;
        });
    set_mode = nh.advertiseService<mavros_msgs::SetMode::Request, mavros_msgs::SetMode::Response>(
        "/mavros/set_mode", [&modes, &now](mavros_msgs::SetMode::Request& q, mavros_msgs::SetMode::Response& r) {
          r.mode_sent = modes.setMode(q.custom_mode, now.t_us);
          return true;
        });
    land = nh.advertiseService<mavros_msgs::CommandTOL::Request, mavros_msgs::CommandTOL::Response>(
        "/mavros/cmd/land", [&modes](mavros_msgs::CommandTOL::Request&, mavros_msgs::CommandTOL::Response& r) {
          modes.land();
          r.success = true;
          r.result = 0;
          return true;
        });
  }
};

// Simulated time against the wall, by the time mode (options.hpp): at a real-time factor,
// as fast as the bridge goes, or lockstep on the setpoint stream. Callbacks run here.
class Pacer {
 public:
  Pacer(const ros_bridge::BridgeOptions& o, ros::CallbackQueue& q) : o_(o), queue_(q) {}
  void pace(std::uint64_t t_us, const Requests& r) {
    const bool streaming =
        o_.time == ros_bridge::TimeMode::Lockstep && r.setpoints + r.refused > 0 && t_us <= r.last_t_us + kStreamUs;
    if (streaming) {  // real time restarts from here when the stream stops
      anchor_wall_ = std::chrono::steady_clock::now();
      anchor_t_us_ = t_us;
    } else if (o_.time != ros_bridge::TimeMode::Fast) {
      std::this_thread::sleep_until(
          anchor_wall_ + std::chrono::microseconds(static_cast<std::int64_t>((t_us - anchor_t_us_) / o_.rtf)));
    }
    queue_.callAvailable();
    if (!streaming || t_us < allowed_us_) return;
    // The setpoint that buys the next period may already have come (callbacks ran above).
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(o_.lockstep_wait_s);
    while (r.setpoints + r.refused == granted_ && std::chrono::steady_clock::now() < give_up && ros::ok())
      queue_.callAvailable(ros::WallDuration(0.0005));
    granted_ = r.setpoints + r.refused;
    allowed_us_ = t_us + static_cast<std::uint64_t>(1e6 / o_.setpoint_hz);
  }
  double reached(std::uint64_t t_us) const {  // the real-time factor so far
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
    return wall > 0.0 ? 1e-6 * static_cast<double>(t_us) / wall : 0.0;
  }

 private:
  static constexpr std::uint64_t kStreamUs = 500000;  // PX4's COM_OF_LOSS_T: a stream, or none
  ros_bridge::BridgeOptions o_;
  ros::CallbackQueue& queue_;
  const std::chrono::steady_clock::time_point wall0_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point anchor_wall_ = wall0_;
  std::uint64_t anchor_t_us_ = 0, allowed_us_ = 0;
  std::uint64_t granted_ = 0;  // the setpoints counted when the last period was granted
};

std::string runFile(const char* name) {  // in the run folder (ADIT_RUN_DIR), else here
  const char* dir = std::getenv("ADIT_RUN_DIR");
  return std::string(dir != nullptr && *dir != '\0' ? dir : ".") + "/" + name;
}

// The master: with a stack to launch, our own on a free port (each run its own); else the one
// at $ROS_MASTER_URI, or our own there when none answers. Before ros::init, which reads the URI.
void startMaster(const ros_bridge::BridgeOptions& o, ros_bridge::OwnedProcess& own) {
  if (!o.launch.empty()) {
    const int port = ros_bridge::freeLocalPort();
    if (port == 0) throw protocol::ProtocolError("no free local port for the run's roscore");
    ::setenv("ROS_MASTER_URI", ("http://127.0.0.1:" + std::to_string(port)).c_str(), 1);
    own.start("exec roscore -p " + std::to_string(port), runFile("roscore.log"));
    std::fprintf(stderr, "adit-ros: started the run's own roscore on port %d\n", port);
  }
}

void connectMaster(ros_bridge::OwnedProcess& own) {
  for (int i = 0; !ros::master::check(); ++i) {
    if (i == 0 && !own.started()) {
      const int port = ros_bridge::localMasterPort(ros::master::getURI());
      if (port == 0)
        throw protocol::ProtocolError("no ROS master answers at " + ros::master::getURI() +
                                      ", and it is not on this machine, so adit-ros cannot start one there");
      own.start("exec roscore -p " + std::to_string(port), runFile("roscore.log"));
      std::fprintf(stderr, "adit-ros: no ROS master at %s: started roscore there\n", ros::master::getURI().c_str());
    }
    if (i == 300) throw protocol::ProtocolError("no ROS master at " + ros::master::getURI() + " after 30 s");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

autonomy::ClientHello helloFor(const autonomy::CompanionConfig& config, const ros_bridge::BridgeOptions& options,
                               const std::string& address) {
  autonomy::ClientHello hello;
  hello.name = "adit-ros (" + ros_bridge::describe(options) + ")";  // at most 64 characters
  hello.rate_hz = 100;                                              // PX4's position loop
  hello.depth_every_nth = config.depth.enabled ? 1 : 0;             // the driver publishes every frame
  hello.rgb_every_nth = config.rgb.enabled ? 1 : 0;
  hello.shared_images = address.rfind("unix:", 0) == 0;
  return hello;
}

// This exchange's answer: what PX4's rules make of the node's requests, the stack's states
// (at most the protocol's per action; the rest go with the next), and about once a second
// of simulated time the bridge's figures for report.json (the latest wins).
autonomy::CompanionOutput actionFor(const autonomy::CompanionInput& step, ros_bridge::Px4Modes& modes,
                                    Requests& requests, const Pacer& pacer, std::uint64_t& next_report_us) {
  autonomy::CompanionOutput action = modes.step(step);
  std::vector<std::string>& states = requests.states_entered;
  const auto n = static_cast<std::ptrdiff_t>(std::min<std::size_t>(states.size(), protocol::kMaxStatesPerAction));
  action.states_entered.assign(states.begin(), states.begin() + n);
  states.erase(states.begin(), states.begin() + n);
  if (step.t_us >= next_report_us || action.finished) {
    next_report_us = step.t_us + 1000000;
    action.values = {{"ros.rtf_reached", pacer.reached(step.t_us)},
                     {"ros.setpoints", static_cast<double>(requests.setpoints)},
                     {"ros.setpoints_dropped", static_cast<double>(requests.refused)}};
  }
  return action;
}

}  // namespace

int main(int argc, char** argv) {
  ros_bridge::BridgeOptions options;
  try {
    options = ros_bridge::readOptions([](const char* name) { return std::getenv(name); });
  } catch (const ros_bridge::BadOption& e) {
    std::fprintf(stderr, "adit-ros: %s (docs/ros.md, Time)\n", e.what());
    return 2;
  }
  if (argc == 2 && std::string(argv[1]) == "--check-settings") return 0;  // adit run --ros asks first
  const char* address = std::getenv("ADIT_COMPANION");
  if (address == nullptr || *address == '\0') {
    std::fprintf(stderr, "usage: ADIT_COMPANION=unix:PATH adit-ros (adit run --ros starts it; see docs/ros.md)\n");
    return 2;
  }
  ros_bridge::OwnedProcess own_master;       // outlive the node: stopped after ros::shutdown,
  ros_bridge::OwnedProcess stack;            // the stack before the master
  std::optional<protocol::Channel> channel;  // closed after an error is told (adit quotes it)
  try {
    startMaster(options, own_master);
    ros::init(argc, argv, "adit_bridge", ros::init_options::NoSigintHandler);
    connectMaster(own_master);
    ros::param::set("/use_sim_time", true);
    ros::NodeHandle nh;
    ros::CallbackQueue queue;
    nh.setCallbackQueue(&queue);

    channel.emplace(protocol::connectTo(address));
    protocol::Channel& ch = *channel;
    ch.setSpin(protocol::kLockstepSpinUs);
    companion::ToClient in;
    companion::ToAdit out;
    const autonomy::CompanionConfig config = protocol::receiveHello(ch, in, "adit-ros");
    ros_bridge::Publisher publisher(nh, config, options);
    if (!options.launch.empty()) {  // the stack, now that the master, sim time and the topics are up
      stack.start(options.launch, runFile("ros_stack.log"));
      std::fprintf(stderr, "adit-ros: started the stack: %s (its output: ros_stack.log)\n", options.launch.c_str());
    }
    protocol::encodeClientHello(helloFor(config, options, address), out);
    ch.send(out);

    ros_bridge::Px4Modes modes;
    autonomy::CompanionInput step;
    Requests requests(nh, modes, step);
    Pacer pacer(options, queue);
    protocol::SharedImages images;
    std::uint64_t next_report_us = 0;
    while (protocol::receiveStep(ch, in, step, images)) {
      // A launched stack that fails ends the run (one that finishes its task and exits 0 may).
      if (const std::optional<int> rc = stack.exited(); rc && *rc != 0)
        throw protocol::ProtocolError("the stack (ADIT_ROS_LAUNCH) exited with status " + std::to_string(*rc) +
                                      "; its output is in ros_stack.log");
      publisher.step(step, modes);
      pacer.pace(step.t_us, requests);
      protocol::encodeAction(actionFor(step, modes, requests, pacer, next_report_us), out);
      ch.send(out);
    }
    // The last state (landed, disarmed) is on its way: give roscpp a moment to deliver it.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    stack.stop();
    ros::shutdown();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adit-ros: %s\n", e.what());
    return 1;
  }
}
