// The onboard Defs are checked by the constructors that take them.
#include <gtest/gtest.h>

#include "../support/refusal.hpp"

#include <memory>
#include <string>

#include "autonomy/inspection_planner.hpp"
#include "autonomy/mapper.hpp"
#include <octomap/OcTree.h>

namespace adit::autonomy {
namespace {

using adit::test::refusal;

TEST(OnboardDefValidation, MapperRefusesAResolutionOutOfRange) {
  MapperDef m;
  m.resolution_m = 0.0;
  EXPECT_EQ(refusal([&] { Mapper mapper(m); }), "mapping.resolution: expected 0.02..1 m");
  m = {};
  m.pixel_stride = 0;
  EXPECT_EQ(refusal([&] { Mapper mapper(m); }), "mapping.pixel_stride: expected 1..64 (1: every pixel)");
  m.pixel_stride = 65;
  EXPECT_EQ(refusal([&] { Mapper mapper(m); }), "mapping.pixel_stride: expected 1..64 (1: every pixel)");
  m.pixel_stride = 64;
  EXPECT_NO_THROW(Mapper mapper(m));
}

TEST(OnboardDefValidation, PlannerRefusesWhatItCannotFly) {
  PlannerDef p;
  EXPECT_NO_THROW(validatePlanner(p));
  p.cruise_speed_mps = -0.3;
  auto map = std::make_shared<const octomap::OcTree>(0.1);
  EXPECT_EQ(refusal([&] { InspectionPlanner planner(p, map, 1); }),
            "planner.cruise_speed: expected a positive number, got -0.3");
  p = {};
  p.row_overlap = 0.9;
  EXPECT_EQ(refusal([&] { validatePlanner(p); }), "planner.row_overlap: expected 0..0.9");
  p = {};
  p.collision_box_m.z() = 0;
  EXPECT_EQ(refusal([&] { validatePlanner(p); }), "planner.collision_box: sizes must be > 0");
}

}  // namespace
}  // namespace adit::autonomy
