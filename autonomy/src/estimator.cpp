#include "autonomy/estimator.hpp"
#include "autonomy/geometry.hpp"

#include <Eigen/LU>
#include <cmath>

namespace adit::autonomy {
namespace {

constexpr double kGravity = 9.80665;
// Error state: dp (0), dv (3), dtheta (6, body frame), dba (9), dbg (12).
constexpr int P = 0, V = 3, TH = 6, BA = 9, BG = 12;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Quaterniond expq(const Eigen::Vector3d& th) {
  const double a = th.norm();
  if (a < 1e-12) return Eigen::Quaterniond(1, 0.5 * th.x(), 0.5 * th.y(), 0.5 * th.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, th / a));
}

Eigen::Vector3d logq(const Eigen::Quaterniond& q) {
  Eigen::AngleAxisd aa(q.w() < 0 ? Eigen::Quaterniond(-q.coeffs()) : q);
  return aa.angle() * aa.axis();
}

}  // namespace

Estimator::Estimator(const EstimatorDef& def) : def_(def) {}

bool Estimator::update(const SensorFrame& f) {
  if (f.battery) battery_V_ = f.battery->voltage_V;
  if (!initialised_) {
    if (f.vio && f.vio->tracking) {
      p_ = f.vio->p_WB;
      v_ = f.vio->v_WB;
      q_ = f.vio->q_WB.normalized();
      P_.setZero();
      P_.diagonal() << Eigen::Vector3d::Constant(1e-4), Eigen::Vector3d::Constant(1e-3),
          Eigen::Vector3d::Constant(1e-4), Eigen::Vector3d::Constant(1e-2), Eigen::Vector3d::Constant(1e-5);
      initialised_ = true;
      if (f.imu) last_imu_us_ = f.imu->t_us, w_B_ = f.imu->gyro_B;
    }
    return initialised_;
  }
  if (f.imu) predict(*f.imu);
  if (f.vio && f.vio->tracking) fuseVio(*f.vio);
  if (f.compass) fuseCompass(*f.compass);
  return true;
}

void Estimator::predict(const ImuSample& imu) {
  const double dt = last_imu_us_ == 0 ? 0.0 : (imu.t_us - last_imu_us_) * 1e-6;
  last_imu_us_ = imu.t_us;
  const Eigen::Vector3d f = imu.accel_B - ba_;
  const Eigen::Vector3d w = imu.gyro_B - bg_;
  w_B_ = w;
  if (dt <= 0.0 || dt > 0.1) return;
  const Eigen::Matrix3d R = q_.toRotationMatrix();
  const Eigen::Vector3d a = R * f + Eigen::Vector3d(0, 0, -kGravity);
  p_ += v_ * dt + 0.5 * a * dt * dt;
  v_ += a * dt;
  q_ = (q_ * expq(w * dt)).normalized();

  // P <- F P F^T for the error-state transition F: the identity but for
  //   F(p, v) = I dt, F(v, th) = -R [f]x dt, F(v, ba) = -R dt, F(th, th) = I - [w]x dt,
  //   F(th, bg) = -I dt.
  // Done block by block, A = F P then A F^T: only the rows (then columns) of p, v and theta
  // change, a tenth of the dense 15 x 15 products' work at the IMU's rate.
  const Eigen::Matrix3d F_v_th = -R * skew(f) * dt, F_v_ba = -R * dt;
  const Eigen::Matrix3d F_th_th = Eigen::Matrix3d::Identity() - skew(w) * dt;
  Eigen::Matrix<double, 15, 15> A = P_;
  A.middleRows<3>(P) += dt * P_.middleRows<3>(V);
  A.middleRows<3>(V) += F_v_th * P_.middleRows<3>(TH) + F_v_ba * P_.middleRows<3>(BA);
  A.middleRows<3>(TH) = F_th_th * P_.middleRows<3>(TH) - dt * P_.middleRows<3>(BG);
  P_ = A;
  P_.middleCols<3>(P) += dt * A.middleCols<3>(V);
  P_.middleCols<3>(V) += A.middleCols<3>(TH) * F_v_th.transpose() + A.middleCols<3>(BA) * F_v_ba.transpose();
  P_.middleCols<3>(TH) = A.middleCols<3>(TH) * F_th_th.transpose() - dt * A.middleCols<3>(BG);
  Eigen::Matrix<double, 15, 1> q;
  q << Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(def_.accel_noise * def_.accel_noise * dt),
      Eigen::Vector3d::Constant(def_.gyro_noise * def_.gyro_noise * dt),
      Eigen::Vector3d::Constant(def_.accel_bias_walk * def_.accel_bias_walk * dt),
      Eigen::Vector3d::Constant(def_.gyro_bias_walk * def_.gyro_bias_walk * dt);
  P_.diagonal() += q;
}

// The measurement matrices are zero but for a block: H = [0 Hb 0], Hb in the W columns from
// C. So P H^T reads W columns of P, and in the Joseph form (I - K H) P (I - K H)^T + K R K^T
// the matrix K H is nonzero only in those columns: (I - K H) P = P - (K Hb) P's W rows, and
// the same on the right. A third of the dense 15 x 15 products' work (tested against them).
// Fixed sizes throughout: no heap allocation in the loop. The products are coefficient-wise
// (lazyProduct): at these sizes Eigen's blocked kernel spends more packing than multiplying.
template <int C, int M, int W>
void Estimator::correct(const Eigen::Matrix<double, M, W>& Hb, const Eigen::Matrix<double, M, 1>& r,
                        const Eigen::Matrix<double, M, 1>& sigma) {
  const Eigen::Matrix<double, 15, M> PHt = P_.middleCols<W>(C).lazyProduct(Hb.transpose());
  Eigen::Matrix<double, M, M> S = Hb.lazyProduct(PHt.template middleRows<W>(C));
  S.diagonal() += sigma.cwiseAbs2();
  const Eigen::Matrix<double, 15, M> K = PHt.lazyProduct(S.inverse());
  const Eigen::Matrix<double, 15, W> KH = K.lazyProduct(Hb);
  update<C>(K, KH, r, sigma);
}

// correct() for a measurement of W = M error states themselves (Hb = I): no products with I.
template <int C, int M>
void Estimator::correctDirect(const Eigen::Matrix<double, M, 1>& r, const Eigen::Matrix<double, M, 1>& sigma) {
  const Eigen::Matrix<double, 15, M> PHt = P_.middleCols<M>(C);
  Eigen::Matrix<double, M, M> S = P_.block<M, M>(C, C);
  S.diagonal() += sigma.cwiseAbs2();
  const Eigen::Matrix<double, 15, M> K = PHt.lazyProduct(S.inverse());
  update<C>(K, K, r, sigma);
}

// The gain K applied: the state moves by K r, the covariance by the Joseph form (it keeps P
// symmetric and positive definite), KH = K Hb.
template <int C, int M, int W>
void Estimator::update(const Eigen::Matrix<double, 15, M>& K, const Eigen::Matrix<double, 15, W>& KH,
                       const Eigen::Matrix<double, M, 1>& r, const Eigen::Matrix<double, M, 1>& sigma) {
  using M15 = Eigen::Matrix<double, 15, 15>;
  const Eigen::Matrix<double, 15, 1> dx = K * r;
  const M15 A = P_ - M15(KH.lazyProduct(P_.middleRows<W>(C)));              // (I - K H) P
  const M15 AJt = A - M15(A.middleCols<W>(C).lazyProduct(KH.transpose()));  // ... (I - K H)^T
  const Eigen::Matrix<double, 15, M> KR = K * sigma.cwiseAbs2().asDiagonal();
  const M15 Pn = AJt + M15(KR.lazyProduct(K.transpose()));
  P_ = 0.5 * (Pn + Pn.transpose());
  p_ += dx.segment<3>(P);
  v_ += dx.segment<3>(V);
  q_ = (q_ * expq(dx.segment<3>(TH))).normalized();
  ba_ += dx.segment<3>(BA);
  bg_ += dx.segment<3>(BG);
}

void Estimator::fuseVio(const VioSample& s) {
  // Gate on the position innovation: a jump after a tracking loss must not yank the state.
  const Eigen::Vector3d rp = s.p_WB - p_;
  const double sp = std::sqrt(P_.block<3, 3>(P, P).trace() / 3.0 + def_.vio_position_m * def_.vio_position_m);
  if (rp.norm() > def_.gate_sigma * sp + 0.05) {
    ++rejected_;
    if (rejected_ % 50 != 0) return;  // persistent disagreement: accept it eventually (re-anchor)
  }
  // Measures p, v and theta (the first nine error states) themselves.
  Eigen::Matrix<double, 9, 1> r, sigma;
  r << rp, s.v_WB - v_, logq(q_.conjugate() * s.q_WB);
  sigma << Eigen::Vector3d::Constant(def_.vio_position_m), Eigen::Vector3d::Constant(def_.vio_velocity_mps),
      Eigen::Vector3d::Constant(def_.vio_attitude_rad);
  correctDirect<P, 9>(r, sigma);
}

void Estimator::fuseCompass(const CompassSample& c) {
  double r = c.heading_rad - yawOf(q_);
  r = std::atan2(std::sin(r), std::cos(r));  // not wrapPi(): see docs/architecture.md, "Geometry"
  // yaw changes by (R dtheta)_z for a body-frame attitude error dtheta
  const Eigen::Matrix<double, 1, 3> H_th = q_.toRotationMatrix().row(2);
  correct<TH>(H_th, Eigen::Matrix<double, 1, 1>(r), Eigen::Matrix<double, 1, 1>(def_.compass_rad));
}

StateEstimate Estimator::estimate(std::uint64_t t_us) const {
  StateEstimate x;
  x.t_us = t_us;
  x.p_WB = p_;
  x.v_WB = v_;
  x.q_WB = q_;
  x.w_WB_B = w_B_;
  x.battery_voltage_V = battery_V_;
  return x;
}

}  // namespace adit::autonomy
