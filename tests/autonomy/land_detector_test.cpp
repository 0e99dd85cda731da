// The flight controller's land detector: landed while it stands (armed or not), in the air
// from the moment it climbs, and landed again one trigger time after a descent stops on the
// ground, not before.
#include <gtest/gtest.h>

#include "autonomy/land_detector.hpp"

using namespace adit::autonomy;

namespace {

constexpr double kHover = 11.8;  // N

LandDetectorInput at(double t_s, double z, double vz, double vz_sp = 0.0, double collective = kHover,
                     bool armed = true) {
  LandDetectorInput in;
  in.t_us = static_cast<std::uint64_t>(t_s * 1e6 + 0.5);
  in.armed = armed;
  in.z_W = z;
  in.v_WB = {0, 0, vz};
  in.v_sp_WB = {0, 0, vz_sp};
  in.collective_N = collective;
  in.hover_N = kHover;
  return in;
}

}  // namespace

TEST(LandDetector, StandingArmedIsLandedAndAClimbIsNot) {
  LandDetector d;
  d.update(at(0.0, 0.0, 0.0, 0.0, 0.0, false));
  EXPECT_TRUE(d.landed());
  for (double t = 0.01; t < 3.0; t += 0.01) {  // armed, hover thrust pressing on the ground
    d.update(at(t, 0.002, 0.0));
    ASSERT_TRUE(d.landed()) << t;
  }
  d.update(at(3.0, 0.10, 0.3));
  EXPECT_TRUE(d.landed());  // 10 cm up, slowly: not yet
  d.update(at(3.01, 0.16, 0.3));
  EXPECT_FALSE(d.landed());
}

TEST(LandDetector, HoveringIsNeverLanded) {
  LandDetector d;
  d.update(at(0.0, 0.0, 0.0));
  d.update(at(0.1, 0.0, 0.8));  // a fast climb
  ASSERT_FALSE(d.landed());
  for (double t = 0.2; t < 10.0; t += 0.01) {
    d.update(at(t, 1.2, 0.0));
    ASSERT_FALSE(d.landed()) << t;
  }
}

TEST(LandDetector, ADescentThatStopsOnTheGroundIsLandedAfterTheTriggerTime) {
  LandDetector d;
  d.update(at(0.0, 0.0, 0.0));
  d.update(at(0.1, 1.0, 1.0));
  ASSERT_FALSE(d.landed());
  double t = 0.2;
  for (double z = 1.0; z > 0.0; z -= 0.004, t += 0.01) {  // descending at 0.4 m/s as commanded
    d.update(at(t, z, -0.4, -0.4));
    ASSERT_FALSE(d.landed()) << t;
  }
  const double touch = t;
  for (; t < touch + 0.99; t += 0.01) {  // on the ground, still commanded down
    d.update(at(t, 0.0, 0.0, -0.4));
    ASSERT_FALSE(d.landed()) << t - touch;
  }
  d.update(at(touch + 1.001, 0.0, 0.0, -0.4));
  EXPECT_TRUE(d.landed());
}

TEST(LandDetector, LowThrustAtRestIsGroundContactAndDisarmingIsLanded) {
  LandDetector d;
  d.update(at(0.0, 0.0, 0.0));
  d.update(at(0.1, 0.5, 1.0));
  ASSERT_FALSE(d.landed());
  d.update(at(0.2, 0.0, 0.0, 0.0, 0.2 * kHover));
  d.update(at(1.19, 0.0, 0.0, 0.0, 0.2 * kHover));
  EXPECT_FALSE(d.landed());
  d.update(at(1.2, 0.0, 0.0, 0.0, 0.2 * kHover));
  EXPECT_TRUE(d.landed());
  LandDetector e;
  e.update(at(0.0, 0.0, 0.0));
  e.update(at(0.1, 2.0, 1.0));
  ASSERT_FALSE(e.landed());
  e.update(at(0.2, 2.0, 0.0, 0.0, kHover, false));
  EXPECT_TRUE(e.landed());
}
