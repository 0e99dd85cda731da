#pragma once
// Ground truth for the mapping warm-up: how much of a box prop the final onboard map holds
// as occupied (`mapped_fraction("prop")`). The autonomy never sees this.
//
// The onboard map is built on the onboard estimate, which wanders from the truth by about
// a tenth of a metre (the T265's wander the vehicle files fit to the hover test, plus its
// drift with distance). A surface mapped as it was seen therefore sits where the estimate
// put it, not where it is; judged in the world frame with a voxel of slack, the share would
// measure the estimate's error, not the mapping. So each sample is looked for where every
// depth frame that saw it (a return on the sample itself) placed it, with the pose the frame
// arrived with, as well as at its true place. A sample no frame saw (the steel sheet that
// returns nothing) is only looked for at its true place.
#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "autonomy/mapper.hpp"
#include "autonomy/sensor_frame.hpp"
#include "engine/world_def.hpp"

namespace adit {

class PropWitness {
 public:
  // The prop's mid-plane across its thinnest extent, sampled every 0.1 m (0.1 m in from the
  // edges); frames see a sample up to max_range_m (the mapper's); places closer than half a
  // cell of resolution_m (the mapper's) to one kept already are not kept again.
  PropWitness(const PropDef& p, double resolution_m, double max_range_m);

  const std::string& name() const { return name_; }
  std::size_t samples() const { return samples_W_.size(); }
  // The places frames made for sample i so far (at least half a map cell apart on some axis),
  // besides its true place.
  const std::vector<Eigen::Vector3d>& placed(std::size_t i) const { return placed_W_[i]; }

  // One depth frame the mapper was given: T_WC the camera's true pose, T_WC_est the pose it
  // arrived with. A sample is seen when its pixel (the nearest of the frame's grid) returned
  // within 0.15 m of the sample's depth.
  void observe(const Eigen::Isometry3d& T_WC, const Eigen::Isometry3d& T_WC_est, const autonomy::DepthImage& d);

  // Share of the samples with an occupied voxel in the 3 x 3 x 3 neighbourhood (along the
  // prop's axes; rays at grazing angles nick single voxels) of their true place or of a place
  // a frame put them. occupancy(p_W): 1 occupied, 0 free, -1 unknown.
  double fraction(const std::function<int(const Eigen::Vector3d&)>& occupancy) const;
  double fraction(const autonomy::Mapper& map) const;
  // Over a map a companion process wrote (OctoMap's .bt): NaN when there is none, so an
  // expectation on it fails rather than reads an empty map.
  double fraction(const std::string& bt_path) const;

 private:
  // The neighbourhood's step is the map's voxel.
  double fraction(const std::function<int(const Eigen::Vector3d&)>& occupancy, double voxel_m) const;

  static constexpr std::size_t kMaxPlaces = 256;  // a sample's places, half a cell apart at least
  std::string name_;
  Eigen::Matrix3d R_WP_;  // the prop's axes
  double res_, max_range_;
  std::vector<Eigen::Vector3d> samples_W_;
  std::vector<std::vector<Eigen::Vector3d>> placed_W_;
};

}  // namespace adit
