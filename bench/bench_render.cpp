// Rendering benchmark. Fixed workload: scenarios/reference_tunnel.lua (40 m tunnel, 2 people,
// forklift, fan) seen from the drone 8 m in, 1.2 m up. Prints median milliseconds per frame
// for depth 320 x 240 (whole, and the mapper's grid of one pixel in 8 x 8) and 640 x 480
// (render + L515 noise model), RGB + segmentation at the
// RGB camera, and a full 1280 x 720 video frame (compose + H.264 encode); then the real-time
// factor of scenarios/hover.lua with the default sensors (depth 30 Hz, detector 10 Hz), and
// with --video 1280 x 720.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <vector>

#include "sim/simulation.hpp"
#include "engine/sensors.hpp"
#include "engine/video_frame.hpp"
#include "engine/video_writer.hpp"

using Clock = std::chrono::steady_clock;

namespace {

double medianMs(int n, const std::function<void()>& f) {
  std::vector<double> t;
  f();  // warm-up
  for (int i = 0; i < n; ++i) {
    const auto a = Clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// The reference tunnel with the drone standing on a 1.1 m pedestal 8 m in, so its cameras
// see the tunnel from flight height while the world steps.
adit::ScenarioDef benchScenario() {
  adit::ScenarioDef def = adit::loadScenario(ADIT_SOURCE_DIR "/scenarios/reference_tunnel.lua");
  adit::PropDef pedestal;
  pedestal.name = "pedestal";
  pedestal.size_m = Eigen::Vector3d(0.3, 0.3, 1.1);
  pedestal.p_W = Eigen::Vector3d(8, 0, 0);
  def.world.props.push_back(pedestal);
  def.world.drone.start_W = Eigen::Vector3d(8, 0, 1.1);
  return def;
}

// stride 1: whole frames; k: only the grid of one pixel in k x k (what the mapper reads).
double depthMs(const adit::ScenarioDef& def, int width, int height, int frames, int stride = 1) {
  adit::SensorsDef s;
  s.detector.enabled = false;
  s.depth.camera.width = width;
  s.depth.camera.height = height;
  adit::World world(def.world, 1);
  adit::Scene scene(def.world);
  adit::SensorSuite sensors(s, &scene, 1);
  sensors.setDepthDemand([stride](std::uint64_t) { return adit::DepthDemand{stride, false}; });
  std::vector<double> t;
  while (static_cast<int>(t.size()) < frames) {
    world.step();
    const auto a = Clock::now();
    const bool got = sensors.sample(world).depth != nullptr;
    if (got) t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - a).count());
  }
  std::sort(t.begin() + 1, t.end());
  return t[1 + (t.size() - 1) / 2];
}

double hoverRtf(const char* video) {
  const adit::ScenarioDef def = adit::loadScenario(ADIT_SOURCE_DIR "/scenarios/hover.lua");
  adit::RunOptions o;
  o.render_all_depth = true;  // nothing reads hover.lua's depth frames: render them anyway
  if (video != nullptr) o.video_path = video;
  const adit::RunResult r = adit::runScenario(def, o);
  return r.sim_time_s / r.wall_time_s;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 60, repeat = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_render [--frames N] [--repeat N]\n");
      return 2;
    }
  }
  const adit::ScenarioDef def = benchScenario();
  std::printf("depth 320x240 (render + noise): %.2f ms median\n", depthMs(def, 320, 240, frames));
  std::printf("depth 320x240, the mapper's grid of 1 in 8x8: %.2f ms median\n", depthMs(def, 320, 240, frames, 8));
  std::printf("depth 640x480 (render + noise): %.2f ms median\n", depthMs(def, 640, 480, frames));

  adit::World world(def.world, 1);
  adit::Scene scene(def.world);
  adit::SensorsDef sd;
  adit::SensorSuite sensors(sd, &scene, 1);
  for (int i = 0; i < 100; ++i) world.step(), sensors.sample(world);
  scene.update(world);
  const Eigen::Isometry3d T_WC = world.drone().T_WB() * adit::forwardCamera(sd.rgb.p_BC, 0.0);
  adit::RenderOutput out;
  const double rgbseg = medianMs(frames, [&] {
    scene.renderer().render(T_WC, sd.rgb.camera, adit::Renderer::Pass::Lit, out);
    scene.renderer().render(T_WC, sd.rgb.camera, adit::Renderer::Pass::Labels, out);
  });
  std::printf("RGB + segmentation %dx%d: %.2f ms median\n", sd.rgb.camera.width, sd.rgb.camera.height, rgbseg);

  const std::string path = "/tmp/adit_bench_render_" + std::to_string(::getpid()) + ".mp4";
  {
    adit::VideoWriter writer(path, 1280, 720, 30);
    adit::VideoComposer composer(1280, 720, sd);
    adit::OverlayInfo info{"reference_tunnel", "Hold", 3.0};
    double compose_ms = 0;
    const double full = medianMs(frames, [&] {
      const auto a = Clock::now();
      const adit::Image& img = composer.compose(scene, world, sensors, info);
      compose_ms = std::chrono::duration<double, std::milli>(Clock::now() - a).count();
      writer.addFrame(img.rgb.data());
    });
    std::printf("full video frame 1280x720 (compose + encode): %.2f ms median (compose %.2f ms of the last)\n", full,
                compose_ms);
  }
  std::remove(path.c_str());

  std::vector<double> plain, filmed;
  for (int i = 0; i < repeat; ++i) {
    plain.push_back(hoverRtf(nullptr));
    filmed.push_back(hoverRtf(path.c_str()));
  }
  std::remove(path.c_str());
  std::sort(plain.begin(), plain.end());
  std::sort(filmed.begin(), filmed.end());
  std::printf("hover.lua with depth 30 Hz + detector 10 Hz: RTF median %.1f over %d runs\n", plain[plain.size() / 2],
              repeat);
  std::printf("hover.lua with --video 1280x720: RTF median %.1f over %d runs (target for the mission later: >= 2)\n",
              filmed[filmed.size() / 2], repeat);
  return 0;
}
