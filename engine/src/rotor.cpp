#include "engine/rotor.hpp"

#include <algorithm>
#include <cmath>

namespace adit {

RotorModel rotorModel(const VehicleDef& v) {
  RotorModel m;
  m.kf = thrustCoefficient(v);
  m.km = v.km_over_kf_m * m.kf;
  // Propeller thrust at fixed speed falls linearly with the advance ratio J = V / (n D) and
  // vanishes near J0 = pitch / diameter: T = kf w^2 (1 - J / J0) = kf w^2 - k_inflow w V.
  const double j0 = v.prop_pitch_m / v.prop_diameter_m;
  m.k_inflow = m.kf * 2.0 * 3.14159265358979323846 / (v.prop_diameter_m * j0);
  m.k_drag = v.rotor_drag_coefficient;
  m.tau_up_s = v.motor_tau_up_s;
  m.tau_down_s = v.motor_tau_down_s;
  return m;
}

double motorLagStep(const RotorModel& m, double omega, double omega_target, double dt) {
  const double tau = omega_target > omega ? m.tau_up_s : m.tau_down_s;
  return omega + (omega_target - omega) * (1.0 - std::exp(-dt / tau));
}

MotorLag motorLag(const RotorModel& m, double dt) {
  return {1.0 - std::exp(-dt / m.tau_up_s), 1.0 - std::exp(-dt / m.tau_down_s)};
}

RotorWrench rotorWrench(const RotorModel& m, const RotorDef& r, double omega, const Eigen::Vector3d& v_air_B) {
  RotorWrench w;
  const double thrust = std::max(0.0, m.kf * omega * omega - m.k_inflow * omega * v_air_B.z());
  const Eigen::Vector3d drag(-m.k_drag * omega * v_air_B.x(), -m.k_drag * omega * v_air_B.y(), 0.0);
  w.f_B = Eigen::Vector3d(0, 0, thrust) + drag;
  const double q = m.km * omega * omega;
  w.tau_B = r.p_B.cross(w.f_B) + Eigen::Vector3d(0, 0, -r.spin * q);
  w.thrust_N = thrust;
  w.shaft_power_W = q * omega;
  return w;
}

}  // namespace adit
