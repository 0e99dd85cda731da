#pragma once
// The cells a ray passes through, as OctoMap's computeRayKeys finds them, handed to a
// callback instead of stored. Internal to the mapper (and its test).
//
// The walk is Amanatides & Woo's, with computeRayKeys' arithmetic step for step (the same
// float and double roundings, the same tie-breaks between axes, the same stop rules), so it
// gives the very same cells in the same order; a test compares the two on a million rays.
// What differs is the cost: the key is one packed integer, the axis to step is chosen
// without a branch (the choice is data-dependent and mispredicted about every other cell),
// and nothing is copied into a KeyRay.
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace adit::autonomy {

// An OcTreeKey as one integer: key[0] | key[1] << 16 | key[2] << 32.
inline std::uint64_t packKey(const octomap::OcTreeKey& k) {
  return static_cast<std::uint64_t>(k[0]) | static_cast<std::uint64_t>(k[1]) << 16 |
         static_cast<std::uint64_t>(k[2]) << 32;
}
inline octomap::OcTreeKey unpackKey(std::uint64_t p) {
  return octomap::OcTreeKey(static_cast<octomap::key_type>(p & 0xffff),
                            static_cast<octomap::key_type>(p >> 16 & 0xffff),
                            static_cast<octomap::key_type>(p >> 32 & 0xffff));
}

// Calls visit(packed key) for each cell computeRayKeys(origin, end) would return, in its
// order; returns false (visiting nothing) where computeRayKeys returns false.
template <class Visit>
bool forEachRayKey(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end,
                   Visit&& visit) {
  octomap::OcTreeKey key_origin, key_end;
  if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end)) return false;
  if (key_origin == key_end) return true;
  std::uint64_t key = packKey(key_origin);
  const std::uint64_t last = packKey(key_end);
  visit(key);
  octomap::point3d direction = end - origin;
  const float length = static_cast<float>(direction.norm());
  direction /= length;
  const double resolution = tree.getResolution();
  double t_max[3], t_delta[3];
  std::uint64_t step[3];  // added to the packed key: +1 or -1 in that axis' 16 bits (mod 2^64)
  for (int i = 0; i < 3; ++i) {
    const int s = direction(i) > 0.0f ? 1 : direction(i) < 0.0f ? -1 : 0;
    const std::uint64_t unit = std::uint64_t{1} << (16 * i);
    step[i] = s > 0 ? unit : s < 0 ? ~unit + 1 : 0;
    if (s != 0) {
      double border = tree.keyToCoord(key_origin[i]);
      border += static_cast<float>(s * resolution * 0.5);
      t_max[i] = (border - origin(i)) / direction(i);
      t_delta[i] = resolution / std::fabs(direction(i));
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  // In registers: the axis to step is picked by selects, not by indexing (a store and a
  // reload on every step) or by branching. Adding 0.0 to the axes not stepped leaves them as
  // they are (at most a -0.0 becomes +0.0, which compares the same).
  double t0 = t_max[0], t1 = t_max[1], t2 = t_max[2];
  const double d0 = t_delta[0], d1 = t_delta[1], d2 = t_delta[2];
  const double len = length;
  for (;;) {
    // computeRayKeys' choice: the smallest t_max, ties to the higher axis.
    const bool x_first = t0 < t1;
    const double ta = x_first ? t0 : t1;
    const bool z = !(ta < t2);
    const bool x = x_first && !z, y = !x_first && !z;
    key += x ? step[0] : y ? step[1] : step[2];
    t0 += x ? d0 : 0.0;
    t1 += y ? d1 : 0.0;
    t2 += z ? d2 : 0.0;
    if (key == last) return true;
    const double t01 = t0 < t1 ? t0 : t1;  // by value: std::min's references would put them in memory
    if ((t01 < t2 ? t01 : t2) > len) return true;  // past the end (rounding kept it off the end cell)
    visit(key);
  }
}

}  // namespace adit::autonomy
