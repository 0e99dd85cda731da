#pragma once
// The scenario's Lua state during a run: the mission as the scenario wrote it (steps,
// sequence, parallel, functions that wait), its world events (at, when) and its user checks.
// The simulation ticks it over simulated time; it hands out one vehicle step at a time and
// world events, and never sees the autonomy. Errors in scenario code (and the Lua budgets)
// surface as InputError naming file:line.
#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scripting/budget.hpp"
#include "scripting/scenario_def.hpp"

namespace adit {

// Ground truth as the scenario's functions see it (truth(), conditions, user checks).
struct ScriptView {
  double t_s = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero(), v_W = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;
  double battery_left_pct = 100.0;
  double separation_m = std::numeric_limits<double>::infinity();  // to the nearest person
  int collisions = 0;
  std::string state;  // mission step or planner state
  bool landed = false;
  double distance_from_start_m = 0.0;  // horizontal
  double altitude_m = 0.0;             // above the start
};

struct WorldEvent {
  enum class Kind { Start, Stop, Fan };
  Kind kind = Kind::Start;
  std::string name;
  bool on = true;                                               // fan
  double speed_mps = std::numeric_limits<double>::quiet_NaN();  // fan: NaN keeps the speed
};

struct ScriptTick {
  int start_step = -1;    // index of a vehicle step to fly from now (-1: none)
  bool finished = false;  // the mission (not the events) has run to its end
  std::vector<WorldEvent> events;
};

struct ScriptState;  // the Lua state and what the loader left in it (scenario_loader.cpp)

class ScenarioScript {
 public:
  // reload makes the same state afresh (the scenario file loaded again with the same seed,
  // overrides and draw), for runs after the first.
  ScenarioScript(std::unique_ptr<ScriptState> s, std::function<std::unique_ptr<ScriptState>()> reload);
  ~ScenarioScript();
  ScenarioScript(const ScenarioScript&) = delete;
  ScenarioScript& operator=(const ScenarioScript&) = delete;

  const MissionStepDef& step(int i) const;
  // Starts the mission with a fresh budget. A script that has run before is reloaded from its
  // file first, so every run starts from the same state.
  void begin();
  // Whether tick() has anything to do at t: a wake-up time passed, a condition to poll
  // (every 10 ms of simulated time) or the vehicle step just finished.
  bool due(double t_s, bool step_done) const;
  ScriptTick tick(const ScriptView& v, bool step_done);
  // A user check: passed, what to show as the actual value ("" if the check gave none) and
  // the number it gave, if it gave one (its robustness).
  struct Checked {
    bool ok = false;
    std::string actual;
    std::optional<double> number;
  };
  Checked check(int index, const ScriptView& v);

 private:
  std::unique_ptr<ScriptState> s_;
  std::function<std::unique_ptr<ScriptState>()> reload_;
  bool used_ = false;
  double wake_ = 0.0, last_poll_ = -1.0;
  bool poll_ = false;
};

constexpr double kScriptPollPeriod_s = 0.01;

}  // namespace adit
