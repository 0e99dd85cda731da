#include "sim/simulation.hpp"

#include <filesystem>
#include <sstream>

#include "sim/durable.hpp"
#include "sim/mission_check.hpp"
#include "autonomy/geometry.hpp"

#include <chrono>
#include <cstdio>
#include <cmath>

#include <algorithm>
#include <limits>

#include "engine/errors.hpp"

#include "autonomy/estimator.hpp"
#include "autonomy/inspection_planner.hpp"
#include "autonomy/land_detector.hpp"
#include "autonomy/mapper.hpp"
#include "sim/companion.hpp"
#include "sim/face_coverage.hpp"
#include "sim/mapped_fraction.hpp"
#include "sim/mission.hpp"
#include "engine/sensors.hpp"
#include "engine/video_frame.hpp"
#include "engine/video_writer.hpp"
#include "engine/world.hpp"

namespace adit {

autonomy::AirframeDef airframeFor(const VehicleDef& v) {
  autonomy::AirframeDef a;
  a.mass_kg = v.mass_kg;
  a.max_thrust_per_motor_N = maxThrustPerMotor(v);
  a.km_over_kf_m = v.km_over_kf_m;
  a.thrust_reference_voltage_V = v.thrust_reference_voltage_V;
  // Four rotors at hover speed, each dragging k_drag * omega per m/s of in-plane air speed.
  const double omega_hover = std::sqrt(v.mass_kg * kStandardGravity / (4.0 * thrustCoefficient(v)));
  a.drag_per_speed_1ps = 4.0 * v.rotor_drag_coefficient * omega_hover / v.mass_kg;
  const auto rotors = rotorLayout(v);
  for (int i = 0; i < 4; ++i) {
    a.rotor_xy_B[i] = rotors[i].p_B.head<2>();
    a.spin[i] = rotors[i].spin;
  }
  return a;
}

autonomy::StateEstimate truthEstimate(const World& w) {
  const DroneState& d = w.drone();
  autonomy::StateEstimate x;
  x.t_us = w.tick() * w.dtMicros();
  x.p_WB = d.p_WB;
  x.v_WB = d.v_WB;
  x.q_WB = d.q_WB;
  x.w_WB_B = d.w_WB_B;
  x.battery_voltage_V = d.battery.voltage_V;
  return x;
}

namespace {
// Counts what the sensors delivered, for the report.
void tally(SensorStats& st, const autonomy::SensorFrame& frame, const SensorSuite& sensors, const World& world,
           double& valid_sum, int& valid_frames) {
  st.depth_frames_rendered += frame.depth != nullptr || sensors.wholeDepth() != nullptr;
  st.depth_frames_whole += sensors.wholeDepth() != nullptr;
  if (frame.depth != nullptr) {  // the valid share of the pixels the autonomy got (all, or the grid's)
    const autonomy::DepthImage& d = *frame.depth;
    ++valid_frames;
    const int k = std::max(1, d.pixel_stride);
    std::size_t valid = 0, made = 0;
    for (int v = k / 2; v < d.height; v += k)
      for (int u = k / 2; u < d.width; u += k, ++made)
        valid += !std::isnan(d.depth_m[static_cast<std::size_t>(v) * d.width + u]);
    valid_sum += made > 0 ? static_cast<double>(valid) / static_cast<double>(made) : 0.0;
  }
  if (frame.detections) {
    ++st.detection_samples;
    st.detections += static_cast<int>(frame.detections->detections.size());
  }
  if (frame.vio) {
    ++st.vio_samples;
    st.vio_lost += !frame.vio->tracking;
    st.vio_error_m = (frame.vio->p_WB - world.drone().p_WB).norm();
  }
  if (frame.imu) ++st.imu_samples;
}

// A depth image into `to`, reusing its pixel buffer. When both are frames of one grid of the
// same size, only the grid's pixels are copied: the others read NaN in both.
void copyInto(autonomy::DepthImage& to, const autonomy::DepthImage& from) {
  std::vector<float> pixels = std::move(to.depth_m);
  const int k = from.pixel_stride;
  if (k > 1 && to.pixel_stride == k && pixels.size() == from.depth_m.size() && to.width == from.width) {
    for (int v = k / 2; v < from.height; v += k)
      for (int u = k / 2; u < from.width; u += k) {
        const std::size_t i = static_cast<std::size_t>(v) * from.width + u;
        pixels[i] = from.depth_m[i];
      }
  } else {
    pixels.assign(from.depth_m.begin(), from.depth_m.end());
  }
  to = autonomy::DepthImage{from.t_us, from.seq, from.width,       from.height,      from.fx,   from.fy,
                            from.cx,   from.cy,  from.min_range_m, from.max_range_m, from.T_BC, {}, from.pixel_stride};
  to.depth_m = std::move(pixels);
}

bool hasAutonomy(const ScenarioDef& def) {
  for (const MissionStepDef& m : def.mission)
    if (m.kind == StepKind::Autonomy) return true;
  return false;
}

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}
double maximum(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

struct Simulation::Impl {
  Impl(const ScenarioDef& d, const RunOptions& o);

  // The stages of one tick, in order (docs/architecture.md, "The loop").
  void estimate();
  void exchange();  // with the companion computer, when due
  bool command();   // false: the run ends before the world steps
  void stepWorld();
  const autonomy::SensorFrame& sense() { return sensors.sample(*world); }
  void onboard(const autonomy::SensorFrame& frame);
  void observe(const autonomy::SensorFrame& frame);
  void record();
  void endReason();
  void progress();

  // The one place an error in the scenario's own code becomes the run's error: the run
  // ends and its files are still written.
  template <class F>
  void guarded(F&& f) {
    try {
      f();
    } catch (const InputError& e) {
      r.input_error = true;
      r.end_reason = std::string("scenario error: ") + e.what();
      ended = true;
    } catch (const CompanionError& e) {  // the client failed: the run ends, its files are written
      r.companion_error = true;
      r.end_reason = e.what();
      ended = true;
    }
  }
  ScriptView scriptView() const;
  void apply(const WorldEvent& e);
  void checkStep(const MissionStepDef& s, const Eigen::Vector3d& from) const;
  void startCompanion(bool plan);
  void collect(const autonomy::SensorFrame& frame, bool have_fix);
  bool companionWantsDepth(std::uint64_t seq) const;
  int companionDepthStride() const;
  const autonomy::Mapper* localMapper() const {
    const autonomy::OnboardStack* s = companion ? companion->localStack() : nullptr;
    return s ? s->mapper() : nullptr;
  }
  void videoFrame();
  void judge();
  void summarise();

  const ScenarioDef& def;
  const RunOptions opt;
  const Clock::time_point wall0 = Clock::now();
  RunResult r;
  std::unique_ptr<World> world;
  autonomy::FlightController fc;
  autonomy::LandDetector land;  // the FC's verdict for FcStatus.landed
  std::unique_ptr<MissionExecutor> mission;
  Monitors monitors;
  SensorsDef sd;  // the scenario's sensors with the vehicle's tracking-camera error
  std::unique_ptr<Scene> scene;
  SensorSuite sensors;
  const bool video;
  std::unique_ptr<VideoWriter> writer;
  std::unique_ptr<VideoComposer> composer;
  RateSchedule video_sched{30};
  double valid_sum = 0.0;  // shares of depth pixels with a return, summed over the autonomy's frames
  int valid_frames = 0;
  std::uint64_t log_every = 1, max_ticks = 0;
  std::chrono::time_point<Clock, std::chrono::duration<double, std::nano>> next_progress;
  bool completed = false, ended = false;
  autonomy::StateEstimate x;  // what the controller flies on this tick
  autonomy::Setpoint sp;
  const bool on_ekf;
  autonomy::Estimator ekf;
  // The companion computer: what it was told and answered, the samples collected for its
  // next exchange and its latest answer.
  std::unique_ptr<Companion> companion;
  autonomy::CompanionConfig companion_config;
  autonomy::ClientHello client;
  std::unique_ptr<RateSchedule> exchange_sched;
  autonomy::CompanionInput pending;
  autonomy::CompanionOutput answer;
  std::vector<autonomy::StampedDepth> depth_pool;
  FaceCoverage coverage;
  std::vector<PropWitness> witnesses;  // the props mapped_fraction judges
  bool coverage_frame = false;  // this tick's whole depth frame is one the coverage asked for
  RateSchedule mocap_sched;
  Rng mocap_rng;
};

namespace {
SensorsDef withVehicleVio(SensorsDef sd, const VehicleDef& v) {
  sd.vio.wander_m = v.vio_wander_m;
  sd.vio.wander_time_s = v.vio_wander_time_s;
  sd.vio.latency_s = v.vio_latency_s;
  return sd;
}
// One witness a prop that a mapped_fraction expectation names (the loader checked the names).
std::vector<PropWitness> witnessesFor(const ScenarioDef& def) {
  std::vector<PropWitness> out;
  for (const ExpectDef& e : def.expects) {
    if (e.signal != Signal::MappedFraction) continue;
    const auto named = [&](const auto& w) { return w.name() == e.target; };
    if (std::any_of(out.begin(), out.end(), named)) continue;
    for (const PropDef& p : def.world.props)
      if (p.name == e.target) out.emplace_back(p, def.mapping.resolution_m, def.mapping.max_range_m);
  }
  return out;
}
std::unique_ptr<World> buildWorld(const ScenarioDef& def, std::uint64_t seed) {
  if (!(def.duration_s > 0) || def.duration_s > ScenarioDef::kMaxDuration_s)
    throw InputError(def.file + ": scenario.duration must be within 0..7200 s");
  std::unique_ptr<World> w;
  try {
    w = std::make_unique<World>(def.world, seed);
  } catch (const InputError& e) {  // the world the scenario describes cannot be built
    throw InputError(withLocation(def, e.what()));
  }
  checkMissionOpening(def, *w);  // before minutes of flight, not when the step comes
  checkClient(def);
  return w;
}
autonomy::FlightControllerDef controllerFor(const VehicleDef& v) {
  autonomy::FlightControllerDef fc;
  fc.airframe = airframeFor(v);
  return fc;
}
}  // namespace

Simulation::Impl::Impl(const ScenarioDef& d, const RunOptions& o)
    : def(d),
      opt(o),
      world(buildWorld(d, o.seed)),
      fc(controllerFor(d.world.drone.vehicle)),
      monitors(d, [this] { return scriptView(); }),
      sd(withVehicleVio(d.sensors, d.world.drone.vehicle)),
      scene(!o.video_path.empty() || sd.depth.enabled || sd.rgb.enabled || sd.detector.enabled
                ? std::make_unique<Scene>(d.world)
                : nullptr),
      sensors(sd, scene.get(), o.seed),
      video(!o.video_path.empty()),
      next_progress(wall0 + std::chrono::duration<double>(o.progress_every_s)),
      on_ekf(d.controller_state == ControllerState::Estimator),
      coverage(d.world),
      witnesses(witnessesFor(d)),
      mocap_sched(d.mocap.rate_hz),
      // Motion capture: its own noise stream, so asking for it changes nothing else in the run.
      mocap_rng(Rng::stream(o.seed, Stream::Mocap)) {
  const double start_yaw = radians(def.world.drone.start_yaw_deg);
  mission = def.script ? std::make_unique<MissionExecutor>(
                             *def.script, [this] { return scriptView(); }, [this](const WorldEvent& e) { apply(e); },
                             def.world.drone.start_W, start_yaw)
                       : std::make_unique<MissionExecutor>(def.mission, def.world.drone.start_W, start_yaw);
  mission->setStepCheck([this](const MissionStepDef& s, const Eigen::Vector3d& from) { checkStep(s, from); });
  if (video) {
    writer = std::make_unique<VideoWriter>(opt.video_path, opt.video_width, opt.video_height, 30);
    composer = std::make_unique<VideoComposer>(opt.video_width, opt.video_height, sd);
  }
  log_every = static_cast<std::uint64_t>(std::max(1.0, std::round(def.world.physics_rate_hz / opt.trajectory_rate_hz)));
  r.trajectory.reserve(static_cast<std::size_t>(def.duration_s * opt.trajectory_rate_hz) + 16);
  max_ticks = static_cast<std::uint64_t>(std::llround(def.duration_s * def.world.physics_rate_hz));
  const bool autonomous = hasAutonomy(def);
  // A client runs whenever the mission has one; adit's own stack needs the depth camera.
  const bool has_client = clientStep(def) != nullptr;
  const bool has_companion = has_client || ((def.mapping.enabled || autonomous) && sd.depth.enabled);
  if (!opt.onboard_process.empty() && (has_client || !has_companion))
    throw InputError("--onboard-process: " + def.file +
                     (has_client ? " runs its own client (autonomy { command = ... })"
                                 : " runs no onboard stack (no autonomy step, no mapping with a depth camera)"));
  if (opt.connect && !has_companion)
    throw InputError("--connect: " + def.file + " has no companion computer to connect (no autonomy step)");
  if (has_companion) {
    try {
      startCompanion(autonomous);
    } catch (const CompanionError& e) {  // the client failed in its hello: the run ends at once
      r.companion_error = true;
      r.end_reason = e.what();
      ended = true;
    }
  }
  // The depth frames anyone reads. The companion's, with only the pixels it reads. Whole
  // frames besides, for observers, which change nothing the autonomy sees (a pixel reads the
  // same in both): every frame for the video's depth panel (and --render-all-depth); the
  // frames the companion takes for a bag; for the face coverage, the frames the companion
  // takes (every frame without one) when they would show some of the face not yet seen.
  sensors.setDepthDemand([this](std::uint64_t seq) {
    DepthDemand want;
    const bool taken = companion ? companionWantsDepth(seq) : true;
    if (companion && taken) want.autonomy_stride = companionDepthStride();
    const autonomy::DepthImage& cam = sensors.lastDepth();
    coverage_frame = coverage.active() && taken && coverage.wouldSee(world->drone().T_WB() * cam.T_BC, cam);
    want.whole = opt.render_all_depth || video || (opt.observer && want.autonomy_stride > 1) || coverage_frame;
    return want;
  });
  if (def.mocap.rate_hz > 0) r.mocap.reserve(static_cast<std::size_t>(def.duration_s * def.mocap.rate_hz) + 16);
}

// The scenario's functions (truth(), conditions, user checks) see the ground truth.
ScriptView Simulation::Impl::scriptView() const {
  ScriptView v;
  const DroneState& d = world->drone();
  v.t_s = world->time_s();
  v.p_W = d.p_WB;
  v.v_W = d.v_WB;
  v.yaw_deg = degrees(yawOf(d.q_WB));
  v.battery_left_pct = 100.0 * d.battery.soc;
  v.separation_m = world->personCount() > 0 ? world->separationToPeople() : std::numeric_limits<double>::infinity();
  v.collisions = world->collisionCount();
  v.state = mission ? mission->currentStateName() : "Wait";
  v.landed = mission && mission->landed();
  v.distance_from_start_m = (d.p_WB - def.world.drone.start_W).head<2>().norm();
  v.altitude_m = d.p_WB.z() - def.world.drone.start_W.z();
  return v;
}

void Simulation::Impl::apply(const WorldEvent& e) {
  const bool found = e.kind == WorldEvent::Kind::Start  ? world->startActor(e.name)
                     : e.kind == WorldEvent::Kind::Stop ? world->stopActor(e.name)
                                                        : world->setFan(e.name, e.on, e.speed_mps);
  if (!found) throw std::logic_error("world event for unknown '" + e.name + "'");  // the prelude checks names
}

// A step the static world blocks (a go_to through a wall, a take-off into the roof) is an
// input error, found as the step starts.
void Simulation::Impl::checkStep(const MissionStepDef& s, const Eigen::Vector3d& from) const {
  if (const auto why = blockedStep(s, from, def.world.drone.start_W.z(), *world))
    throw InputError((s.where.empty() ? std::string() : s.where + ": ") + *why);
}

// The companion computer, told the run's configuration: adit's own stack in-process or in
// adit-onboard, or the scenario's client.
void Simulation::Impl::startCompanion(bool plan) {
  const MissionStepDef* step = clientStep(def);
  companion_config = companionConfig(def, opt.seed, plan && step == nullptr);
  CompanionReport& cr = r.companion;
  cr.present = true;
  if (step != nullptr || !opt.onboard_process.empty() || opt.connect) {
    ClientProcessSpec spec;
    spec.cwd = std::filesystem::path(def.file).parent_path().string();
    spec.run_dir = opt.run_dir;
    if (step != nullptr) {
      const CompanionDef& c = step->companion;
      spec.command = c.command;
      spec.transport = c.transport;
      spec.timeout_s = c.timeout_s;
      companion_config.parameters = c.parameters;
      companion_config.ground_truth = c.ground_truth;
    } else if (!opt.onboard_process.empty()) {
      spec.command = {opt.onboard_process};
      companion_config.ground_truth = opt.ground_truth;
    }
    if (opt.connect) companion_config.ground_truth = companion_config.ground_truth || opt.ground_truth;
    if (opt.connect) {
      spec.command.clear();
      spec.timeout_s = 0.0;
      spec.on_listen = opt.connect;
    }
    cr.external = true;
    cr.command = spec.command;
    companion = std::make_unique<ProcessCompanion>(std::move(spec));
  } else {
    companion = std::make_unique<InProcessCompanion>();
  }
  cr.ground_truth = companion_config.ground_truth;
  client = companion->hello(companion_config);
  cr.name = client.name;
  cr.rate_hz = client.rate_hz;
  if (const auto* p = dynamic_cast<const ProcessCompanion*>(companion.get()))
    cr.images = p->sharesImages() ? "shared memory" : "socket";
  exchange_sched = std::make_unique<RateSchedule>(client.rate_hz);
}

// Every pixel while the stack asks for all frames (its planner then reads more than the
// mapper's grid), else the pixels it said it reads.
int Simulation::Impl::companionDepthStride() const {
  return answer.want_all_depth ? 1 : std::max(1, client.depth_pixel_stride);
}

bool Simulation::Impl::companionWantsDepth(std::uint64_t seq) const {
  return answer.want_all_depth ||
         (client.depth_every_nth > 0 && seq % static_cast<std::uint64_t>(client.depth_every_nth) == 0);
}

// What the sensors delivered this tick goes to the companion's next exchange; a depth frame
// or detections with the estimate they arrived at.
void Simulation::Impl::collect(const autonomy::SensorFrame& frame, bool have_fix) {
  if (frame.imu) pending.imu.push_back(*frame.imu);
  if (frame.vio) pending.vio.push_back(*frame.vio);
  if (frame.compass) pending.compass.push_back(*frame.compass);
  if (frame.battery) pending.battery.push_back(*frame.battery);
  if (frame.detections) pending.detections.push_back({*frame.detections, x, have_fix});
  if (frame.rgb != nullptr && client.rgb_every_nth > 0 &&
      frame.rgb->seq % static_cast<std::uint64_t>(client.rgb_every_nth) == 0)
    pending.rgb.push_back({*frame.rgb, x, have_fix});
  if (frame.depth != nullptr && companionWantsDepth(frame.depth->seq)) {
    // Images from the pool of earlier exchanges: their buffers are reused, not reallocated.
    pending.depth.emplace_back();
    autonomy::StampedDepth& d = pending.depth.back();
    if (!depth_pool.empty()) {
      d = std::move(depth_pool.back());
      depth_pool.pop_back();
    }
    copyInto(d.image, *frame.depth);
    d.x = x;
    d.pose_valid = have_fix;
    // Where a mapper given this frame puts what it sees: the witnesses take the frames it maps.
    const auto nth = static_cast<std::uint64_t>(std::max(1, client.depth_every_nth));
    if (have_fix && frame.depth->seq % nth == 0)
      for (PropWitness& w : witnesses)
        w.observe(world->drone().T_WB() * frame.depth->T_BC, T_WB(x) * frame.depth->T_BC, *frame.depth);
  }
}

// In lockstep: the run goes on once the companion has answered.
void Simulation::Impl::exchange() {
  const std::uint64_t t_us = world->tick() * world->dtMicros();
  if (!companion || !exchange_sched->due(t_us)) return;
  pending.t_us = t_us;
  pending.x = x;
  autonomy::FcStatus& st = pending.status;
  st.armed = sp.armed;
  st.landed = land.landed();  // disarmed is landed
  st.offboard = mission->autonomyActive();
  st.estimate_valid = !on_ekf || ekf.initialised();
  st.battery_voltage_V = world->drone().battery.voltage_V;
  st.battery_remaining = world->drone().battery.soc;
  pending.has_truth = companion_config.ground_truth;
  if (pending.has_truth) {
    const DroneState& d = world->drone();
    pending.truth = {d.p_WB, d.v_WB, d.q_WB};
  }
  answer = companion->exchange(pending);
  ++r.companion.exchanges;
  for (const auto& [name, value] : answer.values) {
    auto& vs = r.companion.values;
    const auto it = std::find_if(vs.begin(), vs.end(), [&](const auto& v) { return v.first == name; });
    if (it != vs.end())
      it->second = value;
    else if (vs.size() < 1024)
      vs.emplace_back(name, value);
  }
  for (autonomy::StampedDepth& d : pending.depth) depth_pool.push_back(std::move(d));
  pending.clearSamples();
  mission->offboard(answer);
}

// The controller flies on the truth or on the EKF fed with the frames up to the last tick.
void Simulation::Impl::estimate() {
  const std::uint64_t t_us = world->tick() * world->dtMicros();
  x = on_ekf ? ekf.estimate(t_us) : truthEstimate(*world);
}

bool Simulation::Impl::command() {
  sp = mission->update(world->time_s(), x);
  if (on_ekf && !ekf.initialised()) sp.armed = false;  // never arm before the EKF has a fix
  if (mission->done()) {
    completed = true;
    r.end_reason = "mission completed";
    return false;
  }
  if (world->tick() >= max_ticks) {
    r.end_reason = "duration reached";
    return false;
  }
  return true;
}

void Simulation::Impl::stepWorld() {
  world->setMotorCommand(fc.update(x, sp).u);
  land.update({world->tick() * world->dtMicros(), sp.armed, x.p_WB.z(), x.v_WB, fc.velocitySetpoint(), fc.collective(),
               fc.hoverThrust_N()});
  world->step();
}

// The flight controller's EKF consumes what the sensors delivered; the companion gets it at
// its next exchange.
void Simulation::Impl::onboard(const autonomy::SensorFrame& frame) {
  if (on_ekf) {
    ekf.update(frame);
    if (ekf.initialised())
      r.sensors.estimate_error_max_m =
          std::max(r.sensors.estimate_error_max_m, (ekf.estimate(0).p_WB - world->drone().p_WB).norm());
  }
  if (companion) collect(frame, !on_ekf || ekf.initialised());
}

// The ground-truth side: face coverage, sensor tallies, the video and the monitors.
void Simulation::Impl::observe(const autonomy::SensorFrame& frame) {
  if (coverage_frame && sensors.wholeDepth() != nullptr)
    coverage.observe(world->drone().T_WB() * sensors.wholeDepth()->T_BC, *sensors.wholeDepth());
  coverage_frame = false;
  tally(r.sensors, frame, sensors, *world, valid_sum, valid_frames);
  if (video && video_sched.due(world->tick() * world->dtMicros())) videoFrame();
  monitors.update(*world, *mission);
}

void Simulation::Impl::videoFrame() {
  const auto v0 = Clock::now();
  OverlayInfo info;
  info.scenario = def.name;
  info.state = mission->currentState();
  if (world->personCount() > 0) info.closest_person_m = std::max(0.0, world->separationToPeople());
  writer->addFrame(composer->compose(*scene, *world, sensors, info).rgb.data());
  ++r.video_frames;
  r.video_s += secondsSince(v0);
}

// The motion-capture log and every `log_every`th tick a trajectory row.
void Simulation::Impl::record() {
  const DroneState& d = world->drone();
  if (def.mocap.rate_hz > 0 && mocap_sched.due(world->tick() * world->dtMicros())) {
    const Eigen::Vector3d n(mocap_rng.normal(), mocap_rng.normal(), mocap_rng.normal());
    r.mocap.push_back({world->time_s(), d.p_WB + def.mocap.noise_m * n, d.q_WB});
  }
  if (world->tick() % log_every == 0)
    r.trajectory.push_back(
        {world->time_s(), d.p_WB, x.p_WB, sp.p_WB, d.q_WB, x.q_WB, sp.yaw_rad, mission->currentStateName()});
}

// A blow-up or a crash ends the run.
void Simulation::Impl::endReason() {
  if (!world->failure().empty()) {
    r.end_reason = world->failure();
    ended = true;
  } else if (world->crashed()) {
    r.end_reason = "crashed";
    for (const ContactEvent& c : world->contacts())
      if (c.crash) {
        r.end_reason = std::string("crashed into ") + contactKindName(c.kind) + " '" + c.other + "'";
        break;
      }
    ended = true;
  }
}

void Simulation::Impl::progress() {
  if (opt.progress && (world->tick() & 1023) == 0 && Clock::now() >= next_progress) {
    opt.progress(world->time_s(), def.duration_s, secondsSince(wall0));
    next_progress = Clock::now() + std::chrono::duration<double>(opt.progress_every_s);
  }
}

// What is judged at the end: the face coverage, the mapped props, the planner's report and
// the expectations.
void Simulation::Impl::judge() {
  if (coverage.active()) monitors.setFaceCoverage(coverage.fraction());
  const autonomy::Mapper* mapper = localMapper();
  // The map is this process's, or the one a companion process wrote into the run folder.
  const std::string client_map = (opt.run_dir.empty() ? std::string(".") : opt.run_dir) + "/map.bt";
  if (mapper || r.companion.external)
    for (const PropWitness& w : witnesses)
      monitors.setMappedFraction(w.name(), mapper ? w.fraction(*mapper) : w.fraction(client_map));
  const autonomy::OnboardStack* stack = companion ? companion->localStack() : nullptr;
  if (stack && stack->planner()) {
    const autonomy::InspectionPlanner& planner = *stack->planner();
    PlannerReport& pr = r.planner;
    pr.ran = !planner.statesEntered().empty();
    pr.stats = planner.stats();
    pr.people_tracks = stack->tracker().tracksStarted();
    pr.person_points_masked = mapper->personPointsMasked();
    pr.path_length_m = planner.distanceFlown();
    const double t0 = mission->autonomyStarted_s(), t1 = mission->autonomyFinished_s();
    if (t0 >= 0) pr.mission_time_s = (t1 >= 0 ? t1 : world->time_s()) - t0;
    if (pr.ran) pr.final_state = autonomy::plannerStateName(planner.state());
  }
  if (stack) {
    r.map_s = stack->times().map_s;
    r.planner_s = stack->times().planner_s;
  }
  guarded([&] { r.expectations = monitors.finish(*world, *mission, completed); });
}

void Simulation::Impl::summarise() {
  r.metrics = monitors.metrics();
  r.contacts = world->contacts();
  r.sim_time_s = world->time_s();
  SensorStats& st = r.sensors;
  st.depth_frames = static_cast<int>(sensors.depthFramesDue());
  st.depth_valid_fraction = valid_frames > 0 ? valid_sum / valid_frames : 0.0;
  st.distance_flown_m = sensors.distanceFlown();
  st.render_s = sensors.renderSeconds();
  st.vio_rejected = ekf.rejectedVio();
  r.state_hash = world->stateHash();
  bool all = true;
  for (const auto& e : r.expectations) all = all && e.passed;
  r.verdict = !world->failure().empty() || r.input_error || r.companion_error ? Verdict::Error
              : all                                                           ? Verdict::Pass
                                                                              : Verdict::Fail;
  r.wall_time_s = secondsSince(wall0);
}

double PlannerReport::tickMedian_s() const { return median(stats.tick_s); }
double PlannerReport::tickMax_s() const { return maximum(stats.tick_s); }
double PlannerReport::rrtMedian_s() const { return median(stats.rrt_solve_s); }
double PlannerReport::rrtMax_s() const { return maximum(stats.rrt_solve_s); }

Simulation::Simulation(const ScenarioDef& def, const RunOptions& opt) : impl_(std::make_unique<Impl>(def, opt)) {}
Simulation::~Simulation() = default;

double Simulation::time_s() const { return impl_->world->time_s(); }

bool Simulation::tick() {
  Impl& s = *impl_;
  if (s.ended) return false;
  s.guarded([&] {
    s.estimate();
    s.exchange();
    if (!s.command()) {
      s.ended = true;
      return;
    }
    s.stepWorld();
    const autonomy::SensorFrame& frame = s.sense();
    s.onboard(frame);
    s.observe(frame);
    s.record();
    s.endReason();
    if (s.opt.observer)
      s.opt.observer(
          {*s.world, frame, s.sensors.wholeDepth(), s.x, s.companion ? s.companion->localStack() : nullptr, false});
    if (!s.ended) s.progress();
  });
  return !s.ended;
}

RunResult Simulation::finish() {
  Impl& s = *impl_;
  s.ended = true;
  if (s.companion) {
    s.companion->finish(s.r.end_reason.empty() ? "run ended" : s.r.end_reason);
    if (const auto* p = dynamic_cast<const ProcessCompanion*>(s.companion.get())) s.r.companion.exit = p->exitText();
  }
  if (s.writer) s.writer->close();
  if (const autonomy::Mapper* mapper = s.localMapper()) {
    s.r.map_frames = mapper->framesInserted();
    if (!s.opt.map_path.empty()) {
      std::ostringstream bt;
      mapper->write(bt);
      writeFileAtomic(s.opt.map_path, bt.str());
    }
  }
  s.judge();
  s.summarise();
  if (s.opt.observer) {
    const autonomy::SensorFrame none;
    s.opt.observer({*s.world, none, nullptr, s.x, s.companion ? s.companion->localStack() : nullptr, true});
  }
  return std::move(s.r);
}

RunResult runScenario(const ScenarioDef& def, const RunOptions& opt) {
  Simulation sim(def, opt);
  while (sim.tick()) {}
  return sim.finish();
}

}  // namespace adit
