#include "engine/video_frame.hpp"
#include "autonomy/geometry.hpp"

#include <cmath>
#include <cstdio>

namespace adit {

std::array<std::uint8_t, 3> colourMap(double t) {
  t = std::clamp(t, 0.0, 1.0);
  // Piecewise-linear through blue, cyan, green, yellow, red (near = red, far = blue).
  static const double stops[5][3] = {
      {0.95, 0.1, 0.1}, {1.0, 0.85, 0.1}, {0.2, 0.9, 0.3}, {0.1, 0.8, 0.95}, {0.15, 0.2, 0.8}};
  const double x = t * 4.0;
  const int i = std::min(static_cast<int>(x), 3);
  const double f = x - i;
  std::array<std::uint8_t, 3> c{};
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<std::uint8_t>(255.0 * (stops[i][k] + (stops[i + 1][k] - stops[i][k]) * f));
  return c;
}

VideoComposer::VideoComposer(int width, int height, const SensorsDef& sensors) {
  frame_.resize(width, height);
  main_w_ = (width * 2 / 3) & ~1;
  side_w_ = width - main_w_;
  side_h_ = height / 3;
  chase_.width = main_w_;
  chase_.height = height;
  chase_.hfov_deg = 75.0;
  chase_.vfov_deg = degrees(2.0 * std::atan(std::tan(radians(37.5)) * height / main_w_));
  rgb_ = sensors.rgb.camera;
  rgb_.width = side_w_;
  rgb_.height = side_h_;
  rgb_mount_ = sensors.rgb.p_BC;
}

// The labels pass drew class, material, instance into the panel: each pixel becomes its
// class's colour.
void VideoComposer::paintLabels(int x0, int y0, int w, int h) {
  static const std::array<std::array<std::uint8_t, 3>, 256> lut = [] {
    std::array<std::array<std::uint8_t, 3>, 256> t{};
    for (int c = 0; c < 256; ++c) {
      const Eigen::Vector3f f = semanticColour(static_cast<SemanticClass>(c));
      for (int k = 0; k < 3; ++k) t[c][k] = static_cast<std::uint8_t>(255 * f[k]);
    }
    return t;
  }();
  for (int y = y0; y < y0 + h; ++y) {
    std::uint8_t* p = frame_.at(x0, y);
    for (int x = 0; x < w; ++x, p += 3) {
      const auto& c = lut[p[0]];
      p[0] = c[0], p[1] = c[1], p[2] = c[2];
    }
  }
}

void VideoComposer::blitDepth(const autonomy::DepthImage& d, int x0, int y0, int w, int h) {
  if (d.width == 0) return;
  // Fit the image into the slot, keeping its aspect; nearest-neighbour.
  const double s = std::min(static_cast<double>(w) / d.width, static_cast<double>(h) / d.height);
  const int dw = static_cast<int>(d.width * s), dh = static_cast<int>(d.height * s);
  const int ox = x0 + (w - dw) / 2, oy = y0 + (h - dh) / 2;
  // The colour map in 1024 steps over the range (a step is under 1 cm for the L515's 9 m).
  constexpr int kSteps = 1024;
  static const std::array<std::array<std::uint8_t, 3>, kSteps> lut = [] {
    std::array<std::array<std::uint8_t, 3>, kSteps> t{};
    for (int i = 0; i < kSteps; ++i) t[i] = colourMap((i + 0.5) / kSteps);
    return t;
  }();
  const float z0 = static_cast<float>(d.min_range_m), scale = kSteps / static_cast<float>(d.max_range_m - d.min_range_m);
  xs_.resize(static_cast<std::size_t>(dw));
  for (int x = 0; x < dw; ++x) xs_[x] = std::min(d.width - 1, static_cast<int>(x / s));
  for (int y = 0; y < dh; ++y) {
    const float* row = &d.depth_m[static_cast<std::size_t>(std::min(d.height - 1, static_cast<int>(y / s))) * d.width];
    std::uint8_t* p = frame_.at(ox, oy + y);
    for (int x = 0; x < dw; ++x, p += 3) {
      const float z = row[xs_[x]];
      if (std::isnan(z)) {
        p[0] = p[1] = p[2] = 0;
      } else {
        const auto& c = lut[static_cast<std::size_t>(std::clamp((z - z0) * scale, 0.0f, kSteps - 1.0f))];
        p[0] = c[0], p[1] = c[1], p[2] = c[2];
      }
    }
  }
}

const Image& VideoComposer::compose(Scene& scene, const World& w, const SensorSuite& s, const OverlayInfo& info) {
  std::fill(frame_.rgb.begin(), frame_.rgb.end(), 20);
  scene.update(w);
  const DroneState& d = w.drone();
  // Chase camera: 2.2 m behind and 0.9 m above, looking at the drone, heading with it.
  const Eigen::Vector3d fwd_body = d.q_WB * Eigen::Vector3d::UnitX();
  Eigen::Vector3d fwd(fwd_body.x(), fwd_body.y(), 0.0);
  fwd = fwd.norm() > 1e-6 ? Eigen::Vector3d(fwd.normalized()) : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d eye = d.p_WB - 2.2 * fwd + Eigen::Vector3d(0, 0, 0.9);
  const Eigen::Vector3d z = (d.p_WB + 0.8 * fwd - eye).normalized();
  const Eigen::Vector3d right = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  Eigen::Matrix3d R;
  R.col(0) = right;
  R.col(1) = z.cross(right);
  R.col(2) = z;
  Eigen::Isometry3d T_WChase = Eigen::Isometry3d::Identity();
  T_WChase.translate(eye);
  T_WChase.rotate(R);
  scene.setDroneVisible(true);
  const std::size_t row = 3 * static_cast<std::size_t>(frame_.width);
  scene.renderer().renderRgb(T_WChase, chase_, Renderer::Pass::Lit, frame_.at(0, 0), row, Detail::Screen);

  const Eigen::Isometry3d T_WRgb = d.T_WB() * forwardCamera(rgb_mount_, 0.0);
  scene.setDroneVisible(false);
  // The onboard view and its segmentation: one draw, two panels.
  scene.renderer().renderRgbPair(T_WRgb, rgb_, frame_.at(main_w_, 0), frame_.at(main_w_, 2 * side_h_), row,
                                 Detail::Screen);
  blitDepth(s.lastDepth(), main_w_, side_h_, side_w_, side_h_);
  paintLabels(main_w_, 2 * side_h_, rgb_.width, rgb_.height);
  scene.setDroneVisible(true);

  // Panel borders and captions.
  for (int y = 0; y < frame_.height; ++y)
    for (int k = 0; k < 2; ++k) {
      std::uint8_t* p = frame_.at(main_w_ + k, y);
      p[0] = p[1] = p[2] = 10;
    }
  for (int k = 1; k < 3; ++k)
    for (int x = main_w_; x < frame_.width; ++x) {
      std::uint8_t* p = frame_.at(x, k * side_h_);
      p[0] = p[1] = p[2] = 10;
    }
  const int cap = std::max(1, frame_.height / 360);
  const std::array<std::uint8_t, 3> white{255, 255, 255}, amber{255, 200, 60};
  drawText(frame_, main_w_ + 6, 6, "ONBOARD RGB", cap, white);
  drawText(frame_, main_w_ + 6, side_h_ + 6, "DEPTH (L515)", cap, white);
  drawText(frame_, main_w_ + 6, 2 * side_h_ + 6, "SEGMENTATION", cap, white);

  const int big = std::max(1, frame_.height / 240);
  char line[160];
  int y = 8;
  auto put = [&](const std::array<std::uint8_t, 3>& c) {
    drawText(frame_, 10, y, line, big, c);
    y += 10 * big;
  };
  std::snprintf(line, sizeof line, "%s", info.scenario.c_str());
  put(amber);
  std::snprintf(line, sizeof line, "T %.1f S   STATE %s", w.time_s(), info.state.c_str());
  put(white);
  std::snprintf(line, sizeof line, "SPEED %.2f M/S   ALT %.2f M", d.v_WB.norm(),
                d.p_WB.z() - w.def().drone.start_W.z());
  put(white);
  std::snprintf(line, sizeof line, "BATTERY %.0f %%  %.1f V", 100.0 * d.battery.soc, d.battery.voltage_V);
  put(white);
  if (info.closest_person_m >= 0) {
    std::snprintf(line, sizeof line, "CLOSEST PERSON %.2f M", info.closest_person_m);
    put(info.closest_person_m < 1.0 ? std::array<std::uint8_t, 3>{255, 60, 60} : white);
  }
  return frame_;
}

}  // namespace adit
