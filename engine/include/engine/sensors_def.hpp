#pragma once
// The onboard sensors as configured: rates in whole hertz, noise, mounting. Defaults are the
// study's (L515 depth, T265 tracking, PX4 IMU and compass) and RotorS's ADIS16448 figures.
#include <Eigen/Geometry>
#include <string>

#include "engine/camera_model.hpp"

namespace adit {

struct DepthCameraDef {  // Intel RealSense L515
  bool enabled = true;
  int rate_hz = 30;
  CameraModel camera{320, 240, 70.0, 55.0, 0.05, 60.0};
  double min_range_m = 0.25, max_range_m = 9.0;
  double noise_base_m = 0.002, noise_quadratic_per_m = 0.0025;  // sigma(r) = base + k r^2
  // Reflective surfaces return only near normal incidence (a glint within reflective_specular_deg);
  // elsewhere a pixel returns nothing (dropout) or a multipath phantom behind the surface
  // (garbage), else a true return.
  double reflective_specular_deg = 12.0;
  double reflective_dropout = 0.8, reflective_garbage = 0.15;
  double absorbing_dropout = 0.9;
  Eigen::Vector3d p_BC = Eigen::Vector3d(0.10, 0.0, 0.0);  // mounted at the front, looking forward
  double pitch_deg = 0.0;                                  // + looks down
};

struct RgbCameraDef {    // the L515's RGB sensor, also the detector's image
  bool enabled = false;  // raw RGB frames for the loop; the video renders its own
  bool segmentation = false;  // with each RGB frame, its labels (class, material, instance)
  int rate_hz = 10;
  CameraModel camera{424, 240, 70.0, 43.0, 0.05, 60.0};
  Eigen::Vector3d p_BC = Eigen::Vector3d(0.10, 0.0, 0.02);
};

struct DetectorDef {  // a learned person detector on the RGB stream
  bool enabled = true;
  int rate_hz = 10;
  double recall = 0.9;  // chance a visible person is reported in a frame
  double false_positives_per_frame = 0.02;
  double max_range_m = 10.0;
  double latency_s = 0.1;
  int min_pixels = 40;
  double bearing_noise_rad = 0.01, range_noise_frac = 0.05;
};

struct VioDef {  // Intel RealSense T265
  bool enabled = true;
  int rate_hz = 200;
  double position_noise_m = 0.003, velocity_noise_mps = 0.01, attitude_noise_rad = 0.002;
  double drift_per_m = 0.01;  // position drift grows ~1 % of the distance flown
  double yaw_drift_rad_per_m = 0.001;
  double drift_correlation_m = 10.0;  // distance over which the drift direction wanders
  bool tracking_loss = false;         // lose tracking when the view is featureless
  double featureless_fraction = 0.8;
  // A slow error in x and y that wanders in time even at rest (Ornstein-Uhlenbeck: rms
  // wander_m, correlation time wander_time_s). It lumps what makes a real vehicle wander
  // in hover on its tracking camera; fitted to the hover wind test (the vehicle files).
  double wander_m = 0.0, wander_time_s = 5.0;
  // Age of each pose when it reaches the estimator, which fuses it as current.
  double latency_s = 0.0;
};

struct ImuDef {  // ADIS16448 figures from RotorS
  bool enabled = true;
  int rate_hz = 500;
  double gyro_noise_density = 3.39e-4, gyro_bias_walk = 3.88e-5;  // rad/s/sqrt(Hz), rad/s^2/sqrt(Hz)
  double accel_noise_density = 4.0e-3, accel_bias_walk = 6.0e-3;  // m/s^2/sqrt(Hz), m/s^3/sqrt(Hz)
};

struct CompassDef {
  bool enabled = true;
  int rate_hz = 50;
  double heading_noise_rad = 0.02;
};

struct BatterySensorDef {
  bool enabled = true;
  int rate_hz = 10;
  double voltage_noise_V = 0.01, current_noise_A = 0.1;
};

struct SensorsDef {
  DepthCameraDef depth;
  RgbCameraDef rgb;
  DetectorDef detector;
  VioDef vio;
  ImuDef imu;
  CompassDef compass;
  BatterySensorDef battery;
};

// Throws InputError naming path.key ("sensors.depth.max_range") for values the sensors
// cannot work with. SensorSuite's constructor calls it; so does the scenario loader.
void validateSensors(const SensorsDef& s, const std::string& path = "sensors");

// Camera pose in the body frame for a camera looking along body x (optical frame:
// z forward, x right, y down), pitched down by pitch_deg.
Eigen::Isometry3d forwardCamera(const Eigen::Vector3d& p_BC, double pitch_deg);

}  // namespace adit
