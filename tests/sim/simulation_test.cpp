#include "sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <algorithm>
#include <vector>

#include "../support/mp4_probe.hpp"
#include "../support/temp_file.hpp"

using namespace adit;

namespace {

ScenarioDef shipped(const std::string& name, const Overrides& o = {}) {
  return loadScenario(std::string(ADIT_SOURCE_DIR) + "/scenarios/" + name, o);
}

const ExpectationResult& find(const RunResult& r, const std::string& name) {
  for (const auto& e : r.expectations)
    if (e.name == name) return e;
  throw std::runtime_error("no expectation " + name);
}

}  // namespace

TEST(Simulation, HoverInStillAirOnTheTrueStateDriftsLessThan5cm) {
  const RunResult r = runScenario(shipped("hover.lua"), RunOptions{});
  EXPECT_EQ(r.verdict, Verdict::Pass) << r.end_reason;
  ASSERT_TRUE(r.metrics.max_drift_m.has_value());
  EXPECT_LT(r.metrics.max_drift_m->head<2>().norm(), 0.05);
  EXPECT_LT(r.metrics.max_drift_m->z(), 0.05);
  EXPECT_EQ(r.metrics.mission_states, (std::vector<std::string>{"Takeoff", "Hold", "Land", "Landed"}));
  ASSERT_TRUE(r.metrics.distance_from_start_at_land_m.has_value());
  EXPECT_LT(*r.metrics.distance_from_start_at_land_m, 0.05);
  EXPECT_GT(r.metrics.battery_used_pct, 0.5);
  EXPECT_EQ(r.metrics.collisions, 0);
}

TEST(Simulation, WallCrashFailsWithACollision) {
  const RunResult r = runScenario(shipped("wall_crash.lua"), RunOptions{});
  EXPECT_EQ(r.verdict, Verdict::Fail);
  EXPECT_GE(r.metrics.collisions, 1);
  EXPECT_FALSE(find(r, "no_collision()").passed);
  EXPECT_NE(r.end_reason.find("wall"), std::string::npos) << r.end_reason;
}

TEST(Simulation, WindPushesTheHoverDownwindMoreAtHigherLevels) {
  double prev = -1.0;
  for (const char* w : {"0", "2.30", "3.24"}) {
    ScenarioDef d = shipped("experiments/wind_hover.lua", {{"wind", w}});
    d.controller_state = ControllerState::Truth;  // the physics alone, without the estimate's wander
    const RunResult r = runScenario(d, RunOptions{});
    ASSERT_TRUE(r.metrics.max_drift_m.has_value());
    EXPECT_GT(r.metrics.max_drift_m->x(), prev) << "wind " << w;
    prev = r.metrics.max_drift_m->x();
  }
}

TEST(Simulation, SameScenarioAndSeedGiveTheSameStateHash) {
  const ScenarioDef d = shipped("experiments/wind_hover.lua");
  RunOptions a, b;
  a.seed = b.seed = 42;
  const RunResult r1 = runScenario(d, a), r2 = runScenario(d, b);
  EXPECT_EQ(r1.state_hash, r2.state_hash);
  EXPECT_EQ(r1.trajectory.size(), r2.trajectory.size());
  RunOptions c;
  c.seed = 43;
  EXPECT_NE(runScenario(d, c).state_hash, r1.state_hash);  // turbulence follows the seed
}

TEST(Simulation, DepthFramesNobodyReadsAreNotRenderedAndTheRunIsTheSame) {
  // The first 30 s of the inspection mission: take-off, forward flight, mapping, people seen.
  ScenarioDef d = shipped("experiments/tunnel_inspection.lua");
  d.duration_s = 30;
  RunOptions lazy, all;
  all.render_all_depth = true;
  lazy.map_path = adit::test::tempFile("lazy_map.bt", "");
  all.map_path = adit::test::tempFile("all_map.bt", "");
  const RunResult a = runScenario(d, lazy), b = runScenario(d, all);
  EXPECT_EQ(a.state_hash, b.state_hash);
  auto bytes = [](const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  const std::string map_a = bytes(lazy.map_path);
  EXPECT_GT(map_a.size(), 10000u);
  EXPECT_TRUE(map_a == bytes(all.map_path)) << "the maps differ";
  EXPECT_EQ(a.trajectory.size(), b.trajectory.size());
  EXPECT_EQ(a.map_frames, b.map_frames);
  EXPECT_GT(a.map_frames, 100);
  EXPECT_EQ(a.sensors.depth_frames, b.sensors.depth_frames);
  EXPECT_EQ(b.sensors.depth_frames_rendered, b.sensors.depth_frames);
  // The mapper takes one frame in six; the lazy run renders about those (and a few more
  // while the planner relocalises, which it does not do this early).
  EXPECT_LT(a.sensors.depth_frames_rendered, b.sensors.depth_frames / 5);
  EXPECT_GE(a.sensors.depth_frames_rendered, a.map_frames);
}

TEST(Simulation, PersonWalkingIntoAHoveringDroneIsACollision) {
  const ScenarioDef d = loadScenario(adit::test::tempFile("walk_into.lua", R"(
scenario { name = "walk_into", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
person { path = { {0, -6}, {0, 6} }, speed = 1.2, mode = "once", start_delay = 4 }
mission { takeoff(1.0), hold(12), land() }
expect { no_collision() }
)"));
  const RunResult r = runScenario(d, RunOptions{});
  EXPECT_EQ(r.verdict, Verdict::Fail);
  EXPECT_GE(r.metrics.collisions, 1);
  bool person = false;
  for (const auto& c : r.contacts) person = person || (c.kind == ContactKind::Person && c.isCollision());
  EXPECT_TRUE(person);
  ASSERT_TRUE(r.metrics.min_separation_to_people_m.has_value());
  EXPECT_LT(*r.metrics.min_separation_to_people_m, 0.2);  // within reach of the guard rings
}

TEST(Simulation, NumericalBlowUpEndsTheRunAsAnError) {
  ScenarioDef d = shipped("hover.lua");
  d.world.max_speed_mps = 0.2;  // the climb alone exceeds it
  const RunResult r = runScenario(d, RunOptions{});
  EXPECT_EQ(r.verdict, Verdict::Error);
  EXPECT_NE(r.end_reason.find("blow-up"), std::string::npos) << r.end_reason;
  EXPECT_FALSE(r.trajectory.empty());  // what was computed is kept
}

TEST(Simulation, TemporalExpectationsAreJudgedOverTheRun) {
  const ScenarioDef d = loadScenario(adit::test::tempFile("temporal.lua", R"(
scenario { name = "temporal", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mission { takeoff(1.0), hold(2), land() }
expect { eventually(altitude():above(0.9)), always(altitude():below(0.5)), always(speed():below(5)),
         eventually(altitude():above(3)) }
)"));
  const RunResult r = runScenario(d, RunOptions{});
  EXPECT_TRUE(find(r, "eventually(altitude() > 0.9)").passed);
  EXPECT_FALSE(find(r, "always(altitude() < 0.5)").passed);
  EXPECT_TRUE(find(r, "always(speed() < 5)").passed);
  EXPECT_FALSE(find(r, "eventually(altitude() > 3)").passed);
  EXPECT_EQ(r.verdict, Verdict::Fail);
}

TEST(Simulation, VioErrorGrowsWithDistanceFlown) {
  // The same flight pattern out to 3 m and to 30 m, over a few seeds: the T265 model's
  // drift (about 1 % of the distance flown) must show.
  auto meanError = [](double reach) {
    double sum = 0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      ScenarioDef d = loadScenario(adit::test::tempFile("vio_reach.lua", R"(
local reach = param("reach", 3)
scenario { name = "vio_reach", duration = 200 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
sensors { depth = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1.0), go_to { reach, 0, 1, speed = 3 }, go_to { 0, 0, 1, speed = 3 }, land() }
)"),
                                   {{"reach", std::to_string(reach)}});
      d.world.drone.vehicle.vio_wander_m = 0.0;  // the drift with distance alone, not the wander in time
      RunOptions o;
      o.seed = seed;
      const RunResult r = runScenario(d, o);
      EXPECT_GT(r.sensors.distance_flown_m, 2 * reach);
      sum += r.sensors.vio_error_m;
    }
    return sum / 4;
  };
  const double near = meanError(3), far = meanError(30);
  // The drift direction decorrelates over ~10 m flown, so the error grows more slowly than
  // the distance (about 11 m against 66 m flown here: seeds 1..8 give 0.11 m and 0.30 m).
  EXPECT_GT(far, 2 * near);
  EXPECT_GT(far, 0.1);  // ~1 % of 60 m, give or take the wandering direction
  EXPECT_LT(far, 1.5);
}

TEST(Simulation, VideoDoesNotChangeTheRunAndDecodesWithTheExpectedFrames) {
  const ScenarioDef d = shipped("hover.lua");
  const RunResult plain = runScenario(d, RunOptions{});
  RunOptions o;
  o.video_path = adit::test::tempFile("hover_video.mp4", "");
  o.video_width = 640;
  o.video_height = 360;
  const RunResult filmed = runScenario(d, o);
  EXPECT_EQ(plain.state_hash, filmed.state_hash);
  EXPECT_EQ(plain.sim_time_s, filmed.sim_time_s);
  const adit::test::Mp4Info info = adit::test::probeMp4(o.video_path);
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.width, 640);
  EXPECT_EQ(info.height, 360);
  EXPECT_EQ(info.frames, filmed.video_frames);
  EXPECT_NEAR(info.frames, 30.0 * filmed.sim_time_s, 1.0);
}

TEST(Simulation, FlyingOnTheEstimatorHoldsTheHoverAndTracksTheTruth) {
  ScenarioDef d = shipped("hover.lua");
  d.controller_state = ControllerState::Estimator;
  // The EKF against the VIO's noise and latency alone: the vehicle's fitted slow wander
  // (the hover wind test's, bench/calibrate_hover) would move the hover by design.
  d.world.drone.vehicle.vio_wander_m = 0.0;
  const RunResult r = runScenario(d, RunOptions{});
  EXPECT_EQ(r.verdict, Verdict::Pass) << r.end_reason;
  EXPECT_LT(r.sensors.estimate_error_max_m, 0.1);
  EXPECT_LT(r.metrics.max_drift_m->head<2>().norm(), 0.05);
}

TEST(Simulation, EstimatorSurvivesAVioTrackingLossInFrontOfAFeaturelessWall) {
  const ScenarioDef d = loadScenario(adit::test::tempFile("vio_loss.lua", R"(
scenario { name = "vio_loss", duration = 40 }
prop { shape = "box", at = {2.0, 0, 0}, size = {0.2, 8, 5}, material = "concrete" }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0}, yaw = 180, controller_state = "estimator" }
sensors { vio = { tracking_loss = true } }
mission { takeoff(1.0), go_to { 0, 0, 1, yaw = 0 }, hold(6), go_to { 0, 0, 1, yaw = 180 }, hold(3), land() }
expect { no_collision() }
)"));
  // Six to seven seconds on the IMU alone: the error it builds depends on the seed (seeds
  // 1..10 give 0.26 to 1.86 m, median 0.72). Seed 1's 1.86 m takes the drone into the wall
  // 2 m away: the accelerometer bias the filter estimated while VIO wandered (the fitted
  // 0.12 m rms) is wrong by ~0.07 m/s^2 when tracking goes (a weakness of the onboard
  // stack, for issue 18). Judged: every seed loses tracking for over a second, none
  // diverges, at most one of five touches the wall, and the median stays under 0.8 m.
  std::vector<double> errors;
  int passed = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    RunOptions o;
    o.seed = seed;
    const RunResult r = runScenario(d, o);
    if (r.verdict == Verdict::Pass) ++passed;
    EXPECT_NE(r.verdict, Verdict::Error) << "seed " << seed << ": " << r.end_reason;
    EXPECT_GT(r.sensors.vio_lost, 200) << "seed " << seed;  // more than a second without tracking
    EXPECT_LT(r.sensors.estimate_error_max_m, 2.5) << "seed " << seed;
    errors.push_back(r.sensors.estimate_error_max_m);
  }
  EXPECT_GE(passed, 4);
  std::nth_element(errors.begin(), errors.begin() + 2, errors.end());
  EXPECT_LT(errors[2], 0.8);  // the median
}

// Take-off climbs above where the vehicle stands on either state. On the estimated state the
// estimate reads the origin until its first VIO fix: the climb went there (from (5, 1, 0) the
// drone flew 5 m back and landed 4.9 m from the start).
TEST(Simulation, TakeoffOnTheEstimatedStateClimbsAboveTheStart) {
  const std::string body = R"(scenario { name = "est_takeoff", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {5, 1, 0}, controller_state = "estimator" }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff(1.0), hold(3), land() }
expect { returned_to_start(0.3) }
)";
  const RunResult r = runScenario(loadScenario(adit::test::tempFile("est_takeoff.lua", body)), RunOptions{});
  double max_off = 0.0;
  for (const TrajectoryRow& t : r.trajectory)
    max_off = std::max(max_off, (t.p_WB_true.head<2>() - Eigen::Vector2d(5, 1)).norm());
  EXPECT_LT(max_off, 0.3);
  EXPECT_EQ(r.verdict, Verdict::Pass) << r.end_reason;
}

// A collision is any touch but the floor's: a soft push on the ceiling (take-off above it)
// or a slow hit on a box fails no_collision(); no_crash() keeps the impulse threshold.
TEST(Simulation, EveryTouchButTheFloorsIsACollisionAndOnlyHardOnesAreCrashes) {
  const std::string ceiling = R"(scenario { name = "ceiling", duration = 15 }
tunnel { profile = rectangle { width = 4, height = 3.5 }, segments = { straight(20) } }
drone { vehicle = vehicle "prototype_v1", start = {3, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
mission { takeoff { height = 5, through_walls = true }, land() }
expect { no_collision(), no_crash() }
)";
  RunResult r = runScenario(loadScenario(adit::test::tempFile("ceiling.lua", ceiling)), RunOptions{});
  EXPECT_FALSE(find(r, "no_collision()").passed) << find(r, "no_collision()").actual;
  EXPECT_NE(find(r, "no_collision()").actual.find("ceiling"), std::string::npos) << find(r, "no_collision()").actual;
  EXPECT_TRUE(find(r, "no_crash()").passed) << find(r, "no_crash()").actual;
  const std::string box = R"(scenario { name = "box", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
sensors { depth = { enabled = false }, rgb = { enabled = false }, detector = { enabled = false } }
prop { at = {3, 0, 0}, size = {1, 2, 2} }
mission { takeoff(1), go_to { 6, 0, 1, speed = 0.3, through_walls = true }, land() }
expect { no_collision(), no_crash() }
)";
  r = runScenario(loadScenario(adit::test::tempFile("soft_box.lua", box)), RunOptions{});
  EXPECT_FALSE(find(r, "no_collision()").passed);
  EXPECT_NE(find(r, "no_collision()").actual.find("prop"), std::string::npos) << find(r, "no_collision()").actual;
  EXPECT_GT(r.metrics.collisions, 0);
}

namespace {

struct GoToTrack {
  double overshoot_m = 0.0;        // furthest the true position went past the target
  double speed_at_done_mps = 0.0;  // true speed when the step said done (the first Hold row)
};

// Flies go_to from (0, 0, 1) to (len, 0, 1) at the speed on the true state and measures it.
GoToTrack flyGoTo(double len, double speed) {
  const std::string body =
      "scenario { name = \"goto_track\", duration = 40 }\n"
      "drone { vehicle = vehicle \"prototype_v1\", start = {0, 0, 0} }\n"
      "sensors { depth = { enabled = false }, rgb = { enabled = false }, "
      "detector = { enabled = false } }\n"
      "mission { takeoff(1), go_to { " +
      std::to_string(len) + ", 0, 1, speed = " + std::to_string(speed) + " }, hold(4), land() }\n";
  const RunResult r = runScenario(loadScenario(adit::test::tempFile("goto_track.lua", body)), RunOptions{});
  EXPECT_EQ(r.verdict, Verdict::Pass) << r.end_reason;
  GoToTrack g;
  bool done_seen = false;
  for (std::size_t i = 1; i < r.trajectory.size(); ++i) {
    const TrajectoryRow& t = r.trajectory[i];
    g.overshoot_m = std::max(g.overshoot_m, t.p_WB_true.x() - len);
    if (!done_seen && std::string(t.state) == "Hold") {
      const TrajectoryRow& p = r.trajectory[i - 1];
      g.speed_at_done_mps = (t.p_WB_true - p.p_WB_true).norm() / (t.t_s - p.t_s);
      done_seen = true;
    }
  }
  EXPECT_TRUE(done_seen);
  return g;
}

}  // namespace

// go_to tracks its S-curve as PX4's cascade with velocity and acceleration feed-forward does:
// it overshot 0.25 m at 0.5 m/s and 0.66 m at 1.5 m/s, and said done while still moving.
TEST(Simulation, GoToStopsAtItsTargetWithinCentimetresAndIsDoneOnlyWhenStopped) {
  const GoToTrack slow = flyGoTo(6.0, 0.5);
  EXPECT_LT(slow.overshoot_m, 0.05);
  EXPECT_LT(slow.speed_at_done_mps, 0.1);
  const GoToTrack fast = flyGoTo(10.0, 1.5);
  EXPECT_LT(fast.overshoot_m, 0.10);
  EXPECT_LT(fast.speed_at_done_mps, 0.1);
  std::printf("go_to overshoot: %.3f m at 0.5 m/s, %.3f m at 1.5 m/s; speed when done %.3f, %.3f m/s\n",
              slow.overshoot_m, fast.overshoot_m, slow.speed_at_done_mps, fast.speed_at_done_mps);
}
