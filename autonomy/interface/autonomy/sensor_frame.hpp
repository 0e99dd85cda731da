#pragma once
// What the onboard computer receives from its sensors, in its own terms (no engine types).
// A SensorFrame holds the samples that arrived in one tick; each carries its timestamp.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace adit::autonomy {

struct ImuSample {  // flight controller IMU, body frame
  std::uint64_t t_us = 0;
  Eigen::Vector3d accel_B = Eigen::Vector3d::Zero();  // specific force, m/s^2 (at rest: +g up)
  Eigen::Vector3d gyro_B = Eigen::Vector3d::Zero();   // rad/s
};

struct VioSample {  // tracking camera (T265): pose and velocity of the body
  std::uint64_t t_us = 0;
  bool tracking = true;  // false: tracking lost, pose and velocity are stale
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
};

struct CompassSample {
  std::uint64_t t_us = 0;
  double heading_rad = 0.0;  // yaw of the body x axis from world x, counter-clockwise
};

struct BatterySample {
  std::uint64_t t_us = 0;
  double voltage_V = 0.0, current_A = 0.0;
};

struct DepthImage {  // depth camera (L515): z-depth per pixel, NaN where there is no return
  std::uint64_t t_us = 0;
  std::uint64_t seq = 0;  // the frame's number since the camera started (0, 1, 2, ... at its rate)
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double min_range_m = 0.0, max_range_m = 0.0;
  Eigen::Isometry3d T_BC = Eigen::Isometry3d::Identity();  // optical frame (z fwd, x right, y down)
  std::vector<float> depth_m;  // width * height, top row first
  // 1: every pixel measured. k >= 2: only the pixels (k/2 + k i, k/2 + k j) were made (what a
  // reader of that grid asked for, ClientHello::depth_pixel_stride); the rest read NaN.
  int pixel_stride = 1;
  bool measured(int u, int v) const {
    const int o = pixel_stride / 2;
    return pixel_stride <= 1 || ((u - o) % pixel_stride == 0 && (v - o) % pixel_stride == 0 && u >= o && v >= o);
  }
};

struct ColorImage {  // the RGB camera (the L515's colour sensor): 8-bit, top row first
  std::uint64_t t_us = 0;
  std::uint64_t seq = 0;  // the frame's number at the camera's rate
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Isometry3d T_BC = Eigen::Isometry3d::Identity();  // optical frame (z fwd, x right, y down)
  std::vector<std::uint8_t> rgb;                           // width * height * 3: red, green, blue
  // With segmentation on, width * height * 3: semantic class, material id, instance per pixel
  // (0: nothing); empty otherwise.
  std::vector<std::uint8_t> labels;
};

struct Detection {             // one person seen by the onboard detector
  double azimuth_rad = 0.0;    // left of the optical axis is positive
  double elevation_rad = 0.0;  // above the optical axis is positive
  double range_m = 0.0;
  double height_m = 0.0;  // apparent height
  double confidence = 0.0;
};

// The unit direction to a detection in the optical frame (z forward, x right, y down).
inline Eigen::Vector3d direction_C(const Detection& d) {
  return Eigen::Vector3d(-std::tan(d.azimuth_rad), -std::tan(d.elevation_rad), 1.0).normalized();
}

struct DetectionSample {
  std::uint64_t t_us = 0;  // capture time of the image the detections come from
  Eigen::Isometry3d T_BC = Eigen::Isometry3d::Identity();
  std::vector<Detection> detections;
};

struct SensorFrame {
  std::uint64_t t_us = 0;
  std::optional<ImuSample> imu;
  std::optional<VioSample> vio;
  std::optional<CompassSample> compass;
  std::optional<BatterySample> battery;
  const DepthImage* depth = nullptr;  // valid until the next frame; null when none arrived
  const ColorImage* rgb = nullptr;    // likewise (sensors { rgb = { enabled = true } })
  std::optional<DetectionSample> detections;
};

}  // namespace adit::autonomy
