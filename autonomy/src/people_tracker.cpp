#include "autonomy/people_tracker.hpp"
#include "autonomy/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adit::autonomy {

Eigen::Vector3d detectionPoint(const Detection& d, const Eigen::Isometry3d& T_WC, double body_depth_m) {
  return T_WC * (direction_C(d) * (d.range_m + body_depth_m));
}

PeopleTracker::PeopleTracker(const TrackerDef& def) : def_(def) {}

void PeopleTracker::recordPose(const StateEstimate& x) {
  if (pose_count_ > 0 && x.t_us < poses_[(pose_count_ - 1) % poses_.size()].t_us + 20000) return;
  poses_[pose_count_++ % poses_.size()] = x;
}

void PeopleTracker::update(const DetectionSample& s, const StateEstimate& now) {
  // The recorded pose nearest the capture time (else the current one).
  const StateEstimate* at = &now;
  std::uint64_t nearest = now.t_us > s.t_us ? now.t_us - s.t_us : s.t_us - now.t_us;
  for (std::size_t i = 0; i < std::min(pose_count_, poses_.size()); ++i) {
    const StateEstimate& p = poses_[i];
    const std::uint64_t d = p.t_us > s.t_us ? p.t_us - s.t_us : s.t_us - p.t_us;
    if (d < nearest) nearest = d, at = &p;
  }
  const StateEstimate& x = *at;
  const Eigen::Isometry3d T_WC = T_WB(x) * s.T_BC;
  std::vector<bool> used(tracks_.size(), false);
  for (const Detection& d : s.detections) {
    const Eigen::Vector3d p = detectionPoint(d, T_WC, def_.body_depth_m);
    // Nearest unused track, by horizontal distance to its prediction.
    int best = -1;
    double best_d = def_.gate_m;
    for (std::size_t i = 0; i < tracks_.size(); ++i) {
      if (used[i]) continue;
      const PersonTrack& t = tracks_[i];
      const double dt = (static_cast<double>(s.t_us) - static_cast<double>(t.t_us)) * 1e-6;
      const Eigen::Vector3d pred = t.p_W + t.v_W * dt;
      const double dist = (pred - p).head<2>().norm();
      if (dist < best_d) best_d = dist, best = static_cast<int>(i);
    }
    if (best < 0) {
      PersonTrack t;
      t.id = next_id_++;
      t.p_W = p;
      t.t_us = s.t_us;
      t.hits = 1;
      tracks_.push_back(t);
      used.push_back(true);
      continue;
    }
    PersonTrack& t = tracks_[static_cast<std::size_t>(best)];
    used[static_cast<std::size_t>(best)] = true;
    const double dt = std::max(1e-3, (static_cast<double>(s.t_us) - static_cast<double>(t.t_us)) * 1e-6);
    const Eigen::Vector3d pred = t.p_W + t.v_W * dt;
    const Eigen::Vector3d r = p - pred;
    t.p_W = pred + def_.alpha * r;
    t.v_W += (def_.beta / dt) * r;
    t.v_W.z() = 0.0;
    t.t_us = s.t_us;
    ++t.hits;
  }
  const auto forget = static_cast<std::uint64_t>(def_.forget_s * 1e6);
  tracks_.erase(
      std::remove_if(tracks_.begin(), tracks_.end(), [&](const PersonTrack& t) { return s.t_us > t.t_us + forget; }),
      tracks_.end());
}

std::vector<PersonTrack> PeopleTracker::people(std::uint64_t t_us) const {
  std::vector<PersonTrack> out;
  const auto forget = static_cast<std::uint64_t>(def_.forget_s * 1e6);
  for (const PersonTrack& t : tracks_) {
    if (t.hits < def_.confirm_hits || t_us > t.t_us + forget) continue;
    PersonTrack p = t;
    if (p.hits < PersonTrack::kVelocityHits) p.v_W.setZero();
    const double dt = std::max(0.0, (static_cast<double>(t_us) - static_cast<double>(t.t_us)) * 1e-6);
    // Walkers keep going; extrapolate at most a second so a stale track does not run off.
    p.p_W += p.v_W * std::min(dt, 1.0);
    out.push_back(p);
  }
  return out;
}

}  // namespace adit::autonomy
