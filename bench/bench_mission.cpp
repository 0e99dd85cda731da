// The reference workload of DESIGN.md section 6 with the autonomy in the loop: the whole
// tunnel-inspection mission of scenarios/experiments/tunnel_inspection.lua (40 m tunnel with a dead end,
// two people, depth 320 x 240 at 30 Hz, OctoMap 0.1 m, planner 30 Hz, EKF), seed 1, run
// --runs times (default 3). Prints the median real-time factor and the median breakdown of
// wall time (rendering, mapping, planning incl. people tracking, the rest: physics, control,
// estimator, sensors' other work, monitors), and the mission figures the closing notes quote.
// Depth frames nobody reads are not rendered; --render-all-depth renders them too (the
// state_hash printed per run must not change). --onboard-process also flies each run with
// the onboard stack in adit-onboard, through the companion protocol's socket, interleaved
// with the in-process runs, and prints both real-time factors and their ratio (the
// breakdown is the in-process runs').
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include <string>
#include <vector>

#include "sim/simulation.hpp"
#include "scripting/scenario_def.hpp"

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
// adit-onboard is built next to adit, one folder above bench/.
std::string onboardProgram() {
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  self[n > 0 ? n : 0] = '\0';
  return (std::filesystem::path(self).parent_path().parent_path() / "adit-onboard").string();
}

// The socket's cost: the medians' ratio, and the median and range of each pair's ratio.
void printProcessCost(const std::vector<double>& rtf, const std::vector<double>& rtf_process,
                      const std::vector<double>& pair_ratio) {
  std::printf(
      "  through adit-onboard        %.2f   (%.0f %% of in-process, median of the pairs %.0f %%, "
      "range %.0f-%.0f %%; target >= 80 %%)\n",
      median(rtf_process), 100.0 * median(rtf_process) / median(rtf), 100.0 * median(pair_ratio),
      100.0 * *std::min_element(pair_ratio.begin(), pair_ratio.end()),
      100.0 * *std::max_element(pair_ratio.begin(), pair_ratio.end()));
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  bool render_all = false, process = false;
  std::string file = std::string(ADIT_SOURCE_DIR) + "/scenarios/experiments/tunnel_inspection.lua";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--scenario") == 0 && i + 1 < argc)
      file = argv[++i];
    else if (std::strcmp(argv[i], "--onboard-process") == 0)
      process = true;
    else if (std::strcmp(argv[i], "--render-all-depth") == 0)
      render_all = true;
    else {
      std::fprintf(stderr,
                   "usage: bench_mission [--runs N] [--scenario FILE.lua] [--render-all-depth] [--onboard-process]\n");
      return 2;
    }
  }
  const adit::ScenarioDef def = adit::loadScenario(file, {}, 1);
  std::vector<double> rtf_process, pair_ratio;  // pair_ratio: each process run over its in-process twin
  const std::string onboard = process ? onboardProgram() : "";
  std::vector<double> rtf, wall, render, map, plan, rest, tick_med, tick_max, rrt_med, map_frame_ms;
  adit::RunResult last;
  for (int i = 0; i < runs; ++i) {
    adit::RunOptions opt;
    opt.seed = 1;
    opt.render_all_depth = render_all;
    last = adit::runScenario(def, opt);
    rtf.push_back(last.sim_time_s / last.wall_time_s);
    wall.push_back(last.wall_time_s);
    render.push_back(last.sensors.render_s);
    map.push_back(last.map_s);
    plan.push_back(last.planner_s);
    rest.push_back(last.wall_time_s - last.sensors.render_s - last.map_s - last.planner_s);
    tick_med.push_back(last.planner.tickMedian_s() * 1e3);
    tick_max.push_back(last.planner.tickMax_s() * 1e3);
    rrt_med.push_back(last.planner.rrtMedian_s() * 1e3);
    map_frame_ms.push_back(last.map_frames > 0 ? 1e3 * last.map_s / last.map_frames : 0.0);
    std::printf("run %d: %s, %.1f s simulated in %.1f s wall, RTF %.2f, state_hash %016llx\n", i + 1,
                adit::verdictName(last.verdict), last.sim_time_s, last.wall_time_s, rtf.back(),
                static_cast<unsigned long long>(last.state_hash));
    if (process) {
      opt.onboard_process = onboard;
      const adit::RunResult p = adit::runScenario(def, opt);
      rtf_process.push_back(p.sim_time_s / p.wall_time_s);
      pair_ratio.push_back(rtf_process.back() / rtf.back());
      std::printf("run %d through adit-onboard: %s, RTF %.2f, state_hash %016llx%s\n", i + 1,
                  adit::verdictName(p.verdict), rtf_process.back(), static_cast<unsigned long long>(p.state_hash),
                  p.state_hash == last.state_hash ? " (the same)" : " (DIFFERENT)");
      if (p.state_hash != last.state_hash) return 1;
    }
  }
  const double w = median(wall);
  std::printf("\n%s, seed 1, %d run(s)\n", def.name.c_str(), runs);
  std::printf("real-time factor (median)   %.2f   (target >= 100)\n", median(rtf));
  if (process) printProcessCost(rtf, rtf_process, pair_ratio);
  std::printf("depth frames rendered        %d of %d%s, %d of them whole\n", last.sensors.depth_frames_rendered,
              last.sensors.depth_frames, render_all ? " (--render-all-depth)" : " (the ones the autonomy reads)",
              last.sensors.depth_frames_whole);
  std::printf("breakdown of %.1f s wall:\n", w);
  std::printf("  rendering (depth, detector)  %6.1f s  %4.1f %%\n", median(render), 100 * median(render) / w);
  std::printf("  mapping (OctoMap inserts)    %6.1f s  %4.1f %%   %.2f ms per inserted frame\n", median(map),
              100 * median(map) / w, median(map_frame_ms));
  std::printf(
      "  planning (FSM, RRT, tracker) %6.1f s  %4.1f %%   tick median %.3f ms, max %.1f ms; RRT median %.1f ms\n",
      median(plan), 100 * median(plan) / w, median(tick_med), median(tick_max), median(rrt_med));
  std::printf("  physics, control, rest       %6.1f s  %4.1f %%\n", median(rest), 100 * median(rest) / w);
  const adit::RunMetrics& m = last.metrics;
  std::printf(
      "mission: %.0f s, path %.1f m, min separation to people %.2f m, face coverage %.3f, landing error %.2f m\n",
      last.planner.mission_time_s, last.planner.path_length_m, m.min_separation_to_people_m.value_or(-1),
      m.face_coverage.value_or(-1), m.distance_from_start_at_land_m.value_or(-1));
  return 0;
}
