// The sensors' Defs: where a forward camera sits, and what values the sensors can work with.
#include "engine/sensors_def.hpp"

#include <string>

#include "autonomy/geometry.hpp"
#include "engine/errors.hpp"

namespace adit {
namespace {

void checkRate(const DefCheck& c, int rate_hz) {
  if (rate_hz < 1 || rate_hz > 10000) c.fail("rate", "expected whole hertz in 1..10000");
}

void checkCamera(const DefCheck& c, const CameraModel& m) {
  if (m.width < 8 || m.height < 8 || m.width > 4096 || m.height > 4096)
    c.fail("width", "image size must be within 8..4096 pixels");
  c.positive("hfov", m.hfov_deg);
  c.positive("vfov", m.vfov_deg);
  if (m.hfov_deg >= 170 || m.vfov_deg >= 170) c.fail("hfov", "field of view must be below 170 deg");
  c.positive("near", m.near_m);
  if (!(m.far_m > m.near_m) || !std::isfinite(m.far_m)) c.fail("far", "must exceed near");
}

void checkDepth(const DepthCameraDef& d, const std::string& path) {
  const DefCheck c(path);
  checkRate(c, d.rate_hz);
  checkCamera(c, d.camera);
  c.positive("min_range", d.min_range_m);
  c.positive("max_range", d.max_range_m);
  if (d.max_range_m <= d.min_range_m) c.fail("max_range", "must exceed min_range");
  c.atLeastZero("noise", d.noise_base_m);
  c.atLeastZero("noise_per_m2", d.noise_quadratic_per_m);
  c.fraction("reflective_dropout", d.reflective_dropout);
  c.fraction("reflective_garbage", d.reflective_garbage);
  c.fraction("absorbing_dropout", d.absorbing_dropout);
  if (d.reflective_dropout + d.reflective_garbage > 1.0)
    c.fail("reflective_garbage", "dropout + garbage must not exceed 1");
  c.within("pitch", d.pitch_deg, -90.0, 90.0, "expected -90..90 deg");
  c.finite("mount", d.p_BC);
}

void checkDetector(const DetectorDef& d, const std::string& path) {
  const DefCheck c(path);
  checkRate(c, d.rate_hz);
  c.fraction("recall", d.recall);
  c.within("false_positives", d.false_positives_per_frame, 0.0, 5.0, "expected 0..5 per frame");
  c.positive("max_range", d.max_range_m);
  c.within("latency", d.latency_s, 0.0, 5.0, "expected 0..5 s");
  if (d.min_pixels < 0) c.fail("min_pixels", "must be >= 0");
}

void checkVio(const VioDef& d, const std::string& path) {
  const DefCheck c(path);
  checkRate(c, d.rate_hz);
  c.atLeastZero("position_noise", d.position_noise_m);
  c.atLeastZero("velocity_noise", d.velocity_noise_mps);
  c.atLeastZero("attitude_noise", d.attitude_noise_rad);
  c.atLeastZero("drift", d.drift_per_m);
  c.atLeastZero("yaw_drift", d.yaw_drift_rad_per_m);
  c.positive("drift_correlation", d.drift_correlation_m);
  c.fraction("featureless_fraction", d.featureless_fraction);
  c.atLeastZero("wander", d.wander_m);
  c.positive("wander_time", d.wander_time_s);
  c.atLeastZero("latency", d.latency_s);
}

void checkImu(const ImuDef& d, const std::string& path) {
  const DefCheck c(path);
  checkRate(c, d.rate_hz);
  c.atLeastZero("gyro_noise", d.gyro_noise_density);
  c.atLeastZero("accel_noise", d.accel_noise_density);
  c.atLeastZero("gyro_bias_walk", d.gyro_bias_walk);
  c.atLeastZero("accel_bias_walk", d.accel_bias_walk);
}

}  // namespace

void validateSensors(const SensorsDef& s, const std::string& path) {
  checkDepth(s.depth, path + ".depth");
  const DefCheck rgb(path + ".rgb");
  checkRate(rgb, s.rgb.rate_hz);
  checkCamera(rgb, s.rgb.camera);
  rgb.finite("mount", s.rgb.p_BC);
  if (s.rgb.segmentation && !s.rgb.enabled) rgb.fail("segmentation", "needs the RGB camera: rgb = { enabled = true }");
  checkDetector(s.detector, path + ".detector");
  checkVio(s.vio, path + ".vio");
  checkImu(s.imu, path + ".imu");
  const DefCheck compass(path + ".compass");
  checkRate(compass, s.compass.rate_hz);
  compass.atLeastZero("noise", s.compass.heading_noise_rad);
  const DefCheck battery(path + ".battery");
  checkRate(battery, s.battery.rate_hz);
  battery.atLeastZero("voltage_noise", s.battery.voltage_noise_V);
  battery.atLeastZero("current_noise", s.battery.current_noise_A);
}

Eigen::Isometry3d forwardCamera(const Eigen::Vector3d& p_BC, double pitch_deg) {
  Eigen::Matrix3d R0;
  R0.col(0) = -Eigen::Vector3d::UnitY();  // image right = body right
  R0.col(1) = -Eigen::Vector3d::UnitZ();  // image down = body down
  R0.col(2) = Eigen::Vector3d::UnitX();   // optical axis = body forward
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(p_BC);
  T.rotate(Eigen::AngleAxisd(radians(pitch_deg), Eigen::Vector3d::UnitY()) * R0);
  return T;
}

}  // namespace adit
