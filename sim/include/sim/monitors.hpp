#pragma once
// Ground-truth monitors: metrics of the run and the scenario's expectations. The autonomy
// never sees any of this.
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sim/mission.hpp"
#include "engine/world.hpp"
#include "scripting/scenario_def.hpp"

namespace adit {

struct ExpectationResult {
  std::string name;
  bool passed = false;
  std::string expected;
  std::string actual;
  // How far it was from failing, in the units of what it measures: positive when it held
  // with room to spare, zero or below when it failed (see docs/scenarios.md). For a
  // comparison, the value's margin to the threshold (at the end; for always the worst over
  // the run, for eventually and within the best); no_collision: the smallest clearance
  // (m); no_crash: the crash impulse less the hardest contact's (N s); returned_to_start:
  // the tolerance less the distance; a user check: the number it returned, if any. None
  // for state predicates, states_in_order and mission_completed, and when not measured.
  std::optional<double> robustness;
};

// Clearances are measured up to this distance: a wider one is reported as this.
inline constexpr double kClearanceCap_m = 0.5;

struct RunMetrics {
  int collisions = 0;
  std::optional<double> min_separation_to_people_m;
  // The drone's collision shape to anything a touch of which is a collision, every 10 ms,
  // at most kClearanceCap_m: measured when an expectation is no_collision().
  std::optional<double> min_clearance_m;
  std::vector<std::string> mission_states;
  double battery_used_pct = 0.0;
  std::optional<double> distance_from_start_at_land_m;
  // From the hold point over holds (after their settle time) and from the line of each
  // go_to{measure_drift = true}.
  std::optional<Eigen::Vector3d> max_drift_m;
  std::optional<double> intrinsic_drift_m;  // |y at landing - y at the start|, once landed
  double max_speed_mps = 0.0;
  std::optional<double> face_coverage;            // fraction of the dead-end face seen from within 3 m
  std::map<std::string, double> mapped_fraction;  // per judged prop: surface occupied in the final map
};

class Monitors {
 public:
  // view: the ground truth user checks see (needed when the scenario has any).
  explicit Monitors(const ScenarioDef& def, std::function<ScriptView()> view = {});
  void update(const World& world, const MissionExecutor& mission);
  // completed: the mission ran to its end.
  std::vector<ExpectationResult> finish(const World& world, const MissionExecutor& mission, bool completed);
  const RunMetrics& metrics() const { return m_; }
  void setFaceCoverage(double fraction) { m_.face_coverage = fraction; }
  void setMappedFraction(const std::string& prop, double fraction) { m_.mapped_fraction[prop] = fraction; }

 private:
  double signal(Signal s, const World& w) const;
  double signal(const ExpectDef& e, const World& w) const;
  ExpectationResult judgeTemporal(std::size_t i, const World& w, const MissionExecutor& mission) const;
  struct Eval {
    bool ok = false;
    double v = 0.0;
    std::string actual;  // user checks: what the function gave
    double margin = std::numeric_limits<double>::quiet_NaN();  // NaN: none
  };
  void track(std::size_t i, double margin);
  Eval evaluate(std::size_t i, const World& w, const MissionExecutor& m);
  std::function<ScriptView()> view_;
  double next_check_s_ = 0.0;            // user checks run every kScriptPollPeriod_s
  std::size_t states_seen_ = 0;          // mission states already looked at by state "Name"
  std::vector<std::string> new_states_;  // entered since the last update
  const ScenarioDef& def_;
  RunMetrics m_;
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero();
  double drift_xy_ = 0.0;
  bool held_ = false;
  std::vector<int> state_;       // per expectation: 0 undecided, 1 decided pass, -1 decided fail
  std::vector<double> witness_;  // value at the deciding moment (or worst so far)
  std::vector<double> when_;
  std::vector<std::string> actual_;  // user checks: actual at the deciding moment
  // The temporal operator's robustness so far (always, never: the smallest margin; eventually,
  // within: the largest), NaN while nothing was measured (a user check without a number).
  std::vector<double> margin_;
  bool clearance_wanted_ = false;
  // The clearance is sampled every 10 ms, but a sample is taken only when it could be below
  // the smallest so far: since the last one (last_clearance_m_) no point of the drone or of an
  // obstacle has moved further than travel_m_ (the speeds after each tick times its dt, as
  // the integrator moves them), so the minimum is the one every sample would give.
  double last_clearance_m_ = 0.0, travel_m_ = 0.0, reach_m_ = 0.0, obstacle_speed_mps_ = 0.0;
};

}  // namespace adit
