#pragma once
// PX4's multicopter land detector (MulticopterLandDetector), reduced to what the twin's
// flight controller knows: its estimate, its velocity setpoint and the collective thrust it
// commands. Disarmed is landed, and an armed vehicle stays landed until it takes off (climbs
// above where it stood, or climbs fast). In the air, ground contact is a descent that is
// commanded but does not happen, or a thrust well below hover, with little motion across;
// held for the trigger time it is landed again. The companion reads the verdict as
// FcStatus.landed (MAVROS: ExtendedState.landed_state).
#include <cstdint>

#include <Eigen/Core>

namespace adit::autonomy {

struct LandDetectorDef {                  // PX4 parameters and their defaults where PX4 has one
  double max_climb_rate_mps = 0.5;        // LNDMC_Z_VEL_MAX: climbing faster is flying
  double max_horizontal_speed_mps = 1.5;  // LNDMC_XY_VEL_MAX
  double low_thrust_of_hover = 0.3;       // LNDMC_LOW_T_THR: thrust below this share of hover
  double trigger_time_s = 1.0;            // LNDMC_TRIG_TIME: contact held this long is landed
  double takeoff_height_m = 0.15;         // above where it stood: taken off
  double blocked_descent_mps = 0.2;       // commanded down at least this fast ...
  double still_mps = 0.1;                 // ... and going down slower than this: ground contact
};

// What the detector reads each control tick (the flight controller's view, W frame, z up).
struct LandDetectorInput {
  std::uint64_t t_us = 0;
  bool armed = false;
  double z_W = 0.0;                                   // the estimate's height
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();     // the estimate's velocity
  Eigen::Vector3d v_sp_WB = Eigen::Vector3d::Zero();  // the velocity the position loop asks for
  double collective_N = 0.0, hover_N = 0.0;           // commanded thrust, and the weight
};

class LandDetector {
 public:
  explicit LandDetector(const LandDetectorDef& def = {}) : def_(def) {}
  void update(const LandDetectorInput& in);
  bool landed() const { return landed_; }

 private:
  LandDetectorDef def_;
  bool landed_ = true;
  bool contact_ = false;
  std::uint64_t contact_since_us_ = 0;
  double ground_z_ = 0.0;  // where it stood when it landed or armed
  bool have_ground_ = false;
};

}  // namespace adit::autonomy
