#pragma once
/// @file
/// @brief The orientation EKF with orientation-deviation states (thesis 3.2, docs/orientation.md),
///        streaming, templated on the scalar so that Paper I can differentiate through it with
///        Ceres Jets.
///
/// State: a linearisation point q̃_ns and the gyroscope bias b; the error state
/// x = [η; δb] ∈ R⁶ with q_ns = exp_q(η/2) ⊙ q̃_ns (η in the navigation frame) and covariance P.
/// Each update() runs the time update with the bias-corrected gyroscope, then the
/// accelerometer, rest and magnetometer updates that apply, each followed by relinearisation
/// (η̂ → q̃, η̂ ← 0). update() neither allocates nor throws; a NaN measurement is skipped and a
/// NaN gyroscope sample leaves the orientation where it was (flags in last()).

#include <Eigen/Core>
#include <cmath>

#include "mova/core/rotation.hpp"
#include "mova/orientation/options.hpp"

namespace mova {

/// @brief Reference of the magnetometer updates, from the initial rest: the field in the
///        navigation frame (north and down in the northern hemisphere), its norm and dip.
struct MagneticReference {
  Eigen::Vector3d field_n = Eigen::Vector3d::Zero();  ///< [µT] m_n; zero = unknown
  double norm_uT = 0.0;                               ///< [µT] |m_n|
  double dip_rad = 0.0;  ///< [rad] angle below the horizontal, asin(−m_n·up/|m_n|)
  [[nodiscard]] bool valid() const { return norm_uT > 0.0; }
};

/// @brief What the last update() did, and the quantities Paper I's likelihood needs.
template <typename T>
struct EkfUpdateInfo {
  bool gyr_valid = false;        ///< time update applied (false for a NaN gyroscope sample)
  bool acc_used = false;         ///< accelerometer update applied (gate passed)
  bool mag_used = false;         ///< magnetometer update applied
  bool mag_disturbed = false;    ///< magnetometer sample rejected as disturbed
  bool at_rest = false;          ///< rest detected; bias updated from the gyroscope
  /// Accelerometer innovation y − ŷ [m/s²] (valid when acc_used), expressed in the navigation
  /// frame: R(q̃)(y − ŷ) = R(q̃) y − g_up. An orthogonal change of coordinates, so the
  /// likelihood terms eᵀS⁻¹e and log det S (Paper I) are those of the sensor frame.
  Eigen::Matrix<T, 3, 1> acc_innovation = Eigen::Matrix<T, 3, 1>::Zero();
  /// Its covariance S = H P Hᵀ + Σ_a in the same coordinates [m²/s⁴] (valid when acc_used).
  Eigen::Matrix<T, 3, 3> acc_innovation_cov = Eigen::Matrix<T, 3, 3>::Zero();
  /// Magnetometer innovation: [µT] 3 components (kVector) or the heading [rad] in element 0.
  Eigen::Matrix<T, 3, 1> mag_innovation = Eigen::Matrix<T, 3, 1>::Zero();
  /// Its covariance (3×3 for kVector, 1×1 in the top-left corner for kHeading).
  Eigen::Matrix<T, 3, 3> mag_innovation_cov = Eigen::Matrix<T, 3, 3>::Zero();
};

/// @brief Streaming orientation EKF.
template <typename T>
class OrientationEkf {
 public:
  using Vec3T = Eigen::Matrix<T, 3, 1>;
  using Mat3T = Eigen::Matrix<T, 3, 3>;
  using Vec6T = Eigen::Matrix<T, 6, 1>;
  using Mat6T = Eigen::Matrix<T, 6, 6>;

  /// @brief A filter with the given settings, level and uncertain until initialize().
  /// @throws mova::ConfigError when options.validate() does
  explicit OrientationEkf(const OrientationOptions& options = {});

  /// @brief Starts from a known state.
  /// @param q_ns initial orientation (normalised here)
  /// @param gyr_bias [rad/s] initial bias
  /// @param covariance 6×6 covariance of [η; δb] (bias block ignored without bias states)
  /// @param mag_ref magnetometer reference (may be invalid when the magnetometer is unused)
  void initialize(const Quat<T>& q_ns, const Vec3T& gyr_bias, const Mat6T& covariance,
                  const MagneticReference& mag_ref = {});

  /// @brief Restarts the accelerometer low-pass (on acc, as if the sensor had rested with it)
  ///        and the rest detector, without touching the state; a non-finite or zero acc leaves
  ///        the low-pass on gravity.
  void reset_filters(const Vec3T& acc);

  /// @brief One sample: time update over dt, then the accelerometer (and rest) update.
  /// @param gyr [rad/s] angular rate, sensor frame
  /// @param acc [m/s²] specific force, sensor frame
  /// @param dt [s] time since the previous sample, ≥ 0 (0 for the first)
  void update(const Vec3T& gyr, const Vec3T& acc, double dt);
  /// @brief As above, then the magnetometer update.
  /// @param mag [µT] magnetic field, sensor frame (any unit the reference was made in)
  void update(const Vec3T& gyr, const Vec3T& acc, const Vec3T& mag, double dt);

  /// @brief Current estimate q_ns (rotates sensor coordinates into the navigation frame).
  [[nodiscard]] const Quat<T>& q_ns() const { return q_; }
  /// @brief Current gyroscope-bias estimate [rad/s].
  [[nodiscard]] const Vec3T& gyr_bias() const { return bias_; }
  /// @brief Covariance of [η; δb] (η in the navigation frame) [rad², rad²/s², rad²/s].
  [[nodiscard]] const Mat6T& covariance() const { return P_; }
  /// @brief The magnetometer reference in use (it may have been replaced, see options).
  [[nodiscard]] const MagneticReference& mag_reference() const { return mag_ref_; }
  /// @brief What the last update() did.
  [[nodiscard]] const EkfUpdateInfo<T>& last() const { return info_; }
  /// @brief The settings.
  [[nodiscard]] const OrientationOptions& options() const { return options_; }

  /// @brief The time update alone, as the smoother replays it, for the rate ω over the step
  ///        (the mid-point rate when options.gyr_midpoint): q̃ ⊙ exp_q(dt/2 (ω − b)),
  ///        F = [[I, −dt R(q̃⁻)], [0, I]], P⁻ = F P Fᵀ + Q.
  static void predict(const OrientationOptions& options, const Vec3T& gyr, double dt,
                      Quat<T>& q, const Vec3T& bias, Mat6T& P);
  /// @brief P ← F P Fᵀ + Q for the rotation matrix R = R(q̃⁻) and bias-corrected rate ω.
  static void propagate_covariance(const OrientationOptions& options, const Mat3T& R,
                                   const Vec3T& omega, double dt, Mat6T& P);

 private:
  void time_update(const Vec3T& gyr, double dt);
  void accelerometer_update(const Vec3T& acc, double dt);
  void rest_update(const Vec3T& gyr, const Vec3T& acc, double dt);
  void magnetometer_update(const Vec3T& mag, double dt);
  bool mag_disturbed(const Vec3T& mag_n, double dt);
  /// Applies the correction dx = [η̂; δb̂] and relinearises: q̃ ← exp_q(η̂/2) ⊙ q̃, η̂ ← 0.
  void correct(const Vec6T& dx);
  /// Standard EKF update with a 3-row measurement whose bias columns are zero.
  void update3(const Mat3T& H_eta, const Vec3T& innovation, const Mat3T& R, Mat3T& S_out);

  OrientationOptions options_;
  Vec3T up_n_;  // unit up in the navigation frame
  Quat<T> q_ = Quat<T>(T(1), T(0), T(0), T(0));  // q̃_ns
  Mat3T R_ = Mat3T::Identity();  // R(q̃) after the time update, while no correction changed q̃
  bool R_valid_ = false;
  Vec3T bias_ = Vec3T::Zero();
  Mat6T P_ = Mat6T::Identity();
  MagneticReference mag_ref_;
  EkfUpdateInfo<T> info_;

  // Accelerometer low-pass in the strapdown frame I (q_is integrates the corrected gyroscope
  // only, never the measurement updates, so earlier samples stay valid): second-order
  // Butterworth, direct form II transposed, coefficients recomputed when dt changes.
  Quat<T> q_is_ = Quat<T>(T(1), T(0), T(0), T(0));
  Vec3T acc_lp_z1_ = Vec3T::Zero(), acc_lp_z2_ = Vec3T::Zero();
  Vec3T acc_lp_ = Vec3T::Zero();  // last output, in I
  double lp_dt_ = 0.0;            // [s] step the coefficients are for; 0 = not computed yet
  bool lp_seed_pending_ = true;   // set the state to hold acc_lp_ when coefficients arrive
  Eigen::Vector3d lp_b_ = Eigen::Vector3d(1.0, 0.0, 0.0);  // numerator b0 b1 b2
  Eigen::Vector2d lp_a_ = Eigen::Vector2d::Zero();         // denominator a1 a2 (a0 = 1)

  Vec3T gyr_previous_ = Vec3T::Zero();  // for the mid-point rate of the time update
  bool gyr_previous_valid_ = false;

  // Rest detector: first-order low-passes and the time spent below the thresholds.
  Vec3T rest_gyr_lp_ = Vec3T::Zero(), rest_acc_lp_ = Vec3T::Zero();
  double rest_time_s_ = 0.0;
  bool rest_filters_started_ = false;

  // Magnetic-disturbance state: time the field has agreed with the reference, and a candidate
  // reference (norm, dip) with the time it has held.
  double rate2_ = 0.0;  // [rad²/s²] |ω − b|² of the last time update
  double mag_undisturbed_s_ = 0.0;
  double mag_candidate_norm_ = 0.0, mag_candidate_dip_ = 0.0, mag_candidate_s_ = 0.0;
};

extern template class OrientationEkf<double>;

}  // namespace mova

#include "mova/orientation/ekf_impl.hpp"
