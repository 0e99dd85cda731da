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

// A trajectory setpoint, as PX4's TrajectorySetpoint: position, velocity and acceleration
// feed-forward, yaw.
struct Setpoint {
  bool armed = false;  // false: motors off
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ff_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_ff_WB = Eigen::Vector3d::Zero();  // m/s^2, added to the velocity loop's output
  double yaw_rad = 0.0;
};

// Normalised motor throttle in [0, 1], one per motor, PX4 numbering.
struct MotorCommand {
  std::array<double, 4> u{};
};

}  // namespace adit::autonomy
