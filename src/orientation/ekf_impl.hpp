#pragma once
// Definitions of OrientationEkf<T>: instantiated for double and the Ceres Jets of ekf_jet.hpp in
// ekf.cpp, and by tests that need their own scalar (ekf_alloc_test: long double, compiled with
// Eigen's allocation check). Not installed: the installed header declares the class alone, so
// no Ceres type reaches it. Maths functions are called unqualified after `using std::...` so
// that Jets find theirs.

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "mova/core/error.hpp"
#include "mova/orientation/ekf.hpp"

namespace mova::orientation {

namespace ekf_detail {

template <typename T>
bool finite3(const Eigen::Matrix<T, 3, 1>& v) {
  using std::isfinite;
  return isfinite(v(0)) && isfinite(v(1)) && isfinite(v(2));
}

/// The value of a double or of a Jet's real part (the disturbance logic is discrete).
template <typename T>
requires std::is_floating_point_v<T>
double value_of(T x) { return static_cast<double>(x); }
template <int N>
double value_of(const ceres::Jet<double, N>& x) {
  return x.a;
}

template <typename T>
Eigen::Matrix<T, 3, 1> cast3(const Eigen::Vector3d& v) {
  return v.template cast<T>();
}

template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  for (Eigen::Index c = 0; c < m.cols(); ++c)
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      if (!std::isfinite(value_of(m(r, c)))) return false;
  return true;
}

// Throws InputError naming the first member of `s` that no filter with `options` can be in.
template <typename T, typename State>
void check_state(const State& s, const OrientationOptions& options) {
  const auto reject = [](const std::string& member, const std::string& what) {
    throw InputError("OrientationEkf::set_state: State::" + member + " " + what, {},
                     "pass a State that state() returned, from a filter with the same options");
  };
  const auto check_unit = [&](const Quat<T>& q, const std::string& member) {
    if (!all_finite(q.coeffs())) reject(member, "is not finite");
    if (!(std::abs(value_of(q.coeffs().norm()) - 1.0) <= 1e-6)) {
      reject(member, "is not a unit quaternion (its norm differs from 1 by more than 1e-6)");
    }
  };
  const auto check_finite = [&](const auto& v, const std::string& member) {
    if (!all_finite(v)) reject(member, "is not finite");
  };
  const auto check_time = [&](double x, const std::string& member) {
    if (!(x >= 0.0 && std::isfinite(x))) reject(member, "is negative or not finite");
  };
  check_unit(s.q_ns, "q_ns");
  check_finite(s.gyr_bias, "gyr_bias");
  const auto& P = s.covariance;
  check_finite(P, "covariance");
  double scale = 0.0;
  for (int i = 0; i < 6; ++i) {
    if (value_of(P(i, i)) < 0.0) reject("covariance", "has a negative variance on its diagonal");
    scale = std::max(scale, value_of(P(i, i)));
  }
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < i; ++j)
      if (!(std::abs(value_of(P(i, j)) - value_of(P(j, i))) <= 1e-9 * scale)) {
        reject("covariance", "is not symmetric");
      }
  if (!options.estimate_bias && (P.template bottomRows<3>().squaredNorm() != T(0) ||
                                 P.template rightCols<3>().squaredNorm() != T(0))) {
    reject("covariance", "has bias blocks, but options.estimate_bias is false");
  }
  const MagneticReference& m = s.mag_reference;
  if (!all_finite(m.field_n) || !std::isfinite(m.dip_rad)) {
    reject("mag_reference", "is not finite");
  }
  check_time(m.norm_uT, "mag_reference.norm_uT");
  check_unit(s.q_is, "q_is");
  check_finite(s.acc_lp_z1, "acc_lp_z1");
  check_finite(s.acc_lp_z2, "acc_lp_z2");
  check_finite(s.acc_lp, "acc_lp");
  check_time(s.lp_dt_s, "lp_dt_s");
  check_finite(s.lp_b, "lp_b");
  check_finite(s.lp_a, "lp_a");
  check_finite(s.gyr_previous, "gyr_previous");
  check_finite(s.rest_gyr_lp, "rest_gyr_lp");
  check_finite(s.rest_acc_lp, "rest_acc_lp");
  check_time(s.rest_time_s, "rest_time_s");
  check_time(s.rate2_rad2_s2, "rate2_rad2_s2");
  check_time(s.mag_undisturbed_s, "mag_undisturbed_s");
  check_time(s.mag_candidate_norm, "mag_candidate_norm");
  if (!std::isfinite(s.mag_candidate_dip)) reject("mag_candidate_dip", "is not finite");
  check_time(s.mag_candidate_s, "mag_candidate_s");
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
  state_.q_ns = normalize(q_ns);
  state_.gyr_bias = gyr_bias;
  state_.covariance = covariance;
  if (!options_.estimate_bias) {
    state_.covariance.template bottomRows<3>().setZero();
    state_.covariance.template rightCols<3>().setZero();
  }
  state_.mag_reference = mag_ref;
  info_ = EkfUpdateInfo{};
  innovations_ = Innovations{};
  state_.q_is = state_.q_ns;
  state_.gyr_previous_valid = false;
  state_.rest_filters_started = false;
  state_.rest_time_s = 0.0;
  state_.mag_undisturbed_s = options_.mag_min_undisturbed_s;
  state_.mag_candidate_norm = mag_ref.norm_uT;
  state_.mag_candidate_dip = mag_ref.dip_rad;
  state_.mag_candidate_s = 0.0;
  // The low-pass starts in steady state on gravity, as if the sensor had rested forever.
  const Vec3T g_i = up_n_ * T(options_.gravity_m_s2);
  state_.acc_lp = g_i;
  state_.acc_lp_z1 = state_.acc_lp_z2 = Vec3T::Zero();
  state_.lp_seed_pending = true;
}

template <typename T>
void OrientationEkf<T>::reset_filters(const Vec3T& acc) {
  state_.q_is = state_.q_ns;
  if (ekf_detail::finite3(acc) && acc.squaredNorm() > T(0))
    state_.acc_lp = rotate(state_.q_is, acc);
  state_.lp_seed_pending = true;
  state_.rest_filters_started = false;
  state_.rest_time_s = 0.0;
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
    omega = (options_.gyr_midpoint && state_.gyr_previous_valid
                 ? Vec3T((gyr + state_.gyr_previous) * T(0.5))
                 : gyr) -
            state_.gyr_bias;
    state_.gyr_previous = gyr;
  }
  state_.gyr_previous_valid = info_.gyr_valid;
  state_.rate2_rad2_s2 = ekf_detail::value_of(omega.squaredNorm());
  // One increment for the estimate and for the strapdown frame of the accelerometer low-pass.
  const Quat<T> dq = exp_q<T>(omega * T(dt / 2.0));
  state_.q_ns = normalize(quat_mul(state_.q_ns, dq));
  state_.q_is = normalize(quat_mul(state_.q_is, dq));
  R_ = rotation_matrix(state_.q_ns);
  R_valid_ = true;
  if (dt > 0.0) propagate_covariance(options_, R_, omega, dt, state_.covariance);
}

template <typename T>
void OrientationEkf<T>::correct(const Vec6T& dx) {
  R_valid_ = false;
  state_.q_ns = normalize(quat_mul(exp_q<T>(Vec3T(dx.template head<3>() / T(2))), state_.q_ns));
  if (options_.estimate_bias) state_.gyr_bias += dx.template tail<3>();
}

template <typename T>
void OrientationEkf<T>::update3(const Mat3T& H_eta, const Vec3T& innovation, const Mat3T& R,
                                Mat3T& S_out) {
  // H = [H_η 0]: P Hᵀ = P(:, 0:3) H_ηᵀ.
  const Eigen::Matrix<T, 6, 3> PHt = state_.covariance.template leftCols<3>() * H_eta.transpose();
  S_out = H_eta * PHt.template topRows<3>() + R;
  const Mat3T S_inv = S_out.inverse();
  const Eigen::Matrix<T, 6, 3> K = PHt * S_inv;
  correct(K * innovation);
  state_.covariance -= K * PHt.transpose();
  state_.covariance = (state_.covariance + state_.covariance.transpose()) * T(0.5);
}

template <typename T>
void OrientationEkf<T>::accelerometer_update(const Vec3T& acc, double dt) {
  using std::abs;
  info_.acc_used = false;
  if (!ekf_detail::finite3(acc) || acc.squaredNorm() == T(0)) return;  // dropout: skip
  Vec3T y = acc;
  const double tau = options_.acc_lowpass_tau_s;
  if (tau > 0.0) {
    const Mat3T R_is = rotation_matrix(state_.q_is);
    const Vec3T a_i = R_is * acc;
    if (dt > 0.0) {
      if (abs(dt - state_.lp_dt_s) > 1e-9 * dt) {
        // Second-order Butterworth, cut-off √2/(2πτ) (VQF's choice for a settling time ≈ τ),
        // by the bilinear transform with pre-warping.
        const double fc = std::sqrt(2.0) / (2.0 * 3.14159265358979323846 * tau);
        const double w = std::tan(3.14159265358979323846 * std::min(fc * dt, 0.45));
        const double n = 1.0 / (1.0 + std::sqrt(2.0) * w + w * w);
        state_.lp_b = Eigen::Vector3d(1.0, 2.0, 1.0) * (w * w * n);
        state_.lp_a =
            Eigen::Vector2d(2.0 * (w * w - 1.0) * n, (1.0 - std::sqrt(2.0) * w + w * w) * n);
        state_.lp_dt_s = dt;
      }
      if (state_.lp_seed_pending) {  // the delays for which the output holds acc_lp (steady state)
        state_.acc_lp_z2 = state_.acc_lp * T(state_.lp_b(2) - state_.lp_a(1));
        state_.acc_lp_z1 = state_.acc_lp * T(state_.lp_b(1) - state_.lp_a(0)) + state_.acc_lp_z2;
        state_.lp_seed_pending = false;
      }
      // Direct form II transposed.
      const Vec3T out = a_i * T(state_.lp_b(0)) + state_.acc_lp_z1;
      state_.acc_lp_z1 = a_i * T(state_.lp_b(1)) - out * T(state_.lp_a(0)) + state_.acc_lp_z2;
      state_.acc_lp_z2 = a_i * T(state_.lp_b(2)) - out * T(state_.lp_a(1));
      state_.acc_lp = out;
    }
    y = R_is.transpose() * state_.acc_lp;
  }
  const T g(options_.gravity_m_s2);
  // The gate of thesis 6.6.3, on the measurement used; written so that NaN fails it.
  if (!(abs(y.norm() - g) <= T(options_.acc_gate_rel) * g)) return;

  // The thesis' update ŷ = R(q̃)ᵀ g_up, H = R(q̃)ᵀ [g_up×] ((3.6) in η), in coordinates
  // rotated by R(q̃): e = R(q̃) y − g_up, H = [g_up×]. With isotropic Σ_a the rotation changes
  // neither the update nor eᵀS⁻¹e and det S; and with up = ±z, [g_up×] has rows
  // (−u g η_y, u g η_x, 0), so only the horizontal components carry information (2×2 S).
  if (dt <= 0.0) return;  // the first sample: no time step, no rate to scale the noise by
  const Mat3T R = R_valid_ ? R_ : rotation_matrix(state_.q_ns);
  const Vec3T innovation = R * y - up_n_ * g;
  const double s = options_.acc_noise_density_m_s2_sqrt_hz;
  const T r(s * s / dt);
  const T ug = up_n_(2) * g;
  Eigen::Matrix<T, 6, 2> PHt;  // P Hᵀ for the two informative rows
  PHt.col(0) = -ug * state_.covariance.col(1);
  PHt.col(1) = ug * state_.covariance.col(0);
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
  state_.covariance -= K * PHt.transpose();
  state_.covariance = (state_.covariance + state_.covariance.transpose()) * T(0.5);
  innovations_.acc = innovation;
  innovations_.acc_cov.setZero();
  innovations_.acc_cov.template topLeftCorner<2, 2>() = S;
  innovations_.acc_cov(2, 2) = r;
  info_.acc_used = true;
}

template <typename T>
void OrientationEkf<T>::rest_update(const Vec3T& gyr, const Vec3T& acc, double dt) {
  info_.at_rest = false;
  if (!options_.rest_detection || !ekf_detail::finite3(gyr) || !ekf_detail::finite3(acc)) return;
  if (!state_.rest_filters_started) {
    state_.rest_gyr_lp = gyr;
    state_.rest_acc_lp = acc;
    state_.rest_filters_started = true;
    state_.rest_time_s = 0.0;
    return;
  }
  if (dt <= 0.0) return;
  const T alpha(dt / (options_.rest_filter_tau_s + dt));
  state_.rest_gyr_lp += alpha * (gyr - state_.rest_gyr_lp);
  state_.rest_acc_lp += alpha * (acc - state_.rest_acc_lp);
  const double gd = options_.rest_gyr_deviation_max_rad_s;
  const double gm = options_.rest_gyr_max_rad_s;
  const double ad = options_.rest_acc_deviation_max_m_s2;
  const bool still = (gyr - state_.rest_gyr_lp).squaredNorm() < T(gd * gd) &&
                     state_.rest_gyr_lp.squaredNorm() < T(gm * gm) &&
                     (acc - state_.rest_acc_lp).squaredNorm() < T(ad * ad);
  state_.rest_time_s = still ? state_.rest_time_s + dt : 0.0;
  if (state_.rest_time_s < options_.rest_min_duration_s || !options_.estimate_bias) return;
  info_.at_rest = true;
  // At rest the gyroscope measures its bias: y = b + e, H = [0 I]. The measurement is the
  // low-passed rate: when motion starts, the raw rate rises before the detector sees it, the
  // low-pass only a time constant later. Its noise is correlated over ~2τ, so the raw per-sample
  // variance (not the smaller variance of the low-passed value) gives the right information
  // per second.
  const double d = options_.gyr_noise_density_rad_s_sqrt_hz;
  const double f = options_.rest_gyr_noise_floor_rad_s;
  const T r(d * d / dt + f * f);
  const Mat3T S = state_.covariance.template bottomRightCorner<3, 3>() + Mat3T::Identity() * r;
  const Eigen::Matrix<T, 6, 3> PHt = state_.covariance.template rightCols<3>();
  const Eigen::Matrix<T, 6, 3> K = PHt * S.inverse();
  correct(K * (state_.rest_gyr_lp - state_.gyr_bias));
  state_.covariance -= K * PHt.transpose();
  state_.covariance = (state_.covariance + state_.covariance.transpose()) * T(0.5);
}

template <typename T>
bool OrientationEkf<T>::mag_disturbed(const Vec3T& mag_n, double dt) {
  if (!options_.mag_rejection) return false;
  const double norm = ekf_detail::value_of(mag_n.norm());
  const double up = ekf_detail::value_of(mag_n.dot(up_n_));
  const double dip = std::asin(std::clamp(-up / norm, -1.0, 1.0));
  const double tol = options_.mag_norm_tolerance_rel;
  const double tol_dip = options_.mag_dip_tolerance_deg * 3.14159265358979323846 / 180.0;
  const bool agrees =
      std::abs(norm - state_.mag_reference.norm_uT) <= tol * state_.mag_reference.norm_uT &&
      std::abs(dip - state_.mag_reference.dip_rad) <= tol_dip;
  // A candidate reference: a field that keeps its own norm and dip while the sensor turns.
  if (std::abs(norm - state_.mag_candidate_norm) <= tol * state_.mag_candidate_norm &&
      std::abs(dip - state_.mag_candidate_dip) <= tol_dip) {
    const double a = dt / (1.0 + dt);  // 1 s averaging of the candidate
    state_.mag_candidate_norm += a * (norm - state_.mag_candidate_norm);
    state_.mag_candidate_dip += a * (dip - state_.mag_candidate_dip);
    // Time counts only while the sensor turns: a field that stays consistent then is
    // homogeneous, not a magnet fixed to the sensor (whose field turns with it).
    const double min_rate = options_.mag_new_reference_min_rate_rad_s;
    if (state_.rate2_rad2_s2 >= min_rate * min_rate) state_.mag_candidate_s += dt;
  } else {
    state_.mag_candidate_norm = norm;
    state_.mag_candidate_dip = dip;
    state_.mag_candidate_s = 0.0;
  }
  if (agrees) {
    state_.mag_undisturbed_s += dt;
    return state_.mag_undisturbed_s < options_.mag_min_undisturbed_s;
  }
  if (state_.mag_candidate_s >= options_.mag_new_reference_s) {
    // Adopt the candidate: its norm and dip, the old horizontal direction (north).
    const Eigen::Vector3d up_d = up_n(options_.frame);
    Eigen::Vector3d h =
        state_.mag_reference.field_n - up_d * state_.mag_reference.field_n.dot(up_d);
    h.normalize();
    state_.mag_reference.norm_uT = state_.mag_candidate_norm;
    state_.mag_reference.dip_rad = state_.mag_candidate_dip;
    state_.mag_reference.field_n =
        state_.mag_candidate_norm *
        (std::cos(state_.mag_candidate_dip) * h - std::sin(state_.mag_candidate_dip) * up_d);
    state_.mag_undisturbed_s = options_.mag_min_undisturbed_s;
    return false;
  }
  state_.mag_undisturbed_s = 0.0;
  return true;
}

template <typename T>
void OrientationEkf<T>::magnetometer_update(const Vec3T& mag, double dt) {
  using std::atan2;
  info_.mag_used = false;
  info_.mag_disturbed = false;
  const MagnetometerUse use = options_.magnetometer;
  if ((use != MagnetometerUse::kHeading && use != MagnetometerUse::kVector) ||
      !state_.mag_reference.valid() || !ekf_detail::finite3(mag) || mag.squaredNorm() == T(0) ||
      dt <= 0.0) {
    return;
  }
  const Mat3T R = rotation_matrix(state_.q_ns);
  const Vec3T mag_n = R * mag;
  if (mag_disturbed(mag_n, dt)) {
    info_.mag_disturbed = true;
    return;
  }
  if (use == MagnetometerUse::kVector) {
    // ŷ = R(q̃)ᵀ m_n, H = R(q̃)ᵀ [m_n×]: (3.8) linearised in η.
    const Vec3T m_ref = ekf_detail::cast3<T>(state_.mag_reference.field_n);
    const Vec3T innovation = mag - R.transpose() * m_ref;
    const double s = options_.mag_noise_density_uT_sqrt_hz;
    update3(R.transpose() * cross_matrix(m_ref), innovation, Mat3T::Identity() * T(s * s / dt),
            innovations_.mag_cov);
    innovations_.mag = innovation;
    info_.mag_used = true;
    return;
  }
  // Heading only: the angle β about up that turns the horizontal field onto the reference's
  // horizontal direction. A heading error η·up turns the field by −η·up, so β = η·up + e with
  // H = [upᵀ 0]: the update cannot tilt the inclination, whatever the field's dip.
  const Vec3T h = mag_n - up_n_ * mag_n.dot(up_n_);
  const Vec3T ref = ekf_detail::cast3<T>(state_.mag_reference.field_n);
  const Vec3T ref_h = ref - up_n_ * ref.dot(up_n_);
  if (h.squaredNorm() < T(0.0025) * mag_n.squaredNorm() || ref_h.squaredNorm() == T(0)) return;
  const T beta = atan2(h.cross(ref_h).dot(up_n_), h.dot(ref_h));
  const Eigen::Matrix<T, 6, 1> PHt = state_.covariance.template leftCols<3>() * up_n_;
  const double s = options_.mag_heading_noise_density_rad_sqrt_hz;
  const T S = PHt.template head<3>().dot(up_n_) + T(s * s / dt);
  const Eigen::Matrix<T, 6, 1> K = PHt / S;
  correct(K * beta);
  state_.covariance -= K * PHt.transpose();
  state_.covariance = (state_.covariance + state_.covariance.transpose()) * T(0.5);
  innovations_.mag = Vec3T(beta, T(0), T(0));
  innovations_.mag_cov = Mat3T::Zero();
  innovations_.mag_cov(0, 0) = S;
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
void OrientationEkf<T>::update(const Vec3T& gyr, const Vec3T& acc, const Vec3T& mag, double dt) {
  update(gyr, acc, dt);
  magnetometer_update(mag, dt);
}

template <typename T>
void OrientationEkf<T>::set_state(const State& state) {
  ekf_detail::check_state<T>(state, options_);
  state_ = state;
  R_valid_ = false;
  info_ = EkfUpdateInfo{};
  innovations_ = Innovations{};
}

}  // namespace mova::orientation
