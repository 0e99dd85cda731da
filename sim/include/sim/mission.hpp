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

#include "autonomy/companion.hpp"
#include "autonomy/state_estimate.hpp"
#include "scripting/scenario_def.hpp"
#include "scripting/script.hpp"

namespace adit {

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
  // What the companion computer answered at the latest exchange. Its setpoint and commands
  // are flown only while an autonomy step runs (PX4: in OFFBOARD); its states are logged.
  void offboard(const autonomy::CompanionOutput& out);
  // An autonomy step runs: the companion is in control.
  bool autonomyActive() const { return cur_ != nullptr && cur_->kind == StepKind::Autonomy; }
  // When the current autonomy step started (-1: none yet), and when the companion said it
  // was finished (-1: not yet).
  double autonomyStarted_s() const { return autonomy_t0_; }
  double autonomyFinished_s() const { return autonomy_t1_; }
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
  std::function<void(const MissionStepDef&, const Eigen::Vector3d&)> check_;
  // The companion during an autonomy step: its latest setpoint, a command not yet carried
  // out, whether it is done, its current state (interned: currentStateName() is kept per
  // trajectory row).
  std::optional<autonomy::Setpoint> offboard_sp_;
  autonomy::VehicleCommand command_ = autonomy::VehicleCommand::None;
  bool companion_landing_ = false, companion_finished_ = false;
  const char* companion_state_ = nullptr;
  double autonomy_t0_ = -1.0, autonomy_t1_ = -1.0, land_t0_ = 0.0;
};

const char* stepName(StepKind k);
// A state name with static storage (a bounded process-wide table).
const char* internStateName(const std::string& name);

}  // namespace adit
