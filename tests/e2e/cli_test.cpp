// The `adit` command as a user runs it: exit codes, messages, report files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <nlohmann/json.hpp>

#include "../support/temp_file.hpp"

namespace {

struct Result {
  int code;
  std::string out;  // stdout and stderr
};

Result shell(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

Result runAdit(const std::string& args) { return shell(std::string(ADIT_BINARY) + " " + args); }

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
  ASSERT_EQ(runAdit("run " + kScenarios + "wind_hover.lua --seed 5 --quiet --out " + a).code, 0);
  ASSERT_EQ(runAdit("run " + kScenarios + "wind_hover.lua --seed 5 --quiet --out " + b).code, 0);
  EXPECT_EQ(report(a)["state_hash"], report(b)["state_hash"]);
}

TEST(Cli, SetOverridesAParameterAndIsRecorded) {
  const std::string out = adit::test::tempDir("set_run");
  ASSERT_EQ(runAdit("run " + kScenarios + "wind_hover.lua --set wind=3.24 --quiet --out " + out).code, 0);
  EXPECT_DOUBLE_EQ(report(out)["parameters"]["wind"].get<double>(), 3.24);
}

TEST(Cli, MalformedScenarioExitsTwoWithFileAndLine) {
  const std::string f = adit::test::tempFile("malformed.lua",
                                             "scenario { name = 'm' }\nperson { path = {{0,0},{1,0}}, speed = \"fast\" }\n");
  const Result r = runAdit("run " + f);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("malformed.lua:2: person[1].speed: expected a number or a distribution, got \"fast\""), std::string::npos)
      << r.out;
}

TEST(Cli, UnderpoweredVehicleExitsTwoWithBothNumbers) {
  const std::string f = adit::test::tempFile("heavy_cli.lua",
                                             "local v = vehicle('prototype_v1', { mass_kg = 1.3 })\n");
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
}

TEST(Cli, CheckValidatesWithoutRunning) {
  const Result r = runAdit("check " + kScenarios + "wind_hover.lua");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("param wind = 2.3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("matrix wind: 0 2.3 2.71 3.24"), std::string::npos) << r.out;
}

TEST(Cli, MatrixRunsEveryCombinationInWorkersAndWritesJUnit) {
  const std::string out = adit::test::tempDir("matrix");
  const Result r = runAdit("matrix " + std::string(ADIT_SOURCE_DIR) + "/tests/e2e/matrix_demo.lua --jobs 2 --out " + out);
  EXPECT_EQ(r.code, 1) << r.out;  // not all passed
  EXPECT_NE(r.out.find("3 combinations"), std::string::npos) << r.out;  // 4 minus the excluded one
  EXPECT_NE(r.out.find("PASS  matrix_demo height=1,mode=fine"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAIL  matrix_demo height=2,mode=fine"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ERROR matrix_demo height=1,mode=broken"), std::string::npos) << r.out;
  std::ifstream in(out + "/junit.xml");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("<testsuite name=\"matrix_demo\" tests=\"3\" failures=\"1\" errors=\"1\""), std::string::npos) << xml;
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
  const Result r1 = runAdit("matrix " + std::string(ADIT_SOURCE_DIR) + "/tests/e2e/matrix_demo.lua --jobs 1 --out " + out1);
  EXPECT_EQ(r1.code, 1);
  EXPECT_EQ(report(out1 + "/matrix_demo/height=2_mode=fine")["state_hash"], rep["state_hash"]);
  // Bad input stops before anything runs.
  const Result bad = runAdit("matrix " + std::string(ADIT_SOURCE_DIR) + "/tests/e2e/matrix_demo.lua --jobs 0");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("--jobs 0: expected a whole number >= 1"), std::string::npos) << bad.out;
}
