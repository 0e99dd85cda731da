#include "setpoints.hpp"

#include <cmath>

#include "autonomy/geometry.hpp"

namespace adit::ros_bridge {

using autonomy::Setpoint;
using autonomy::SetpointForm;
using Msg = mavros_msgs::PositionTarget;

namespace {

Eigen::Vector3d get(const geometry_msgs::Point& p) { return {p.x, p.y, p.z}; }
Eigen::Vector3d get(const geometry_msgs::Vector3& v) { return {v.x, v.y, v.z}; }

SetpointOrWhy refuse(std::string why) {
  SetpointOrWhy r;
  r.why = std::move(why);
  return r;
}

SetpointOrWhy checked(const Setpoint& sp, const char* what) {
  if (!sp.p_WB.allFinite() || !sp.v_ff_WB.allFinite() || !sp.a_ff_WB.allFinite() || !std::isfinite(sp.yaw_rad) ||
      !std::isfinite(sp.yaw_rate_radps))
    return refuse(std::string(what) + ": a field is not a finite number");
  SetpointOrWhy r;
  r.setpoint = sp;
  return r;
}

}  // namespace

SetpointOrWhy fromPose(const geometry_msgs::PoseStamped& m) {
  Setpoint sp;
  sp.form = SetpointForm::Position;
  sp.p_WB = get(m.pose.position);
  const Eigen::Quaterniond q(m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z);
  sp.yaw_rad = q.norm() > 0.5 ? yawOf(q.normalized()) : 0.0;
  return checked(sp, "setpoint_position/local");
}

SetpointOrWhy fromTwist(const geometry_msgs::TwistStamped& m) {
  Setpoint sp;
  sp.form = SetpointForm::Velocity;
  sp.v_ff_WB = get(m.twist.linear);
  sp.yaw_rate_radps = m.twist.angular.z;
  return checked(sp, "setpoint_velocity/cmd_vel");
}

SetpointOrWhy fromPositionTarget(const Msg& m, const autonomy::StateEstimate& x) {
  const std::uint16_t mask = m.type_mask;
  const auto ignored = [mask](std::uint16_t bits) { return (mask & bits) == bits; };
  const auto partly = [mask](std::uint16_t bits) { return (mask & bits) != 0 && (mask & bits) != bits; };
  const std::uint16_t kP = Msg::IGNORE_PX | Msg::IGNORE_PY | Msg::IGNORE_PZ;
  const std::uint16_t kV = Msg::IGNORE_VX | Msg::IGNORE_VY | Msg::IGNORE_VZ;
  const std::uint16_t kA = Msg::IGNORE_AFX | Msg::IGNORE_AFY | Msg::IGNORE_AFZ;
  if (mask & Msg::FORCE) return refuse("setpoint_raw/local: FORCE setpoints are not supported (PX4 ignores them)");
  if (partly(kP) || partly(kV) || partly(kA))
    return refuse(
        "setpoint_raw/local: type_mask " + std::to_string(mask) +
        " ignores some axes of the position, velocity or acceleration but not all (adit needs all three or none)");
  const bool body = m.coordinate_frame == Msg::FRAME_BODY_NED || m.coordinate_frame == Msg::FRAME_BODY_OFFSET_NED;
  const bool offset =
      m.coordinate_frame == Msg::FRAME_LOCAL_OFFSET_NED || m.coordinate_frame == Msg::FRAME_BODY_OFFSET_NED;
  if (!body && !offset && m.coordinate_frame != Msg::FRAME_LOCAL_NED)
    return refuse("setpoint_raw/local: coordinate_frame " + std::to_string(m.coordinate_frame) +
                  " is not one of FRAME_LOCAL_NED (1), FRAME_LOCAL_OFFSET_NED (7), FRAME_BODY_NED (8), "
                  "FRAME_BODY_OFFSET_NED (9)");
  const double yaw_now = yawOf(x.q_WB);
  const Eigen::Matrix3d R =
      body ? Eigen::AngleAxisd(yaw_now, Eigen::Vector3d::UnitZ()).toRotationMatrix() : Eigen::Matrix3d::Identity();
  const Eigen::Vector3d p = R * get(m.position) + (offset ? x.p_WB : Eigen::Vector3d::Zero());
  const Eigen::Vector3d v = R * get(m.velocity), a = R * get(m.acceleration_or_force);
  Setpoint sp;
  if (!ignored(kP)) {
    sp.form = SetpointForm::Position;
    sp.p_WB = p;
    if (!ignored(kV)) sp.v_ff_WB = v;
    if (!ignored(kA)) sp.a_ff_WB = a;
  } else if (!ignored(kV)) {
    sp.form = SetpointForm::Velocity;
    sp.v_ff_WB = v;
    if (!ignored(kA)) sp.a_ff_WB = a;
  } else {
    return refuse("setpoint_raw/local: type_mask " + std::to_string(mask) +
                  " ignores the position and the velocity (acceleration alone is not supported)");
  }
  if (!ignored(Msg::IGNORE_YAW)) {
    sp.yaw_rad = m.yaw + (body ? yaw_now : 0.0);
  } else if (!ignored(Msg::IGNORE_YAW_RATE) && sp.form == SetpointForm::Velocity) {
    sp.yaw_rate_radps = m.yaw_rate;
  } else {
    sp.yaw_rad = yaw_now;
  }
  SetpointOrWhy out = checked(sp, "setpoint_raw/local");
  if (out.setpoint && sp.form == SetpointForm::Velocity && !ignored(Msg::IGNORE_YAW)) out.velocity_yaw_rad = sp.yaw_rad;
  return out;
}

}  // namespace adit::ros_bridge
