#pragma once
// Error-state EKF (their Formula 3: x_hat = f(odometry, localization)): IMU prediction at the
// IMU rate, corrected by the tracking camera's pose and velocity and by the compass. When
// VIO tracking is lost it dead-reckons on the IMU and the compass until tracking returns.
#include "autonomy/sensor_frame.hpp"
#include "autonomy/state_estimate.hpp"

namespace adit::autonomy {

struct EstimatorDef {
  // process noise (continuous-time densities)
  double accel_noise = 0.05;      // m/s^2/sqrt(Hz)
  double gyro_noise = 0.002;      // rad/s/sqrt(Hz)
  double accel_bias_walk = 0.01;  // m/s^3/sqrt(Hz)
  double gyro_bias_walk = 1e-4;   // rad/s^2/sqrt(Hz)
  // measurement noise (standard deviations)
  double vio_position_m = 0.01, vio_velocity_mps = 0.03, vio_attitude_rad = 0.01;
  double compass_rad = 0.03;
  double gate_sigma = 6.0;  // reject VIO updates whose position innovation exceeds this many sigma
};

class Estimator {
 public:
  explicit Estimator(const EstimatorDef& def = {});
  // Feeds one sensor frame; returns true once initialised (first VIO sample with tracking).
  bool update(const SensorFrame& f);
  bool initialised() const { return initialised_; }
  // The current estimate; body rates are the last gyro sample minus the estimated bias.
  StateEstimate estimate(std::uint64_t t_us) const;
  const Eigen::Matrix<double, 15, 15>& covariance() const { return P_; }
  const Eigen::Vector3d& accelBias() const { return ba_; }
  const Eigen::Vector3d& gyroBias() const { return bg_; }
  int rejectedVio() const { return rejected_; }

 private:
  void predict(const ImuSample& imu);
  // Kalman updates by a measurement r of noise sigma with H = [0 Hb 0] (Hb in the columns
  // from C), and with H = [0 I 0].
  template <int C, int M, int W>
  void correct(const Eigen::Matrix<double, M, W>& Hb, const Eigen::Matrix<double, M, 1>& r,
               const Eigen::Matrix<double, M, 1>& sigma);
  template <int C, int M>
  void correctDirect(const Eigen::Matrix<double, M, 1>& r, const Eigen::Matrix<double, M, 1>& sigma);
  template <int C, int M, int W>
  void update(const Eigen::Matrix<double, 15, M>& K, const Eigen::Matrix<double, 15, W>& KH,
              const Eigen::Matrix<double, M, 1>& r, const Eigen::Matrix<double, M, 1>& sigma);
  void fuseVio(const VioSample& v);
  void fuseCompass(const CompassSample& c);

  EstimatorDef def_;
  bool initialised_ = false;
  std::uint64_t last_imu_us_ = 0;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d ba_ = Eigen::Vector3d::Zero(), bg_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_B_ = Eigen::Vector3d::Zero();
  double battery_V_ = 0.0;
  Eigen::Matrix<double, 15, 15> P_ = Eigen::Matrix<double, 15, 15>::Identity();
  int rejected_ = 0;
};

}  // namespace adit::autonomy
