#include "engine/vehicle_def.hpp"

#include <cmath>
#include <sstream>

#include "engine/errors.hpp"

namespace adit {

std::array<RotorDef, 4> rotorLayout(const VehicleDef& v) {
  const double a = 0.5 * v.diagonal_m / std::sqrt(2.0);
  const double h = v.rotor_height_m;
  return {{{Eigen::Vector3d(a, -a, h), +1},
           {Eigen::Vector3d(-a, a, h), +1},
           {Eigen::Vector3d(a, a, h), -1},
           {Eigen::Vector3d(-a, -a, h), -1}}};
}

double maxRotorSpeed(const VehicleDef& v, double voltage_V) {
  constexpr double kRpmToRadS = 2.0 * 3.14159265358979323846 / 60.0;
  return v.motor_kv * voltage_V * v.motor_loaded_speed_fraction * kRpmToRadS;
}

double maxThrustPerMotor(const VehicleDef& v) { return v.static_thrust_total_kg * kStandardGravity / 4.0; }

double thrustCoefficient(const VehicleDef& v) {
  const double w = maxRotorSpeed(v, v.thrust_reference_voltage_V);
  return maxThrustPerMotor(v) / (w * w);
}

void validateVehicle(const VehicleDef& v) {
  auto fail = [&](const std::string& what) { throw InputError("vehicle '" + v.name + "': " + what); };
  auto positive = [&](double x, const char* key) {
    if (!(x > 0.0) || !std::isfinite(x)) {
      std::ostringstream s;
      s << key << " must be a positive number, got " << x;
      fail(s.str());
    }
  };
  positive(v.mass_kg, "mass_kg");
  for (int i = 0; i < 3; ++i) positive(v.inertia_kgm2[i], "inertia_kgm2");
  positive(v.diagonal_m, "diagonal_m");
  positive(v.prop_diameter_m, "prop_diameter_m");
  positive(v.prop_pitch_m, "prop_pitch_m");
  positive(v.motor_kv, "motor_kv");
  positive(v.motor_loaded_speed_fraction, "motor_loaded_speed_fraction");
  positive(v.motor_efficiency, "motor_efficiency");
  positive(v.static_thrust_total_kg, "static_thrust_total_kg");
  positive(v.thrust_reference_voltage_V, "thrust_reference_voltage_V");
  positive(v.km_over_kf_m, "km_over_kf_m");
  positive(v.motor_tau_up_s, "motor_tau_up_s");
  positive(v.motor_tau_down_s, "motor_tau_down_s");
  positive(v.guard_radius_m, "guard_radius_m");
  positive(v.guard_height_m, "guard_height_m");
  positive(v.gear_height_m, "gear_height_m");
  positive(v.crash_impulse_Ns, "crash_impulse_Ns");
  positive(v.battery.capacity_mAh, "battery.capacity_mAh");
  positive(v.battery.internal_resistance_ohm, "battery.internal_resistance_ohm");
  if (v.battery.cells < 1 || v.battery.cells > 14) fail("battery.cells must be 1..14");
  if (v.rotor_drag_coefficient < 0) fail("rotor_drag_coefficient must be >= 0");
  for (int i = 0; i < 3; ++i) {
    if (v.drag_area_m2[i] < 0 || v.frame_size_m[i] <= 0) fail("drag_area_m2 and frame_size_m must be positive");
  }
  if (v.motor_efficiency > 1.0) fail("motor_efficiency must be <= 1");
  const double weight_kg = v.mass_kg;
  if (v.static_thrust_total_kg < 2.0 * weight_kg) {
    std::ostringstream s;
    s.precision(4);
    s << "underpowered: total static thrust " << v.static_thrust_total_kg * 1000.0 << " g is below 2 x all-up weight "
      << 2.0 * weight_kg * 1000.0 << " g (mass " << weight_kg * 1000.0
      << " g); the design rule (Formula 9) needs thrust >= 2 x weight";
    fail(s.str());
  }
}

}  // namespace adit
