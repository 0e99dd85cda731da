#pragma once
// PX4-style multicopter cascade: position P -> velocity PID -> thrust vector and attitude ->
// attitude P -> rate PID -> mixer -> four motor throttles. Gains default to PX4's.
#include "autonomy/state_estimate.hpp"

namespace adit::autonomy {

// The airframe as the flight controller is configured for it (PX4 airframe parameters):
// not ground truth, the values an operator would enter.
struct AirframeDef {
  double mass_kg = 1.2;
  double max_thrust_per_motor_N = 6.13;
  double km_over_kf_m = 0.016;
  double thrust_reference_voltage_V = 14.8;     // max_thrust_per_motor_N holds at this voltage
  std::array<Eigen::Vector2d, 4> rotor_xy_B{};  // rotor positions, body frame (x fwd, y left)
  std::array<int, 4> spin{};                    // +1 counter-clockwise seen from above
  // Rotor drag near hover as a deceleration per unit of horizontal speed (1/s). The
  // position loop cancels it along the planned velocity, so the velocity integrator is not
  // left holding it (and pushing on) when a move stops. 0: left to the integrator, as PX4.
  double drag_per_speed_1ps = 0.0;
};

struct FlightControllerDef {
  AirframeDef airframe;
  // loop rates (integer microsecond periods)
  std::uint32_t rate_period_us = 2000;       // 500 Hz
  std::uint32_t attitude_period_us = 4000;   // 250 Hz
  std::uint32_t position_period_us = 10000;  // 100 Hz
  // position P (MPC_XY_P, MPC_Z_P)
  double pos_p_xy = 0.95, pos_p_z = 1.0;
  // velocity PID, acceleration units (MPC_XY_VEL_*_ACC, MPC_Z_VEL_*_ACC)
  double vel_p_xy = 1.8, vel_i_xy = 0.4, vel_d_xy = 0.2;
  double vel_p_z = 4.0, vel_i_z = 2.0, vel_d_z = 0.0;
  double vel_i_limit_mps2 = 3.0;
  double vel_d_cutoff_hz = 5.0;  // MPC_VELD_LP
  // limits
  double max_vel_xy_mps = 3.0, max_vel_up_mps = 1.5, max_vel_down_mps = 1.0;
  double max_tilt_deg = 35.0;
  double min_collective = 0.08;  // fraction of full thrust kept while armed (MPC_THR_MIN)
  // attitude P (MC_ROLL_P, MC_PITCH_P, MC_YAW_P) and rate limits
  double att_p_roll = 6.5, att_p_pitch = 6.5, att_p_yaw = 2.8;
  double max_rate_rp_degps = 220.0, max_rate_yaw_degps = 200.0;
  // rate PID, normalised torque units (MC_ROLLRATE_*, MC_YAWRATE_*)
  double rate_p_rp = 0.15, rate_i_rp = 0.2, rate_d_rp = 0.003;
  double rate_p_yaw = 0.2, rate_i_yaw = 0.1, rate_d_yaw = 0.0;
  double rate_i_limit = 0.3;
  double rate_d_cutoff_hz = 30.0;
};

class FlightController {
 public:
  explicit FlightController(const FlightControllerDef& def);

  // Called every tick of the host loop; each internal loop runs when its period is due. The
  // setpoint's form says which loops it feeds (PX4's offboard control modes).
  MotorCommand update(const StateEstimate& x, const Setpoint& sp);

  void reset();
  // Diagnostics, for logs and tests.
  const Eigen::Vector3d& velocitySetpoint() const { return vel_sp_; }
  const Eigen::Quaterniond& attitudeSetpoint() const { return q_sp_; }
  const Eigen::Vector3d& rateSetpoint() const { return rate_sp_; }
  double collective() const { return collective_N_; }  // N
  double hoverThrust_N() const;                        // the airframe's weight
  bool saturated() const { return saturated_; }

 private:
  void positionLoop(const StateEstimate& x, const Setpoint& sp, double dt);
  void attitudeLoop(const StateEstimate& x);
  void rateLoop(const StateEstimate& x, double dt);
  MotorCommand mix(double battery_voltage_V);

  FlightControllerDef def_;
  Eigen::Matrix4d mix_inv_;     // [F, tau_x, tau_y, tau_z] -> per-motor thrust
  Eigen::Vector3d tau_max_Nm_;  // torque at normalised 1
  std::uint64_t next_pos_us_ = 0, next_att_us_ = 0, next_rate_us_ = 0;
  bool started_ = false;
  bool armed_ = false;
  Eigen::Vector3d vel_sp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_int_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d vel_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_filt_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_sp_ = Eigen::Quaterniond::Identity();
  SetpointForm form_ = SetpointForm::Position;
  double yaw_sp_ = 0.0;
  Eigen::Vector3d rate_sp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_int_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_prev_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_d_filt_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_n_ = Eigen::Vector3d::Zero();
  double collective_N_ = 0.0;
  bool saturated_ = false;
  MotorCommand out_{};
};

}  // namespace adit::autonomy
