#include "sim/simulation.hpp"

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
#include "autonomy/mapper.hpp"
#include "autonomy/people_tracker.hpp"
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
void tally(SensorStats& st, const autonomy::SensorFrame& frame, const World& world, double& valid_sum) {
  if (frame.depth != nullptr) {
    ++st.depth_frames_rendered;
    std::size_t valid = 0;
    for (float z : frame.depth->depth_m) valid += !std::isnan(z);
    valid_sum += static_cast<double>(valid) / frame.depth->depth_m.size();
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
  bool command();  // false: the run ends before the world steps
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
    }
  }
  ScriptView scriptView() const;
  void apply(const WorldEvent& e);
  void checkStep(const MissionStepDef& s, const Eigen::Vector3d& from) const;
  void attachPlanner();
  void videoFrame();
  void judge();
  void summarise();

  const ScenarioDef& def;
  const RunOptions opt;
  const Clock::time_point wall0 = Clock::now();
  RunResult r;
  std::unique_ptr<World> world;
  autonomy::FlightController fc;
  std::unique_ptr<MissionExecutor> mission;
  Monitors monitors;
  SensorsDef sd;  // the scenario's sensors with the vehicle's tracking-camera error
  std::unique_ptr<Scene> scene;
  SensorSuite sensors;
  const bool video;
  std::unique_ptr<VideoWriter> writer;
  std::unique_ptr<VideoComposer> composer;
  RateSchedule video_sched{30};
  double valid_sum = 0.0;  // depth pixels with a return, summed over rendered frames
  std::uint64_t log_every = 1, max_ticks = 0;
  std::chrono::time_point<Clock, std::chrono::duration<double, std::nano>> next_progress;
  bool completed = false, ended = false;
  autonomy::StateEstimate x;  // what the controller flies on this tick
  autonomy::Setpoint sp;
  const bool on_ekf;
  autonomy::Estimator ekf;
  std::unique_ptr<autonomy::Mapper> mapper;
  autonomy::PeopleTracker tracker;
  std::unique_ptr<autonomy::InspectionPlanner> planner;
  std::vector<Eigen::Vector3d> people_W;
  double autonomy_t0 = -1.0, autonomy_t1 = -1.0;
  FaceCoverage coverage;
  RateSchedule mocap_sched;
  Rng mocap_rng;
  Eigen::Vector3d body_half;
};

namespace {
SensorsDef withVehicleVio(SensorsDef sd, const VehicleDef& v) {
  sd.vio.wander_m = v.vio_wander_m;
  sd.vio.wander_time_s = v.vio_wander_time_s;
  sd.vio.latency_s = v.vio_latency_s;
  return sd;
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
      tracker(d.tracker),
      coverage(d.world),
      mocap_sched(d.mocap.rate_hz),
      // Motion capture: its own noise stream, so asking for it changes nothing else in the run.
      mocap_rng(Rng::stream(o.seed, Stream::Mocap)),
      body_half(0.5 * d.planner.collision_box_m) {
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
  if ((def.mapping.enabled || autonomous) && sd.depth.enabled) mapper = std::make_unique<autonomy::Mapper>(def.mapping);
  if (autonomous && mapper) attachPlanner();
  // The depth frames anyone reads: the mapper's, the planner's when it relocalises, all of
  // them for the video's depth panel, and for the coverage monitor when there is no mapper
  // (with one, coverage counts what the mapper saw).
  sensors.setDepthDemand([this](std::uint64_t seq) {
    return opt.render_all_depth || video || (mapper ? mapper->takesFrame(seq) : coverage.active()) ||
           (planner && planner->wantsDepth());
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

// The onboard autonomy: the inspection planner over the map, driven by the mission's
// autonomy step.
void Simulation::Impl::attachPlanner() {
  planner = std::make_unique<autonomy::InspectionPlanner>(def.planner, mapper->sharedTree(),
                                                          streamSeed(opt.seed, Stream::Planner));
  AutonomyLink link;
  link.begin = [this](double t_s, const autonomy::StateEstimate& xs, const Eigen::Vector3d& start) {
    autonomy_t0 = t_s;
    planner->begin(static_cast<std::uint64_t>(std::llround(t_s * 1e6)), xs, start);
  };
  link.update = [this](double t_s, const autonomy::StateEstimate& xs) {
    const auto t_us = static_cast<std::uint64_t>(std::llround(t_s * 1e6));
    const auto p0 = Clock::now();
    const autonomy::Setpoint out = planner->update(t_us, xs, tracker, mapper->framesInserted());
    r.planner_s += secondsSince(p0);
    if (planner->finished() && autonomy_t1 < 0) autonomy_t1 = t_s;
    return out;
  };
  link.finished = [this] { return planner->finished(); };
  link.state_count = [this] { return planner->statesEntered().size(); };
  link.state_name = [this](std::size_t i) { return autonomy::plannerStateName(planner->statesEntered()[i]); };
  mission->attach(std::move(link));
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
  world->step();
}

// The onboard side consumes what the sensors delivered: the EKF, the people tracker, the
// mapper and the planner, with the estimate (never the truth).
void Simulation::Impl::onboard(const autonomy::SensorFrame& frame) {
  if (on_ekf) {
    ekf.update(frame);
    if (ekf.initialised())
      r.sensors.estimate_error_max_m =
          std::max(r.sensors.estimate_error_max_m, (ekf.estimate(0).p_WB - world->drone().p_WB).norm());
  }
  const bool have_fix = !on_ekf || ekf.initialised();
  if (planner && have_fix) tracker.recordPose(x);
  if (frame.detections && have_fix) {
    const auto p0 = Clock::now();
    tracker.update(*frame.detections, x);
    r.planner_s += secondsSince(p0);
  }
  // The map is built at the pose the onboard system believes (the controller's input),
  // without the people the tracker follows.
  if (frame.depth != nullptr && mapper && have_fix) {
    const auto m0 = Clock::now();
    people_W.clear();
    if (planner && mapper->takesFrame(frame.depth->seq))  // the tracks only matter to frames it inserts
      for (const autonomy::PersonTrack& p : tracker.people(frame.depth->t_us)) people_W.push_back(p.p_W);
    if (mapper->insert(*frame.depth, x, people_W, def.planner.person_radius_m) && planner && sp.armed &&
        x.p_WB.z() - def.world.drone.start_W.z() > 0.3)
      mapper->markFree(x.p_WB, body_half);  // where the vehicle is, nothing else can be
    r.map_s += secondsSince(m0);
  }
  if (frame.depth != nullptr && planner && have_fix) planner->observeDepth(*frame.depth, x);
}

// The ground-truth side: face coverage, sensor tallies, the video and the monitors.
void Simulation::Impl::observe(const autonomy::SensorFrame& frame) {
  if (frame.depth != nullptr && coverage.active())
    coverage.observe(world->drone().T_WB() * frame.depth->T_BC, *frame.depth);
  tally(r.sensors, frame, *world, valid_sum);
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
  for (const ExpectDef& e : def.expects)
    if (e.signal == Signal::MappedFraction && mapper)
      for (const PropDef& p : def.world.props)
        if (p.name == e.target) monitors.setMappedFraction(p.name, mappedFraction(p, *mapper));
  if (planner) {
    PlannerReport& pr = r.planner;
    pr.ran = !planner->statesEntered().empty();
    pr.stats = planner->stats();
    pr.people_tracks = tracker.tracksStarted();
    pr.person_points_masked = mapper->personPointsMasked();
    pr.path_length_m = planner->distanceFlown();
    if (autonomy_t0 >= 0) pr.mission_time_s = (autonomy_t1 >= 0 ? autonomy_t1 : world->time_s()) - autonomy_t0;
    if (pr.ran) pr.final_state = autonomy::plannerStateName(planner->state());
  }
  guarded([&] { r.expectations = monitors.finish(*world, *mission, completed); });
}

void Simulation::Impl::summarise() {
  r.metrics = monitors.metrics();
  r.contacts = world->contacts();
  r.sim_time_s = world->time_s();
  SensorStats& st = r.sensors;
  st.depth_frames = static_cast<int>(sensors.depthFramesDue());
  st.depth_valid_fraction = st.depth_frames_rendered > 0 ? valid_sum / st.depth_frames_rendered : 0.0;
  st.distance_flown_m = sensors.distanceFlown();
  st.render_s = sensors.renderSeconds();
  st.vio_rejected = ekf.rejectedVio();
  r.state_hash = world->stateHash();
  bool all = true;
  for (const auto& e : r.expectations) all = all && e.passed;
  r.verdict = !world->failure().empty() || r.input_error ? Verdict::Error : all ? Verdict::Pass : Verdict::Fail;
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
    if (!s.ended) s.progress();
  });
  return !s.ended;
}

RunResult Simulation::finish() {
  Impl& s = *impl_;
  s.ended = true;
  if (s.writer) s.writer->close();
  if (s.mapper) {
    s.r.map_frames = s.mapper->framesInserted();
    if (!s.opt.map_path.empty()) {
      std::ostringstream bt;
      s.mapper->write(bt);
      writeFileAtomic(s.opt.map_path, bt.str());
    }
  }
  s.judge();
  s.summarise();
  return std::move(s.r);
}

RunResult runScenario(const ScenarioDef& def, const RunOptions& opt) {
  Simulation sim(def, opt);
  while (sim.tick()) {}
  return sim.finish();
}

}  // namespace adit
