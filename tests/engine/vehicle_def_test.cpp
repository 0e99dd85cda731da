#include "engine/vehicle_def.hpp"

#include <gtest/gtest.h>

#include "engine/errors.hpp"

using namespace adit;

TEST(VehicleDef, DefaultsPassTheDesignRule) { EXPECT_NO_THROW(validateVehicle(VehicleDef{})); }

TEST(VehicleDef, UnderpoweredVehicleIsRefusedNamingBothNumbers) {
  VehicleDef v;
  v.mass_kg = 1.3;  // 2500 g of thrust < 2 x 1300 g
  try {
    validateVehicle(v);
    FAIL() << "an underpowered vehicle was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("2500 g"), std::string::npos) << m;
    EXPECT_NE(m.find("2600 g"), std::string::npos) << m;
    EXPECT_NE(m.find("underpowered"), std::string::npos) << m;
  }
}

TEST(VehicleDef, NegativeOrNanSizesAreRefused) {
  VehicleDef v;
  v.diagonal_m = -0.25;
  EXPECT_THROW(validateVehicle(v), InputError);
  v = VehicleDef{};
  v.mass_kg = std::nan("");
  EXPECT_THROW(validateVehicle(v), InputError);
}

TEST(VehicleDef, XLayoutPutsRotorsOnTheDiagonalInPx4Order) {
  VehicleDef v;
  const auto r = rotorLayout(v);
  for (const auto& x : r) EXPECT_NEAR(x.p_B.head<2>().norm(), v.diagonal_m / 2, 1e-12);
  EXPECT_GT(r[0].p_B.x(), 0);
  EXPECT_LT(r[0].p_B.y(), 0);  // front right
  EXPECT_LT(r[1].p_B.x(), 0);
  EXPECT_GT(r[1].p_B.y(), 0);  // rear left
  EXPECT_EQ(r[0].spin + r[1].spin + r[2].spin + r[3].spin, 0);
}
