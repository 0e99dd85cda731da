#include "cli/commands.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#ifdef ADIT_HAS_BAG
#include "bag/bag_recorder.hpp"
#endif
#include "cli/flags.hpp"
#include "cli/matrix.hpp"
#include "sim/mission.hpp"
#include "sim/companion.hpp"
#include "sim/mission_check.hpp"
#include "cli/plot.hpp"
#include "cli/sweep.hpp"
#include "cli/workers.hpp"
#include "sim/durable.hpp"
#include "sim/report.hpp"
#include "engine/errors.hpp"
#include "engine/mesh.hpp"
#include "engine/world.hpp"
#include "engine/state_hash.hpp"
#include "scripting/scenario_def.hpp"
#include "scripting/table_reader.hpp"

namespace adit {
namespace {

// `PROGRAM --check-settings`: what it prints on stderr when it refuses its settings (exit
// status 2), else "" (adit-ros checks its ADIT_ROS_* variables so).
std::string refusedSettings(const std::string& program) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return "";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], STDERR_FILENO);
    ::execl(program.c_str(), program.c_str(), "--check-settings", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string text;
  char buf[512];
  for (ssize_t n; pid > 0 && (n = ::read(fds[0], buf, sizeof buf)) > 0 && text.size() < 4096;) text.append(buf, n);
  ::close(fds[0]);
  int status = 0;
  if (pid < 0 || ::waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 2) return "";
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text.empty() ? program + " refused its settings" : text;
}

const char* const kUsage =
    "usage:\n"
    "  adit run SCENARIO.lua [--seed N] [--set key=value]... [--proposal FILE] [--out DIR] [--quiet]\n"
    "                        [--video FILE.mp4] [--video-size WxH] [--plot] [--bag FILE.bag]\n"
    "                        [--onboard-process | --connect | --ros] [--ground-truth]\n"
    "  adit check SCENARIO.lua [--seed N] [--set key=value]... [--proposal FILE]\n"
    "  adit matrix SCENARIO.lua... [--jobs N] [--out DIR] [--junit FILE] [--seed N | --seeds A..B] [--timeout S]\n"
    "                              [--set key=value]... [--plot] [--onboard-process | --ros]\n"
    "  adit sweep SCENARIO.lua [--runs N] [--seed BASE] [--jobs N] [--out DIR] [--timeout S]\n"
    "                          [--shard I/N] [--sprt p0,p1] [--set key=value]... [--no-plots] [--ros]\n"
    "  adit sweep SCENARIO.lua --method ce --event \"separation < 0.5\" [--runs N] [--final-runs N]\n"
    "                          [--stages N] [--rho R] [--seed BASE] [--jobs N] [--out DIR] [--set key=value]...\n"
    "  adit merge SHARD_DIR... --out DIR [--no-plots]\n"
    "  adit falsify SCENARIO.lua --event \"separation < 0.5\" [--budget N] [--runs N] [--random]\n"
    "                            [--seed BASE] [--jobs N] [--out DIR] [--set key=value]...\n"
    "\n"
    "  adit --version\n"
    "\n"
    "exit codes: 0 every expectation held, 1 an expectation failed, 2 bad input, 3 internal error,\n"
    "            4 the OS refused a read or a write (disk full, permissions: the message says which),\n"
    "            130 interrupted (run the same command again to resume)\n";

struct Args {
  std::string scenario;
  std::uint64_t seed = 1;
  Overrides sets;
  std::shared_ptr<const Proposal> proposal;  // --proposal: draw the parameters from it
  std::string out;
  bool quiet = false;
  bool plot = false;
  std::string video, bag;
  int video_w = 1280, video_h = 720;
  bool onboard_process = false, connect = false, ros = false, ground_truth = false;
};

void parseSize(const std::string& s, int& w, int& h) {
  const auto x = s.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument("no x");
    std::size_t a = 0, b = 0;
    w = std::stoi(s.substr(0, x), &a);
    h = std::stoi(s.substr(x + 1), &b);
    if (a != x || b != s.size() - x - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw InputError("--video-size " + s + ": expected WIDTHxHEIGHT, e.g. 1280x720");
  }
  if (w < 64 || h < 64 || w > 3840 || h > 2160 || w % 2 || h % 2)
    throw InputError("--video-size " + s + ": width and height must be even, 64..3840 x 64..2160");
}

// A --proposal path that this draw of the scenario does not draw steers nothing: a typo, or
// a value drawn only in some draws (a proposal fitted by a sweep may name those).
void warnUndrawnProposalPaths(const ScenarioDef& def) {
  if (!def.proposal) return;
  for (const auto& [path, d] : def.proposal->draws) {
    bool drawn = false;
    for (const DrawRecord& r : def.draw_records) drawn = drawn || r.path == path;
    if (!drawn)
      std::fprintf(stderr, "adit: warning: --proposal names '%s', which this draw of %s does not draw\n", path.c_str(),
                   def.file.c_str());
  }
}

// One scenario file and the flags of `run` (or `check`: only --seed and --set).
Args parseArgs(const std::vector<std::string>& a, bool allow_run_flags) {
  const Flags f = allow_run_flags
                      ? Flags(a, {"--seed", "--set", "--proposal", "--out", "--video", "--video-size", "--bag"},
                              {"--quiet", "--plot", "--onboard-process", "--connect", "--ros", "--ground-truth"})
                      : Flags(a, {"--seed", "--set", "--proposal"}, {});
  if (f.positional().empty()) throw InputError("no scenario file given");
  if (f.positional().size() > 1)
    throw InputError("unexpected argument '" + f.positional()[1] + "' (one scenario per run)");
  Args out;
  out.scenario = f.positional().front();
  out.seed = f.seed();
  out.sets = f.sets();
  if (f.has("--proposal")) out.proposal = std::make_shared<const Proposal>(readProposal(f.text("--proposal")));
  out.out = f.text("--out");
  out.quiet = f.has("--quiet");
  out.plot = f.has("--plot");
  out.video = f.text("--video");
  if (f.has("--video") && (out.video.size() < 5 || out.video.substr(out.video.size() - 4) != ".mp4"))
    throw InputError("--video " + out.video + ": the file name must end in .mp4");
  if (f.has("--video-size")) parseSize(f.text("--video-size"), out.video_w, out.video_h);
  out.bag = f.text("--bag");
  if (f.has("--bag") && (out.bag.size() < 5 || out.bag.substr(out.bag.size() - 4) != ".bag"))
    throw InputError("--bag " + out.bag + ": the file name must end in .bag");
#ifndef ADIT_HAS_BAG
  if (f.has("--bag"))
    throw InputError(
        "--bag: this adit is built without ROS 1's librosbag (tools/install-deps.sh installs it; "
        "then build again)");
#endif
  out.onboard_process = f.has("--onboard-process");
  out.connect = f.has("--connect");
  out.ros = f.has("--ros");
  if (int{out.onboard_process} + int{out.connect} + int{out.ros} > 1)  // each says who flies
    throw InputError("--onboard-process, --connect and --ros each say who flies the autonomy steps: give one");
  out.ground_truth = f.has("--ground-truth");
  if (out.ground_truth && !out.onboard_process && !out.connect && !out.ros)
    throw InputError("--ground-truth is for the companion process of --ros, --connect or --onboard-process");
  return out;
}

// "wind=2.3, speed=0.4": the run's parameters, for titles.
std::string parameterLabel(const ScenarioDef& def) {
  std::string s;
  for (const auto& [k, v] : def.parameters) s += (s.empty() ? "" : ", ") + k + "=" + v;
  return s;
}

void printMeshFacts(const char* what, const std::string& file, const MeshFrame& frame) {
  const MeshFileFacts f = meshFileFacts(file);
  const TriangleMesh m = loadMeshFile(file, frame);
  Eigen::Vector3d lo = m.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d size = hi - lo;
  const bool told = frame.up != MeshUp::File;
  std::printf("  %s %s: %zu triangles; up %s (%s); unit %g m; %.2f x %.2f x %.2f m (x, y, z) before yaw\n", what,
              file.c_str(), f.triangles, meshUpName(told ? frame.up : f.up),
              told ? "the scenario's up =" : f.up_from.c_str(), f.metres_per_unit, size.x(), size.y(), size.z());
}

void printExpectations(const RunResult& r) {
  for (const auto& e : r.expectations)
    std::printf("  %s %-44s expected %s; got %s\n", e.passed ? "ok  " : "FAIL", e.name.c_str(), e.expected.c_str(),
                e.actual.c_str());
}

// Who flies the autonomy steps, from the flags: adit-onboard or adit-ros (built next to adit)
// as the companion process, or a client started by hand; and whether it sees the truth.
void setCompanion(const Args& a, RunOptions& opt) {
  if (a.onboard_process) {  // adit-onboard is built next to adit
    opt.onboard_process = (std::filesystem::path(selfExecutable()).parent_path() / "adit-onboard").string();
    if (::access(opt.onboard_process.c_str(), X_OK) != 0)
      throw InputError("--onboard-process: " + opt.onboard_process + " is missing (it is built with adit)");
  }
  if (a.ros) {  // adit-ros too, where Debian's ROS packages are installed
    opt.onboard_process = (std::filesystem::path(selfExecutable()).parent_path() / "adit-ros").string();
    if (::access(opt.onboard_process.c_str(), X_OK) != 0)
      throw InputError("--ros: " + opt.onboard_process +
                       " is missing (it is built where Debian's ROS 1 packages are: tools/install-deps.sh)");
    // Its settings (ADIT_ROS_* in the environment) are input: a bad one is refused before the run.
    if (const std::string bad = refusedSettings(opt.onboard_process); !bad.empty()) throw InputError("--ros: " + bad);
  }
  opt.ground_truth = a.ground_truth;
  if (a.connect)
    opt.connect = [](const std::string& address) {
      std::fprintf(stderr, "[adit] waiting for a client: start it with ADIT_COMPANION=%s\n", address.c_str());
      std::fflush(stderr);
    };
}

}  // namespace

int runCommand(const std::vector<std::string>& argv) {
  const Args a = parseArgs(argv, true);
  const ScenarioDef def = loadScenario(a.scenario, a.sets, a.seed, LuaBudget{}, a.proposal);
  warnUndrawnProposalPaths(def);
  checkTableMetrics(def);
  const std::string out = a.out.empty() ? "runs/" + def.name + "-" + std::to_string(a.seed) : a.out;
  RunOptions opt;
  opt.seed = a.seed;
  opt.video_path = a.video;
  opt.video_width = a.video_w;
  opt.video_height = a.video_h;
  makeFolder(out, "--out");
  const FolderLock lock(out, "adit run");
  clearRunFiles(out);  // a killed run leaves no report, never an earlier run's
  opt.map_path = out + "/map.bt";
  opt.run_dir = out;
  setCompanion(a, opt);
  const bool tty = isatty(STDERR_FILENO) != 0;
  if (!a.quiet) {
    opt.progress_every_s = tty ? 0.5 : 10.0;
    opt.progress = [tty](double t, double dur, double wall) {
      std::fprintf(stderr, "%s[adit] sim %.1f / %.1f s (%3.0f%%)  RTF %.0f%s", tty ? "\r" : "", t, dur, 100.0 * t / dur,
                   t / wall, tty ? "   " : "\n");
      std::fflush(stderr);
    };
  }
#ifdef ADIT_HAS_BAG
  std::unique_ptr<BagRecorder> bag;
  if (!a.bag.empty()) {
    bag = std::make_unique<BagRecorder>(a.bag, def, a.seed);
    opt.observer = [&bag](const TickView& v) { bag->observe(v); };
  }
#endif
  const RunResult r = runScenario(def, opt);
  if (!a.quiet && tty && r.wall_time_s > opt.progress_every_s) std::fprintf(stderr, "\r%60s\r", "");
  writeRunFiles(out, def, a.seed, r);
  bool plotted = false;
  if (a.plot) {
    PlotPanel p;
    p.title = def.name + (def.parameters.empty() ? "" : " [" + parameterLabel(def) + "]");
    for (std::size_t i = 0; i < r.trajectory.size(); i += 10) p.path_W.push_back(r.trajectory[i].p_WB_true);
    if (!r.trajectory.empty()) p.path_W.push_back(r.trajectory.back().p_WB_true);
    plotted = plotTrajectories(
        out + "/trajectory.png",
        def.name + ", seed " + std::to_string(a.seed) + ", " + (def.plot.view == "side" ? "side view" : "top view"),
        def.plot.view, {p}, out, "adit run");
  }
  if (!a.quiet) {
    std::printf("%s (seed %llu): %s after %.2f s simulated in %.2f s wall (RTF %.0f): %s\n", def.name.c_str(),
                static_cast<unsigned long long>(a.seed),
                r.verdict == Verdict::Pass   ? "PASS"
                : r.verdict == Verdict::Fail ? "FAIL"
                                             : "ERROR",
                r.sim_time_s, r.wall_time_s, r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0,
                r.end_reason.c_str());
    printExpectations(r);
    std::printf("state_hash %s\nreport: %s/report.json\n", hashHex(r.state_hash).c_str(), out.c_str());
    if (r.map_frames > 0) std::printf("map: %s/map.bt (%d depth frames)\n", out.c_str(), r.map_frames);
    if (r.video_frames > 0) std::printf("video: %s (%d frames)\n", a.video.c_str(), r.video_frames);
#ifdef ADIT_HAS_BAG
    if (bag) std::printf("bag: %s (%llu messages)\n", a.bag.c_str(), static_cast<unsigned long long>(bag->messages()));
#endif
    if (plotted) std::printf("plot: %s/trajectory.png\n", out.c_str());
  }
  if (r.input_error) {
    std::fprintf(stderr, "adit: error: %s\n", r.end_reason.c_str());
    return 2;
  }
#ifdef ADIT_HAS_BAG
  if (bag && !bag->failed().empty()) {  // the run's own files are written; the bag is not whole
    std::fprintf(stderr, "adit: I/O error: %s; the run's report is in %s\n", bag->failed().c_str(), out.c_str());
    return kExitIo;
  }
#endif
  if (r.verdict == Verdict::Error) {
    std::fprintf(stderr, "adit: run ended in error: %s\n", r.end_reason.c_str());
    return 3;
  }
  return r.verdict == Verdict::Pass ? 0 : 1;
}

int checkCommand(const std::vector<std::string>& argv) {
  const Args a = parseArgs(argv, false);
  const ScenarioDef def = loadScenario(a.scenario, a.sets, a.seed, LuaBudget{}, a.proposal);
  warnUndrawnProposalPaths(def);
  checkTableMetrics(def);
  std::unique_ptr<World> world;
  try {  // the start, the paths of people and forklifts, props, fans, the meshes
    world = std::make_unique<World>(def.world, a.seed);
  } catch (const InputError& e) {
    throw InputError(withLocation(def, e.what()));
  }
  checkMissionOpening(def, *world);  // the lines of the steps fixed at load time
  checkClient(def);                  // the companion client's program is there
  std::printf("%s: ok\n  scenario %s, %.1f s, vehicle %s (%.0f g)\n", a.scenario.c_str(), def.name.c_str(),
              def.duration_s, def.world.drone.vehicle.name.c_str(), def.world.drone.vehicle.mass_kg * 1000.0);
  std::printf("  world: %s, %zu props, %zu people, %zu forklifts, %zu fans\n",
              def.world.tunnel ? "tunnel" : "open floor", def.world.props.size(), def.world.persons.size(),
              def.world.forklifts.size(), def.world.fans.size());
  std::printf("  mission: %zu steps made while loading; %zu expectations\n", def.mission.size(), def.expects.size());
  for (const MissionStepDef& m : def.mission) std::printf("    %-10s %s\n", stepName(m.kind), m.where.c_str());
  // A file assimp reads only in part loads without complaint: the counts let the user see it;
  // the up axis, the unit and the placed size show a model lying on its side or 100x off.
  if (def.world.tunnel && !def.world.tunnel->mesh_file.empty())
    printMeshFacts("tunnel mesh", def.world.tunnel->mesh_file, def.world.tunnel->mesh_frame);
  for (const PropDef& p : def.world.props)
    if (p.shape == PropShape::Mesh) printMeshFacts("mesh", p.mesh_file, p.mesh_frame);
  for (const ExpectDef& e : def.expects) std::printf("  expect %s\n", e.name.c_str());
  for (const auto& [k, v] : def.parameters) std::printf("  param %s = %s\n", k.c_str(), v.c_str());
  if (!def.parameters.empty())
    std::printf("  (values for --seed %llu; draw %d: %d rejected by require())\n",
                static_cast<unsigned long long>(a.seed), def.draws, def.draws - 1);
  std::size_t combos = def.matrix.empty() ? 0 : 1;
  for (const auto& [axis, values] : def.matrix) {
    combos *= values.size();
    std::printf("  matrix %s:", axis.c_str());
    for (const auto& v : values) std::printf(" %s", v.c_str());
    std::printf("\n");
  }
  for (const auto& ex : def.matrix_exclude) {
    std::printf("  matrix exclude:");
    for (const auto& [k, v] : ex) std::printf(" %s=%s", k.c_str(), v.c_str());
    std::printf("\n");
  }
  if (combos > 0) std::printf("  matrix: %zu combinations, %zu after exclusions\n", combos, expandMatrix(def).size());
  if (!def.matrix_table.empty()) {
    std::printf("  matrix table:");
    for (const std::string& m : def.matrix_table) std::printf(" %s", m.c_str());
    std::printf("\n");
  }
  if (def.mocap.rate_hz > 0)
    std::printf("  mocap: %d Hz, %.4g m noise -> mocap.csv\n", def.mocap.rate_hz, def.mocap.noise_m);
  return 0;
}

int mainEntry(int argc, char** argv) {
  // A file size limit (ulimit -f) makes a write fail with EFBIG, reported as an I/O error,
  // instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      std::fputs(kUsage, args.empty() ? stderr : stdout);
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "--version" || args[0] == "version") {
      std::printf("adit %s (%s build)\n", ADIT_VERSION, ADIT_BUILD_TYPE);
      return 0;
    }
    const std::string cmd = args[0];
    args.erase(args.begin());
    for (const std::string& a : args)
      if (a == "--help" || a == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      }
    if (cmd == "run") return runCommand(args);
    if (cmd == "check") return checkCommand(args);
    if (cmd == "matrix") return matrixCommand(args);
    if (cmd == "sweep") return sweepCommand(args);
    if (cmd == "falsify") return falsifyCommand(args);
    if (cmd == "merge") return mergeCommand(args);
    throw InputError("unknown command '" + cmd + "'" + didYouMean(cmd, {"run", "check", "matrix", "sweep", "merge"}) +
                     "\n" + kUsage);
  } catch (const InputError& e) {
    std::fprintf(stderr, "adit: error: %s\n", e.what());
    return 2;
  } catch (const IoError& e) {
    std::fprintf(stderr, "adit: I/O error: %s\n", e.what());
    return kExitIo;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adit: internal error: %s\n", e.what());
    return 3;
  }
}

}  // namespace adit
