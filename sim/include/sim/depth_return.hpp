#pragma once
// Ground truth from a depth frame: did it return on a given point? Shared by the judges that
// ask which parts of the world a frame saw (face_coverage, mapped_fraction).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "autonomy/sensor_frame.hpp"

namespace adit {

// The nearest pixel of the image's grid to u along one axis (k/2 + k i, within the image).
inline int nearestOnGrid(int u, int stride, int size) {
  if (stride <= 1) return u;
  const int o = stride / 2;
  const int i = static_cast<int>(std::lround(static_cast<double>(u - o) / stride));
  const int last = (size - 1 - o) / stride;
  return o + stride * std::clamp(i, 0, std::max(0, last));
}

// Whether frame d returned on p_C (in its optical frame): the point is ahead, within
// max_range_m, in the image, and its pixel (the nearest of the frame's grid) returned within
// 0.15 m of its depth: the point itself rather than something in front of it.
inline bool returnedOn(const autonomy::DepthImage& d, const Eigen::Vector3d& p_C, double max_range_m) {
  if (p_C.z() <= 0.05 || p_C.norm() > max_range_m) return false;
  const double uf = d.fx * p_C.x() / p_C.z() + d.cx, vf = d.fy * p_C.y() / p_C.z() + d.cy;
  if (!(uf >= 0 && vf >= 0 && uf < d.width && vf < d.height)) return false;
  const int u = nearestOnGrid(static_cast<int>(uf), d.pixel_stride, d.width);
  const int v = nearestOnGrid(static_cast<int>(vf), d.pixel_stride, d.height);
  const float z = d.depth_m[static_cast<std::size_t>(v) * d.width + u];
  return !std::isnan(z) && std::abs(z - p_C.z()) <= 0.15;
}

}  // namespace adit
