// Sweep throughput benchmark. Fixed workload: `adit sweep` of the sweep scenario
// (scenarios/tunnel_inspection_sweep.lua unless --scenario) for --runs N runs (default 20)
// with --jobs J workers (default 2), the way a user runs it, into a fresh folder, --repeat R
// times (default 1). Prints missions per hour (runs over the sweep's whole wall time: start-
// up, workers, the summary), the median wall time of one mission and the workers' share of
// the wall time, so the cost of the missions and of the sweep machinery around them show
// apart. The state_hash of every run is folded into one hash: a change that claims
// exactness leaves it as it is. --adit PATH times another adit binary (a baseline's build)
// on the same workload.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/state_hash.hpp"

namespace {

struct Options {
  std::string scenario = std::string(ADIT_SOURCE_DIR) + "/scenarios/tunnel_inspection_sweep.lua";
  std::string adit = ADIT_EXE;  // this build's; --adit times another (a baseline's) on the same workload
  int runs = 20, jobs = 2, repeat = 1;
};

int usage() {
  std::fprintf(stderr, "usage: bench_sweep [--runs N] [--jobs J] [--repeat R] [--scenario FILE.lua] [--adit PATH]\n");
  return 2;
}

bool positive(const char* s, int& out) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || v < 1 || v > 100000) return false;
  out = static_cast<int>(v);
  return true;
}

// Runs argv, its output to log; returns its exit status (-1 when it did not exit).
int run(const std::vector<std::string>& argv, const std::string& log) {
  std::fflush(nullptr);  // else the child's freopen writes what the parent had buffered a second time
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (std::freopen(log.c_str(), "w", stdout) == nullptr || dup2(fileno(stdout), 2) < 0) _exit(127);
    std::vector<char*> a;
    for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const bool more = i + 1 < argc;
    if (std::strcmp(argv[i], "--runs") == 0 && more) {
      if (!positive(argv[++i], o.runs)) return usage();
    } else if (std::strcmp(argv[i], "--jobs") == 0 && more) {
      if (!positive(argv[++i], o.jobs)) return usage();
    } else if (std::strcmp(argv[i], "--repeat") == 0 && more) {
      if (!positive(argv[++i], o.repeat)) return usage();
    } else if (std::strcmp(argv[i], "--scenario") == 0 && more) {
      o.scenario = argv[++i];
    } else if (std::strcmp(argv[i], "--adit") == 0 && more) {
      o.adit = argv[++i];
    } else {
      return usage();
    }
  }
  namespace fs = std::filesystem;
  char tmpl[] = "/tmp/bench_sweep.XXXXXX";
  if (mkdtemp(tmpl) == nullptr) {
    std::perror("bench_sweep: mkdtemp");
    return 1;
  }
  const fs::path root(tmpl);
  std::vector<double> per_hour, mission_s, busy;
  adit::StateHasher hashes;
  std::map<std::string, int> outcomes;
  for (int r = 0; r < o.repeat; ++r) {
    const fs::path out = root / ("sweep" + std::to_string(r));
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = run({o.adit, "sweep", o.scenario, "--runs", std::to_string(o.runs), "--jobs",
                        std::to_string(o.jobs), "--out", out.string(), "--no-plots"},
                       (root / ("sweep" + std::to_string(r) + ".log")).string());
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (rc != 0 && rc != 1) {  // 1: some runs failed their checks, which is a result, not an error
      std::fprintf(stderr, "bench_sweep: adit sweep exited %d; see %s/sweep%d.log\n", rc, root.c_str(), r);
      return 1;
    }
    std::ifstream lines(out / "runs.jsonl");
    std::vector<nlohmann::json> rows;
    for (std::string l; std::getline(lines, l);)
      if (!l.empty()) rows.push_back(nlohmann::json::parse(l));
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
    double sum = 0.0;
    std::vector<double> walls;
    for (const nlohmann::json& row : rows) {
      walls.push_back(row.value("wall_s", 0.0));
      sum += walls.back();
      if (r == 0) {
        hashes.add(row.value("state_hash", std::string()));
        ++outcomes[row.value("status", std::string("?"))];
      }
    }
    std::printf("sweep %d: %zu runs in %.1f s wall: %.0f missions per hour\n", r + 1, rows.size(), wall,
                3600.0 * static_cast<double>(rows.size()) / wall);
    per_hour.push_back(3600.0 * static_cast<double>(rows.size()) / wall);
    mission_s.push_back(median(walls));
    busy.push_back(sum / (wall * o.jobs));
  }
  std::printf("\n%s, %d runs, --jobs %d, %d sweep(s)\n", fs::path(o.scenario).filename().c_str(), o.runs, o.jobs,
              o.repeat);
  std::printf("missions per hour (median)   %.0f   (target >= 1200 with --jobs 2)\n", median(per_hour));
  std::printf("one mission's wall (median)  %.2f s\n", median(mission_s));
  std::printf("workers busy                 %.0f %% of jobs x wall\n", 100.0 * median(busy));
  std::printf("outcomes:");
  for (const auto& [status, n] : outcomes) std::printf(" %s %d", status.c_str(), n);
  std::printf("; state hashes fnv1a %s\n", adit::hashHex(hashes.value()).c_str());
  std::error_code ec;
  fs::remove_all(root, ec);
  return 0;
}
