#include "engine/wind.hpp"

#include <algorithm>
#include <cmath>

namespace adit {

double jetVirtualOrigin(const FanDef& f) { return f.outlet_radius_m / f.spread_rate; }

double jetCentrelineSpeed(const FanDef& f, double axial_m) {
  if (axial_m < 0.0) return 0.0;  // behind the fan
  // Far-field round jet: centreline speed ~ 1 / (distance from the virtual origin).
  const double x0 = jetVirtualOrigin(f);
  return f.speed_mps * (f.ref_distance_m + x0) / (axial_m + x0);
}

Eigen::Vector3d fanMeanVelocity(const FanDef& f, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d d = f.dir_W.normalized();
  const Eigen::Vector3d r_vec = p_W - f.p_W;
  const double s = r_vec.dot(d);
  if (s < 0.0) return Eigen::Vector3d::Zero();
  const double r = (r_vec - s * d).norm();
  // Gaussian radial profile, half speed at r_half = spread_rate * (s + x0).
  const double r_half = f.spread_rate * (s + jetVirtualOrigin(f));
  const double u = jetCentrelineSpeed(f, s) * std::exp(-0.6931471805599453 * (r / r_half) * (r / r_half));
  return u * d;
}

WindField::WindField(std::vector<FanDef> fans, std::uint64_t wind_seed)
    : fans_(std::move(fans)), gust_(fans_.size(), Eigen::Vector3d::Zero()), on_(fans_.size(), false) {
  for (std::size_t i = 0; i < fans_.size(); ++i) {  // each fan its own stream: adding one shifts no other
    rng_.push_back(Rng::stream(wind_seed, i));
    gust_[i] = Eigen::Vector3d(rng_[i].normal(), rng_[i].normal(), rng_[i].normal());
  }
}

void WindField::step(double t_s, double dt) {
  for (std::size_t i = 0; i < fans_.size(); ++i) {
    on_[i] = t_s >= fans_[i].on_at_s;
    // Exact discretisation of a unit-variance Ornstein-Uhlenbeck process.
    const double a = std::exp(-dt / fans_[i].turbulence_time_s);
    const double b = std::sqrt(1.0 - a * a);
    for (int k = 0; k < 3; ++k) gust_[i][k] = a * gust_[i][k] + b * rng_[i].normal();
  }
}

Eigen::Vector3d WindField::airVelocity(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < fans_.size(); ++i) {
    if (!on_[i]) continue;
    const Eigen::Vector3d mean = fanMeanVelocity(fans_[i], p_W);
    Eigen::Vector3d g = gust_[i];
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
