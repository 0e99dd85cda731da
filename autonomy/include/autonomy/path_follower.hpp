#pragma once
// Turns the planner's motions into setpoints for the flight controller: a polyline flown at
// cruise speed (a carrot advancing along it, never far ahead of the vehicle, with velocity
// feed-forward), turning in place to face each leg first when the yaw follows the path; a
// sequence of yaw turns at the yaw rate (looking around); or a hover.
#include <Eigen/Core>
#include <vector>

#include "autonomy/state_estimate.hpp"

namespace adit::autonomy {

class PathFollower {
 public:
  PathFollower(double speed_mps, double yaw_rate_radps);
  // Fly through points; yaw along each leg, or hold `yaw_rad` when along_path is false.
  void followPath(std::vector<Eigen::Vector3d> points, bool along_path, double yaw_rad);
  // Turn by each delta in turn (radians, + = anticlockwise) while holding p_W.
  void turn(const Eigen::Vector3d& p_W, double yaw_rad, std::vector<double> deltas_rad);
  void hover(const Eigen::Vector3d& p_W, double yaw_rad, double duration_s);
  // Stop where the carrot is and wait; resume() flies on from the vehicle's position.
  void setYaw(double yaw_rad) { yaw_ = yaw_goal_ = yaw_rad; }
  void pause(const Eigen::Vector3d& hold_W);
  void resume(const Eigen::Vector3d& from_W);
  bool paused() const { return paused_; }

  autonomy::Setpoint update(double t_s, const StateEstimate& x);
  bool done() const { return done_; }
  // The rest of the path from the carrot on (empty unless flying a path).
  std::vector<Eigen::Vector3d> remaining() const;
  const Eigen::Vector3d& target() const { return sp_.p_WB; }
  double yaw() const { return yaw_; }
  double distanceFlown() const { return flown_m_; }

 private:
  enum class Mode { Idle, Path, Turn, Hover };
  Mode mode_ = Mode::Idle;
  double speed_, yaw_rate_;
  std::vector<Eigen::Vector3d> pts_;
  std::size_t leg_ = 0;  // flying from pts_[leg_] to pts_[leg_ + 1]
  double s_ = 0.0;       // carrot distance along the current leg
  double v_ = 0.0;       // carrot speed (ramped)
  bool along_ = true;
  bool facing_ = false;  // turned to face the current leg
  std::vector<double> deltas_;
  std::size_t turn_i_ = 0;
  double yaw_ = 0.0, yaw_goal_ = 0.0;
  double hover_until_ = 0.0, hover_s_ = 0.0;
  bool hover_started_ = false;
  bool done_ = true, paused_ = false;
  double last_t_ = -1.0;
  double flown_m_ = 0.0;
  autonomy::Setpoint sp_;
};

// Wraps an angle to (-pi, pi].

}  // namespace adit::autonomy
