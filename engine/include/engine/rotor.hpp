#pragma once
// One rotor: first-order motor lag, thrust kf w^2 falling with axial inflow, reaction torque
// km w^2, rotor drag proportional to w times the in-plane air speed.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/vehicle_def.hpp"

namespace adit {

struct RotorModel {
  double kf = 0.0;        // N / (rad/s)^2
  double km = 0.0;        // N m / (rad/s)^2
  double k_inflow = 0.0;  // N / ((rad/s) (m/s)): thrust lost per axial speed
  double k_drag = 0.0;    // N / ((rad/s) (m/s))
  double tau_up_s = 0.012, tau_down_s = 0.025;
};

RotorModel rotorModel(const VehicleDef& v);

// Rotor speed after dt seconds of first-order lag towards the target.
double motorLagStep(const RotorModel& m, double omega, double omega_target, double dt);

// The same lag with its per-step factors computed once for a fixed step.
struct MotorLag {
  double up = 0.0, down = 0.0;  // 1 - exp(-dt / tau)
};
MotorLag motorLag(const RotorModel& m, double dt);
inline double motorLagStep(const MotorLag& l, double omega, double omega_target) {
  return omega + (omega_target - omega) * (omega_target > omega ? l.up : l.down);
}

struct RotorWrench {
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();    // force on the body, body frame
  Eigen::Vector3d tau_B = Eigen::Vector3d::Zero();  // torque about the centre of mass
  double thrust_N = 0.0;
  double shaft_power_W = 0.0;
};

// v_air_B: velocity of the rotor hub relative to the air, body frame.
RotorWrench rotorWrench(const RotorModel& m, const RotorDef& r, double omega, const Eigen::Vector3d& v_air_B);

}  // namespace adit
