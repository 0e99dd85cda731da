// Hover benchmark: physics + control only, 1 kHz, one core. Fixed workload: the vehicle
// prototype_v1 hovering at 1 m on an open floor for 60 s of simulated time, flown on the
// true state. Prints the real-time factor (median of --repeat runs) and a breakdown.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "autonomy/flight_controller.hpp"
#include "cli/simulation.hpp"
#include "engine/world.hpp"
#include "scripting/scenario_def.hpp"

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  int repeat = 5;
  double sim_s = 60.0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc) sim_s = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_hover [--repeat N] [--seconds S]\n");
      return 2;
    }
  }
  const adit::ScenarioDef def = adit::loadScenario(ADIT_SOURCE_DIR "/scenarios/hover.lua");
  std::vector<double> rtf, physics_share, control_share;
  for (int r = 0; r < repeat; ++r) {
    adit::World world(def.world, 1);
    adit::autonomy::FlightControllerDef fc_def;
    fc_def.airframe = adit::airframeFor(def.world.drone.vehicle);
    adit::autonomy::FlightController fc(fc_def);
    adit::autonomy::Setpoint sp;
    sp.armed = true;
    sp.p_WB = Eigen::Vector3d(0, 0, 1.0);
    const auto ticks = static_cast<std::uint64_t>(sim_s * def.world.physics_rate_hz);
    double t_phys = 0, t_ctrl = 0;
    const auto t0 = Clock::now();
    for (std::uint64_t k = 0; k < ticks; ++k) {
      const auto a = Clock::now();
      const adit::DroneState& d = world.drone();
      adit::autonomy::StateEstimate x;
      x.t_us = world.tick() * world.dtMicros();
      x.p_WB = d.p_WB;
      x.v_WB = d.v_WB;
      x.q_WB = d.q_WB;
      x.w_WB_B = d.w_WB_B;
      x.battery_voltage_V = d.battery.voltage_V;
      world.setMotorCommand(fc.update(x, sp).u);
      const auto b = Clock::now();
      world.step();
      const auto c = Clock::now();
      t_ctrl += std::chrono::duration<double>(b - a).count();
      t_phys += std::chrono::duration<double>(c - b).count();
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (std::abs(world.drone().p_WB.z() - 1.0) > 0.05) {
      std::fprintf(stderr, "bench_hover: the vehicle did not hover (z = %.3f)\n", world.drone().p_WB.z());
      return 1;
    }
    rtf.push_back(sim_s / wall);
    physics_share.push_back(t_phys / wall);
    control_share.push_back(t_ctrl / wall);
    std::printf("run %d: RTF %.0f (%.3f s wall for %.0f s simulated)\n", r + 1, sim_s / wall, wall, sim_s);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("hover 1 kHz physics + control: RTF median %.0f over %d runs (target >= 500)\n", median(rtf), repeat);
  std::printf("breakdown: physics %.0f %%, control %.0f %%, rendering 0 %%, mapping 0 %%, planning 0 %%, "
              "scripting 0 %% (timer overhead in the rest)\n",
              100 * median(physics_share), 100 * median(control_share));
  return 0;
}
