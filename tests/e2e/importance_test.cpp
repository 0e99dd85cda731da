// adit sweep --method ce and adit falsify as a user runs them, CI-sized, on the rare event
// whose probability is known (scenarios/rare/walker_offset.lua: P = 8.89e-4,
// docs/validation.md), as tests/e2e/rare_fast.lua cuts it short.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../support/cli_shell.hpp"
#include "../support/rare_offset_model.hpp"
#include "../support/temp_file.hpp"

namespace {

using adit::test::jsonLines;
using adit::test::Result;
using adit::test::runAdit;
using adit::test::shell;

const std::string kRare = std::string(ADIT_SOURCE_DIR) + "/tests/e2e/rare_fast.lua";
const std::string kCe = "sweep " + kRare + " --method ce --event \"separation < 0.5\" --runs 40 --final-runs 60 " +
                        "--rho 0.2 --seed 3 --jobs 2";
using adit::test::kTrue;  // 8.89e-4

nlohmann::json read(const std::string& path) { return nlohmann::json::parse(std::ifstream(path)); }

}  // namespace

TEST(Importance, CrossEntropyEstimatesTheKnownRareEventAndItsFailuresReplay) {
  const std::string dir = adit::test::tempDir("ce");
  const Result r = runAdit(kCe + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json s = read(dir + "/summary.json");
  EXPECT_TRUE(s["reached_event"].get<bool>()) << s.dump(2);
  const nlohmann::json& e = s["estimate"];
  EXPECT_LE(e["ci95"][0].get<double>(), kTrue) << e.dump();
  EXPECT_GE(e["ci95"][1].get<double>(), kTrue) << e.dump();
  EXPECT_GT(e["in_event"].get<int>(), 5);
  EXPECT_TRUE(e["warning"].is_null()) << e.dump();
  EXPECT_NE(r.out.find("P(separation < 0.5) = "), std::string::npos) << r.out;
  // Far fewer runs than plain Monte Carlo would need for the same error.
  EXPECT_GT(e["plain_runs_for_same_error"].get<double>(), 10.0 * s["total_runs"].get<double>());
  // The twin's estimate is the model's with the same seeds (tests/support/rare_offset_model.hpp):
  // the simulated separation is |offset| - 0.25 and nothing else of the run moves the estimate,
  // so the model's cover over thousands of base seeds is the twin's.
  adit::test::ModelCe m;
  m.per_stage = 40, m.final_runs = 60, m.settings.rho = 0.2, m.max_stages = 8, m.sweep_seeds = true;
  const adit::test::ModelOutcome model = adit::test::modelCrossEntropy(3, m);
  EXPECT_NEAR(e["p"].get<double>(), model.estimate.p, 1e-12 * model.estimate.p);
  EXPECT_EQ(e["in_event"].get<int>(), model.estimate.hits);
  EXPECT_EQ(s["total_runs"].get<int>(), model.runs);
  // Each stage after the first drew from the proposal before it; the final stage's failures
  // replay with their state_hash and weight.
  ASSERT_GE(s["stages"].size(), 2u);
  EXPECT_TRUE(s["stages"][1]["proposal"]["draws"].contains("offset"));
  const nlohmann::json& f = s["failures"][0];
  EXPECT_NE(f["replay"].get<std::string>().find("--proposal "), std::string::npos);
  const std::string replay = adit::test::tempDir("ce_replay");
  const Result rep =
      shell(std::string(ADIT_BINARY) + f["replay"].get<std::string>().substr(4) + " --quiet --out " + replay);
  EXPECT_EQ(rep.code, 1) << rep.out;  // the near miss fails the scenario's expectation
  const nlohmann::json report = read(replay + "/report.json");
  EXPECT_EQ(report["state_hash"], f["state_hash"]);
  EXPECT_DOUBLE_EQ(report["sampling"]["log_weight"].get<double>(), f["log_weight"].get<double>());
  EXPECT_LT(report["expectations"][0]["robustness"].get<double>(), 0.0);

  // Resumed after losing the final stage's last runs and the summary: the same estimate.
  const std::string final_dir = dir + "/stage-" + std::to_string(s["stages"].size() - 1);
  auto lines = jsonLines(final_dir + "/runs.jsonl");
  {
    std::ofstream out(final_dir + "/runs.jsonl");
    for (std::size_t i = 0; i + 5 < lines.size(); ++i) out << lines[i].dump() << "\n";
  }
  std::remove((dir + "/summary.json").c_str());
  const Result again = runAdit(kCe + " --out " + dir);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("5 to do (55 recorded)"), std::string::npos) << again.out;
  EXPECT_EQ(read(dir + "/summary.json")["estimate"], e);
  // Other settings in the same folder are refused, naming the one that differs.
  const Result other = runAdit(kCe + " --rho 0.3 --out " + dir);
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.out.find("with rho 0.2, now 0.3"), std::string::npos) << other.out;
}

TEST(Importance, ShardsOfACrossEntropySweepMeetAtEachStageAndGiveTheUnshardedAnswer) {
  const std::string one = adit::test::tempDir("ce_one"), shared = adit::test::tempDir("ce_shards");
  const std::string cmd = "sweep " + kRare + " --method ce --event \"separation < 0.5\" --runs 10 --final-runs 10 " +
                          "--stages 2 --rho 0.2 --seed 5 --no-plots";
  const Result r = runAdit(cmd + " --jobs 2 --out " + one);
  ASSERT_EQ(r.code, 0) << r.out;
  // Two shards at once, as a Slurm array's tasks would run (one through Slurm's variables).
  std::filesystem::create_directories(shared);
  const std::string bin = ADIT_BINARY;
  const Result both = shell("(" + bin + " " + cmd + " --jobs 1 --shard 0/2 --out " + shared + " > " + shared +
                            "/0.log 2>&1 & SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=2 " + bin + " " + cmd +
                            " --jobs 1 --out " + shared + " > " + shared + "/1.log 2>&1 & wait)");
  ASSERT_EQ(both.code, 0) << both.out;
  const nlohmann::json a = read(one + "/summary.json"), b = read(shared + "/summary.json");
  EXPECT_EQ(a["estimate"], b["estimate"]);
  EXPECT_EQ(a["stages"], b["stages"]);
  EXPECT_EQ(jsonLines(shared + "/stage-1/shard-1/runs.jsonl").size(), 5u);
}

TEST(Importance, ShardsOfAFalsificationGiveTheUnshardedAnswer) {
  const std::string one = adit::test::tempDir("falsify_one"), shared = adit::test::tempDir("falsify_shards");
  const std::string cmd = "falsify " + kRare + " --event \"separation < 0.5\" --budget 10 --runs 5 --seed 7 --jobs 1";
  const Result r = runAdit(cmd + " --out " + one);
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.out;
  std::filesystem::create_directories(shared);
  const std::string bin = ADIT_BINARY;
  shell("(" + bin + " " + cmd + " --shard 0/2 --out " + shared + " > " + shared + "/0.log 2>&1 & " + bin + " " + cmd +
        " --shard 1/2 --out " + shared + " > " + shared + "/1.log 2>&1 & wait)");
  nlohmann::json a = read(one + "/summary.json"), b = read(shared + "/summary.json");
  EXPECT_EQ(a["stages"], b["stages"]);
  a["worst"].erase("replay"), b["worst"].erase("replay");  // names the folder
  EXPECT_EQ(a["worst"], b["worst"]);
  EXPECT_EQ(a["best_by_runs"], b["best_by_runs"]);
}

TEST(Importance, BadCrossEntropyRequestsExitTwo) {
  const std::string dir = adit::test::tempDir("ce_bad");
  auto refused = [&](const std::string& args, const std::string& says) {
    const Result r = runAdit(args + " --out " + dir);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(says), std::string::npos) << args << "\n" << r.out;
  };
  refused("sweep " + kRare + " --method ce", "needs the rare event");
  refused("sweep " + kRare + " --method ce --event \"speed < 2\"", "expected one of separation < X");
  refused("sweep " + kRare + " --method ce --event \"separation < 0.5\" --rho 1.5", "0 < rho < 1");
  refused("sweep " + kRare + " --method mcmc --event \"separation < 0.5\"", "expected plain");
  refused("sweep " + kRare + " --event \"separation < 0.5\"", "is for --method ce");
  refused("sweep " + std::string(ADIT_SOURCE_DIR) + "/scenarios/examples/03_randomness.lua --method ce --event " +
              "\"separation < 0.5\"",
          "require() conditions the draw");
}

TEST(Importance, FalsifyFindsTheRareNearMissSoonerThanRandomSearchAndResumes) {
  const std::string ce = adit::test::tempDir("falsify"), rnd = adit::test::tempDir("falsify_random");
  const std::string cmd = "falsify " + kRare + " --event \"separation < 0.5\" --budget 120 --runs 15 --seed 2 --jobs 2";
  const Result r = runAdit(cmd + " --out " + ce);
  EXPECT_EQ(r.code, 1) << r.out;  // found: as a failed expectation
  const nlohmann::json s = read(ce + "/summary.json");
  ASSERT_TRUE(s["found"].get<bool>()) << s.dump(2);
  const nlohmann::json& first = s["first_in_event"];
  EXPECT_LT(first["score"].get<double>(), 0.5);
  EXPECT_LE(first["after_runs"].get<int>(), 120);
  EXPECT_NE(r.out.find(first["replay"].get<std::string>()), std::string::npos) << r.out;
  const std::string replay = adit::test::tempDir("falsify_replay");
  shell(std::string(ADIT_BINARY) + first["replay"].get<std::string>().substr(4) + " --quiet --out " + replay);
  EXPECT_EQ(read(replay + "/report.json")["state_hash"], first["state_hash"]);
  // Random search with as many runs and the same seeds does not come as close.
  const std::string used = std::to_string(s["runs"].get<int>());
  const Result rr = runAdit("falsify " + kRare + " --event \"separation < 0.5\" --budget " + used +
                            " --runs 15 --seed 2 --jobs 2 --random --out " + rnd);
  ASSERT_TRUE(rr.code == 0 || rr.code == 1) << rr.out;
  const nlohmann::json sr = read(rnd + "/summary.json");
  EXPECT_EQ(sr["method"], "random");
  EXPECT_LT(s["worst"]["score"].get<double>(), sr["worst"]["score"].get<double>());
  // The best score so far only falls, one entry per run.
  double last = 1e9;
  for (const auto& b : s["best_by_runs"]) {
    EXPECT_LE(b[1].get<double>(), last);
    last = b[1].get<double>();
  }
  // Again: nothing to redo, the same answer.
  const Result again = runAdit(cmd + " --out " + ce);
  EXPECT_EQ(again.code, 1);
  EXPECT_NE(again.out.find("0 to do (15 recorded)"), std::string::npos) << again.out;  // every stage was recorded
  EXPECT_EQ(again.out.find(" 15 to do"), std::string::npos) << again.out;
  EXPECT_EQ(read(ce + "/summary.json")["first_in_event"], first);
  const Result bad = runAdit("falsify " + kRare + " --budget 10 --out " + adit::test::tempDir("falsify_bad"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("needs what to look for"), std::string::npos) << bad.out;
}
