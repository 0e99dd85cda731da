#include "autonomy/inspection_planner.hpp"
#include "autonomy/geometry.hpp"
#include "autonomy/seed_tree.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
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
Eigen::Vector3d horizontal(double yaw) { return {std::cos(yaw), std::sin(yaw), 0.0}; }
Eigen::Vector3d leftOf(double yaw) { return {-std::sin(yaw), std::cos(yaw), 0.0}; }
}  // namespace

InspectionPlanner::InspectionPlanner(const PlannerDef& def, std::shared_ptr<const octomap::OcTree> map,
                                     std::uint64_t seed)
    : def_(validated(def, "planner", validatePlanner)),
      map_(std::move(map)),
      checker_(std::make_unique<MapChecker>(def, map_)),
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
  follower_.setYaw(heading_);
  next_tick_us_ = t_us;
  t_s_ = t_us * 1e-6;
  enter(PlannerState::Init, x);
}

void InspectionPlanner::enter(PlannerState s, const StateEstimate& x) {
  state_ = s;
  entered_.push_back(s);
  phase_ = 0;
  switch (s) {
    case PlannerState::Init:
      follower_.followPath({x.p_WB, home_W_}, false, heading_);  // settle at the hover point
      break;
    case PlannerState::AfterInfoGatherForward:
    case PlannerState::AfterInfoGatherBackward: lookAround(x); break;
    case PlannerState::Inspection: {
      std::vector<Eigen::Vector3d> pts{follower_.target()};
      pts.insert(pts.end(), zigzag_.begin(), zigzag_.end());
      follower_.followPath(pts, false, heading_);  // facing the face all along
      break;
    }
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
    double best_score = -1e9, best_psi = heading_;
    Eigen::Vector3d best_end = from;
    bool found = false;
    // Beside the vehicle, only headings that make headway along the tunnel count.
    const double deg = &from == &starts.front() ? search_deg : def_.forward_search_deg;
    for (int k = 0; k * 5.0 <= deg + 1e-9; ++k)
      for (int sign : {1, -1}) {
        if (k == 0 && sign < 0) continue;
        const double dpsi = radians(sign * k * 5.0);
        const double psi = heading_ + dpsi;
        const Eigen::Vector3d dir = horizontal(psi);
        if (!checker_->segmentFree(from, from + dir * reach)) continue;
        Eigen::Vector3d end = from + dir * def_.new_path_m;
        // Headway means away from the start: in a hall, where the walls hold nothing back,
        // headings may otherwise add up to a turn back out of the entrance.
        if ((end - home_W_).head<2>().norm() < (from - home_W_).head<2>().norm() + 0.25 * def_.new_path_m) continue;
        const double l = checker_->rayClearance(end, leftOf(psi), 3.0);
        const double r = checker_->rayClearance(end, -leftOf(psi), 3.0);
        const double score = std::min({l, r, def_.side_safe_m}) - 0.01 * std::abs(degrees(dpsi));
        if (score <= best_score) continue;
        // Drift toward the middle when a wall is closer than the side safe distance.
        if (std::min(l, r) < def_.side_safe_m) {
          const Eigen::Vector3d shifted = end + leftOf(psi) * std::clamp(0.5 * (l - r), -0.25, 0.25);
          if (checker_->segmentFree(from, shifted)) end = shifted;
        }
        best_score = score, best_psi = psi, best_end = end, found = true;
      }
    if (!found) continue;
    // With walkways on, the heading follows the tunnel, not the steps aside for people: those
    // would otherwise add up, leg by leg, to a turn into the wall.
    const bool follow_tunnel = def_.walkway_pass_m > 0;
    if (follow_tunnel) heading_ = std::atan2(best_end.y() - from.y(), best_end.x() - from.x());
    avoidPeople(from, best_end, best_psi);
    if (!follow_tunnel) heading_ = std::atan2(best_end.y() - from.y(), best_end.x() - from.x());
    std::vector<Eigen::Vector3d> path{p0};
    if ((from - p0).norm() > 1e-6) path.push_back(from);
    path.push_back(best_end);
    follower_.followPath(path, true, heading_);
    trail_.push_back(best_end);
    return true;
  }
  return false;
}

bool InspectionPlanner::avoidPeople(const Eigen::Vector3d& from, Eigen::Vector3d& end, double heading) const {
  const Eigen::Vector3d fwd = horizontal(heading), left = leftOf(heading);
  if (def_.walkway_pass_m <= 0) {
    // Without walkways: step to the other side of the line of the people ahead, as far as
    // the map allows.
    double shift = 0.0;
    for (const PersonTrack& p : people_) {
      const Eigen::Vector3d rel = p.p_W - end;
      const double ahead = rel.dot(fwd), side = rel.dot(left);
      if (ahead < -1.5 || ahead > 4.0 || std::abs(side) >= def_.person_pass_m) continue;
      const double want = (side >= 0 ? -1.0 : 1.0) * (def_.person_pass_m - std::abs(side));
      if (std::abs(want) > std::abs(shift)) shift = want;
    }
    if (shift == 0.0) return false;
    shift = std::clamp(shift, -0.8, 0.8);
    for (double f : {1.0, 0.75, 0.5, 0.25}) {
      const Eigen::Vector3d moved = end + left * (shift * f);
      if (checker_->segmentFree(from, moved)) {
        end = moved;
        return true;
      }
    }
    return false;
  }
  // What shifting the leg's end sideways by s costs: how far it leaves the end inside the
  // passing distance of the tracked people ahead (weighted most) and of the places near it
  // where people were seen walking, plus a little for the shift itself.
  std::vector<double> tracks, walks;  // lateral offsets (to the left) from the end
  for (const PersonTrack& p : people_) {
    const Eigen::Vector3d rel = p.p_W - end;
    const double ahead = rel.dot(fwd), side = rel.dot(left);
    if (ahead >= -1.5 && ahead <= 4.0 && std::abs(side) < def_.person_pass_m) tracks.push_back(side);
  }
  // Only walkways along the leg count: stepping aside does not help against someone who
  // crosses the tunnel.
  for (const WalkwayPoint& w : walkway_) {
    if (std::abs(w.dir_W.dot(fwd)) < 0.85 && w.dir_W.squaredNorm() > 0.25) continue;
    const Eigen::Vector3d rel = w.p_W - end;
    const double ahead = rel.dot(fwd), side = rel.dot(left);
    if (std::abs(ahead) <= 3.0 && std::abs(side) < def_.walkway_pass_m) walks.push_back(side);
  }
  if (tracks.empty() && walks.empty()) return false;
  auto cost = [&](double s) {
    double t = 0.0, w = 0.0;
    for (double side : tracks) t = std::max(t, def_.person_pass_m - std::abs(side - s));
    for (double side : walks) w = std::max(w, def_.walkway_pass_m - std::abs(side - s));
    return 4.0 * t + w + 0.02 * std::abs(s);
  };
  // Shifts of up to 0.8 m either way, cheapest first; the first the map allows, with a
  // metre to the wall on that side, wins if it is better than staying.
  std::vector<std::pair<double, double>> shifts;  // (cost, shift)
  for (int k = -8; k <= 8; ++k) shifts.emplace_back(cost(0.1 * k), 0.1 * k);
  std::sort(shifts.begin(), shifts.end());
  const double stay = cost(0.0);
  for (const auto& [c, shift] : shifts) {
    if (c >= stay - 1e-9) break;
    const Eigen::Vector3d moved = end + left * shift;
    if (std::abs(shift) > 1e-9 && checker_->rayClearance(moved, shift > 0 ? left : Eigen::Vector3d(-left), 1.0) < 1.0)
      continue;
    if (checker_->segmentFree(from, moved)) {
      end = moved;
      return true;
    }
  }
  return false;
}

void InspectionPlanner::recordWalkways(const std::vector<PersonTrack>& people) {
  if (def_.walkway_pass_m <= 0) return;
  for (const PersonTrack& p : people) {
    if (p.hits < PersonTrack::kVelocityHits || walkway_.size() >= 5000) continue;  // steady tracks only
    Eigen::Vector3d q = p.p_W, v = p.v_W;
    q.z() = 0.0, v.z() = 0.0;
    bool known = false;
    for (const WalkwayPoint& w : walkway_)
      if ((w.p_W - q).squaredNorm() < 0.16) {
        known = true;
        break;
      }
    if (!known) walkway_.push_back({q, v.norm() > 0.2 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::Zero()});
  }
}

double InspectionPlanner::walkwayDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const Eigen::Vector2d a2 = a.head<2>(), ab = (b - a).head<2>();
  const double len2 = ab.squaredNorm();
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d along =
      len2 > 0 ? Eigen::Vector3d(Eigen::Vector3d(ab.x(), ab.y(), 0.0) / std::sqrt(len2)) : Eigen::Vector3d::Zero();
  for (const WalkwayPoint& w : walkway_) {
    if (len2 > 0 && std::abs(w.dir_W.dot(along)) < 0.85 && w.dir_W.squaredNorm() > 0.25) continue;  // crossing it
    const Eigen::Vector2d aw = w.p_W.head<2>() - a2;
    const double t = len2 > 0 ? std::clamp(aw.dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (aw - ab * t).norm());
  }
  return best;
}

bool InspectionPlanner::planFace(const StateEstimate& x) {
  const double res = map_->getResolution();
  Eigen::Vector3d p0 = follower_.target();
  auto occupied = [&](const Eigen::Vector3d& q) {
    const octomap::OcTreeNode* n = map_->search(q.x(), q.y(), q.z());
    return n != nullptr && map_->isNodeOccupied(n);
  };
  // The first occupied voxel along a ray, probed 0.5 m across: far walls are mapped by
  // sparse rays, with holes between them.
  auto firstHitWide = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double max_m) {
    Eigen::Vector3d e1 = dir.cross(Eigen::Vector3d::UnitZ());
    if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitX();
    e1.normalize();
    const Eigen::Vector3d e2 = dir.cross(e1);
    for (double s = 0.0; s <= max_m; s += 0.5 * res)
      for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j)
          if (occupied(from + dir * s + (e1 * i + e2 * j) * res)) return s;
    return -1.0;
  };
  // The face is square to the tunnel: face along the way the last Forward paths went.
  if (trail_.size() >= 2) {
    const Eigen::Vector3d along = trail_.back() - trail_[trail_.size() - std::min<std::size_t>(trail_.size(), 5)];
    if (along.head<2>().norm() > 0.5) heading_ = std::atan2(along.y(), along.x());
  }
  const Eigen::Vector3d dir = horizontal(heading_), left = leftOf(heading_);
  // The face: the first occupied voxel straight ahead.
  const double D = firstHitWide(p0, dir, 10.0);
  if (D < 0) {
    face_failure_ = "nothing occupied within 10 m ahead";
    return false;
  }
  stats_.face_distance_m = D;
  face_point_W_ = p0 + dir * D;
  // Its extent: the tunnel's cross-section just before it, from the first occupied voxels
  // to either side, below and above (the walls there were seen while looking around).
  // Sparse rays leave holes, so each direction is probed at a few places before the face;
  // an unseen floor is taken to be at the start's height.
  const double d = std::min(def_.standoff_m, 3.0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  auto across = [&](const Eigen::Vector3d& dir_W, double max_m) {
    for (double back : {0.5, 0.25, 0.75, 1.0, 1.5}) {
      const double h = firstHitWide(p0 + dir * std::max(0.0, D - back * d), dir_W, max_m);
      if (h >= 0) return h;
    }
    return -1.0;
  };
  const double l_left = across(left, 6.0), l_right = across(-left, 6.0), h_up = across(up, 8.0);
  double h_down = across(-up, 4.0);
  if (h_down < 0) h_down = p0.z() - start_W_.z();
  if (l_left < 0 || l_right < 0 || h_up < 0) {
    face_failure_ = std::string("no wall seen before the face within ") + (l_left < 0    ? "6 m to the left"
                                                                           : l_right < 0 ? "6 m to the right"
                                                                                         : "8 m above");
    return false;
  }
  const double lmin = -l_right, lmax = l_left, zmin = p0.z() - h_down, zmax = p0.z() + h_up;
  stats_.face_width_m = lmax - lmin;
  stats_.face_bottom_m = zmin;
  stats_.face_top_m = zmax;
  const double vfp = 2 * d * std::tan(radians(0.5 * def_.camera_vfov_deg));
  const double spacing = std::max(0.2, (1.0 - def_.row_overlap) * vfp);
  const double z_lo = std::max(start_W_.z() + def_.min_height_m, zmin + 0.5 * vfp);
  const double z_hi = std::max(z_lo, std::min(zmax - def_.ceiling_margin_m, zmax - 0.5 * vfp));
  std::vector<double> rows;
  for (double z = z_lo; z < z_hi - 0.1; z += spacing) rows.push_back(z);
  rows.push_back(z_hi);
  stats_.zigzag_rows = static_cast<int>(rows.size());
  double a = lmin + def_.side_safe_m, b = lmax - def_.side_safe_m;
  if (a > b) a = b = 0.5 * (lmin + lmax);
  const Eigen::Vector3d c = face_point_W_ - dir * d;
  zigzag_.clear();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double first = i % 2 == 0 ? b : a, second = i % 2 == 0 ? a : b;
    for (double l : {first, second}) {
      Eigen::Vector3d w = c + left * l;
      w.z() = rows[i];
      if (!zigzag_.empty() && (w - zigzag_.back()).norm() < 0.05) continue;
      ++stats_.zigzag_waypoints;
      if (!checker_->poseFree(w, heading_) || (!zigzag_.empty() && !checker_->segmentFree(zigzag_.back(), w))) {
        ++stats_.zigzag_skipped;
        continue;
      }
      zigzag_.push_back(w);
    }
  }
  if (zigzag_.empty()) face_failure_ = "every zigzag waypoint is blocked";
  return !zigzag_.empty();
}

bool InspectionPlanner::rrtTo(const Eigen::Vector3d& from_W, const Eigen::Vector3d& goal,
                              std::vector<Eigen::Vector3d>& path) {
  // A vehicle that stepped aside for someone may sit where its box touches unknown space:
  // plan from the nearest free point within 0.6 m at the same height.
  Eigen::Vector3d from = from_W;
  if (!checker_->poseFree(from)) {
    bool found = false;
    for (double r = 0.1; r <= 0.6 + 1e-9 && !found; r += 0.1)
      for (int k = 0; k < 16 && !found; ++k) {
        const double a = k * kPi / 8;
        const Eigen::Vector3d q = from_W + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0);
        if (checker_->poseFree(q)) from = q, found = true;
      }
    if (!found) return false;
  }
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
  // walkway passing distance), then any.
  const double keep = std::min(def_.walkway_pass_m, walkwayDistance(p0, p0)) - 0.1;
  for (int pass = 0; pass < 2; ++pass) {
    auto clear = [&](const Eigen::Vector3d& b) {
      return pass == 1 || walkway_.empty() || walkwayDistance(p0, b) >= keep;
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

void InspectionPlanner::handlePeople(const StateEstimate& x, const std::vector<PersonTrack>& people) {
  const std::vector<Eigen::Vector3d> rest = follower_.remaining();
  Eigen::Vector3d v_plan = Eigen::Vector3d::Zero();
  if (!person_hold_ && rest.size() >= 2 && (rest[1] - rest[0]).norm() > 1e-6)
    v_plan = (rest[1] - rest[0]).normalized() * def_.cruise_speed_mps;
  // The person predicted to come closest while the vehicle goes on as planned.
  const PersonTrack* worst = nullptr;
  double worst_d = def_.person_keepout_m;
  for (const PersonTrack& p : people)
    for (double tau = 0.0; tau <= def_.person_lookahead_s + 1e-9; tau += 0.25) {
      const double d = ((p.p_W + p.v_W * tau) - (x.p_WB + v_plan * tau)).head<2>().norm();
      if (d < worst_d) worst_d = d, worst = &p;
    }
  if (worst == nullptr) {
    if (person_hold_) {
      if (clear_since_ < 0) clear_since_ = t_s_;
      if (t_s_ - clear_since_ >= def_.person_clear_s) {
        person_hold_ = false;
        // Going along the tunnel, a new leg starts from where the vehicle stepped aside:
        // resuming the old line would lead back past the person (who may stand there) and
        // into the next hold.
        if (state_ == PlannerState::Forward) {
          follower_.hover(x.p_WB, follower_.yaw(), 0.0);
          if (!planForward(x, def_.forward_search_deg)) enter(PlannerState::AfterInfoGatherForward, x);
        } else if (state_ == PlannerState::Backward) {
          follower_.hover(x.p_WB, follower_.yaw(), 0.0);
          headHome(x);
        } else {
          follower_.resume(x.p_WB);
        }
      }
    }
    return;
  }
  if (!person_hold_) {
    person_hold_ = true;
    ++stats_.person_holds;
    follower_.pause(x.p_WB);
  }
  clear_since_ = -1.0;
  if (state_ == PlannerState::Stop) return;  // at home, about to land: hold, do not wander off
  // Get out of the way across the tunnel: to the side away from the person (the side with
  // more room when it is dead ahead) until passing distance, and back off along the way
  // when it is closer than the retreat distance.
  double along = follower_.yaw();
  if (rest.size() >= 2 && (rest[1] - rest[0]).head<2>().norm() > 1e-3)
    along = std::atan2(rest[1].y() - rest[0].y(), rest[1].x() - rest[0].x());
  const Eigen::Vector3d fwd = horizontal(along), side = leftOf(along);
  Eigen::Vector3d rel = x.p_WB - worst->p_W;
  rel.z() = 0.0;
  const double lateral = rel.dot(side), ahead = -rel.dot(fwd);  // person ahead: > 0
  Eigen::Vector3d step = Eigen::Vector3d::Zero();
  if (std::abs(lateral) < def_.person_pass_m) {
    double dir = lateral >= 0 ? 1.0 : -1.0;
    if (std::abs(lateral) < 0.2)
      dir = checker_->rayClearance(x.p_WB, side, 3.0) >= checker_->rayClearance(x.p_WB, -side, 3.0) ? 1.0 : -1.0;
    step += side * (dir * std::min(0.6, def_.person_pass_m - std::abs(lateral)));
  }
  Eigen::Vector3d back = Eigen::Vector3d::Zero();
  if (rel.norm() < def_.person_retreat_m && ahead > 0)
    back = -fwd * std::min(0.6, def_.person_retreat_m - rel.norm() + 0.2);
  const Eigen::Vector3d across = step;
  step += back;
  if (step.norm() < 1e-6) return;
  // Never step toward anyone else: no one may end up nearer than they are now, or nearer
  // than the passing distance.
  auto clearOfOthers = [&](const Eigen::Vector3d& target) {
    for (const PersonTrack& p : people) {
      const double now = (x.p_WB - p.p_W).head<2>().norm(), then = (target - p.p_W).head<2>().norm();
      if (then < std::min(now, def_.person_pass_m) - 1e-6) return false;
    }
    return true;
  };
  // Both at once; else backing off alone, or stepping aside alone (against a wall, one of
  // them is blocked); else straight away from the person.
  const Eigen::Vector3d away =
      rel.norm() > 1e-6 ? Eigen::Vector3d(rel.normalized() * 0.6) : Eigen::Vector3d(-fwd * 0.6);
  for (const Eigen::Vector3d& move : {step, back, across, away}) {
    if (move.norm() < 1e-6) continue;
    for (double f : {1.0, 0.5, 0.25}) {
      Eigen::Vector3d target = x.p_WB + move * f;
      target.z() = follower_.target().z();
      if (clearOfOthers(target) && checker_->segmentFree(x.p_WB, target)) {
        follower_.pause(target);
        ++stats_.person_retreats;
        return;
      }
    }
  }
}

void InspectionPlanner::step(const StateEstimate& x, int map_version) {
  const bool map_changed = map_version != last_map_version_;
  last_map_version_ = map_version;
  if (map_changed && !person_hold_ && !follower_.done() && !pathStillFree()) {
    ++stats_.replans;
    switch (state_) {
      case PlannerState::Forward:
        follower_.hover(x.p_WB, follower_.yaw(), 0.0);
        if (!planForward(x, def_.forward_search_deg)) enter(PlannerState::AfterInfoGatherForward, x);
        return;
      case PlannerState::PreInspection: {
        std::vector<Eigen::Vector3d> path;
        follower_.hover(x.p_WB, follower_.yaw(), 0.0);
        if (!zigzag_.empty() && rrtTo(x.p_WB, zigzag_.front(), path)) {
          follower_.followPath(path, true, 0.0);
        } else {
          stats_.stop_reason = "no path to the face";
          headHome(x);
        }
        return;
      }
      case PlannerState::Backward:
        follower_.hover(x.p_WB, follower_.yaw(), 0.0);
        headHome(x);
        return;
      default: break;  // look-arounds and the zigzag hold their ground
    }
  }
  if (person_hold_ || !follower_.done()) return;
  switch (state_) {
    case PlannerState::Init:
      if (phase_ == 0) {
        lookAround(x);  // build the first map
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
      if (!planForward(x, def_.forward_search_deg)) enter(PlannerState::AfterInfoGatherForward, x);
      break;
    case PlannerState::AfterInfoGatherForward:
      if (planForward(x, def_.gather_search_deg)) {
        enter(PlannerState::Forward, x);
        break;
      }
      enter(PlannerState::PreInspection, x);
      {
        std::vector<Eigen::Vector3d> path;
        if (planFace(x) && rrtTo(follower_.target(), zigzag_.front(), path)) {
          follower_.followPath(path, true, 0.0);
          break;
        }
      }
      stats_.stop_reason = zigzag_.empty() ? "no dead-end face found: " + face_failure_ : "no path to the face";
      headHome(x);
      break;
    case PlannerState::PreInspection: enter(PlannerState::Inspection, x); break;
    case PlannerState::Inspection: headHome(x); break;
    case PlannerState::Backward:
      if (leg_reaches_home_ && (x.p_WB - home_W_).norm() < 2 * def_.home_tolerance_m)
        enter(PlannerState::Stop, x);
      else
        enter(PlannerState::AfterInfoGatherBackward, x);
      break;
    case PlannerState::AfterInfoGatherBackward: headHome(x); break;
    case PlannerState::Stop:
      // Back home: face into the tunnel as at the start, localise against the start map
      // (a depth frame matched to it), fly the correction, hover, done.
      if (phase_ == 0) {
        if (leg_reaches_home_ && start_map_) {
          follower_.turn(follower_.target(), follower_.yaw(), {wrapPi(start_heading_ - follower_.yaw())});
          phase_ = 1;
        } else {
          follower_.hover(follower_.target(), follower_.yaw(), def_.stop_hover_s);
          phase_ = 3;
        }
      } else if (phase_ == 1) {
        want_depth_ = true;
        want_depth_since_ = t_s_;
        phase_ = 2;
      } else if (phase_ == 2) {
        if (want_depth_ && t_s_ - want_depth_since_ < 2.0) break;  // waiting for a frame
        want_depth_ = false;
        follower_.hover(follower_.target(), follower_.yaw(), def_.stop_hover_s);
        phase_ = 3;
      } else {
        finished_ = true;
      }
      break;
  }
}

void InspectionPlanner::observeDepth(const DepthImage& d, const StateEstimate& x) {
  if (!want_depth_ || !start_map_) return;
  want_depth_ = false;
  const Eigen::Isometry3d T_WC = T_WB(x) * d.T_BC;
  std::vector<Eigen::Vector3d> pts;
  for (int v = 4; v < d.height; v += 8)
    for (int u = 4; u < d.width; u += 8) {
      const float z = d.depth_m[static_cast<std::size_t>(v) * d.width + u];
      if (std::isnan(z) || z > 6.0f) continue;
      pts.push_back(T_WC * Eigen::Vector3d((u + 0.5 - d.cx) / d.fx * z, (v + 0.5 - d.cy) / d.fy * z, z));
    }
  if (pts.size() < 50) return;
  auto score = [&](const Eigen::Vector3d& o) {
    int n = 0;
    for (const Eigen::Vector3d& p : pts) {
      const Eigen::Vector3d q = p + o;
      const octomap::OcTreeNode* node = start_map_->search(q.x(), q.y(), q.z());
      n += node != nullptr && start_map_->isNodeOccupied(node);
    }
    return n;
  };
  // A translation across the tunnel and in height (the compass holds the heading; along the
  // tunnel, uniform walls pin nothing down and the start map's extent would bias it):
  // coarse, then fine; among near-ties the smallest correction wins.
  const Eigen::Vector3d across = leftOf(start_heading_);
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  const int s0 = score(best);
  for (const auto& [step, span] : {std::pair{0.2, 1.0}, std::pair{0.05, 0.2}}) {
    const Eigen::Vector3d c = best;
    std::vector<std::pair<Eigen::Vector3d, int>> scored;
    int top = 0;
    for (double dl = -span; dl <= span + 1e-9; dl += step)
      for (double dz = -span; dz <= span + 1e-9; dz += step) {
        const Eigen::Vector3d o = c + across * dl + Eigen::Vector3d(0, 0, dz);
        scored.emplace_back(o, score(o));
        top = std::max(top, scored.back().second);
      }
    for (const auto& [o, sc] : scored)
      if (sc >= 0.97 * top && (o.norm() < best.norm() || score(best) < 0.97 * top)) best = o;
  }
  if (score(best) < 1.15 * s0 + 5 || best.norm() < 0.03) return;  // no clear improvement
  // The points sit at +drift from where the start map has them: the true start is at home + drift.
  stats_.relocalised = true;
  stats_.relocalisation_m = -best;
  Eigen::Vector3d target = follower_.target() - best;
  if (checker_->segmentFree(follower_.target(), target))
    follower_.followPath({follower_.target(), target}, false, follower_.yaw());
}

Setpoint InspectionPlanner::update(std::uint64_t t_us, const StateEstimate& x, const PeopleTracker& people,
                                   int map_version) {
  t_s_ = t_us * 1e-6;
  if (t_us >= next_tick_us_ && !finished_) {
    next_tick_us_ += tick_period_us_;
    const auto w0 = std::chrono::steady_clock::now();
    people_ = people.people(t_us);
    recordWalkways(people_);
    handlePeople(x, people_);
    step(x, map_version);
    ++stats_.ticks;
    stats_.tick_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
  }
  return follower_.update(t_s_, x);
}

}  // namespace adit::autonomy
