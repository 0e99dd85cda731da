#include "sim/mapped_fraction.hpp"

#include "autonomy/geometry.hpp"

namespace adit {

double mappedFraction(const PropDef& p, const autonomy::Mapper& map) {
  int thin = 0;
  p.size_m.minCoeff(&thin);
  const int a = (thin + 1) % 3, b = (thin + 2) % 3;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(radians(p.yaw_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d centre = p.p_W + Eigen::Vector3d(0, 0, 0.5 * p.size_m.z());
  const double res = map.resolution();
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
            found = map.occupancy(centre + R * (q + Eigen::Vector3d(i, j, k) * res)) == 1;
      hit += found;
    }
  return total > 0 ? static_cast<double>(hit) / total : 0.0;
}

}  // namespace adit
