#include "autonomy/people_tracker.hpp"
#include "autonomy/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace adit::autonomy {

Eigen::Vector3d detectionPoint(const Detection& d, const Eigen::Isometry3d& T_WC, double body_depth_m) {
  return T_WC * (direction_C(d) * (d.range_m + body_depth_m));
}

namespace {
// The least-squares velocity (horizontal) of timed points, zero until they span min_span_us.
// Seen at 10 Hz over 2 s, with 0.4 m of range noise (5 % at 8 m), its noise is ~0.15 m/s.
Eigen::Vector3d slope(const std::vector<std::pair<std::uint64_t, Eigen::Vector3d>>& seen, double min_span_us) {
  if (seen.size() < 3) return Eigen::Vector3d::Zero();
  auto since_s = [&](std::uint64_t t_us) {  // signed: a late sample must not wrap around
    return (static_cast<double>(t_us) - static_cast<double>(seen.front().first)) * 1e-6;
  };
  if (since_s(seen.back().first) * 1e6 < min_span_us) return Eigen::Vector3d::Zero();
  const double n = static_cast<double>(seen.size());
  double t_mean = 0.0;
  Eigen::Vector2d p_mean = Eigen::Vector2d::Zero();
  for (const auto& [t_us, p] : seen) t_mean += since_s(t_us) / n, p_mean += p.head<2>() / n;
  double stt = 0.0;
  Eigen::Vector2d stp = Eigen::Vector2d::Zero();
  for (const auto& [t_us, p] : seen) {
    const double dt = since_s(t_us) - t_mean;
    stt += dt * dt;
    stp += dt * (p.head<2>() - p_mean);
  }
  if (!(stt > 0.0)) return Eigen::Vector3d::Zero();
  return Eigen::Vector3d(stp.x() / stt, stp.y() / stt, 0.0);
}
}  // namespace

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
      const PersonTrack& t = tracks_[i].p;
      const double dt = (static_cast<double>(s.t_us) - static_cast<double>(t.t_us)) * 1e-6;
      const Eigen::Vector3d pred = t.p_W + t.v_W * dt;
      const double dist = (pred - p).head<2>().norm();
      if (dist < best_d) best_d = dist, best = static_cast<int>(i);
    }
    if (best < 0) {
      Track t;
      t.p.id = next_id_++;
      t.p.p_W = p;
      t.p.t_us = s.t_us;
      t.p.hits = 1;
      t.seen.emplace_back(s.t_us, p);
      tracks_.push_back(std::move(t));
      used.push_back(true);
      continue;
    }
    Track& tr = tracks_[static_cast<std::size_t>(best)];
    PersonTrack& t = tr.p;
    used[static_cast<std::size_t>(best)] = true;
    const double dt = std::max(0.0, (static_cast<double>(s.t_us) - static_cast<double>(t.t_us)) * 1e-6);
    const Eigen::Vector3d pred = t.p_W + t.v_W * dt;
    t.p_W = pred + def_.alpha * (p - pred);
    t.t_us = s.t_us;
    ++t.hits;
    tr.seen.emplace_back(s.t_us, p);
    const auto window = static_cast<std::uint64_t>(std::max(0.0, def_.velocity_window_s) * 1e6);
    tr.seen.erase(tr.seen.begin(), std::find_if(tr.seen.begin(), tr.seen.end(), [&](const auto& e) {
                    return e.first + window >= s.t_us;
                  }));
    t.v_W = slope(tr.seen, 0.75 * window);
  }
  const auto forget = static_cast<std::uint64_t>(def_.forget_s * 1e6);
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) { return s.t_us > t.p.t_us + forget; }),
                tracks_.end());
}

std::vector<PersonTrack> PeopleTracker::people(std::uint64_t t_us) const {
  std::vector<PersonTrack> out;
  const auto forget = static_cast<std::uint64_t>(def_.forget_s * 1e6);
  for (const Track& tr : tracks_) {
    const PersonTrack& t = tr.p;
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
