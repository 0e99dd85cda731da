#include "engine/battery.hpp"

#include <gtest/gtest.h>

using namespace adit;

TEST(Battery, FullPackRestsAt4V2PerCell) {
  BatteryDef d;
  EXPECT_NEAR(batteryInitial(d).voltage_V, 16.8, 1e-9);
}

TEST(Battery, VoltageSagsUnderLoadByCurrentTimesResistance) {
  BatteryDef d;
  BatteryState s = batteryInitial(d);
  batteryStep(d, s, 500.0, 0.001);
  EXPECT_GT(s.current_A, 25.0);
  EXPECT_NEAR(s.voltage_V, 4 * cellOpenCircuitVoltage(1.0) - s.current_A * d.internal_resistance_ohm, 1e-3);
  EXPECT_NEAR(s.voltage_V * s.current_A, 500.0, 1e-6);
}

TEST(Battery, ChargeFallsWithTheEnergyDrawn) {
  BatteryDef d;
  BatteryState s = batteryInitial(d);
  for (int i = 0; i < 60000; ++i) batteryStep(d, s, 500.0, 0.001);  // one minute at 500 W
  EXPECT_NEAR(s.used_mAh, s.current_A * 60.0 / 3.6, 0.05 * s.used_mAh);
  EXPECT_NEAR(s.soc, 1.0 - s.used_mAh / d.capacity_mAh, 1e-9);
  EXPECT_LT(s.voltage_V, 16.8);
}

TEST(Battery, OpenCircuitVoltageIsMonotonic) {
  for (double soc = 0.0; soc < 1.0; soc += 0.01)
    EXPECT_LE(cellOpenCircuitVoltage(soc), cellOpenCircuitVoltage(soc + 0.01));
}
