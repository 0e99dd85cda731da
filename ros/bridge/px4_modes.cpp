#include "px4_modes.hpp"

#include <algorithm>

#include "autonomy/geometry.hpp"

namespace adit::ros_bridge {

using autonomy::VehicleCommand;

void Px4Modes::setpoint(std::uint64_t t_us, const autonomy::Setpoint& sp, std::optional<double> velocity_yaw_rad) {
  sp_ = sp;
  velocity_yaw_rad_ = sp.form == autonomy::SetpointForm::Velocity ? velocity_yaw_rad : std::nullopt;
  sp_t_us_ = t_us;
}

bool Px4Modes::setMode(const std::string& mode, std::uint64_t t_us) {
  if (mode == "OFFBOARD") {
    if (!sp_ || t_us - sp_t_us_ > static_cast<std::uint64_t>(def_.offboard_loss_s * 1e6)) return false;
    mode_ = mode;
    loss_t_us_ = 0;
    return true;
  }
  if (mode == "AUTO.LAND") {
    land();
    return true;
  }
  if (mode == "AUTO.LOITER" || mode == "POSCTL") {
    mode_ = mode;
    hold_pending_ = true;
    return true;
  }
  return false;
}

void Px4Modes::arm(bool value) { pending_ = value ? VehicleCommand::Arm : VehicleCommand::Disarm; }

void Px4Modes::land() {
  mode_ = "AUTO.LAND";
  pending_ = VehicleCommand::Land;
}

void Px4Modes::hold(const autonomy::StateEstimate& x) {
  autonomy::Setpoint h;
  h.form = autonomy::SetpointForm::Position;
  h.p_WB = x.p_WB;
  h.yaw_rad = yawOf(x.q_WB);
  hold_ = h;
}

autonomy::CompanionOutput Px4Modes::step(const autonomy::CompanionInput& in) {
  autonomy::CompanionOutput out;
  armed_ = in.status.armed;
  if (armed_ && !in.status.landed) flew_ = true;
  if (hold_pending_) {
    hold(in.x);
    hold_pending_ = false;
  }
  if (mode_ == "OFFBOARD") {
    const bool stale = !sp_ || in.t_us - sp_t_us_ > static_cast<std::uint64_t>(def_.offboard_loss_s * 1e6);
    if (stale) {  // offboard loss: hold here, then land
      mode_ = "AUTO.LOITER";
      hold(in.x);
      loss_t_us_ = in.t_us;
    } else {
      out.has_setpoint = true;
      out.setpoint = *sp_;
      if (velocity_yaw_rad_)
        out.setpoint.yaw_rate_radps = std::clamp(def_.yaw_p * wrapPi(*velocity_yaw_rad_ - yawOf(in.x.q_WB)),
                                                 -def_.yaw_rate_max_radps, def_.yaw_rate_max_radps);
    }
  }
  if (loss_t_us_ != 0 && mode_ == "AUTO.LOITER" &&
      in.t_us - loss_t_us_ >= static_cast<std::uint64_t>(def_.loss_hold_s * 1e6)) {
    loss_t_us_ = 0;
    land();
  }
  if (!out.has_setpoint && hold_ && (mode_ == "AUTO.LOITER" || mode_ == "POSCTL")) {
    out.has_setpoint = true;
    out.setpoint = *hold_;
  }
  out.command = pending_;
  pending_ = VehicleCommand::None;
  // A ROS stack's task is done when it has flown and is back on the ground, disarmed.
  out.finished = flew_ && !in.status.armed;
  return out;
}

}  // namespace adit::ros_bridge
