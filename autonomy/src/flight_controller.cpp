#include "autonomy/flight_controller.hpp"
#include "autonomy/geometry.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace adit::autonomy {
namespace {

constexpr double kGravity = 9.80665;

double lowPassAlpha(double dt, double cutoff_hz) {
  const double rc = 1.0 / (2.0 * kPi * cutoff_hz);
  return dt / (dt + rc);
}

// Desired attitude whose body z axis is along the thrust vector and whose heading is yaw.
Eigen::Quaterniond attitudeFromThrust(const Eigen::Vector3d& f_W, double yaw) {
  const Eigen::Vector3d z_B = f_W.normalized();
  const Eigen::Vector3d x_C(std::cos(yaw), std::sin(yaw), 0.0);
  Eigen::Vector3d y_B = z_B.cross(x_C);
  if (y_B.norm() < 1e-6) y_B = Eigen::Vector3d::UnitY();
  y_B.normalize();
  const Eigen::Vector3d x_B = y_B.cross(z_B);
  Eigen::Matrix3d R;
  R.col(0) = x_B;
  R.col(1) = y_B;
  R.col(2) = z_B;
  return Eigen::Quaterniond(R).normalized();
}

}  // namespace

FlightController::FlightController(const FlightControllerDef& def) : def_(def) {
  const AirframeDef& a = def_.airframe;
  Eigen::Matrix4d A;
  tau_max_Nm_.setZero();
  for (int i = 0; i < 4; ++i) {
    const double x = a.rotor_xy_B[i].x(), y = a.rotor_xy_B[i].y();
    A(0, i) = 1.0;
    A(1, i) = y;                            // roll torque about +x
    A(2, i) = -x;                           // pitch torque about +y
    A(3, i) = -a.spin[i] * a.km_over_kf_m;  // reaction torque about +z
    tau_max_Nm_ += 0.5 * a.max_thrust_per_motor_N * Eigen::Vector3d(std::abs(y), std::abs(x), a.km_over_kf_m);
  }
  mix_inv_ = A.inverse();
  reset();
}

void FlightController::reset() {
  started_ = false;
  armed_ = false;
  vel_int_.setZero();
  rate_int_.setZero();
  acc_filt_.setZero();
  rate_d_filt_.setZero();
  torque_n_.setZero();
  collective_N_ = 0.0;
  out_ = MotorCommand{};
}

double FlightController::hoverThrust_N() const { return def_.airframe.mass_kg * kGravity; }

MotorCommand FlightController::update(const StateEstimate& x, const Setpoint& sp) {
  if (!started_) {
    next_pos_us_ = next_att_us_ = next_rate_us_ = x.t_us;
    vel_prev_ = x.v_WB;
    rate_prev_ = x.w_WB_B;
    started_ = true;
  }
  if (sp.armed && !armed_) {  // arming: start from clean integrators
    vel_int_.setZero();
    rate_int_.setZero();
  }
  armed_ = sp.armed;
  if (!armed_) {
    out_ = MotorCommand{};
    collective_N_ = 0.0;
    next_pos_us_ = next_att_us_ = next_rate_us_ = x.t_us;
    vel_prev_ = x.v_WB;
    rate_prev_ = x.w_WB_B;
    return out_;
  }
  if (x.t_us >= next_pos_us_) {
    positionLoop(x, sp, def_.position_period_us * 1e-6);
    next_pos_us_ += def_.position_period_us;
  }
  if (x.t_us >= next_att_us_) {
    attitudeLoop(x);
    next_att_us_ += def_.attitude_period_us;
  }
  if (x.t_us >= next_rate_us_) {
    rateLoop(x, def_.rate_period_us * 1e-6);
    out_ = mix(x.battery_voltage_V);
    next_rate_us_ += def_.rate_period_us;
  }
  return out_;
}

void FlightController::positionLoop(const StateEstimate& x, const Setpoint& sp, double dt) {
  const AirframeDef& a = def_.airframe;
  const double f_total_max = 4.0 * a.max_thrust_per_motor_N;
  const bool entered = sp.form != form_;
  form_ = sp.form;
  if (sp.form == SetpointForm::Attitude) {  // the attitude and the collective as given
    q_sp_ = sp.q_WB.normalized();
    collective_N_ = std::clamp(sp.thrust, 0.0, 1.0) * f_total_max;
    vel_int_.setZero();
    vel_prev_ = x.v_WB;
    return;
  }
  Eigen::Vector3d v_sp = sp.v_ff_WB;
  if (sp.form == SetpointForm::Velocity) {  // the yaw setpoint turns at the given rate
    yaw_sp_ = wrapPi((entered ? yawOf(x.q_WB) : yaw_sp_) + sp.yaw_rate_radps * dt);
  } else {
    const Eigen::Vector3d e_p = sp.p_WB - x.p_WB;
    v_sp = Eigen::Vector3d(def_.pos_p_xy * e_p.x(), def_.pos_p_xy * e_p.y(), def_.pos_p_z * e_p.z()) + sp.v_ff_WB;
    yaw_sp_ = sp.yaw_rad;
  }
  const double vxy = v_sp.head<2>().norm();
  if (vxy > def_.max_vel_xy_mps) v_sp.head<2>() *= def_.max_vel_xy_mps / vxy;
  v_sp.z() = std::clamp(v_sp.z(), -def_.max_vel_down_mps, def_.max_vel_up_mps);
  vel_sp_ = v_sp;

  const Eigen::Vector3d e_v = v_sp - x.v_WB;
  const Eigen::Vector3d acc_meas = (x.v_WB - vel_prev_) / dt;
  vel_prev_ = x.v_WB;
  acc_filt_ += lowPassAlpha(dt, def_.vel_d_cutoff_hz) * (acc_meas - acc_filt_);

  const Eigen::Vector3d kp(def_.vel_p_xy, def_.vel_p_xy, def_.vel_p_z);
  const Eigen::Vector3d kd(def_.vel_d_xy, def_.vel_d_xy, def_.vel_d_z);
  // The D term acts on the velocity error's rate: a commanded acceleration is not damped.
  Eigen::Vector3d a_ff = sp.a_ff_WB;
  a_ff.head<2>() += a.drag_per_speed_1ps * sp.v_ff_WB.head<2>();
  const Eigen::Vector3d acc_sp = kp.cwiseProduct(e_v) + vel_int_ - kd.cwiseProduct(acc_filt_ - sp.a_ff_WB) + a_ff;

  const double f_min = def_.min_collective * f_total_max;
  Eigen::Vector3d f_W = a.mass_kg * (acc_sp + Eigen::Vector3d(0, 0, kGravity));
  bool sat_z = false, sat_xy = false;
  if (f_W.z() < f_min) {
    f_W.z() = f_min;
    sat_z = true;
  }
  const double max_h = f_W.z() * std::tan(radians(def_.max_tilt_deg));
  const double h = f_W.head<2>().norm();
  if (h > max_h) {
    f_W.head<2>() *= max_h / h;
    sat_xy = true;
  }
  if (f_W.norm() > f_total_max) {
    f_W *= f_total_max / f_W.norm();
    sat_z = sat_xy = true;
  }
  collective_N_ = f_W.norm();
  q_sp_ = attitudeFromThrust(f_W, yaw_sp_);

  // Anti-windup: integrate only along axes that are not saturated, and clamp.
  const Eigen::Vector3d ki(def_.vel_i_xy, def_.vel_i_xy, def_.vel_i_z);
  Eigen::Vector3d d_int = ki.cwiseProduct(e_v) * dt;
  if (sat_xy) d_int.head<2>().setZero();
  if (sat_z) d_int.z() = 0.0;
  vel_int_ = (vel_int_ + d_int).cwiseMax(-def_.vel_i_limit_mps2).cwiseMin(def_.vel_i_limit_mps2);
}

void FlightController::attitudeLoop(const StateEstimate& x) {
  const Eigen::Quaterniond q = x.q_WB.normalized();
  Eigen::Quaterniond qd = q_sp_;
  // PX4: first align the thrust axis, then blend in yaw with a reduced weight.
  const Eigen::Vector3d e_z = q * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e_z_d = qd * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond qd_red = Eigen::Quaterniond::FromTwoVectors(e_z, e_z_d) * q;
  const double yaw_w = std::clamp(def_.att_p_yaw / def_.att_p_roll, 0.0, 1.0);
  Eigen::Quaterniond q_mix = qd_red.inverse() * qd;
  if (q_mix.w() < 0) q_mix.coeffs() *= -1.0;
  const double w = std::clamp(q_mix.w(), -1.0, 1.0), z = std::clamp(q_mix.z(), -1.0, 1.0);
  qd = qd_red * Eigen::Quaterniond(std::cos(yaw_w * std::acos(w)), 0, 0, std::sin(yaw_w * std::asin(z)));
  const Eigen::Quaterniond qe = q.inverse() * qd;
  const Eigen::Vector3d eq = 2.0 * (qe.w() >= 0 ? 1.0 : -1.0) * qe.vec();
  Eigen::Vector3d rate = eq.cwiseProduct(Eigen::Vector3d(def_.att_p_roll, def_.att_p_pitch, def_.att_p_yaw));
  const double rp_max = radians(def_.max_rate_rp_degps);
  const double y_max = radians(def_.max_rate_yaw_degps);
  rate.x() = std::clamp(rate.x(), -rp_max, rp_max);
  rate.y() = std::clamp(rate.y(), -rp_max, rp_max);
  rate.z() = std::clamp(rate.z(), -y_max, y_max);
  rate_sp_ = rate;
}

void FlightController::rateLoop(const StateEstimate& x, double dt) {
  const Eigen::Vector3d e = rate_sp_ - x.w_WB_B;
  const Eigen::Vector3d dw = (x.w_WB_B - rate_prev_) / dt;
  rate_prev_ = x.w_WB_B;
  rate_d_filt_ += lowPassAlpha(dt, def_.rate_d_cutoff_hz) * (dw - rate_d_filt_);
  const Eigen::Vector3d kp(def_.rate_p_rp, def_.rate_p_rp, def_.rate_p_yaw);
  const Eigen::Vector3d ki(def_.rate_i_rp, def_.rate_i_rp, def_.rate_i_yaw);
  const Eigen::Vector3d kd(def_.rate_d_rp, def_.rate_d_rp, def_.rate_d_yaw);
  torque_n_ = (kp.cwiseProduct(e) + rate_int_ - kd.cwiseProduct(rate_d_filt_)).cwiseMax(-1.0).cwiseMin(1.0);
  if (!saturated_) {
    rate_int_ = (rate_int_ + ki.cwiseProduct(e) * dt).cwiseMax(-def_.rate_i_limit).cwiseMin(def_.rate_i_limit);
  }
}

MotorCommand FlightController::mix(double battery_voltage_V) {
  const double t_max = def_.airframe.max_thrust_per_motor_N;
  // Battery compensation (PX4 MC_BAT_SCALE_EN): full-throttle thrust goes with V^2.
  const double v_ratio = battery_voltage_V > 0 ? battery_voltage_V / def_.airframe.thrust_reference_voltage_V : 1.0;
  const double t_full = t_max * v_ratio * v_ratio;
  const Eigen::Vector3d tau = torque_n_.cwiseProduct(tau_max_Nm_);
  const Eigen::Vector4d t_f = mix_inv_ * Eigen::Vector4d(collective_N_, 0, 0, 0);
  Eigen::Vector4d t_rp = mix_inv_ * Eigen::Vector4d(0, tau.x(), tau.y(), 0);
  const Eigen::Vector4d t_y = mix_inv_ * Eigen::Vector4d(0, 0, 0, tau.z());
  saturated_ = false;
  // Roll and pitch first: scale them down if they alone exceed the motor range.
  const double rp_range = t_rp.maxCoeff() - t_rp.minCoeff();
  if (rp_range > t_max) {
    t_rp *= t_max / rp_range;
    saturated_ = true;
  }
  // Then move the collective so the roll/pitch demand fits.
  Eigen::Vector4d t = t_f + t_rp;
  if (t.maxCoeff() > t_max) {
    t.array() -= t.maxCoeff() - t_max;
    saturated_ = true;
  }
  if (t.minCoeff() < 0.0) {
    t.array() -= t.minCoeff();
    saturated_ = true;
  }
  // Yaw last, with the largest share that fits.
  double s = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (t_y[i] > 0 && t[i] + t_y[i] > t_max) s = std::min(s, (t_max - t[i]) / t_y[i]);
    if (t_y[i] < 0 && t[i] + t_y[i] < 0.0) s = std::min(s, -t[i] / t_y[i]);
  }
  s = std::max(s, 0.0);
  if (s < 1.0) saturated_ = true;
  t += s * t_y;
  MotorCommand m;
  for (int i = 0; i < 4; ++i) m.u[i] = std::sqrt(std::clamp(t[i] / t_full, 0.0, 1.0));  // thrust ~ u^2
  return m;
}

}  // namespace adit::autonomy
