#include "engine/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

using namespace adit;

namespace {

// The drone parked on the floor at the origin, facing +x; a wall whose front face is
// `distance` ahead of the depth camera.
WorldDef wallAhead(double distance, const std::string& material) {
  WorldDef w;
  const double cam_x = DepthCameraDef{}.p_BC.x();
  PropDef wall;
  wall.name = "wall";
  wall.material = material;
  wall.size_m = Eigen::Vector3d(0.2, 20, 6);
  wall.p_W = Eigen::Vector3d(cam_x + distance + 0.1, 0, 0);
  w.props.push_back(wall);
  return w;
}

struct Rig {
  explicit Rig(const WorldDef& d, const SensorsDef& s = {}, std::uint64_t seed = 1)
      : def(d), world(def, seed), scene(def), sensors(s, &scene, seed) {}
  // Steps until a depth frame arrives.
  const autonomy::DepthImage& nextDepth() {
    while (true) {
      world.step();
      if (sensors.sample(world).depth != nullptr) return sensors.lastDepth();
    }
  }
  WorldDef def;
  World world;
  Scene scene;
  SensorSuite sensors;
};

}  // namespace

TEST(RateSchedule, DeliversExactRatesInWholeMicroseconds) {
  RateSchedule s(30);
  int n = 0;
  for (std::uint64_t t = 1000; t < 10'000'000; t += 1000) n += s.due(t);
  EXPECT_EQ(n, 300);               // 10 s at 30 Hz; the first sample (t = 0) is taken at the first tick
  EXPECT_TRUE(s.due(10'000'000));  // the 301st exactly at 10 s
}

TEST(DepthSensor, WallAtKnownDistanceReadsThatDistanceWithinTheNoiseModel) {
  Rig rig(wallAhead(3.0, "shotcrete"));
  const autonomy::DepthImage& d = rig.nextDepth();
  const RenderOutput& labels = rig.sensors.lastDepthLabels();
  const DepthCameraDef def;
  const double sigma = def.noise_base_m + def.noise_quadratic_per_m * 9.0;
  double sum = 0, sum2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < d.depth_m.size(); ++i) {
    if (labels.rgba[4 * i] != static_cast<std::uint8_t>(SemanticClass::Prop)) continue;
    ASSERT_FALSE(std::isnan(d.depth_m[i]));
    ASSERT_NEAR(d.depth_m[i], 3.0, 5 * sigma);
    sum += d.depth_m[i], sum2 += d.depth_m[i] * d.depth_m[i], ++n;
  }
  ASSERT_GT(n, 30000);  // most of the image is wall
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 3.0, 0.002);
  EXPECT_NEAR(sd, sigma, 0.1 * sigma);
}

TEST(DepthSensor, FramesNobodyWantsAreSkippedAndChangeNothingElse) {
  // One rig renders every frame, the other only every third: the frames both make are the
  // same, noise and all, and the skipped ones come as no frame.
  Rig all(wallAhead(2.0, "concrete")), some(wallAhead(2.0, "concrete"));
  std::vector<std::uint64_t> asked;
  some.sensors.setDepthDemand([&](std::uint64_t seq) {
    asked.push_back(seq);
    return DepthDemand{seq % 3 == 0 ? 1 : 0, false};
  });
  int made = 0;
  while (all.sensors.depthFramesDue() < 9) {
    all.world.step();
    some.world.step();
    const autonomy::SensorFrame& a = all.sensors.sample(all.world);
    const autonomy::SensorFrame& b = some.sensors.sample(some.world);
    if (a.depth == nullptr) {
      ASSERT_EQ(b.depth, nullptr);
      continue;
    }
    if (a.depth->seq % 3 != 0) {
      EXPECT_EQ(b.depth, nullptr) << a.depth->seq;
      continue;
    }
    ASSERT_NE(b.depth, nullptr) << a.depth->seq;
    EXPECT_EQ(b.depth->seq, a.depth->seq);
    EXPECT_EQ(b.depth->t_us, a.depth->t_us);
    ASSERT_EQ(std::memcmp(a.depth->depth_m.data(), b.depth->depth_m.data(), a.depth->depth_m.size() * sizeof(float)), 0)
        << "frame " << a.depth->seq;
    ++made;
  }
  EXPECT_EQ(made, 3);
  EXPECT_EQ(asked, (std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(some.sensors.depthFramesDue(), 9u);
  EXPECT_EQ(some.sensors.depthFramesRendered(), 3u);
  EXPECT_EQ(all.sensors.depthFramesRendered(), 9u);
}

// A reader of one pixel in 8 x 8 gets those pixels as a whole frame has them: the same noise
// (each pixel's own draw) on the same rendered depth, up to the renderer's rounding. The
// rest read NaN, and the frame says which pixels were made.
TEST(DepthSensor, AGridFrameHoldsTheWholeFramesPixelsAtTheGrid) {
  for (const char* material : {"concrete", "steel"}) {  // steel: the reflective model's neighbours
    Rig whole(wallAhead(2.5, material)), grid(wallAhead(2.5, material));
    grid.sensors.setDepthDemand([](std::uint64_t) { return DepthDemand{8, false}; });
    for (int frames = 0; frames < 3;) {
      whole.world.step();
      grid.world.step();
      const autonomy::SensorFrame& a = whole.sensors.sample(whole.world);
      const autonomy::SensorFrame& b = grid.sensors.sample(grid.world);
      if (a.depth == nullptr) continue;
      ++frames;
      ASSERT_NE(b.depth, nullptr);
      EXPECT_EQ(a.depth->pixel_stride, 1);
      ASSERT_EQ(b.depth->pixel_stride, 8);
      int compared = 0, returns = 0;
      for (int v = 0; v < b.depth->height; ++v)
        for (int u = 0; u < b.depth->width; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * b.depth->width + u;
          const float za = a.depth->depth_m[i], zb = b.depth->depth_m[i];
          if (!b.depth->measured(u, v)) {
            ASSERT_TRUE(std::isnan(zb)) << u << ", " << v;
            continue;
          }
          ASSERT_TRUE(u % 8 == 4 && v % 8 == 4);
          ++compared;
          ASSERT_EQ(std::isnan(za), std::isnan(zb)) << material << " pixel " << u << ", " << v;
          if (std::isnan(za)) continue;
          ++returns;
          ASSERT_NEAR(za, zb, 1e-4) << material << " pixel " << u << ", " << v;
        }
      EXPECT_EQ(compared, 40 * 30);
      EXPECT_GT(returns, 400) << material;  // steel drops some at oblique angles
    }
  }
}

// The autonomy's frames switch between whole (its planner relocalising) and its grid: a grid
// frame after a whole one reads NaN off the grid (the buffer is cleared only on a switch).
TEST(DepthSensor, AGridFrameAfterAWholeOneReadsNoReturnOffTheGrid) {
  Rig rig(wallAhead(2.5, "concrete"));
  rig.sensors.setDepthDemand([](std::uint64_t seq) { return DepthDemand{seq % 3 == 1 ? 1 : 8, false}; });
  int grids_after_whole = 0;
  bool last_whole = false;
  for (int frames = 0; frames < 7;) {
    rig.world.step();
    const autonomy::SensorFrame& f = rig.sensors.sample(rig.world);
    if (f.depth == nullptr) continue;
    ++frames;
    const autonomy::DepthImage& d = *f.depth;
    ASSERT_EQ(d.pixel_stride, d.seq % 3 == 1 ? 1 : 8);
    int off_grid = 0, returns = 0;
    for (int v = 0; v < d.height; ++v)
      for (int u = 0; u < d.width; ++u) {
        const bool nan = std::isnan(d.depth_m[static_cast<std::size_t>(v) * d.width + u]);
        if (!d.measured(u, v)) {
          ASSERT_TRUE(nan) << "frame " << d.seq << " pixel " << u << ", " << v;
          ++off_grid;
        } else {
          returns += !nan;
        }
      }
    EXPECT_EQ(off_grid, d.pixel_stride == 1 ? 0 : 320 * 240 - 40 * 30);
    EXPECT_GT(returns, d.pixel_stride == 1 ? 40000 : 700);  // the wall fills most of the view
    grids_after_whole += last_whole && d.pixel_stride == 8;
    last_whole = d.pixel_stride == 1;
  }
  EXPECT_GE(grids_after_whole, 2);
}

// A whole frame made for an observer besides the autonomy's grid changes nothing in the grid.
TEST(DepthSensor, AWholeFrameForObserversLeavesTheAutonomysGridAsItIs) {
  Rig alone(wallAhead(2.0, "steel")), watched(wallAhead(2.0, "steel"));
  alone.sensors.setDepthDemand([](std::uint64_t) { return DepthDemand{8, false}; });
  watched.sensors.setDepthDemand([](std::uint64_t) { return DepthDemand{8, true}; });
  for (int frames = 0; frames < 3;) {
    alone.world.step();
    watched.world.step();
    const autonomy::SensorFrame& a = alone.sensors.sample(alone.world);
    const autonomy::SensorFrame& b = watched.sensors.sample(watched.world);
    if (a.depth == nullptr) continue;
    ++frames;
    ASSERT_NE(b.depth, nullptr);
    EXPECT_EQ(alone.sensors.wholeDepth(), nullptr);
    ASSERT_NE(watched.sensors.wholeDepth(), nullptr);
    EXPECT_EQ(watched.sensors.wholeDepth()->pixel_stride, 1);
    ASSERT_EQ(std::memcmp(a.depth->depth_m.data(), b.depth->depth_m.data(), a.depth->depth_m.size() * sizeof(float)), 0);
  }
}

TEST(DepthSensor, BeyondMaximumRangeIsNoReturnNotZero) {
  Rig rig(wallAhead(12.0, "shotcrete"));
  const autonomy::DepthImage& d = rig.nextDepth();
  const RenderOutput& labels = rig.sensors.lastDepthLabels();
  int walls = 0;
  for (std::size_t i = 0; i < d.depth_m.size(); ++i)
    if (labels.rgba[4 * i] == static_cast<std::uint8_t>(SemanticClass::Prop)) {
      ASSERT_TRUE(std::isnan(d.depth_m[i]));
      ++walls;
    }
  EXPECT_GT(walls, 1000);
}

TEST(DepthSensor, ReflectiveWallGivesTheConfiguredDropoutAndGarbage) {
  SensorsDef s;
  s.depth.reflective_specular_deg = 0.0;  // no glints: every pixel is off the normal
  s.depth.reflective_dropout = 0.4;
  s.depth.reflective_garbage = 0.15;
  Rig rig(wallAhead(3.0, "steel"), s);
  int n = 0, dropped = 0, garbage = 0;
  for (int frame = 0; frame < 3; ++frame) {
    const autonomy::DepthImage& d = rig.nextDepth();
    const RenderOutput& labels = rig.sensors.lastDepthLabels();
    for (std::size_t i = 0; i < d.depth_m.size(); ++i) {
      if (labels.rgba[4 * i] != static_cast<std::uint8_t>(SemanticClass::Prop)) continue;
      ++n;
      if (std::isnan(d.depth_m[i]))
        ++dropped;
      else if (std::abs(d.depth_m[i] - 3.0) > 0.2)
        ++garbage;
    }
  }
  EXPECT_NEAR(static_cast<double>(dropped) / n, 0.4, 0.01);
  // Garbage is a multipath phantom behind the wall (1.2 to 2.5 times as far).
  EXPECT_NEAR(static_cast<double>(garbage) / n, 0.15, 0.01);
}

TEST(DepthSensor, ReflectiveWallReturnsOnlyNearNormalIncidence) {
  Rig rig(wallAhead(3.0, "steel"));
  const autonomy::DepthImage& d = rig.nextDepth();
  const RenderOutput& labels = rig.sensors.lastDepthLabels();
  const double spec = std::tan(DepthCameraDef{}.reflective_specular_deg * M_PI / 180.0);
  int centre = 0, centre_ok = 0, edge = 0, edge_ok = 0;
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * d.width + u;
      if (labels.rgba[4 * i] != static_cast<std::uint8_t>(SemanticClass::Prop)) continue;
      const double r = std::hypot((u + 0.5 - d.cx) / d.fx, (v + 0.5 - d.cy) / d.fy);  // tan of the incidence
      const bool ok = !std::isnan(d.depth_m[i]) && std::abs(d.depth_m[i] - 3.0) < 0.2;
      if (r < 0.8 * spec) ++centre, centre_ok += ok;
      if (r > 1.2 * spec) ++edge, edge_ok += ok;
    }
  ASSERT_GT(centre, 100);
  ASSERT_GT(edge, 1000);
  EXPECT_GT(static_cast<double>(centre_ok) / centre, 0.95);  // the glint in the middle
  const DepthCameraDef def;
  EXPECT_NEAR(static_cast<double>(edge_ok) / edge, 1.0 - def.reflective_dropout - def.reflective_garbage, 0.02);
}

TEST(DepthSensor, AbsorbingWallMostlyReturnsNothing) {
  Rig rig(wallAhead(3.0, "membrane"));
  const autonomy::DepthImage& d = rig.nextDepth();
  const RenderOutput& labels = rig.sensors.lastDepthLabels();
  int n = 0, dropped = 0;
  for (std::size_t i = 0; i < d.depth_m.size(); ++i)
    if (labels.rgba[4 * i] == static_cast<std::uint8_t>(SemanticClass::Prop)) ++n, dropped += std::isnan(d.depth_m[i]);
  EXPECT_NEAR(static_cast<double>(dropped) / n, DepthCameraDef{}.absorbing_dropout, 0.01);
}

TEST(Segmentation, LabelsAPersonAsAPerson) {
  WorldDef w;
  PersonDef p;
  p.path.points = {Eigen::Vector3d(4, 0, 0)};
  w.persons.push_back(p);
  SensorsDef s;
  s.detector.false_positives_per_frame = 0;
  Rig rig(w, s);
  while (rig.sensors.lastSegmentation().rgba.empty()) rig.world.step(), rig.sensors.sample(rig.world);
  const RenderOutput& seg = rig.sensors.lastSegmentation();
  // The person's body crosses the optical axis (the camera is 8 cm above the floor).
  const Label centre = seg.labelAt(seg.width / 2, seg.height / 2);
  EXPECT_EQ(centre.cls, SemanticClass::Person);
  EXPECT_EQ(centre.instance, 1);
  // The detector's image is drawn only where a person can be: the floor in the corner is
  // background there, and floor in the depth camera's labels.
  EXPECT_EQ(seg.labelAt(2, seg.height - 2).cls, SemanticClass::None);
  const RenderOutput& depth_labels = rig.sensors.lastDepthLabels();
  EXPECT_EQ(depth_labels.labelAt(2, depth_labels.height - 2).cls, SemanticClass::Floor);
}

TEST(Detector, RecallOverManyFramesIsNearItsSetting) {
  WorldDef w;
  PersonDef p;
  p.path.points = {Eigen::Vector3d(5, 0.5, 0)};
  w.persons.push_back(p);
  SensorsDef s;
  s.depth.enabled = false;
  s.detector.recall = 0.7;
  s.detector.false_positives_per_frame = 0;
  Rig rig(w, s);
  int frames = 0, hits = 0;
  double range_sum = 0, az_sum = 0;
  while (frames < 400) {
    rig.world.step();
    const auto& f = rig.sensors.sample(rig.world);
    if (!f.detections) continue;
    ++frames;
    if (!f.detections->detections.empty()) {
      ++hits;
      range_sum += f.detections->detections[0].range_m;
      az_sum += f.detections->detections[0].azimuth_rad;
    }
  }
  EXPECT_NEAR(static_cast<double>(hits) / frames, 0.7, 0.07);
  // Bearing and range point at the person: 0.5 m left at 5 m, nearest surface ~0.25 m closer.
  EXPECT_NEAR(az_sum / hits, std::atan2(0.5, 5.0 - 0.1), 0.03);
  EXPECT_NEAR(range_sum / hits, 4.7, 0.3);
}

TEST(Detector, ReportsAfterItsLatency) {
  WorldDef w;
  SensorsDef s;
  s.depth.enabled = false;
  s.detector.latency_s = 0.25;
  Rig rig(w, s);
  for (int i = 0; i < 2000; ++i) {
    rig.world.step();
    const auto& f = rig.sensors.sample(rig.world);
    if (f.detections) {
      EXPECT_EQ(f.t_us - f.detections->t_us, 250000u);
    }
  }
}

TEST(Imu, AtRestMeasuresGravityUpAndNoRotation) {
  WorldDef w;
  SensorsDef s;
  s.depth.enabled = s.detector.enabled = false;
  Rig rig(w, s);
  Eigen::Vector3d acc = Eigen::Vector3d::Zero(), gyro = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i = 0; i < 3000; ++i) {
    rig.world.step();
    const auto& f = rig.sensors.sample(rig.world);
    if (f.imu && i > 500) {
      acc += f.imu->accel_B;
      gyro += f.imu->gyro_B;
      ++n;
    }
  }
  EXPECT_EQ(n, 1250);  // 500 Hz
  EXPECT_NEAR((acc / n).z(), kStandardGravity, 0.05);
  EXPECT_NEAR((acc / n).head<2>().norm(), 0.0, 0.05);
  EXPECT_NEAR((gyro / n).norm(), 0.0, 0.01);
}

TEST(Compass, ReadsTheHeadingWithItsNoise) {
  WorldDef w;
  w.drone.start_yaw_deg = 30;
  SensorsDef s;
  s.depth.enabled = s.detector.enabled = false;
  Rig rig(w, s);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int i = 0; i < 10000; ++i) {
    rig.world.step();
    const auto& f = rig.sensors.sample(rig.world);
    if (f.compass) {
      sum += f.compass->heading_rad;
      sum2 += f.compass->heading_rad * f.compass->heading_rad;
      ++n;
    }
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 30 * M_PI / 180, 0.01);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), CompassDef{}.heading_noise_rad, 0.005);
}

TEST(Sensors, SameSeedSameSamplesOtherSeedOthers) {
  auto run = [](std::uint64_t seed) {
    Rig rig(wallAhead(3.0, "steel"), SensorsDef{}, seed);
    const autonomy::DepthImage& d = rig.nextDepth();
    return d.depth_m;
  };
  const auto a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(float)));  // NaN-safe equality
  EXPECT_NE(0, std::memcmp(a.data(), c.data(), a.size() * sizeof(float)));
}

TEST(Vio, LosesTrackingFacingAFeaturelessWallWhenEnabled) {
  SensorsDef s;
  s.detector.enabled = false;
  s.vio.tracking_loss = true;
  Rig featureless(wallAhead(1.0, "concrete"), s), textured(wallAhead(1.0, "shotcrete"), s);
  bool lost = false, kept = true;
  for (int i = 0; i < 300; ++i) {
    featureless.world.step();
    textured.world.step();
    const auto& a = featureless.sensors.sample(featureless.world);
    const auto& b = textured.sensors.sample(textured.world);
    if (a.vio && i > 100) lost = lost || !a.vio->tracking;
    if (b.vio) kept = kept && b.vio->tracking;
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(kept);
}

TEST(Vio, WandersAtRestWithItsRmsAndCorrelationTime) {
  SensorsDef s;
  s.depth.enabled = s.detector.enabled = false;
  s.vio.wander_m = 0.1;
  s.vio.wander_time_s = 2.0;
  Rig rig(WorldDef{}, s);
  std::vector<Eigen::Vector2d> e;  // VIO minus truth in x and y, 200 Hz
  for (int i = 0; i < 150000; ++i) {
    rig.world.step();
    const auto& f = rig.sensors.sample(rig.world);
    if (f.vio) e.push_back((f.vio->p_WB - rig.world.drone().p_WB).head<2>());
  }
  double sum2 = 0, lag = 0;
  const std::size_t k = 400;  // one correlation time at 200 Hz
  for (std::size_t i = 0; i < e.size(); ++i) {
    sum2 += e[i].squaredNorm();
    if (i + k < e.size()) lag += e[i].dot(e[i + k]);
  }
  const double var = sum2 / (2.0 * e.size());
  EXPECT_NEAR(std::sqrt(var), 0.1, 0.02);
  EXPECT_NEAR(lag / (2.0 * (e.size() - k)) / var, std::exp(-1.0), 0.15);  // OU: e^(-lag / time)
}

TEST(Vio, DeliversEachPoseItsLatencyLateStampedOnArrival) {
  SensorsDef s;
  s.depth.enabled = s.detector.enabled = false;
  s.vio.wander_m = 0.1;  // something that changes from sample to sample
  SensorsDef late = s;
  late.vio.latency_s = 0.05;  // 10 samples at 200 Hz
  Rig a(WorldDef{}, s), b(WorldDef{}, late);
  std::vector<autonomy::VioSample> now, delayed;
  for (int i = 0; i < 500; ++i) {
    a.world.step();
    b.world.step();
    if (const auto& f = a.sensors.sample(a.world); f.vio) now.push_back(*f.vio);
    if (const auto& f = b.sensors.sample(b.world); f.vio) delayed.push_back(*f.vio);
  }
  ASSERT_GT(now.size(), 90u);
  ASSERT_EQ(delayed.size(), now.size() - 10);  // the last ten are still on their way
  for (std::size_t i = 0; i < delayed.size(); ++i) {
    EXPECT_EQ(delayed[i].p_WB, now[i].p_WB) << i;
    EXPECT_EQ(delayed[i].t_us, now[i + 10].t_us) << i;
  }
}
