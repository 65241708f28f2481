#pragma once
// Definitions of OrientationEkf<T> (included by ekf.hpp; instantiated for double in
// src/orientation/ekf.cpp, and for Ceres Jets by whoever includes this with them).
// Maths functions are called unqualified after `using std::...` so that Jets find theirs.

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "mova/orientation/ekf.hpp"

namespace mova {

namespace ekf_detail {

template <typename T>
bool finite3(const Eigen::Matrix<T, 3, 1>& v) {
  using std::isfinite;
  return isfinite(v(0)) && isfinite(v(1)) && isfinite(v(2));
}

/// The value of a double or of a Jet's real part (the disturbance logic is discrete).
template <typename T>
double value_of(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return x.a;
  }
}

template <typename T>
Eigen::Matrix<T, 3, 1> cast3(const Eigen::Vector3d& v) {
  return v.template cast<T>();
}

}  // namespace ekf_detail

template <typename T>
OrientationEkf<T>::OrientationEkf(const OrientationOptions& options) : options_(options) {
  options_.validate();
  up_n_ = ekf_detail::cast3<T>(up_n(options_.frame));
  // A usable start until the caller initialises: level, no bias, 0.1 rad and 0.1 rad/s of
  // uncertainty, no magnetometer reference.
  initialize(Quat<T>(T(1), T(0), T(0), T(0)), Vec3T::Zero(), Mat6T::Identity() * T(1e-2), {});
}

template <typename T>
void OrientationEkf<T>::initialize(const Quat<T>& q_ns, const Vec3T& gyr_bias,
                                   const Mat6T& covariance, const MagneticReference& mag_ref) {
  q_ = normalize(q_ns);
  bias_ = gyr_bias;
  P_ = covariance;
  if (!options_.estimate_bias) {
    P_.template bottomRows<3>().setZero();
    P_.template rightCols<3>().setZero();
  }
  mag_ref_ = mag_ref;
  info_ = EkfUpdateInfo<T>{};
  q_is_ = q_;
  gyr_previous_valid_ = false;
  rest_filters_started_ = false;
  rest_time_s_ = 0.0;
  mag_undisturbed_s_ = options_.mag_min_undisturbed_s;
  mag_candidate_norm_ = mag_ref.norm_uT;
  mag_candidate_dip_ = mag_ref.dip_rad;
  mag_candidate_s_ = 0.0;
  // The low-pass starts in steady state on gravity, as if the sensor had rested forever.
  const Vec3T g_i = up_n_ * T(options_.gravity_m_s2);
  acc_lp_ = g_i;
  acc_lp_z1_ = acc_lp_z2_ = Vec3T::Zero();
  lp_seed_pending_ = true;
}

template <typename T>
void OrientationEkf<T>::reset_filters(const Vec3T& acc) {
  q_is_ = q_;
  if (ekf_detail::finite3(acc) && acc.squaredNorm() > T(0)) acc_lp_ = rotate(q_is_, acc);
  lp_seed_pending_ = true;
  rest_filters_started_ = false;
  rest_time_s_ = 0.0;
}

template <typename T>
void OrientationEkf<T>::propagate_covariance(const OrientationOptions& options, const Mat3T& R,
                                             const Vec3T& omega, double dt, Mat6T& P) {
  // Per-sample rate variance: white noise density²/T plus the scale-factor term (k|ω|)²,
  // mapped through G = T R (docs/orientation.md, step 1); isotropic, so R Σ_ω Rᵀ = Σ_ω.
  const double d = options.gyr_noise_density_rad_s_sqrt_hz;
  const double k = options.gyr_scale_uncertainty;
  const T Tdt(dt);
  const T var = T(d * d * dt) + Tdt * Tdt * T(k * k) * omega.squaredNorm();
  if (!options.estimate_bias) {  // the bias blocks stay zero: P11 += var I
    P.template topLeftCorner<3, 3>().diagonal().array() += var;
    return;
  }
  // F = [[I, −T R], [0, I]] applied blockwise: cheaper than the 6×6 product.
  const Mat3T P12 = P.template topRightCorner<3, 3>();
  const Mat3T RP22 = R * P.template bottomRightCorner<3, 3>();
  const Mat3T RP21 = R * P12.transpose();
  Mat3T P11 = P.template topLeftCorner<3, 3>() - Tdt * (RP21 + RP21.transpose()) +
              Tdt * Tdt * RP22 * R.transpose();
  P11.diagonal().array() += var;
  const Mat3T P12_new = P12 - Tdt * RP22;
  P.template topLeftCorner<3, 3>() = P11;
  P.template topRightCorner<3, 3>() = P12_new;
  P.template bottomLeftCorner<3, 3>() = P12_new.transpose();
  const double s = options.bias_random_walk_rad_s_sqrt_s;
  P.template bottomRightCorner<3, 3>().diagonal().array() += T(s * s * dt);
}

template <typename T>
void OrientationEkf<T>::predict(const OrientationOptions& options, const Vec3T& gyr, double dt,
                                Quat<T>& q, const Vec3T& bias, Mat6T& P) {
  const Vec3T omega = gyr - bias;
  q = normalize(quat_mul(q, exp_q<T>(omega * T(dt / 2.0))));
  if (dt > 0.0) propagate_covariance(options, rotation_matrix(q), omega, dt, P);
}

template <typename T>
void OrientationEkf<T>::time_update(const Vec3T& gyr, double dt) {
  info_.gyr_valid = ekf_detail::finite3(gyr);
  Vec3T omega = Vec3T::Zero();  // a NaN sample: hold, and let P grow as for a sensor at rest
  if (info_.gyr_valid) {
    // The rate over the step: the mean of its end samples (second order in dt) when the
    // previous sample is known, else the current sample (the thesis' first-order step).
    omega = (options_.gyr_midpoint && gyr_previous_valid_ ? Vec3T((gyr + gyr_previous_) * T(0.5))
                                                          : gyr) -
            bias_;
    gyr_previous_ = gyr;
  }
  gyr_previous_valid_ = info_.gyr_valid;
  rate2_ = ekf_detail::value_of(omega.squaredNorm());
  // One increment for the estimate and for the strapdown frame of the accelerometer low-pass.
  const Quat<T> dq = exp_q<T>(omega * T(dt / 2.0));
  q_ = normalize(quat_mul(q_, dq));
  q_is_ = normalize(quat_mul(q_is_, dq));
  R_ = rotation_matrix(q_);
  R_valid_ = true;
  if (dt > 0.0) propagate_covariance(options_, R_, omega, dt, P_);
}

template <typename T>
void OrientationEkf<T>::correct(const Vec6T& dx) {
  R_valid_ = false;
  q_ = normalize(quat_mul(exp_q<T>(Vec3T(dx.template head<3>() / T(2))), q_));
  if (options_.estimate_bias) bias_ += dx.template tail<3>();
}

template <typename T>
void OrientationEkf<T>::update3(const Mat3T& H_eta, const Vec3T& innovation, const Mat3T& R,
                                Mat3T& S_out) {
  // H = [H_η 0]: P Hᵀ = P(:, 0:3) H_ηᵀ.
  const Eigen::Matrix<T, 6, 3> PHt = P_.template leftCols<3>() * H_eta.transpose();
  S_out = H_eta * PHt.template topRows<3>() + R;
  const Mat3T S_inv = S_out.inverse();
  const Eigen::Matrix<T, 6, 3> K = PHt * S_inv;
  correct(K * innovation);
  P_ -= K * PHt.transpose();
  P_ = (P_ + P_.transpose()) * T(0.5);
}

template <typename T>
void OrientationEkf<T>::accelerometer_update(const Vec3T& acc, double dt) {
  using std::abs;
  info_.acc_used = false;
  if (!ekf_detail::finite3(acc) || acc.squaredNorm() == T(0)) return;  // dropout: skip
  Vec3T y = acc;
  const double tau = options_.acc_lowpass_tau_s;
  if (tau > 0.0) {
    const Mat3T R_is = rotation_matrix(q_is_);
    const Vec3T a_i = R_is * acc;
    if (dt > 0.0) {
      if (abs(dt - lp_dt_) > 1e-9 * dt) {
        // Second-order Butterworth, cut-off √2/(2πτ) (VQF's choice for a settling time ≈ τ),
        // by the bilinear transform with pre-warping.
        const double fc = std::sqrt(2.0) / (2.0 * 3.14159265358979323846 * tau);
        const double w = std::tan(3.14159265358979323846 * std::min(fc * dt, 0.45));
        const double n = 1.0 / (1.0 + std::sqrt(2.0) * w + w * w);
        lp_b_ = Eigen::Vector3d(1.0, 2.0, 1.0) * (w * w * n);
        lp_a_ = Eigen::Vector2d(2.0 * (w * w - 1.0) * n, (1.0 - std::sqrt(2.0) * w + w * w) * n);
        lp_dt_ = dt;
      }
      if (lp_seed_pending_) {  // the state for which the output holds acc_lp_ (steady state)
        acc_lp_z2_ = acc_lp_ * T(lp_b_(2) - lp_a_(1));
        acc_lp_z1_ = acc_lp_ * T(lp_b_(1) - lp_a_(0)) + acc_lp_z2_;
        lp_seed_pending_ = false;
      }
      // Direct form II transposed.
      const Vec3T out = a_i * T(lp_b_(0)) + acc_lp_z1_;
      acc_lp_z1_ = a_i * T(lp_b_(1)) - out * T(lp_a_(0)) + acc_lp_z2_;
      acc_lp_z2_ = a_i * T(lp_b_(2)) - out * T(lp_a_(1));
      acc_lp_ = out;
    }
    y = R_is.transpose() * acc_lp_;
  }
  const T g(options_.gravity_m_s2);
  // The gate of thesis 6.6.3, on the measurement used; written so that NaN fails it.
  if (!(abs(y.norm() - g) <= T(options_.acc_gate_rel) * g)) return;

  // The thesis' update ŷ = R(q̃)ᵀ g_up, H = R(q̃)ᵀ [g_up×] ((3.6) in η), in coordinates
  // rotated by R(q̃): e = R(q̃) y − g_up, H = [g_up×]. With isotropic Σ_a the rotation changes
  // neither the update nor eᵀS⁻¹e and det S; and with up = ±z, [g_up×] has rows
  // (−u g η_y, u g η_x, 0), so only the horizontal components carry information (2×2 S).
  if (dt <= 0.0) return;  // the first sample: no time step, no rate to scale the noise by
  const Mat3T R = R_valid_ ? R_ : rotation_matrix(q_);
  const Vec3T innovation = R * y - up_n_ * g;
  const double s = options_.acc_noise_density_m_s2_sqrt_hz;
  const T r(s * s / dt);
  const T ug = up_n_(2) * g;
  Eigen::Matrix<T, 6, 2> PHt;  // P Hᵀ for the two informative rows
  PHt.col(0) = -ug * P_.col(1);
  PHt.col(1) = ug * P_.col(0);
  Eigen::Matrix<T, 2, 2> S;
  S.row(0) = -ug * PHt.row(1);
  S.row(1) = ug * PHt.row(0);
  S(0, 0) += r;
  S(1, 1) += r;
  const T det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  Eigen::Matrix<T, 2, 2> S_inv;
  S_inv << S(1, 1) / det, -S(0, 1) / det, -S(1, 0) / det, S(0, 0) / det;
  const Eigen::Matrix<T, 6, 2> K = PHt * S_inv;
  correct(K * innovation.template head<2>());
  P_ -= K * PHt.transpose();
  P_ = (P_ + P_.transpose()) * T(0.5);
  info_.acc_innovation = innovation;
  info_.acc_innovation_cov.setZero();
  info_.acc_innovation_cov.template topLeftCorner<2, 2>() = S;
  info_.acc_innovation_cov(2, 2) = r;
  info_.acc_used = true;
}

template <typename T>
void OrientationEkf<T>::rest_update(const Vec3T& gyr, const Vec3T& acc, double dt) {
  info_.at_rest = false;
  if (!options_.rest_detection || !ekf_detail::finite3(gyr) || !ekf_detail::finite3(acc)) return;
  if (!rest_filters_started_) {
    rest_gyr_lp_ = gyr;
    rest_acc_lp_ = acc;
    rest_filters_started_ = true;
    rest_time_s_ = 0.0;
    return;
  }
  if (dt <= 0.0) return;
  const T alpha(dt / (options_.rest_filter_tau_s + dt));
  rest_gyr_lp_ += alpha * (gyr - rest_gyr_lp_);
  rest_acc_lp_ += alpha * (acc - rest_acc_lp_);
  const double gd = options_.rest_gyr_deviation_max_rad_s;
  const double gm = options_.rest_gyr_max_rad_s;
  const double ad = options_.rest_acc_deviation_max_m_s2;
  const bool still = (gyr - rest_gyr_lp_).squaredNorm() < T(gd * gd) &&
                     rest_gyr_lp_.squaredNorm() < T(gm * gm) &&
                     (acc - rest_acc_lp_).squaredNorm() < T(ad * ad);
  rest_time_s_ = still ? rest_time_s_ + dt : 0.0;
  if (rest_time_s_ < options_.rest_min_duration_s || !options_.estimate_bias) return;
  info_.at_rest = true;
  // At rest the gyroscope measures its bias: y = b + e, H = [0 I]. The measurement is the
  // low-passed rate: when motion starts, the raw rate rises before the detector sees it, the
  // low-pass only a time constant later. Its noise is correlated over ~2τ, so the raw per-sample
  // variance (not the smaller variance of the low-passed value) gives the right information
  // per second.
  const double d = options_.gyr_noise_density_rad_s_sqrt_hz;
  const double f = options_.rest_gyr_noise_floor_rad_s;
  const T r(d * d / dt + f * f);
  const Mat3T S = P_.template bottomRightCorner<3, 3>() + Mat3T::Identity() * r;
  const Eigen::Matrix<T, 6, 3> PHt = P_.template rightCols<3>();
  const Eigen::Matrix<T, 6, 3> K = PHt * S.inverse();
  correct(K * (rest_gyr_lp_ - bias_));
  P_ -= K * PHt.transpose();
  P_ = (P_ + P_.transpose()) * T(0.5);
}

template <typename T>
bool OrientationEkf<T>::mag_disturbed(const Vec3T& mag_n, double dt) {
  if (!options_.mag_rejection) return false;
  const double norm = ekf_detail::value_of(mag_n.norm());
  const double up = ekf_detail::value_of(mag_n.dot(up_n_));
  const double dip = std::asin(std::clamp(-up / norm, -1.0, 1.0));
  const double tol = options_.mag_norm_tolerance_rel;
  const double tol_dip = options_.mag_dip_tolerance_deg * 3.14159265358979323846 / 180.0;
  const bool agrees = std::abs(norm - mag_ref_.norm_uT) <= tol * mag_ref_.norm_uT &&
                      std::abs(dip - mag_ref_.dip_rad) <= tol_dip;
  // A candidate reference: a field that keeps its own norm and dip while the sensor turns.
  if (std::abs(norm - mag_candidate_norm_) <= tol * mag_candidate_norm_ &&
      std::abs(dip - mag_candidate_dip_) <= tol_dip) {
    const double a = dt / (1.0 + dt);  // 1 s averaging of the candidate
    mag_candidate_norm_ += a * (norm - mag_candidate_norm_);
    mag_candidate_dip_ += a * (dip - mag_candidate_dip_);
    // Time counts only while the sensor turns: a field that stays consistent then is
    // homogeneous, not a magnet fixed to the sensor (whose field turns with it).
    const double min_rate = options_.mag_new_reference_min_rate_rad_s;
    if (rate2_ >= min_rate * min_rate) mag_candidate_s_ += dt;
  } else {
    mag_candidate_norm_ = norm;
    mag_candidate_dip_ = dip;
    mag_candidate_s_ = 0.0;
  }
  if (agrees) {
    mag_undisturbed_s_ += dt;
    return mag_undisturbed_s_ < options_.mag_min_undisturbed_s;
  }
  if (mag_candidate_s_ >= options_.mag_new_reference_s) {
    // Adopt the candidate: its norm and dip, the old horizontal direction (north).
    const Eigen::Vector3d up_d = up_n(options_.frame);
    Eigen::Vector3d h = mag_ref_.field_n - up_d * mag_ref_.field_n.dot(up_d);
    h.normalize();
    mag_ref_.norm_uT = mag_candidate_norm_;
    mag_ref_.dip_rad = mag_candidate_dip_;
    mag_ref_.field_n = mag_candidate_norm_ * (std::cos(mag_candidate_dip_) * h -
                                              std::sin(mag_candidate_dip_) * up_d);
    mag_undisturbed_s_ = options_.mag_min_undisturbed_s;
    return false;
  }
  mag_undisturbed_s_ = 0.0;
  return true;
}

template <typename T>
void OrientationEkf<T>::magnetometer_update(const Vec3T& mag, double dt) {
  using std::atan2;
  info_.mag_used = false;
  info_.mag_disturbed = false;
  const MagnetometerUse use = options_.magnetometer;
  if ((use != MagnetometerUse::kHeading && use != MagnetometerUse::kVector) ||
      !mag_ref_.valid() || !ekf_detail::finite3(mag) || mag.squaredNorm() == T(0) || dt <= 0.0) {
    return;
  }
  const Mat3T R = rotation_matrix(q_);
  const Vec3T mag_n = R * mag;
  if (mag_disturbed(mag_n, dt)) {
    info_.mag_disturbed = true;
    return;
  }
  if (use == MagnetometerUse::kVector) {
    // ŷ = R(q̃)ᵀ m_n, H = R(q̃)ᵀ [m_n×]: (3.8) linearised in η.
    const Vec3T m_ref = ekf_detail::cast3<T>(mag_ref_.field_n);
    const Vec3T innovation = mag - R.transpose() * m_ref;
    const double s = options_.mag_noise_density_uT_sqrt_hz;
    update3(R.transpose() * cross_matrix(m_ref), innovation, Mat3T::Identity() * T(s * s / dt),
            info_.mag_innovation_cov);
    info_.mag_innovation = innovation;
    info_.mag_used = true;
    return;
  }
  // Heading only: the angle β about up that turns the horizontal field onto the reference's
  // horizontal direction. A heading error η·up turns the field by −η·up, so β = η·up + e with
  // H = [upᵀ 0]: the update cannot tilt the inclination, whatever the field's dip.
  const Vec3T h = mag_n - up_n_ * mag_n.dot(up_n_);
  const Vec3T ref = ekf_detail::cast3<T>(mag_ref_.field_n);
  const Vec3T ref_h = ref - up_n_ * ref.dot(up_n_);
  if (h.squaredNorm() < T(0.0025) * mag_n.squaredNorm() || ref_h.squaredNorm() == T(0)) return;
  const T beta = atan2(h.cross(ref_h).dot(up_n_), h.dot(ref_h));
  const Eigen::Matrix<T, 6, 1> PHt = P_.template leftCols<3>() * up_n_;
  const double s = options_.mag_heading_noise_density_rad_sqrt_hz;
  const T S = PHt.template head<3>().dot(up_n_) + T(s * s / dt);
  const Eigen::Matrix<T, 6, 1> K = PHt / S;
  correct(K * beta);
  P_ -= K * PHt.transpose();
  P_ = (P_ + P_.transpose()) * T(0.5);
  info_.mag_innovation = Vec3T(beta, T(0), T(0));
  info_.mag_innovation_cov = Mat3T::Zero();
  info_.mag_innovation_cov(0, 0) = S;
  info_.mag_used = true;
}

template <typename T>
void OrientationEkf<T>::update(const Vec3T& gyr, const Vec3T& acc, double dt) {
  info_.mag_used = false;
  info_.mag_disturbed = false;
  // A NaN, infinite or negative step is not a time step: the sample's measurements are still
  // used, nothing is propagated (the no-throw contract; the batch checks the time stamps).
  if (!(dt >= 0.0 && dt < std::numeric_limits<double>::infinity())) dt = 0.0;
  time_update(gyr, dt);
  accelerometer_update(acc, dt);
  rest_update(gyr, acc, dt);
}

template <typename T>
void OrientationEkf<T>::update(const Vec3T& gyr, const Vec3T& acc, const Vec3T& mag,
                               double dt) {
  update(gyr, acc, dt);
  magnetometer_update(mag, dt);
}

}  // namespace mova
