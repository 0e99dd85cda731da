#pragma once
// Runs the scenario's mission over simulated time and turns its vehicle steps into setpoints
// for the flight controller. The steps come from a plain list or from the scenario's script
// (sequence, parallel, mission functions that wait, world events); the vehicle flies one
// step at a time. The steps themselves fly on the onboard estimate, as a ground station
// would; only the script's conditions and truth() see ground truth.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/state_estimate.hpp"
#include "scripting/scenario_def.hpp"
#include "scripting/script.hpp"

namespace adit {

// What an `autonomy "..."` step drives: the onboard planner, wired by the simulation.
struct AutonomyLink {
  std::function<void(double t_s, const autonomy::StateEstimate& x, const Eigen::Vector3d& start_W)> begin;
  std::function<autonomy::Setpoint(double t_s, const autonomy::StateEstimate& x)> update;
  std::function<bool()> finished;
  // The planner's states, in the order entered.
  std::function<std::size_t()> state_count;
  std::function<const char*(std::size_t)> state_name;
};

// Where the steps come from.
class StepSource {
 public:
  virtual ~StepSource() = default;
  virtual void begin() {}
  virtual bool due(double t_s, bool step_done) const = 0;
  virtual ScriptTick tick(double t_s, bool step_done) = 0;
  virtual const MissionStepDef& step(int i) const = 0;
};

class MissionExecutor {
 public:
  // The steps in order, one after the other.
  MissionExecutor(std::vector<MissionStepDef> steps, const Eigen::Vector3d& ground_start_W, double start_yaw_rad);
  // The scenario's script: view() is the ground truth its functions see, apply() carries
  // out its world events.
  MissionExecutor(ScenarioScript& script, std::function<ScriptView()> view,
                  std::function<void(const WorldEvent&)> apply, const Eigen::Vector3d& ground_start_W,
                  double start_yaw_rad);
  // Required before the mission runs an autonomy step.
  void attach(AutonomyLink link) { link_ = std::move(link); }
  // Called as each step starts, with where the setpoint is; may throw InputError (a go_to
  // through a wall, say).
  void setStepCheck(std::function<void(const MissionStepDef&, const Eigen::Vector3d& from_W)> f) {
    check_ = std::move(f);
  }
  // Throws InputError when the scenario's script fails (its message names file:line).
  autonomy::Setpoint update(double t_s, const autonomy::StateEstimate& x);
  bool done() const { return done_; }
  bool landed() const { return landed_; }
  // Where drift is measured from now, if anywhere: the hold point of a hold (after its
  // settle time), or the closest point of a go_to{measure_drift = true} line to p_W.
  std::optional<Eigen::Vector3d> driftReference(const Eigen::Vector3d& p_W) const;
  const std::vector<std::string>& statesEntered() const { return states_; }
  std::string currentState() const;
  const char* currentStateName() const;  // static storage: safe to keep per trajectory row

 private:
  void start(const MissionStepDef& s, double t_s, const autonomy::StateEstimate& x);
  bool fly(double t_s, const autonomy::StateEstimate& x);  // true when the current step has finished
  bool flyTakeoff(const MissionStepDef& s, double t_s, double dt, const autonomy::StateEstimate& x);
  bool flyAutonomy(double t_s, const autonomy::StateEstimate& x);
  bool flyLand(const MissionStepDef& s, double t_s, double dt, const autonomy::StateEstimate& x);
  std::unique_ptr<StepSource> source_;
  Eigen::Vector3d ground_start_W_;
  const MissionStepDef* cur_ = nullptr;
  bool begun_ = false, done_ = false, unreported_done_ = false;
  bool holding_ = false;
  bool landed_ = false;
  double t0_ = 0.0, still_since_ = -1.0, climbed_at_ = -1.0;
  double yaw0_ = 0.0;  // yaw setpoint when a yaw step started
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();
  autonomy::Setpoint sp_;
  std::vector<std::string> states_;
  AutonomyLink link_;
  std::function<void(const MissionStepDef&, const Eigen::Vector3d&)> check_;
  std::size_t planner_states_ = 0;  // how many of the planner's states are in states_
};

const char* stepName(StepKind k);

}  // namespace adit
