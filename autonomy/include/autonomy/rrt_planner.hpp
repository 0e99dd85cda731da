#pragma once
// RRT search in (x, y, z) with OMPL, collision-checked against the map by MapChecker, then
// the study's two clean-up methods: OMPL's PathSimplifier::reduceVertices (method 1) and
// shortcutPath (method 2). Stops on an iteration budget, never on wall time, and draws all
// its random numbers from the seed it is given, so a plan is the same in any process.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "autonomy/map_checker.hpp"
#include "autonomy/planner_def.hpp"

namespace adit::autonomy {

struct RrtResult {
  bool solved = false;
  std::vector<Eigen::Vector3d> raw;      // as RRT found it
  std::vector<Eigen::Vector3d> cleaned;  // after reduceVertices then shortcutPath
  int iterations = 0;                    // RRT iterations used
  double raw_length_m = 0.0, cleaned_length_m = 0.0;
  double solve_s = 0.0;  // wall time, for reports only
};

// Plans from start to goal inside the box [lo, hi].
RrtResult planRrt(const MapChecker& checker, const PlannerDef& def, const Eigen::Vector3d& start_W,
                  const Eigen::Vector3d& goal_W, const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W,
                  std::uint64_t seed);

double pathLength(const std::vector<Eigen::Vector3d>& path);

}  // namespace adit::autonomy
