#pragma once
// The companion-computer boundary (docs/external-autonomy.md): what the companion computer
// (the planner, the mapper, the people tracker) gets from its sensors and the flight
// controller, and what it sends back. Plain data: the in-process onboard stack and the wire
// protocol (protocol/companion.proto) both speak it, so a stack in another process sees
// exactly what the built-in one sees.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "autonomy/sensor_frame.hpp"
#include "autonomy/state_estimate.hpp"

namespace adit::autonomy {

// The companion protocol's version: the hello carries it, a client speaking another is
// refused with both numbers.
inline constexpr std::uint32_t kCompanionProtocolVersion = 1;

struct CameraInfo {  // a camera as the companion is configured for it
  std::string name;  // "depth", "rgb"
  bool enabled = false;
  int rate_hz = 0, width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  double min_range_m = 0, max_range_m = 0;                 // depth only
  Eigen::Isometry3d T_BC = Eigen::Isometry3d::Identity();  // optical frame in the body frame
};

// The run's configuration, sent once before the first exchange.
struct CompanionConfig {
  std::uint32_t protocol_version = kCompanionProtocolVersion;
  std::string scenario;
  std::uint64_t seed = 0;
  std::uint32_t physics_rate_hz = 1000;
  double mass_kg = 0, max_thrust_N = 0;  // the vehicle, as the flight controller knows it
  double max_speed_xy_mps = 0, max_speed_up_mps = 0, max_speed_down_mps = 0, max_tilt_deg = 0;
  int imu_rate_hz = 0, vio_rate_hz = 0, compass_rate_hz = 0, battery_rate_hz = 0, detector_rate_hz = 0;
  CameraInfo depth, rgb;
  bool segmentation = false;                         // RGB frames carry labels
  Eigen::Vector3d home_W = Eigen::Vector3d::Zero();  // where the vehicle stands at the start (PX4's home)
  double home_yaw_rad = 0.0;
  bool ground_truth = false;  // the scenario asked for the evaluation channel
  // Named settings for the stack (the built-in one reads `planner.*`, `mapping.*`, `tracker.*`).
  std::vector<std::pair<std::string, double>> parameters;
};

// What the client answers the hello with.
struct ClientHello {
  std::uint32_t protocol_version = kCompanionProtocolVersion;
  std::string name;            // the stack's name, for the report
  int rate_hz = 0;             // exchanges per second of simulated time
  int depth_every_nth = 0;     // depth frames it wants: every nth (0: none, 1: all)
  // The pixels of those frames it reads: 0 or 1 all; k >= 2 only (k/2 + k i, k/2 + k j), the
  // rest then read NaN (DepthImage::pixel_stride). A frame costs about 1/k^2 of a whole one.
  int depth_pixel_stride = 0;
  int rgb_every_nth = 0;       // RGB frames (with their labels when segmentation is on) likewise
  bool shared_images = false;  // the transport's concern: it maps images from shared memory
};

// The flight controller's status, as PX4 reports it to the companion.
struct FcStatus {
  bool armed = false, landed = true;
  bool offboard = false;        // the companion's setpoints are flown (an autonomy step runs)
  bool estimate_valid = false;  // the local position estimate has a fix
  double battery_voltage_V = 0.0, battery_remaining = 0.0;  // fraction 0..1
};

struct StampedDepth {  // a depth image with the estimate at its capture
  DepthImage image;
  StateEstimate x;
  bool pose_valid = false;
};

struct StampedColor {  // an RGB frame with the estimate at its arrival
  ColorImage image;
  StateEstimate x;
  bool pose_valid = false;
};

struct StampedDetections {
  DetectionSample sample;
  StateEstimate x;  // the estimate when the detections arrived
  bool pose_valid = false;
};

struct GroundTruth {  // only with CompanionConfig::ground_truth: for evaluation clients
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero(), v_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
};

// adit -> client: everything since the last exchange, then the state now.
struct CompanionInput {
  std::uint64_t t_us = 0;
  StateEstimate x;  // the flight controller's local position estimate now
  FcStatus status;
  std::vector<ImuSample> imu;
  std::vector<VioSample> vio;
  std::vector<CompassSample> compass;
  std::vector<BatterySample> battery;
  std::vector<StampedDepth> depth;
  std::vector<StampedColor> rgb;
  std::vector<StampedDetections> detections;
  bool has_truth = false;
  GroundTruth truth;
  void clearSamples() {
    imu.clear();
    vio.clear();
    compass.clear();
    battery.clear();
    depth.clear();
    rgb.clear();
    detections.clear();
  }
};

enum class VehicleCommand { None, Arm, Disarm, Land };

// client -> adit.
struct CompanionOutput {
  bool has_setpoint = false;  // false: keep the last one (PX4 holds it)
  Setpoint setpoint;          // its `armed` is not read: arming is a command
  VehicleCommand command = VehicleCommand::None;
  bool finished = false;                               // the companion's task is done: the mission goes on
  std::vector<std::string> states_entered;             // states entered since the last exchange, in order
  std::vector<std::pair<std::string, double>> values;  // named numbers for report.json
  bool want_all_depth = false;                         // every depth frame until it says otherwise
};

}  // namespace adit::autonomy
