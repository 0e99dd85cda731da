#include "engine/wind.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/errors.hpp"

using namespace adit;

namespace {
FanDef fan() {
  FanDef f;
  f.p_W = Eigen::Vector3d(0, 0, 1);
  f.dir_W = Eigen::Vector3d::UnitX();
  f.speed_mps = 3.0;
  f.ref_distance_m = 2.0;
  return f;
}
}  // namespace

TEST(Wind, JetHasTheGivenSpeedAtTheReferenceDistance) {
  EXPECT_NEAR(fanMeanVelocity(fan(), Eigen::Vector3d(2, 0, 1)).x(), 3.0, 1e-12);
}

TEST(Wind, JetDecaysAlongTheAxis) {
  const FanDef f = fan();
  double prev = 1e9;
  for (double s = 0.0; s < 20.0; s += 0.5) {
    const double u = fanMeanVelocity(f, Eigen::Vector3d(s, 0, 1)).x();
    EXPECT_LT(u, prev);
    prev = u;
  }
  // Far field: speed ~ 1 / distance from the virtual origin.
  const double x0 = jetVirtualOrigin(f);
  EXPECT_NEAR(jetCentrelineSpeed(f, 10.0) * (10.0 + x0), 3.0 * (2.0 + x0), 1e-9);
}

TEST(Wind, JetSpreadsRadiallyAndWidensWithDistance) {
  const FanDef f = fan();
  auto halfWidth = [&](double s) {
    const double u0 = fanMeanVelocity(f, Eigen::Vector3d(s, 0, 1)).x();
    double r = 0;
    while (fanMeanVelocity(f, Eigen::Vector3d(s, r, 1)).x() > u0 / 2) r += 0.001;
    return r;
  };
  EXPECT_LT(fanMeanVelocity(f, Eigen::Vector3d(2, 0.5, 1)).x(), fanMeanVelocity(f, Eigen::Vector3d(2, 0, 1)).x());
  EXPECT_GT(halfWidth(6.0), halfWidth(2.0));
  EXPECT_NEAR(halfWidth(2.0), f.spread_rate * (2.0 + jetVirtualOrigin(f)), 2e-3);
}

TEST(Wind, NoWindBehindTheFan) { EXPECT_EQ(fanMeanVelocity(fan(), Eigen::Vector3d(-1, 0, 1)).norm(), 0.0); }

TEST(Wind, TurbulenceHasTheConfiguredIntensityAndIsSeeded) {
  const FanDef f = fan();
  WindField a({f}, 7), b({f}, 7), c({f}, 8);
  const Eigen::Vector3d p(2, 0, 1);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  bool differs = false;
  for (int k = 0; k < n; ++k) {
    a.step(k * 0.001, 0.001);
    b.step(k * 0.001, 0.001);
    c.step(k * 0.001, 0.001);
    const double u = a.airVelocity(p).x();
    ASSERT_EQ(u, b.airVelocity(p).x());
    differs = differs || u != c.airVelocity(p).x();
    sum += u;
    sum2 += u * u;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 3.0, 0.1);
  EXPECT_NEAR(sd, f.turbulence_intensity * 3.0, 0.3 * f.turbulence_intensity * 3.0);
  EXPECT_TRUE(differs);
}

TEST(Wind, FansAddUpAndSwitchOnAtTheirTime) {
  FanDef f1 = fan(), f2 = fan();
  f1.turbulence_intensity = f2.turbulence_intensity = 0.0;
  f2.on_at_s = 5.0;
  WindField w({f1, f2}, 1);
  const Eigen::Vector3d p(2, 0, 1);
  w.step(1.0, 0.001);
  EXPECT_NEAR(w.airVelocity(p).x(), 3.0, 1e-12);
  w.step(5.0, 0.001);
  EXPECT_NEAR(w.airVelocity(p).x(), 6.0, 1e-12);
}

TEST(Wind, AFanThatCannotBlowIsRefusedFromCPlusPlusAsFromLua) {
  FanDef f = fan();
  f.speed_mps = -1;
  try {
    WindField w({fan(), f}, 1);
    FAIL() << "a negative fan speed was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "fan[2].speed: must be >= 0");
  }
  f = fan();
  f.dir_W = Eigen::Vector3d::Zero();
  EXPECT_THROW(WindField({f}, 1), InputError);
  f = fan();
  f.turbulence_time_s = 0;
  EXPECT_THROW(WindField({f}, 1), InputError);
  f = fan();
  f.speed_mps = std::nan("");
  EXPECT_THROW(WindField({f}, 1), InputError);
}

TEST(Wind, EventsChangeTheFansStateNeverItsDef) {
  WindField w({fan()}, 1);
  w.switchFan(0, false, 0.0);
  w.setFanSpeed(0, 5.0);
  EXPECT_EQ(w.fans()[0].speed_mps, 3.0);
  EXPECT_EQ(w.fans()[0].on_at_s, 0.0);
  EXPECT_EQ(w.state(0).speed_mps, 5.0);
  EXPECT_TRUE(std::isinf(w.state(0).on_at_s));
  w.step(1.0, 0.001);
  EXPECT_EQ(w.airVelocity({2, 0, 1}), Eigen::Vector3d::Zero());  // off
  w.switchFan(0, true, 1.0);
  w.step(1.001, 0.001);
  EXPECT_GT(w.airVelocity({2, 0, 1}).x(), 0.0);  // on again
  // The jet blows at the state's speed: at the reference distance on the axis, 5 m/s.
  EXPECT_NEAR(fanMeanVelocity(w.fans()[0], {2, 0, 1}, w.state(0).speed_mps).x(), 5.0, 1e-9);
  EXPECT_THROW(w.setFanSpeed(0, -2.0), InputError);
}
