#pragma once
// How adit-ros runs, from its environment (adit run --ros passes the caller's on):
//   ADIT_ROS_TIME      realtime (default) | fast | lockstep
//   ADIT_ROS_RTF       the real-time factor, > 0 (default 1: an unknown stack assumes real time)
//   ADIT_ROS_SETPOINT_HZ  lockstep's setpoint rate: while setpoints stream (one came in the
//                      last 0.5 s of simulated time), each buys 1/rate s of simulated time;
//                      when none stream (the stack starting, done, or its stream lost, which
//                      PX4's offboard-loss rules act on), time runs at ADIT_ROS_RTF (default 20,
//                      the rate of PX4's offboard examples)
//   ADIT_ROS_LOCKSTEP_WAIT_S  lockstep: how long (wall) to wait for the next setpoint before
//                      time moves on a period anyway (default 1)
//   ADIT_ROS_POINTS    1: also publish /camera/depth/color/points (default 0)
//   ADIT_ROS_LAUNCH    a command that starts the stack (`roslaunch my_pkg stack.launch`): the
//                      bridge then starts its own roscore on a free port, runs the command
//                      with ROS_MASTER_URI set to it once /use_sim_time is set, and stops
//                      both at the end, so each run of a matrix or a sweep has its own stack
//                      and master (default: none; the stack is already running)
// Pure: tests/ros/options_test.cpp. A bad value is a BadOption naming the variable.
#include <functional>
#include <stdexcept>
#include <string>

namespace adit::ros_bridge {

enum class TimeMode { RealTime, Fast, Lockstep };

struct BridgeOptions {
  TimeMode time = TimeMode::RealTime;
  double rtf = 1.0;
  double setpoint_hz = 20.0;
  double lockstep_wait_s = 1.0;
  bool points = false;
  std::string launch;
};

struct BadOption : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `env` returns a variable's value or nullptr (std::getenv in the bridge).
BridgeOptions readOptions(const std::function<const char*(const char*)>& env);

// For the report's companion name (at most 64 characters in all): "real time x1", "as fast
// as possible", "lockstep 20 Hz, else real time x1".
std::string describe(const BridgeOptions& o);

}  // namespace adit::ros_bridge
