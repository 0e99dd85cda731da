#pragma once
// What a scenario file turns into: the world to build, the mission, what must hold, and the
// named parameters of this run. Plain data.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "autonomy/mapper_def.hpp"
#include "autonomy/planner_def.hpp"
#include "engine/sensors_def.hpp"
#include "engine/world_def.hpp"

namespace adit {

enum class StepKind { Takeoff, GoTo, Hold, Land, Autonomy };

struct MissionStepDef {
  StepKind kind = StepKind::Hold;
  double height_m = 1.0;                          // takeoff
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();  // goto
  double speed_mps = 0.5;                         // goto, takeoff, land
  double duration_s = 0.0;                        // hold
  double yaw_deg = std::numeric_limits<double>::quiet_NaN();  // NaN: keep the current heading
  double tolerance_m = 0.05;                      // goto/takeoff: arrival radius
  std::string behaviour;                          // autonomy: "tunnel_inspection"
};

enum class Signal {
  MaxDriftX, MaxDriftY, MaxDriftZ, MaxDriftXY,  // from the hold point, over all holds
  Collisions, SeparationToPeople, DistanceFromStart, BatteryUsedPct, Altitude, Speed, SimTime,
  FaceCoverage,   // fraction of the dead-end face seen by the depth camera from within 3 m
  MappedFraction  // fraction of a named prop's surface occupied in the final onboard map
};
enum class CompareOp { Less, LessEq, Greater, GreaterEq };
enum class Temporal { AtEnd, Always, Eventually };

struct ExpectDef {
  enum class Kind { NoCollision, Predicate, ReturnedToStart, MissionCompleted, StatesInOrder };
  Kind kind = Kind::Predicate;
  std::string name;     // as written, for the report
  std::string where;    // file:line of the expect block
  Signal signal = Signal::SimTime;
  std::string target;  // mapped_fraction: the prop's name
  CompareOp op = CompareOp::Less;
  double threshold = 0.0;
  Temporal temporal = Temporal::AtEnd;
  double tolerance_m = 0.5;  // returned_to_start
  std::vector<std::string> states;  // states_in_order: entered in this order (others may come between)
};

enum class ControllerState { Truth, Estimator };  // what the flight controller flies on

struct ScenarioDef {
  std::string name;
  std::string file;
  std::string description;
  double duration_s = 60.0;
  WorldDef world;
  SensorsDef sensors;
  autonomy::MapperDef mapping;
  autonomy::PlannerDef planner;
  autonomy::TrackerDef tracker;
  std::vector<MissionStepDef> mission;
  std::vector<ExpectDef> expects;
  ControllerState controller_state = ControllerState::Truth;
  std::vector<std::pair<std::string, std::string>> parameters;  // every param() and --set of this run
  std::map<std::string, std::vector<std::string>> matrix;       // axes, for `adit matrix`
};

using Overrides = std::vector<std::pair<std::string, std::string>>;

// Runs the scenario file in a fresh, sandboxed Lua state; distributions in it are sampled
// from `seed`. Throws InputError whose message starts with file:line for anything wrong in
// the scenario or the assets it names.
ScenarioDef loadScenario(const std::string& path, const Overrides& overrides = {}, std::uint64_t seed = 1);

// Where vehicles and meshes are looked up: $ADIT_ASSETS, else the source tree's assets/.
std::string assetsDir();

}  // namespace adit
