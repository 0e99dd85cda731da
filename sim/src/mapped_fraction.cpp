#include "sim/mapped_fraction.hpp"

#include "autonomy/geometry.hpp"
#include "sim/depth_return.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

namespace adit {

PropWitness::PropWitness(const PropDef& p, double resolution_m, double max_range_m)
    : name_(p.name),
      R_WP_(Eigen::AngleAxisd(radians(p.yaw_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix()),
      res_(resolution_m),
      max_range_(max_range_m) {
  int thin = 0;
  p.size_m.minCoeff(&thin);
  const int a = (thin + 1) % 3, b = (thin + 2) % 3;
  const Eigen::Vector3d centre = p.p_W + Eigen::Vector3d(0, 0, 0.5 * p.size_m.z());
  for (double u = -0.5 * p.size_m[a] + 0.1; u <= 0.5 * p.size_m[a] - 0.1 + 1e-9; u += 0.1)
    for (double v = -0.5 * p.size_m[b] + 0.1; v <= 0.5 * p.size_m[b] - 0.1 + 1e-9; v += 0.1) {
      Eigen::Vector3d q = Eigen::Vector3d::Zero();
      q[a] = u, q[b] = v;
      samples_W_.push_back(centre + R_WP_ * q);
    }
  placed_W_.resize(samples_W_.size());
}

void PropWitness::observe(const Eigen::Isometry3d& T_WC, const Eigen::Isometry3d& T_WC_est,
                          const autonomy::DepthImage& d) {
  if (d.width <= 0 || d.height <= 0 || d.depth_m.size() != static_cast<std::size_t>(d.width) * d.height) return;
  const Eigen::Isometry3d T_CW = T_WC.inverse();
  for (std::size_t i = 0; i < samples_W_.size(); ++i) {
    const Eigen::Vector3d p_C = T_CW * samples_W_[i];
    if (!returnedOn(d, p_C, max_range_)) continue;
    const Eigen::Vector3d p_est = T_WC_est * p_C;
    if (!p_est.allFinite()) continue;  // a diverged estimate places nothing (octomap takes no NaN)
    std::vector<Eigen::Vector3d>& places = placed_W_[i];
    const auto near = [&](const Eigen::Vector3d& q) { return ((q - p_est) / res_).cwiseAbs().maxCoeff() < 0.5; };
    if (places.size() < kMaxPlaces && std::none_of(places.begin(), places.end(), near)) places.push_back(p_est);
  }
}

double PropWitness::fraction(const std::function<int(const Eigen::Vector3d&)>& occupancy) const {
  return fraction(occupancy, res_);
}

double PropWitness::fraction(const std::function<int(const Eigen::Vector3d&)>& occupancy, double voxel_m) const {
  if (samples_W_.empty()) return 0.0;
  const auto occupiedNear = [&](const Eigen::Vector3d& c) {
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k)
          if (occupancy(c + R_WP_ * (Eigen::Vector3d(i, j, k) * voxel_m)) == 1) return true;
    return false;
  };
  int hit = 0;
  for (std::size_t s = 0; s < samples_W_.size(); ++s)
    hit += occupiedNear(samples_W_[s]) || std::any_of(placed_W_[s].begin(), placed_W_[s].end(), occupiedNear);
  return static_cast<double>(hit) / static_cast<double>(samples_W_.size());
}

double PropWitness::fraction(const autonomy::Mapper& map) const {
  return fraction([&](const Eigen::Vector3d& q) { return map.occupancy(q); });
}

double PropWitness::fraction(const std::string& bt_path) const {
  std::ifstream f(bt_path, std::ios::binary);
  if (!f) return std::numeric_limits<double>::quiet_NaN();
  octomap::OcTree tree(0.1);
  if (!tree.readBinary(f)) return std::numeric_limits<double>::quiet_NaN();
  return fraction([&](const Eigen::Vector3d& q) {
    const octomap::OcTreeNode* n = tree.search(q.x(), q.y(), q.z());
    return n == nullptr ? -1 : tree.isNodeOccupied(n) ? 1 : 0;
  }, tree.getResolution());
}

}  // namespace adit
