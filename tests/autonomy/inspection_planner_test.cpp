// The planner's state machine on small synthetic maps, flown by a perfect controller (the
// vehicle is where the setpoint says), so every transition of DESIGN.md section 1 is seen.
#include "autonomy/inspection_planner.hpp"
#include "autonomy/geometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "synthetic_map.hpp"

using namespace adit::autonomy;
using adit::radians;
using adit::test::Corridor;
using adit::test::makeCorridor;
using adit::test::setBox;

namespace {

struct Flight {
  std::shared_ptr<octomap::OcTree> map;
  PlannerDef def;
  PeopleTracker tracker;
  std::unique_ptr<InspectionPlanner> planner;
  StateEstimate x;
  std::uint64_t t_us = 0;
  int map_version = 0;

  explicit Flight(std::shared_ptr<octomap::OcTree> m, PlannerDef d = {}) : map(std::move(m)), def(d) {
    planner = std::make_unique<InspectionPlanner>(def, map, 1);
    x.p_WB = {0, 0, 1};
    planner->begin(t_us, x, {0, 0, 0});
  }
  void step() {
    const Setpoint sp = planner->update(t_us, x, tracker, map_version);
    x.p_WB = sp.p_WB;
    x.q_WB = Eigen::AngleAxisd(sp.yaw_rad, Eigen::Vector3d::UnitZ());
    t_us += 10000;  // 100 Hz
  }
  // Flies until the planner enters `s` (true) or the time runs out (false).
  bool until(PlannerState s, double max_s = 600) {
    const std::uint64_t end = t_us + static_cast<std::uint64_t>(max_s * 1e6);
    while (t_us < end && !planner->finished()) {
      step();
      if (planner->state() == s) return true;
    }
    return planner->state() == s;
  }
  void finish(double max_s = 900) {
    const std::uint64_t end = t_us + static_cast<std::uint64_t>(max_s * 1e6);
    while (t_us < end && !planner->finished()) step();
  }
  // The forward camera's detector reports a person centred at p_W (exact bearing and range).
  void see(const Eigen::Vector3d& p_W) {
    Eigen::Isometry3d T_BC = Eigen::Isometry3d::Identity();
    T_BC.linear().col(0) = Eigen::Vector3d(0, -1, 0);
    T_BC.linear().col(1) = Eigen::Vector3d(0, 0, -1);
    T_BC.linear().col(2) = Eigen::Vector3d(1, 0, 0);
    DetectionSample s;
    s.t_us = t_us;
    s.T_BC = T_BC;
    const Eigen::Vector3d c = (x.q_WB * T_BC.linear()).transpose() * (p_W - x.p_WB);
    Detection d;
    d.azimuth_rad = -std::atan(c.x() / c.z());
    d.elevation_rad = -std::atan(c.y() / c.z());
    d.range_m = c.norm() - TrackerDef{}.body_depth_m;
    s.detections.push_back(d);
    tracker.update(s, x);
  }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (PlannerState s : planner->statesEntered()) out.push_back(plannerStateName(s));
    return out;
  }
};

bool inOrder(const std::vector<std::string>& seen, const std::vector<std::string>& want) {
  std::size_t k = 0;
  for (const auto& s : seen)
    if (k < want.size() && s == want[k]) ++k;
  return k == want.size();
}

}  // namespace

// Init climbs and builds the first map looking all around: it turns to see where each side
// wall begins (120 deg right, then through the back to 120 deg left, the views it takes
// again at home) and back to the way in, so every heading is seen once.
TEST(InspectionPlanner, InitClimbsLooksAroundThenGoesForward) {
  Flight f(makeCorridor({}));
  EXPECT_EQ(f.planner->state(), PlannerState::Init);
  std::vector<bool> seen(36, false);  // 10 deg bins
  while (f.planner->state() == PlannerState::Init && f.t_us < 60000000) {
    f.step();
    const Eigen::Vector3d fwd = f.x.q_WB * Eigen::Vector3d::UnitX();
    const double yaw = std::atan2(fwd.y(), fwd.x());
    seen[std::min(35, static_cast<int>((yaw + M_PI) / (2 * M_PI) * 36))] = true;
  }
  EXPECT_EQ(f.planner->state(), PlannerState::Forward);
  EXPECT_NEAR(f.x.p_WB.z(), 1.0, 1e-6);
  EXPECT_EQ(std::count(seen.begin(), seen.end(), true), 36);
  EXPECT_GT(f.t_us * 1e-6, 2 * M_PI / 0.3);
}

TEST(InspectionPlanner, ForwardAddsOneMetrePathsWhileFreeAndGathersInfoAtTheDeadEnd) {
  Flight f(makeCorridor({20.0}));
  ASSERT_TRUE(f.until(PlannerState::Forward));
  ASSERT_TRUE(f.until(PlannerState::AfterInfoGatherForward));
  // It stopped where a new metre plus the front safe distance no longer fits before the wall.
  const double wall = -1.0 + 20.0;
  EXPECT_LT(f.x.p_WB.x(), wall - f.def.front_safe_m);
  EXPECT_GT(f.x.p_WB.x(), wall - f.def.front_safe_m - f.def.new_path_m - 0.5);
  EXPECT_NEAR(f.x.p_WB.y(), 0.0, 0.3);
}

TEST(InspectionPlanner, AfterInfoGatherForwardGoesBackToForwardWhenAWayOpens) {
  auto map = makeCorridor({20.0});
  setBox(*map, {8.0, -2.0, 0.0}, {8.2, 2.0, 4.0}, true);  // a wall across the corridor
  Flight f(map);
  ASSERT_TRUE(f.until(PlannerState::AfterInfoGatherForward));
  EXPECT_LT(f.x.p_WB.x(), 8.0 - f.def.front_safe_m);
  // While it looks around, the wall turns out to be gone (the map says so).
  setBox(*map, {8.0, -2.0, 0.0}, {8.2, 2.0, 4.0}, false);
  ++f.map_version;
  ASSERT_TRUE(f.until(PlannerState::Forward));
  ASSERT_TRUE(f.until(PlannerState::AfterInfoGatherForward));
  EXPECT_GT(f.x.p_WB.x(), 12.0);  // on to the real dead end
}

TEST(InspectionPlanner, DeadEndLeadsToPreInspectionInspectionBackwardAndStop) {
  Flight f(makeCorridor({16.0}));
  f.finish();
  ASSERT_TRUE(f.planner->finished());
  const auto seen = f.names();
  EXPECT_TRUE(
      inOrder(seen, {"Init", "Forward", "AfterInfoGatherForward", "PreInspection", "Inspection", "Backward", "Stop"}));
  EXPECT_EQ(seen.back(), "Stop");
  EXPECT_LT((f.x.p_WB - Eigen::Vector3d(0, 0, 1)).norm(), f.def.home_tolerance_m * 2);  // home
  EXPECT_GE(f.planner->stats().rrt_calls, 1);
  EXPECT_EQ(f.planner->stats().stop_reason, "");
}

TEST(InspectionPlanner, ZigzagCoversTheDeadEndFaceFromWithinThreeMetres) {
  Corridor c{16.0};
  Flight f(makeCorridor(c));
  ASSERT_TRUE(f.until(PlannerState::Inspection));
  const auto& zz = f.planner->zigzag();
  ASSERT_GE(zz.size(), 4u);
  // Every waypoint faces the face at the standoff.
  const double face_x = c.x0_m + c.length_m;
  for (const auto& w : zz) EXPECT_NEAR(face_x - w.x(), f.def.standoff_m, 0.15);
  // The camera's footprints along the zigzag (sampled every 0.1 m) cover the face.
  std::vector<Eigen::Vector3d> poses;
  for (std::size_t i = 1; i < zz.size(); ++i)
    for (double s = 0; s <= 1.0; s += 0.02) poses.push_back(zz[i - 1] + s * (zz[i] - zz[i - 1]));
  const double th = std::tan(0.5 * f.def.camera_hfov_deg * M_PI / 180),
               tv = std::tan(0.5 * f.def.camera_vfov_deg * M_PI / 180);
  int covered = 0, total = 0;
  for (double y = -c.width_m / 2 + 0.1; y < c.width_m / 2; y += 0.2)
    for (double z = 0.1; z < c.height_m; z += 0.2) {
      ++total;
      for (const auto& p : poses) {
        const double d = face_x - p.x();
        if (d <= 3.0 && std::abs(y - p.y()) <= d * th && std::abs(z - p.z()) <= d * tv &&
            std::hypot(d, std::hypot(y - p.y(), z - p.z())) <= 3.0) {
          ++covered;
          break;
        }
      }
    }
  EXPECT_GE(static_cast<double>(covered) / total, 0.9) << covered << " of " << total;
}

TEST(InspectionPlanner, LongWayHomeAlternatesBackwardWithLookingAround) {
  PlannerDef def;
  def.backward_max_m = 6.0;
  Flight f(makeCorridor({18.0}), def);
  ASSERT_TRUE(f.until(PlannerState::Backward));
  ASSERT_TRUE(f.until(PlannerState::AfterInfoGatherBackward));
  ASSERT_TRUE(f.until(PlannerState::Backward));
  f.finish();
  EXPECT_EQ(f.names().back(), "Stop");
  EXPECT_LT((f.x.p_WB - Eigen::Vector3d(0, 0, 1)).norm(), 0.6);
}

TEST(InspectionPlanner, StopsWhenNoPathLeadsBackToTheStart) {
  auto map = makeCorridor({16.0});
  PlannerDef def;
  def.rrt_iterations = 3000;
  Flight f(map, def);
  ASSERT_TRUE(f.until(PlannerState::Inspection));
  setBox(*map, {4.0, -2.0, 0.0}, {4.3, 2.0, 4.0}, true);  // the way back is walled off
  ++f.map_version;
  f.finish();
  EXPECT_EQ(f.names().back(), "Stop");
  EXPECT_EQ(f.planner->stats().stop_reason, "no path to the start");
  EXPECT_GT(f.x.p_WB.x(), 4.3);
}

TEST(InspectionPlanner, BacksAwayFromAPersonAndHoldsUntilTheWayIsClear) {
  Flight f(makeCorridor({20.0}));
  ASSERT_TRUE(f.until(PlannerState::Forward));
  while (f.x.p_WB.x() < 4.0) f.step();
  // A person appears 1.2 m ahead and stands there for 5 s, then is gone.
  const Eigen::Vector3d person = f.x.p_WB + Eigen::Vector3d(1.2, 0, -0.1);
  const double x_seen = f.x.p_WB.x();
  double min_d = 1e9;
  const std::uint64_t t_gone = f.t_us + 5000000;
  while (f.t_us < t_gone) {
    if (f.t_us % 100000 == 0) f.see(person);
    f.step();
    min_d = std::min(min_d, (f.x.p_WB - person).head<2>().norm());
  }
  EXPECT_GE(f.planner->stats().person_holds, 1);
  EXPECT_GE(f.planner->stats().person_retreats, 1);
  EXPECT_LT(f.x.p_WB.x(), x_seen);  // it backed away
  EXPECT_GT(min_d, 1.0);
  // Gone: the track is forgotten and the flight resumes.
  ASSERT_TRUE(f.until(PlannerState::AfterInfoGatherForward, 200));
  EXPECT_GT(f.x.p_WB.x(), 14.0) << f.x.p_WB.transpose() << " " << f.planner->stats().person_retreats << " "
                                << ::testing::PrintToString(f.names());
}

namespace {
// Flies forward while a person, seen from far behind, walks along the left wall from x = 10
// to 12 and is then gone; returns the vehicle's lowest y (rightmost) between x = 9.5 and 12.5.
double rightmostPassingTheWalkway(PlannerDef def) {
  Flight f(makeCorridor({20.0}), def);
  if (!f.until(PlannerState::Forward)) return 1e9;
  while (f.x.p_WB.x() < 3.0) f.step();
  const std::uint64_t t0 = f.t_us;
  while (f.t_us < t0 + 4000000) {
    if (f.t_us % 100000 == 0) {
      f.see(Eigen::Vector3d(10.0 + 0.5 * (f.t_us - t0) * 1e-6, 1.3, 0.9));
    }
    f.step();
  }
  double lowest = 1e9;
  while (f.x.p_WB.x() < 12.5 && !f.planner->finished() && f.t_us < t0 + 300000000) {
    f.step();
    if (f.x.p_WB.x() > 9.5) lowest = std::min(lowest, f.x.p_WB.y());
  }
  return lowest;
}
}  // namespace

TEST(InspectionPlanner, KeepsAwayFromWhereAPersonWasSeenWalking) {
  // The walker (y = 1.3) may come back, from behind; passing there the vehicle keeps the
  // walkway distance (2 m, so y <= -0.7) as far as the side safe distance to the right wall
  // (1.5 m, y >= -0.5) allows: the two are weighed equally (2 m is the default). With it off
  // or set low it flies the middle.
  const double passing = rightmostPassingTheWalkway(PlannerDef{});
  EXPECT_LT(passing, -0.45);
  EXPECT_GT(passing, -0.8);  // not pressed against the wall
  PlannerDef low;
  low.walkway_pass_m = 0.5;
  EXPECT_GT(rightmostPassingTheWalkway(low), -0.3);
  PlannerDef off;
  off.walkway_pass_m = 0.0;
  EXPECT_GT(rightmostPassingTheWalkway(off), -0.3);
}

namespace {
// Flies forward past a walkway along the left wall (a walker seen at y = 1.3, x = 10..12),
// and at x = 5 someone 3 m ahead crosses from the right (y = -0.8) toward the left wall at
// 0.4 m/s, seen until they reach it; returns the vehicle's highest y (leftmost) over the
// next 12 s.
double leftmostPassingACrosser(PlannerDef def) {
  Flight f(makeCorridor({20.0}), def);
  if (!f.until(PlannerState::Forward)) return 1e9;
  while (f.x.p_WB.x() < 3.0) f.step();
  std::uint64_t t0 = f.t_us;
  while (f.t_us < t0 + 4000000) {
    if (f.t_us % 100000 == 0) f.see(Eigen::Vector3d(10.0 + 0.5 * (f.t_us - t0) * 1e-6, 1.3, 0.9));
    f.step();
  }
  while (f.x.p_WB.x() < 5.0 && f.t_us < t0 + 300000000) f.step();
  t0 = f.t_us;
  const double x_cross = f.x.p_WB.x() + 3.0;
  double highest = -1e9;
  while (f.t_us < t0 + 12000000 && !f.planner->finished()) {
    const double y = -0.8 + 0.4 * (f.t_us - t0) * 1e-6;
    if (y < 1.5 && f.t_us % 100000 == 0) f.see(Eigen::Vector3d(x_cross, y, 0.9));
    f.step();
    highest = std::max(highest, f.x.p_WB.y());
  }
  return highest;
}
}  // namespace

// A leg's end steps aside for the people ahead where they will be, on the tracker's
// velocity, and not into a walkway: a crosser heading for the left wall is passed behind,
// on the right, clear of where the walker along that wall was seen. (Shifted away from
// where the crosser was, the leg's end went left with them, to y = 0.7, 0.6 m from the
// walkway.)
TEST(InspectionPlanner, PassesACrosserBehindAndClearOfAWalkway) {
  EXPECT_LT(leftmostPassingACrosser(PlannerDef{}), 0.2);
}

namespace {
// Flies Forward for 60 s, a person seen for 4 s on the way at x = 6..8, 1.3 m left, walking
// (vx, vy); returns the looks behind and the largest yaw, in degrees, from the way forward.
std::pair<int, double> looksBehind(PlannerDef def, double vx, double vy) {
  Flight f(makeCorridor({30.0}), def);
  if (!f.until(PlannerState::Forward)) return {-1, 0.0};
  const std::uint64_t t0 = f.t_us;
  double most = 0.0;
  while (f.t_us < t0 + 60000000 && f.planner->state() == PlannerState::Forward) {
    const double t = (f.t_us - t0) * 1e-6;
    if (t < 4.0 && f.t_us % 100000 == 0) f.see(Eigen::Vector3d(6.0 + vx * t, 1.3 + vy * t, 0.9));
    f.step();
    const double yaw = std::atan2(2.0 * f.x.q_WB.w() * f.x.q_WB.z(), 1.0 - 2.0 * f.x.q_WB.z() * f.x.q_WB.z());
    if (std::abs(yaw) > std::abs(most)) most = yaw;
  }
  return {f.planner->stats().look_behinds, most * 180.0 / M_PI};
}
}  // namespace

// With look_behind set, someone seen walking along the tunnel makes the vehicle look behind
// before a leg, once the time has passed: 150 deg toward their side (left) and back, so the
// camera's 70 deg pass straight behind. Someone crossing, or the option off (the default):
// no look.
TEST(InspectionPlanner, LooksBehindWhereSomeoneWalksAlongTheWay) {
  PlannerDef def;
  def.look_behind_s = 20.0;
  const auto [looks, yaw_deg] = looksBehind(def, 0.6, 0.0);
  EXPECT_GE(looks, 2);  // at 20 s and again after 40 s of the minute
  EXPECT_LE(looks, 3);
  EXPECT_NEAR(yaw_deg, 150.0, 5.0);
  EXPECT_EQ(looksBehind(def, -0.6, 0.0).first, looks);  // walking toward it: they come back too
  EXPECT_EQ(looksBehind(def, 0.0, -0.6).first, 0);      // crossing
  EXPECT_EQ(looksBehind(PlannerDef{}, 0.6, 0.0).first, 0);  // off, the default
  EXPECT_LT(std::abs(looksBehind(PlannerDef{}, 0.6, 0.0).second), 40.0);
}

// Someone standing just left of the way ahead: the vehicle steps right, but not to within a
// metre of the right wall (y = -2): pressed against it, it would have no way on. It backs
// off instead, and passes once the person is gone.
TEST(InspectionPlanner, StepsAsideNoNearerAWallThanAMetre) {
  Flight f(makeCorridor({20.0}));
  ASSERT_TRUE(f.until(PlannerState::Forward));
  while (f.x.p_WB.x() < 4.0) f.step();
  const Eigen::Vector3d person = f.x.p_WB + Eigen::Vector3d(1.6, 0.3, -0.1);
  double min_y = 1e9, min_d = 1e9;
  const std::uint64_t t_gone = f.t_us + 6000000;
  while (f.t_us < t_gone) {
    if (f.t_us % 100000 == 0) f.see(person);
    f.step();
    min_y = std::min(min_y, f.x.p_WB.y());
    min_d = std::min(min_d, (f.x.p_WB - person).head<2>().norm());
  }
  EXPECT_GE(f.planner->stats().person_retreats, 1);
  EXPECT_LT(min_y, -0.3);   // it did step right
  EXPECT_GT(min_y, -1.1);   // a metre from the wall, less a voxel (without the rule: -1.23)
  EXPECT_GT(min_d, 1.25);
  ASSERT_TRUE(f.until(PlannerState::AfterInfoGatherForward, 200));
  EXPECT_GT(f.x.p_WB.x(), 14.0) << ::testing::PrintToString(f.names());
}

// The tunnel's direction comes from its side walls, whatever the guess (the last leg may
// have crossed at an angle); in a hall, where no wall is within reach, there is none.
TEST(InspectionPlanner, TunnelAxisIsAlongTheWallsWhateverTheGuess) {
  const auto tunnel = makeCorridor({20.0});
  for (const double guess_deg : {0.0, 25.0, -20.0, 12.0})
    for (const double y : {0.0, -0.9, 1.2}) {
      const std::optional<double> a = tunnelAxis(*tunnel, Eigen::Vector3d(6.0, y, 1.0), radians(guess_deg));
      ASSERT_TRUE(a.has_value()) << guess_deg << " " << y;
      EXPECT_NEAR(*a, 0.0, radians(1.5)) << guess_deg << " " << y;
    }
  Corridor hall;
  hall.width_m = 20.0;
  EXPECT_FALSE(tunnelAxis(*makeCorridor(hall), Eigen::Vector3d(6.0, 0.0, 1.0), 0.2).has_value());
}

// The way into the face comes from the face itself, not from the way the last legs went: in
// a hall 8 m wide, from 2 m before its far wall and 1.4 m off its centre line, a guess 36
// degrees off (legs crossing the hall) or 20 off gives the wall's normal; a side wall nearer
// than the face to one side of the fan does not count. Nothing ahead: the guess.
TEST(InspectionPlanner, FaceNormalIsSquareToTheFaceWhateverTheWayThere) {
  Corridor hall;
  hall.length_m = 20.0;
  hall.width_m = 8.0;
  const auto map = makeCorridor(hall);
  const Eigen::Vector3d p0(17.0, 1.4, 1.0);  // the face at x = 19
  for (const double guess_deg : {36.0, -20.0, 0.0, 5.0})
    EXPECT_NEAR(faceNormal(*map, p0, radians(guess_deg)), 0.0, radians(2.0)) << guess_deg;
  Corridor tunnel;  // 3.4 m wide: the side walls fill much of the fan
  tunnel.length_m = 12.0;
  tunnel.width_m = 3.4;
  const auto narrow = makeCorridor(tunnel);
  EXPECT_NEAR(faceNormal(*narrow, Eigen::Vector3d(8.7, 0.3, 1.0), radians(12.0)), 0.0, radians(2.0));
  hall.dead_end = false;
  const auto open = makeCorridor(hall);
  EXPECT_DOUBLE_EQ(faceNormal(*open, Eigen::Vector3d(15.0, 0.0, 1.0), 0.3), 0.3);
  Eigen::Vector3d hit;
  EXPECT_NEAR(firstHitWide(*map, p0, Eigen::Vector3d::UnitX(), 10.0, &hit), 2.0, 0.06);
  EXPECT_EQ(hit.x(), 19.05);  // the voxel centre in double, in every build
  EXPECT_LT(firstHitWide(*open, Eigen::Vector3d(15.0, 0.0, 1.0), Eigen::Vector3d::UnitX(), 3.0), 0.0);
}

// Where the side walls show the tunnel's direction, the rows run square to it, even when the
// face's front in the map is layered as drifting views leave it (large_hall.lua seed 8: fronts
// 0.1 to 0.4 m apart across the face, through which a fitted line slants 11 degrees; the rows
// then kept 1.5 m from the face at one end and 2.9 m at the other, and missed a strip of it).
TEST(InspectionPlanner, ZigzagRowsAreSquareToTheWallsWhenTheFaceIsLayered) {
  Corridor hall;
  hall.length_m = 21.0;  // the face at x = 20
  hall.width_m = 8.0;
  const auto map = makeCorridor(hall);
  // The face's front, nearest first from the right: 19.8, 19.9, 20.0 and 20.1 m.
  setBox(*map, {19.8, -4.0, 0.0}, {20.0, 0.2, 4.0}, true);
  setBox(*map, {19.9, 0.2, 0.0}, {20.0, 1.1, 4.0}, true);
  setBox(*map, {20.0, 2.2, 0.0}, {20.1, 4.0, 4.0}, false);
  map->updateInnerOccupancy();
  Flight f(map);
  ASSERT_TRUE(f.until(PlannerState::Inspection)) << ::testing::PrintToString(f.names());
  const auto& zz = f.planner->zigzag();
  ASSERT_GE(zz.size(), 4u);
  double lo = 1e9, hi = -1e9, left = -1e9, right = 1e9;
  for (const auto& w : zz) {
    lo = std::min(lo, w.x()), hi = std::max(hi, w.x());
    left = std::max(left, w.y()), right = std::min(right, w.y());
  }
  EXPECT_LT(hi - lo, 0.2) << lo << " to " << hi;  // square: one standoff along every row
  EXPECT_GT(left - right, 4.5);                    // and across the face, less the side margins
}

namespace {
// A hall's far end: an 8 m wide dead end (face at x = 15), a person seen walking along the
// left wall (y = 3.2) toward the face up to x = 12 (0.7 m short of the rows at the standoff)
// while the vehicle flies in; returns the zigzag's nearest approach to that walkway, on the
// floor plane.
double zigzagNearestTheWalkway(PlannerDef def, double* moved = nullptr, int* looks = nullptr) {
  Flight f(makeCorridor({16.0, 8.0, 4.0}), def);
  if (!f.until(PlannerState::Forward)) return -1;
  while (f.x.p_WB.x() < 2.0) f.step();
  std::vector<Eigen::Vector3d> walked;
  const std::uint64_t t0 = f.t_us;
  while (f.t_us < t0 + 5000000) {
    if (f.t_us % 100000 == 0) {
      walked.emplace_back(7.0 + 1.0 * (f.t_us - t0) * 1e-6, 3.2, 0.9);
      f.see(walked.back());
    }
    f.step();
  }
  if (!f.until(PlannerState::Inspection)) return -1;
  double nearest = 1e9;
  for (const Eigen::Vector3d& w : f.planner->zigzag())
    for (const Eigen::Vector3d& p : walked) nearest = std::min(nearest, (w - p).head<2>().norm());
  if (moved) *moved = f.planner->stats().zigzag_walkway_clip_m;
  if (looks) {
    f.until(PlannerState::Backward);
    *looks = f.planner->stats().zigzag_looks;
  }
  return nearest;
}
}  // namespace

// The row ends keep row_walkway_clear_m (1.6 m) from where the tracker placed the person
// (which lags the true walk by a few tenths), coming nearer the face first; off, the left
// row end comes within about a metre of the walkway's end, where a walker turning there
// would be behind the cameras. The end that moved looks toward the face's edge.
TEST(InspectionPlanner, ZigzagRowEndsKeepOffWhereAPersonWasSeenWalking) {
  double moved = 0, moved_off = 0;
  int looks = 0, looks_off = 0;
  const double on = zigzagNearestTheWalkway(PlannerDef{}, &moved, &looks);
  EXPECT_GE(on, 1.4);
  EXPECT_GT(moved, 0.3);
  EXPECT_GE(looks, 1);
  PlannerDef off;
  off.row_walkway_clear_m = 0.0;
  const double without = zigzagNearestTheWalkway(off, &moved_off, &looks_off);
  EXPECT_GT(without, 0.0);
  EXPECT_LT(without, 1.1);
  EXPECT_EQ(moved_off, 0.0);
  EXPECT_EQ(looks_off, 0);
}

namespace {
// A person stands at x = 8, 1 m left of the middle, seen only while the vehicle goes from
// x = 1.2 to 1.6, too far off for new paths to pass them (then hidden, say, behind a
// forklift); the tracker forgets them 3 s later, some 15 s before the vehicle gets there.
// Returns the vehicle's closest approach to them.
double closestPassingSomeoneSeenOnlyFromAfar(PlannerDef def) {
  Flight f(makeCorridor({20.0}), def);
  if (!f.until(PlannerState::Forward)) return -1;
  const Eigen::Vector3d person(8.0, 1.0, 0.9);
  double closest = 1e9;
  while (f.x.p_WB.x() < 11.0 && !f.planner->finished() && f.t_us < 400000000) {
    if (f.x.p_WB.x() > 1.2 && f.x.p_WB.x() < 1.6 && f.t_us % 100000 == 0) f.see(person);
    f.step();
    closest = std::min(closest, (f.x.p_WB - person).head<2>().norm());
  }
  return closest;
}
}  // namespace

// Remembered where last seen (person_memory 20 s), the person is held off and stepped aside
// from, beyond the keep-out distance (1.45 m); forgotten with the track, passed at 1 m.
// Walkways off in both: new paths keep off where a person stood too.
TEST(InspectionPlanner, KeepsClearOfAPersonNoLongerTracked) {
  PlannerDef on;
  on.walkway_pass_m = 0.0;
  const double remembered = closestPassingSomeoneSeenOnlyFromAfar(on);
  PlannerDef off = on;
  off.person_memory_s = 0.0;
  const double forgotten = closestPassingSomeoneSeenOnlyFromAfar(off);
  EXPECT_GT(remembered, 1.45);
  EXPECT_LT(forgotten, 1.1);
}
