#pragma once
// adit's own companion-computer stack: the people tracker, the mapper and the
// tunnel-inspection planner behind the companion boundary (autonomy/companion.hpp). The run
// harness drives it in-process; `adit-onboard` drives the same class over the wire protocol,
// so both fly the same run bit for bit.
#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "autonomy/companion.hpp"
#include "autonomy/inspection_planner.hpp"
#include "autonomy/mapper.hpp"
#include "autonomy/people_tracker.hpp"

namespace adit::autonomy {

struct OnboardDef {
  bool plan = true;   // run the planner (an autonomy step), else map only
  int rate_hz = 100;  // exchanges per second: PX4's position loop rate, as MAVROS streams
  PlannerDef planner;
  MapperDef mapping;
  TrackerDef tracker;
};

// The settings as named numbers ("planner.cruise_speed_mps", "mapping.every_nth_frame", ...)
// for the hello, and back. One table makes both, so nothing is lost on the way.
std::vector<std::pair<std::string, double>> onboardParameters(const OnboardDef& d);
// Throws InputError naming an unknown parameter or a value its Def refuses.
OnboardDef onboardDefFrom(const std::vector<std::pair<std::string, double>>& parameters);

struct OnboardTimes {
  double map_s = 0.0;      // wall time inserting depth frames
  double planner_s = 0.0;  // wall time in the planner and the tracker
};

class OnboardStack {
 public:
  // Throws InputError when the configuration's parameters do not make an OnboardDef.
  explicit OnboardStack(const CompanionConfig& config);
  ~OnboardStack();
  ClientHello hello() const;
  // One exchange: consumes the samples in time order, then steps the planner.
  CompanionOutput exchange(const CompanionInput& in);

  const OnboardDef& def() const { return def_; }
  const Mapper* mapper() const { return mapper_.get(); }
  const InspectionPlanner* planner() const { return planner_.get(); }
  const PeopleTracker& tracker() const { return tracker_; }
  const OnboardTimes& times() const { return times_; }
  bool begun() const { return begun_; }  // the planner has been in control

 private:
  void depth(const StampedDepth& d, bool armed);
  OnboardDef def_;
  Eigen::Vector3d home_W_;
  Eigen::Vector3d body_half_;
  std::unique_ptr<Mapper> mapper_;
  PeopleTracker tracker_;
  std::unique_ptr<InspectionPlanner> planner_;
  std::vector<Eigen::Vector3d> people_W_;
  bool begun_ = false;
  std::size_t states_sent_ = 0;
  OnboardTimes times_;
};

}  // namespace adit::autonomy
