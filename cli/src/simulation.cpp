#include "cli/simulation.hpp"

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
#include "cli/face_coverage.hpp"
#include "cli/mission.hpp"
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
  const auto rotors = rotorLayout(v);
  for (int i = 0; i < 4; ++i) {
    a.rotor_xy_B[i] = rotors[i].p_B.head<2>();
    a.spin[i] = rotors[i].spin;
  }
  return a;
}

namespace {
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

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Share of a box prop's surface the onboard map holds as occupied: its mid-plane across the
// thinnest extent, sampled every 0.1 m (0.1 m in from the edges); a sample counts when a
// voxel of its 3 x 3 x 3 neighbourhood is occupied (rays at grazing angles nick single voxels).
double mappedFraction(const PropDef& p, const autonomy::Mapper& map) {
  int thin = 0;
  p.size_m.minCoeff(&thin);
  const int a = (thin + 1) % 3, b = (thin + 2) % 3;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(p.yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d centre = p.p_W + Eigen::Vector3d(0, 0, 0.5 * p.size_m.z());
  const double res = map.resolution();
  int total = 0, hit = 0;
  for (double u = -0.5 * p.size_m[a] + 0.1; u <= 0.5 * p.size_m[a] - 0.1 + 1e-9; u += 0.1)
    for (double v = -0.5 * p.size_m[b] + 0.1; v <= 0.5 * p.size_m[b] - 0.1 + 1e-9; v += 0.1) {
      Eigen::Vector3d q = Eigen::Vector3d::Zero();
      q[a] = u, q[b] = v;
      ++total;
      bool found = false;
      for (int i = -1; i <= 1 && !found; ++i)
        for (int j = -1; j <= 1 && !found; ++j)
          for (int k = -1; k <= 1 && !found; ++k)
            found = map.occupancy(centre + R * (q + Eigen::Vector3d(i, j, k) * res)) == 1;
      hit += found;
    }
  return total > 0 ? static_cast<double>(hit) / total : 0.0;
}

bool hasAutonomy(const ScenarioDef& def) {
  for (const MissionStepDef& m : def.mission)
    if (m.kind == StepKind::Autonomy) return true;
  return false;
}

}  // namespace

RunResult runScenario(const ScenarioDef& def, const RunOptions& opt) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  RunResult r;
  std::unique_ptr<World> world_owner;
  try {
    world_owner = std::make_unique<World>(def.world, opt.seed);
  } catch (const InputError& e) {  // the world the scenario describes cannot be built
    throw InputError(withLocation(def, e.what()));
  }
  World& world = *world_owner;
  autonomy::FlightControllerDef fc_def;
  fc_def.airframe = airframeFor(def.world.drone.vehicle);
  autonomy::FlightController fc(fc_def);
  // The scenario's functions (truth(), conditions, user checks) see the ground truth.
  const MissionExecutor* mission_seen = nullptr;
  auto view = [&]() {
    ScriptView v;
    const DroneState& d = world.drone();
    v.t_s = world.time_s();
    v.p_W = d.p_WB;
    v.v_W = d.v_WB;
    const Eigen::Quaterniond& q = d.q_WB;
    v.yaw_deg = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z())) * 180.0 / M_PI;
    v.battery_left_pct = 100.0 * d.battery.soc;
    v.separation_m = world.personCount() > 0 ? world.separationToPeople() : std::numeric_limits<double>::infinity();
    v.collisions = world.collisionCount();
    v.state = mission_seen != nullptr ? mission_seen->currentStateName() : "Wait";
    v.landed = mission_seen != nullptr && mission_seen->landed();
    v.distance_from_start_m = (d.p_WB - def.world.drone.start_W).head<2>().norm();
    v.altitude_m = d.p_WB.z() - def.world.drone.start_W.z();
    return v;
  };
  auto apply = [&](const WorldEvent& e) {
    const bool found = e.kind == WorldEvent::Kind::Start  ? world.startActor(e.name)
                       : e.kind == WorldEvent::Kind::Stop ? world.stopActor(e.name)
                                                          : world.setFan(e.name, e.on, e.speed_mps);
    if (!found) throw std::logic_error("world event for unknown '" + e.name + "'");  // the prelude checks names
  };
  const double start_yaw = def.world.drone.start_yaw_deg * M_PI / 180.0;
  auto mission_owner = def.script ? std::make_unique<MissionExecutor>(*def.script, view, apply, def.world.drone.start_W, start_yaw)
                                  : std::make_unique<MissionExecutor>(def.mission, def.world.drone.start_W, start_yaw);
  MissionExecutor& mission = *mission_owner;
  mission_seen = &mission;
  mission.setStepCheck([&world](const MissionStepDef& s, const Eigen::Vector3d& from) {
    if (s.kind != StepKind::GoTo || s.through_walls) return;
    if (const auto hit = world.firstStaticHit(from, s.target_W)) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "go_to{%g, %g, %g}: the straight line from (%.2f, %.2f, %.2f) passes through '%s' at (%.2f, %.2f, %.2f)",
                    s.target_W.x(), s.target_W.y(), s.target_W.z(), from.x(), from.y(), from.z(), hit->name.c_str(),
                    hit->p_W.x(), hit->p_W.y(), hit->p_W.z());
      throw InputError((s.where.empty() ? std::string() : s.where + ": ") + buf +
                       " (if flying into it is the point, write go_to{..., through_walls = true})");
    }
  });
  Monitors monitors(def, view);
  SensorsDef sd = def.sensors;  // with the vehicle's tracking-camera error
  sd.vio.wander_m = def.world.drone.vehicle.vio_wander_m;
  sd.vio.wander_time_s = def.world.drone.vehicle.vio_wander_time_s;
  sd.vio.latency_s = def.world.drone.vehicle.vio_latency_s;
  std::unique_ptr<Scene> scene;
  const bool video = !opt.video_path.empty();
  if (video || sd.depth.enabled || sd.rgb.enabled || sd.detector.enabled) scene = std::make_unique<Scene>(def.world);
  // The sensors draw from their own stream, apart from the world's.
  SensorSuite sensors(sd, scene.get(), Rng(opt.seed ^ 0x53454e534f5253ull));
  std::unique_ptr<VideoWriter> writer;
  std::unique_ptr<VideoComposer> composer;
  RateSchedule video_sched(30);
  if (video) {
    writer = std::make_unique<VideoWriter>(opt.video_path, opt.video_width, opt.video_height, 30);
    composer = std::make_unique<VideoComposer>(opt.video_width, opt.video_height, sd);
  }
  auto videoFrame = [&] {
    const auto v0 = Clock::now();
    OverlayInfo info;
    info.scenario = def.name;
    info.state = mission.currentState();
    if (world.personCount() > 0) info.closest_person_m = std::max(0.0, world.separationToPeople());
    writer->addFrame(composer->compose(*scene, world, sensors, info).rgb.data());
    ++r.video_frames;
    r.video_s += std::chrono::duration<double>(Clock::now() - v0).count();
  };
  SensorStats& st = r.sensors;
  double valid_sum = 0.0;

  const auto log_every = static_cast<std::uint64_t>(
      std::max(1.0, std::round(def.world.physics_rate_hz / opt.trajectory_rate_hz)));
  r.trajectory.reserve(static_cast<std::size_t>(def.duration_s * opt.trajectory_rate_hz) + 16);
  const auto max_ticks = static_cast<std::uint64_t>(std::llround(def.duration_s * def.world.physics_rate_hz));
  auto next_progress = wall0 + std::chrono::duration<double>(opt.progress_every_s);
  bool completed = false;
  autonomy::Setpoint sp;
  const bool on_ekf = def.controller_state == ControllerState::Estimator;
  autonomy::Estimator ekf;
  std::unique_ptr<autonomy::Mapper> mapper;
  const bool autonomous = hasAutonomy(def);
  if ((def.mapping.enabled || autonomous) && sd.depth.enabled) mapper = std::make_unique<autonomy::Mapper>(def.mapping);
  // The onboard autonomy: people tracker and inspection planner over the map.
  autonomy::PeopleTracker tracker(def.tracker);
  std::unique_ptr<autonomy::InspectionPlanner> planner;
  std::vector<Eigen::Vector3d> people_W;
  double autonomy_t0 = -1.0, autonomy_t1 = -1.0;
  if (autonomous && mapper) {
    planner = std::make_unique<autonomy::InspectionPlanner>(def.planner, mapper->sharedTree(),
                                                            static_cast<std::uint32_t>(opt.seed * 2654435761u + 17u));
    AutonomyLink link;
    link.begin = [&](double t_s, const autonomy::StateEstimate& x, const Eigen::Vector3d& start) {
      autonomy_t0 = t_s;
      planner->begin(static_cast<std::uint64_t>(std::llround(t_s * 1e6)), x, start);
    };
    link.update = [&](double t_s, const autonomy::StateEstimate& x) {
      const auto t_us = static_cast<std::uint64_t>(std::llround(t_s * 1e6));
      const auto p0 = Clock::now();
      const autonomy::Setpoint out = planner->update(t_us, x, tracker, mapper->framesInserted());
      r.planner_s += std::chrono::duration<double>(Clock::now() - p0).count();
      if (planner->finished() && autonomy_t1 < 0) autonomy_t1 = t_s;
      return out;
    };
    link.finished = [&] { return planner->finished(); };
    link.state_count = [&] { return planner->statesEntered().size(); };
    link.state_name = [&](std::size_t i) { return autonomy::plannerStateName(planner->statesEntered()[i]); };
    mission.attach(std::move(link));
  }
  FaceCoverage coverage(def.world);
  // The depth frames anyone reads: the mapper's, the planner's when it relocalises, all of
  // them for the video's depth panel, and for the coverage monitor when there is no mapper
  // (with one, coverage counts what the mapper saw).
  sensors.setDepthDemand([&](std::uint64_t seq) {
    return opt.render_all_depth || video || (mapper ? mapper->takesFrame(seq) : coverage.active()) ||
           (planner && planner->wantsDepth());
  });
  // Motion capture: its own noise stream, so asking for it changes nothing else in the run.
  RateSchedule mocap_sched(def.mocap.rate_hz);
  Rng mocap_rng(opt.seed ^ 0x4d4f434150ull);
  if (def.mocap.rate_hz > 0) r.mocap.reserve(static_cast<std::size_t>(def.duration_s * def.mocap.rate_hz) + 16);
  const Eigen::Vector3d body_half = 0.5 * def.planner.collision_box_m;
  while (true) {
    // The controller flies on the truth or on the EKF fed with the frames up to the last tick.
    const std::uint64_t t_us = world.tick() * world.dtMicros();
    const autonomy::StateEstimate x = on_ekf ? ekf.estimate(t_us) : truthEstimate(world);
    try {
      sp = mission.update(world.time_s(), x);
    } catch (const InputError& e) {  // the scenario's own code failed: end the run, keep what it made
      r.input_error = true;
      r.end_reason = std::string("scenario error: ") + e.what();
      break;
    }
    if (on_ekf && !ekf.initialised()) sp.armed = false;  // never arm before the EKF has a fix
    if (mission.done()) {
      completed = true;
      r.end_reason = "mission completed";
      break;
    }
    if (world.tick() >= max_ticks) {
      r.end_reason = "duration reached";
      break;
    }
    world.setMotorCommand(fc.update(x, sp).u);
    world.step();
    const autonomy::SensorFrame& frame = sensors.sample(world);
    if (on_ekf) {
      ekf.update(frame);
      if (ekf.initialised())
        st.estimate_error_max_m =
            std::max(st.estimate_error_max_m, (ekf.estimate(0).p_WB - world.drone().p_WB).norm());
    }
    const bool have_fix = !on_ekf || ekf.initialised();
    if (planner && have_fix) tracker.recordPose(x);
    if (frame.detections && have_fix) {
      const auto p0 = Clock::now();
      tracker.update(*frame.detections, x);
      r.planner_s += std::chrono::duration<double>(Clock::now() - p0).count();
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
      r.map_s += std::chrono::duration<double>(Clock::now() - m0).count();
    }
    if (frame.depth != nullptr && planner && have_fix) planner->observeDepth(*frame.depth, x);
    if (frame.depth != nullptr && coverage.active())
      coverage.observe(world.drone().T_WB() * frame.depth->T_B_C, *frame.depth);
    tally(st, frame, world, valid_sum);
    if (video && video_sched.due(world.tick() * world.dtMicros())) videoFrame();
    try {
      monitors.update(world, mission);
    } catch (const InputError& e) {
      r.input_error = true;
      r.end_reason = std::string("scenario error: ") + e.what();
      break;
    }
    if (def.mocap.rate_hz > 0 && mocap_sched.due(world.tick() * world.dtMicros())) {
      const DroneState& d = world.drone();
      const Eigen::Vector3d n(mocap_rng.normal(), mocap_rng.normal(), mocap_rng.normal());
      r.mocap.push_back({world.time_s(), d.p_WB + def.mocap.noise_m * n, d.q_WB});
    }
    if (world.tick() % log_every == 0) {
      const DroneState& d = world.drone();
      r.trajectory.push_back(
          {world.time_s(), d.p_WB, x.p_WB, sp.p_WB, d.q_WB, x.q_WB, sp.yaw_rad, mission.currentStateName()});
    }
    if (!world.failure().empty()) {
      r.end_reason = world.failure();
      break;
    }
    if (world.crashed()) {
      r.end_reason = "crashed";
      for (const ContactEvent& c : world.contacts())
        if (c.crash) {
          r.end_reason = std::string("crashed into ") + contactKindName(c.kind) + " '" + c.other + "'";
          break;
        }
      break;
    }
    if (opt.progress && (world.tick() & 1023) == 0 && Clock::now() >= next_progress) {
      const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
      opt.progress(world.time_s(), def.duration_s, wall);
      next_progress = Clock::now() + std::chrono::duration<double>(opt.progress_every_s);
    }
  }
  if (writer) writer->close();
  if (mapper) {
    r.map_frames = mapper->framesInserted();
    if (!opt.map_path.empty()) mapper->write(opt.map_path);
  }
  if (coverage.active()) monitors.setFaceCoverage(coverage.fraction());
  for (const ExpectDef& e : def.expects)
    if (e.signal == Signal::MappedFraction && mapper)
      for (const PropDef& p : def.world.props)
        if (p.name == e.target) monitors.setMappedFraction(p.name, mappedFraction(p, *mapper));
  if (planner) {
    const autonomy::PlannerStats& ps = planner->stats();
    PlannerReport& pr = r.planner;
    pr.ran = !planner->statesEntered().empty();
    pr.ticks = ps.ticks;
    pr.tick_median_s = median(ps.tick_s);
    pr.tick_max_s = ps.tick_s.empty() ? 0.0 : *std::max_element(ps.tick_s.begin(), ps.tick_s.end());
    pr.rrt_calls = ps.rrt_calls;
    pr.rrt_failures = ps.rrt_failures;
    pr.rrt_median_s = median(ps.rrt_solve_s);
    pr.rrt_max_s = ps.rrt_solve_s.empty() ? 0.0 : *std::max_element(ps.rrt_solve_s.begin(), ps.rrt_solve_s.end());
    pr.rrt_raw_length_m = ps.rrt_raw_length_m;
    pr.rrt_cleaned_length_m = ps.rrt_cleaned_length_m;
    pr.replans = ps.replans;
    pr.person_holds = ps.person_holds;
    pr.person_retreats = ps.person_retreats;
    pr.zigzag_waypoints = ps.zigzag_waypoints;
    pr.zigzag_skipped = ps.zigzag_skipped;
    pr.zigzag_rows = ps.zigzag_rows;
    pr.relocalised = ps.relocalised;
    pr.relocalisation_m = ps.relocalisation_m;
    pr.face_distance_m = ps.face_distance_m;
    pr.face_width_m = ps.face_width_m;
    pr.face_bottom_m = ps.face_bottom_m;
    pr.face_top_m = ps.face_top_m;
    pr.people_tracks = tracker.tracksStarted();
    pr.person_points_masked = mapper->personPointsMasked();
    pr.path_length_m = planner->distanceFlown();
    if (autonomy_t0 >= 0) pr.mission_time_s = (autonomy_t1 >= 0 ? autonomy_t1 : world.time_s()) - autonomy_t0;
    pr.stop_reason = ps.stop_reason;
    if (pr.ran) pr.final_state = autonomy::plannerStateName(planner->state());
  }
  try {
    r.expectations = monitors.finish(world, mission, completed);
  } catch (const InputError& e) {  // a user check failed at the end: the run's files still get written
    r.input_error = true;
    r.end_reason = std::string("scenario error: ") + e.what();
  }
  r.metrics = monitors.metrics();
  r.contacts = world.contacts();
  r.sim_time_s = world.time_s();
  st.depth_frames = static_cast<int>(sensors.depthFramesDue());
  st.depth_valid_fraction = st.depth_frames_rendered > 0 ? valid_sum / st.depth_frames_rendered : 0.0;
  st.distance_flown_m = sensors.distanceFlown();
  st.render_s = sensors.renderSeconds();
  st.vio_rejected = ekf.rejectedVio();
  r.state_hash = world.stateHash();
  bool all = true;
  for (const auto& e : r.expectations) all = all && e.passed;
  r.verdict = !world.failure().empty() || r.input_error ? "error" : all ? "pass" : "fail";
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  return r;
}

}  // namespace adit
