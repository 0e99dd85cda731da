// The reference scenarios of the autonomy, run end to end as a user runs them: each must
// pass every one of its expectations. And an autonomous run is reproducible.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "sim/simulation.hpp"
#include "scripting/scenario_def.hpp"

using namespace adit;

namespace {

RunResult run(const std::string& file, std::uint64_t seed = 1) {
  const ScenarioDef def = loadScenario(std::string(ADIT_SOURCE_DIR) + "/scenarios/" + file, {}, seed);
  RunOptions opt;
  opt.seed = seed;
  return runScenario(def, opt);
}

std::string failures(const RunResult& r) {
  std::string out = r.end_reason;
  for (const auto& e : r.expectations)
    if (!e.passed) out += "\n  " + e.name + ": expected " + e.expected + ", got " + e.actual;
  return out;
}

}  // namespace

TEST(Scenarios, TunnelInspectionPassesEveryExpectation) {
  const RunResult r = run("experiments/tunnel_inspection.lua");
  EXPECT_EQ(r.verdict, Verdict::Pass) << failures(r);
  EXPECT_TRUE(r.planner.ran);
  EXPECT_EQ(r.planner.final_state, "Stop");
  EXPECT_GE(r.planner.stats.rrt_calls, 1);
  EXPECT_GE(r.planner.people_tracks, 2);
  // One entry per state visit: the walkers make the way home several legs (new plans where
  // each hold ended), counted in the planner section, not listed as new visits.
  const auto& states = r.metrics.mission_states;
  EXPECT_EQ(std::adjacent_find(states.begin(), states.end()), states.end()) << ::testing::PrintToString(states);
  EXPECT_GE(r.planner.stats.replans_after_hold, 1);
}

TEST(Scenarios, ForkliftTunnelPassesEveryExpectation) {
  const RunResult r = run("experiments/forklift_tunnel.lua");
  EXPECT_EQ(r.verdict, Verdict::Pass) << failures(r);
}

TEST(Scenarios, ReflectiveMappingShowsTheL515FailingOnSteel) {
  const RunResult r = run("experiments/reflective_mapping.lua");
  EXPECT_EQ(r.verdict, Verdict::Pass) << failures(r);
  EXPECT_GT(r.metrics.mapped_fraction.at("plywood"), r.metrics.mapped_fraction.at("steel_sheet") + 0.5);
}

TEST(Scenarios, PositionModePassesEveryExpectation) {
  const RunResult r = run("experiments/position_mode.lua");
  EXPECT_EQ(r.verdict, Verdict::Pass) << failures(r);
}

TEST(Scenarios, MockupTunnelPassesEveryExpectation) {
  const RunResult r = run("experiments/mockup_tunnel.lua");
  EXPECT_EQ(r.verdict, Verdict::Pass) << failures(r);
  EXPECT_EQ(r.planner.final_state, "Stop");
}

TEST(Scenarios, AnAutonomousRunIsBitIdenticalWithTheSameSeed) {
  const ScenarioDef def = loadScenario(std::string(ADIT_SOURCE_DIR) + "/tests/e2e/short_dead_end.lua", {}, 3);
  RunOptions opt;
  opt.seed = 3;
  const RunResult a = runScenario(def, opt), b = runScenario(def, opt);
  EXPECT_EQ(a.verdict, Verdict::Pass) << failures(a);
  EXPECT_EQ(a.state_hash, b.state_hash);
  EXPECT_EQ(a.metrics.mission_states, b.metrics.mission_states);
  EXPECT_EQ(a.planner.path_length_m, b.planner.path_length_m);
  EXPECT_EQ(a.trajectory.size(), b.trajectory.size());
  EXPECT_EQ(a.trajectory.back().p_WB_true, b.trajectory.back().p_WB_true);
}
