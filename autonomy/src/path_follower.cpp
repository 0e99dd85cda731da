#include "autonomy/path_follower.hpp"
#include "autonomy/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace adit::autonomy {

PathFollower::PathFollower(double speed_mps, double yaw_rate_radps) : speed_(speed_mps), yaw_rate_(yaw_rate_radps) {
  sp_.armed = true;
}

void PathFollower::followPath(std::vector<Eigen::Vector3d> points, bool along_path, double yaw_rad) {
  pts_ = std::move(points);
  leg_ = 0;
  s_ = 0.0;
  v_ = 0.0;
  along_ = along_path;
  facing_ = !along_path;
  if (!along_path) yaw_goal_ = yaw_rad;
  mode_ = pts_.size() >= 2 ? Mode::Path : Mode::Idle;
  done_ = mode_ == Mode::Idle;
  paused_ = false;
  if (!pts_.empty()) sp_.p_WB = pts_.front();
}

void PathFollower::turn(const Eigen::Vector3d& p, double yaw, std::vector<double> deltas) {
  mode_ = Mode::Turn;
  sp_.p_WB = p;
  yaw_ = yaw;
  deltas_ = std::move(deltas);
  turn_i_ = 0;
  yaw_goal_ = deltas_.empty() ? yaw : yaw + deltas_[0];
  done_ = deltas_.empty();
  paused_ = false;
}

void PathFollower::hover(const Eigen::Vector3d& p, double yaw, double duration_s) {
  mode_ = Mode::Hover;
  sp_.p_WB = p;
  yaw_goal_ = yaw;
  hover_s_ = duration_s;
  hover_started_ = false;
  done_ = false;
  paused_ = false;
}

void PathFollower::pause(const Eigen::Vector3d& hold) {
  paused_ = true;
  v_ = 0.0;
  sp_.p_WB = hold;
}

void PathFollower::resume(const Eigen::Vector3d& from) {
  paused_ = false;
  if (mode_ == Mode::Path && leg_ + 1 < pts_.size()) {
    // Fly on from where the vehicle is to the end of the current leg, then as planned.
    std::vector<Eigen::Vector3d> rest{from};
    rest.insert(rest.end(), pts_.begin() + static_cast<long>(leg_) + 1, pts_.end());
    pts_ = std::move(rest);
    leg_ = 0;
    s_ = 0.0;
    facing_ = !along_;
  } else if (mode_ == Mode::Turn || mode_ == Mode::Hover) {
    sp_.p_WB = from;
  }
}

std::vector<Eigen::Vector3d> PathFollower::remaining() const {
  std::vector<Eigen::Vector3d> out;
  if (mode_ != Mode::Path || done_) return out;
  out.push_back(sp_.p_WB);
  for (std::size_t i = leg_ + 1; i < pts_.size(); ++i) out.push_back(pts_[i]);
  return out;
}

Setpoint PathFollower::update(double t_s, const StateEstimate& x) {
  const double dt = last_t_ < 0 ? 0.0 : std::max(0.0, t_s - last_t_);
  last_t_ = t_s;
  sp_.v_ff_WB.setZero();
  // Yaw moves toward its goal at the yaw rate.
  auto slew = [&] {
    const double e = wrapPi(yaw_goal_ - yaw_);
    const double step = yaw_rate_ * dt;
    if (std::abs(e) <= step) {
      yaw_ = yaw_goal_;
      return true;
    }
    yaw_ += std::copysign(step, e);
    return false;
  };
  if (paused_ || done_) {
    slew();
    sp_.yaw_rad = yaw_;
    return sp_;
  }
  switch (mode_) {
    case Mode::Idle: break;
    case Mode::Hover:
      slew();
      if (!hover_started_) hover_started_ = true, hover_until_ = t_s + hover_s_;
      if (t_s >= hover_until_) done_ = true;
      break;
    case Mode::Turn:
      if (slew()) {
        if (++turn_i_ >= deltas_.size())
          done_ = true;
        else
          yaw_goal_ = yaw_ + deltas_[turn_i_];
      }
      break;
    case Mode::Path: {
      const Eigen::Vector3d a = pts_[leg_], b = pts_[leg_ + 1];
      const Eigen::Vector3d d = b - a;
      const double len = d.norm();
      const Eigen::Vector3d dir = len > 1e-9 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::Zero();
      if (!facing_) {
        // Face the leg first (only legs that move sideways; climbs keep the heading).
        if (dir.head<2>().norm() > 0.2) yaw_goal_ = std::atan2(dir.y(), dir.x());
        const double e = std::abs(wrapPi(yaw_goal_ - yaw_));
        if (e < radians(15.0)) facing_ = true;  // small corrections are made on the move
        if (!slew() && !facing_) break;
        facing_ = true;
      }
      slew();
      // The carrot waits for the vehicle when it falls behind.
      const bool behind = (x.p_WB - sp_.p_WB).norm() > 0.5;
      const double accel = 0.5;
      v_ = behind ? std::max(0.0, v_ - accel * dt) : std::min(speed_, v_ + accel * dt);
      // Slow down into the end of the path.
      double to_end = len - s_;
      for (std::size_t i = leg_ + 1; i + 1 < pts_.size(); ++i) to_end += (pts_[i + 1] - pts_[i]).norm();
      v_ = std::min(v_, std::sqrt(2.0 * accel * std::max(0.0, to_end)) + 0.02);
      s_ += v_ * dt;
      flown_m_ += v_ * dt;
      if (s_ >= len) {
        s_ = 0.0;
        if (++leg_ + 1 >= pts_.size()) {
          sp_.p_WB = pts_.back();
          if ((x.p_WB - pts_.back()).norm() < 0.15) done_ = true;
          leg_ = pts_.size() - 2;
          s_ = (pts_.back() - pts_[leg_]).norm();
          v_ = 0.0;
          break;
        }
        // Next leg: turn to face it if it bends much.
        facing_ = !along_;
        break;
      }
      sp_.p_WB = a + dir * s_;
      sp_.v_ff_WB = dir * v_;
      break;
    }
  }
  sp_.yaw_rad = yaw_;
  return sp_;
}

}  // namespace adit::autonomy
