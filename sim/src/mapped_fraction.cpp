#include "sim/mapped_fraction.hpp"

#include "autonomy/geometry.hpp"

#include <octomap/OcTree.h>

#include <fstream>
#include <limits>

namespace adit {

namespace {

// occupancy(p): 1 occupied, 0 free, -1 unknown.
template <class Occupancy>
double fractionOf(const PropDef& p, double res, Occupancy occupancy) {
  int thin = 0;
  p.size_m.minCoeff(&thin);
  const int a = (thin + 1) % 3, b = (thin + 2) % 3;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(radians(p.yaw_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d centre = p.p_W + Eigen::Vector3d(0, 0, 0.5 * p.size_m.z());
  int total = 0, hit = 0;
  for (double u = -0.5 * p.size_m[a] + 0.1; u <= 0.5 * p.size_m[a] - 0.1 + 1e-9; u += 0.1)
    for (double v = -0.5 * p.size_m[b] + 0.1; v <= 0.5 * p.size_m[b] - 0.1 + 1e-9; v += 0.1) {
      Eigen::Vector3d q = Eigen::Vector3d::Zero();
      q[a] = u, q[b] = v;
      ++total;
      bool found = false;
      for (int i = -1; i <= 1 && !found; ++i)
        for (int j = -1; j <= 1 && !found; ++j)
          for (int k = -1; k <= 1 && !found; ++k)
            found = occupancy(centre + R * (q + Eigen::Vector3d(i, j, k) * res)) == 1;
      hit += found;
    }
  return total > 0 ? static_cast<double>(hit) / total : 0.0;
}

}  // namespace

double mappedFraction(const PropDef& p, const autonomy::Mapper& map) {
  return fractionOf(p, map.resolution(), [&](const Eigen::Vector3d& q) { return map.occupancy(q); });
}

double mappedFraction(const PropDef& p, const std::string& bt_path) {
  std::ifstream f(bt_path, std::ios::binary);
  if (!f) return std::numeric_limits<double>::quiet_NaN();
  octomap::OcTree tree(0.1);
  if (!tree.readBinary(f)) return std::numeric_limits<double>::quiet_NaN();
  return fractionOf(p, tree.getResolution(), [&](const Eigen::Vector3d& q) {
    const octomap::OcTreeNode* n = tree.search(q.x(), q.y(), q.z());
    return n == nullptr ? -1 : tree.isNodeOccupied(n) ? 1 : 0;
  });
}

}  // namespace adit
