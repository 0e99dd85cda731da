#pragma once
// Small synthetic OctoMaps for the planner's tests: a rectangular corridor along +x with
// known free space inside and occupied walls, floor, ceiling and (optionally) a dead end.
#include <octomap/OcTree.h>

#include <Eigen/Core>
#include <memory>

namespace adit::test {

struct Corridor {
  double length_m = 20.0, width_m = 4.0, height_m = 4.0;
  double x0_m = -1.0;  // the open end (or a wall when closed_start)
  bool dead_end = true;
};

inline void setBox(octomap::OcTree& t, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, bool occupied) {
  const double r = t.getResolution();
  for (double x = lo.x() + 0.5 * r; x < hi.x(); x += r)
    for (double y = lo.y() + 0.5 * r; y < hi.y(); y += r)
      for (double z = lo.z() + 0.5 * r; z < hi.z(); z += r)
        t.setNodeValue(x, y, z, occupied ? t.getClampingThresMaxLog() : t.getClampingThresMinLog(), false);
}

inline std::shared_ptr<octomap::OcTree> makeCorridor(const Corridor& c, double res = 0.1) {
  auto t = std::make_shared<octomap::OcTree>(res);
  const double w = 0.5 * c.width_m, x1 = c.x0_m + c.length_m;
  setBox(*t, {c.x0_m, -w, 0.0}, {x1, w, c.height_m}, false);                          // the air inside
  setBox(*t, {c.x0_m, -w - 0.2, -0.2}, {x1, w + 0.2, 0.0}, true);                     // floor
  setBox(*t, {c.x0_m, -w - 0.2, c.height_m}, {x1, w + 0.2, c.height_m + 0.2}, true);  // ceiling
  setBox(*t, {c.x0_m, -w - 0.2, 0.0}, {x1, -w, c.height_m}, true);                    // right wall
  setBox(*t, {c.x0_m, w, 0.0}, {x1, w + 0.2, c.height_m}, true);                      // left wall
  if (c.dead_end) setBox(*t, {x1, -w, 0.0}, {x1 + 0.2, w, c.height_m}, true);
  return t;
}

}  // namespace adit::test
