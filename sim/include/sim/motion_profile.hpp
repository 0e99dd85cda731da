#pragma once
// A rest-to-rest move along a line with limited speed, acceleration and jerk: the S-curve
// PX4's auto modes fly (MPC_JERK_AUTO, MPC_ACC_HOR, MPC_XY_CRUISE). Seven phases of constant
// jerk (+j, 0, -j, cruise, -j, 0, +j); when the line is too short for the speed or the
// acceleration, the peak comes down so the move still starts and ends at rest.
//
// Units are in the names: s_m along the line, v_mps, a_mps2, j_mps3, t_s since the start.
#include <array>

namespace adit {

struct MotionLimits {
  double v_mps = 0.5;   // cruise speed
  double a_mps2 = 1.0;  // acceleration
  double j_mps3 = 2.0;  // jerk
};

struct MotionSample {
  double s_m = 0.0, v_mps = 0.0, a_mps2 = 0.0;
};

class MotionProfile {
 public:
  // len_m >= 0 and every limit > 0 (the mission's Defs check them).
  MotionProfile(double len_m, const MotionLimits& limits);
  // Before 0: at rest at 0; after duration(): at rest at len_m, exactly.
  MotionSample at(double t_s) const;
  double duration_s() const { return duration_s_; }
  double peak_speed_mps() const { return v_peak_mps_; }

 private:
  struct Phase {
    double t_s, j_mps3;
  };
  double len_m_;
  double v_peak_mps_ = 0.0;
  double duration_s_ = 0.0;
  std::array<Phase, 7> phases_{};
};

}  // namespace adit
