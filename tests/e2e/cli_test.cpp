// The `adit` command as a user runs it: exit codes, messages, report files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <nlohmann/json.hpp>

#include "../support/cli_shell.hpp"
#include "../support/temp_file.hpp"
#include "cli/sweep.hpp"

namespace {

using adit::test::jsonLines;
using adit::test::Result;
using adit::test::runAdit;
using adit::test::shell;

nlohmann::json report(const std::string& dir) { return nlohmann::json::parse(std::ifstream(dir + "/report.json")); }

const std::string kScenarios = std::string(ADIT_SOURCE_DIR) + "/scenarios/";

}  // namespace

TEST(Cli, HoverPassesAndWritesTheReportContract) {
  const std::string out = adit::test::tempDir("hover_run");
  const Result r = runAdit("run " + kScenarios + "hover.lua --seed 7 --out " + out);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("report: " + out + "/report.json"), std::string::npos) << r.out;
  const auto j = report(out);
  for (const char* k : {"scenario", "seed", "verdict", "sim_time_s", "wall_time_s", "real_time_factor", "state_hash",
                        "parameters", "expectations", "metrics"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"collisions", "min_separation_to_people_m", "mission_states", "battery_used_pct",
                        "distance_from_start_at_land_m", "max_drift_m"})
    EXPECT_TRUE(j["metrics"].contains(k)) << k;
  EXPECT_EQ(j["verdict"], "pass");
  EXPECT_EQ(j["seed"], 7);
  EXPECT_LT(j["metrics"]["max_drift_m"]["x"].get<double>(), 0.05);
  std::ifstream csv(out + "/trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,x_true,y_true,z_true", 0), 0u);
  EXPECT_EQ(header.substr(header.size() - 6), ",state");
  std::set<std::string> states;
  for (std::string line; std::getline(csv, line);) states.insert(line.substr(line.rfind(',') + 1));
  EXPECT_TRUE(states.count("Takeoff") && states.count("Hold") && states.count("Land")) << states.size();
}

TEST(Cli, RunWritesAMapThatOctomapsOwnToolReads) {
  const std::string out = adit::test::tempDir("map_run");
  ASSERT_EQ(runAdit("run " + kScenarios + "hover.lua --quiet --out " + out).code, 0);
  EXPECT_GT(report(out)["map"]["frames_inserted"].get<int>(), 10);
  // bt2vrml (octomap-tools) reads the binary tree and writes its occupied voxels.
  const Result r = shell("cd " + out + " && bt2vrml map.bt");
  EXPECT_EQ(r.code, 0) << r.out;
  const auto at = r.out.find("Finished writing ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_GT(std::stoi(r.out.substr(at + 17)), 100) << r.out;  // the floor under the hover
}

TEST(Cli, WallCrashExitsOneWithACollisionInTheReport) {
  const std::string out = adit::test::tempDir("wall_crash");
  const Result r = runAdit("run " + kScenarios + "wall_crash.lua --out " + out + " --quiet");
  EXPECT_EQ(r.code, 1) << r.out;
  const auto j = report(out);
  EXPECT_EQ(j["verdict"], "fail");
  EXPECT_GE(j["metrics"]["collisions"].get<int>(), 1);
}

TEST(Cli, SameSeedInTwoProcessesGivesTheSameStateHash) {
  const std::string a = adit::test::tempDir("det_a"), b = adit::test::tempDir("det_b");
  ASSERT_EQ(runAdit("run " + kScenarios + "experiments/wind_hover.lua --seed 5 --quiet --out " + a).code, 0);
  ASSERT_EQ(runAdit("run " + kScenarios + "experiments/wind_hover.lua --seed 5 --quiet --out " + b).code, 0);
  EXPECT_EQ(report(a)["state_hash"], report(b)["state_hash"]);
}

TEST(Cli, SetOverridesAParameterAndIsRecorded) {
  const std::string out = adit::test::tempDir("set_run");
  ASSERT_EQ(runAdit("run " + kScenarios + "experiments/wind_hover.lua --set wind=3.24 --quiet --out " + out).code, 0);
  EXPECT_DOUBLE_EQ(report(out)["parameters"]["wind"].get<double>(), 3.24);
}

TEST(Cli, MalformedScenarioExitsTwoWithFileAndLine) {
  const std::string f = adit::test::tempFile(
      "malformed.lua", "scenario { name = 'm' }\nperson { path = {{0,0},{1,0}}, speed = \"fast\" }\n");
  const Result r = runAdit("run " + f);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("malformed.lua:2: person[1].speed: expected a number or a distribution, got \"fast\""),
            std::string::npos)
      << r.out;
}

TEST(Cli, UnderpoweredVehicleExitsTwoWithBothNumbers) {
  const std::string f = adit::test::tempFile("heavy_cli.lua", "local v = vehicle('prototype_v1', { mass_kg = 1.3 })\n");
  const Result r = runAdit("check " + f);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("2500 g"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2600 g"), std::string::npos) << r.out;
}

TEST(Cli, BadFlagsAndCommandsExitTwo) {
  EXPECT_EQ(runAdit("").code, 2);
  const Result unknown = runAdit("rnu x.lua");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.out.find("did you mean 'run'"), std::string::npos) << unknown.out;
  EXPECT_EQ(runAdit("run " + kScenarios + "hover.lua --seed -3").code, 2);
  EXPECT_EQ(runAdit("run " + kScenarios + "hover.lua --sed 3").code, 2);
  EXPECT_EQ(runAdit("run /nonexistent.lua").code, 2);
  EXPECT_EQ(runAdit("run " + kScenarios + "hover.lua --set nope=1").code, 2);
  EXPECT_EQ(runAdit("run " + kScenarios + "hover.lua --video out.avi").code, 2);
  const Result size = runAdit("run " + kScenarios + "hover.lua --video x.mp4 --video-size 1280x719");
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.out.find("even"), std::string::npos) << size.out;
  EXPECT_EQ(runAdit("run " + kScenarios + "hover.lua --video /nonexistent/dir/x.mp4 --quiet").code, 2);
  const Result who = runAdit("run " + kScenarios + "hover.lua --ros --connect");
  EXPECT_EQ(who.code, 2);
  EXPECT_NE(who.out.find("each say who flies the autonomy steps"), std::string::npos) << who.out;
  EXPECT_EQ(runAdit("run " + kScenarios + "hover.lua --onboard-process --connect").code, 2);
}

TEST(Cli, CheckValidatesWithoutRunning) {
  const Result r = runAdit("check " + kScenarios + "experiments/wind_hover.lua");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("param wind = 2.3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("matrix wind: 0 2.3 2.71 3.24"), std::string::npos) << r.out;
}

TEST(Cli, MatrixRunsEveryCombinationInWorkersAndWritesJUnit) {
  const std::string out = adit::test::tempDir("matrix");
  const Result r =
      runAdit("matrix " + std::string(ADIT_SOURCE_DIR) + "/tests/e2e/matrix_demo.lua --jobs 2 --out " + out);
  EXPECT_EQ(r.code, 1) << r.out;                                        // not all passed
  EXPECT_NE(r.out.find("3 combinations"), std::string::npos) << r.out;  // 4 minus the excluded one
  EXPECT_NE(r.out.find("PASS  matrix_demo height=1,mode=fine"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAIL  matrix_demo height=2,mode=fine"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ERROR matrix_demo height=1,mode=broken"), std::string::npos) << r.out;
  std::ifstream in(out + "/junit.xml");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("<testsuite name=\"matrix_demo\" tests=\"3\" failures=\"1\" errors=\"1\""), std::string::npos)
      << xml;
  EXPECT_NE(xml.find("name=\"matrix_demo[height=2,mode=fine]\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure message=\"always(altitude() &lt; 1.5)\">"), std::string::npos) << xml;
  EXPECT_NE(xml.find("matrix_demo.lua:10: attempt to index a nil value"), std::string::npos) << xml;
  EXPECT_NE(xml.find("report: " + out + "/matrix_demo/height=2_mode=fine/report.json"), std::string::npos) << xml;
  // Each combination's report names its axis values among the parameters.
  const auto rep = report(out + "/matrix_demo/height=2_mode=fine");
  EXPECT_EQ(rep["parameters"]["height"], 2.0);
  EXPECT_EQ(rep["parameters"]["mode"], "fine");
  // --jobs 1 gives the same results.
  const std::string out1 = adit::test::tempDir("matrix1");
  const Result r1 =
      runAdit("matrix " + std::string(ADIT_SOURCE_DIR) + "/tests/e2e/matrix_demo.lua --jobs 1 --out " + out1);
  EXPECT_EQ(r1.code, 1);
  EXPECT_EQ(report(out1 + "/matrix_demo/height=2_mode=fine")["state_hash"], rep["state_hash"]);
  // Bad input stops before anything runs.
  const Result bad = runAdit("matrix " + std::string(ADIT_SOURCE_DIR) + "/tests/e2e/matrix_demo.lua --jobs 0");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--jobs 0: expected a whole number >= 1"), std::string::npos) << bad.out;
}

// --seeds runs every combination at every seed: labels, folders, JUnit names and the table
// name the seed, each report is that seed's run, and each scenario's line counts its passes.
TEST(Cli, MatrixOverSeedsRunsEveryCombinationAtEverySeed) {
  const std::string out = adit::test::tempDir("matrix_seeds");
  const std::string demo = std::string(ADIT_SOURCE_DIR) + "/tests/e2e/matrix_demo.lua";
  const Result r = runAdit("matrix " + demo + " --seeds 3..4 --jobs 2 --out " + out);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("6 combinations"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASS  matrix_demo height=1,mode=fine,seed=4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("matrix_demo: 2 of 6 runs passed"), std::string::npos) << r.out;
  std::ifstream in(out + "/junit.xml");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("name=\"matrix_demo[height=2,mode=fine,seed=3]\""), std::string::npos) << xml;
  for (const int seed : {3, 4}) {
    const auto rep = report(out + "/matrix_demo/height=1_mode=fine_seed=" + std::to_string(seed));
    EXPECT_EQ(rep["seed"], seed);
    EXPECT_EQ(rep["verdict"], "pass");
  }
  std::ifstream table(out + "/matrix_demo/table.csv");
  std::string head;
  std::getline(table, head);
  EXPECT_EQ(head, "height,mode,seed,verdict,max_drift_m.z");
  for (const char* bad : {"--seeds 4..3", "--seeds 1..2 --seed 1", "--seeds 1..1001", "--seeds a..b", "--seeds 1.."}) {
    const Result b = runAdit("matrix " + demo + " " + bad + " --out " + out);
    EXPECT_EQ(b.code, 2) << bad << ": " << b.out;
    EXPECT_NE(b.out.find("--seed"), std::string::npos) << bad << ": " << b.out;
  }
}

namespace {
// The summary without what legitimately differs between equal sweeps (where it ran).
nlohmann::json comparable(nlohmann::json s) {
  for (auto& r : s["failed_runs"]) r.erase("replay");
  return s;
}
const std::string kSweep = std::string(ADIT_SOURCE_DIR) + "/tests/e2e/sweep_demo.lua";
}  // namespace

// The study's hover test as the study reports it: a table of max drift per wind level, a
// 120 Hz motion-capture log per run, and the side-view figure with a panel per level.
TEST(Cli, WindHoverMatrixTabulatesTheDriftLogsMocapAndPlots) {
  const std::string out = adit::test::tempDir("wind_hover_matrix");
  const Result r = runAdit("matrix " + kScenarios + "experiments/wind_hover.lua --jobs 2 --plot --out " + out);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("max_drift_m.x"), std::string::npos) << r.out;
  std::ifstream table(out + "/wind_hover/table.csv");
  std::string line;
  std::getline(table, line);
  EXPECT_EQ(line, "wind,verdict,max_drift_m.x,max_drift_m.y");
  int rows = 0;
  while (std::getline(table, line)) {
    ++rows;
    EXPECT_EQ(line.find(",-"), std::string::npos) << "a metric is missing: " << line;
  }
  EXPECT_EQ(rows, 4);
  for (const char* level : {"0", "2.3", "2.71", "3.24"}) {
    const std::string dir = out + "/wind_hover/wind=" + level;
    const auto j = report(dir);
    EXPECT_DOUBLE_EQ(j["parameters"]["wind"].get<double>(), std::stod(level));
    std::ifstream mocap(dir + "/mocap.csv");
    std::string header;
    std::getline(mocap, header);
    EXPECT_EQ(header, "t_s,x,y,z,qw,qx,qy,qz");
    int n = 0;
    double first = -1, last = 0;
    for (std::string l; std::getline(mocap, l); ++n) {
      last = std::stod(l.substr(0, l.find(',')));
      if (first < 0) first = last;
    }
    EXPECT_NEAR(n / (last - first), 120.0, 0.5) << level;  // samples per second
  }
  std::ifstream png(out + "/wind_hover/trajectories.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

// The straight-flight test is a prediction; the physics must still order it: more side
// wind, more drift from the line. Each report names its level and the intrinsic drift.
TEST(Cli, WindStraightDriftsMoreFromTheLineInStrongerSideWind) {
  const std::string out = adit::test::tempDir("wind_straight_matrix");
  const Result r = runAdit("matrix " + kScenarios + "experiments/wind_straight.lua --jobs 2 --out " + out);
  EXPECT_EQ(r.code, 0) << r.out;
  double prev = -1;
  for (const char* level : {"0", "1.86", "2.36", "2.71"}) {
    const auto j = report(out + "/wind_straight/wind=" + level);
    EXPECT_DOUBLE_EQ(j["parameters"]["wind"].get<double>(), std::stod(level));
    ASSERT_TRUE(j["metrics"].contains("intrinsic_drift_m")) << level;
    const double y = j["metrics"]["max_drift_m"]["y"].get<double>();
    EXPECT_GT(y, prev) << level;
    prev = y;
  }
}

TEST(Cli, RunPlotsTheTrajectory) {
  const std::string out = adit::test::tempDir("plot_run");
  const Result r = runAdit("run " + kScenarios + "hover.lua --quiet --plot --out " + out);
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream png(out + "/trajectory.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST(Cli, SweepIsTheSameForAnyJobsAndShardingAndReplaysReproduce) {
  const std::string one = adit::test::tempDir("sweep_j1"), two = adit::test::tempDir("sweep_j2");
  ASSERT_EQ(runAdit("sweep " + kSweep + " --runs 12 --seed 9 --jobs 1 --no-plots --out " + one).code, 0);
  const Result r2 = runAdit("sweep " + kSweep + " --runs 12 --seed 9 --jobs 2 --out " + two);
  ASSERT_EQ(r2.code, 0) << r2.out;
  EXPECT_NE(r2.out.find("near miss (separation < 1.00 m):"), std::string::npos) << r2.out;
  const auto s1 = nlohmann::json::parse(std::ifstream(one + "/summary.json"));
  const auto s2 = nlohmann::json::parse(std::ifstream(two + "/summary.json"));
  EXPECT_EQ(comparable(s1), comparable(s2));
  EXPECT_EQ(s1["runs"], 12);
  // Shards (one of them through Slurm's variables) merge into the same summary.
  const std::string a = adit::test::tempDir("sweep_s0"), b = adit::test::tempDir("sweep_s1"),
                    m = adit::test::tempDir("sweep_m");
  ASSERT_EQ(runAdit("sweep " + kSweep + " --runs 12 --seed 9 --shard 0/2 --no-plots --out " + a).code, 0);
  ASSERT_EQ(shell("SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 " + std::string(ADIT_BINARY) + " sweep " + kSweep +
                  " --runs 12 --seed 9 --no-plots --out " + b)
                .code,
            0);
  EXPECT_EQ(jsonLines(a + "/runs.jsonl").size(), 6u);
  const Result merged = runAdit("merge " + a + " " + b + " --no-plots --out " + m);
  ASSERT_EQ(merged.code, 0) << merged.out;
  EXPECT_EQ(comparable(nlohmann::json::parse(std::ifstream(m + "/summary.json"))), comparable(s1));
  // Every line carries its seed, sampled parameters and a replay command that reproduces it.
  const auto lines = jsonLines(one + "/runs.jsonl");
  ASSERT_EQ(lines.size(), 12u);
  EXPECT_TRUE(lines[3]["parameters"].contains("walker_speed"));
  const std::string replay_dir = adit::test::tempDir("sweep_replay");
  const Result rep = shell(std::string(ADIT_BINARY) + lines[3]["replay"].get<std::string>().substr(4) +
                           " --quiet --out " + replay_dir);
  EXPECT_EQ(rep.code, 0) << rep.out;
  EXPECT_EQ(report(replay_dir)["state_hash"], lines[3]["state_hash"]);
  // The HTML report is self-contained.
  std::ifstream html(two + "/report.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("data:image/png;base64,"), std::string::npos);
}

TEST(Cli, SweepRecordsACrashAndResumesWithoutLosingOrRepeatingRuns) {
  const std::string dir = adit::test::tempDir("sweep_crash");
  // Run 2's process aborts (the test hook): recorded as a crash, the sweep goes on.
  const std::string crash_seed = std::to_string(adit::sweepRunSeed(5, 2));
  const Result r = shell("ADIT_TEST_ABORT_SEED=" + crash_seed + " " + std::string(ADIT_FAULTS_BINARY) + " sweep " +
                         kSweep + " --runs 6 --seed 5 --no-plots --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  auto lines = jsonLines(dir + "/runs.jsonl");
  ASSERT_EQ(lines.size(), 6u);
  bool crashed = false;
  for (const auto& l : lines)
    if (l["index"] == 2)
      crashed = l["status"] == "crash" && l["reason"].get<std::string>().find("signal") != std::string::npos;
  EXPECT_TRUE(crashed) << r.out;
  // Interrupted: drop the last two lines as if the sweep had been stopped, then resume.
  {
    std::ofstream out(dir + "/runs.jsonl");
    for (std::size_t i = 0; i < 4; ++i) out << lines[i].dump() << "\n";
    out << "{\"index\": 5, \"seed\"";  // a line cut short
  }
  // Resumed by the same build (a sweep refuses another: see SweepRefusesAnotherBuild).
  const Result again =
      shell(std::string(ADIT_FAULTS_BINARY) + " sweep " + kSweep + " --runs 6 --seed 5 --no-plots --out " + dir);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("2 to do (4 recorded)"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("runs.jsonl:5: cut short; that run is redone"), std::string::npos) << again.out;
  const auto s = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  EXPECT_EQ(s["runs"], 6);
  std::multiset<int> seen;
  for (const auto& l : jsonLines(dir + "/runs.jsonl")) seen.insert(l["index"].get<int>());
  EXPECT_EQ(seen, (std::multiset<int>{0, 1, 2, 3, 4, 5}));  // none lost, none twice
  // A different sweep in the same folder is refused.
  const Result other = runAdit("sweep " + kSweep + " --runs 7 --seed 5 --out " + dir);
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.out.find("holds another sweep"), std::string::npos) << other.out;
}

TEST(Cli, SweepWithSprtStopsOnceDecided) {
  const std::string dir = adit::test::tempDir("sweep_sprt");
  const Result r = runAdit("sweep " + kSweep + " --runs 200 --seed 3 --jobs 2 --sprt 0.05,0.2 --no-plots --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto s = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  EXPECT_EQ(s["sprt"].get<std::string>().rfind("accept H1", 0), 0u) << s.dump(2);  // near misses are common here
  EXPECT_LT(s["runs"].get<int>(), 40);
}

TEST(Cli, SweepStoppedByCtrlCResumesWithNoLostOrRepeatedRun) {
  const std::string dir = adit::test::tempDir("sweep_sigint");
  const std::string bin = ADIT_BINARY;
  // Start a sweep, send SIGINT once three runs are on record, then run the same command again.
  const Result r = shell("mkdir -p " + dir + "; " + bin + " sweep " + kSweep +
                         " --runs 10 --seed 4 --jobs 1 --no-plots --out " + dir + " > " + dir +
                         "/first.log 2>&1 & pid=$!; for i in $(seq 1200); do "
                         "[ -f " +
                         dir + "/runs.jsonl ] && [ $(wc -l < " + dir +
                         "/runs.jsonl) -ge 3 ] && break; sleep 0.05; done; "
                         "kill -INT $pid; wait $pid; echo EXIT=$?");
  EXPECT_NE(r.out.find("EXIT=130"), std::string::npos) << r.out;
  const auto first = jsonLines(dir + "/runs.jsonl");
  EXPECT_GE(first.size(), 3u);
  EXPECT_LT(first.size(), 10u);
  const Result again = runAdit("sweep " + kSweep + " --runs 10 --seed 4 --jobs 1 --no-plots --out " + dir);
  ASSERT_EQ(again.code, 0) << again.out;
  std::multiset<int> seen;
  for (const auto& l : jsonLines(dir + "/runs.jsonl")) seen.insert(l["index"].get<int>());
  EXPECT_EQ(seen, (std::multiset<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
}

TEST(Cli, TheShippedBinaryHasNoFaultHooks) {
  const std::string dir = adit::test::tempDir("no_fault_hooks");
  const Result r = shell("ADIT_TEST_ABORT_SEED=1 " + std::string(ADIT_BINARY) + " run " + ADIT_SOURCE_DIR +
                         "/scenarios/examples/01_hover.lua --seed 1 --quiet --out " + dir);
  EXPECT_EQ(r.code, 0) << r.out;
}
