#include "sim/motion_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace adit;

namespace {

// Steps the profile finely and checks it against its own limits and its integrals.
void expectConsistent(double len, const MotionLimits& l) {
  const MotionProfile p(len, l);
  const double dt = 1e-4;
  MotionSample prev = p.at(0.0);
  double s_int = 0.0, v_int = 0.0;
  for (double t = dt; t <= p.duration_s() + 0.5; t += dt) {
    const MotionSample m = p.at(t);
    EXPECT_LE(m.v_mps, l.v_mps + 1e-9) << "t " << t;
    EXPECT_LE(std::abs(m.a_mps2), l.a_mps2 + 1e-9) << "t " << t;
    EXPECT_LE(std::abs(m.a_mps2 - prev.a_mps2) / dt, l.j_mps3 * (1 + 1e-6) + 1e-6) << "t " << t;
    EXPECT_GE(m.s_m, prev.s_m - 1e-12) << "never backwards, t " << t;
    s_int += 0.5 * (m.v_mps + prev.v_mps) * dt;
    v_int += 0.5 * (m.a_mps2 + prev.a_mps2) * dt;
    prev = m;
  }
  EXPECT_NEAR(s_int, len, 1e-4 * std::max(1.0, len));
  EXPECT_NEAR(v_int, 0.0, 1e-4);
  const MotionSample end = p.at(p.duration_s());
  EXPECT_EQ(end.s_m, len);
  EXPECT_EQ(end.v_mps, 0.0);
  EXPECT_EQ(end.a_mps2, 0.0);
}

}  // namespace

TEST(MotionProfile, ALongMoveCruisesAtItsSpeedWithinEveryLimit) {
  const MotionLimits l{1.5, 1.0, 2.0};
  const MotionProfile p(10.0, l);
  EXPECT_DOUBLE_EQ(p.peak_speed_mps(), 1.5);
  // Ramp: 0.5 s of jerk, 1.0 s at 1 m/s^2, 0.5 s of jerk (2.0 s, 1.5 m); cruise the rest.
  EXPECT_NEAR(p.duration_s(), 2 * 2.0 + (10.0 - 2 * 1.5) / 1.5, 1e-12);
  EXPECT_NEAR(p.at(1.0).a_mps2, 1.0, 1e-12);
  EXPECT_NEAR(p.at(3.0).v_mps, 1.5, 1e-12);
  expectConsistent(10.0, l);
}

TEST(MotionProfile, ShortMovesLowerThePeakAndStillEndAtRest) {
  const MotionLimits l{1.5, 1.0, 2.0};
  for (double len : {0.01, 0.2, 0.5, 1.0, 2.9}) {
    const MotionProfile p(len, l);
    EXPECT_LT(p.peak_speed_mps(), 1.5) << len;
    expectConsistent(len, l);
  }
  expectConsistent(3.0, l);                            // exactly two ramps, no cruise
  expectConsistent(0.3, MotionLimits{0.5, 3.0, 1.0});  // jerk-bound, never reaching a
}

TEST(MotionProfile, AZeroMoveIsAtRestThroughout) {
  const MotionProfile p(0.0, MotionLimits{});
  EXPECT_EQ(p.duration_s(), 0.0);
  EXPECT_EQ(p.at(1.0).s_m, 0.0);
  EXPECT_EQ(p.at(1.0).v_mps, 0.0);
}
