// The planner around people: new paths that pass them and their walkways, and holding or
// stepping aside when one is predicted to come too close.
#include "autonomy/geometry.hpp"
#include "autonomy/inspection_planner.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace adit::autonomy {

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
  // passing distance of the tracked people ahead, across where they will be in
  // person_lookahead_s on the tracker's velocity (a crosser is passed behind, not stepped
  // along with), and inside the walkways' passing distance, plus a little for the shift
  // itself. (planForward weighs the walkways against the walls in its choice of heading.)
  std::vector<double> tracks;  // lateral offsets (to the left) from the end
  for (const PersonTrack& p : people_) {
    const Eigen::Vector3d rel = p.p_W - end;
    const double ahead = rel.dot(fwd), side = (rel + p.v_W * def_.person_lookahead_s).dot(left);
    if (ahead >= -1.5 && ahead <= 4.0 && std::abs(side) < def_.person_pass_m) tracks.push_back(side);
  }
  if (tracks.empty()) return false;
  auto cost = [&](double s) {
    double t = 0.0;
    for (double side : tracks) t = std::max(t, def_.person_pass_m - std::abs(side - s));
    return 4.0 * (t + walkwayCost(end + left * s, heading)) + 0.02 * std::abs(s);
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

// Where steady tracks were when a detection updated them: not where the tracker predicts
// them between detections, nor while it coasts a track it no longer sees (a few seconds on
// a velocity that may be wrong: a standing person's track drifting off across the hall).
void InspectionPlanner::recordWalkways(const std::vector<PersonTrack>& people, std::uint64_t t_us) {
  if (def_.walkway_pass_m <= 0 && def_.row_walkway_clear_m <= 0) return;
  for (const PersonTrack& p : people) {
    if (p.hits < PersonTrack::kVelocityHits || walkway_.size() >= 5000) continue;  // steady tracks only
    auto seen = std::find_if(walkway_updates_.begin(), walkway_updates_.end(),
                             [&](const std::pair<int, std::uint64_t>& u) { return u.first == p.id; });
    if (seen == walkway_updates_.end()) seen = walkway_updates_.insert(seen, {p.id, 0});
    if (p.t_us <= seen->second) continue;
    seen->second = p.t_us;
    Eigen::Vector3d v = p.v_W;
    // people() extrapolates a track from its last update (at most a second): undo that.
    const double since_s = (static_cast<double>(t_us) - static_cast<double>(p.t_us)) * 1e-6;
    Eigen::Vector3d q = p.p_W - v * std::clamp(since_s, 0.0, 1.0);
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

namespace {
// Someone walked there across the way `along` (more than ~30 deg off it); stepping aside does
// not help against them. Where they stood, no direction: it counts either way.
template <typename WalkwayPoint>
bool crosses(const WalkwayPoint& w, const Eigen::Vector3d& along) {
  return std::abs(w.dir_W.dot(along)) < 0.85 && w.dir_W.squaredNorm() > 0.25;
}
}  // namespace

bool InspectionPlanner::lookBehind(const StateEstimate& x) {
  constexpr double kLookBehindNearM = 10.0;
  if (def_.look_behind_s <= 0.0 || t_s_ - last_look_behind_s_ < def_.look_behind_s) return false;
  const Eigen::Vector3d way = horizontal(follower_.yaw()), left = leftOf(follower_.yaw());
  double side = 0.0;
  bool along = false;
  for (const WalkwayPoint& w : walkway_) {
    Eigen::Vector3d rel = w.p_W - x.p_WB;
    rel.z() = 0.0;
    const bool walking_along = w.dir_W.squaredNorm() > 0.25 && !crosses(w, way);  // not standing, not crossing
    if (!walking_along || rel.norm() > kLookBehindNearM) continue;
    along = true;
    side += rel.dot(left);
  }
  if (!along) return false;
  last_look_behind_s_ = t_s_;
  const double turn = (side >= 0.0 ? 1.0 : -1.0) * radians(150.0);
  follower_.turn(follower_.target(), follower_.yaw(), {turn, -turn});
  ++stats_.look_behinds;
  return true;
}

double InspectionPlanner::walkwayDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const Eigen::Vector2d a2 = a.head<2>(), ab = (b - a).head<2>();
  const double len2 = ab.squaredNorm();
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d along =
      len2 > 0 ? Eigen::Vector3d(Eigen::Vector3d(ab.x(), ab.y(), 0.0) / std::sqrt(len2)) : Eigen::Vector3d::Zero();
  for (const WalkwayPoint& w : walkway_) {
    if (len2 > 0 && crosses(w, along)) continue;
    const Eigen::Vector2d aw = w.p_W.head<2>() - a2;
    const double t = len2 > 0 ? std::clamp(aw.dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (aw - ab * t).norm());
  }
  return best;
}

double InspectionPlanner::walkwayCost(const Eigen::Vector3d& p, double heading) const {
  if (def_.walkway_pass_m <= 0 || walkway_.empty()) return 0.0;
  const Eigen::Vector3d fwd = horizontal(heading);
  double nearest = std::numeric_limits<double>::infinity();
  for (const WalkwayPoint& w : walkway_) {
    if (crosses(w, fwd)) continue;
    nearest = std::min(nearest, (w.p_W - p).head<2>().norm());
  }
  return std::max(0.0, def_.walkway_pass_m - nearest);
}

// The person predicted to come closest, inside the keep-out distance, while the vehicle goes
// on as planned; null when none does.
const PersonTrack* InspectionPlanner::closestComing(const StateEstimate& x, const std::vector<PersonTrack>& people,
                                                    const std::vector<Eigen::Vector3d>& rest) const {
  Eigen::Vector3d v_plan = Eigen::Vector3d::Zero();
  if (!person_hold_ && rest.size() >= 2 && (rest[1] - rest[0]).norm() > 1e-6)
    v_plan = (rest[1] - rest[0]).normalized() * def_.cruise_speed_mps;
  const PersonTrack* worst = nullptr;
  double worst_d = def_.person_keepout_m;
  for (const PersonTrack& p : people)
    for (double tau = 0.0; tau <= def_.person_lookahead_s + 1e-9; tau += 0.25) {
      const double d = ((p.p_W + p.v_W * tau) - (x.p_WB + v_plan * tau)).head<2>().norm();
      if (d < worst_d) worst_d = d, worst = &p;
    }
  return worst;
}

// Ends a hold once the way has been clear for person_clear_s.
void InspectionPlanner::resumeWhenClear(const StateEstimate& x) {
  if (!person_hold_) return;
  if (clear_since_ < 0) clear_since_ = t_s_;
  if (t_s_ - clear_since_ < def_.person_clear_s) return;
  person_hold_ = false;
  // Going along the tunnel, a new leg starts from where the vehicle stepped aside: resuming
  // the old line would lead back past the person (who may stand there) and into the next hold.
  if (state_ == PlannerState::Forward) {
    ++stats_.replans_after_hold;
    follower_.hover(x.p_WB, follower_.yaw(), 0.0);
    if (!planForward(x, def_.forward_search_deg)) enter(PlannerState::AfterInfoGatherForward, x);
  } else if (state_ == PlannerState::Backward) {
    ++stats_.replans_after_hold;
    follower_.hover(x.p_WB, follower_.yaw(), 0.0);
    headHome(x);
  } else {
    follower_.resume(x.p_WB);
  }
}

// Gets out of the way across the tunnel: to the side away from the person (when it is dead
// ahead, the side away from the walkways, else the side with more room) until passing
// distance, and back off along the way when it is closer than the retreat distance. Never
// steps toward anyone else, nor (unless nothing else gets away) where people were seen.
void InspectionPlanner::stepAside(const StateEstimate& x, const PersonTrack& worst,
                                  const std::vector<PersonTrack>& people) {
  const Eigen::Vector3d fwd = horizontal(hold_along_), side = leftOf(hold_along_);
  Eigen::Vector3d rel = x.p_WB - worst.p_W;
  rel.z() = 0.0;
  const double lateral = rel.dot(side), ahead = -rel.dot(fwd);  // person ahead: > 0
  Eigen::Vector3d step = Eigen::Vector3d::Zero();
  if (std::abs(lateral) < def_.person_pass_m) {
    double dir = lateral >= 0 ? 1.0 : -1.0;
    if (std::abs(lateral) < 0.2) {  // dead ahead: away from where people walked, else to more room
      const double walk_l = walkwayCost(x.p_WB + side * 0.6, hold_along_);
      const double walk_r = walkwayCost(x.p_WB - side * 0.6, hold_along_);
      if (walk_l != walk_r)
        dir = walk_l < walk_r ? 1.0 : -1.0;
      else
        dir = checker_->rayClearance(x.p_WB, side, 3.0) >= checker_->rayClearance(x.p_WB, -side, 3.0) ? 1.0 : -1.0;
    }
    step += side * (dir * std::min(0.6, def_.person_pass_m - std::abs(lateral)));
  }
  Eigen::Vector3d back = Eigen::Vector3d::Zero();
  if (rel.norm() < def_.person_retreat_m && ahead > 0)
    back = -fwd * std::min(0.6, def_.person_retreat_m - rel.norm() + 0.2);
  const Eigen::Vector3d across = step;
  step += back;
  if (step.norm() < 1e-6) return;
  // No one may end up nearer than they are now, or nearer than the passing distance.
  // Nor, first, nearer where people were seen (walking or standing), who may be there unseen;
  // then, with the person still coming, anywhere else.
  auto clearOfOthers = [&](const Eigen::Vector3d& target, bool walkways) {
    auto closer = [&](const Eigen::Vector3d& p_W) {
      const double now = (x.p_WB - p_W).head<2>().norm(), then = (target - p_W).head<2>().norm();
      return then < std::min(now, def_.person_pass_m) - 1e-6;
    };
    for (const PersonTrack& p : people)
      if (closer(p.p_W)) return false;
    if (walkways && def_.walkway_pass_m > 0)
      for (const WalkwayPoint& w : walkway_)
        if (closer(w.p_W)) return false;
    return true;
  };
  // Nor may it end nearer a wall it moves toward than a metre, or than it is when nearer
  // already (rays capped at 1 m), across the tunnel and the way it moves: pressed against a
  // wall, it has no way on and may touch it turning.
  auto clearOfWalls = [&](const Eigen::Vector3d& target) {
    Eigen::Vector3d d = target - x.p_WB;
    d.z() = 0.0;
    if (d.norm() < 1e-6) return true;
    auto wall = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& dir) {  // occupied only, as walls are
      const double h = firstHitWide(*map_, p, dir, 1.0);
      return h < 0 ? 1.0 : h;
    };
    for (const Eigen::Vector3d& dir :
         {Eigen::Vector3d(d.normalized()), Eigen::Vector3d(side * (d.dot(side) >= 0 ? 1.0 : -1.0))})
      if (wall(target, dir) < wall(x.p_WB, dir) - 1e-6) return false;
    return true;
  };
  // Both at once; else backing off alone, or stepping aside alone (against a wall, one of
  // them is blocked); else straight away from the person.
  const Eigen::Vector3d away =
      rel.norm() > 1e-6 ? Eigen::Vector3d(rel.normalized() * 0.6) : Eigen::Vector3d(-fwd * 0.6);
  for (const bool walkways : {true, false})
    for (const Eigen::Vector3d& move : {step, back, across, away}) {
      if (move.norm() < 1e-6) continue;
      for (double f : {1.0, 0.5, 0.25}) {
        Eigen::Vector3d target = x.p_WB + move * f;
        target.z() = follower_.target().z();
        if (clearOfOthers(target, walkways) && clearOfWalls(target) && checker_->segmentFree(x.p_WB, target)) {
          follower_.pause(target);
          ++stats_.person_retreats;
          return;
        }
      }
    }
}

// Tracks gone since the last tick are remembered where the tracker last had them (at most a
// second past their last detection, on their velocity), standing, for person_memory_s, or
// until a track is again within a metre of them.
void InspectionPlanner::rememberLost(std::uint64_t t_us) {
  if (def_.person_memory_s <= 0) return;
  const auto memory_us = static_cast<std::uint64_t>(def_.person_memory_s * 1e6);
  for (const PersonTrack& before : tracked_before_) {
    const bool gone = std::none_of(people_.begin(), people_.end(), [&](const PersonTrack& p) { return p.id == before.id; });
    if (!gone) continue;
    PersonTrack ghost = before;
    ghost.v_W.setZero();
    ghost.t_us = t_us;  // when it was lost
    lost_.push_back(ghost);
  }
  tracked_before_ = people_;
  lost_.erase(std::remove_if(lost_.begin(), lost_.end(),
                             [&](const PersonTrack& g) {
                               return t_us > g.t_us + memory_us ||
                                      std::any_of(people_.begin(), people_.end(), [&](const PersonTrack& p) {
                                        return (p.p_W - g.p_W).head<2>().norm() < 1.0;
                                      });
                             }),
              lost_.end());
}

void InspectionPlanner::handlePeople(const StateEstimate& x, const std::vector<PersonTrack>& people) {
  const std::vector<Eigen::Vector3d> rest = follower_.remaining();
  const PersonTrack* worst = closestComing(x, people, rest);
  if (worst == nullptr) {
    resumeWhenClear(x);
    return;
  }
  if (!person_hold_) {
    person_hold_ = true;
    ++stats_.person_holds;
    // The way the vehicle was going, fixed for the hold: its steps aside replace the path, and
    // sides taken from those would flip from one tick to the next. Along the tunnel (forward
    // or back, as the path went), not along a leg that crosses it.
    hold_along_ = heading_;
    if (rest.size() >= 2 && (rest[1] - rest[0]).head<2>().dot(horizontal(heading_).head<2>()) < 0)
      hold_along_ = wrapPi(heading_ + kPi);
    follower_.pause(x.p_WB);
  }
  clear_since_ = -1.0;
  if (state_ == PlannerState::Stop) return;  // at home, about to land: hold, do not wander off
  stepAside(x, *worst, people);
}

}  // namespace adit::autonomy
