#pragma once
// Where the vehicle is against a map it built before: the translation that puts points seen
// now (in the drifted estimate's frame) onto the occupied surfaces of an earlier map (the
// start map, built before VIO drift grew). A truncated least-squares fit on the map's
// distance field, with a weak prior towards no correction: the surfaces that pin a direction
// fix it (the walls across, the floor in height). Along a uniform tube nothing does, and the
// start map's extent and sparse rays bias it: the caller holds that direction (hold_W) and
// takes it from where the side walls begin (wallStarts).
// Pure and deterministic: a grid search, then Gauss-Newton, in double throughout.
#include <Eigen/Core>
#include <cstdint>  // before OcTreeKey.h, which uses uint16_t without including it
#include <limits>
#include <vector>

#include <octomap/OcTreeKey.h>

namespace octomap {
class OcTree;
}

namespace adit::autonomy {

struct MapAlignDef {
  double max_shift_m = 1.0;  // the largest correction searched, on each axis
  double truncate_m = 0.3;   // a point farther than this from any surface counts as this far
  double point_sd_m = 0.05;  // a point's scatter about the surface (depth noise, voxels)
  double prior_sd_m = 0.5;   // how far the estimate is believed to have drifted
  double coarse_step_m = 0.1;
  // A direction the fit leaves alone (along a tube, where the walls pin nothing and the start
  // map's extent would bias it): zero for none.
  Eigen::Vector3d hold_W = Eigen::Vector3d::Zero();
};

struct MapAlignment {
  Eigen::Vector3d t_W = Eigen::Vector3d::Zero();  // add to the points to put them on the map
  double rms_before_m = 0.0, rms_after_m = 0.0;   // of the truncated distances
  int points = 0;
  int inliers = 0;  // within truncate_m of a surface after the fit
};

// The points' best translation onto the surfaces of `map` (occupied voxels with a
// free neighbour). Points away from every surface count as truncated, so an empty map
// returns zero.
MapAlignment alignToMap(const octomap::OcTree& map, const std::vector<Eigen::Vector3d>& pts_W,
                        const MapAlignDef& def = {});

// Where the side walls begin, behind or ahead of p_W along `along_W` (horizontal, unit): the
// portal's edges, for a start by the entrance. Wall points are those between 0.3 and 2.5 m
// above p_W's floor height floor_z and more than 0.8 m to the side; a wall's start is the
// least along coordinate, from p_W, that has 5 of them within the next 0.3 m. NaN where a
// side has none, or where that start is a point flagged `at_border` (the view ended there,
// not the wall). `at_border` may be empty (nothing is).
struct WallStarts {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double left_m = kNone, right_m = kNone;
};
WallStarts wallStarts(const std::vector<Eigen::Vector3d>& pts_W, const std::vector<bool>& at_border,
                      const Eigen::Vector3d& p_W, double floor_z, const Eigen::Vector3d& along_W);

// The centre of the voxel `key` names, in double (through octomap's float point3d, GCC's -O3
// and -O1 round differently, and a run would not be the same in every build).
Eigen::Vector3d voxelCentre(const octomap::OcTree& map, const octomap::OcTreeKey& key);

// The occupied voxel centres of `map` within half_m of p_W (each axis), in double.
std::vector<Eigen::Vector3d> occupiedNear(const octomap::OcTree& map, const Eigen::Vector3d& p_W, double half_m);

}  // namespace adit::autonomy
