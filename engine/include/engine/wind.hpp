#pragma once
// Ventilation fans as axisymmetric round jets plus seeded turbulence. The air velocity at a
// point is the sum over all fans.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "engine/rng.hpp"

namespace adit {

struct FanDef {
  std::string name = "fan";
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();     // outlet centre
  Eigen::Vector3d dir_W = Eigen::Vector3d::UnitX();  // blowing direction
  double speed_mps = 2.3;                            // centreline speed at ref_distance_m from the outlet
  double ref_distance_m = 2.0;
  double outlet_radius_m = 0.3;
  double spread_rate = 0.094;          // jet half-velocity radius grows by this per metre
  double turbulence_intensity = 0.10;  // rms of the fluctuation / local mean speed
  double turbulence_time_s = 0.4;      // correlation time of the fluctuation
  double turbulence_lateral = 1.0;     // rms across the jet / rms along it
  double on_at_s = 0.0;                // +inf: off until an event switches it on
};
// Throws InputError naming `path` ("fan[2]") and the key for a fan that cannot blow.
void validateFan(const FanDef& f, const std::string& path);

// Distance of the jet's virtual origin behind the outlet.
double jetVirtualOrigin(const FanDef& f);
// speed_mps: the fan's speed now (its FanState), by default the defined one.
double jetCentrelineSpeed(const FanDef& f, double axial_m, double speed_mps);
inline double jetCentrelineSpeed(const FanDef& f, double axial_m) {
  return jetCentrelineSpeed(f, axial_m, f.speed_mps);
}
// Mean (time-averaged) air velocity of one fan at p.
Eigen::Vector3d fanMeanVelocity(const FanDef& f, const Eigen::Vector3d& p_W, double speed_mps);
inline Eigen::Vector3d fanMeanVelocity(const FanDef& f, const Eigen::Vector3d& p_W) {
  return fanMeanVelocity(f, p_W, f.speed_mps);
}

// What changes of a fan during a run; its FanDef does not.
struct FanState {
  double on_at_s;    // moved by on/off events
  double speed_mps;  // changed by fan_on(name, speed)
  bool on = false;
  Eigen::Vector3d gust = Eigen::Vector3d::Zero();  // unit-variance Ornstein-Uhlenbeck state
  Rng rng;
};

class WindField {
 public:
  // wind_seed: the run's Stream::Wind seed; fan i draws from its child i.
  WindField(std::vector<FanDef> fans, std::uint64_t wind_seed);  // validates each fan
  void step(double t_s, double dt);                              // advances the turbulence
  Eigen::Vector3d airVelocity(const Eigen::Vector3d& p_W) const;
  const std::vector<FanDef>& fans() const { return fans_; }  // as defined
  const FanState& state(std::size_t i) const { return state_[i]; }
  // Scenario events: switch fan i on or off from time t, or change its speed.
  void switchFan(std::size_t i, bool on, double t_s) {
    state_[i].on_at_s = on ? t_s : std::numeric_limits<double>::infinity();
  }
  void setFanSpeed(std::size_t i, double speed_mps);

 private:
  const std::vector<FanDef> fans_;
  std::vector<FanState> state_;
};

}  // namespace adit
