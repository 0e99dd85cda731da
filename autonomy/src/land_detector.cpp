#include "autonomy/land_detector.hpp"

#include <algorithm>
#include <cmath>

namespace adit::autonomy {

void LandDetector::update(const LandDetectorInput& in) {
  if (!in.armed || !have_ground_) {
    ground_z_ = in.z_W;
    have_ground_ = true;
  }
  if (!in.armed) {
    landed_ = true;
    contact_ = false;
    return;
  }
  if (landed_) {  // until it takes off
    ground_z_ = std::min(ground_z_, in.z_W);
    if (in.z_W - ground_z_ > def_.takeoff_height_m || in.v_WB.z() > def_.max_climb_rate_mps) {
      landed_ = false;
      contact_ = false;
    }
    return;
  }
  const bool slow_across = in.v_WB.head<2>().norm() < def_.max_horizontal_speed_mps;
  const bool blocked = in.v_sp_WB.z() < -def_.blocked_descent_mps && in.v_WB.z() > -def_.still_mps;
  const bool low_thrust = in.collective_N < def_.low_thrust_of_hover * in.hover_N;
  const bool contact = slow_across && std::abs(in.v_WB.z()) < def_.max_climb_rate_mps && (blocked || low_thrust);
  if (!contact) {
    contact_ = false;
    return;
  }
  if (!contact_) contact_since_us_ = in.t_us;
  contact_ = true;
  if (in.t_us - contact_since_us_ >= static_cast<std::uint64_t>(def_.trigger_time_s * 1e6)) {
    landed_ = true;
    ground_z_ = in.z_W;
  }
}

}  // namespace adit::autonomy
