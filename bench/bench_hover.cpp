// Hover benchmark: physics + control only, 1 kHz, one core. Fixed workload: the vehicle
// prototype_v1 hovering at 1 m for 60 s of simulated time, flown on the true state, on an
// open floor or (--tunnel) inside the 40 m reference horseshoe tunnel split into 5 m chunks.
// Prints the real-time factor (median of --repeat runs) and a breakdown; the breakdown
// times one step in 16 so the clock reads do not weigh on the total.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "autonomy/flight_controller.hpp"
#include "sim/simulation.hpp"
#include "engine/world.hpp"
#include "scripting/scenario_def.hpp"

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  int repeat = 5;
  double sim_s = 60.0;
  bool tunnel = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--tunnel"))
      tunnel = true;
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
      repeat = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc)
      sim_s = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_hover [--tunnel] [--repeat N] [--seconds S]\n");
      return 2;
    }
  }
  if (repeat < 1 || !(sim_s > 0) || sim_s > 1e6) {
    std::fprintf(stderr, "bench_hover: --repeat takes a whole number of at least 1, --seconds a positive time\n");
    return 2;
  }
  adit::ScenarioDef def = adit::loadScenario(ADIT_SOURCE_DIR "/scenarios/hover.lua");
  if (tunnel) {
    adit::TunnelDef t;
    t.segments = {adit::SegmentDef{adit::SegmentKind::Straight, 40.0, 0, 0}};
    def.world.tunnel = t;
    def.world.ground_plane = false;
    def.world.drone.start_W = Eigen::Vector3d(5, 0, 0);
  }
  std::vector<double> rtf, physics_share, control_share;
  for (int r = 0; r < repeat; ++r) {
    adit::World world(def.world, 1);
    adit::autonomy::FlightControllerDef fc_def;
    fc_def.airframe = adit::airframeFor(def.world.drone.vehicle);
    adit::autonomy::FlightController fc(fc_def);
    adit::autonomy::Setpoint sp;
    sp.armed = true;
    sp.p_WB = def.world.drone.start_W + Eigen::Vector3d(0, 0, 1.0);
    const auto ticks = static_cast<std::uint64_t>(sim_s * def.world.physics_rate_hz);
    double t_phys = 0, t_ctrl = 0;
    const auto t0 = Clock::now();
    for (std::uint64_t k = 0; k < ticks; ++k) {
      const bool timed = (k & 15) == 0;
      Clock::time_point a, b, c;
      if (timed) a = Clock::now();
      const adit::autonomy::StateEstimate x = adit::truthEstimate(world);
      world.setMotorCommand(fc.update(x, sp).u);
      if (timed) b = Clock::now();
      world.step();
      if (timed) {
        c = Clock::now();
        t_ctrl += 16 * std::chrono::duration<double>(b - a).count();
        t_phys += 16 * std::chrono::duration<double>(c - b).count();
      }
    }
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if ((world.drone().p_WB - sp.p_WB).norm() > 0.05) {
      std::fprintf(stderr, "bench_hover: the vehicle did not hover (z = %.3f)\n", world.drone().p_WB.z());
      return 1;
    }
    rtf.push_back(sim_s / wall);
    physics_share.push_back(t_phys / (t_phys + t_ctrl));
    control_share.push_back(t_ctrl / (t_phys + t_ctrl));
    std::printf("run %d: RTF %.0f (%.3f s wall for %.0f s simulated)\n", r + 1, sim_s / wall, wall, sim_s);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("hover 1 kHz physics + control, %s: RTF median %.0f over %d runs (target >= 500)\n",
              tunnel ? "in the 40 m tunnel" : "open floor", median(rtf), repeat);
  std::printf(
      "breakdown of a step: physics %.0f %%, control %.0f %%, rendering 0 %%, mapping 0 %%, "
      "planning 0 %%, scripting 0 %% (%.2f us per step)\n",
      100 * median(physics_share), 100 * median(control_share), 1e6 / (1000.0 * median(rtf)));
  return 0;
}
