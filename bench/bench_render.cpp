// Rendering benchmark. Fixed workload: scenarios/reference_tunnel.lua (40 m tunnel, 2 people,
// forklift, fan) seen from the drone 8 m in, 1.2 m up. Prints median milliseconds per frame
// for depth 320 x 240 (whole, and the mapper's grid of one pixel in 8 x 8) and 640 x 480
// (render + L515 noise model), RGB + segmentation at the RGB camera, and a 1280 x 720 video
// frame (compose alone, the encoder's colour conversion against libswscale's, and compose +
// H.264 encode sustained over 150 frames); each of the depth and video figures again with a
// 120,000-triangle mesh 3 m ahead. Then the real-time factor of scenarios/hover.lua with the
// default sensors (depth 30 Hz, detector 10 Hz), with --video 1280 x 720, and both again with
// the mesh 3 m ahead of the drone. --video-only prints only the video frame figures;
// --frame-ppm and --mesh-frame-ppm write the last video frame composed, to look at.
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
#include "engine/triangle_mesh.hpp"
#include "engine/video_frame.hpp"
#include "engine/video_writer.hpp"
#include "engine/yuv420.hpp"

extern "C" {
#include <libswscale/swscale.h>
}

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

// A 120,000-triangle machine, 1.6 m across: a rippled sphere resting on the floor (at its
// origin), as an OBJ file for the mesh loader. Returns its path.
std::string writeHeavyMesh() {
  const std::string path = "/tmp/adit_bench_heavy_" + std::to_string(::getpid()) + ".obj";
  const adit::TriangleMesh m = adit::sphereMesh(0.8, Eigen::Vector3d(0, 0, 0.85), 201, 300, 0.06);
  FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return {};
  for (const auto& v : m.vertices) std::fprintf(f, "v %.5f %.5f %.5f\n", v.x(), v.y(), v.z());
  for (const auto& t : m.triangles) std::fprintf(f, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
  std::fclose(f);
  return path;
}

// The machine on the floor 3 m ahead of the drone, a little to the right.
adit::ScenarioDef withHeavyMesh(adit::ScenarioDef def, const std::string& obj) {
  adit::PropDef machine;
  machine.name = "machine";
  machine.shape = adit::PropShape::Mesh;
  machine.mesh_file = obj;
  machine.p_W = def.world.drone.start_W + Eigen::Vector3d(3.0, -0.2, -def.world.drone.start_W.z());
  def.world.props.push_back(machine);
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

double hoverRtf(const char* video, const std::string& heavy_obj = {}) {
  adit::ScenarioDef def = adit::loadScenario(ADIT_SOURCE_DIR "/scenarios/hover.lua");
  if (!heavy_obj.empty()) def = withHeavyMesh(def, heavy_obj);
  adit::RunOptions o;
  o.render_all_depth = true;  // nothing reads hover.lua's depth frames: render them anyway
  if (video != nullptr) o.video_path = video;
  const adit::RunResult r = adit::runScenario(def, o);
  return r.sim_time_s / r.wall_time_s;
}

// The encoder's colour conversion of one composed 1280 x 720 frame: ours and libswscale's
// (which the encoder used before), median milliseconds.
void conversionFigures(const adit::Image& frame, int frames) {
  const int w = frame.width, h = frame.height;
  std::vector<std::uint8_t> y(static_cast<std::size_t>(w) * h), u(y.size() / 4), v(y.size() / 4);
  const double ours = medianMs(frames, [&] {
    adit::rgb24ToYuv420(frame.rgb.data(), w, h, {y.data(), u.data(), v.data(), w, w / 2, w / 2});
  });
  SwsContext* sws =
      sws_getContext(w, h, AV_PIX_FMT_RGB24, w, h, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  const std::uint8_t* src[1] = {frame.rgb.data()};
  const int src_stride[1] = {3 * w};
  std::uint8_t* dst[3] = {y.data(), u.data(), v.data()};
  const int dst_stride[3] = {w, w / 2, w / 2};
  const double theirs = medianMs(frames, [&] { sws_scale(sws, src, src_stride, 0, h, dst, dst_stride); });
  sws_freeContext(sws);
  std::printf("RGB24 to YUV 4:2:0 %dx%d: %.2f ms median (libswscale %.2f ms)\n", w, h, ours, theirs);
}

struct VideoFigures {
  double compose_ms = 0, sustained_ms = 0, encode_ms = 0;
};

// Median compose time over `frames`, and the wall time per frame of composing and encoding
// kFilmed frames (5 s of video), the file closed (so the encoder thread has caught up).
constexpr int kFilmed = 150;
// With `conversion`, also times the encoder's colour conversion of the composed frame.
VideoFigures videoFrame(const adit::ScenarioDef& def, int frames, const std::string& path, const char* frame_ppm,
                        bool conversion) {
  adit::World world(def.world, 1);
  adit::Scene scene(def.world);
  adit::SensorsDef sd;
  adit::SensorSuite sensors(sd, &scene, 1);
  for (int i = 0; i < 100; ++i) world.step(), sensors.sample(world);
  adit::VideoComposer composer(1280, 720, sd);
  adit::OverlayInfo info{"reference_tunnel", "Hold", 3.0};
  VideoFigures f;
  f.compose_ms = medianMs(frames, [&] { composer.compose(scene, world, sensors, info); });
  if (conversion) conversionFigures(composer.compose(scene, world, sensors, info), frames);
  const auto a = Clock::now();
  {
    adit::VideoWriter writer(path, 1280, 720, 30);
    for (int i = 0; i < kFilmed; ++i) writer.addFrame(composer.compose(scene, world, sensors, info).rgb.data());
    writer.close();
  }
  f.sustained_ms = std::chrono::duration<double, std::milli>(Clock::now() - a).count() / kFilmed;
  {  // the encoder alone: the last frame, kFilmed times
    const adit::Image& img = composer.compose(scene, world, sensors, info);
    const auto b = Clock::now();
    adit::VideoWriter writer(path, 1280, 720, 30);
    for (int i = 0; i < kFilmed; ++i) writer.addFrame(img.rgb.data());
    writer.close();
    f.encode_ms = std::chrono::duration<double, std::milli>(Clock::now() - b).count() / kFilmed;
  }
  if (frame_ppm != nullptr) {
    const adit::Image& img = composer.compose(scene, world, sensors, info);
    if (FILE* out = std::fopen(frame_ppm, "wb")) {
      std::fprintf(out, "P6\n%d %d\n255\n", img.width, img.height);
      std::fwrite(img.rgb.data(), 1, img.rgb.size(), out);
      std::fclose(out);
    }
  }
  return f;
}

// Depth at the two resolutions and the mapper's grid, with and without the mesh; RGB and
// segmentation at the RGB camera.
void cameraFigures(const adit::ScenarioDef& def, const adit::ScenarioDef& heavy_def, int frames) {
  std::printf("depth 320x240 (render + noise): %.2f ms median\n", depthMs(def, 320, 240, frames));
  std::printf("depth 320x240, the mapper's grid of 1 in 8x8: %.2f ms median\n", depthMs(def, 320, 240, frames, 8));
  std::printf("depth 640x480 (render + noise): %.2f ms median\n", depthMs(def, 640, 480, frames));
  std::printf("  with a 120k-triangle mesh in view: depth 320x240 %.2f ms, the mapper's grid %.2f ms\n",
              depthMs(heavy_def, 320, 240, frames), depthMs(heavy_def, 320, 240, frames, 8));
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
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 60, repeat = 3;
  bool video_only = false;
  const char* frame_ppm = nullptr;
  const char* mesh_frame_ppm = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc)
      frames = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--frame-ppm") && i + 1 < argc)
      frame_ppm = argv[++i];
    else if (!std::strcmp(argv[i], "--mesh-frame-ppm") && i + 1 < argc)
      mesh_frame_ppm = argv[++i];
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--video-only"))
      video_only = true;
    else {
      std::fprintf(stderr,
                   "usage: bench_render [--frames N] [--repeat N] [--video-only] [--frame-ppm FILE]\n"
                   "                    [--mesh-frame-ppm FILE]\n"
                   "  --video-only: only the video frame figures (plain and with the mesh)\n"
                   "  --frame-ppm: also write the last video frame composed, as a binary PPM\n"
                   "  --mesh-frame-ppm: the same for the frame with the 120k-triangle mesh\n");
      return 2;
    }
  }
  if (frames < 1 || repeat < 1) {
    std::fprintf(stderr, "bench_render: --frames and --repeat take a whole number of at least 1\n");
    return 2;
  }
  const adit::ScenarioDef def = benchScenario();
  const std::string heavy = writeHeavyMesh();
  if (heavy.empty()) {
    std::fprintf(stderr, "bench_render: cannot write the 120k-triangle mesh under /tmp\n");
    return 1;
  }
  const adit::ScenarioDef heavy_def = withHeavyMesh(def, heavy);
  if (!video_only) cameraFigures(def, heavy_def, frames);

  const std::string path = "/tmp/adit_bench_render_" + std::to_string(::getpid()) + ".mp4";
  const VideoFigures v = videoFrame(def, frames, path, frame_ppm, true);
  const VideoFigures vh = videoFrame(heavy_def, frames, path, mesh_frame_ppm, false);
  std::printf("video frame 1280x720: compose %.2f ms median; compose + encode %.2f ms a frame sustained over %d "
              "(the encoder runs beside the next compose; alone it takes %.2f ms a frame)\n",
              v.compose_ms, v.sustained_ms, kFilmed, v.encode_ms);
  std::printf("  with a 120k-triangle mesh in view: compose %.2f ms, sustained %.2f ms (%.2fx the plain tunnel's)\n",
              vh.compose_ms, vh.sustained_ms, vh.sustained_ms / v.sustained_ms);
  if (video_only) {
    std::remove(path.c_str());
    std::remove(heavy.c_str());
    return 0;
  }

  std::vector<double> plain, filmed, heavy_plain, heavy_filmed;
  for (int i = 0; i < repeat; ++i) {
    plain.push_back(hoverRtf(nullptr));
    filmed.push_back(hoverRtf(path.c_str()));
    heavy_plain.push_back(hoverRtf(nullptr, heavy));
    heavy_filmed.push_back(hoverRtf(path.c_str(), heavy));
  }
  std::remove(path.c_str());
  std::remove(heavy.c_str());
  auto median = [](std::vector<double> x) {
    std::sort(x.begin(), x.end());
    return x[x.size() / 2];
  };
  std::printf("hover.lua with depth 30 Hz + detector 10 Hz: RTF median %.1f over %d runs\n", median(plain), repeat);
  std::printf("hover.lua with --video 1280x720: RTF median %.1f over %d runs (target for the mission later: >= 2)\n",
              median(filmed), repeat);
  std::printf("  with the 120k-triangle mesh 3 m ahead: RTF median %.1f, with --video %.1f\n", median(heavy_plain),
              median(heavy_filmed));
  // What filming adds: wall seconds per simulated second, with and without the mesh.
  const double cost = 1 / median(filmed) - 1 / median(plain), heavy_cost = 1 / median(heavy_filmed) - 1 / median(heavy_plain);
  std::printf("  --video adds %.0f ms of wall per simulated second on the plain floor, %.0f with the mesh (%.2fx)\n",
              1e3 * cost, 1e3 * heavy_cost, heavy_cost / cost);
  return 0;
}
