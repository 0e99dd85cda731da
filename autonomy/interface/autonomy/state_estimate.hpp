#pragma once
// The onboard view of the vehicle and what it is asked to do. Plain data, no engine types:
// this is the PX4 SITL boundary.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

namespace adit::autonomy {

// Estimated state of body B in world W (z up). Units SI.
struct StateEstimate {
  std::uint64_t t_us = 0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();  // body rates, body frame
  double battery_voltage_V = 0.0;                    // measured pack voltage; 0 = unknown (no compensation)
};

// The offboard setpoint forms of PX4 (OffboardControlMode): which loops the setpoint feeds.
enum class SetpointForm {
  Position,  // p_WB + v_ff_WB + a_ff_WB + yaw_rad: the whole cascade (TrajectorySetpoint)
  Velocity,  // v_ff_WB + yaw_rate_radps: the position P is skipped
  Attitude,  // q_WB + thrust: the attitude and rate loops only (VehicleAttitudeSetpoint)
};

// A setpoint, as PX4's TrajectorySetpoint (or its attitude setpoint for that form).
struct Setpoint {
  bool armed = false;  // false: motors off
  SetpointForm form = SetpointForm::Position;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ff_WB = Eigen::Vector3d::Zero();  // Velocity form: the velocity itself
  Eigen::Vector3d a_ff_WB = Eigen::Vector3d::Zero();  // m/s^2, added to the velocity loop's output
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;                               // Velocity form
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // Attitude form
  double thrust = 0.0;  // Attitude form: collective, 0..1 of the airframe's full thrust
};

// Normalised motor throttle in [0, 1], one per motor, PX4 numbering.
struct MotorCommand {
  std::array<double, 4> u{};
};

}  // namespace adit::autonomy
