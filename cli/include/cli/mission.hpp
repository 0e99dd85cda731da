#pragma once
// Runs the scenario's mission steps over simulated time and turns them into setpoints for
// the flight controller. It sees only the onboard estimate, as a ground station would.
#include <functional>
#include <string>
#include <vector>

#include "autonomy/state_estimate.hpp"
#include "scripting/scenario_def.hpp"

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

class MissionExecutor {
 public:
  MissionExecutor(std::vector<MissionStepDef> steps, const Eigen::Vector3d& ground_start_W, double start_yaw_rad);
  // Required before the mission runs an autonomy step.
  void attach(AutonomyLink link) { link_ = std::move(link); }
  autonomy::Setpoint update(double t_s, const autonomy::StateEstimate& x);
  bool done() const { return index_ >= steps_.size(); }
  bool landed() const { return landed_; }
  bool holding() const { return !done() && steps_[index_].kind == StepKind::Hold && holding_; }
  const Eigen::Vector3d& holdPoint() const { return sp_.p_WB; }
  const std::vector<std::string>& statesEntered() const { return states_; }
  std::string currentState() const;
  const char* currentStateName() const;  // static storage: safe to keep per trajectory row

 private:
  void enter(double t_s, const autonomy::StateEstimate& x);
  std::vector<MissionStepDef> steps_;
  Eigen::Vector3d ground_start_W_;
  std::size_t index_ = 0;
  bool entered_ = false;
  bool holding_ = false;
  bool landed_ = false;
  double t0_ = 0.0, still_since_ = -1.0;
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();
  autonomy::Setpoint sp_;
  std::vector<std::string> states_;
  AutonomyLink link_;
  std::size_t planner_states_ = 0;  // how many of the planner's states are in states_
};

const char* stepName(StepKind k);

}  // namespace adit
