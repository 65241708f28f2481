#pragma once
// The EKF of Paper I's likelihood (thesis (5.1)–(5.8); docs/calibration.md), templated on the
// scalar so that Ceres Jets carry the exact derivative of every innovation and its covariance
// with respect to θ = {D, b_a}. Private to the calibration area: the public headers stay free of
// Ceres.
//
// State: the linearisation point q̃_ns and the covariance P (3×3) of the deviation η,
// q_ns = exp_q(η/2) ⊙ q̃_ns, η in the navigation frame (ENU: up = +z). There is no bias state:
// the gyroscope bias comes from the initial rest (Algorithm 1, step 1) and is removed before.

#include <Eigen/Core>
#include <cmath>

#include "mova/calibration/likelihood.hpp"
#include "mova/core/rotation.hpp"

namespace mova::calibration::filter_detail {

template <typename T>
struct Innovation {
  Eigen::Matrix<T, 3, 1> e;  // y − ŷ
  Eigen::Matrix<T, 3, 3> S;  // H P Hᵀ + Σ_a
};

template <typename T>
class CalibrationFilter {
 public:
  using Vec3T = Eigen::Matrix<T, 3, 1>;
  using Mat3T = Eigen::Matrix<T, 3, 3>;

  // θ = [vec(D) column-major; b_a]. The initial orientation is the tilt that brings the
  // calibrated mean of the initial rest, D⁻¹(ȳ₀ − b_a), to up (its heading is arbitrary: the
  // likelihood does not depend on it); its variance is that of the mean of N₀ samples.
  CalibrationFilter(const CalibrationData& data, const Eigen::Matrix<T, 12, 1>& theta)
      : data_(data) {
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) D_(r, c) = theta(3 * c + r);
    b_ = theta.template tail<3>();
    const Mat3T D_inv = D_.inverse();
    const Vec3T a0 = D_inv * (data.rest_mean_acc.cast<T>() - b_);
    q_ = tilt_to_up(a0);
    const Mat3T Sigma_cal = D_inv * data.acc_variance.cast<T>().asDiagonal() * D_inv.transpose();
    const T p0 = Sigma_cal.trace() / (T(3.0 * data.gravity_m_s2 * data.gravity_m_s2) *
                                      T(static_cast<double>(data.rest_count)));
    P_ = Mat3T::Identity() * (p0 + T(kMinInitialVariance));
  }

  // Sample k: time update from k−1 to k, then the accelerometer update when data.use_acc(k).
  // Returns true when an update was made (its innovation in `out`).
  bool step(Eigen::Index k, Innovation<T>& out) {
    time_update(k);
    if (!data_.use_acc(k)) return false;
    P_.diagonal().array() += T(data_.scale_variance(k));
    measurement_update(data_.acc.row(k).transpose(), out);
    return true;
  }

  const Quat<T>& q_ns() const { return q_; }

 private:
  // Below the variance of the mean, a floor that keeps P positive when N₀ is huge.
  static constexpr double kMinInitialVariance = 1e-10;  // [rad²]

  static Quat<T> tilt_to_up(const Vec3T& a) {
    using std::sqrt;
    const Vec3T u = a / a.norm();
    if (u(2) >= T(0)) {  // shortest rotation u → +z: [1 + u·z, u × z]
      return normalize(Quat<T>(T(1) + u(2), u(1), -u(0), T(0)));
    }
    // Upside down: u → −z, then half a turn about x.
    const Quat<T> to_down = normalize(Quat<T>(T(1) - u(2), -u(1), u(0), T(0)));
    return quat_mul(Quat<T>(T(0), T(1), T(0), T(0)), to_down);
  }

  // (5.1): q̃ ← q̃ ⊙ exp_q(T/2 ω), P ← P + G Σ_ω Gᵀ with G = T R(q̃). R(q̃) is kept for the
  // measurement update that follows.
  void time_update(Eigen::Index k) {
    const double dt = data_.dt(k);
    if (dt > 0.0)
      q_ = quat_mul(q_, data_.gyr_increment[static_cast<std::size_t>(k)].template cast<T>());
    R_ = rotation_matrix(q_);
    if (dt <= 0.0) return;
    const Eigen::Vector3d std_dt = data_.gyr_variance.cwiseSqrt() * dt;
    const Mat3T G = R_ * std_dt.cast<T>().asDiagonal();  // G Σ_ω^½
    add_lower_product(G, G, T(1), P_);
  }

  // (5.3): ŷ = D R(q̃)ᵀ g_up + b_a, H = D R(q̃)ᵀ [g_up×] = g D [R̃ᵀe_y, −R̃ᵀe_x, 0]: the third
  // column is zero (rotation about the vertical is not seen), so only P's first two columns
  // enter. With M the two non-zero columns of H and U = P Hᵀ: S = M P₂ Mᵀ + Σ_a (P₂ the
  // top-left 2×2 block, whose product with Mᵀ is U's first two rows), K = U S⁻¹,
  // η̂ = K e, P ← P − K Uᵀ.
  void measurement_update(const Eigen::Vector3d& y, Innovation<T>& out) {
    const T g(data_.gravity_m_s2);
    Eigen::Matrix<T, 3, 2> M;
    M.col(0) = D_ * (R_.row(1).transpose() * g);
    M.col(1) = D_ * (R_.row(0).transpose() * -g);
    out.e = y.cast<T>() - (D_ * (R_.row(2).transpose() * g) + b_);
    Mat3T U;
    U.template topRows<2>() = P_.template topLeftCorner<2, 2>() * M.transpose();
    U.row(2) = P_.template block<1, 2>(2, 0) * M.transpose();
    out.S = Mat3T::Zero();
    add_lower_product(M, U.template topRows<2>().transpose(), T(1), out.S);
    out.S.diagonal() += data_.acc_variance.cast<T>();
    const Mat3T K = U * out.S.inverse();
    const Vec3T eta = K * out.e;
    add_lower_product(K, U, T(-1), P_);
    // Relinearise: q̃ ← exp_q(η̂/2) ⊙ q̃, η̂ ← 0.
    q_ = normalize(quat_mul(exp_q<T>(eta * T(0.5)), q_));
  }

  // X ← X + s A Bᵀ for a symmetric result: the lower triangle is computed and mirrored.
  template <typename A, typename B>
  static void add_lower_product(const A& a, const B& b, const T& s, Mat3T& X) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j <= i; ++j) {
        T v = a(i, 0) * b(j, 0);
        for (int c = 1; c < a.cols(); ++c) v += a(i, c) * b(j, c);
        X(i, j) += s * v;
        if (j != i) X(j, i) = X(i, j);
      }
  }

  const CalibrationData& data_;
  Mat3T D_;
  Vec3T b_;
  Quat<T> q_;
  Mat3T R_ = Mat3T::Identity();  // R(q̃) after the last time update
  Mat3T P_;
};

}  // namespace mova::calibration::filter_detail
