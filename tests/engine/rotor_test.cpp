#include "engine/rotor.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace adit;

TEST(Rotor, FourRotorsAtFullThrottleGiveThePublishedStaticThrust) {
  VehicleDef v;
  const RotorModel m = rotorModel(v);
  const double w = maxRotorSpeed(v, v.thrust_reference_voltage_V);
  EXPECT_NEAR(4 * m.kf * w * w / kStandardGravity, v.static_thrust_total_kg, 1e-9);
}

TEST(Rotor, HoverSpeedGivesAQuarterOfTheWeight) {
  VehicleDef v;
  const RotorModel m = rotorModel(v);
  const double w = std::sqrt(v.mass_kg * kStandardGravity / 4 / m.kf);
  const RotorWrench r = rotorWrench(m, rotorLayout(v)[0], w, Eigen::Vector3d::Zero());
  EXPECT_NEAR(r.thrust_N, v.mass_kg * kStandardGravity / 4, 1e-9);
  EXPECT_NEAR(r.f_B.z(), r.thrust_N, 1e-12);
}

TEST(Rotor, CounterClockwisePropellerTwistsTheBodyClockwise) {
  VehicleDef v;
  const RotorModel m = rotorModel(v);
  RotorDef ccw{Eigen::Vector3d::Zero(), +1}, cw{Eigen::Vector3d::Zero(), -1};
  EXPECT_LT(rotorWrench(m, ccw, 2000, Eigen::Vector3d::Zero()).tau_B.z(), 0.0);
  EXPECT_GT(rotorWrench(m, cw, 2000, Eigen::Vector3d::Zero()).tau_B.z(), 0.0);
  EXPECT_NEAR(-rotorWrench(m, ccw, 2000, Eigen::Vector3d::Zero()).tau_B.z(), m.km * 2000 * 2000, 1e-12);
}

TEST(Rotor, ThrustFallsWithAxialInflowAndVanishesAtPitchSpeed) {
  VehicleDef v;
  const RotorModel m = rotorModel(v);
  const RotorDef r{Eigen::Vector3d::Zero(), 1};
  const double w = 2000;
  const double t0 = rotorWrench(m, r, w, Eigen::Vector3d::Zero()).thrust_N;
  EXPECT_LT(rotorWrench(m, r, w, Eigen::Vector3d(0, 0, 2)).thrust_N, t0);
  EXPECT_GT(rotorWrench(m, r, w, Eigen::Vector3d(0, 0, -2)).thrust_N, t0);
  const double pitch_speed = v.prop_pitch_m * w / (2 * M_PI);  // J = J0
  EXPECT_NEAR(rotorWrench(m, r, w, Eigen::Vector3d(0, 0, pitch_speed)).thrust_N, 0.0, 1e-9);
}

TEST(Rotor, RotorDragOpposesInPlaneAirSpeedInProportionToSpeed) {
  VehicleDef v;
  const RotorModel m = rotorModel(v);
  const RotorDef r{Eigen::Vector3d::Zero(), 1};
  const RotorWrench a = rotorWrench(m, r, 2000, Eigen::Vector3d(1, 0, 0));
  const RotorWrench b = rotorWrench(m, r, 2000, Eigen::Vector3d(2, 0, 0));
  EXPECT_LT(a.f_B.x(), 0.0);
  EXPECT_NEAR(b.f_B.x(), 2 * a.f_B.x(), 1e-12);
  EXPECT_NEAR(a.f_B.x(), -v.rotor_drag_coefficient * 2000, 1e-12);
}

TEST(Rotor, MotorLagStepResponseIsFirstOrderWithAsymmetricTimeConstants) {
  VehicleDef v;
  const RotorModel m = rotorModel(v);
  const double dt = 0.001, target = 2000;
  double w = 0;
  int k = 0;
  for (; k < static_cast<int>(std::lround(v.motor_tau_up_s / dt)); ++k) w = motorLagStep(m, w, target, dt);
  EXPECT_NEAR(w / target, 1 - std::exp(-1.0), 1e-9);  // 63 % after one time constant
  for (k = 0; k < 200; ++k) w = motorLagStep(m, w, target, dt);
  EXPECT_NEAR(w, target, 1e-3);
  for (k = 0; k < static_cast<int>(std::lround(v.motor_tau_down_s / dt)); ++k) w = motorLagStep(m, w, 0.0, dt);
  EXPECT_NEAR(w / target, std::exp(-1.0), 1e-3);  // spinning down is slower
}
