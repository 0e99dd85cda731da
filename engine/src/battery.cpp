#include "engine/battery.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace adit {

double cellOpenCircuitVoltage(double soc) {
  // A typical LiPo discharge curve (resting voltage per cell), soc in steps of 10 %.
  static constexpr std::array<double, 11> kV = {3.27, 3.61, 3.69, 3.71, 3.73, 3.77, 3.79, 3.84, 3.91, 4.02, 4.20};
  const double x = std::clamp(soc, 0.0, 1.0) * 10.0;
  const int i = std::min(static_cast<int>(x), 9);
  return kV[i] + (kV[i + 1] - kV[i]) * (x - i);
}

BatteryState batteryInitial(const BatteryDef& def) {
  BatteryState s;
  s.soc = def.initial_soc;
  s.voltage_V = def.cells * cellOpenCircuitVoltage(s.soc);
  return s;
}

void batteryStep(const BatteryDef& def, BatteryState& s, double power_W, double dt) {
  const double e = def.cells * cellOpenCircuitVoltage(s.soc);
  const double r = def.internal_resistance_ohm;
  const double p = std::max(0.0, power_W);
  const double disc = e * e - 4.0 * r * p;
  // Past the pack's maximum power the current is capped at E / 2R (terminal voltage E / 2).
  const double i = disc > 0.0 ? (e - std::sqrt(disc)) / (2.0 * r) : e / (2.0 * r);
  s.current_A = i;
  s.voltage_V = e - i * r;
  const double used_mAh = i * dt / 3.6;
  s.used_mAh += used_mAh;
  s.soc = std::max(0.0, s.soc - used_mAh / def.capacity_mAh);
}

}  // namespace adit
