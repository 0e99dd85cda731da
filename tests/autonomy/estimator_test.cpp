#include "autonomy/estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace adit::autonomy;

namespace {

constexpr double kG = 9.80665;

// A vehicle at rest at p, heading yaw; feeds the estimator IMU at 500 Hz, VIO at 200 Hz
// (when `vio`), compass at 50 Hz, for `seconds`, starting at t_us.
std::uint64_t feedAtRest(Estimator& e, std::uint64_t t_us, double seconds, const Eigen::Vector3d& p, double yaw,
                         const Eigen::Vector3d& accel_bias, bool vio) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const std::uint64_t end = t_us + static_cast<std::uint64_t>(seconds * 1e6);
  for (; t_us < end; t_us += 1000) {
    SensorFrame f;
    f.t_us = t_us;
    if (t_us % 2000 == 0) f.imu = ImuSample{t_us, q.conjugate() * Eigen::Vector3d(0, 0, kG) + accel_bias, {0, 0, 0}};
    if (vio && t_us % 5000 == 0) f.vio = VioSample{t_us, true, p, Eigen::Vector3d::Zero(), q};
    if (t_us % 20000 == 0) f.compass = CompassSample{t_us, yaw};
    e.update(f);
  }
  return t_us;
}

}  // namespace

TEST(Estimator, WaitsForTheFirstTrackedVioSample) {
  Estimator e;
  SensorFrame f;
  f.imu = ImuSample{2000, {0, 0, kG}, {0, 0, 0}};
  EXPECT_FALSE(e.update(f));
  f.vio = VioSample{5000, false, {1, 2, 3}, {0, 0, 0}, Eigen::Quaterniond::Identity()};
  EXPECT_FALSE(e.update(f));
  f.vio->tracking = true;
  EXPECT_TRUE(e.update(f));
  EXPECT_EQ(e.estimate(5000).p_WB, Eigen::Vector3d(1, 2, 3));
}

TEST(Estimator, HoldsARestingPoseAndLearnsTheAccelerometerBias) {
  Estimator e;
  const Eigen::Vector3d p(2, -1, 1), bias(0.05, -0.03, 0.08);
  feedAtRest(e, 0, 30.0, p, 0.7, bias, true);
  const StateEstimate x = e.estimate(0);
  EXPECT_LT((x.p_WB - p).norm(), 0.01);
  EXPECT_LT(x.v_WB.norm(), 0.01);
  EXPECT_LT((e.accelBias() - bias).norm(), 0.02);
  const Eigen::Vector3d fwd = x.q_WB * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(fwd.y(), fwd.x()), 0.7, 0.01);
}

TEST(Estimator, DeadReckonsWithoutVioAndStaysBounded) {
  Estimator e;
  const Eigen::Vector3d p(0, 0, 1), bias(0.05, 0.0, -0.04);
  std::uint64_t t = feedAtRest(e, 0, 20.0, p, 0.0, bias, true);  // learn the bias
  t = feedAtRest(e, t, 3.0, p, 0.0, bias, false);                // tracking lost for 3 s
  EXPECT_LT((e.estimate(t).p_WB - p).norm(), 0.1);
  // Its uncertainty grew while it could not see.
  const double sigma = std::sqrt(e.covariance().block<3, 3>(0, 0).trace());
  EXPECT_GT(sigma, 0.01);
  feedAtRest(e, t, 2.0, p, 0.0, bias, true);  // tracking is back
  EXPECT_LT((e.estimate(0).p_WB - p).norm(), 0.01);
}

TEST(Estimator, CompassAloneKeepsTheHeading) {
  Estimator e;
  std::uint64_t t = feedAtRest(e, 0, 2.0, Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3d::Zero(), true);
  feedAtRest(e, t, 10.0, Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3d::Zero(), false);
  const Eigen::Vector3d fwd = e.estimate(0).q_WB * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(fwd.y(), fwd.x()), 1.0, 0.01);
}

TEST(Estimator, FollowsADriftingVioWithoutDivergingOrLaggingBehind) {
  // Cruising at 0.5 m/s for 120 s while VIO drifts 1 % of the distance flown, sideways and
  // up: the EKF cannot know the drift, so it must follow the VIO closely, keep the true
  // velocity, and keep its covariance bounded.
  Estimator e;
  const Eigen::Vector3d v(0.5, 0, 0), drift_dir = Eigen::Vector3d(0, 1, 0.3).normalized();
  double worst_vio = 0.0, worst_v = 0.0;
  for (std::uint64_t t = 0; t <= 120000000; t += 1000) {
    const double ts = t * 1e-6;
    const Eigen::Vector3d p = Eigen::Vector3d(0, 0, 1) + v * ts;
    const Eigen::Vector3d p_vio = p + drift_dir * (0.01 * v.norm() * ts);
    SensorFrame f;
    f.t_us = t;
    if (t % 2000 == 0) f.imu = ImuSample{t, {0, 0, kG}, {0, 0, 0}};
    if (t % 5000 == 0) f.vio = VioSample{t, true, p_vio, v, Eigen::Quaterniond::Identity()};
    if (t % 20000 == 0) f.compass = CompassSample{t, 0.0};
    e.update(f);
    if (ts > 5.0) {
      const StateEstimate x = e.estimate(t);
      worst_vio = std::max(worst_vio, (x.p_WB - p_vio).norm());
      worst_v = std::max(worst_v, (x.v_WB - v).norm());
    }
  }
  EXPECT_LT(worst_vio, 0.03);
  EXPECT_LT(worst_v, 0.05);
  const double sigma = std::sqrt(e.covariance().block<3, 3>(0, 0).trace());
  EXPECT_LT(sigma, 0.05);
  EXPECT_TRUE(e.covariance().allFinite());
}

// The IMU prediction's covariance step, done block by block, is the dense F P F^T + Q of the
// error-state transition (to rounding).
TEST(Estimator, PredictsTheCovarianceAsTheDenseTransitionDoes) {
  Estimator e;
  const std::uint64_t t = feedAtRest(e, 0, 2.0, {1, 2, 1}, 0.4, {0.02, -0.01, 0.03}, true);  // a full P
  const Eigen::Matrix<double, 15, 15> P0 = e.covariance();
  const Eigen::Matrix3d R = e.estimate(t).q_WB.toRotationMatrix();
  const Eigen::Vector3d accel(0.7, -0.4, 10.3), gyro(0.3, -0.2, 0.5);
  SensorFrame f;
  f.t_us = t;  // feedAtRest stopped before this time's sample: 2 ms after the last one
  f.imu = ImuSample{f.t_us, accel, gyro};
  e.update(f);
  const double dt = 0.002;
  auto skew = [](const Eigen::Vector3d& v) {
    Eigen::Matrix3d m;
    m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return m;
  };
  const Eigen::Vector3d fb = accel - e.accelBias(), wb = gyro - e.gyroBias();  // biases: no IMU-only change
  Eigen::Matrix<double, 15, 15> F = Eigen::Matrix<double, 15, 15>::Identity();
  F.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(3, 6) = -R * skew(fb) * dt;
  F.block<3, 3>(3, 9) = -R * dt;
  F.block<3, 3>(6, 6) = Eigen::Matrix3d::Identity() - skew(wb) * dt;
  F.block<3, 3>(6, 12) = -Eigen::Matrix3d::Identity() * dt;
  const EstimatorDef d;
  Eigen::Matrix<double, 15, 1> q;
  q << Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(d.accel_noise * d.accel_noise * dt),
      Eigen::Vector3d::Constant(d.gyro_noise * d.gyro_noise * dt),
      Eigen::Vector3d::Constant(d.accel_bias_walk * d.accel_bias_walk * dt),
      Eigen::Vector3d::Constant(d.gyro_bias_walk * d.gyro_bias_walk * dt);
  Eigen::Matrix<double, 15, 15> expected = F * P0 * F.transpose();
  expected.diagonal() += q;
  const double scale = expected.cwiseAbs().maxCoeff();
  EXPECT_GT((e.covariance() - P0).cwiseAbs().maxCoeff(), 1e-3 * scale);  // the step changed P
  EXPECT_LT((e.covariance() - expected).cwiseAbs().maxCoeff(), 1e-12 * scale);
}

namespace {

// The dense Kalman update the estimator's block-wise one must equal: K = P H^T S^-1,
// P <- (I - K H) P (I - K H)^T + K R K^T.
template <int M>
Eigen::Matrix<double, 15, 15> denseJoseph(const Eigen::Matrix<double, 15, 15>& P, const Eigen::Matrix<double, M, 15>& H,
                                          const Eigen::Matrix<double, M, 1>& sigma,
                                          Eigen::Matrix<double, 15, M>* gain) {
  const Eigen::Matrix<double, M, M> R = sigma.cwiseAbs2().asDiagonal();
  const Eigen::Matrix<double, 15, M> K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
  const Eigen::Matrix<double, 15, 15> J = Eigen::Matrix<double, 15, 15>::Identity() - K * H;
  *gain = K;
  return J * P * J.transpose() + K * R * K.transpose();
}

double relativeError(const Eigen::Matrix<double, 15, 15>& a, const Eigen::Matrix<double, 15, 15>& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

}  // namespace

// The VIO and compass updates, done on the blocks of P their measurements touch, are the
// dense Joseph-form update (to rounding), and move the state by K r.
TEST(Estimator, CorrectsAsTheDenseKalmanUpdateDoes) {
  Estimator e;
  std::uint64_t t = feedAtRest(e, 0, 2.0, {1, 2, 1}, 0.4, {0.02, -0.01, 0.03}, true);  // a full P
  const EstimatorDef d;
  {  // VIO: H = [I_9 0], a residual in position, velocity and attitude
    const Eigen::Matrix<double, 15, 15> P0 = e.covariance();
    const StateEstimate x0 = e.estimate(t);
    const Eigen::Vector3d dp(0.004, -0.003, 0.002), v(0.01, 0.02, -0.01), th(0.002, -0.001, 0.003);
    const Eigen::Quaterniond q = x0.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(th.norm(), th.normalized()));
    SensorFrame f;
    f.t_us = t;
    f.vio = VioSample{t, true, x0.p_WB + dp, x0.v_WB + v, q};
    e.update(f);
    Eigen::Matrix<double, 9, 15> H = Eigen::Matrix<double, 9, 15>::Zero();
    H.leftCols<9>().setIdentity();
    Eigen::Matrix<double, 9, 1> sigma, r;
    sigma << Eigen::Vector3d::Constant(d.vio_position_m), Eigen::Vector3d::Constant(d.vio_velocity_mps),
        Eigen::Vector3d::Constant(d.vio_attitude_rad);
    r << dp, v, th;
    Eigen::Matrix<double, 15, 9> K;
    const Eigen::Matrix<double, 15, 15> expected = denseJoseph<9>(P0, H, sigma, &K);
    EXPECT_GT(relativeError(P0, expected), 1e-3);  // the update changed P
    EXPECT_LT(relativeError(e.covariance(), expected), 1e-12);
    const Eigen::Matrix<double, 15, 1> dx = K * r;
    EXPECT_LT((e.estimate(t).p_WB - (x0.p_WB + dx.head<3>())).norm(), 1e-12);
    EXPECT_LT((e.estimate(t).v_WB - (x0.v_WB + dx.segment<3>(3))).norm(), 1e-12);
  }
  {  // compass: H nonzero only in the attitude columns
    const Eigen::Matrix<double, 15, 15> P0 = e.covariance();
    const Eigen::Matrix3d R = e.estimate(t).q_WB.toRotationMatrix();
    SensorFrame f;
    f.t_us = t;
    f.compass = CompassSample{t, 0.45};
    e.update(f);
    Eigen::Matrix<double, 1, 15> H = Eigen::Matrix<double, 1, 15>::Zero();
    H.middleCols<3>(6) = R.row(2);
    Eigen::Matrix<double, 15, 1> K;
    const Eigen::Matrix<double, 15, 15> expected =
        denseJoseph<1>(P0, H, Eigen::Matrix<double, 1, 1>(d.compass_rad), &K);
    EXPECT_GT(relativeError(P0, expected), 1e-6);
    EXPECT_LT(relativeError(e.covariance(), expected), 1e-12);
  }
}
