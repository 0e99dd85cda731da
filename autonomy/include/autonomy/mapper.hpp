#pragma once
// The onboard 3D map: an OctoMap occupancy tree built from depth frames at the estimated
// sensor pose. Pixels with no return carve free space up to a range, so people who walked
// through leave no ghosts behind. Inner nodes are kept current for collision queries.
#include <algorithm>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "autonomy/mapper_def.hpp"
#include "autonomy/sensor_frame.hpp"
#include "autonomy/state_estimate.hpp"

namespace octomap {
class OcTree;
}  // namespace octomap

namespace adit::autonomy {

class MapTree;

class Mapper {
 public:
  explicit Mapper(const MapperDef& def = {});
  ~Mapper();
  // Inserts the frame if its number is a multiple of every_nth_frame (takesFrame); returns
  // true if it did. Returns
  // within person_radius_m (horizontally) of a point in `people` are the person's, not the
  // tunnel's: their rays carve free space up to the person and mark nothing occupied.
  bool insert(const DepthImage& depth, const StateEstimate& x, const std::vector<Eigen::Vector3d>& people = {},
              double person_radius_m = 0.45);
  // Whether insert() takes the depth frame numbered seq (DepthImage::seq). The camera's
  // frames it does not take need not be made at all.
  bool takesFrame(std::uint64_t seq) const {
    return seq % static_cast<std::uint64_t>(std::max(1, def_.every_nth_frame)) == 0;
  }
  // Space the vehicle itself occupies is free: marks the box around c_W.
  void markFree(const Eigen::Vector3d& c_W, const Eigen::Vector3d& half_extent_m);
  const octomap::OcTree& tree() const;
  std::shared_ptr<const octomap::OcTree> sharedTree() const { return tree_; }
  int personPointsMasked() const { return masked_; }
  int framesInserted() const { return inserted_; }
  double resolution() const { return def_.resolution_m; }
  // Occupancy at a world point: 1 occupied, 0 free, -1 unknown.
  int occupancy(const Eigen::Vector3d& p_W) const;
  // Binary .bt, readable by OctoMap's tools, written as PATH.part and renamed (std::runtime_error
  // naming the path when it cannot be).
  void write(const std::string& path) const;
  void write(std::ostream& out) const;  // the same bytes, to a stream

 private:
  MapperDef def_;
  class CellTable;
  class FrameMarks;
  void updateTree(std::size_t n_passed);  // the frame's first n_passed passed_ cells and its hit_ ones
  std::shared_ptr<MapTree> map_;
  std::shared_ptr<octomap::OcTree> tree_;  // map_, as what the planner and FCL read
  std::unique_ptr<CellTable> cells_;
  std::unique_ptr<FrameMarks> marks_;
  std::vector<std::uint64_t> passed_, hit_;  // this frame's cells (packed keys), in the order first reached
  // (passed_ is a buffer that only grows: insert counts the cells it holds this frame)
  std::vector<std::uint64_t> ray_;           // one ray's cells, as the walk gives them
  int inserted_ = 0, masked_ = 0;
};

}  // namespace adit::autonomy
