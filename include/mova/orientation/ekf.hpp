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

namespace mova::orientation {

/// @brief Reference of the magnetometer updates, from the initial rest: the field in the
///        navigation frame (north and down in the northern hemisphere), its norm and dip.
struct MagneticReference {
  Eigen::Vector3d field_n = Eigen::Vector3d::Zero();  ///< [µT] m_n; zero = unknown
  double norm_uT = 0.0;                               ///< [µT] |m_n|
  double dip_rad = 0.0;  ///< [rad] angle below the horizontal, asin(−m_n·up/|m_n|)
  [[nodiscard]] bool valid() const { return norm_uT > 0.0; }
};

/// @brief What the last update() did.
struct EkfUpdateInfo {
  bool gyr_valid = false;      ///< time update applied (false for a NaN gyroscope sample)
  bool acc_used = false;       ///< accelerometer update applied (gate passed)
  bool mag_used = false;       ///< magnetometer update applied
  bool mag_disturbed = false;  ///< magnetometer sample rejected as disturbed
  bool at_rest = false;        ///< rest detected; bias updated from the gyroscope
};

namespace ekf_detail {
// Reads the innovations Paper I's likelihood needs (src/orientation/ekf_likelihood.hpp, not
// installed): the calibration's internals, not part of the orientation API.
struct LikelihoodAccess;
}  // namespace ekf_detail

/// @brief Streaming orientation EKF.
///
/// Defined in the library for T = double (and, internally, for the Ceres Jets Paper I's tests
/// differentiate with); other scalars do not link.
template <typename T>
class OrientationEkf {
 public:
  using Vec3T = Eigen::Matrix<T, 3, 1>;
  using Mat3T = Eigen::Matrix<T, 3, 3>;
  using Vec6T = Eigen::Matrix<T, 6, 1>;
  using Mat6T = Eigen::Matrix<T, 6, 6>;

  /// @brief Everything update() reads and writes between samples, as VQF's state: copy it out
  ///        with state() and into a filter with the same options with set_state() to checkpoint,
  ///        replay or continue a recording in another file; the continuation is then the same,
  ///        bit for bit, as running straight through.
  struct State {
    Quat<T> q_ns = Quat<T>(T(1), T(0), T(0), T(0));  ///< linearisation point q̃_ns (unit)
    Vec3T gyr_bias = Vec3T::Zero();                  ///< [rad/s] gyroscope-bias estimate b
    /// Covariance of [η; δb] [rad², rad²/s², rad²/s]; the bias blocks are zero without bias states
    Mat6T covariance = Mat6T::Identity();
    MagneticReference mag_reference;  ///< in use (the filter may replace it, see options)

    // Accelerometer low-pass in the strapdown frame I (q_is integrates the corrected gyroscope
    // only, never the measurement updates, so earlier samples stay valid): second-order
    // Butterworth, direct form II transposed, coefficients recomputed when dt changes.
    Quat<T> q_is = Quat<T>(T(1), T(0), T(0), T(0));  ///< strapdown frame I (unit)
    Vec3T acc_lp_z1 = Vec3T::Zero();                 ///< [m/s²] low-pass delay 1, in I
    Vec3T acc_lp_z2 = Vec3T::Zero();                 ///< [m/s²] low-pass delay 2, in I
    Vec3T acc_lp = Vec3T::Zero();                    ///< [m/s²] last low-pass output, in I
    double lp_dt_s = 0.0;         ///< [s] step the coefficients are for; 0 = not computed yet
    bool lp_seed_pending = true;  ///< seed the delays to hold acc_lp when coefficients arrive
    Eigen::Vector3d lp_b = Eigen::Vector3d(1.0, 0.0, 0.0);  ///< numerator b0 b1 b2
    Eigen::Vector2d lp_a = Eigen::Vector2d::Zero();         ///< denominator a1 a2 (a0 = 1)

    Vec3T gyr_previous = Vec3T::Zero();  ///< [rad/s] last finite sample (mid-point rate)
    bool gyr_previous_valid = false;     ///< the previous sample was finite

    // Rest detector: first-order low-passes and the time spent below the thresholds.
    Vec3T rest_gyr_lp = Vec3T::Zero();  ///< [rad/s] low-passed gyroscope
    Vec3T rest_acc_lp = Vec3T::Zero();  ///< [m/s²] low-passed accelerometer
    double rest_time_s = 0.0;           ///< [s] time the sensor has been still
    bool rest_filters_started = false;  ///< the low-passes hold a sample

    // Magnetic disturbance: time the field has agreed with the reference, and a candidate
    // reference (norm, dip) with the time it has held.
    double rate2_rad2_s2 = 0.0;       ///< [rad²/s²] |ω − b|² of the last time update
    double mag_undisturbed_s = 0.0;   ///< [s] time the field has agreed with the reference
    double mag_candidate_norm = 0.0;  ///< [µT] candidate reference's norm
    double mag_candidate_dip = 0.0;   ///< [rad] candidate reference's dip
    double mag_candidate_s = 0.0;     ///< [s] time the candidate has held while turning
  };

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
  [[nodiscard]] const Quat<T>& q_ns() const { return state_.q_ns; }
  /// @brief Current gyroscope-bias estimate [rad/s].
  [[nodiscard]] const Vec3T& gyr_bias() const { return state_.gyr_bias; }
  /// @brief Covariance of [η; δb] (η in the navigation frame) [rad², rad²/s², rad²/s].
  [[nodiscard]] const Mat6T& covariance() const { return state_.covariance; }
  /// @brief The magnetometer reference in use (it may have been replaced, see options).
  [[nodiscard]] const MagneticReference& mag_reference() const { return state_.mag_reference; }
  /// @brief What the last update() did (reset by initialize() and set_state()).
  [[nodiscard]] const EkfUpdateInfo& last() const { return info_; }
  /// @brief The state between samples (a copy to keep; see State).
  [[nodiscard]] const State& state() const { return state_; }
  /// @brief Continues from a state that state() returned, from this filter or another one with
  ///        the same options; last() is reset.
  /// @throws mova::InputError naming the member when the state is not one a filter with these
  ///         options can be in (non-finite, a quaternion that is not unit, a negative time or
  ///         variance, bias covariance without bias states); the filter is then unchanged
  void set_state(const State& state);
  /// @brief The settings.
  [[nodiscard]] const OrientationOptions& options() const { return options_; }

  /// @brief The time update alone, as the smoother replays it, for the rate ω over the step
  ///        (the mid-point rate when options.gyr_midpoint): q̃ ⊙ exp_q(dt/2 (ω − b)),
  ///        F = [[I, −dt R(q̃⁻)], [0, I]], P⁻ = F P Fᵀ + Q.
  static void predict(const OrientationOptions& options, const Vec3T& gyr, double dt, Quat<T>& q,
                      const Vec3T& bias, Mat6T& P);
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

  friend struct ekf_detail::LikelihoodAccess;
  // The last updates' innovations and their covariances, read only by Paper I's likelihood.
  struct Innovations {
    // Accelerometer innovation y − ŷ [m/s²] (valid when acc_used), expressed in the navigation
    // frame: R(q̃)(y − ŷ) = R(q̃) y − g_up. An orthogonal change of coordinates, so the
    // likelihood terms eᵀS⁻¹e and log det S (Paper I) are those of the sensor frame.
    Vec3T acc = Vec3T::Zero();
    Mat3T acc_cov = Mat3T::Zero();  // S = H P Hᵀ + Σ_a in the same coordinates [m²/s⁴]
    // Magnetometer innovation: [µT] 3 components (kVector) or the heading [rad] in element 0.
    Vec3T mag = Vec3T::Zero();
    Mat3T mag_cov = Mat3T::Zero();  // 3×3 for kVector, 1×1 in the top-left corner for kHeading
  };

  OrientationOptions options_;
  Vec3T up_n_;  // unit up in the navigation frame
  State state_;
  Mat3T R_ = Mat3T::Identity();  // R(q̃) after the time update, while no correction changed q̃
  bool R_valid_ = false;         // update() computes R_ before it reads it: not state
  EkfUpdateInfo info_;
  Innovations innovations_;
};

// Defined in src/orientation/ekf.cpp.
extern template class OrientationEkf<double>;

}  // namespace mova::orientation
