// The planner at the dead end: measuring the face from the map and laying the zigzag over it.
#include "autonomy/geometry.hpp"
#include "autonomy/inspection_planner.hpp"
#include "autonomy/map_align.hpp"

#include <Eigen/Eigenvalues>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace adit::autonomy {

// Probed in steps of half a voxel, on a 5 x 5 grid of voxels across the ray.
double firstHitWide(const octomap::OcTree& map, const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double max_m,
                    Eigen::Vector3d* hit_W) {
  const double res = map.getResolution();
  auto occupied = [&](const Eigen::Vector3d& q) {
    const octomap::OcTreeKey key = map.coordToKey(q.x(), q.y(), q.z());
    const octomap::OcTreeNode* n = map.search(key);
    if (n == nullptr || !map.isNodeOccupied(n)) return false;
    if (hit_W != nullptr) *hit_W = voxelCentre(map, key);
    return true;
  };
  Eigen::Vector3d e1 = dir.cross(Eigen::Vector3d::UnitZ());
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitX();
  e1.normalize();
  const Eigen::Vector3d e2 = dir.cross(e1);
  for (double s = 0.0; s <= max_m; s += 0.5 * res)
    for (int i = -2; i <= 2; ++i)
      for (int j = -2; j <= 2; ++j)
        if (occupied(from + dir * s + (e1 * i + e2 * j) * res)) return s;
  return -1.0;
}

// The way into the surface ahead, square to it. A fan of rays ahead of p0 (every 2 degrees
// within 60 of the guess) hits the surface and, where it is wide or near, the walls beside
// it; the surface is the one the ray along the guess meets, so the line through that hit
// with the most other hits within 5 cm of it is the surface's, refitted to those hits (total
// least squares). None when the ray ahead meets nothing, fewer than 8 hits lie on the line,
// or they scatter over 5 cm rms (faceNormal gives the guess then).
std::optional<double> surfaceNormal(const octomap::OcTree& map, const Eigen::Vector3d& p0, double guess) {
  std::vector<Eigen::Vector2d> hits;
  Eigen::Vector2d ahead = Eigen::Vector2d::Zero();
  bool have_ahead = false;
  for (int k = -30; k <= 30; ++k) {
    Eigen::Vector3d h;
    if (firstHitWide(map, p0, horizontal(guess + radians(2.0 * k)), 6.0, &h) < 0) continue;
    hits.push_back(h.head<2>());
    if (k == 0) ahead = h.head<2>(), have_ahead = true;
  }
  if (!have_ahead) return std::nullopt;
  auto onLine = [&](const Eigen::Vector2d& n) {  // the hits within 5 cm of the line through ahead, normal n
    std::vector<Eigen::Vector2d> in;
    for (const auto& h : hits)
      if (std::abs((h - ahead).dot(n)) <= 0.05) in.push_back(h);
    return in;
  };
  std::vector<Eigen::Vector2d> best;
  for (const auto& q : hits) {
    const Eigen::Vector2d d = q - ahead;
    if (d.norm() < 0.3) continue;
    std::vector<Eigen::Vector2d> in = onLine(Eigen::Vector2d(-d.y(), d.x()).normalized());
    if (in.size() > best.size()) best = std::move(in);
  }
  if (best.size() < 8) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& h : best) mean += h / static_cast<double>(best.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& h : best) cov += (h - mean) * (h - mean).transpose() / static_cast<double>(best.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);  // eigenvalues ascending
  if (std::sqrt(std::max(0.0, eig.eigenvalues()(0))) > 0.05) return std::nullopt;
  Eigen::Vector2d n = eig.eigenvectors().col(0);
  if (n.dot(horizontal(guess).head<2>()) < 0) n = -n;
  return std::atan2(n.y(), n.x());
}

double faceNormal(const octomap::OcTree& map, const Eigen::Vector3d& p0, double guess) {
  return surfaceNormal(map, p0, guess).value_or(guess);
}

// The side walls' normals, each turned a quarter back: the tunnel's direction, from both
// walls where both are straight enough, from one where only one is.
std::optional<double> tunnelAxis(const octomap::OcTree& map, const Eigen::Vector3d& p0, double guess) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (double side : {1.0, -1.0}) {
    const std::optional<double> n = surfaceNormal(map, p0, guess + side * kPi / 2);
    if (!n) continue;
    const double axis = wrapPi(*n - side * kPi / 2);
    if (std::abs(wrapPi(axis - guess)) <= radians(30.0)) sum += horizontal(axis).head<2>();
  }
  if (sum.norm() < 0.5) return std::nullopt;
  return std::atan2(sum.y(), sum.x());
}

// The face ahead of p0 and its extent; false (with face_failure_) when the map does not show it.
bool InspectionPlanner::measureFace(const Eigen::Vector3d& p0, FaceExtent& e) {
  // The face is square to the tunnel: its direction from the side walls where they show it,
  // else (walls out of reach) the face's own normal in the map, from the way the last Forward
  // paths went (they may have crossed at an angle, and steps aside for people bend them). The
  // walls are the better judge where both are there: metres of them are seen close on the way
  // in, while the face's front in the map is layered, seen from several places as the estimate
  // drifted, and a line through the layers can slant (11 deg off the walls in large_hall.lua
  // seed 8 with walkways on, 9 deg in seed 3: both then missed a strip of the face).
  if (const std::optional<double> axis = tunnelAxis(*map_, p0, heading_)) {
    heading_ = *axis;
  } else {
    if (trail_.size() >= 2) {
      const Eigen::Vector3d along = trail_.back() - trail_[trail_.size() - std::min<std::size_t>(trail_.size(), 5)];
      if (along.head<2>().norm() > 0.5) heading_ = std::atan2(along.y(), along.x());
    }
    heading_ = faceNormal(*map_, p0, heading_);
  }
  const Eigen::Vector3d dir = horizontal(heading_), left = leftOf(heading_);
  // The face: the first occupied voxel straight ahead.
  const double D = firstHitWide(*map_, p0, dir, 10.0);
  if (D < 0) {
    face_failure_ = "nothing occupied within 10 m ahead";
    return false;
  }
  stats_.face_distance_m = D;
  face_point_W_ = p0 + dir * D;
  // Its extent: the tunnel's cross-section just before it, from the first occupied voxels
  // to either side, below and above (the walls there were seen while looking around).
  // Sparse rays leave holes, so each direction is probed at a few places before the face (as
  // far back as the standoff and more, behind p0 when it came close); an unseen floor is
  // taken to be at the start's height.
  const double d = std::min(def_.standoff_m, 3.0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  auto across = [&](const Eigen::Vector3d& dir_W, double max_m) {
    for (double back : {0.5, 0.25, 0.75, 1.0, 1.5}) {
      const double h = firstHitWide(*map_, p0 + dir * (D - back * d), dir_W, max_m);
      if (h >= 0) return h;
    }
    return -1.0;
  };
  // Side walls as far as the depth camera sees (9 m) and a little more: a hall's may be
  // far off to one side of where the legs ended.
  constexpr double kSideSearchM = 10.0;
  const double l_left = across(left, kSideSearchM), l_right = across(-left, kSideSearchM), h_up = across(up, 8.0);
  double h_down = across(-up, 4.0);
  if (h_down < 0) h_down = p0.z() - start_W_.z();
  if (l_left < 0 || l_right < 0 || h_up < 0) {
    face_failure_ = std::string("no wall seen before the face within ") + (l_left < 0    ? "10 m to the left"
                                                                           : l_right < 0 ? "10 m to the right"
                                                                                         : "8 m above");
    return false;
  }
  e = {-l_right, l_left, p0.z() - h_down, p0.z() + h_up};
  stats_.face_width_m = e.lmax - e.lmin;
  stats_.face_bottom_m = e.zmin;
  stats_.face_top_m = e.zmax;
  return true;
}

// Rows across the face at the standoff, alternating direction, spaced by the camera's
// vertical footprint less the overlap; waypoints the map shows blocked are skipped.
void InspectionPlanner::layZigzag(const FaceExtent& e) {
  const Eigen::Vector3d dir = horizontal(heading_), left = leftOf(heading_);
  const double d = std::min(def_.standoff_m, 3.0);
  const double vfp = 2 * d * std::tan(radians(0.5 * def_.camera_vfov_deg));
  const double spacing = std::max(0.2, (1.0 - def_.row_overlap) * vfp);
  const double z_lo = std::max(start_W_.z() + def_.min_height_m, e.zmin + 0.5 * vfp);
  const double z_hi = std::max(z_lo, std::min(e.zmax - def_.ceiling_margin_m, e.zmax - 0.5 * vfp));
  std::vector<double> rows;
  for (double z = z_lo; z < z_hi - 0.1; z += spacing) rows.push_back(z);
  rows.push_back(z_hi);
  stats_.zigzag_rows = static_cast<int>(rows.size());
  double a = e.lmin + def_.side_safe_m, b = e.lmax - def_.side_safe_m;
  if (a > b) a = b = 0.5 * (e.lmin + e.lmax);
  const double mid = 0.5 * (a + b);
  // Only rows 2 m long or more move off walkways: in a narrower tunnel there is no room
  // across to keep off one, coming nearer the face leaves gaps between the rows, and the
  // holds keep people clear.
  const bool room = b - a >= kRowRoomM;
  const RowEnd ends[2] = {placeRowEnd(b, mid, d, e.lmax, room), placeRowEnd(a, mid, d, e.lmin, room)};
  stats_.zigzag_walkway_clip_m = (b - ends[0].l) + (ends[1].l - a) + (2 * d - ends[0].standoff_m - ends[1].standoff_m);
  zigzag_.clear();
  zigzag_look_.clear();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (const RowEnd& end : {ends[i % 2], ends[1 - i % 2]}) {
      Eigen::Vector3d w = face_point_W_ - dir * end.standoff_m + left * end.l;
      w.z() = rows[i];
      if (!zigzag_.empty() && (w - zigzag_.back()).norm() < 0.05) continue;
      ++stats_.zigzag_waypoints;
      if (!checker_->poseFree(w, heading_) || (!zigzag_.empty() && !checker_->segmentFree(zigzag_.back(), w))) {
        ++stats_.zigzag_skipped;
        continue;
      }
      zigzag_.push_back(w);
      zigzag_look_.push_back(end.look_rad);
    }
  if (zigzag_.empty()) face_failure_ = "every zigzag waypoint is blocked";
}

// A row's end at l0 (across, from the face's centre line) and the standoff d, unless that is
// nearer a walkway than row_walkway_clear_m: then nearer the face (by quarters of a metre,
// to 1.5 m from it: a walkway that ends short of the face falls behind), else moved in by
// tenths toward the row's middle `mid`, 1.5 m from the face. An end
// whose footprint no longer reaches the face's edge (at `edge`) looks toward it, as far as
// the coverage range (3 m) reaches, by turning there.
InspectionPlanner::RowEnd InspectionPlanner::placeRowEnd(double l0, double mid, double d, double edge,
                                                         bool may_move) const {
  const Eigen::Vector3d dir = horizontal(heading_), left = leftOf(heading_);
  // Someone seen walking toward the face walks on (the tracks end where the cameras stopped
  // seeing them, not where the walk ends): within kWalkwayRunM of such a point, ahead along
  // the face's normal, only the distance across counts.
  constexpr double kWalkwayRunM = 6.0;
  auto clear = [&](double l, double standoff) {
    const Eigen::Vector3d p = face_point_W_ - dir * standoff + left * l;
    for (const WalkwayPoint& w : walkway_) {
      Eigen::Vector3d rel = p - w.p_W;
      rel.z() = 0.0;
      const double along = rel.dot(dir);
      const bool toward = w.dir_W.dot(dir) > 0.85 && along > 0.0 && along < kWalkwayRunM;
      if ((toward ? std::abs(rel.dot(left)) : rel.norm()) < def_.row_walkway_clear_m) return false;
    }
    return true;
  };
  RowEnd end{l0, d, 0.0};
  const double nearest = std::min(d, kNearestRowEndM);
  if (may_move && def_.row_walkway_clear_m > 0 && !clear(l0, d)) {
    end = {mid, nearest, 0.0};
    bool found = false;
    for (double standoff = d - 0.25; !found && standoff >= nearest - 1e-9; standoff -= 0.25)
      if (clear(l0, standoff)) end = {l0, standoff, 0.0}, found = true;
    // Moved in, it comes as near the face as it may, so that a look from there reaches the
    // edge within the coverage range.
    const double toward = mid >= l0 ? 1.0 : -1.0;
    for (int k = 1; !found && (mid - (l0 + 0.1 * k * toward)) * toward >= -1e-9; ++k)
      if (clear(l0 + 0.1 * k * toward, nearest)) end = {l0 + 0.1 * k * toward, nearest, 0.0}, found = true;
  }
  // How far across the footprint reaches from here, and what is left to the edge (the
  // coverage samples keep 0.1 m inside it).
  const double half = radians(0.5 * def_.camera_hfov_deg), side = edge >= end.l ? 1.0 : -1.0;
  const double need = std::abs(edge - end.l) - 0.1, reach = std::sqrt(std::max(0.0, 9.0 - end.standoff_m * end.standoff_m));
  if (need > end.standoff_m * std::tan(half) + 0.05)
    end.look_rad = side * std::clamp(std::atan(std::min(need, reach) / end.standoff_m) - half + radians(5.0), 0.0,
                                     radians(50.0));
  return end;
}

bool InspectionPlanner::planFace(const StateEstimate&) {
  FaceExtent e;
  if (!measureFace(follower_.target(), e)) return false;
  layZigzag(e);
  return !zigzag_.empty();
}

}  // namespace adit::autonomy
