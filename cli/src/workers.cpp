#include "cli/workers.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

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

pid_t spawn(const Job& j) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, j.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // The worker gets its own process group: Ctrl-C on the terminal reaches the pool, which
  // decides, and a timed-out job's children go with it.
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<char*> argv;
  for (const std::string& a : j.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
  // The binary may be mid-rebuild (not yet executable, or busy): try again for a few seconds.
  for (int attempt = 0; attempt < 20 && (rc == EACCES || rc == ETXTBSY || rc == ENOENT); ++attempt) {
    ::usleep(250000);
    rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), environ);
  }
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error(std::string("cannot start ") + argv[0] + ": " + std::strerror(rc));
  return pid;
}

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
  struct sigaction sa {
  }, old_int{}, old_term{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  std::vector<Running> running;
  std::size_t next = 0;
  const int parallel = std::max(1, max_parallel);
  bool stopped = false;
  while ((next < jobs.size() && !g_stop && !stopped) || !running.empty()) {
    while (!g_stop && !stopped && next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      if (stop_launching && stop_launching()) {
        stopped = true;
        break;
      }
      running.push_back({spawn(jobs[next]), next, std::chrono::steady_clock::now()});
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
        on_done(index, res);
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
    on_done(i, res);
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  return g_stop == 0;
}

}  // namespace adit
