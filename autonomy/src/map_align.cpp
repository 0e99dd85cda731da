#include "autonomy/map_align.hpp"

#include <octomap/OcTree.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace adit::autonomy {
namespace {

constexpr double kFar = 1e12;  // "no surface" in squared cells: finite, so no inf - inf

// The squared distance transform of one line, in place (Felzenszwalb and Huttenlocher 2012):
// f[q] becomes min over p of (q - p)^2 + f[p].
void distanceLine(std::vector<double>& f, std::vector<int>& v, std::vector<double>& z, std::vector<double>& out) {
  const int n = static_cast<int>(f.size());
  int k = 0;
  v[0] = 0;
  z[0] = -1e300;
  z[1] = 1e300;
  auto cross = [&](int q, int p) { return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * q - 2.0 * p); };
  for (int q = 1; q < n; ++q) {
    double s = cross(q, v[k]);
    while (s <= z[k]) s = cross(q, v[--k]);
    v[++k] = q;
    z[k] = s;
    z[k + 1] = 1e300;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    out[q] = double(q - v[k]) * (q - v[k]) + f[v[k]];
  }
  f.swap(out);
}

// The truncated distance to the nearest surface voxel, at the centres of the map's own
// voxels in a box (the grid is the map's key grid, so a whole-voxel shift is exact).
class DistanceField {
 public:
  DistanceField(const octomap::OcTree& map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double trunc_m)
      : res_(map.getResolution()), trunc_(trunc_m) {
    const octomap::OcTreeKey k0 = map.coordToKey(lo.x(), lo.y(), lo.z());
    const octomap::OcTreeKey k1 = map.coordToKey(hi.x(), hi.y(), hi.z());
    for (int a = 0; a < 3; ++a) {
      key0_[a] = k0[a];
      n_[a] = int(k1[a]) - int(k0[a]) + 1;
      origin_[a] = map.keyToCoord(k0[a]);  // the first cell's centre, in double
    }
    d_.assign(std::size_t(n_[0]) * n_[1] * n_[2], kFar);
    markOccupied(map, lo, hi);
    transform();
  }
  // Trilinear between voxel centres; outside the box, or with no surface near, trunc.
  double at(const Eigen::Vector3d& p, Eigen::Vector3d* grad = nullptr) const;
  double nearest(const Eigen::Vector3d& p) const {
    int i[3];
    for (int a = 0; a < 3; ++a) {
      i[a] = int(std::floor((p[a] - origin_[a]) / res_ + 0.5));
      if (i[a] < 0 || i[a] >= n_[a]) return trunc_;
    }
    return d_[index(i[0], i[1], i[2])];
  }

 private:
  std::size_t index(int x, int y, int z) const { return (std::size_t(z) * n_[1] + y) * n_[0] + x; }
  void markOccupied(const octomap::OcTree& map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
  void transform();

  double res_, trunc_;
  int key0_[3] = {0, 0, 0}, n_[3] = {0, 0, 0};
  double origin_[3] = {0, 0, 0};
  std::vector<double> d_;
};

// The surfaces: occupied voxels with a free face neighbour, the layer a ray from free space
// hits first (inside a wall two voxels thick, a point would otherwise be "on" it anywhere).
void DistanceField::markOccupied(const octomap::OcTree& map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const unsigned depth = map.getTreeDepth();
  auto freeAt = [&](octomap::OcTreeKey k, int axis, int step) {
    k[axis] = static_cast<octomap::key_type>(k[axis] + step);
    const octomap::OcTreeNode* n = map.search(k);
    return n != nullptr && !map.isNodeOccupied(n);
  };
  for (auto it =
           map.begin_leafs_bbx(octomap::point3d(lo.x(), lo.y(), lo.z()), octomap::point3d(hi.x(), hi.y(), hi.z()));
       it != map.end_leafs_bbx(); ++it) {
    if (!map.isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey k0 = it.getIndexKey();  // the lowest corner's key at full depth
    const int side = 1 << (depth - it.getDepth());
    for (int z = 0; z < side; ++z)
      for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
          octomap::OcTreeKey k = k0;
          k[0] = static_cast<octomap::key_type>(k[0] + x);
          k[1] = static_cast<octomap::key_type>(k[1] + y);
          k[2] = static_cast<octomap::key_type>(k[2] + z);
          const int i = int(k[0]) - key0_[0], j = int(k[1]) - key0_[1], l = int(k[2]) - key0_[2];
          if (i < 0 || j < 0 || l < 0 || i >= n_[0] || j >= n_[1] || l >= n_[2]) continue;
          bool surface = false;
          for (int a = 0; a < 3 && !surface; ++a) surface = freeAt(k, a, 1) || freeAt(k, a, -1);
          if (surface) d_[index(i, j, l)] = 0.0;
        }
  }
}

void DistanceField::transform() {
  std::vector<double> f, out;
  std::vector<int> v;
  std::vector<double> z;
  for (int axis = 0; axis < 3; ++axis) {
    const int n = n_[axis];
    f.resize(n);
    out.resize(n);
    v.resize(n);
    z.resize(n + 1);
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
    for (int jb = 0; jb < n_[b]; ++jb)
      for (int jc = 0; jc < n_[c]; ++jc) {
        int i[3];
        i[b] = jb;
        i[c] = jc;
        for (i[axis] = 0; i[axis] < n; ++i[axis]) f[i[axis]] = d_[index(i[0], i[1], i[2])];
        distanceLine(f, v, z, out);
        for (i[axis] = 0; i[axis] < n; ++i[axis]) d_[index(i[0], i[1], i[2])] = f[i[axis]];
      }
  }
  for (double& d : d_) d = std::min(std::sqrt(d) * res_, trunc_);
}

double DistanceField::at(const Eigen::Vector3d& p, Eigen::Vector3d* grad) const {
  int i[3];
  double w[3];
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - origin_[a]) / res_;
    i[a] = int(std::floor(u));
    w[a] = u - i[a];
    if (i[a] < 0 || i[a] + 1 >= n_[a]) {
      if (grad) grad->setZero();
      return trunc_;
    }
  }
  double c[2][2][2];
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) c[z][y][x] = d_[index(i[0] + x, i[1] + y, i[2] + z)];
  auto lerp = [](double a, double b, double t) { return a + (b - a) * t; };
  double cy[2][2], cz[2];
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y) cy[z][y] = lerp(c[z][y][0], c[z][y][1], w[0]);
  for (int z = 0; z < 2; ++z) cz[z] = lerp(cy[z][0], cy[z][1], w[1]);
  if (grad) {
    double gx[2], gy[2];
    for (int z = 0; z < 2; ++z) {
      gx[z] = lerp(c[z][0][1] - c[z][0][0], c[z][1][1] - c[z][1][0], w[1]);
      gy[z] = cy[z][1] - cy[z][0];
    }
    *grad = Eigen::Vector3d(lerp(gx[0], gx[1], w[2]), lerp(gy[0], gy[1], w[2]), cz[1] - cz[0]) / res_;
  }
  return lerp(cz[0], cz[1], w[2]);
}

// Fits a translation in the directions B's first `dims` columns span.
class Fit {
 public:
  Fit(const DistanceField& field, const std::vector<Eigen::Vector3d>& pts_W, const MapAlignDef& def)
      : field_(field), pts_(pts_W), def_(def) {
    wd_ = 1.0 / (def.point_sd_m * def.point_sd_m);
    wp_ = 1.0 / (def.prior_sd_m * def.prior_sd_m);
    if (def.hold_W.norm() > 0.0) {  // the two directions square to hold_W
      const Eigen::Vector3d h = def.hold_W.normalized();
      const Eigen::Vector3d u =
          (std::abs(h.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX()).cross(h).normalized();
      B_.col(0) = u;
      B_.col(1) = h.cross(u);
      dims_ = 2;
    }
  }
  double cost(const Eigen::Vector3d& t, bool smooth) const {
    double sum = 0.0;
    for (const Eigen::Vector3d& p : pts_) {
      const double d = smooth ? field_.at(p + t) : field_.nearest(p + t);
      sum += d * d;
    }
    return wd_ * sum + wp_ * t.squaredNorm();
  }
  // Whole steps over the box of corrections; the lowest cost, the prior breaking ties.
  Eigen::Vector3d coarse() const {
    Eigen::Vector3d best = Eigen::Vector3d::Zero();
    double best_cost = cost(best, false);
    const int n = static_cast<int>(std::floor(def_.max_shift_m / def_.coarse_step_m + 1e-9));
    const int n3 = dims_ == 3 ? n : 0;
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int k = -n3; k <= n3; ++k) {
          const Eigen::Vector3d t = (B_.col(0) * i + B_.col(1) * j + B_.col(2) * k) * def_.coarse_step_m;
          const double c = cost(t, false);
          if (c < best_cost) {
            best_cost = c;
            best = t;
          }
        }
    return best;
  }
  // Gauss-Newton on the smooth field, a step kept only when it lowers the cost.
  Eigen::Vector3d refine(Eigen::Vector3d t) const {
    const Eigen::MatrixXd Bk = B_.leftCols(dims_);
    double c0 = cost(t, true);
    for (int iter = 0; iter < 20; ++iter) {
      Eigen::Matrix3d H = wp_ * Eigen::Matrix3d::Identity();
      Eigen::Vector3d b = wp_ * t;
      for (const Eigen::Vector3d& p : pts_) {
        Eigen::Vector3d g;
        const double d = field_.at(p + t, &g);
        H += wd_ * g * g.transpose();
        b += wd_ * g * d;
      }
      Eigen::Vector3d step = -Bk * (Bk.transpose() * H * Bk).ldlt().solve(Bk.transpose() * b);
      double taken = 0.0;
      for (int half = 0; half < 6 && taken == 0.0; ++half, step *= 0.5) {
        const double c1 = cost(t + step, true);
        if (c1 < c0) {
          t += step;
          c0 = c1;
          taken = step.norm();
        }
      }
      if (taken < 1e-5) break;
    }
    return t;
  }

 private:
  const DistanceField& field_;
  const std::vector<Eigen::Vector3d>& pts_;
  const MapAlignDef& def_;
  Eigen::Matrix3d B_ = Eigen::Matrix3d::Identity();
  int dims_ = 3;
  double wd_ = 0.0, wp_ = 0.0;
};

}  // namespace

Eigen::Vector3d voxelCentre(const octomap::OcTree& map, const octomap::OcTreeKey& key) {
  return {map.keyToCoord(key[0]), map.keyToCoord(key[1]), map.keyToCoord(key[2])};
}

std::vector<Eigen::Vector3d> occupiedNear(const octomap::OcTree& map, const Eigen::Vector3d& p_W, double half_m) {
  std::vector<Eigen::Vector3d> out;
  const Eigen::Vector3d lo = p_W.array() - half_m, hi = p_W.array() + half_m;
  const octomap::OcTreeKey k0 = map.coordToKey(lo.x(), lo.y(), lo.z()), k1 = map.coordToKey(hi.x(), hi.y(), hi.z());
  octomap::OcTreeKey k;
  for (k[2] = k0[2]; k[2] <= k1[2]; ++k[2])
    for (k[1] = k0[1]; k[1] <= k1[1]; ++k[1])
      for (k[0] = k0[0]; k[0] <= k1[0]; ++k[0]) {
        const octomap::OcTreeNode* node = map.search(k);
        if (node != nullptr && map.isNodeOccupied(node)) out.push_back(voxelCentre(map, k));
      }
  return out;
}

WallStarts wallStarts(const std::vector<Eigen::Vector3d>& pts_W, const std::vector<bool>& at_border,
                      const Eigen::Vector3d& p_W, double floor_z, const Eigen::Vector3d& along_W) {
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(along_W).normalized();
  WallStarts out;
  for (const int side : {1, -1}) {
    std::vector<std::pair<double, bool>> s;  // along, at the view's border
    for (std::size_t i = 0; i < pts_W.size(); ++i) {
      const Eigen::Vector3d d = pts_W[i] - p_W;
      const double h = pts_W[i].z() - floor_z;
      if (h > 0.3 && h < 2.5 && side * d.dot(left) > 0.8)
        s.emplace_back(d.dot(along_W), !at_border.empty() && at_border[i]);
    }
    std::sort(s.begin(), s.end());
    double& start = side > 0 ? out.left_m : out.right_m;
    for (std::size_t i = 0; i + 4 < s.size(); ++i)
      if (s[i + 4].first - s[i].first <= 0.3) {
        bool border = false;
        for (std::size_t j = i; j <= i + 4; ++j) border = border || s[j].second;
        if (!border) start = s[i].first;
        break;
      }
  }
  return out;
}

MapAlignment alignToMap(const octomap::OcTree& map, const std::vector<Eigen::Vector3d>& pts_W, const MapAlignDef& def) {
  MapAlignment out;
  out.points = static_cast<int>(pts_W.size());
  if (pts_W.empty()) return out;
  Eigen::Vector3d lo = pts_W.front(), hi = pts_W.front();
  for (const Eigen::Vector3d& p : pts_W) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double margin = def.max_shift_m + def.truncate_m + 2.0 * map.getResolution();
  const DistanceField field(map, lo.array() - margin, hi.array() + margin, def.truncate_m);
  const Fit fit(field, pts_W, def);
  out.t_W = fit.refine(fit.coarse());
  double s0 = 0.0, s1 = 0.0;
  for (const Eigen::Vector3d& p : pts_W) {
    const double d0 = field.at(p), d1 = field.at(p + out.t_W);
    s0 += d0 * d0;
    s1 += d1 * d1;
    out.inliers += d1 < def.truncate_m;
  }
  out.rms_before_m = std::sqrt(s0 / pts_W.size());
  out.rms_after_m = std::sqrt(s1 / pts_W.size());
  return out;
}

}  // namespace adit::autonomy
