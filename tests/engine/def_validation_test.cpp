// Every Def a C++ caller hands to a constructor is checked there, with the words the scenario
// loader uses (the loader only adds the file:line).
#include <gtest/gtest.h>

#include "../support/refusal.hpp"

#include <string>

#include "engine/errors.hpp"
#include "engine/sensors_def.hpp"
#include "engine/world.hpp"
#include "engine/world_def.hpp"

namespace adit {
namespace {

using adit::test::refusal;

TEST(DefValidation, WorldRefusesABadPerson) {
  WorldDef w;
  PersonDef p;
  p.path.points = {{5, 0, 0}};
  p.radius_m = -1;
  w.persons = {PersonDef{}, p};
  w.persons[0].path.points = {{3, 0, 0}};
  EXPECT_EQ(refusal([&] { World world(w, 1); }), "person[2].radius: expected a positive number, got -1");
}

TEST(DefValidation, WorldRefusesAPersonWithoutAPlace) {
  WorldDef w;
  w.persons = {PersonDef{}};
  EXPECT_EQ(refusal([&] { World world(w, 1); }), "person[1].at: a person needs a place (at) or a path");
}

TEST(DefValidation, WorldRefusesABadForkliftAndProp) {
  WorldDef w;
  ForkliftDef f;
  f.size_m.y() = 0;
  w.forklifts = {f};
  EXPECT_EQ(refusal([&] { World world(w, 1); }), "forklift[1].size: every extent must be positive");
  WorldDef v;
  PropDef m;
  m.shape = PropShape::Mesh;
  v.props = {m};
  EXPECT_EQ(refusal([&] { World world(v, 1); }), "prop[1].file: missing (a mesh file path is required)");
}

TEST(DefValidation, WorldRefusesANegativePathSpeedAndANaNFan) {
  WorldDef w;
  PersonDef p;
  p.path.points = {{3, 0, 0}, {6, 0, 0}};
  p.path.speed_mps = -0.5;
  w.persons = {p};
  EXPECT_EQ(refusal([&] { World world(w, 1); }), "person[1].speed: must be >= 0");
  WorldDef v;
  FanDef fan;
  fan.speed_mps = std::nan("");
  v.fans = {fan};
  EXPECT_EQ(refusal([&] { World world(v, 1); }), "fan[1].speed: must be >= 0");
}

TEST(DefValidation, SensorsAreCheckedByTheirKeys) {
  SensorsDef s;
  EXPECT_NO_THROW(validateSensors(s));
  s.depth.reflective_dropout = 0.9;
  s.depth.reflective_garbage = 0.2;
  EXPECT_EQ(refusal([&] { validateSensors(s); }),
            "sensors.depth.reflective_garbage: dropout + garbage must not exceed 1");
  s = {};
  s.imu.rate_hz = 0;
  EXPECT_EQ(refusal([&] { validateSensors(s); }), "sensors.imu.rate: expected whole hertz in 1..10000");
  s = {};
  s.rgb.camera.width = 5000;
  EXPECT_EQ(refusal([&] { validateSensors(s); }), "sensors.rgb.width: image size must be within 8..4096 pixels");
}

}  // namespace
}  // namespace adit
