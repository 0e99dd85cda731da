#pragma once
// Tracks the people the onboard detector reports: each detection becomes a world point (from
// its bearing, range and the estimated camera pose), is associated with the nearest
// predicted track within a gate, and updates it: the position by an alpha filter, the
// velocity (on the floor plane) by the least-squares slope of its recent detections.
// Tracks that are not seen again are forgotten.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "autonomy/planner_def.hpp"
#include "autonomy/sensor_frame.hpp"
#include "autonomy/state_estimate.hpp"

namespace adit::autonomy {

struct PersonTrack {
  int id = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // centre of the body at t_us
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // horizontal
  std::uint64_t t_us = 0;                         // last update
  int hits = 0;
  // Velocity is trusted after this many detections; before, the person counts as standing.
  static constexpr int kVelocityHits = 5;
};

class PeopleTracker {
 public:
  explicit PeopleTracker(const TrackerDef& def = {});
  // The estimates of the last second: detections arrive late (the detector's latency) and
  // are placed with the pose the camera had when it took the image.
  void recordPose(const StateEstimate& x);
  void update(const DetectionSample& s, const StateEstimate& x);
  // Confirmed tracks, predicted to t_us.
  std::vector<PersonTrack> people(std::uint64_t t_us) const;
  int tracksStarted() const { return next_id_ - 1; }

 private:
  TrackerDef def_;
  struct Track {
    PersonTrack p;
    std::vector<std::pair<std::uint64_t, Eigen::Vector3d>> seen;  // detections in the velocity window
  };
  std::vector<Track> tracks_;
  int next_id_ = 1;
  std::array<StateEstimate, 64> poses_{};  // ring buffer, one every 20 ms
  std::size_t pose_count_ = 0;
};

// The world point a detection stands for, seen from camera pose T_WC.
Eigen::Vector3d detectionPoint(const Detection& d, const Eigen::Isometry3d& T_WC, double body_depth_m);

}  // namespace adit::autonomy
