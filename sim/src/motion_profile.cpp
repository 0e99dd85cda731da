#include "sim/motion_profile.hpp"

#include <algorithm>
#include <cmath>

namespace adit {
namespace {

// The time to reach speed v from rest and back to zero acceleration, and the jerk phase
// within it, for acceleration a and jerk j.
struct Ramp {
  double t_jerk_s, t_const_s;
};
Ramp rampTo(double v, double a, double j) {
  if (v * j < a * a) return {std::sqrt(v / j), 0.0};  // the acceleration never reaches a
  return {a / j, v / a - a / j};
}
// The distance covered while ramping from rest to v (the ramp is symmetric: mean speed v/2).
double rampDistance(double v, const Ramp& r) { return 0.5 * v * (2.0 * r.t_jerk_s + r.t_const_s); }

}  // namespace

MotionProfile::MotionProfile(double len_m, const MotionLimits& l) : len_m_(std::max(0.0, len_m)) {
  if (len_m_ <= 0.0) return;
  const double a = l.a_mps2, j = l.j_mps3;
  double v = l.v_mps;
  if (2.0 * rampDistance(v, rampTo(v, a, j)) > len_m_) {
    // Too short to cruise: the peak speed whose two ramps are the whole line.
    v = 0.5 * a * (-a / j + std::sqrt((a / j) * (a / j) + 4.0 * len_m_ / a));  // reaches a
    if (v * j < a * a) v = std::cbrt(len_m_ * len_m_ * j / 4.0);               // never reaches a
  }
  v_peak_mps_ = v;
  const Ramp r = rampTo(v, a, j);
  const double cruise = std::max(0.0, (len_m_ - 2.0 * rampDistance(v, r)) / v);
  phases_ = {Phase{r.t_jerk_s, j},  Phase{r.t_const_s, 0.0}, Phase{r.t_jerk_s, -j}, Phase{cruise, 0.0},
             Phase{r.t_jerk_s, -j}, Phase{r.t_const_s, 0.0}, Phase{r.t_jerk_s, j}};
  for (const Phase& p : phases_) duration_s_ += p.t_s;
}

MotionSample MotionProfile::at(double t_s) const {
  if (t_s <= 0.0 || len_m_ <= 0.0) return {};
  if (t_s >= duration_s_) return {len_m_, 0.0, 0.0};
  MotionSample m;
  for (const Phase& p : phases_) {
    const double dt = std::min(t_s, p.t_s);
    m.s_m += m.v_mps * dt + 0.5 * m.a_mps2 * dt * dt + p.j_mps3 * dt * dt * dt / 6.0;
    m.v_mps += m.a_mps2 * dt + 0.5 * p.j_mps3 * dt * dt;
    m.a_mps2 += p.j_mps3 * dt;
    t_s -= dt;
    if (t_s <= 0.0) break;
  }
  m.s_m = std::clamp(m.s_m, 0.0, len_m_);
  m.v_mps = std::max(0.0, m.v_mps);
  return m;
}

}  // namespace adit
