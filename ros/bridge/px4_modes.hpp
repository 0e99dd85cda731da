#pragma once
// What PX4 does with the offboard requests a MAVROS node makes, on top of the companion
// boundary: the flight modes, OFFBOARD refused until setpoints stream, the offboard-loss
// failsafe (hold, then land), arming and landing. Pure: times are simulated microseconds,
// so the rules are tested without ROS (tests/ros/px4_modes_test.cpp).
#include <cstdint>
#include <optional>
#include <string>

#include "autonomy/companion.hpp"

namespace adit::ros_bridge {

struct Px4ModesDef {                         // PX4 parameters and their defaults
  double offboard_loss_s = 0.5;              // COM_OF_LOSS_T: a setpoint older than this is no stream
  double loss_hold_s = 2.0;                  // then hold this long (COM_OBL_RC_ACT hold) ...
  std::string initial_mode = "AUTO.LOITER";  // ... then land
  double yaw_p = 2.8;                        // MC_YAW_P: yaw error to yaw rate, 1/s ...
  double yaw_rate_max_radps = 0.7854;        // MC_YAWRATE_MAX (45 deg/s): for a velocity setpoint with a yaw
};

class Px4Modes {
 public:
  explicit Px4Modes(const Px4ModesDef& def = {}) : def_(def) {}

  // A setpoint from /mavros/setpoint_* at simulated time t_us. A velocity setpoint may hold
  // a yaw (`velocity_yaw_rad`, from setpoint_raw): each exchange turns it into the yaw rate
  // PX4's yaw loop would command.
  void setpoint(std::uint64_t t_us, const autonomy::Setpoint& sp, std::optional<double> velocity_yaw_rad = {});
  // /mavros/set_mode: true if the vehicle is now in `mode`. OFFBOARD needs a setpoint stream;
  // AUTO.LAND lands; AUTO.LOITER and POSCTL hold where the vehicle is.
  bool setMode(const std::string& mode, std::uint64_t t_us);
  void arm(bool value);  // /mavros/cmd/arming
  void land();           // /mavros/cmd/land

  // Each exchange: what the flight controller is told, from the step's estimate and status.
  autonomy::CompanionOutput step(const autonomy::CompanionInput& in);

  const std::string& mode() const { return mode_; }
  bool armed() const { return armed_; }

 private:
  void hold(const autonomy::StateEstimate& x);
  Px4ModesDef def_;
  std::string mode_ = def_.initial_mode;
  std::optional<autonomy::Setpoint> sp_;
  std::optional<double> velocity_yaw_rad_;
  std::uint64_t sp_t_us_ = 0;
  autonomy::VehicleCommand pending_ = autonomy::VehicleCommand::None;
  bool hold_pending_ = false;
  std::optional<autonomy::Setpoint> hold_;
  std::uint64_t loss_t_us_ = 0;  // when the offboard failsafe began (0: none)
  bool armed_ = false, flew_ = false;
};

}  // namespace adit::ros_bridge
