#include "autonomy/rrt_planner.hpp"
#include "autonomy/seed_tree.hpp"

#include <chrono>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/util/Console.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace adit::autonomy {
namespace {

Eigen::Vector3d toEigen(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  return {v->values[0], v->values[1], v->values[2]};
}

// OMPL's classes seed themselves from a process-wide generator; these take our seed (its
// low 32 bits, all OMPL's generator uses: it is a well-mixed child of the run's seed).
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint64_t seed) : RealVectorStateSampler(space) {
    rng_.setLocalSeed(static_cast<std::uint32_t>(seed));
  }
};
class SeededRrt : public og::RRT {
 public:
  SeededRrt(const ob::SpaceInformationPtr& si, std::uint64_t seed) : RRT(si) {
    rng_.setLocalSeed(static_cast<std::uint32_t>(seed));
  }
};
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint64_t seed) : PathSimplifier(si) {
    rng_.setLocalSeed(static_cast<std::uint32_t>(seed));
  }
};

class BoxMotionValidator : public ob::MotionValidator {
 public:
  BoxMotionValidator(const ob::SpaceInformationPtr& si, const MapChecker& c) : MotionValidator(si), c_(c) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = c_.segmentFree(toEigen(a), toEigen(b));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last) const override {
    // Bisect for the last valid point; only planners other than RRT ask for it.
    if (checkMotion(a, b)) return true;
    const Eigen::Vector3d pa = toEigen(a), pb = toEigen(b);
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 8; ++i) {
      const double mid = 0.5 * (lo + hi);
      (c_.segmentFree(pa, pa + mid * (pb - pa)) ? lo : hi) = mid;
    }
    if (last.first != nullptr) si_->getStateSpace()->interpolate(a, b, lo, last.first);
    last.second = lo;
    return false;
  }

 private:
  const MapChecker& c_;
};

}  // namespace

double pathLength(const std::vector<Eigen::Vector3d>& path) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

RrtResult planRrt(const MapChecker& checker, const PlannerDef& def, const Eigen::Vector3d& start,
                  const Eigen::Vector3d& goal, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                  std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  RrtResult r;
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, std::min({lo[i], start[i], goal[i]}));
    bounds.setHigh(i, std::max({hi[i], start[i], goal[i]}));
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, childSeed(seed, 1)); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&checker](const ob::State* s) { return checker.poseFree(toEigen(s)); });
  si->setMotionValidator(std::make_shared<BoxMotionValidator>(si, checker));
  si->setup();

  ob::ScopedState<> s(space), g(space);
  for (int i = 0; i < 3; ++i) s[i] = start[i], g[i] = goal[i];
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g, 0.05);
  auto rrt = std::make_shared<SeededRrt>(si, childSeed(seed, 2));
  rrt->setRange(def.rrt_range_m);
  rrt->setGoalBias(def.rrt_goal_bias);
  rrt->setProblemDefinition(pdef);
  rrt->setup();
  // RRT evaluates the condition once per iteration: a counter makes it an iteration budget.
  int iterations = 0;
  const int budget = std::max(1, def.rrt_iterations);
  const ob::PlannerTerminationCondition ptc([&iterations, budget] { return iterations++ >= budget; });
  const ob::PlannerStatus status = rrt->solve(ptc);
  r.iterations = std::min(iterations, budget);
  if (status == ob::PlannerStatus::EXACT_SOLUTION) {
    auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    for (std::size_t i = 0; i < path.getStateCount(); ++i) r.raw.push_back(toEigen(path.getState(i)));
    SeededSimplifier simplifier(si, childSeed(seed, 3));
    simplifier.reduceVertices(path, static_cast<unsigned>(def.reduce_vertices_steps));  // method 1
    simplifier.shortcutPath(path);                                                      // method 2
    for (std::size_t i = 0; i < path.getStateCount(); ++i) r.cleaned.push_back(toEigen(path.getState(i)));
    r.solved = true;
    r.raw_length_m = pathLength(r.raw);
    r.cleaned_length_m = pathLength(r.cleaned);
  }
  r.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace adit::autonomy
