#pragma once
// Composes one video frame: a chase camera following the drone (left, two thirds), and the
// onboard RGB, depth (colour-mapped, no return in black) and segmentation views (right),
// with a text overlay. It renders its own views and reads the sensors' last depth image,
// so it never draws random numbers or changes the run.
#include <string>

#include "engine/font.hpp"
#include "engine/sensors.hpp"

namespace adit {

struct OverlayInfo {
  std::string scenario;
  std::string state;             // mission or planner state
  double closest_person_m = -1;  // < 0: no people
};

class VideoComposer {
 public:
  VideoComposer(int width, int height, const SensorsDef& sensors);
  const Image& compose(Scene& scene, const World& w, const SensorSuite& s, const OverlayInfo& info);

 private:
  void paintLabels(int x0, int y0, int w, int h);
  void blitDepth(const autonomy::DepthImage& d, int x0, int y0, int w, int h);
  Image frame_;
  int main_w_, side_w_, side_h_;
  CameraModel chase_, rgb_;
  Eigen::Vector3d rgb_mount_;
  std::vector<int> xs_;  // blitDepth's source column per panel column
};

// Turbo-like colour map for 0..1.
std::array<std::uint8_t, 3> colourMap(double t);

}  // namespace adit
