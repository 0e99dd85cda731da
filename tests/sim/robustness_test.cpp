// Every expectation's robustness (how far it was from failing), against the same quantity
// followed tick by tick by an observer of the run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "../support/temp_file.hpp"
#include "sim/simulation.hpp"

using namespace adit;

namespace {

const ExpectationResult& find(const RunResult& r, const std::string& name) {
  for (const auto& e : r.expectations)
    if (e.name == name) return e;
  throw std::runtime_error("no expectation " + name);
}

double robustness(const RunResult& r, const std::string& name) {
  const ExpectationResult& e = find(r, name);
  if (!e.robustness) throw std::runtime_error(name + ": no robustness");
  return *e.robustness;
}

}  // namespace

TEST(Robustness, ComparisonsMeasureTheirMarginOverTheRunByTheirTemporalOperator) {
  const ScenarioDef d = loadScenario(adit::test::tempFile("margins.lua", R"(
scenario { name = "margins", duration = 20 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mission { takeoff(1.0), hold(2), land() }
expect { eventually(altitude():above(0.9)), always(altitude():below(0.5)), always(speed():below(5)),
         eventually(altitude():above(3)), never(altitude():above(2)), within(4, altitude():above(0.9)),
         sim_time():above(3), returned_to_start(0.5), no_crash(), state "Landed",
         check("high enough", function(s) return s.z > 0, s.z + 1 end) }
)"));
  double max_alt = -std::numeric_limits<double>::infinity(), max_alt_by_4 = max_alt;
  RunOptions opt;
  opt.observer = [&](const TickView& v) {
    if (v.last) return;
    const double alt = v.world.drone().p_WB.z() - v.world.def().drone.start_W.z();
    max_alt = std::max(max_alt, alt);
    if (v.world.time_s() <= 4 + 1e-9) max_alt_by_4 = std::max(max_alt_by_4, alt);
  };
  const RunResult r = runScenario(d, opt);
  ASSERT_GT(max_alt, 0.9);
  EXPECT_DOUBLE_EQ(robustness(r, "eventually(altitude() > 0.9)"), max_alt - 0.9);
  EXPECT_DOUBLE_EQ(robustness(r, "always(altitude() < 0.5)"), 0.5 - max_alt);  // the worst, not the first breach
  EXPECT_DOUBLE_EQ(robustness(r, "always(speed() < 5)"), 5 - r.metrics.max_speed_mps);
  EXPECT_DOUBLE_EQ(robustness(r, "eventually(altitude() > 3)"), max_alt - 3);
  EXPECT_DOUBLE_EQ(robustness(r, "never(altitude() > 2)"), 2 - max_alt);
  EXPECT_DOUBLE_EQ(robustness(r, "within(4, altitude() > 0.9)"), max_alt_by_4 - 0.9);
  EXPECT_DOUBLE_EQ(robustness(r, "sim_time() > 3"), r.sim_time_s - 3);
  ASSERT_TRUE(r.metrics.distance_from_start_at_land_m);
  EXPECT_DOUBLE_EQ(robustness(r, "returned_to_start(0.5)"), 0.5 - *r.metrics.distance_from_start_at_land_m);
  double hardest = 0.0;
  for (const ContactEvent& c : r.contacts) hardest = std::max(hardest, c.peak_impulse_Ns);
  EXPECT_GT(hardest, 0.0);  // it stood on the floor
  EXPECT_DOUBLE_EQ(robustness(r, "no_crash()"), d.world.drone.vehicle.crash_impulse_Ns - hardest);
  EXPECT_FALSE(find(r, "state \"Landed\"").robustness);  // a state has no margin
  EXPECT_FALSE(find(r, "mission_completed").robustness);
  // A user check's robustness is the number it returned (at the end: z + 1 on the floor).
  EXPECT_NEAR(robustness(r, "high enough"), 1.0 + r.trajectory.back().p_WB_true.z(), 0.01);
  // The sign says pass or fail.
  for (const ExpectationResult& e : r.expectations)
    if (e.robustness && e.name != "high enough") {
      EXPECT_EQ(e.passed, *e.robustness > 0) << e.name;
    }
}

TEST(Robustness, NoCollisionIsTheSmallestClearanceAndNotAboveZeroOnceTouched) {
  // The drone takes off beside a crate, flies 3 m on and hovers while a person walks past,
  // 0.7 m to its side (then, in the second run, into it). The person comes closer than the
  // crate was, while the samples are being skipped.
  const char* kScenario = R"(
scenario { name = "pass_by", duration = 30 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
person { path = { {-4, %s}, {8, %s} }, speed = 0.8, mode = "once", start_delay = 6 }
prop { name = "crate", at = {0, -1.0, 0}, size = {1, 0.4, 2} }
mission { takeoff(1.0), go_to { 3, 0, 1 }, hold(12), land() }
expect { no_collision() }
)";
  for (const char* y : {"0.7", "0.0"}) {
    char text[1024];
    std::snprintf(text, sizeof text, kScenario, y, y);
    const ScenarioDef d = loadScenario(adit::test::tempFile("pass_by.lua", text));
    // The clearance every 10 ms of simulated time, as the monitors sample it, but without
    // the samples they skip (they skip one only when it cannot be below the smallest so far).
    double every = std::numeric_limits<double>::infinity(), next = 0.0;
    RunOptions opt;
    opt.observer = [&](const TickView& v) {
      const double t = v.world.time_s();
      if (v.last || t < next - 1e-9) return;
      next = t + kScriptPollPeriod_s;
      every = std::min(every, v.world.clearance(kClearanceCap_m));
    };
    const RunResult r = runScenario(d, opt);
    ASSERT_TRUE(r.metrics.min_clearance_m) << y;
    const double rob = robustness(r, "no_collision()");
    if (std::string(y) == "0.7") {
      EXPECT_TRUE(find(r, "no_collision()").passed);
      EXPECT_DOUBLE_EQ(*r.metrics.min_clearance_m, every);
      EXPECT_DOUBLE_EQ(rob, every);
      EXPECT_GT(rob, 0.05);
      EXPECT_LT(rob, 0.3);  // the person passes closer than the crate was (0.48 m)
    } else {
      EXPECT_FALSE(find(r, "no_collision()").passed);
      EXPECT_LE(rob, 0.0);
      EXPECT_LE(*r.metrics.min_clearance_m, 0.01);
    }
  }
}
