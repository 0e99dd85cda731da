#include "autonomy/inspection_planner.hpp"
#include "autonomy/geometry.hpp"
#include "autonomy/map_align.hpp"
#include "autonomy/seed_tree.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <limits>

#include "autonomy/rrt_planner.hpp"

namespace adit::autonomy {

const char* plannerStateName(PlannerState s) {
  switch (s) {
    case PlannerState::Init: return "Init";
    case PlannerState::Forward: return "Forward";
    case PlannerState::AfterInfoGatherForward: return "AfterInfoGatherForward";
    case PlannerState::PreInspection: return "PreInspection";
    case PlannerState::Inspection: return "Inspection";
    case PlannerState::Backward: return "Backward";
    case PlannerState::AfterInfoGatherBackward: return "AfterInfoGatherBackward";
    case PlannerState::Stop: return "Stop";
  }
  return "?";
}

namespace {
// The collision box with 0.25 m more on each side, for the legs home and the points legs
// start from: by the way back VIO has drifted tenths of a metre, and legs that keep off a
// walkway pass nearer what is on the other side.
PlannerDef roomier(PlannerDef def) {
  def.collision_box_m += Eigen::Vector3d(0.5, 0.5, 0.0);
  return def;
}
}  // namespace

InspectionPlanner::InspectionPlanner(const PlannerDef& def, std::shared_ptr<const octomap::OcTree> map,
                                     std::uint64_t seed)
    : def_(validated(def, "planner", validatePlanner)),
      map_(std::move(map)),
      checker_(std::make_unique<MapChecker>(def, map_)),
      roomy_checker_(std::make_unique<MapChecker>(roomier(def), map_)),
      follower_(def.cruise_speed_mps, def.yaw_rate_radps),
      seed_(seed) {
  tick_period_us_ = static_cast<std::uint64_t>(std::llround(1e6 / std::max(1.0, def.tick_hz)));
}

InspectionPlanner::~InspectionPlanner() = default;

void InspectionPlanner::begin(std::uint64_t t_us, const StateEstimate& x, const Eigen::Vector3d& start_W) {
  start_W_ = start_W;
  home_W_ = start_W + Eigen::Vector3d(0, 0, def_.takeoff_height_m);
  cruise_z_ = home_W_.z();
  heading_ = start_heading_ = yawOf(x.q_WB);
  checker_->setStartBox(home_W_);
  roomy_checker_->setStartBox(home_W_);
  follower_.setYaw(heading_);
  next_tick_us_ = t_us;
  t_s_ = t_us * 1e-6;
  enter(PlannerState::Init, x);
}

void InspectionPlanner::enter(PlannerState s, const StateEstimate& x) {
  // A new plan within the state it is in (a replan on the way home) is no new visit:
  // stats().replans counts those.
  if (entered_.empty() || s != state_) entered_.push_back(s);
  state_ = s;
  phase_ = 0;
  survey_view_ = survey_phase_ = 0;
  switch (s) {
    case PlannerState::Init:
      follower_.followPath({x.p_WB, home_W_}, false, heading_);  // settle at the hover point
      break;
    case PlannerState::AfterInfoGatherForward:
    case PlannerState::AfterInfoGatherBackward: lookAround(x); break;
    case PlannerState::Inspection:  // square to the face before the first row (step() flies the rows)
      follower_.turn(follower_.target(), follower_.yaw(), {wrapPi(heading_ - follower_.yaw())});
      break;
    case PlannerState::Stop:
      follower_.hover(follower_.target(), follower_.yaw(), 0.5);  // settle first
      break;
    default: break;  // Forward, PreInspection, Backward: the caller has planned their path
  }
}

void InspectionPlanner::lookAround(const StateEstimate& x) {
  // 90 deg clockwise, 180 deg anticlockwise, 90 deg clockwise: back to the heading it had.
  follower_.turn(follower_.target(), follower_.yaw(), {-kPi / 2, kPi, -kPi / 2});
}

bool InspectionPlanner::planForward(const StateEstimate& x, double search_deg) {
  Eigen::Vector3d p0 = follower_.target();
  p0.z() = cruise_z_;
  // Pressed against a wall (a step aside), no leg from where it is would be free.
  const std::optional<Eigen::Vector3d> free = nearestFree(p0);
  if (!free) return false;
  std::vector<Eigen::Vector3d> path{p0};
  if ((*free - p0).norm() > 1e-9) path.push_back(p0 = *free);
  const double reach = def_.new_path_m + def_.front_safe_m;
  // From where it is, then (after looking around) from points to either side of it, as an
  // obstacle such as a parked forklift may leave the way free beside it.
  std::vector<Eigen::Vector3d> starts{p0};
  if (search_deg > def_.forward_search_deg)
    for (double o = 0.5; o <= def_.gather_sidestep_m + 1e-9; o += 0.5)
      for (double sign : {1.0, -1.0}) {
        const Eigen::Vector3d q = p0 + leftOf(heading_) * (sign * o);
        if (checker_->segmentFree(p0, q)) starts.push_back(q);
      }
  for (const Eigen::Vector3d& from : starts) {
    // Headings count from the tunnel's own direction where its walls show it, not from the
    // last leg's: legs that step aside would otherwise add up to a drift across the tunnel,
    // into a walker's lane or a wall. In a hall, from the last leg's.
    const std::optional<double> axis = tunnelAxis(*map_, from, heading_);
    const double ref = axis.value_or(heading_);
    double best_score = -1e9, best_psi = ref;
    Eigen::Vector3d best_end = from;
    bool found = false;
    // Beside the vehicle, only headings that make headway along the tunnel count.
    const double deg = &from == &starts.front() ? search_deg : def_.forward_search_deg;
    for (int k = 0; k * 5.0 <= deg + 1e-9; ++k)
      for (int sign : {1, -1}) {
        if (k == 0 && sign < 0) continue;
        const double dpsi = radians(sign * k * 5.0);
        const double psi = ref + dpsi;
        const Eigen::Vector3d dir = horizontal(psi);
        if (!checker_->segmentFree(from, from + dir * reach)) continue;
        Eigen::Vector3d end = from + dir * def_.new_path_m;
        // Headway means away from the start: in a hall, where the walls hold nothing back,
        // headings may otherwise add up to a turn back out of the entrance.
        if ((end - home_W_).head<2>().norm() < (from - home_W_).head<2>().norm() + 0.25 * def_.new_path_m) continue;
        const double l = checker_->rayClearance(end, leftOf(psi), 3.0);
        const double r = checker_->rayClearance(end, -leftOf(psi), 3.0);
        // Room to the walls, a straight way, and out of where people were seen walking.
        const double walkway = walkwayCost(end, psi);
        const double score = std::min({l, r, def_.side_safe_m}) - 0.01 * std::abs(degrees(dpsi)) - walkway;
        if (score <= best_score) continue;
        // Drift toward the middle when a wall is closer than the side safe distance, unless
        // that is toward a walkway.
        if (std::min(l, r) < def_.side_safe_m) {
          const Eigen::Vector3d shifted = end + leftOf(psi) * std::clamp(0.5 * (l - r), -0.25, 0.25);
          if (walkwayCost(shifted, psi) <= walkway && checker_->segmentFree(from, shifted)) end = shifted;
        }
        best_score = score, best_psi = psi, best_end = end, found = true;
      }
    if (!found) continue;
    // The heading is the tunnel's where its walls show it. In a hall, with walkways on, it is
    // the leg's before the step aside for people (those would otherwise add up, leg by leg,
    // to a turn into a wall), else the leg's after it.
    const bool follow_tunnel = def_.walkway_pass_m > 0;
    if (axis)
      heading_ = *axis;
    else if (follow_tunnel)
      heading_ = std::atan2(best_end.y() - from.y(), best_end.x() - from.x());
    avoidPeople(from, best_end, best_psi);
    if (!axis && !follow_tunnel) heading_ = std::atan2(best_end.y() - from.y(), best_end.x() - from.x());
    if ((from - p0).norm() > 1e-6) path.push_back(from);
    path.push_back(best_end);
    follower_.followPath(path, true, heading_);
    trail_.push_back(best_end);
    return true;
  }
  return false;
}

// A vehicle that stepped aside for someone may sit where its box touches a wall or unknown
// space: the nearest point within 0.6 m at the same height where the box has 0.25 m of room
// around it (the look-arounds turn it there), else where it is free, to plan from.
std::optional<Eigen::Vector3d> InspectionPlanner::nearestFree(const Eigen::Vector3d& p_W) const {
  if (checker_->poseFree(p_W)) return p_W;
  for (const MapChecker* c : {roomy_checker_.get(), checker_.get()})
    for (double r = 0.1; r <= 0.6 + 1e-9; r += 0.1)
      for (int k = 0; k < 16; ++k) {
        const double a = k * kPi / 8;
        const Eigen::Vector3d q = p_W + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0);
        if (c->poseFree(q)) return q;
      }
  return std::nullopt;
}

bool InspectionPlanner::rrtTo(const Eigen::Vector3d& from_W, const Eigen::Vector3d& goal,
                              std::vector<Eigen::Vector3d>& path) {
  const std::optional<Eigen::Vector3d> free = nearestFree(from_W);
  if (!free) return false;
  const Eigen::Vector3d from = *free;
  const Eigen::Vector3d margin(6.0, 6.0, 0.0);
  Eigen::Vector3d lo = from.cwiseMin(goal) - margin, hi = from.cwiseMax(goal) + margin;
  lo.z() = start_W_.z() + 0.4;
  hi.z() = std::max(from.z(), goal.z()) + 1.0;
  ++stats_.rrt_calls;
  const RrtResult r =
      planRrt(*checker_, def_, from, goal, lo, hi, childSeed(seed_, static_cast<std::uint64_t>(stats_.rrt_calls)));
  stats_.rrt_solve_s.push_back(r.solve_s);
  if (!r.solved) {
    ++stats_.rrt_failures;
    return false;
  }
  stats_.rrt_raw_length_m += r.raw_length_m;
  stats_.rrt_cleaned_length_m += r.cleaned_length_m;
  path = r.cleaned;
  if ((from - from_W).norm() > 1e-9) path.insert(path.begin(), from_W);
  return true;
}

bool InspectionPlanner::planHomeLeg(const StateEstimate& x) {
  const Eigen::Vector3d p0 = follower_.target();
  const Eigen::Vector3d d = home_W_ - p0;
  const double dist = d.norm();
  if (dist < def_.home_tolerance_m) {
    follower_.followPath({p0, home_W_}, false, follower_.yaw());
    leg_reaches_home_ = true;
    return true;
  }
  // Straight towards the start while it is free: to the start itself, or else to the point
  // of the way in (the Forward paths' ends, mid-tunnel at cruise height) nearest the start
  // that a straight, free leg of at most backward_max_m reaches. First only legs that keep
  // away from where people were seen walking (as far as the vehicle is now, up to the
  // walkway passing distance), then any; in both first those with 0.25 m more room around
  // them than the box, for the VIO drift of the way back.
  const double keep = std::min(def_.walkway_pass_m, walkwayDistance(p0, p0)) - 0.1;
  for (int pass = 0; pass < 4; ++pass) {
    auto clear = [&](const Eigen::Vector3d& b) {
      const bool walkways = pass >= 2 || walkway_.empty() || walkwayDistance(p0, b) >= keep;
      return walkways && (pass % 2 == 1 || roomy_checker_->segmentFree(p0, b));
    };
    if (dist <= def_.backward_max_m && clear(home_W_) && checker_->segmentFree(p0, home_W_)) {
      follower_.followPath({p0, home_W_}, true, 0.0);
      leg_reaches_home_ = true;
      return true;
    }
    for (std::size_t i = 0; i < trail_.size(); ++i) {
      const Eigen::Vector3d& b = trail_[i];
      if ((b - home_W_).norm() >= dist - 0.5) break;  // no nearer the start than we are
      if ((b - p0).norm() > def_.backward_max_m || !clear(b) || !checker_->segmentFree(p0, b)) continue;
      follower_.followPath({p0, b}, true, 0.0);
      leg_reaches_home_ = false;
      return true;
    }
  }
  // No straight way: RRT to the start on the map built so far.
  std::vector<Eigen::Vector3d> path;
  if (!rrtTo(p0, home_W_, path)) return false;
  follower_.followPath(path, true, 0.0);
  leg_reaches_home_ = true;
  return true;
}

void InspectionPlanner::headHome(const StateEstimate& x) {
  if (planHomeLeg(x)) {
    enter(PlannerState::Backward, x);
    return;
  }
  if (stats_.stop_reason.empty()) stats_.stop_reason = "no path to the start";
  enter(PlannerState::Stop, x);
}

bool InspectionPlanner::pathStillFree() const {
  const std::vector<Eigen::Vector3d> rest = follower_.remaining();
  double checked = 0.0;
  for (std::size_t i = 1; i < rest.size() && checked < 4.0; ++i) {
    if (!checker_->segmentFree(rest[i - 1], rest[i])) return false;
    checked += (rest[i] - rest[i - 1]).norm();
  }
  return true;
}

// When a map update blocks the path being flown, plans anew from here; true when it did.
bool InspectionPlanner::replanIfBlocked(const StateEstimate& x, int map_version) {
  const bool map_changed = map_version != last_map_version_;
  last_map_version_ = map_version;
  if (!map_changed || person_hold_ || follower_.done() || pathStillFree()) return false;
  ++stats_.replans;
  switch (state_) {
    case PlannerState::Forward:
      follower_.hover(x.p_WB, follower_.yaw(), 0.0);
      if (!planForward(x, def_.forward_search_deg)) enter(PlannerState::AfterInfoGatherForward, x);
      return true;
    case PlannerState::PreInspection: {
      std::vector<Eigen::Vector3d> path;
      follower_.hover(x.p_WB, follower_.yaw(), 0.0);
      if (!zigzag_.empty() && rrtTo(x.p_WB, zigzag_.front(), path)) {
        follower_.followPath(path, true, 0.0);
      } else {
        stats_.stop_reason = "no path to the face";
        headHome(x);
      }
      return true;
    }
    case PlannerState::Backward:
      follower_.hover(x.p_WB, follower_.yaw(), 0.0);
      headHome(x);
      return true;
    default: return false;  // look-arounds and the zigzag hold their ground
  }
}

// After the wide look-around at the end of the way forward: on if a path opens, else the face.
void InspectionPlanner::afterGatherForward(const StateEstimate& x) {
  if (planForward(x, def_.gather_search_deg)) {
    enter(PlannerState::Forward, x);
    return;
  }
  enter(PlannerState::PreInspection, x);
  std::vector<Eigen::Vector3d> path;
  if (planFace(x) && rrtTo(follower_.target(), zigzag_.front(), path)) {
    follower_.followPath(path, true, 0.0);
    return;
  }
  stats_.stop_reason = zigzag_.empty() ? "no dead-end face found: " + face_failure_ : "no path to the face";
  headHome(x);
}

// Turns to each of `yaws` (from the start heading) in turn, settles 1 s (the vehicle's yaw
// lags the turn), takes one depth frame and hands it to use(view); true once all are done.
bool InspectionPlanner::survey(const std::vector<double>& yaws, const std::function<void(int)>& use) {
  const int n = static_cast<int>(yaws.size());
  if (survey_view_ >= n) return true;
  if (survey_phase_ == 0) {
    follower_.turn(follower_.target(), follower_.yaw(),
                   {wrapPi(start_heading_ + yaws[survey_view_] - follower_.yaw())});
    survey_phase_ = 1;
  } else if (survey_phase_ == 1) {
    follower_.hover(follower_.target(), follower_.yaw(), 1.0);
    survey_phase_ = 2;
  } else if (survey_phase_ == 2) {
    reloc_pts_W_.clear();
    reloc_edge_pts_W_.clear();
    reloc_border_.clear();
    want_depth_ = true;
    want_depth_since_ = t_s_;
    survey_phase_ = 3;
  } else {
    if (want_depth_ && t_s_ - want_depth_since_ < 2.0) return false;  // waiting for a frame
    want_depth_ = false;
    use(survey_view_);
    ++survey_view_;
    survey_phase_ = 0;
  }
  return survey_view_ >= n;
}

// Where the wall on `side` begins, from the frame the Init survey just took (the reference).
void InspectionPlanner::recordWallStart(int side) {
  const WallStarts w = wallStarts(reloc_edge_pts_W_, reloc_border_, home_W_, start_W_.z(), alongHome());
  (side > 0 ? reloc_then_.left_m : reloc_then_.right_m) = side > 0 ? w.left_m : w.right_m;
}

// Back home: the Init survey's views again, the left one then the right one, two fixes each
// (relocalise()); after the last the mission lands at once. A wall whose start the Init
// survey did not see is taken from the start map.
void InspectionPlanner::stopAtHome() {
  if (phase_ == 0) {
    reloc_fixes_.clear();
    if (leg_reaches_home_ && start_map_) {
      const WallStarts map =
          wallStarts(occupiedNear(*start_map_, home_W_, 5.0), {}, home_W_, start_W_.z(), alongHome());
      if (std::isnan(reloc_then_.left_m)) reloc_then_.left_m = map.left_m;
      if (std::isnan(reloc_then_.right_m)) reloc_then_.right_m = map.right_m;
      phase_ = 1;
    } else {
      follower_.hover(follower_.target(), follower_.yaw(), def_.stop_hover_s);
      phase_ = 2;
    }
  } else if (phase_ == 1) {
    const double l = 2 * kPi / 3;
    if (survey({l, l, -l, -l}, [&](int view) { relocalise(view < 2 ? 1 : -1); })) phase_ = 2;
  } else {
    finished_ = true;
  }
}

// One fix: the points seen from home sit at +t from where the start map has them, so the
// vehicle is at its estimate + t in the start map's frame. Across and in height t comes from
// the fit, along the tunnel from where the wall on `side` begins, against where the Init
// survey saw it begin. The
// hover point goes to home less the fixes' mean: across and in height over all fixes, along
// the mean of each side's mean (a compass off by dpsi moves a wall w to the side by w dpsi
// along, with opposite signs left and right). Each fix is absolute: the error is the
// estimate's, whatever the vehicle does, and VIO wanders by a tenth of a metre in seconds.
void InspectionPlanner::relocalise(int side) {
  if (reloc_pts_W_.size() < 100) return;
  MapAlignDef fit;
  const Eigen::Vector3d along = alongHome();
  fit.hold_W = along;
  const MapAlignment a = alignToMap(*start_map_, reloc_pts_W_, fit);
  stats_.relocalisation_points = a.points;
  stats_.relocalisation_rms_before_m = a.rms_before_m;
  stats_.relocalisation_rms_after_m = a.rms_after_m;
  // A fit that does not explain most points better is no fix (a changed scene, a person).
  if (a.inliers < a.points / 2 || a.rms_after_m > a.rms_before_m + 0.01) return;
  std::vector<Eigen::Vector3d> seen = reloc_edge_pts_W_;  // moved by the fit, at voxel centres as the map's
  for (Eigen::Vector3d& p : seen) {
    p = voxelCentre(*start_map_, start_map_->coordToKey(p.x() + a.t_W.x(), p.y() + a.t_W.y(), p.z() + a.t_W.z()));
  }
  const WallStarts now = wallStarts(seen, reloc_border_, home_W_, start_W_.z(), along);
  const double d = side > 0 ? reloc_then_.left_m - now.left_m : reloc_then_.right_m - now.right_m;
  ++stats_.relocalisation_fixes;
  reloc_fixes_.push_back({a.t_W, std::abs(d) <= fit.max_shift_m ? d : WallStarts::kNone, side});
  stats_.relocalisation_portal_m = reloc_fixes_.back().along_m;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double sum[2] = {0, 0};
  int n[2] = {0, 0};
  for (const HomeFix& f : reloc_fixes_) {
    t += f.fit_W / static_cast<double>(reloc_fixes_.size());
    if (std::isnan(f.along_m)) continue;
    sum[f.side > 0] += f.along_m;
    ++n[f.side > 0];
  }
  if (n[0] + n[1] > 0)
    t += along * (n[0] && n[1] ? 0.5 * (sum[0] / n[0] + sum[1] / n[1]) : (sum[0] + sum[1]) / (n[0] + n[1]));
  const Eigen::Vector3d target = home_W_ - t;
  if ((target - follower_.target()).norm() < 0.03 || !checker_->segmentFree(follower_.target(), target)) return;
  stats_.relocalised = true;
  stats_.relocalisation_m = -t;
  follower_.followPath({follower_.target(), target}, false, follower_.yaw());
}

// The rows facing the face all along: in one path, or, where an end looks toward the face's
// edge, waypoint by waypoint (phase 2k flies to waypoint k, 2k + 1 looks there); then home.
void InspectionPlanner::flyZigzag(const StateEstimate& x) {
  const bool looks = std::any_of(zigzag_look_.begin(), zigzag_look_.end(), [](double a) { return a != 0.0; });
  if (!looks) {
    if (phase_++ > 0) return headHome(x);
    std::vector<Eigen::Vector3d> pts{follower_.target()};
    pts.insert(pts.end(), zigzag_.begin(), zigzag_.end());
    follower_.followPath(pts, false, heading_);
    return;
  }
  for (; phase_ < 2 * static_cast<int>(zigzag_.size()); ++phase_) {
    const auto k = static_cast<std::size_t>(phase_ / 2);
    if (phase_ % 2 == 0) {
      follower_.followPath({follower_.target(), zigzag_[k]}, false, heading_);
    } else {
      if (zigzag_look_[k] == 0.0) continue;
      follower_.turn(zigzag_[k], heading_, {zigzag_look_[k], -zigzag_look_[k]});
      ++stats_.zigzag_looks;
    }
    ++phase_;
    return;
  }
  headHome(x);
}

void InspectionPlanner::step(const StateEstimate& x, int map_version) {
  if (replanIfBlocked(x, map_version)) return;
  if (person_hold_ || !follower_.done()) return;
  switch (state_) {
    case PlannerState::Init:
      // The first map, built while turning to look at where each side wall begins (the
      // portal, behind the start) and back: where the walls begin is measured again at home.
      if (phase_ == 0) {
        if (!survey({-2 * kPi / 3, 2 * kPi / 3}, [&](int view) { recordWallStart(view == 0 ? -1 : 1); })) break;
        follower_.turn(follower_.target(), follower_.yaw(), {wrapPi(start_heading_ - follower_.yaw())});
        phase_ = 1;
      } else {
        start_map_ = std::make_unique<octomap::OcTree>(*map_);  // for localising back home
        if (planForward(x, def_.forward_search_deg))
          enter(PlannerState::Forward, x);
        else
          enter(PlannerState::AfterInfoGatherForward, x);
      }
      break;
    case PlannerState::Forward:
      if (lookBehind(x)) break;
      if (!planForward(x, def_.forward_search_deg)) enter(PlannerState::AfterInfoGatherForward, x);
      break;
    case PlannerState::AfterInfoGatherForward: afterGatherForward(x); break;
    case PlannerState::PreInspection: enter(PlannerState::Inspection, x); break;
    case PlannerState::Inspection: flyZigzag(x); break;
    case PlannerState::Backward:
      if (leg_reaches_home_ && (x.p_WB - home_W_).norm() < 2 * def_.home_tolerance_m)
        enter(PlannerState::Stop, x);
      else
        enter(PlannerState::AfterInfoGatherBackward, x);
      break;
    case PlannerState::AfterInfoGatherBackward: headHome(x); break;
    case PlannerState::Stop: stopAtHome(); break;
  }
}

void InspectionPlanner::observeDepth(const DepthImage& d, const StateEstimate& x) {
  if (!want_depth_) return;
  want_depth_ = false;
  const Eigen::Isometry3d T_WC = T_WB(x) * d.T_BC;
  const double person_r = def_.person_radius_m + 0.3;
  // Every second column of every eighth row: the fit takes the 8 x 8 grid, the wall's start
  // all of them (four times finer along the wall than the grid's columns).
  for (int v = 4; v < d.height; v += 8)
    for (int u = 0; u < d.width; u += 2) {
      if (!d.measured(u, v)) continue;
      const float z = d.depth_m[static_cast<std::size_t>(v) * d.width + u];
      if (std::isnan(z) || z > 6.0f) continue;
      const Eigen::Vector3d p = T_WC * Eigen::Vector3d((u + 0.5 - d.cx) / d.fx * z, (v + 0.5 - d.cy) / d.fy * z, z);
      const bool on_person = std::any_of(people_.begin(), people_.end(),
                                         [&](const PersonTrack& t) { return (t.p_W - p).head<2>().norm() < person_r; });
      if (on_person) continue;
      if (u % 8 == 4) reloc_pts_W_.push_back(p);
      reloc_edge_pts_W_.push_back(p);
      reloc_border_.push_back(u < 16 || u >= d.width - 16);  // the view ends here, maybe not the wall
    }
}

Setpoint InspectionPlanner::update(std::uint64_t t_us, const StateEstimate& x, const PeopleTracker& people,
                                   int map_version) {
  t_s_ = t_us * 1e-6;
  if (t_us >= next_tick_us_ && !finished_) {
    next_tick_us_ += tick_period_us_;
    const auto w0 = std::chrono::steady_clock::now();
    people_ = people.people(t_us);
    recordWalkways(people_, t_us);
    rememberLost(t_us);
    std::vector<PersonTrack> near = people_;
    near.insert(near.end(), lost_.begin(), lost_.end());
    handlePeople(x, near);
    step(x, map_version);
    ++stats_.ticks;
    stats_.tick_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
  }
  return follower_.update(t_s_, x);
}

}  // namespace adit::autonomy
