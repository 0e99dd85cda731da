#include "engine/wind.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/errors.hpp"

namespace adit {

double jetVirtualOrigin(const FanDef& f) { return f.outlet_radius_m / f.spread_rate; }

void validateFan(const FanDef& f, const std::string& path) {
  auto bad = [&](const char* key, const std::string& what) { throw InputError(path + "." + key + ": " + what); };
  if (!f.p_W.allFinite()) bad("at", "must be finite");
  if (!f.dir_W.allFinite() || f.dir_W.norm() < 1e-9) bad("toward", "the direction must not be zero");
  if (!(f.speed_mps >= 0) || !std::isfinite(f.speed_mps)) bad("speed", "must be >= 0");
  if (!(f.ref_distance_m > 0) || !std::isfinite(f.ref_distance_m)) bad("ref_distance", "must be > 0");
  if (!(f.outlet_radius_m > 0) || !std::isfinite(f.outlet_radius_m)) bad("radius", "must be > 0");
  if (!(f.spread_rate > 0) || !std::isfinite(f.spread_rate)) bad("spread", "must be > 0");
  if (!(f.turbulence_intensity >= 0) || !std::isfinite(f.turbulence_intensity)) bad("turbulence", "must be >= 0");
  if (!(f.turbulence_time_s > 0) || !std::isfinite(f.turbulence_time_s)) bad("turbulence_time", "must be > 0");
  if (!(f.turbulence_lateral >= 0 && f.turbulence_lateral <= 2))
    bad("turbulence_lateral", "expected a ratio in [0, 2]");
  if (std::isnan(f.on_at_s)) bad("on_at", "must be a time");
}

double jetCentrelineSpeed(const FanDef& f, double axial_m, double speed_mps) {
  if (axial_m < 0.0) return 0.0;  // behind the fan
  // Far-field round jet: centreline speed ~ 1 / (distance from the virtual origin).
  const double x0 = jetVirtualOrigin(f);
  return speed_mps * (f.ref_distance_m + x0) / (axial_m + x0);
}

Eigen::Vector3d fanMeanVelocity(const FanDef& f, const Eigen::Vector3d& p_W, double speed_mps) {
  const Eigen::Vector3d d = f.dir_W.normalized();
  const Eigen::Vector3d r_vec = p_W - f.p_W;
  const double s = r_vec.dot(d);
  if (s < 0.0) return Eigen::Vector3d::Zero();
  const double r = (r_vec - s * d).norm();
  // Gaussian radial profile, half speed at r_half = spread_rate * (s + x0).
  const double r_half = f.spread_rate * (s + jetVirtualOrigin(f));
  const double u = jetCentrelineSpeed(f, s, speed_mps) * std::exp(-0.6931471805599453 * (r / r_half) * (r / r_half));
  return u * d;
}

WindField::WindField(std::vector<FanDef> fans, std::uint64_t wind_seed) : fans_(std::move(fans)) {
  for (std::size_t i = 0; i < fans_.size(); ++i) {
    validateFan(fans_[i], "fan[" + std::to_string(i + 1) + "]");
    // Each fan its own stream: adding one shifts no other.
    FanState s{fans_[i].on_at_s, fans_[i].speed_mps, false, Eigen::Vector3d::Zero(), Rng::stream(wind_seed, i)};
    s.gust = Eigen::Vector3d(s.rng.normal(), s.rng.normal(), s.rng.normal());
    state_.push_back(std::move(s));
  }
}

void WindField::setFanSpeed(std::size_t i, double speed_mps) {
  if (!(speed_mps >= 0) || !std::isfinite(speed_mps))
    throw InputError(fans_[i].name + ": a fan speed must be >= 0, got " + std::to_string(speed_mps));
  state_[i].speed_mps = speed_mps;
}

void WindField::step(double t_s, double dt) {
  for (std::size_t i = 0; i < fans_.size(); ++i) {
    FanState& s = state_[i];
    s.on = t_s >= s.on_at_s;
    // Exact discretisation of a unit-variance Ornstein-Uhlenbeck process.
    const double a = std::exp(-dt / fans_[i].turbulence_time_s);
    const double b = std::sqrt(1.0 - a * a);
    for (int k = 0; k < 3; ++k) s.gust[k] = a * s.gust[k] + b * s.rng.normal();
  }
}

Eigen::Vector3d WindField::airVelocity(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < fans_.size(); ++i) {
    const FanState& s = state_[i];
    if (!s.on) continue;
    const Eigen::Vector3d mean = fanMeanVelocity(fans_[i], p_W, s.speed_mps);
    Eigen::Vector3d g = s.gust;
    if (fans_[i].turbulence_lateral != 1.0) {  // scale the part across the jet
      const Eigen::Vector3d d = fans_[i].dir_W.normalized();
      const Eigen::Vector3d along = g.dot(d) * d;
      g = along + fans_[i].turbulence_lateral * (g - along);
    }
    v += mean + fans_[i].turbulence_intensity * mean.norm() * g;
  }
  return v;
}

}  // namespace adit
