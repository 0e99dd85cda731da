#include "autonomy/rrt_planner.hpp"

#include <gtest/gtest.h>

#include "synthetic_map.hpp"

using namespace adit::autonomy;
using adit::test::Corridor;
using adit::test::makeCorridor;
using adit::test::setBox;

namespace {
// A corridor with a wall across it and a 1.2 m gap at its left end.
std::shared_ptr<octomap::OcTree> wallWithGap() {
  auto map = makeCorridor({});
  setBox(*map, {8.0, -2.0, 0.0}, {8.3, 0.8, 4.0}, true);
  return map;
}
}  // namespace

TEST(RrtPlanner, FindsACollisionFreePathThroughTheGapAndCleansItUp) {
  const auto map = wallWithGap();
  PlannerDef def;
  MapChecker c(def, map);
  const RrtResult r = planRrt(c, def, {4, -1, 1}, {12, -1, 1}, {-1, -2, 0.4}, {19, 2, 3.5}, 42);
  ASSERT_TRUE(r.solved);
  EXPECT_LE(r.iterations, def.rrt_iterations);
  ASSERT_GE(r.cleaned.size(), 3u);  // it has to go round the wall
  EXPECT_LT((r.cleaned.front() - Eigen::Vector3d(4, -1, 1)).norm(), 1e-9);
  EXPECT_LT((r.cleaned.back() - Eigen::Vector3d(12, -1, 1)).norm(), 0.051);
  for (std::size_t i = 1; i < r.cleaned.size(); ++i) EXPECT_TRUE(c.segmentFree(r.cleaned[i - 1], r.cleaned[i]));
  for (std::size_t i = 1; i < r.raw.size(); ++i) EXPECT_TRUE(c.segmentFree(r.raw[i - 1], r.raw[i]));
  EXPECT_LE(r.cleaned_length_m, r.raw_length_m + 1e-9);
  EXPECT_LE(r.cleaned.size(), r.raw.size());
}

TEST(RrtPlanner, CleanUpIsNeverLongerThanTheRawPathOverManySeeds) {
  const auto map = wallWithGap();
  PlannerDef def;
  MapChecker c(def, map);
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    const RrtResult r = planRrt(c, def, {3, -1.5, 1}, {14, -1.5, 2}, {-1, -2, 0.4}, {19, 2, 3.5}, seed);
    ASSERT_TRUE(r.solved) << "seed " << seed;
    EXPECT_LE(r.cleaned_length_m, r.raw_length_m + 1e-9) << "seed " << seed;
    EXPECT_GE(r.cleaned_length_m, (Eigen::Vector3d(14, -1.5, 2) - Eigen::Vector3d(3, -1.5, 1)).norm() - 0.06);
  }
}

TEST(RrtPlanner, SameSeedGivesTheSamePath) {
  const auto map = wallWithGap();
  PlannerDef def;
  MapChecker c(def, map);
  const RrtResult a = planRrt(c, def, {4, -1, 1}, {12, -1, 1}, {-1, -2, 0.4}, {19, 2, 3.5}, 7);
  const RrtResult b = planRrt(c, def, {4, -1, 1}, {12, -1, 1}, {-1, -2, 0.4}, {19, 2, 3.5}, 7);
  ASSERT_TRUE(a.solved && b.solved);
  ASSERT_EQ(a.raw.size(), b.raw.size());
  ASSERT_EQ(a.cleaned.size(), b.cleaned.size());
  for (std::size_t i = 0; i < a.cleaned.size(); ++i) EXPECT_EQ(a.cleaned[i], b.cleaned[i]);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(RrtPlanner, GivesUpWithinItsIterationBudgetWhenThereIsNoWay) {
  auto map = makeCorridor({});
  setBox(*map, {8.0, -2.0, 0.0}, {8.3, 2.0, 4.0}, true);  // no gap
  PlannerDef def;
  def.rrt_iterations = 500;
  MapChecker c(def, map);
  const RrtResult r = planRrt(c, def, {4, 0, 1}, {12, 0, 1}, {-1, -2, 0.4}, {19, 2, 3.5}, 3);
  EXPECT_FALSE(r.solved);
  EXPECT_EQ(r.iterations, 500);
}
