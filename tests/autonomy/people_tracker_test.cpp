#include "autonomy/people_tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace adit::autonomy;

namespace {
// The detection a camera at the origin (looking along +x, level) makes of a point.
Detection seen(const Eigen::Vector3d& p_W, double body_depth) {
  // Optical frame: z = world x, x = -world y, y = -world z.
  const Eigen::Vector3d c(-p_W.y(), -p_W.z(), p_W.x());
  Detection d;
  d.azimuth_rad = -std::atan(c.x() / c.z());
  d.elevation_rad = -std::atan(c.y() / c.z());
  d.range_m = c.norm() - body_depth;
  d.confidence = 0.9;
  return d;
}
Eigen::Isometry3d opticalFrame() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);  // optical x = world -y
  R.col(1) = Eigen::Vector3d(0, 0, -1);  // optical y = world -z
  R.col(2) = Eigen::Vector3d(1, 0, 0);   // optical z = world x
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  return T;
}
}  // namespace

TEST(PeopleTracker, DetectionPointInvertsTheBearingAndRange) {
  const Eigen::Vector3d p(5, 1.2, -0.3);
  const Detection d = seen(p, 0.15);
  EXPECT_LT((detectionPoint(d, opticalFrame(), 0.15) - p).norm(), 1e-9);
}

TEST(PeopleTracker, ConfirmsAWalkerAndEstimatesItsVelocity) {
  TrackerDef def;
  PeopleTracker t(def);
  StateEstimate x;  // camera pose = body pose here
  for (int k = 0; k < 30; ++k) {
    DetectionSample s;
    s.t_us = static_cast<std::uint64_t>(k) * 100000;  // 10 Hz
    s.T_BC = opticalFrame();
    const Eigen::Vector3d p(6.0 - 0.1 * k, 1.0, 0.0);  // walking toward the camera at 1 m/s
    s.detections.push_back(seen(p, def.body_depth_m));
    t.update(s, x);
    if (k == 0) {
      EXPECT_TRUE(t.people(s.t_us).empty());  // one sighting is not a person yet
    }
  }
  const auto people = t.people(2900000);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_NEAR(people[0].p_W.x(), 3.1, 0.05);
  EXPECT_NEAR(people[0].v_W.x(), -1.0, 0.1);
  EXPECT_NEAR(people[0].v_W.y(), 0.0, 0.05);
  EXPECT_EQ(t.tracksStarted(), 1);
}

TEST(PeopleTracker, KeepsTwoPeopleApartAndForgetsOnesNoLongerSeen) {
  TrackerDef def;
  PeopleTracker t(def);
  StateEstimate x;
  for (int k = 0; k < 10; ++k) {
    DetectionSample s;
    s.t_us = static_cast<std::uint64_t>(k) * 100000;
    s.T_BC = opticalFrame();
    s.detections.push_back(seen({5, 1.5, 0}, def.body_depth_m));
    s.detections.push_back(seen({5, -1.5, 0}, def.body_depth_m));
    t.update(s, x);
  }
  EXPECT_EQ(t.people(1000000).size(), 2u);
  DetectionSample later;
  later.t_us = 1000000 + static_cast<std::uint64_t>(def.forget_s * 1e6) + 100000;
  t.update(later, x);
  EXPECT_TRUE(t.people(later.t_us).empty());
}

// A person standing 8 m ahead, seen at 10 Hz with the detector's 5 % range noise: the track
// stands. (The alpha-beta filter it replaced gave such tracks up to 3 m/s toward the
// vehicle, which then stepped aside onto a forklift.)
TEST(PeopleTracker, APersonStandingFarAheadWithNoisyRangesStands) {
  TrackerDef def;
  double worst = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    PeopleTracker t(def);
    StateEstimate x;
    std::uint64_t state = seed * 0x9e3779b97f4a7c15ull;
    auto uniform = [&]() {  // splitmix64, portable
      std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      return ((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    };
    for (int k = 0; k < 60; ++k) {
      DetectionSample s;
      s.t_us = static_cast<std::uint64_t>(k) * 100000;
      s.T_BC = opticalFrame();
      Detection d = seen({8.0, 0.5, 0.0}, def.body_depth_m);
      const double gauss = std::sqrt(-2 * std::log(1 - uniform())) * std::cos(2 * M_PI * uniform());
      d.range_m *= 1.0 + 0.05 * gauss;
      s.detections.push_back(d);
      t.update(s, x);
      for (const PersonTrack& p : t.people(s.t_us))
        if (p.hits >= PersonTrack::kVelocityHits) worst = std::max(worst, p.v_W.norm());
    }
  }
  EXPECT_LT(worst, 0.8);
}
