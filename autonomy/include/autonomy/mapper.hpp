#pragma once
// The onboard 3D map: an OctoMap occupancy tree built from depth frames at the estimated
// sensor pose. Pixels with no return carve free space up to a range, so people who walked
// through leave no ghosts behind. Inner nodes are kept current for collision queries.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "autonomy/mapper_def.hpp"
#include "autonomy/sensor_frame.hpp"
#include "autonomy/state_estimate.hpp"

namespace octomap {
class OcTree;
class KeyRay;
}

namespace adit::autonomy {


class Mapper {
 public:
  explicit Mapper(const MapperDef& def = {});
  ~Mapper();
  // Inserts the frame if it is one of every_nth_frame; returns true if it did. Returns
  // within person_radius_m (horizontally) of a point in `people` are the person's, not the
  // tunnel's: their rays carve free space up to the person and mark nothing occupied.
  bool insert(const DepthImage& depth, const StateEstimate& x, const std::vector<Eigen::Vector3d>& people = {},
              double person_radius_m = 0.45);
  // Whether the next frame offered to insert() will be inserted.
  bool takesNextFrame() const { return seen_ % std::max(1, def_.every_nth_frame) == 0; }
  // Space the vehicle itself occupies is free: marks the box around c_W.
  void markFree(const Eigen::Vector3d& c_W, const Eigen::Vector3d& half_extent_m);
  const octomap::OcTree& tree() const;
  std::shared_ptr<const octomap::OcTree> sharedTree() const { return tree_; }
  int personPointsMasked() const { return masked_; }
  int framesInserted() const { return inserted_; }
  double resolution() const { return def_.resolution_m; }
  // Occupancy at a world point: 1 occupied, 0 free, -1 unknown.
  int occupancy(const Eigen::Vector3d& p_W) const;
  void write(const std::string& path) const;  // binary .bt, readable by OctoMap's tools

 private:
  MapperDef def_;
  class KeyTable;
  std::shared_ptr<octomap::OcTree> tree_;
  std::unique_ptr<KeyTable> free_, occupied_;
  std::unique_ptr<octomap::KeyRay> ray_;
  int seen_ = 0, inserted_ = 0, masked_ = 0;
};

}  // namespace adit::autonomy
