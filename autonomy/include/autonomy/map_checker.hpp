#pragma once
// Collision checks of the vehicle's box against the onboard OctoMap, as the planner needs
// them: occupied space through FCL's octree traversal, and unknown space counted as occupied
// (FCL treats it as free) except inside the start box. The map must keep its inner nodes
// current (the Mapper inserts with lazy_eval off).
#include <Eigen/Core>
#include <memory>

#include "autonomy/planner_def.hpp"

namespace octomap {
class OcTree;
}

namespace adit::autonomy {

class MapChecker {
 public:
  MapChecker(const PlannerDef& def, std::shared_ptr<const octomap::OcTree> tree);
  ~MapChecker();
  MapChecker(const MapChecker&) = delete;
  MapChecker& operator=(const MapChecker&) = delete;

  // Centre of the cube of side start_box_m that counts as free although unseen.
  void setStartBox(const Eigen::Vector3d& c_W);
  // The collision box, yawed by yaw_rad, centred at p_W, touches nothing occupied or unknown.
  bool poseFree(const Eigen::Vector3d& p_W, double yaw_rad = 0.0) const;
  // The box swept from a to b, facing along the segment (the vehicle yaws along its path).
  bool segmentFree(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const;
  // How far the box can travel from p_W along dir_W (unit) before the sweep is blocked,
  // in steps of step_m up to max_m.
  double freeDistance(const Eigen::Vector3d& p_W, const Eigen::Vector3d& dir_W, double max_m, double step_m) const;
  // Distance along a horizontal ray from p_W to the first occupied or unknown cell, up to max_m.
  double rayClearance(const Eigen::Vector3d& p_W, const Eigen::Vector3d& dir_W, double max_m) const;
  long checks() const { return checks_; }

 private:
  // Oriented box: centre, rotation (columns are the box axes), half extents.
  bool boxFree(const Eigen::Vector3d& c_W, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& half) const;
  bool unknownInside(const Eigen::Vector3d& c_W, const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& half) const;
  bool inStartBox(const Eigen::Vector3d& p_W) const;
  bool cellUnknown(const Eigen::Vector3d& p_W) const;

  PlannerDef def_;
  std::shared_ptr<const octomap::OcTree> tree_;
  struct Fcl;
  std::unique_ptr<Fcl> fcl_;
  int unknown_depth_ = 16;
  double unknown_cell_m_ = 0.1;
  bool have_start_ = false;
  Eigen::Vector3d start_W_ = Eigen::Vector3d::Zero();
  mutable long checks_ = 0;
};

}  // namespace adit::autonomy
