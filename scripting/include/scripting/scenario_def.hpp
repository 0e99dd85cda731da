#pragma once
// What a scenario file turns into: the world to build, the mission, what must hold, and the
// named parameters of this run. Plain data.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "autonomy/mapper_def.hpp"
#include "autonomy/planner_def.hpp"
#include "engine/sensors_def.hpp"
#include "engine/world_def.hpp"
#include "scripting/proposal.hpp"

namespace adit {

enum class StepKind { Takeoff, GoTo, Hold, Land, Autonomy, Yaw, LookAround };

// An external companion computer (docs/external-autonomy.md): `autonomy { command = {...} }`.
struct CompanionDef {
  std::vector<std::string> command;  // the program and its arguments, run in the scenario's folder
  double timeout_s = 10.0;           // wall time the client may take to answer; 0: no limit
  std::string transport = "unix";    // "unix" (a Unix domain socket) or "tcp" (localhost)
  std::vector<std::pair<std::string, double>> parameters;  // handed to the client in the hello
  bool ground_truth = false;  // steps carry the true state (evaluation clients; the report says so)
  bool operator==(const CompanionDef& o) const {
    return command == o.command && timeout_s == o.timeout_s && transport == o.transport &&
           parameters == o.parameters && ground_truth == o.ground_truth;
  }
};

struct MissionStepDef {
  StepKind kind = StepKind::Hold;
  double height_m = 1.0;                                      // takeoff
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();         // goto
  double speed_mps = 0.5;                                     // goto, takeoff, land
  double duration_s = 0.0;                                    // hold
  double settle_s = 0.0;                                      // hold: time first allowed to settle, not measured
  bool measure_drift = false;                                 // go_to: drift from the straight line counts in max_drift
  double yaw_deg = std::numeric_limits<double>::quiet_NaN();  // NaN: keep the current heading
  double tolerance_m = 0.05;                                  // goto/takeoff: arrival radius
  std::string behaviour;                                      // autonomy: "tunnel_inspection", or "client"
  CompanionDef companion;                                     // autonomy { command = ... }: the client
  double yaw_rate_degps = 30.0;                               // yaw, look_around
  bool through_walls = false;  // go_to, takeoff: fly it even if the line hits a wall (crash tests)
  std::string where;           // file:line where the step was made
};

enum class Signal {
  MaxDriftX,
  MaxDriftY,
  MaxDriftZ,
  MaxDriftXY,  // from the hold point, over all holds
  Collisions,
  SeparationToPeople,
  DistanceFromStart,
  BatteryUsedPct,
  Altitude,
  Speed,
  SimTime,
  FaceCoverage,    // fraction of the dead-end face seen by the depth camera from within 3 m
  MappedFraction,  // fraction of a named prop's surface occupied in the final onboard map
  BatteryLeftPct,  // state of charge, percent
  IntrinsicDrift,  // |y of the landing point - y of the start|, once landed (the straight wind test)
  State            // 1 while the mission (or planner) is in the named state, else 0
};
enum class CompareOp { Less, LessEq, Greater, GreaterEq };
enum class Temporal { AtEnd, Always, Eventually, Never, Within };

struct ExpectDef {
  enum class Kind { NoCollision, NoCrash, Predicate, ReturnedToStart, MissionCompleted, StatesInOrder, UserCheck };
  Kind kind = Kind::Predicate;
  std::string name;   // as written, for the report
  std::string where;  // file:line of the expect block
  Signal signal = Signal::SimTime;
  std::string target;  // mapped_fraction: the prop's name
  CompareOp op = CompareOp::Less;
  double threshold = 0.0;
  Temporal temporal = Temporal::AtEnd;
  double tolerance_m = 0.5;         // returned_to_start
  std::vector<std::string> states;  // states_in_order: entered in this order (others may come between)
  double within_s = 0.0;            // within(t, ...): must hold by this sim time
  int check = -1;                   // user check: index of the Lua function in the scenario's script
};

class ScenarioScript;  // the scenario's Lua state, kept for the mission's functions and user checks

enum class ControllerState { Truth, Estimator };  // what the flight controller flies on

// Ground truth recorded as a motion-capture system would: at rate_hz (0: off), with white
// position noise; written to mocap.csv.
struct MocapDef {
  int rate_hz = 0;
  double noise_m = 0.0;
};

// How `--plot` draws the trajectory: "top" (x-y) or "side" (x-z).
struct PlotDef {
  std::string view = "top";
};

struct ScenarioDef {
  std::string name;
  std::string file;
  std::string description;
  // Every file the scenario read: itself, then the modules it required, vehicle files and
  // meshes, in the order read (a sweep records their digests to notice an edit).
  std::vector<std::string> inputs;
  double duration_s = 60.0;  // at most kMaxDuration_s
  // Two hours of simulated flight: eight batteries' worth (about 15 min each). It bounds the
  // trajectory, mocap and contact logs a run keeps in memory.
  static constexpr double kMaxDuration_s = 7200.0;
  double near_miss_m = 1.0;  // a sweep counts a run as a near miss below this separation to people
  WorldDef world;
  SensorsDef sensors;
  autonomy::MapperDef mapping;
  autonomy::PlannerDef planner;
  autonomy::TrackerDef tracker;
  std::vector<MissionStepDef> mission;  // every step the scenario made while loading
  // Indices into `mission` of the vehicle steps the mission flies first, in order, while
  // where they go is fixed at load time (up to a function, a parallel, an autonomy step or a
  // landing): `adit check` and the run's start test their lines against the world.
  std::vector<int> mission_opening;
  std::vector<ExpectDef> expects;
  ControllerState controller_state = ControllerState::Truth;
  std::vector<std::pair<std::string, std::string>> parameters;     // every param() and --set of this run
  std::map<std::string, std::vector<std::string>> matrix;          // axes, for `adit matrix`
  std::vector<std::map<std::string, std::string>> matrix_exclude;  // combinations left out
  std::vector<std::string> matrix_table;  // metrics `adit matrix` tabulates (paths: sim/report.hpp)
  MocapDef mocap;
  PlotDef plot;
  // file:line where each world item was declared ("drone", "person[2]", "matrix", ...), so
  // errors found while building the world can name the line.
  std::map<std::string, std::string> where_of;
  int draws = 1;  // how many samplings it took to satisfy the scenario's require()s
  // Each value the load drew, in order, with its densities (scripting/proposal.hpp), and
  // what they were drawn from when not their own distributions (adit run --proposal).
  std::vector<DrawRecord> draw_records;
  std::shared_ptr<const Proposal> proposal;
  // A require() was evaluated: the draw is conditioned on an event of unknown probability,
  // so no likelihood ratio of it is exact.
  bool conditioned = false;
  // The mission as the scenario wrote it (sequence, parallel, functions, events), run by the
  // scenario's own Lua state; shared so copies of the definition run the same script.
  std::shared_ptr<ScenarioScript> script;
};

using Overrides = std::vector<std::pair<std::string, std::string>>;

// Runs the scenario file in a fresh, sandboxed Lua state; distributions in it are sampled
// from `seed`. Throws InputError whose message starts with file:line for anything wrong in
// the scenario or the assets it names.
struct LuaBudget;
ScenarioDef loadScenario(const std::string& path, const Overrides& overrides = {}, std::uint64_t seed = 1);
ScenarioDef loadScenario(const std::string& path, const Overrides& overrides, std::uint64_t seed,
                         const LuaBudget& budget, std::shared_ptr<const Proposal> proposal = nullptr);

// msg prefixed with "file:line: " of the world item it starts with (or "file: ").
std::string withLocation(const ScenarioDef& def, const std::string& msg);

// Where vehicles and meshes are looked up: $ADIT_ASSETS, else the source tree's assets/.
std::string assetsDir();

}  // namespace adit
