#pragma once
/// @file
/// @brief Accelerometer calibration through the orientation EKF (Paper I, thesis chapter 5,
///        Algorithm 1; docs/calibration.md): θ = {D, b_a} of y = D R(q)ᵀ g_up + b_a + e, by maximum
///        likelihood, and its application y_cal = D⁻¹(y − b_a) (5.4).
///
/// Steps:
/// 1. Rest and still poses: the initial rest (segment 1) gives Σ_a, Σ_ω, the gyroscope bias b_ω
///    (3.30) and the initial tilt; the gyroscope's unit is checked against the rest noise and
///    the largest rate.
/// 2. Starting point: Algorithm 1 starts from D = I, b_a = 0, which fails for a sensor that
///    reports counts (D ≈ 414·I for the imu_tk Xsens). The mean accelerometer of each still pose
///    lies on the ellipsoid |D⁻¹(y − b_a)| = |g|, so a fit of that ellipsoid (a general one from
///    ≥ 9 poses, axis-aligned from ≥ 6, a sphere from ≥ 4) gives D₀ Dᵀ₀ and b₀; D₀ is its
///    symmetric square root and the EKF finds the rotation of D that the poses cannot.
/// 3. Gauss–Newton on the likelihood (mova/calibration/likelihood.hpp), exact derivatives by
///    default.
/// 4. The result: D, b_a, their covariance F⁻¹, the calibrated norms at the still poses, and a
///    status: the condition of the problem, the convergence and the fit of the model are
///    checked (CalibrationStatus).
///
/// Which accelerometer samples enter the likelihood: the model assumes the sensor does not
/// accelerate. With still poses between rotations by hand (facing ≥ 6 well-spread directions,
/// the initial rest included) only the still samples are used, so the hand's accelerations (metres
/// per second squared at 7 rad/s) cannot bias the result; otherwise every sample of segment 2 is
/// used, as in the thesis (a slow rotation on a fixed axis, its Monte Carlo).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "mova/calibration/likelihood.hpp"
#include "mova/core/enum_names.hpp"
#include "mova/core/frames.hpp"
#include "mova/core/recording.hpp"
#include "mova/core/stationary.hpp"

namespace mova::calibration {

/// @brief A calibration of an accelerometer: y = D a + b_a, a = D⁻¹(y − b_a) (5.4).
struct AccCalibration {
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();  ///< [unit per m/s²] gain and misalignment
  Eigen::Vector3d b = Eigen::Vector3d::Zero();      ///< [unit] bias
  AccUnit unit = AccUnit::kMetersPerSecond2;        ///< the raw unit D and b_a are in

  /// @brief Calibrated specific force [m/s²], D⁻¹(y − b_a), one sample per row.
  [[nodiscard]] Samples3 apply(const Samples3& raw) const;
};

/// @brief Which accelerometer samples of segment 2 enter the likelihood.
enum class AccSampleSelection {
  kAuto,   ///< still poses when there are ≥ 6 well-spread ones, else all
  kAll,    ///< every sample (the thesis)
  kStill,  ///< the still poses only
};

/// @brief Names of AccSampleSelection: "auto", "all", "still" (core/enum_names.hpp).
inline constexpr EnumNames<AccSampleSelection, 3> kAccSampleSelectionNames{
    "sample selection",
    {{{AccSampleSelection::kAuto, "auto"},
      {AccSampleSelection::kAll, "all"},
      {AccSampleSelection::kStill, "still"}}}};
[[nodiscard]] constexpr const auto& enum_names(AccSampleSelection) {
  return kAccSampleSelectionNames;
}
[[nodiscard]] inline std::string to_string(AccSampleSelection value) {
  return std::string(enum_name(value));
}

/// @brief An interval of time [s].
struct TimeSpan {
  double begin_s = 0.0;  ///< [s]
  double end_s = 0.0;    ///< [s], > begin_s
};

/// @brief Settings of calibrate_accelerometer().
struct AccCalibrationOptions {
  double gravity_m_s2 = kStandardGravity;  ///< [m/s²] local |g|, > 0
  /// The initial rest (segment 1); found by the detector when absent (the first still segment).
  std::optional<TimeSpan> initial_rest;
  AccSampleSelection samples = AccSampleSelection::kAuto;  ///< see AccSampleSelection
  /// Start from the ellipsoid fit of the still poses (when there are enough); false: from
  /// D = I, b_a = 0 as Algorithm 1 (m/s² only).
  bool initialise_from_poses = true;
  /// Integrate the mean rate of the two samples that bound each step (exact to second order
  /// for an instantaneous rate, as simulated), rather than the sample that ends the step (the
  /// orientation module's default: real gyroscopes average over the step before their sample;
  /// the thesis' (5.1) integrates the sample that starts it).
  bool gyr_midpoint = false;
  /// [-] relative gyroscope scale and misalignment uncertainty, ≥ 0 (CalibrationData): a MEMS
  /// gyroscope's gain and axes are off by 0.1–3 %, which across a 90° turn between two poses
  /// is up to a degree, far more than its white noise explains; the likelihood would bend D to
  /// explain it. 0 is the thesis' model. Larger values weaken what the turns say about the
  /// rotation of D (more iterations); 0.003 removes the bias for the simulated MEMS phone
  /// (1 % gain errors) and leaves the imu_tk result as it is.
  double gyr_scale_uncertainty = 0.003;
  /// Still-pose detector. Its mean-rate limit is not applied (the gyroscope bias is unknown
  /// until the rest is found, up to 1 rad/s in the thesis' Monte Carlo): the accelerometer's
  /// spread rejects a steady rotation instead.
  StationaryOptions stationary = {};
  GaussNewtonOptions solver = {};  ///< solver settings
  /// [-] the problem is refused as ill-conditioned above this condition number of the
  /// Jacobi-scaled Fisher matrix, > 1.
  double max_condition = 1e10;
  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief How the starting point was found.
enum class CalibrationStart {
  kIdentity,              ///< D = I, b = 0 (Algorithm 1)
  kSphere,                ///< sphere fit: D₀ = s I
  kAxisAlignedEllipsoid,  ///< three gains, no cross terms
  kEllipsoid,             ///< general ellipsoid
};

/// @brief Names of CalibrationStart: "identity", "sphere", "axis-aligned-ellipsoid", "ellipsoid"
/// (core/enum_names.hpp).
inline constexpr EnumNames<CalibrationStart, 4> kCalibrationStartNames{
    "calibration start",
    {{{CalibrationStart::kIdentity, "identity"},
      {CalibrationStart::kSphere, "sphere"},
      {CalibrationStart::kAxisAlignedEllipsoid, "axis-aligned-ellipsoid"},
      {CalibrationStart::kEllipsoid, "ellipsoid"}}}};
[[nodiscard]] constexpr const auto& enum_names(CalibrationStart) { return kCalibrationStartNames; }
[[nodiscard]] inline std::string to_string(CalibrationStart value) {
  return std::string(enum_name(value));
}

/// @brief The outcome of calibrate_accelerometer().
enum class CalibrationStatus {
  kOk,              ///< converged
  kNotConverged,    ///< the solver stopped without meeting ε₁ (see termination)
  kIllConditioned,  ///< too few orientations: the parameters are not determined
  /// The solver converged but the model does not fit: the innovations are far larger than
  /// their covariance says (a gyroscope in the wrong unit or scale, a sensor that moved in
  /// its "still" poses), or the calibrated norms are clearly worse than the raw ones
  kInconsistent,
};

/// @brief Names of CalibrationStatus: "ok", "not-converged", "ill-conditioned", "inconsistent"
/// (core/enum_names.hpp).
inline constexpr EnumNames<CalibrationStatus, 4> kCalibrationStatusNames{
    "calibration status",
    {{{CalibrationStatus::kOk, "ok"},
      {CalibrationStatus::kNotConverged, "not-converged"},
      {CalibrationStatus::kIllConditioned, "ill-conditioned"},
      {CalibrationStatus::kInconsistent, "inconsistent"}}}};
[[nodiscard]] constexpr const auto& enum_names(CalibrationStatus) {
  return kCalibrationStatusNames;
}
[[nodiscard]] inline std::string to_string(CalibrationStatus value) {
  return std::string(enum_name(value));
}

/// @brief One still pose: its samples and mean raw accelerometer.
struct StillPose {
  StationarySegment segment;                           ///< samples at rest
  Eigen::Vector3d mean_acc = Eigen::Vector3d::Zero();  ///< [unit] mean raw accelerometer
  double calibrated_norm_m_s2 = 0.0;  ///< |D⁻¹(mean − b_a)| with the result [m/s²]
};

/// @brief Result of calibrate_accelerometer().
struct AccCalibrationResult {
  CalibrationStatus status = CalibrationStatus::kIllConditioned;  ///< see CalibrationStatus
  std::string message;         ///< why, when status ≠ kOk (with a fix)
  AccCalibration calibration;  ///< D, b_a (meaningful unless kIllConditioned)
  CalibrationMatrix covariance = CalibrationMatrix::Zero();  ///< F⁻¹ over θ = [vec(D); b_a]
  double condition = 0.0;  ///< condition number of the Jacobi-scaled Fisher matrix
  /// Σ εᵀS⁻¹ε / (3 · updates) at θ̂, ≈ 1 when the model fits (kInconsistent above 10)
  double mean_normalized_innovation = 0.0;
  int iterations = 0;                                     ///< Gauss–Newton steps
  Termination termination = Termination::kMaxIterations;  ///< why the solver stopped
  double cost = 0.0;                                      ///< V(θ̂), (5.8)
  double initial_cost = 0.0;                              ///< V(θ₀)
  std::vector<GaussNewtonIteration> history;              ///< per iteration

  StationarySegment initial_rest;                              ///< segment 1
  Eigen::Vector3d gyr_bias = Eigen::Vector3d::Zero();          ///< [rad/s] b_ω, (3.30)
  Eigen::Vector3d acc_variance = Eigen::Vector3d::Zero();      ///< [unit²] diag Σ_a
  Eigen::Vector3d gyr_variance = Eigen::Vector3d::Zero();      ///< [rad²/s²] diag Σ_ω
  CalibrationStart start = CalibrationStart::kIdentity;        ///< how θ₀ was found
  AccCalibration initial;                                      ///< θ₀
  AccSampleSelection samples_used = AccSampleSelection::kAll;  ///< kAll or kStill
  Eigen::Index updates = 0;  ///< accelerometer samples in the likelihood
  /// Well-spread gravity directions (30° apart) at those samples, as the gyroscope turns the
  /// initial rest's gravity
  int directions = 0;
  /// The same for the still poses' mean accelerometer (with the starting point)
  int pose_directions = 0;
  std::vector<StillPose> poses;  ///< still poses, the initial rest first
  /// [m/s²] rms over the still poses of |D⁻¹(ȳ_pose − b_a)| − |g|
  double static_norm_rms_error_m_s2 = 0.0;
  /// [m/s²] the same before calibration (raw norms; only for m/s² input, else NaN)
  double raw_static_norm_rms_error_m_s2 = 0.0;

  [[nodiscard]] bool ok() const { return status == CalibrationStatus::kOk; }
  /// @brief Standard deviations of D (3×3) and b_a from the covariance.
  [[nodiscard]] Eigen::Matrix3d D_std() const;
  [[nodiscard]] Eigen::Vector3d b_std() const;
  /// @brief A few lines for a terminal.
  [[nodiscard]] std::string brief_report() const;
};

/// @brief Calibrates the accelerometer of IMU `imu_index` (Algorithm 1).
/// @param rec recording with an accelerometer (m/s² or counts) and a gyroscope in rad/s;
///        the sensor at rest at the start, then turned into different orientations
/// @param options settings (validated)
/// @param imu_index which IMU
/// @throws mova::InputError for a missing sensor, a gyroscope in counts or in an implausible
///         unit, non-finite samples, no initial rest; mova::ConfigError for bad options
[[nodiscard]] AccCalibrationResult calibrate_accelerometer(
    const Recording& rec, const AccCalibrationOptions& options = {}, std::size_t imu_index = 0);

/// @brief The likelihood's data as calibrate_accelerometer() built it for `result` (its rest,
///        gyroscope bias, noise and accelerometer samples), to evaluate the likelihood at other
///        parameters (the Cramér–Rao bound at the truth) or to run the filter.
/// @param rec, options, imu_index as given to calibrate_accelerometer()
[[nodiscard]] CalibrationData calibration_data(const Recording& rec,
                                               const AccCalibrationResult& result,
                                               const AccCalibrationOptions& options = {},
                                               std::size_t imu_index = 0);

/// @brief A copy of the recording with the calibration applied: the accelerometer becomes
///        D⁻¹(y − b_a) in m/s², and the gyroscope loses `gyr_bias` when one is given.
/// @throws mova::InputError when the accelerometer's unit is not the calibration's
[[nodiscard]] Recording apply_calibration(const Recording& rec, const AccCalibration& calibration,
                                          const std::optional<Eigen::Vector3d>& gyr_bias,
                                          std::size_t imu_index = 0);

}  // namespace mova::calibration
