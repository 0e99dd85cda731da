#include "autonomy/map_checker.hpp"

#include <gtest/gtest.h>

#include "synthetic_map.hpp"

using namespace adit::autonomy;
using adit::test::Corridor;
using adit::test::makeCorridor;
using adit::test::setBox;

TEST(MapChecker, FreeInsideTheCorridorBlockedAtTheWalls) {
  const auto map = makeCorridor({});
  MapChecker c(PlannerDef{}, map);
  EXPECT_TRUE(c.poseFree({5, 0, 1}));
  EXPECT_FALSE(c.poseFree({5, 1.8, 1}));  // the box reaches into the left wall
  EXPECT_FALSE(c.poseFree({5, 0, 0.1}));  // and into the floor
  EXPECT_TRUE(c.segmentFree({2, 0, 1}, {15, 0.5, 1.5}));
  EXPECT_FALSE(c.segmentFree({2, 0, 1}, {25, 0, 1}));  // through the dead end
}

TEST(MapChecker, UnknownSpaceCountsAsOccupiedExceptInTheStartBox) {
  auto map = std::make_shared<octomap::OcTree>(0.1);
  setBox(*map, {0, -2, 0.5}, {10, 2, 2}, false);
  MapChecker c(PlannerDef{}, map);
  EXPECT_TRUE(c.poseFree({5, 0, 1}));
  EXPECT_FALSE(c.poseFree({12, 0, 1}));  // never observed
  EXPECT_FALSE(c.segmentFree({5, 0, 1}, {12, 0, 1}));
  EXPECT_FALSE(c.poseFree({-1, 0, 1}));
  c.setStartBox({-1, 0, 1});  // 1 m cube: the vehicle starts there unseen
  EXPECT_TRUE(c.poseFree({-1, 0, 1}));
  EXPECT_FALSE(c.poseFree({-1, 0, 2.5}));
}

TEST(MapChecker, AThinWallIsSeenThroughFclNotMissed) {
  // A single voxel layer across the corridor: FCL must find it from the inner nodes.
  auto map = makeCorridor({});
  setBox(*map, {8.0, -2, 0}, {8.1, 2, 4}, true);
  MapChecker c(PlannerDef{}, map);
  EXPECT_FALSE(c.segmentFree({5, 0, 1}, {11, 0, 1}));
  EXPECT_TRUE(c.segmentFree({5, 0, 1}, {7.5, 0, 1}));
  EXPECT_NEAR(c.freeDistance({5, 0, 1}, {1, 0, 0}, 6.0, 0.1), 8.0 - 5.0 - 0.375, 0.11);
}

TEST(MapChecker, RayClearanceStopsAtTheFirstWall) {
  const auto map = makeCorridor({});
  MapChecker c(PlannerDef{}, map);
  EXPECT_NEAR(c.rayClearance({5, 0, 1}, {0, 1, 0}, 5.0), 2.0, 0.1);
  EXPECT_NEAR(c.rayClearance({5, 0, 1}, {0, 1, 0}, 1.0), 1.0, 1e-9);
}
