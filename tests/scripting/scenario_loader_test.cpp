#include "scripting/budget.hpp"
#include "scripting/scenario_def.hpp"

#include <gtest/gtest.h>

#include <set>

#include "../support/temp_file.hpp"
#include "engine/errors.hpp"

using namespace adit;
using adit::test::tempFile;

namespace {

const char* kMinimal = R"(scenario { name = "mini", duration = 10 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mission { takeoff(1.0), hold(2), land() }
)";

// The message of the InputError that loading `body` raises ("" if it loads).
std::string loadError(const std::string& name, const std::string& body, const Overrides& o = {}) {
  try {
    loadScenario(tempFile(name, body), o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ScenarioLoader, LoadsTheShippedScenarios) {
  for (const char* f :
       {"hover.lua", "experiments/wind_hover.lua", "wall_crash.lua", "experiments/tunnel_inspection.lua",
        "experiments/forklift_tunnel.lua", "experiments/reflective_mapping.lua", "experiments/position_mode.lua",
        "experiments/wind_straight.lua", "experiments/mockup_tunnel.lua", "experiments/large_hall.lua"}) {
    const ScenarioDef d = loadScenario(std::string(ADIT_SOURCE_DIR) + "/scenarios/" + f);
    EXPECT_FALSE(d.mission.empty()) << f;
    EXPECT_EQ(d.world.drone.vehicle.name.rfind("prototype_v", 0), 0u) << f;
  }
}

TEST(ScenarioLoader, BuildsTheDefsItDescribes) {
  const ScenarioDef d = loadScenario(tempFile("full.lua", R"(
scenario { name = "full", duration = 30 }
tunnel { profile = horseshoe { width = 4, height = 4.5 }, segments = { straight(20), bend { radius = 30, angle = 15 } } }
person { path = { {5, 1.2}, {25, 1.2} }, speed = 1.1, loop = true }
forklift { at = {12, -1.2}, yaw = 90 }
fan { at = {18, -1.9, 1.5}, toward = {0, 1, 0}, speed = 2.71 }
prop { shape = "cylinder", at = {8, 1, 0}, radius = 0.2, height = 2 }
drone { vehicle = vehicle("prototype_v2"), start = {1, 0, 0} }
mission { takeoff(1.0), go_to { 5, 0, 1, speed = 0.3 }, hold(1), land() }
expect { no_collision(), always(separation_to_people():above(1.0)), returned_to_start(0.5) }
)"));
  EXPECT_EQ(d.name, "full");
  ASSERT_TRUE(d.world.tunnel.has_value());
  EXPECT_EQ(d.world.tunnel->segments.size(), 2u);
  EXPECT_FALSE(d.world.ground_plane);
  EXPECT_EQ(d.world.persons.at(0).path.speed_mps, 1.1);
  EXPECT_EQ(d.world.forklifts.at(0).yaw_deg, 90);
  EXPECT_NEAR(d.world.fans.at(0).speed_mps, 2.71, 1e-12);
  EXPECT_EQ(d.world.props.at(0).shape, PropShape::Cylinder);
  EXPECT_EQ(d.world.drone.vehicle.name, "prototype_v2");
  EXPECT_EQ(d.mission.at(1).target_W, Eigen::Vector3d(5, 0, 1));
  ASSERT_EQ(d.expects.size(), 4u);  // three written plus mission_completed
  EXPECT_EQ(d.expects[1].name, "always(separation_to_people() > 1.0)");
  EXPECT_EQ(d.expects[1].temporal, Temporal::Always);
}

TEST(ScenarioLoader, ParametersTakeDefaultsOrOverridesAndAreRecorded) {
  const std::string body =
      std::string("local w = param('wind', 2.3)\nfan { at = {0,0,1}, toward = {1,0,0}, speed = w }\n") + kMinimal;
  ScenarioDef d = loadScenario(tempFile("p.lua", body));
  EXPECT_NEAR(d.world.fans[0].speed_mps, 2.3, 1e-12);
  d = loadScenario(tempFile("p.lua", body), {{"wind", "3.24"}});
  EXPECT_NEAR(d.world.fans[0].speed_mps, 3.24, 1e-12);
  ASSERT_EQ(d.parameters.size(), 1u);
  EXPECT_EQ(d.parameters[0], (std::pair<std::string, std::string>("wind", "3.24")));
}

TEST(ScenarioLoader, UnknownOverrideIsRefusedWithASuggestion) {
  const std::string body = std::string("param('wind', 2.3)\n") + kMinimal;
  const std::string e = loadError("u.lua", body, {{"wnd", "1"}});
  EXPECT_NE(e.find("no parameter or key 'wnd' (did you mean 'wind'?)"), std::string::npos) << e;
  EXPECT_NE(loadError("u2.lua", body, {{"wind", "fast"}}).find("expected a number"), std::string::npos);
}

TEST(ScenarioLoader, WrongTypeNamesFileLineAndKey) {
  const std::string e =
      loadError("bad_speed.lua", std::string(kMinimal) + "person { path = {{0,0},{1,0}}, speed = \"fast\" }\n");
  EXPECT_NE(e.find("bad_speed.lua:4: person[1].speed: expected a number or a distribution, got \"fast\""),
            std::string::npos)
      << e;
}

TEST(ScenarioLoader, UnknownKeyGetsDidYouMean) {
  const std::string e =
      loadError("typo.lua", std::string(kMinimal) + "fan { at = {0,0,1}, towards = {1,0,0}, speed = 2 }\n");
  EXPECT_NE(e.find("typo.lua:4:"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'toward'"), std::string::npos) << e;
}

TEST(ScenarioLoader, SyntaxErrorNamesFileAndLine) {
  const std::string e = loadError("syntax.lua", "scenario { name = 'x' \n drone {");
  EXPECT_NE(e.find("syntax.lua:2:"), std::string::npos) << e;
}

TEST(ScenarioLoader, UnderpoweredVehicleIsRefusedAtTheLineThatLoadsIt) {
  const std::string e =
      loadError("heavy.lua", "scenario { name = 'h' }\nlocal v = vehicle('prototype_v1', { mass_kg = 1.4 })\n");
  EXPECT_NE(e.find("heavy.lua:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("underpowered"), std::string::npos) << e;
  EXPECT_NE(e.find("2800 g"), std::string::npos) << e;
}

TEST(ScenarioLoader, UnknownVehicleListsTheAvailableOnes) {
  const std::string e = loadError("nov.lua", "local v = vehicle 'prototype_v3'\n");
  EXPECT_NE(e.find("nov.lua:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("prototype_v1"), std::string::npos) << e;
}

TEST(ScenarioLoader, NegativeSizesAndImpossibleTunnelsAreRefused) {
  EXPECT_NE(
      loadError("neg.lua", "tunnel { profile = rectangle { width = -4, height = 3 }, segments = { straight(5) } }\n")
          .find("neg.lua:1: profile.width must be a positive number"),
      std::string::npos);
  EXPECT_NE(loadError("bend.lua", "tunnel { segments = { straight(5), bend { radius = 1, angle = 30 } } }\n")
                .find("tighter than the tunnel"),
            std::string::npos);
}

TEST(ScenarioLoader, MissingDroneOrMissionIsReported) {
  EXPECT_NE(loadError("nodrone.lua", "scenario { name = 'x' }\n").find("no drone"), std::string::npos);
  EXPECT_NE(loadError("nomission.lua", "drone { vehicle = 'prototype_v1' }\n").find("no mission"), std::string::npos);
}

TEST(ScenarioLoader, SandboxHasNoIoOsOrLoaders) {
  for (const char* g : {"io", "os", "package", "debug", "dofile", "loadfile", "load", "rawset", "rawget"}) {
    const std::string e = loadError(std::string("sb_") + g + ".lua", std::string("local x = ") + g + ".x\n");
    EXPECT_NE(e.find(std::string("sb_") + g + ".lua:1: unknown name '" + g + "'"), std::string::npos) << g << ": " << e;
  }
  EXPECT_NE(loadError("dump.lua", "string.dump(print)\n").find("nil"), std::string::npos);
  // require() only finds Lua modules next to the scenario or in assets/, never the system's
  EXPECT_NE(loadError("req_os.lua", "local m = require('os')\n").find("no module"), std::string::npos);
  EXPECT_NE(loadError("req_up.lua", "local m = require('../etc/passwd')\n").find("no paths"), std::string::npos);
  // the global table's lock cannot be taken off
  EXPECT_NE(loadError("meta.lua", "setmetatable(_G, nil)\n").find("protected metatable"), std::string::npos);
}

TEST(ScenarioLoader, EndlessLoopHitsTheInstructionBudget) {
  const std::string e = loadError("loop.lua", "while true do end\n");
  EXPECT_NE(e.find("loop.lua:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("instruction budget"), std::string::npos) << e;
}

TEST(ScenarioLoader, MeshFilesResolveNextToTheScenario) {
  adit::test::tempFile("crate.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n");
  const ScenarioDef d = loadScenario(
      tempFile("with_mesh.lua", std::string(kMinimal) + "mesh { file = 'crate.obj', at = {3, 0, 0}, scale = 2 }\n"));
  ASSERT_EQ(d.world.props.size(), 1u);
  EXPECT_EQ(d.world.props[0].name, "crate");
  EXPECT_EQ(d.world.props[0].mesh_frame.scale, Eigen::Vector3d(2, 2, 2));
}

TEST(ScenarioLoader, ControllerStateIsTruthOrEstimator) {
  const ScenarioDef d = loadScenario(tempFile("est_ok.lua", std::string(kMinimal) + "\n"));
  EXPECT_EQ(d.controller_state, ControllerState::Truth);
  const std::string body =
      "scenario { name = 'e' }\ndrone { vehicle = 'prototype_v1', controller_state = 'estimator' }\n"
      "mission { takeoff(1.0), land() }\n";
  EXPECT_EQ(loadScenario(tempFile("est.lua", body)).controller_state, ControllerState::Estimator);
  const std::string e = loadError("est_bad.lua", "drone { vehicle = 'prototype_v1', controller_state = 'estimate' }\n");
  EXPECT_NE(e.find("est_bad.lua:1: drone.controller_state"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'estimator'"), std::string::npos) << e;
}

TEST(ScenarioLoader, MisspeltNamesAreReportedWithASuggestion) {
  const std::string e = loadError("misspelt.lua", "scenario { name = 'x' }\nlocal s = straigt(20)\n");
  EXPECT_NE(e.find("misspelt.lua:2: unknown name 'straigt' (did you mean 'straight'?)"), std::string::npos) << e;
}

TEST(ScenarioLoader, MemoryBombHitsTheMemoryBudget) {
  const std::string e =
      loadError("bomb.lua", "local t = {}\nfor i = 1, 1e9 do\n  t[i] = string.rep('x', 65536) .. i\nend\n");
  EXPECT_NE(e.find("memory budget exceeded"), std::string::npos) << e;
  EXPECT_NE(e.find("bomb.lua:"), std::string::npos) << e;
}

namespace {
const char* kSampled = R"(scenario { name = "sampled", duration = 20 }
local wind = param("wind", choice { 2.30, 2.71, 3.24, weights = { 1, 1, 2 } })
person { path = { {5, uniform(1.0, 1.8)}, {25, 1.5} }, speed = truncnormal(1.1, 0.2, 0.8, 1.4) }
fan { at = {-2, 0, 1}, toward = {1, 0, 0}, speed = wind, turbulence = normal(0.1, 0.02) }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
mission { takeoff(1.0), hold(integer(2, 4)), land() }
)";

std::string paramOf(const ScenarioDef& d, const std::string& name) {
  for (const auto& [k, v] : d.parameters)
    if (k == name) return v;
  return "";
}
}  // namespace

TEST(Distributions, AreSampledFromTheSeedWithinTheirBoundsAndRecorded) {
  const std::string f = tempFile("sampled.lua", kSampled);
  int heavy = 0;
  std::set<double> speeds;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const ScenarioDef d = loadScenario(f, {}, seed);
    const double y = d.world.persons[0].path.points[0].y(), v = d.world.persons[0].path.speed_mps;
    ASSERT_GE(y, 1.0);
    ASSERT_LE(y, 1.8);
    ASSERT_GE(v, 0.8);
    ASSERT_LE(v, 1.4);
    const double hold = d.mission[1].duration_s;
    ASSERT_TRUE(hold == 2 || hold == 3 || hold == 4) << hold;
    heavy += d.world.fans[0].speed_mps == 3.24;
    speeds.insert(v);
    EXPECT_NEAR(std::stod(paramOf(d, "person[1].speed")), v, 1e-8);  // recorded as sampled
  }
  EXPECT_NEAR(heavy / 400.0, 0.5, 0.08);  // weight 2 of 4
  EXPECT_GT(speeds.size(), 390u);
  const ScenarioDef a = loadScenario(f, {}, 7), b = loadScenario(f, {}, 7);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_FALSE(paramOf(a, "wind").empty());
  EXPECT_FALSE(paramOf(a, "person[1].path[1][2]").empty());
  EXPECT_FALSE(paramOf(a, "fan[1].turbulence").empty());
}

TEST(Distributions, AnOverrideDoesNotShiftTheOtherSamples) {
  const std::string f = tempFile("sampled2.lua", kSampled);
  const ScenarioDef a = loadScenario(f, {}, 3), b = loadScenario(f, {{"wind", "3.0"}}, 3);
  EXPECT_EQ(paramOf(b, "wind"), "3.0");
  EXPECT_EQ(paramOf(a, "person[1].speed"), paramOf(b, "person[1].speed"));
  EXPECT_EQ(a.world.persons[0].path.points[0], b.world.persons[0].path.points[0]);
}

TEST(Distributions, BadParametersNameTheLine) {
  EXPECT_NE(loadError("d1.lua", "person { path = {{0,0},{1,0}}, speed = uniform(2, 1) }\n")
                .find("d1.lua:1: uniform(a, b): needs a <= b"),
            std::string::npos);
  EXPECT_NE(loadError("d2.lua", "local c = choice {}\n").find("d2.lua:1: choice{...}: needs at least one value"),
            std::string::npos);
  EXPECT_NE(
      loadError("d3.lua", "local n = normal(1, uniform(0, 1))\n").find("d3.lua:1: normal(mean, sd): expected numbers"),
      std::string::npos);
  const std::string e = loadError("d4.lua", "scenario { name = uniform(1, 2) }\n");
  EXPECT_NE(e.find("scenario.name: expected a string"), std::string::npos) << e;
}

TEST(ScenarioLoader, MissingMeshFileIsReported) {
  const std::string e = loadError("mesh.lua", "mesh { file = 'nope.obj', at = {0,0,0} }\n");
  EXPECT_NE(e.find("mesh.lua:1: mesh[1].file: no such file"), std::string::npos) << e;
}

TEST(ScenarioLoader, AutonomyStepAndItsJudgesAreReadAndChecked) {
  const char* head = R"(scenario { name = "auto", duration = 10 }
drone { vehicle = vehicle "prototype_v1", start = {0, 0, 0} }
prop { name = "panel", at = {3, 0, 0}, size = {2, 0.05, 2}, material = "steel" }
)";
  const ScenarioDef d = loadScenario(tempFile(
      "auto.lua", std::string(head) + "mission { takeoff(1), autonomy \"tunnel_inspection\", land() }\n"
                                      "planner { cruise_speed = 0.4, standoff = 2.5 }\n"
                                      "expect { states_in_order { \"Init\", \"Stop\" }, "
                                      "mapped_fraction(\"panel\"):below(0.5), face_coverage():at_least(0.9) }\n"));
  ASSERT_EQ(d.mission.size(), 3u);
  EXPECT_EQ(d.mission[1].kind, StepKind::Autonomy);
  EXPECT_EQ(d.mission[1].behaviour, "tunnel_inspection");
  EXPECT_DOUBLE_EQ(d.planner.cruise_speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(d.planner.standoff_m, 2.5);
  EXPECT_DOUBLE_EQ(d.planner.camera_vfov_deg, d.sensors.depth.camera.vfov_deg);
  ASSERT_GE(d.expects.size(), 3u);
  EXPECT_EQ(d.expects[0].kind, ExpectDef::Kind::StatesInOrder);
  EXPECT_EQ(d.expects[0].states, (std::vector<std::string>{"Init", "Stop"}));
  EXPECT_EQ(d.expects[1].signal, Signal::MappedFraction);
  EXPECT_EQ(d.expects[1].target, "panel");
  EXPECT_EQ(d.expects[2].signal, Signal::FaceCoverage);

  auto err = [&](const std::string& name, const std::string& tail) {
    return loadError(name, std::string(head) + tail);
  };
  std::string e = err("behaviour.lua", "mission { autonomy \"tunnel_inspektion\" }\n");
  EXPECT_NE(e.find("behaviour.lua:4: autonomy \"tunnel_inspektion\": unknown behaviour (did you mean "
                   "'tunnel_inspection'?)"),
            std::string::npos)
      << e;
  e = err("state.lua", "mission { autonomy \"tunnel_inspection\" }\nexpect { states_in_order { \"Inspektion\" } }\n");
  EXPECT_NE(e.find("state.lua:5: expect[1].states[1]: unknown state 'Inspektion' (did you mean 'Inspection'?)"),
            std::string::npos)
      << e;
  e = err("prop.lua", "mission { hold(1) }\nexpect { mapped_fraction(\"panle\"):above(0.5) }\n");
  EXPECT_NE(e.find("no prop named 'panle' (did you mean 'panel'?)"), std::string::npos) << e;
  e = err("always.lua", "mission { hold(1) }\nexpect { always(mapped_fraction(\"panel\"):above(0.5)) }\n");
  EXPECT_NE(e.find("judged at the end of the run"), std::string::npos) << e;
  e = err("nodepth.lua", "sensors { depth = { enabled = false } }\nmission { autonomy \"tunnel_inspection\" }\n");
  EXPECT_NE(e.find("maps with the depth camera"), std::string::npos) << e;
  e = err("standoff.lua", "mission { hold(1) }\nplanner { standoff = 4 }\n");
  EXPECT_NE(e.find("planner.standoff: at most 3 m"), std::string::npos) << e;
  e = err("plannerkey.lua", "mission { hold(1) }\nplanner { cruise_sped = 0.3 }\n");
  EXPECT_NE(e.find("did you mean 'cruise_speed'"), std::string::npos) << e;
}

TEST(ScenarioLoader, RequireRedrawsUntilTheSamplesSatisfyIt) {
  const std::string body = std::string(R"(
local a = param("a", uniform(0, 1))
local b = param("b", uniform(0, 1))
require(a > b + 0.5, "a well above b")
)") + kMinimal;
  const std::string f = tempFile("redraw.lua", body);
  const ScenarioDef d = loadScenario(f, {}, 5), again = loadScenario(f, {}, 5);
  ASSERT_EQ(d.parameters.size(), 2u);
  EXPECT_GT(std::stod(d.parameters[0].second), std::stod(d.parameters[1].second) + 0.5);
  EXPECT_GE(d.draws, 1);
  EXPECT_EQ(d.parameters, again.parameters);  // the redraws follow the seed
  EXPECT_EQ(d.draws, again.draws);
  const std::string e =
      loadError("never.lua", std::string("scenario { max_draws = 50 }\nlocal a = param('a', uniform(0, 1))\n"
                                         "require(a > 2, 'a above 2')\n") +
                                 "drone { vehicle = vehicle 'prototype_v1' }\nmission { takeoff(1), land() }\n");
  EXPECT_NE(e.find("never.lua:3: require(..., \"a above 2\") rejected 50 of 50 draws"), std::string::npos) << e;
  EXPECT_NE(loadError("noreason.lua", std::string("require(true)\n") + kMinimal).find("give the reason"),
            std::string::npos);
}

TEST(ScenarioLoader, ModulesComeFromTheScenarioFolderOnly) {
  tempFile("lib_walkers.lua", "local M = {}\nfunction M.speed() return 1.25 end\nreturn M\n");
  const ScenarioDef d = loadScenario(tempFile("usesmod.lua", std::string(R"(
local w = require "lib_walkers"
assert(require "lib_walkers" == w, "a module is loaded once")
person { at = {5, 1}, speed = w.speed() }
)") + kMinimal));
  EXPECT_NEAR(d.world.persons[0].path.speed_mps, 1.25, 1e-12);
  EXPECT_NE(loadError("nomod.lua", std::string("local w = require 'no_such_module'\n") + kMinimal)
                .find("nomod.lua:1: require(\"no_such_module\"): no module"),
            std::string::npos);
}

TEST(ScenarioLoader, SetOverridesAnyKeyByItsPath) {
  const std::string body = std::string(R"(
tunnel { profile = rectangle { width = 4, height = 4 }, segments = { straight(20) } }
person { at = {5, 1}, speed = uniform(0.5, 1.5) }
)") + kMinimal;
  const std::string f = tempFile("paths.lua", body);
  const ScenarioDef d =
      loadScenario(f, {{"tunnel.profile.width", "5.5"}, {"person[1].speed", "2"}, {"drone.start", "1,0,0"}});
  EXPECT_EQ(d.world.tunnel->profile.width_m, 5.5);
  EXPECT_EQ(d.world.persons[0].path.speed_mps, 2.0);
  EXPECT_EQ(d.world.drone.start_W, Eigen::Vector3d(1, 0, 0));
  bool recorded = false;
  for (const auto& [k, v] : d.parameters) recorded = recorded || (k == "tunnel.profile.width" && v == "5.5");
  EXPECT_TRUE(recorded);
  EXPECT_NE(loadError("paths2.lua", body, {{"tunnel.profile.widht", "5"}}).find("did you mean 'tunnel.profile.width'"),
            std::string::npos);
  EXPECT_NE(loadError("paths3.lua", body, {{"tunnel.profile.width", "wide"}}).find("expected a number"),
            std::string::npos);
}

TEST(ScenarioLoader, MatrixAxesNeedAParameterAndExclusionsNeedKnownValues) {
  const std::string head = std::string("param('wind', 0)\nparam('fan', 'off')\n") + kMinimal;
  const ScenarioDef d = loadScenario(tempFile("mx.lua", head + "matrix { wind = {0, 2.3}, fan = {'off', 'on'}, "
                                                               "exclude = { { wind = 0, fan = 'on' } } }\n"));
  ASSERT_EQ(d.matrix_exclude.size(), 1u);
  EXPECT_EQ(d.matrix_exclude[0].at("fan"), "on");
  EXPECT_NE(loadError("mx2.lua", head + "matrix { wnd = {0, 1} }\n").find("matrix.wnd: the scenario has no parameter"),
            std::string::npos);
  EXPECT_NE(loadError("mx3.lua", head + "matrix { wind = {0, 1}, exclude = { { wind = 5 } } }\n")
                .find("not one of the axis' values"),
            std::string::npos);
  EXPECT_NE(
      loadError("mx4.lua", head + "matrix { wind = {0, 1}, exclude = { { fan = 'on' } } }\n").find("no axis 'fan'"),
      std::string::npos);
}

TEST(ScenarioLoader, TemporalChecksAndStatesAreRead) {
  const ScenarioDef d = loadScenario(tempFile("temporal.lua", std::string(kMinimal) + R"(
expect { never(state "Land"), within(12, state "Hold"), battery_left():above(20),
         always(function(s) return s.z < 3 end, "low"), check("named", function() return true end) }
)"));
  ASSERT_GE(d.expects.size(), 5u);
  EXPECT_EQ(d.expects[0].temporal, Temporal::Never);
  EXPECT_EQ(d.expects[0].signal, Signal::State);
  EXPECT_EQ(d.expects[0].target, "Land");
  EXPECT_EQ(d.expects[1].temporal, Temporal::Within);
  EXPECT_EQ(d.expects[1].within_s, 12.0);
  EXPECT_EQ(d.expects[2].signal, Signal::BatteryLeftPct);
  EXPECT_EQ(d.expects[3].kind, ExpectDef::Kind::UserCheck);
  EXPECT_EQ(d.expects[3].name, "always(low)");
  EXPECT_EQ(d.expects[4].kind, ExpectDef::Kind::UserCheck);
  EXPECT_EQ(d.expects[4].temporal, Temporal::AtEnd);
  EXPECT_NE(loadError("st.lua", std::string(kMinimal) + "expect { eventually(state 'Inspektion') }\n")
                .find("did you mean 'Inspection'"),
            std::string::npos);
  EXPECT_NE(loadError("uc.lua", std::string(kMinimal) + "expect { always(function() return true end) }\n")
                .find("needs a name"),
            std::string::npos);
}

TEST(ScenarioLoader, TheWindTestKeysAreReadAndChecked) {
  const std::string head = std::string("param('wind', 0)\n") + R"(scenario { name = "w", duration = 10 }
drone { vehicle = vehicle("prototype_v1", { vio = { wander_m = 0.2, wander_time_s = 3, latency_s = 0.01 } }),
        start = {0, 0, 0} }
fan { at = {-2, 0, 1}, toward = {1, 0, 0}, speed = 2, turbulence_lateral = 0.5 }
mission { takeoff(1.0), hold { duration = 2, settle = 1 }, go_to { at = {1, 0, 1}, measure_drift = true }, land() }
)";
  const ScenarioDef d = loadScenario(
      tempFile("wt.lua", head + "mocap { rate = 120, noise = 0.001 }\nplot { view = 'side' }\n"
                                "matrix { wind = {0, 2}, table = { 'max_drift_m.x', 'intrinsic_drift_m' } }\n"));
  EXPECT_DOUBLE_EQ(d.world.drone.vehicle.vio_wander_m, 0.2);
  EXPECT_DOUBLE_EQ(d.world.drone.vehicle.vio_wander_time_s, 3.0);
  EXPECT_DOUBLE_EQ(d.world.drone.vehicle.vio_latency_s, 0.01);
  EXPECT_DOUBLE_EQ(d.world.fans.at(0).turbulence_lateral, 0.5);
  EXPECT_DOUBLE_EQ(d.mission.at(1).settle_s, 1.0);
  EXPECT_TRUE(d.mission.at(2).measure_drift);
  EXPECT_EQ(d.mocap.rate_hz, 120);
  EXPECT_DOUBLE_EQ(d.mocap.noise_m, 0.001);
  EXPECT_EQ(d.plot.view, "side");
  EXPECT_EQ(d.matrix_table, (std::vector<std::string>{"max_drift_m.x", "intrinsic_drift_m"}));
  EXPECT_NE(loadError("wt1.lua", head + "plot { view = 'sid' }\n").find("did you mean 'side'"), std::string::npos);
  EXPECT_NE(loadError("wt2.lua", head + "mocap { rate = 0 }\n").find("mocap.rate"), std::string::npos);
  // Table metric names are checked against the report format (tests/sim/report_test.cpp).
  EXPECT_NE(loadError("wt4.lua", std::string(kMinimal) +
                                     "fan { at = {0, 0, 1}, toward = {1, 0, 0}, speed = 1, turbulence_lateral = -1 }\n")
                .find("turbulence_lateral"),
            std::string::npos);
}

// A budget once spent is final: no pcall, xpcall, coroutine or caught-and-rethrown error
// lets the script go on, and the message still names the scenario's line. The time budget is
// set far out of reach, so only the instruction budget can end these (a loaded machine
// cannot change which).
TEST(ScenarioLoader, ABudgetSpentCannotBeCaught) {
  LuaBudget b;
  b.max_instructions = 5'000'000;
  b.max_cpu_s = 1e6;
  auto error = [&](const std::string& name, const std::string& body) {
    try {
      loadScenario(tempFile(name, std::string(kMinimal) + "local function spin() while true do end end\n" + body), {},
                   1, b);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  for (const auto& [name, body] : std::vector<std::pair<std::string, std::string>>{
           {"pcall_loop.lua", "while true do pcall(spin) end\n"},
           {"xpcall_loop.lua", "while true do xpcall(spin, function(e) return e end) end\n"},
           {"resume_loop.lua", "while true do coroutine.resume(coroutine.create(spin)) end\n"},
           {"close_loop.lua",
            "while true do local c = coroutine.create(spin) coroutine.resume(c) coroutine.close(c) end\n"},
           {"wrap_loop.lua", "while true do pcall(coroutine.wrap(spin)) end\n"},
           {"rethrow.lua", "local ok, e = pcall(spin)\nerror('caught: ' .. tostring(e))\n"},
           {"handler.lua", "xpcall(spin, function() while true do end end)\n"},
           {"in_index.lua",
            "local t = setmetatable({}, {__index = function() pcall(spin) return 1 end})\n"
            "for i = 1, 1e12 do local _ = t[i] end\n"}}) {
    const std::string e = error(name, body);
    // named where spin() ran out, line 4 of the scenario
    EXPECT_NE(e.find(name + ":4: instruction budget exceeded"), std::string::npos) << name << ": " << e;
  }
  // A finaliser would run where no budget can stop it.
  const std::string gc = error("gc.lua", "setmetatable({}, {__gc = spin})\n");
  EXPECT_NE(gc.find("gc.lua:5: finalisers (__gc) are not available"), std::string::npos) << gc;
}
