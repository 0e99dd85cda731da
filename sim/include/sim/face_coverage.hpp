#pragma once
// Ground truth for the inspection: how much of the tunnel's dead-end face the depth camera
// has seen from within 3 m (its accurate range). The face is sampled on a grid inside the
// tunnel's profile; a sample counts once a depth frame returned it, unoccluded, from within
// range. The autonomy never sees this.
#include <Eigen/Geometry>
#include <vector>

#include "autonomy/sensor_frame.hpp"
#include "engine/world_def.hpp"

namespace adit {

class FaceCoverage {
 public:
  // No samples unless the world has a tunnel with a dead end.
  explicit FaceCoverage(const WorldDef& w, double spacing_m = 0.2, double max_range_m = 3.0);
  bool active() const { return !samples_.empty(); }
  // T_WC: the true pose of the depth camera that took the frame.
  void observe(const Eigen::Isometry3d& T_WC, const autonomy::DepthImage& depth);
  // Whether a frame of this camera (its intrinsics, as in any of its images) at T_WC would
  // show a sample not yet seen: only then does observe() need the frame.
  bool wouldSee(const Eigen::Isometry3d& T_WC, const autonomy::DepthImage& camera) const;
  double fraction() const;
  std::size_t sampleCount() const { return samples_.size(); }

 private:
  std::vector<Eigen::Vector3d> samples_;
  std::vector<char> seen_;
  std::size_t seen_count_ = 0;
  double max_range_m_;
};

}  // namespace adit
