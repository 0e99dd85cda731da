#pragma once
// A pinhole camera model, plain data: what a sensor definition says about its camera.
// The camera frame is optical: z forward, x right, y down.
#include <cmath>

#include "autonomy/geometry.hpp"

namespace adit {

struct CameraModel {
  int width = 320, height = 240;
  double hfov_deg = 70.0, vfov_deg = 55.0;
  double near_m = 0.05, far_m = 60.0;
  double fx() const { return 0.5 * width / std::tan(radians(0.5 * hfov_deg)); }
  double fy() const { return 0.5 * height / std::tan(radians(0.5 * vfov_deg)); }
  double cx() const { return 0.5 * width; }
  double cy() const { return 0.5 * height; }
};

}  // namespace adit
