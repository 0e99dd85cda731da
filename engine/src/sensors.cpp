#include "engine/sensors.hpp"
#include "engine/errors.hpp"
#include "autonomy/geometry.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

namespace adit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Standard normal quantiles at 2^16 evenly spaced probabilities (Acklam's rational
// approximation of the inverse CDF): 16 bits of a pixel's draw give its normal, which keeps
// per-pixel noise cheap and identical everywhere.
const std::array<float, 65536>& normalTable() {
  static const std::array<float, 65536> table = [] {
    std::array<float, 65536> t{};
    const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                        1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
    const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02, 6.680131188771972e+01,
                        -1.328068155288572e+01};
    const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                        -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
    const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00};
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double p = (i + 0.5) / t.size();
      double x;
      if (p < 0.02425) {
        const double q = std::sqrt(-2 * std::log(p));
        x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
      } else if (p > 1 - 0.02425) {
        const double q = std::sqrt(-2 * std::log(1 - p));
        x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
            ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
      } else {
        const double q = p - 0.5, r = q * q;
        x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
            (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
      }
      t[i] = static_cast<float>(x);
    }
    return t;
  }();
  return table;
}

// One pixel's reading of a surface of class cls at true depth z (within range), from the
// pixel's own 64-bit draw h: its low 16 bits pick the normal of the range noise, the next 24
// and the top 24 are the uniforms of the reflective and absorbing models. incidenceCos() is
// asked only on a reflective surface (it may render the pixel's neighbours).
template <class IncidenceCos>
float readPixel(const DepthCameraDef& d, float z, MaterialClass cls, std::uint64_t h, double cos_specular,
                const std::array<float, 65536>& normal, IncidenceCos&& incidenceCos) {
  constexpr double k24 = 0x1.0p-24;
  const double u1 = static_cast<double>(h >> 16 & 0xffffff) * k24, u2 = static_cast<double>(h >> 40) * k24;
  if (cls == MaterialClass::Reflective && incidenceCos() < cos_specular) {
    if (u1 < d.reflective_dropout) return std::numeric_limits<float>::quiet_NaN();
    if (u1 < d.reflective_dropout + d.reflective_garbage)  // multipath: off the mirror, from further away
      return static_cast<float>(std::min<double>(d.max_range_m, z * (1.2 + 1.3 * u2)));
  } else if (cls == MaterialClass::Absorbing && u1 < d.absorbing_dropout) {
    return std::numeric_limits<float>::quiet_NaN();
  }
  const double sigma = d.noise_base_m + d.noise_quadratic_per_m * z * z;
  return static_cast<float>(z + sigma * normal[h & 0xffff]);
}

Eigen::Vector3d gaussian3(Rng& r) { return Eigen::Vector3d(r.normal(), r.normal(), r.normal()); }

}  // namespace

bool RateSchedule::due(std::uint64_t t_us) {
  if (rate_ == 0 || t_us * rate_ < n_ * 1000000ull) return false;
  ++n_;
  return true;
}

SensorSuite::SensorSuite(const SensorsDef& def, Scene* scene, std::uint64_t run_seed)
    : def_(validated(def, "sensors", validateSensors)),
      scene_(scene),
      depth_seed_(streamSeed(run_seed, Stream::Depth)),
      det_rng_(Rng::stream(run_seed, Stream::Detector)),
      vio_rng_(Rng::stream(run_seed, Stream::Vio)),
      imu_rng_(Rng::stream(run_seed, Stream::Imu)),
      compass_rng_(Rng::stream(run_seed, Stream::Compass)),
      battery_rng_(Rng::stream(run_seed, Stream::Battery)),
      wander_rng_(Rng::stream(run_seed, Stream::VioWander)),
      depth_sched_(def.depth.enabled ? def.depth.rate_hz : 0),
      rgb_sched_(def.rgb.enabled ? def.rgb.rate_hz : 0),
      det_sched_(def.detector.enabled ? def.detector.rate_hz : 0),
      vio_sched_(def.vio.enabled ? def.vio.rate_hz : 0),
      imu_sched_(def.imu.enabled ? def.imu.rate_hz : 0),
      compass_sched_(def.compass.enabled ? def.compass.rate_hz : 0),
      battery_sched_(def.battery.enabled ? def.battery.rate_hz : 0) {
  const CameraModel& c = def.depth.camera;
  depth_.width = c.width;
  depth_.height = c.height;
  depth_.fx = c.fx();
  depth_.fy = c.fy();
  depth_.cx = c.cx();
  depth_.cy = c.cy();
  depth_.min_range_m = def.depth.min_range_m;
  depth_.max_range_m = def.depth.max_range_m;
  depth_.T_BC = forwardCamera(def.depth.p_BC, def.depth.pitch_deg);
  depth_.depth_m.assign(static_cast<std::size_t>(c.width) * c.height, std::numeric_limits<float>::quiet_NaN());
  whole_depth_ = depth_;
  drift_dir_ = gaussian3(vio_rng_) / std::sqrt(3.0);
  if (def.vio.wander_m > 0) wander_ = Eigen::Vector2d(wander_rng_.normal(), wander_rng_.normal());
  const auto delay = static_cast<std::size_t>(std::llround(def.vio.latency_s * def.vio.rate_hz));
  vio_queue_.resize(delay + 1);
}

const autonomy::SensorFrame& SensorSuite::sample(const World& w) {
  const std::uint64_t t_us = w.tick() * w.dtMicros();
  frame_.t_us = t_us;
  frame_.imu.reset();
  frame_.vio.reset();
  frame_.compass.reset();
  frame_.battery.reset();
  frame_.depth = nullptr;
  frame_.rgb = nullptr;
  frame_.detections.reset();
  whole_now_ = nullptr;
  DepthDemand want;
  if (depth_sched_.due(t_us)) {
    const std::uint64_t seq = depth_seq_++;
    want = depth_demand_ ? depth_demand_(seq) : DepthDemand{1, false};
    if (want.autonomy_stride == 1) want.whole = false;  // the autonomy's frame is whole: theirs too
    depth_.seq = whole_depth_.seq = seq;
  }
  const bool depth_due = want.autonomy_stride > 0 || want.whole;
  const bool rgb_due = rgb_sched_.due(t_us);
  const bool det_due = det_sched_.due(t_us);
  if ((depth_due || rgb_due || det_due) && scene_ != nullptr) {
    const auto t0 = std::chrono::steady_clock::now();
    scene_->update(w);
    scene_->setDroneVisible(false);  // onboard cameras do not see their own frame
    if (want.autonomy_stride > 0) {
      sampleDepth(w, t_us, want.autonomy_stride, depth_, depth_render_);
      frame_.depth = &depth_;
      if (want.autonomy_stride == 1) whole_now_ = last_whole_ = &depth_;
    }
    if (want.whole) {
      sampleDepth(w, t_us, 1, whole_depth_, whole_render_);
      whole_now_ = last_whole_ = &whole_depth_;
    }
    if (rgb_due) sampleRgb(w, t_us);
    if (det_due) sampleDetections(w, t_us);
    scene_->setDroneVisible(true);
    render_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  if (!pending_.empty() &&
      pending_.front().t_us + static_cast<std::uint64_t>(std::llround(def_.detector.latency_s * 1e6)) <= t_us) {
    frame_.detections = std::move(pending_.front());
    pending_.pop_front();
  }
  if (vio_sched_.due(t_us)) sampleVio(w, t_us);
  if (imu_sched_.due(t_us)) sampleImu(w, t_us);
  if (compass_sched_.due(t_us)) {
    double h = yawOf(w.drone().q_WB) + def_.compass.heading_noise_rad * compass_rng_.normal();
    h = std::atan2(std::sin(h), std::cos(h));  // not wrapPi(): see docs/architecture.md, "Geometry"
    frame_.compass = autonomy::CompassSample{t_us, h};
  }
  if (battery_sched_.due(t_us)) {
    const BatteryState& b = w.drone().battery;
    frame_.battery = autonomy::BatterySample{t_us, b.voltage_V + def_.battery.voltage_noise_V * battery_rng_.normal(),
                                             b.current_A + def_.battery.current_noise_A * battery_rng_.normal()};
  }
  return frame_;
}

// One depth frame, whole (stride 1) or only the pixels (k/2 + k i, k/2 + k j) of stride k,
// into img (the other pixels NaN). Each pixel's noise is its own 64-bit draw, childSeed of the
// frame's and the pixel's number: its low 16 bits pick the normal, the next 24 and the top 24
// are the uniforms of the reflective and absorbing models. A pixel therefore reads the same
// in a whole frame and in a grid (up to the renderer's rounding of its depth).
void SensorSuite::sampleDepth(const World& w, std::uint64_t t_us, int stride, autonomy::DepthImage& img,
                              RenderOutput& render) {
  const DepthCameraDef& d = def_.depth;
  const CameraModel& cam = d.camera;
  const int W = cam.width, H = cam.height;
  const int off = stride > 1 ? stride / 2 : 0;
  const Eigen::Isometry3d T_WC = w.drone().T_WB() * img.T_BC;
  Renderer& renderer = scene_->renderer();
  if (stride > 1)
    renderer.renderGrid(T_WC, cam, stride, off, off, Renderer::Pass::Labels, render);
  else
    renderer.render(T_WC, cam, Renderer::Pass::Labels, render);
  ++depth_rendered_;
  const std::uint64_t frame_key = childSeed(depth_seed_, img.seq);
  const std::array<float, 65536>& normal = normalTable();
  const auto& mats = materials();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int rw = render.width, rh = render.height;
  const double fx = cam.fx(), fy = cam.fy(), cx = cam.cx(), cy = cam.cy();
  const double cos_specular = std::cos(radians(d.reflective_specular_deg));
  // Back-projection of pixel (u, v) at depth z, in the camera frame.
  auto point = [&](int u, int v, double z) {
    return Eigen::Vector3d((u + 0.5 - cx) / fx * z, (v + 0.5 - cy) / fy * z, z);
  };
  // The surface's neighbours of grid pixel (i, j): the pixel right of it (left at the last
  // column) and below it (above at the last row); a grid's are two more grids one pixel
  // over, rendered only when a reflective pixel asks.
  const bool right = off + stride * (rw - 1) + 1 < W, down = off + stride * (rh - 1) + 1 < H;
  bool have_beside = stride == 1;
  auto depthBeside = [&](int i, int j, int di, int dj) -> double {
    if (stride == 1) return render.depth_m[static_cast<std::size_t>(j + dj) * rw + (i + di)];
    if (!have_beside) {
      renderer.renderGrid(T_WC, cam, stride, off + (right ? 1 : -1), off, Renderer::Pass::Labels, beside_);
      renderer.renderGrid(T_WC, cam, stride, off, off + (down ? 1 : -1), Renderer::Pass::Labels, below_);
      have_beside = true;
    }
    const RenderOutput& o = di != 0 ? beside_ : below_;
    return o.depth_m[static_cast<std::size_t>(j) * o.width + i];
  };
  // Cosine of the incidence angle at grid pixel (i, j), from the surface normal there.
  auto incidenceCos = [&](int i, int j, int u, int v, double z) {
    const Eigen::Vector3d p = point(u, v, z);
    const int su = stride == 1 ? (u + 1 < W ? 1 : -1) : (right ? 1 : -1);
    const int sv = stride == 1 ? (v + 1 < H ? 1 : -1) : (down ? 1 : -1);
    const Eigen::Vector3d du = (point(u + su, v, depthBeside(i, j, stride == 1 ? su : 1, 0)) - p) * su;
    const Eigen::Vector3d dv = (point(u, v + sv, depthBeside(i, j, 0, stride == 1 ? sv : 1)) - p) * sv;
    const Eigen::Vector3d nrm = du.cross(dv);
    const double den = nrm.norm() * p.norm();
    return den > 0 ? std::abs(nrm.dot(p)) / den : 0.0;
  };
  // A grid's other pixels read NaN; after a frame of the same grid they already do.
  if (stride > 1 && img.pixel_stride != stride) std::fill(img.depth_m.begin(), img.depth_m.end(), nan);
  img.pixel_stride = stride;
  for (int j = 0; j < rh; ++j)
    for (int i = 0; i < rw; ++i) {
      const int u = off + stride * i, v = off + stride * j;
      const std::size_t r = static_cast<std::size_t>(j) * rw + i;
      const std::size_t pixel = static_cast<std::size_t>(v) * W + u;
      const float z = render.depth_m[r];
      float out = nan;
      if (z >= d.min_range_m && z <= d.max_range_m) {
        const std::uint8_t m = render.rgba[4 * r + 1];
        const MaterialClass cls = m < mats.size() ? mats[m].cls : MaterialClass::Matte;
        out = readPixel(d, z, cls, childSeed(frame_key, pixel), cos_specular, normal,
                        [&] { return incidenceCos(i, j, u, v, z); });
      }
      img.depth_m[pixel] = out;
    }
  img.t_us = t_us;
}

// The RGB camera's frame for the loop, with its labels when segmentation is on. No random
// numbers: enabling it changes nothing else in the run.
void SensorSuite::sampleRgb(const World& w, std::uint64_t t_us) {
  const CameraModel& cam = def_.rgb.camera;
  const Eigen::Isometry3d T_BC = forwardCamera(def_.rgb.p_BC, 0.0);
  const Eigen::Isometry3d T_WC = w.drone().T_WB() * T_BC;
  scene_->renderer().render(T_WC, cam, Renderer::Pass::Lit, rgb_render_, false);
  autonomy::ColorImage& c = color_;
  c.t_us = t_us;
  c.seq = rgb_seq_++;
  c.width = cam.width;
  c.height = cam.height;
  c.fx = cam.fx();
  c.fy = cam.fy();
  c.cx = cam.cx();
  c.cy = cam.cy();
  c.T_BC = T_BC;
  const std::size_t n = static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height);
  c.rgb.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c.rgb[3 * i + k] = rgb_render_.rgba[4 * i + k];
  c.labels.clear();
  if (def_.rgb.segmentation) {
    scene_->renderer().render(T_WC, cam, Renderer::Pass::Labels, rgb_labels_, false);
    c.labels.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) c.labels[3 * i + k] = rgb_labels_.rgba[4 * i + k];
  }
  frame_.rgb = &color_;
}

void SensorSuite::sampleDetections(const World& w, std::uint64_t t_us) {
  const DetectorDef& d = def_.detector;
  const CameraModel& cam = def_.rgb.camera;
  const Eigen::Isometry3d T_BC = forwardCamera(def_.rgb.p_BC, 0.0);
  // Only where a person can be is drawn: the detector looks at nothing else, and the image is
  // the same there as a whole one. With nobody in view, nothing is drawn.
  const Eigen::Isometry3d T_WC = w.drone().T_WB() * T_BC;
  // A person wholly beyond the detector's range is never reported (its nearest pixel is
  // too far), so it needs no drawing; the margin is far above the depth buffer's rounding.
  const PixelRect where = scene_->renderer().footprint(T_WC, cam, SemanticClass::Person, d.max_range_m + 0.1);
  if (!where.empty()) scene_->renderer().render(T_WC, cam, Renderer::Pass::Labels, seg_render_, true, &where);
  // Group person pixels by instance: count, bounding box, nearest depth.
  struct Blob {
    int count = 0, x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;
    double sum_x = 0, sum_y = 0;
    float min_z = std::numeric_limits<float>::infinity();
  };
  std::array<Blob, 256> blobs{};
  for (int y = where.y0; y < where.y1; ++y)
    for (int x = where.x0; x < where.x1; ++x) {
      const Label l = seg_render_.labelAt(x, y);
      if (l.cls != SemanticClass::Person) continue;
      Blob& b = blobs[l.instance];
      ++b.count;
      b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x), b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
      b.sum_x += x, b.sum_y += y;
      b.min_z = std::min(b.min_z, seg_render_.depth_m[static_cast<std::size_t>(y) * seg_render_.width + x]);
    }
  autonomy::DetectionSample s;
  s.t_us = t_us;
  s.T_BC = T_BC;
  const double fx = cam.fx(), fy = cam.fy();
  for (const Blob& b : blobs) {
    if (b.count < d.min_pixels || b.min_z > d.max_range_m) continue;
    if (det_rng_.uniform() >= d.recall) continue;
    const double u = b.sum_x / b.count, v = b.sum_y / b.count;
    autonomy::Detection det;
    det.azimuth_rad = -std::atan((u + 0.5 - cam.cx()) / fx) + d.bearing_noise_rad * det_rng_.normal();
    det.elevation_rad = -std::atan((v + 0.5 - cam.cy()) / fy) + d.bearing_noise_rad * det_rng_.normal();
    const double z = b.min_z;
    const double ray = z * std::sqrt(1.0 + std::pow((u - cam.cx()) / fx, 2) + std::pow((v - cam.cy()) / fy, 2));
    det.range_m = ray * (1.0 + d.range_noise_frac * det_rng_.normal());
    det.height_m = (b.y1 - b.y0 + 1) / fy * z;
    det.confidence = std::min(1.0, 0.5 + b.count / 2000.0);
    s.detections.push_back(det);
  }
  // False positives: Poisson count, anywhere in the image.
  double p = std::exp(-d.false_positives_per_frame), cdf = p, u = det_rng_.uniform();
  int k = 0;
  while (u > cdf && k < 10) {
    ++k;
    p *= d.false_positives_per_frame / k;
    cdf += p;
  }
  for (int i = 0; i < k; ++i) {
    autonomy::Detection det;
    det.azimuth_rad = radians(det_rng_.uniform(-0.5, 0.5) * cam.hfov_deg);
    det.elevation_rad = radians(det_rng_.uniform(-0.5, 0.5) * cam.vfov_deg);
    det.range_m = det_rng_.uniform(1.0, d.max_range_m);
    det.height_m = det_rng_.uniform(0.5, 2.0);
    det.confidence = det_rng_.uniform(0.3, 0.6);
    s.detections.push_back(det);
  }
  if (pending_.size() < 64) pending_.push_back(std::move(s));
}

void SensorSuite::sampleVio(const World& w, std::uint64_t t_us) {
  const VioDef& d = def_.vio;
  const DroneState& x = w.drone();
  if (have_last_p_) {
    const double ds = (x.p_WB - last_p_).norm();
    distance_m_ += ds;
    // The drift direction wanders with distance (Ornstein-Uhlenbeck in metres flown).
    const double a = std::exp(-ds / d.drift_correlation_m);
    drift_dir_ = a * drift_dir_ + std::sqrt(1 - a * a) * gaussian3(vio_rng_) / std::sqrt(3.0);
    drift_ += d.drift_per_m * ds * drift_dir_;
    yaw_drift_ += d.yaw_drift_rad_per_m * ds * drift_dir_.z() * std::sqrt(3.0);
  }
  last_p_ = x.p_WB;
  have_last_p_ = true;
  bool tracking = true;
  // What the depth camera last showed the autonomy (every pixel or its grid), else what it
  // last showed an observer.
  const RenderOutput& view = depth_render_.rgba.empty() ? whole_render_ : depth_render_;
  if (d.tracking_loss && !view.rgba.empty()) {
    std::size_t featureless = 0;
    const auto& mats = materials();
    const std::size_t n = view.rgba.size() / 4;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t m = view.rgba[4 * i + 1];
      featureless += m < mats.size() && mats[m].featureless && view.rgba[4 * i] != 0;
    }
    tracking = featureless < d.featureless_fraction * n;
  }
  autonomy::VioSample s = last_vio_;
  s.t_us = t_us;
  s.tracking = tracking;
  if (tracking) {
    s.p_WB = x.p_WB + drift_ + d.position_noise_m * gaussian3(vio_rng_);
    s.v_WB = x.v_WB + d.velocity_noise_mps * gaussian3(vio_rng_);
    const Eigen::Vector3d e = d.attitude_noise_rad * gaussian3(vio_rng_) + Eigen::Vector3d(0, 0, yaw_drift_);
    s.q_WB = (Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitZ()) * x.q_WB *
              Eigen::AngleAxisd(e.x(), Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()))
                 .normalized();
  }
  if (d.wander_m > 0) {  // exact discretisation of the unit-variance OU process
    const double a = std::exp(-1.0 / (d.rate_hz * d.wander_time_s)), b = std::sqrt(1.0 - a * a);
    wander_ = a * wander_ + b * Eigen::Vector2d(wander_rng_.normal(), wander_rng_.normal());
    if (tracking) s.p_WB.head<2>() += d.wander_m * wander_;
  }
  last_vio_ = s;
  // Latency: the pose measured now is delivered delay samples later, stamped on arrival.
  const std::size_t cap = vio_queue_.size();
  vio_queue_[(vio_head_ + vio_count_) % cap] = s;
  if (++vio_count_ < cap) return;  // nothing old enough yet
  autonomy::VioSample out = vio_queue_[vio_head_];
  vio_head_ = (vio_head_ + 1) % cap;
  --vio_count_;
  out.t_us = t_us;
  frame_.vio = out;
}

void SensorSuite::sampleImu(const World& w, std::uint64_t t_us) {
  const ImuDef& d = def_.imu;
  const DroneState& x = w.drone();
  const double dt = 1.0 / d.rate_hz;
  // Mean acceleration since the last sample (the vehicle starts at rest).
  const double span_s = (t_us - imu_prev_t_us_) * 1e-6;
  const Eigen::Vector3d a_W = span_s > 0 ? Eigen::Vector3d((x.v_WB - imu_prev_v_) / span_s) : Eigen::Vector3d::Zero();
  imu_prev_v_ = x.v_WB;
  imu_prev_t_us_ = t_us;
  gyro_bias_ += d.gyro_bias_walk * std::sqrt(dt) * gaussian3(imu_rng_);
  accel_bias_ += d.accel_bias_walk * std::sqrt(dt) * gaussian3(imu_rng_);
  autonomy::ImuSample s;
  s.t_us = t_us;
  s.accel_B = x.q_WB.conjugate() * (a_W + Eigen::Vector3d(0, 0, kStandardGravity)) + accel_bias_ +
              d.accel_noise_density * std::sqrt(d.rate_hz) * gaussian3(imu_rng_);
  s.gyro_B = x.w_WB_B + gyro_bias_ + d.gyro_noise_density * std::sqrt(d.rate_hz) * gaussian3(imu_rng_);
  frame_.imu = s;
}

}  // namespace adit
