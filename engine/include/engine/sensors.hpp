#pragma once
// The sensor suite: samples the world at each sensor's rate in the lockstep clock, with its
// own seeded noise, and hands the autonomy a SensorFrame. Cameras render through a Scene.
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "autonomy/sensor_frame.hpp"
#include "engine/rng.hpp"
#include "engine/scene.hpp"
#include "engine/sensors_def.hpp"

namespace adit {

// A rate in hertz as due times in whole microseconds: sample n is due at n * 1e6 / rate.
class RateSchedule {
 public:
  explicit RateSchedule(int rate_hz) : rate_(rate_hz) {}
  bool due(std::uint64_t t_us);  // true once per sample, at the first tick at or after its time
 private:
  std::uint64_t rate_;
  std::uint64_t n_ = 0;
};

// Who reads a due depth frame, and which of its pixels.
struct DepthDemand {
  // The autonomy's frame: 0 none, 1 every pixel, k >= 2 only the pixels (k/2 + k i, k/2 + k j)
  // (the rest read NaN; DepthImage::pixel_stride says so).
  int autonomy_stride = 0;
  bool whole = false;  // a whole frame for observers (video, face coverage, a bag), made apart
};

class SensorSuite {
 public:
  // Each sensor draws from its own stream of the run's seed (autonomy/seed_tree.hpp).
  SensorSuite(const SensorsDef& def, Scene* scene, std::uint64_t run_seed);
  // Samples what is due after the world's latest step. scene may be null when no camera is on.
  const autonomy::SensorFrame& sample(const World& w);
  // Who reads the depth camera: asked with each due frame's number. A frame nobody uses is
  // numbered but not rendered (frame.depth stays null). Every pixel's noise is its own draw,
  // keyed by the frame's number and the pixel's, so skipping frames or pixels, or making a
  // whole frame for an observer besides the autonomy's grid, changes nothing in what the
  // autonomy reads. Without a demand every frame is made whole, for the autonomy.
  void setDepthDemand(std::function<DepthDemand(std::uint64_t seq)> wanted) { depth_demand_ = std::move(wanted); }
  // This tick's whole depth frame, or null: the autonomy's when it reads every pixel, else
  // the one made for observers.
  const autonomy::DepthImage* wholeDepth() const { return whole_now_; }
  std::uint64_t depthFramesDue() const { return depth_seq_; }
  std::uint64_t depthFramesRendered() const { return depth_rendered_; }

  const autonomy::DepthImage& lastDepth() const { return *last_whole_; }  // the last whole frame made
  const RenderOutput& lastDepthLabels() const { return depth_render_; }
  const RenderOutput& lastRgb() const { return rgb_render_; }
  const RenderOutput& lastSegmentation() const { return seg_render_; }
  const SensorsDef& def() const { return def_; }
  double distanceFlown() const { return distance_m_; }
  const Eigen::Vector3d& vioDrift() const { return drift_; }
  // Wall seconds spent rendering and post-processing camera images, for benchmarks.
  double renderSeconds() const { return render_s_; }

 private:
  void sampleDepth(const World& w, std::uint64_t t_us, int stride, autonomy::DepthImage& img, RenderOutput& render);
  void sampleDetections(const World& w, std::uint64_t t_us);
  void sampleVio(const World& w, std::uint64_t t_us);
  void sampleImu(const World& w, std::uint64_t t_us);

  SensorsDef def_;
  Scene* scene_;
  std::function<DepthDemand(std::uint64_t)> depth_demand_;
  std::uint64_t depth_seq_ = 0, depth_rendered_ = 0, depth_seed_ = 0;
  Rng det_rng_, vio_rng_, imu_rng_, compass_rng_, battery_rng_, wander_rng_;
  void sampleRgb(const World& w, std::uint64_t t_us);
  RateSchedule depth_sched_, rgb_sched_, det_sched_, vio_sched_, imu_sched_, compass_sched_, battery_sched_;
  autonomy::SensorFrame frame_;
  autonomy::DepthImage depth_, whole_depth_;  // the autonomy's frame, an observers' whole one
  const autonomy::DepthImage* whole_now_ = nullptr;
  const autonomy::DepthImage* last_whole_ = &depth_;
  autonomy::ColorImage color_;
  std::uint64_t rgb_seq_ = 0;
  RenderOutput depth_render_, whole_render_, rgb_render_, seg_render_, rgb_labels_;
  RenderOutput beside_, below_;  // a grid's neighbour pixels, for the incidence angle
  std::deque<autonomy::DetectionSample> pending_;
  // VIO drift state
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero(), drift_dir_ = Eigen::Vector3d::Zero();
  double yaw_drift_ = 0.0, distance_m_ = 0.0;
  Eigen::Vector3d last_p_ = Eigen::Vector3d::Zero();
  bool have_last_p_ = false;
  autonomy::VioSample last_vio_;
  Eigen::Vector2d wander_ = Eigen::Vector2d::Zero();  // unit-variance OU state
  // Poses measured but not yet delivered (latency), oldest first; sized at construction.
  std::vector<autonomy::VioSample> vio_queue_;
  std::size_t vio_head_ = 0, vio_count_ = 0;
  // IMU state
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero(), accel_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d imu_prev_v_ = Eigen::Vector3d::Zero();
  std::uint64_t imu_prev_t_us_ = 0;
  double render_s_ = 0.0;
};

}  // namespace adit
