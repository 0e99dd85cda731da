#include "cli/workers.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace adit {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

struct Running {
  pid_t pid;
  std::size_t index;
  std::chrono::steady_clock::time_point start;
  bool killed_for_time = false;
};

// Starts the job in a process of its own group (Ctrl-C on the terminal reaches the pool, which
// decides, and a timed-out job's children go with it). The child dies with its parent
// (PR_SET_PDEATHSIG, and a check that the parent is still the one that forked it) and
// carries an alarm past its timeout. -1 with err set when it could not start.
pid_t spawnOnce(const Job& j, const std::vector<char*>& argv, int& err) {
  int pipefd[2];
  if (::pipe2(pipefd, O_CLOEXEC) != 0) {
    err = errno;
    return -1;
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    err = errno;
    ::close(pipefd[0]);
    ::close(pipefd[1]);
    return -1;
  }
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before the line above
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int log = ::open(j.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int e = 0;
    if (log < 0 || ::dup2(log, STDOUT_FILENO) < 0 || ::dup2(log, STDERR_FILENO) < 0) e = errno;
    if (log > STDERR_FILENO) ::close(log);
    if (e == 0) {
      if (j.timeout_s > 0) ::alarm(static_cast<unsigned>(std::min(j.timeout_s, 1e8)) + 5);
      ::execv(argv[0], argv.data());
      e = errno;
    }
    (void)!::write(pipefd[1], &e, sizeof e);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: a kill of the group may come before the child's own call
  ::close(pipefd[1]);
  int child_err = 0;
  ssize_t n;
  do n = ::read(pipefd[0], &child_err, sizeof child_err);
  while (n < 0 && errno == EINTR);
  ::close(pipefd[0]);
  if (n == static_cast<ssize_t>(sizeof child_err)) {  // exec failed: the child told why
    ::waitpid(pid, nullptr, 0);
    err = child_err;
    return -1;
  }
  return pid;
}

pid_t spawn(const Job& j, std::string& error) {
  std::vector<char*> argv;
  for (const std::string& a : j.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  int err = 0;
  pid_t pid = spawnOnce(j, argv, err);
  // The binary may be mid-rebuild (not yet executable, or busy): try again for a few seconds.
  for (int attempt = 0; attempt < 20 && pid < 0 && (err == EACCES || err == ETXTBSY || err == ENOENT); ++attempt) {
    ::usleep(250000);
    pid = spawnOnce(j, argv, err);
  }
  if (pid < 0) error = std::string("cannot start ") + argv[0] + ": " + std::strerror(err);
  return pid;
}

// Restores the signal handlers on every way out; on an exception from on_done, kills and
// reaps the running jobs first, so none is left behind.
struct Guard {
  std::vector<Running>& running;
  const std::function<void(std::size_t, const JobResult&)>& on_done;
  struct sigaction old_int {
  }, old_term{}, old_hup{};
  Guard(std::vector<Running>& r, const std::function<void(std::size_t, const JobResult&)>& d)
      : running(r), on_done(d) {
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    sigaction(SIGHUP, &sa, &old_hup);
  }
  void deliver(std::size_t index, const JobResult& res) {
    try {
      on_done(index, res);
    } catch (...) {
      for (const Running& r : running) ::kill(-r.pid, SIGKILL);
      for (const Running& r : running) ::waitpid(r.pid, nullptr, 0);
      running.clear();
      throw;
    }
  }
  ~Guard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    sigaction(SIGHUP, &old_hup, nullptr);
  }
};

}  // namespace

std::string selfExecutable() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find the adit executable (/proc/self/exe)");
  buf[n] = '\0';
  return buf;
}

bool runJobs(const std::vector<Job>& jobs, int max_parallel,
             const std::function<void(std::size_t, const JobResult&)>& on_done,
             const std::function<bool()>& stop_launching) {
  g_stop = 0;
  std::vector<Running> running;
  Guard guard(running, on_done);
  std::size_t next = 0;
  const int parallel = std::max(1, max_parallel);
  bool stopped = false;
  while ((next < jobs.size() && !g_stop && !stopped) || !running.empty()) {
    while (!g_stop && !stopped && next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      if (stop_launching && stop_launching()) {
        stopped = true;
        break;
      }
      std::string error;
      const pid_t pid = spawn(jobs[next], error);
      if (pid < 0) {
        JobResult res;
        res.spawn_error = error;
        guard.deliver(next++, res);
        continue;
      }
      running.push_back({pid, next, std::chrono::steady_clock::now()});
      ++next;
    }
    // Reap whatever has finished; enforce time limits; pass on a Ctrl-C.
    bool reaped = false;
    for (std::size_t i = 0; i < running.size();) {
      Running& r = running[i];
      int status = 0;
      const pid_t w = ::waitpid(r.pid, &status, WNOHANG);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
      if (w == r.pid) {
        JobResult res;
        res.started = true;
        res.wall_s = wall;
        if (WIFEXITED(status)) res.exit_code = WEXITSTATUS(status);
        if (WIFSIGNALED(status)) res.signal = WTERMSIG(status);
        res.timed_out = r.killed_for_time;
        res.interrupted = g_stop && !r.killed_for_time && res.signal != 0;
        const std::size_t index = r.index;
        running.erase(running.begin() + static_cast<long>(i));
        guard.deliver(index, res);
        reaped = true;
        continue;
      }
      const double limit = jobs[r.index].timeout_s;
      if (limit > 0 && wall > limit && !r.killed_for_time) {
        ::kill(-r.pid, SIGKILL);
        r.killed_for_time = true;
      }
      if (g_stop) ::kill(-r.pid, SIGTERM);
      ++i;
    }
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (std::size_t i = next; i < jobs.size(); ++i) {
    JobResult res;
    res.interrupted = g_stop != 0;
    guard.deliver(i, res);
  }
  return g_stop == 0;
}

}  // namespace adit
