#include "autonomy/flight_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace adit::autonomy;

namespace {

// A 250 mm X quad as PX4 numbers it: 0 front-right CCW, 1 rear-left CCW, 2 front-left CW,
// 3 rear-right CW.
FlightControllerDef quadDef() {
  FlightControllerDef d;
  const double a = 0.125 / std::sqrt(2.0);
  d.airframe.mass_kg = 1.2;
  d.airframe.max_thrust_per_motor_N = 6.13;
  d.airframe.rotor_xy_B = {Eigen::Vector2d(a, -a), Eigen::Vector2d(-a, a), Eigen::Vector2d(a, a),
                           Eigen::Vector2d(-a, -a)};
  d.airframe.spin = {1, 1, -1, -1};
  return d;
}

MotorCommand runFor(FlightController& fc, const StateEstimate& x0, const Setpoint& sp, int ticks) {
  StateEstimate x = x0;
  MotorCommand m;
  for (int k = 0; k < ticks; ++k) {
    x.t_us = static_cast<std::uint64_t>(k) * 1000;
    m = fc.update(x, sp);
  }
  return m;
}

}  // namespace

TEST(FlightController, DisarmedGivesZeroThrottle) {
  FlightController fc(quadDef());
  Setpoint sp;
  sp.armed = false;
  const MotorCommand m = runFor(fc, StateEstimate{}, sp, 20);
  for (double u : m.u) EXPECT_EQ(u, 0.0);
}

TEST(FlightController, HoverAtSetpointCommandsWeightEquallyOnAllMotors) {
  FlightController fc(quadDef());
  Setpoint sp;
  sp.armed = true;
  sp.p_WB = Eigen::Vector3d(0, 0, 1);
  StateEstimate x;
  x.p_WB = sp.p_WB;
  const MotorCommand m = runFor(fc, x, sp, 50);
  EXPECT_NEAR(fc.collective(), 1.2 * 9.80665, 1e-6);
  const double expected_u = std::sqrt(1.2 * 9.80665 / 4 / 6.13);
  for (double u : m.u) EXPECT_NEAR(u, expected_u, 1e-9);
}

TEST(FlightController, BatteryCompensationLowersThrottleAtHighVoltage) {
  FlightController fc(quadDef());
  Setpoint sp;
  sp.armed = true;
  StateEstimate x;
  x.battery_voltage_V = 16.8;
  const MotorCommand m = runFor(fc, x, sp, 50);
  const double nominal = std::sqrt(1.2 * 9.80665 / 4 / 6.13);
  EXPECT_NEAR(m.u[0], nominal * 14.8 / 16.8, 1e-9);
}

TEST(FlightController, TargetToTheLeftRollsLeftByRaisingTheRightMotors) {
  // To accelerate towards +y the thrust tilts towards +y: a negative roll, so the right-hand
  // motors (0 and 3, y < 0) push harder than the left ones.
  FlightController fc(quadDef());
  Setpoint sp;
  sp.armed = true;
  sp.p_WB = Eigen::Vector3d(0, 1, 0);
  const MotorCommand m = runFor(fc, StateEstimate{}, sp, 20);
  EXPECT_GT(m.u[0], m.u[2]);
  EXPECT_GT(m.u[3], m.u[1]);
  EXPECT_LT(fc.rateSetpoint().x(), 0.0);
}

// At the setpoint with no velocity error, a commanded acceleration still tilts the thrust
// (a = g tan(tilt)); the vehicle is not accelerating yet, so the D term, on the rate of the
// velocity error, adds vel_d_xy times the shortfall. The rotor drag along the planned
// velocity is cancelled as well.
TEST(FlightController, AccelerationFeedForwardTiltsTheThrustWithoutAnError) {
  const auto tiltAlongX = [](FlightControllerDef d, const Setpoint& sp) {
    FlightController fc(d);
    StateEstimate x;
    x.v_WB = sp.v_ff_WB;
    runFor(fc, x, sp, 11);  // the position loop has run twice: its D term is settled
    const Eigen::Vector3d z_B = fc.attitudeSetpoint() * Eigen::Vector3d::UnitZ();
    return std::atan2(z_B.x(), z_B.z());
  };
  Setpoint sp;
  sp.armed = true;
  sp.a_ff_WB = Eigen::Vector3d(1.0, 0, 0);
  EXPECT_NEAR(tiltAlongX(quadDef(), sp), std::atan((1.0 + quadDef().vel_d_xy) / 9.80665), 1e-9);
  FlightControllerDef dragging = quadDef();
  dragging.airframe.drag_per_speed_1ps = 0.2;
  sp.a_ff_WB.setZero();
  sp.v_ff_WB = Eigen::Vector3d(1.5, 0, 0);
  EXPECT_NEAR(tiltAlongX(dragging, sp), std::atan(0.3 / 9.80665), 1e-9);
}

TEST(FlightController, YawLeftSpeedsUpTheClockwiseMotors) {
  // A CCW propeller pushes the body clockwise; yawing CCW (+z) needs the CW motors (2, 3).
  FlightController fc(quadDef());
  Setpoint sp;
  sp.armed = true;
  sp.yaw_rad = 0.5;
  const MotorCommand m = runFor(fc, StateEstimate{}, sp, 20);
  EXPECT_GT(m.u[2] + m.u[3], m.u[0] + m.u[1]);
  EXPECT_GT(fc.rateSetpoint().z(), 0.0);
}

TEST(FlightController, VelocitySetpointIsLimited) {
  FlightControllerDef d = quadDef();
  FlightController fc(d);
  Setpoint sp;
  sp.armed = true;
  sp.p_WB = Eigen::Vector3d(100, 0, 100);
  runFor(fc, StateEstimate{}, sp, 30);
  EXPECT_NEAR(fc.velocitySetpoint().head<2>().norm(), d.max_vel_xy_mps, 1e-9);
  EXPECT_NEAR(fc.velocitySetpoint().z(), d.max_vel_up_mps, 1e-9);
}

TEST(FlightController, TiltIsLimitedAndThrottlesStayInRange) {
  FlightControllerDef d = quadDef();
  FlightController fc(d);
  Setpoint sp;
  sp.armed = true;
  sp.p_WB = Eigen::Vector3d(50, 0, 0);
  StateEstimate x;
  x.v_WB = Eigen::Vector3d(-10, 0, 0);  // flying away fast: a large velocity error
  const MotorCommand m = runFor(fc, x, sp, 30);
  const Eigen::Vector3d z = fc.attitudeSetpoint() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::acos(z.z()) * 180 / M_PI, d.max_tilt_deg, 1e-6);
  for (double u : m.u) {
    EXPECT_GE(u, 0.0);
    EXPECT_LE(u, 1.0);
  }
}

TEST(FlightController, LoopsRunAtTheirOwnRates) {
  // The position loop runs every 10 ms: a setpoint change is seen only at the next period.
  FlightController fc(quadDef());
  Setpoint sp;
  sp.armed = true;
  StateEstimate x;
  x.t_us = 0;
  fc.update(x, sp);
  sp.p_WB = Eigen::Vector3d(1, 0, 0);
  x.t_us = 5000;
  fc.update(x, sp);
  EXPECT_EQ(fc.velocitySetpoint().x(), 0.0);
  x.t_us = 10000;
  fc.update(x, sp);
  EXPECT_NEAR(fc.velocitySetpoint().x(), 0.95, 1e-12);
}

// PX4's offboard forms: a velocity setpoint skips the position P (the position is not
// read) and turns the yaw setpoint at its rate; an attitude setpoint is flown as given with
// its collective.
TEST(FlightController, VelocityFormFliesTheVelocityAndTurnsTheYawAtItsRate) {
  FlightController fc(quadDef());
  Setpoint sp;
  sp.armed = true;
  sp.form = SetpointForm::Velocity;
  sp.p_WB = Eigen::Vector3d(100, 100, 100);  // not read in this form
  sp.v_ff_WB = Eigen::Vector3d(1.0, 0.0, 0.0);
  sp.yaw_rate_radps = 0.5;
  runFor(fc, StateEstimate{}, sp, 1001);  // 1 s: 100 position-loop steps of 10 ms
  EXPECT_NEAR(fc.velocitySetpoint().x(), 1.0, 1e-12);
  EXPECT_NEAR(fc.velocitySetpoint().y(), 0.0, 1e-12);
  const Eigen::Vector3d x_B = fc.attitudeSetpoint() * Eigen::Vector3d::UnitX();
  // 101 position-loop steps (t = 0 .. 1 s) of 0.005 rad; the tilted x axis reads a little more
  EXPECT_NEAR(std::atan2(x_B.y(), x_B.x()), 0.505, 0.03);
  EXPECT_GT((fc.attitudeSetpoint() * Eigen::Vector3d::UnitZ()).x(), 0.05);  // tilted forward
}

TEST(FlightController, AttitudeFormFliesTheAttitudeAndTheCollectiveAsGiven) {
  FlightController fc(quadDef());
  Setpoint sp;
  sp.armed = true;
  sp.form = SetpointForm::Attitude;
  sp.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  sp.thrust = 0.4;
  runFor(fc, StateEstimate{}, sp, 20);
  EXPECT_TRUE(fc.attitudeSetpoint().isApprox(sp.q_WB, 1e-12));
  EXPECT_NEAR(fc.collective(), 0.4 * 4 * 6.13, 1e-9);
  EXPECT_GT(fc.rateSetpoint().x(), 0.5);  // rolling towards it
}
