#include "master.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <regex>
#include <stdexcept>
#include <thread>

namespace adit::ros_bridge {

int localMasterPort(const std::string& uri) {
  static const std::regex re(R"(^http://(\[[^\]]+\]|[^:/]+):([0-9]{1,5})/?$)");
  std::smatch m;
  if (!std::regex_match(uri, m, re)) return 0;
  const std::string host = m[1];
  char self[256] = {};
  gethostname(self, sizeof self - 1);
  const bool local = host == "localhost" || host.rfind("127.", 0) == 0 || host == "[::1]" || host == self;
  const int port = std::atoi(m[2].str().c_str());
  return local && port > 0 && port < 65536 ? port : 0;
}

void OwnMaster::start(const std::string& uri, const std::string& log_path) {
  const int port = localMasterPort(uri);
  if (port == 0)
    throw std::runtime_error("no ROS master answers at " + uri +
                             ", and it is not on this machine, so adit-ros cannot start one there");
  const std::string p = std::to_string(port);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start roscore: fork failed");
  if (pid == 0) {
    setpgid(0, 0);  // its own group: stopped with rosmaster and rosout
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    execlp("roscore", "roscore", "-p", p.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  setpgid(pid, pid);
  pid_ = pid;
}

OwnMaster::~OwnMaster() {
  if (pid_ <= 0) return;
  kill(-pid_, SIGINT);
  for (int i = 0; i < 100; ++i) {
    if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  kill(-pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
}

}  // namespace adit::ros_bridge
