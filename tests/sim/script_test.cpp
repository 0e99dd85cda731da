// The scenario's script in the loop: missions written as sequence, parallel and functions that
// wait, world events, user checks, and the Lua budgets during a run. Sensors are off, so each
// run takes a fraction of a second.
#include <gtest/gtest.h>

#include "../support/temp_file.hpp"
#include "sim/simulation.hpp"
#include "engine/errors.hpp"
#include "scripting/script.hpp"

using namespace adit;
using adit::test::tempFile;

namespace {

const char* kWorld = R"(scenario { name = "script", duration = 60 }
tunnel { profile = rectangle { width = 5, height = 4 }, segments = { straight(30) } }
person { name = "worker", path = { {12, 1.8}, {2, 1.8} }, speed = 1.0, mode = "once", wait_for_start = true }
fan { name = "vent", at = {20, 0, 1.5}, toward = {-1, 0, 0}, speed = 2.0, on = false }
drone { vehicle = vehicle "prototype_v1", start = {1, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
)";

RunResult runText(const std::string& name, const std::string& body, const LuaBudget& budget = {},
                  std::uint64_t seed = 1) {
  const ScenarioDef d = loadScenario(tempFile(name, std::string(kWorld) + body), {}, seed, budget);
  return runScenario(d, RunOptions{});
}

const ExpectationResult& named(const RunResult& r, const std::string& n) {
  for (const auto& e : r.expectations)
    if (e.name == n) return e;
  throw std::runtime_error("no expectation " + n);
}

}  // namespace

TEST(Script, SequenceParallelAndFunctionsFlyInOrder) {
  const RunResult r = runText("order.lua", R"(
local t_wait
mission {
  takeoff(1.2),
  parallel {
    function() run(go_to { 4, 0, 1.2 }); run(yaw(90), yaw(0)) end,
    function() local t0 = now(); wait(2.5); t_wait = now() - t0 end,
  },
  function() run(sequence { delay(0.5), look_around { rate = 90 } }) end,
  sequence { look_around { rate = 90 }, wait(1) },
  land(),
}
expect {
  check("waited 2.5 s", function() return math.abs(t_wait - 2.5) < 0.0015, t_wait end),
  eventually(state "LookAround"),
  never(state "Hold"),
  within(20, state "Yaw"),
}
)");
  EXPECT_EQ(r.verdict, Verdict::Pass) << r.end_reason;
  EXPECT_EQ(r.metrics.mission_states,
            (std::vector<std::string>{"Takeoff", "GoTo", "Yaw", "Yaw", "LookAround", "LookAround", "Land", "Landed"}));
  for (const auto& e : r.expectations) EXPECT_TRUE(e.passed) << e.name << ": " << e.actual;
}

TEST(Script, ChecksFailWhenTheirConditionsDoNotHold) {
  const RunResult r = runText("fails.lua", R"(
mission { takeoff(1.0), hold(2), land() }
expect {
  within(1, state "Hold"),            -- the hold starts after the takeoff's ~4 s
  never(state "Hold"),
  always(function(s) return s.z < 0.5 end, "stays low"),
  check("ends high", function(s) return s.z > 2, s.z end),
  battery_left():below(10),
}
)");
  EXPECT_EQ(r.verdict, Verdict::Fail);
  EXPECT_FALSE(named(r, "within(1, state \"Hold\")").passed);
  EXPECT_FALSE(named(r, "never(state \"Hold\")").passed);
  EXPECT_FALSE(named(r, "always(stays low)").passed);
  EXPECT_NE(named(r, "always(stays low)").actual.find("violated at t="), std::string::npos);
  EXPECT_FALSE(named(r, "ends high").passed);
  EXPECT_FALSE(named(r, "battery_left() < 10").passed);
}

TEST(Script, EventsStartPeopleAndSwitchFans) {
  const RunResult r = runText("events.lua", R"(
local started, fan_was_on
when(function(s) return s.x > 3 end, function() start("worker"); started = now() end)
at(2, function() fan_on("vent", 1.5) end)
at(4, function() fan_off("vent"); fan_was_on = true end)
mission { takeoff(1.0), go_to { 5, 0, 1.0, speed = 1 }, hold(1), go_to { 1, 0, 1.0 }, land() }
expect {
  check("worker started once the drone passed x = 3", function() return started ~= nil and started > 4, started end),
  check("fan events ran", function() return fan_was_on == true end),
}
)");
  EXPECT_EQ(r.verdict, Verdict::Pass) << r.end_reason;
  // The worker walks from x = 12 toward the drone once started: the separation shrinks.
  ASSERT_TRUE(r.metrics.min_separation_to_people_m.has_value());
  EXPECT_LT(*r.metrics.min_separation_to_people_m, 9.0);
}

TEST(Script, ErrorsInMissionFunctionsEndTheRunNamingTheLine) {
  const RunResult r = runText("err.lua", "mission { takeoff(1), function() local x = nil; return x.y end, land() }\n");
  EXPECT_TRUE(r.input_error);
  EXPECT_EQ(r.verdict, Verdict::Error);
  EXPECT_NE(r.end_reason.find("err.lua:7: attempt to index a nil value"), std::string::npos) << r.end_reason;
  EXPECT_GT(r.sim_time_s, 1.0);  // what ran before is kept
  EXPECT_FALSE(r.trajectory.empty());
}

TEST(Script, TwoBranchesFlyingAtOnceIsAnError) {
  const RunResult r = runText("both.lua", "mission { takeoff(1), parallel { go_to{3,0,1}, go_to{1,1,1} }, land() }\n");
  EXPECT_TRUE(r.input_error);
  EXPECT_NE(r.end_reason.find("parallel branches may not both fly the vehicle"), std::string::npos) << r.end_reason;
}

TEST(Script, AStepMadeButNeverFlownIsAnError) {
  const RunResult r = runText("unrun.lua", "mission { takeoff(1), function() go_to{3,0,1} end, land() }\n");
  EXPECT_TRUE(r.input_error);
  EXPECT_NE(r.end_reason.find("unrun.lua:7: go_to was made in a mission function but never flown"), std::string::npos)
      << r.end_reason;
}

TEST(Script, BudgetsStopAnEndlessLoopAMemoryBombAndASlowLoop) {
  LuaBudget small;
  small.max_instructions = 2'000'000;
  small.max_memory_bytes = 32u << 20;
  small.max_cpu_s = 0.5;
  RunResult r = runText("loop.lua", "mission { takeoff(1), function() while true do end end }\n", small);
  EXPECT_TRUE(r.input_error);
  EXPECT_NE(r.end_reason.find("loop.lua:7: instruction budget exceeded"), std::string::npos) << r.end_reason;
  small.max_cpu_s = 30.0;  // allocating 32 MiB takes a while under the sanitizers
  r = runText(
      "bomb.lua",
      "mission { takeoff(1), function() local t = {} for i = 1, 1e9 do t[i] = string.rep('x', 65536) .. i end end }\n",
      small);
  EXPECT_TRUE(r.input_error);
  EXPECT_NE(r.end_reason.find("memory budget exceeded"), std::string::npos) << r.end_reason;
  small.max_instructions = 200'000'000;  // few instructions, each slow: only the time budget stops it
  small.max_cpu_s = 0.5;
  r = runText("slow.lua",
              "mission { takeoff(1), function() for i = 1, 1e7 do local s = string.rep('x', 1e6) end end }\n", small);
  EXPECT_TRUE(r.input_error);
  EXPECT_NE(r.end_reason.find("slow.lua:7: time budget exceeded"), std::string::npos) << r.end_reason;
  // The same limits while loading: an error at load time (the CLI's exit 2).
  small.max_instructions = 2'000'000;
  try {
    loadScenario(tempFile("loadloop.lua", std::string(kWorld) + "while true do end\n"), {}, 1, small);
    FAIL() << "an endless loop loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("loadloop.lua:7: instruction budget exceeded"), std::string::npos) << e.what();
  }
}

TEST(Script, SameSeedSameSamplesAndStateHashAndRerunsReloadTheScript) {
  const std::string body = R"(
local h = param("hover", uniform(1, 3))
local counter = 0
mission { takeoff(1.0), function() counter = counter + 1; run(hold(h)) end, go_to { at = point_in { min = {2, -1, 1}, max = {3, 1, 1.5} } }, land() }
expect { check("the function ran once in this run", function() return counter == 1, counter end) }
)";
  const std::string f = tempFile("seeded.lua", std::string(kWorld) + body);
  const ScenarioDef a = loadScenario(f, {}, 7), b = loadScenario(f, {}, 7), c = loadScenario(f, {}, 8);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_NE(a.parameters, c.parameters);
  const RunResult ra = runScenario(a, RunOptions{}), rb = runScenario(b, RunOptions{});
  const RunResult ra2 = runScenario(a, RunOptions{});  // the same definition again: a fresh script
  EXPECT_EQ(ra.verdict, Verdict::Pass) << ra.end_reason;
  EXPECT_EQ(ra2.verdict, Verdict::Pass) << ra2.end_reason;
  EXPECT_EQ(ra.state_hash, rb.state_hash);
  EXPECT_EQ(ra.state_hash, ra2.state_hash);
  EXPECT_NE(ra.state_hash, runScenario(c, RunOptions{}).state_hash);
}

TEST(Script, AGoToThroughAWallIsAnErrorUnlessItSaysSo) {
  // Every point fixed at load time: refused before the run starts.
  try {
    runText("wall.lua", "mission { takeoff(1), go_to { 5, 4, 1 }, land() }\n");
    FAIL() << "flew through the wall";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "wall.lua:7: go_to{5, 4, 1}: the straight line from (1.00, 0.00, 1.00) passes through 'tunnel'"),
              std::string::npos)
        << e.what();
  }
  RunResult r;
  // A line decided by a mission function is only known when its step starts: check passes
  // it, the run refuses it there.
  r = runText("wall3.lua", "mission { takeoff(1), function() run(go_to { 5, 4, 1 }) end, land() }\n");
  EXPECT_TRUE(r.input_error);
  EXPECT_GT(r.sim_time_s, 1.0) << "found when the step started, not before";
  EXPECT_NE(r.end_reason.find("wall3.lua:7: go_to{5, 4, 1}"), std::string::npos) << r.end_reason;
  r = runText("wall2.lua", "mission { takeoff(1), go_to { 5, 4, 1, through_walls = true, speed = 2 }, land() }\n");
  EXPECT_FALSE(r.input_error) << r.end_reason;
  EXPECT_GT(r.metrics.collisions, 0);
}

// During a run too, a spent budget ends the script for good: the mission cannot catch it, and
// the user checks at the end do not run again.
TEST(Script, ABudgetSpentDuringTheRunIsFinal) {
  LuaBudget small;
  small.max_instructions = 2'000'000;
  small.max_cpu_s = 1e6;
  const RunResult r = runText("catch.lua",
                              "mission { takeoff(1), function() while true do pcall(function() while true do end end) "
                              "end end }\nexpect { check('never judged', function() return true end) }\n",
                              small);
  EXPECT_TRUE(r.input_error);
  EXPECT_NE(r.end_reason.find("catch.lua:7: instruction budget exceeded"), std::string::npos) << r.end_reason;
}
