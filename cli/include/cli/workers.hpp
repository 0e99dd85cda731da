#pragma once
// Runs `adit` subcommands in worker processes, at most `jobs` at once, each with a time
// limit and its output in a log file. A crash, hang or bad exit is the job's result, never
// the pool's end. Ctrl-C (SIGINT, SIGTERM or SIGHUP) stops launching and terminates the
// running jobs. Workers never outlive the pool: each dies with it (also on kill -9 of the
// pool) and each carries its own time limit (an alarm a few seconds past its timeout), so it
// ends even when the pool cannot kill it.
#include <functional>
#include <string>
#include <vector>

namespace adit {

struct Job {
  std::vector<std::string> argv;  // argv[0] is the program
  std::string log_path;           // stdout and stderr of the job
  double timeout_s = 0.0;         // 0: none
};

struct JobResult {
  int exit_code = -1;  // the job's exit code; -1 when it did not exit normally
  int signal = 0;      // the signal that ended it, if any
  bool timed_out = false;
  bool interrupted = false;  // stopped by Ctrl-C, or never started after it
  bool started = false;      // false: the pool stopped before this job, or it could not start
  std::string spawn_error;   // why it could not start (the program missing, out of processes)
  double wall_s = 0.0;
};

// Runs the jobs; on_done(index, result) is called in the order they finish (from this
// thread). Returns false when interrupted. When on_done throws, the running jobs are killed
// and reaped before the exception goes on.
// stop_launching, when given, is asked before each start: true ends the pool once the running
// jobs finish (the rest are reported as interrupted = false, exit_code = -1, never started).
bool runJobs(const std::vector<Job>& jobs, int max_parallel,
             const std::function<void(std::size_t, const JobResult&)>& on_done,
             const std::function<bool()>& stop_launching = {});

// This program's own path, for workers that run `adit run ...`.
std::string selfExecutable();

}  // namespace adit
