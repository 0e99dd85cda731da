#include "autonomy/map_checker.hpp"

#include <octomap/OcTree.h>

#include <cmath>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

namespace adit::autonomy {

struct MapChecker::Fcl {
  std::shared_ptr<fcl::OcTree<double>> octree;
  std::unique_ptr<fcl::CollisionObject<double>> map;
};

MapChecker::MapChecker(const PlannerDef& def, std::shared_ptr<const octomap::OcTree> tree)
    : def_(def), tree_(std::move(tree)), fcl_(std::make_unique<Fcl>()) {
  fcl_->octree = std::make_shared<fcl::OcTree<double>>(tree_);
  fcl_->map = std::make_unique<fcl::CollisionObject<double>>(fcl_->octree);
  // Unknown space is judged on coarser cells: a cell is unknown only if no ray touched any
  // of its voxels, so the gaps between sparse rays do not wall the vehicle in.
  const double res = tree_->getResolution();
  const int levels = std::max(0, static_cast<int>(std::lround(std::log2(std::max(1.0, def_.unknown_cell_m / res)))));
  unknown_depth_ = static_cast<int>(tree_->getTreeDepth()) - levels;
  unknown_cell_m_ = res * (1 << levels);
}

MapChecker::~MapChecker() = default;

void MapChecker::setStartBox(const Eigen::Vector3d& c_W) {
  start_W_ = c_W;
  have_start_ = true;
}

bool MapChecker::inStartBox(const Eigen::Vector3d& p) const {
  return have_start_ && ((p - start_W_).cwiseAbs().array() <= 0.5 * def_.start_box_m).all();
}

bool MapChecker::cellUnknown(const Eigen::Vector3d& p) const {
  octomap::OcTreeKey key;
  if (!tree_->coordToKeyChecked(p.x(), p.y(), p.z(), key)) return true;
  return tree_->search(key, static_cast<unsigned>(unknown_depth_)) == nullptr;
}

bool MapChecker::unknownInside(const Eigen::Vector3d& c, const Eigen::Matrix3d& R, const Eigen::Vector3d& half) const {
  // Cells whose centre lies inside the box, on the grid of unknown cells.
  const Eigen::Vector3d ext = R.cwiseAbs() * half;
  const double s = unknown_cell_m_;
  const Eigen::Vector3d lo = c - ext, hi = c + ext;
  const auto first = [s](double v) { return (std::floor(v / s) + 0.5) * s; };
  for (double x = first(lo.x()); x <= hi.x(); x += s)
    for (double y = first(lo.y()); y <= hi.y(); y += s)
      for (double z = first(lo.z()); z <= hi.z(); z += s) {
        const Eigen::Vector3d p(x, y, z);
        const Eigen::Vector3d q = R.transpose() * (p - c);
        if ((q.cwiseAbs().array() > half.array()).any()) continue;
        if (!inStartBox(p) && cellUnknown(p)) return true;
      }
  return false;
}

bool MapChecker::boxFree(const Eigen::Vector3d& c, const Eigen::Matrix3d& R, const Eigen::Vector3d& half) const {
  ++checks_;
  if (unknownInside(c, R, half)) return false;
  auto box = std::make_shared<fcl::Box<double>>(2 * half.x(), 2 * half.y(), 2 * half.z());
  fcl::Transform3<double> T = fcl::Transform3<double>::Identity();
  T.linear() = R;
  T.translation() = c;
  fcl::CollisionObject<double> obj(box, T);
  fcl::CollisionRequest<double> req;  // one contact is enough
  fcl::CollisionResult<double> res;
  fcl::collide(fcl_->map.get(), &obj, req, res);
  return !res.isCollision();
}

bool MapChecker::poseFree(const Eigen::Vector3d& p, double yaw) const {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return boxFree(p, R, 0.5 * def_.collision_box_m);
}

bool MapChecker::segmentFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  if (len < 1e-6) return poseFree(a);
  // Box axes: x along the segment, y horizontal and across it, z completing the frame.
  const Eigen::Vector3d x = d / len;
  Eigen::Vector3d y = Eigen::Vector3d::UnitZ().cross(x);
  if (y.norm() < 1e-6) y = Eigen::Vector3d::UnitY();  // vertical segment
  y.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = x.cross(y);
  const Eigen::Vector3d& box = def_.collision_box_m;
  return boxFree(0.5 * (a + b), R, Eigen::Vector3d(0.5 * (len + box.x()), 0.5 * box.y(), 0.5 * box.z()));
}

double MapChecker::freeDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& dir, double max_m,
                                double step_m) const {
  double free = 0.0;
  for (double s = step_m; s <= max_m + 1e-9; s += step_m) {
    if (!segmentFree(p, p + dir * s)) break;
    free = s;
  }
  return free;
}

double MapChecker::rayClearance(const Eigen::Vector3d& p, const Eigen::Vector3d& dir, double max_m) const {
  const double step = 0.5 * tree_->getResolution();
  for (double s = 0.0; s <= max_m; s += step) {
    const Eigen::Vector3d q = p + dir * s;
    if (inStartBox(q)) continue;
    if (cellUnknown(q)) return s;
    const octomap::OcTreeNode* n = tree_->search(q.x(), q.y(), q.z());
    if (n != nullptr && tree_->isNodeOccupied(n)) return s;
  }
  return max_m;
}

}  // namespace adit::autonomy
