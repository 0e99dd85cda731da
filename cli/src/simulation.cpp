#include "cli/simulation.hpp"

#include <chrono>
#include <cmath>

#include "cli/mission.hpp"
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
}  // namespace

RunResult runScenario(const ScenarioDef& def, const RunOptions& opt) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  RunResult r;
  World world(def.world, opt.seed);
  autonomy::FlightControllerDef fc_def;
  fc_def.airframe = airframeFor(def.world.drone.vehicle);
  autonomy::FlightController fc(fc_def);
  MissionExecutor mission(def.mission, def.world.drone.start_W, def.world.drone.start_yaw_deg * M_PI / 180.0);
  Monitors monitors(def);

  const auto log_every = static_cast<std::uint64_t>(
      std::max(1.0, std::round(def.world.physics_rate_hz / opt.trajectory_rate_hz)));
  r.trajectory.reserve(static_cast<std::size_t>(def.duration_s * opt.trajectory_rate_hz) + 16);
  const auto max_ticks = static_cast<std::uint64_t>(std::llround(def.duration_s * def.world.physics_rate_hz));
  auto next_progress = wall0 + std::chrono::duration<double>(opt.progress_every_s);
  bool completed = false;
  autonomy::Setpoint sp;
  while (true) {
    const autonomy::StateEstimate x = truthEstimate(world);
    sp = mission.update(world.time_s(), x);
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
    monitors.update(world, mission);
    if (world.tick() % log_every == 0) {
      const DroneState& d = world.drone();
      r.trajectory.push_back({world.time_s(), d.p_WB, x.p_WB, sp.p_WB, d.q_WB, x.q_WB, sp.yaw_rad});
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
  r.expectations = monitors.finish(world, mission, completed);
  r.metrics = monitors.metrics();
  r.contacts = world.contacts();
  r.sim_time_s = world.time_s();
  r.state_hash = world.stateHash();
  bool all = true;
  for (const auto& e : r.expectations) all = all && e.passed;
  r.verdict = !world.failure().empty() ? "error" : all ? "pass" : "fail";
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  return r;
}

}  // namespace adit
