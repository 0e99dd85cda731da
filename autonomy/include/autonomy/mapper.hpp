#pragma once
// The onboard 3D map: an OctoMap occupancy tree built from depth frames at the estimated
// sensor pose. Pixels with no return carve free space up to a range, so people who walked
// through leave no ghosts behind. Inner nodes are kept current for collision queries.
#include <memory>
#include <string>

#include "autonomy/mapper_def.hpp"
#include "autonomy/sensor_frame.hpp"
#include "autonomy/state_estimate.hpp"

namespace octomap {
class OcTree;
}

namespace adit::autonomy {


class Mapper {
 public:
  explicit Mapper(const MapperDef& def = {});
  ~Mapper();
  // Inserts the frame if it is one of every_nth_frame; returns true if it did.
  bool insert(const DepthImage& depth, const StateEstimate& x);
  const octomap::OcTree& tree() const;
  int framesInserted() const { return inserted_; }
  // Occupancy at a world point: 1 occupied, 0 free, -1 unknown.
  int occupancy(const Eigen::Vector3d& p_W) const;
  void write(const std::string& path) const;  // binary .bt, readable by OctoMap's tools

 private:
  MapperDef def_;
  std::unique_ptr<octomap::OcTree> tree_;
  int seen_ = 0, inserted_ = 0;
};

}  // namespace adit::autonomy
