#pragma once
// The ROS master: the bridge uses the one at $ROS_MASTER_URI, or, when none answers there and
// the URI names this machine, starts `roscore -p PORT` itself (its log in the run folder) and
// stops it when the bridge ends.
#include <sys/types.h>

#include <string>

namespace adit::ros_bridge {

class OwnMaster {
 public:
  OwnMaster() = default;
  OwnMaster(const OwnMaster&) = delete;
  OwnMaster& operator=(const OwnMaster&) = delete;
  ~OwnMaster();  // SIGINT to roscore's process group, then wait (SIGKILL after 10 s)

  // Starts roscore for `uri` (http://HOST:PORT/ with HOST this machine) with its output in
  // `log_path`; throws a std::runtime_error naming the URI when it cannot.
  void start(const std::string& uri, const std::string& log_path);
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
};

// The port of a master URI on this machine (localhost, 127.x, ::1 or this host's name), or 0.
int localMasterPort(const std::string& uri);

}  // namespace adit::ros_bridge
