#pragma once
// A quadrotor as built: geometry, mass, drive train, battery. Never changes during a run.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>

#include "engine/battery.hpp"

namespace adit {

struct RotorDef {
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  // hub position, body frame (x fwd, y left, z up)
  int spin = 1;                                   // +1 counter-clockwise seen from above
};

struct VehicleDef {
  std::string name = "unnamed";
  double mass_kg = 1.2;
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d(0.0045, 0.0050, 0.0080);  // principal, body axes
  double diagonal_m = 0.25;                                                // motor-to-motor diagonal
  double rotor_height_m = 0.03;                                            // rotor plane above the centre of mass
  double prop_diameter_m = 0.1524;                                         // 6 in
  double prop_pitch_m = 0.1143;                                            // 4.5 in
  double motor_kv = 2450.0;                                                // rpm per volt
  double motor_loaded_speed_fraction = 0.8;  // full-throttle speed / (KV * V) with the prop on
  double motor_efficiency = 0.8;             // shaft power / electrical power
  double static_thrust_total_kg = 2.5;       // published, all four motors, at the reference voltage
  double thrust_reference_voltage_V = 14.8;  // voltage the static thrust figure refers to
  double km_over_kf_m = 0.016;
  double motor_tau_up_s = 0.012, motor_tau_down_s = 0.025;
  double rotor_drag_coefficient = 1.0e-5;                            // N per (rad/s) per (m/s) of in-plane air speed
  Eigen::Vector3d drag_area_m2 = Eigen::Vector3d(0.03, 0.03, 0.06);  // Cd * A per body axis
  // Collision shape: frame box, one guard ring per propeller, two landing skids.
  Eigen::Vector3d frame_size_m = Eigen::Vector3d(0.16, 0.10, 0.06);
  double guard_radius_m = 0.086;
  double guard_height_m = 0.03;
  double gear_height_m = 0.08;    // centre of mass above the skid bottoms
  double gear_span_m = 0.14;      // distance between the two skids
  double crash_impulse_Ns = 0.6;  // a contact above this peak impulse is a crash
  BatteryDef battery;
  // The tracking camera's (VIO) slow error as mounted on this vehicle: see VioDef. The
  // run's sensor suite takes these from the vehicle.
  double vio_wander_m = 0.0, vio_wander_time_s = 5.0, vio_latency_s = 0.0;
};

constexpr double kStandardGravity = 9.80665;
constexpr double kAirDensity = 1.225;

// Rotor layout of an X quad in PX4 numbering: 0 front-right CCW, 1 rear-left CCW,
// 2 front-left CW, 3 rear-right CW.
std::array<RotorDef, 4> rotorLayout(const VehicleDef& v);
// Full-throttle rotor speed at a terminal voltage.
double maxRotorSpeed(const VehicleDef& v, double voltage_V);
// kf fitted so four rotors at full throttle and the reference voltage give the static thrust.
double thrustCoefficient(const VehicleDef& v);
double maxThrustPerMotor(const VehicleDef& v);  // at the reference voltage
// Refuses a vehicle that is physically meaningless or breaks the study's Formula 9
// (total thrust >= 2 x all-up weight). Throws InputError naming the numbers.
void validateVehicle(const VehicleDef& v);

}  // namespace adit
