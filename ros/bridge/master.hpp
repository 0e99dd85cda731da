#pragma once
// The ROS side's processes the bridge may own: the ROS master (the one at $ROS_MASTER_URI, or,
// when none answers there and the URI names this machine, `roscore -p PORT` started by the
// bridge), and the stack itself (ADIT_ROS_LAUNCH: a command the bridge starts once the master
// is up, with the master's URI and use_sim_time set, as a matrix or sweep run needs). Each
// runs in its own process group with its output in the run folder and is stopped when the
// bridge ends.
#include <sys/types.h>

#include <optional>
#include <string>

namespace adit::ros_bridge {

class OwnedProcess {
 public:
  OwnedProcess() = default;
  OwnedProcess(const OwnedProcess&) = delete;
  OwnedProcess& operator=(const OwnedProcess&) = delete;
  ~OwnedProcess() { stop(); }

  // /bin/sh -c command, in a process group of its own, stdout and stderr to log_path; it dies
  // with the bridge (PR_SET_PDEATHSIG). Throws std::runtime_error when it cannot start.
  void start(const std::string& command, const std::string& log_path);
  // SIGINT to the group (roslaunch and roscore shut their nodes down on it), SIGKILL after
  // 10 s; waits for it.
  void stop();
  bool started() const { return pid_ > 0; }
  // Once it has exited: its exit status (128 + the signal's number when a signal ended it).
  std::optional<int> exited();

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// The port of a master URI on this machine (localhost, 127.x, ::1 or this host's name), or 0.
int localMasterPort(const std::string& uri);
// A TCP port free on 127.0.0.1 now (for a run's own master), or 0.
int freeLocalPort();

}  // namespace adit::ros_bridge
