#pragma once
// Small geometry both sides of the boundary use: pi, degree/radian conversion, the yaw of
// an attitude, one angle wrap, and the pose of a state estimate. Frames and units as in
// docs/architecture.md: W world (z up), B body (x forward); angles in rad unless named _deg.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>

#include "autonomy/state_estimate.hpp"

namespace adit {

inline constexpr double kPi = 3.14159265358979323846;

// "(x, y, z)" to the centimetre, for messages that name a point.
inline std::string pointText(const Eigen::Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return buf;
}

// (deg * pi) / 180 and (rad * 180) / pi, in this order of operations everywhere.
constexpr double radians(double deg) { return deg * kPi / 180.0; }
constexpr double degrees(double rad) { return rad * 180.0 / kPi; }

// Heading of the body's x axis in the world's xy plane (the ZYX yaw), in (-pi, pi].
inline double yawOf(const Eigen::Quaterniond& q_WB) {
  const Eigen::Vector3d x_W = q_WB * Eigen::Vector3d::UnitX();
  return std::atan2(x_W.y(), x_W.x());
}

// The angle a wrapped into (-pi, pi]: exact (std::remainder), and pi, not -pi, at the boundary.
// Unit vectors on the floor plane: along a heading, and to its left.
inline Eigen::Vector3d horizontal(double yaw_rad) { return {std::cos(yaw_rad), std::sin(yaw_rad), 0.0}; }
inline Eigen::Vector3d leftOf(double yaw_rad) { return {-std::sin(yaw_rad), std::cos(yaw_rad), 0.0}; }

inline double wrapPi(double a) {
  const double r = std::remainder(a, 2.0 * kPi);
  return r <= -kPi ? r + 2.0 * kPi : r;
}

// Pose of body B in world W for an estimate.
inline Eigen::Isometry3d T_WB(const autonomy::StateEstimate& x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(x.p_WB);
  T.rotate(x.q_WB);
  return T;
}

}  // namespace adit
