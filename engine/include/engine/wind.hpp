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
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();        // outlet centre
  Eigen::Vector3d dir_W = Eigen::Vector3d::UnitX();      // blowing direction
  double speed_mps = 2.3;          // centreline speed at ref_distance_m from the outlet
  double ref_distance_m = 2.0;
  double outlet_radius_m = 0.3;
  double spread_rate = 0.094;      // jet half-velocity radius grows by this per metre
  double turbulence_intensity = 0.10;  // rms of the fluctuation / local mean speed
  double turbulence_time_s = 0.4;      // correlation time of the fluctuation
  double turbulence_lateral = 1.0;     // rms across the jet / rms along it
  double on_at_s = 0.0;
};

// Distance of the jet's virtual origin behind the outlet.
double jetVirtualOrigin(const FanDef& f);
double jetCentrelineSpeed(const FanDef& f, double axial_m);
// Mean (time-averaged) air velocity of one fan at p.
Eigen::Vector3d fanMeanVelocity(const FanDef& f, const Eigen::Vector3d& p_W);

class WindField {
 public:
  // wind_seed: the run's Stream::Wind seed; fan i draws from its child i.
  WindField(std::vector<FanDef> fans, std::uint64_t wind_seed);
  void step(double t_s, double dt);  // advances the turbulence
  Eigen::Vector3d airVelocity(const Eigen::Vector3d& p_W) const;
  const std::vector<FanDef>& fans() const { return fans_; }
  // Scenario events: switch fan i on or off from time t, or change its speed.
  void switchFan(std::size_t i, bool on, double t_s) { fans_[i].on_at_s = on ? t_s : std::numeric_limits<double>::infinity(); }
  void setFanSpeed(std::size_t i, double speed_mps) { fans_[i].speed_mps = speed_mps; }

 private:
  std::vector<FanDef> fans_;
  std::vector<Eigen::Vector3d> gust_;  // unit-variance Ornstein-Uhlenbeck state per fan
  std::vector<bool> on_;
  std::vector<Rng> rng_;
};

}  // namespace adit
