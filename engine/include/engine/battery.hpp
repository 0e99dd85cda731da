#pragma once
// LiPo pack: open-circuit voltage from state of charge, sag across the internal resistance.

namespace adit {

struct BatteryDef {
  int cells = 4;
  double capacity_mAh = 6000.0;
  double internal_resistance_ohm = 0.02;  // whole pack, incl. wiring
  double initial_soc = 1.0;
  double avionics_power_W = 20.0;  // companion computer, cameras, FC
};

struct BatteryState {
  double soc = 1.0;        // 0..1
  double voltage_V = 0.0;  // terminal voltage under the last load
  double current_A = 0.0;
  double used_mAh = 0.0;
};

double cellOpenCircuitVoltage(double soc);
BatteryState batteryInitial(const BatteryDef& def);
// Draws power_W for dt seconds: solves V = E - I R, P = V I for the current.
void batteryStep(const BatteryDef& def, BatteryState& s, double power_W, double dt);

}  // namespace adit
