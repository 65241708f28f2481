#pragma once
/// @file
/// @brief Plausibility checks of a recording's units and of results derived from it: a
///        gyroscope whose stored unit disagrees with the attitude change the accelerometer
///        shows (deg/s vs rad/s), an accelerometer whose norm at rest is far from |g|, a
///        gyroscope bias beyond what a MEMS part shows, and an Allan deviation computed on
///        moving data or on too short a record. Each finding is a Warning with a stable code;
///        nothing here throws for a recording that can be checked only in part (a check that
///        cannot decide says nothing rather than raise a false alarm).

#include <Eigen/Core>
#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mova/core/enum_names.hpp"
#include "mova/core/gravity.hpp"
#include "mova/core/recording.hpp"
#include "mova/core/stationary.hpp"

namespace mova {

/// @brief Something the user should know about a recording or a result, with a stable code.
///
/// The message names library option members (e.g. `ReadOptions::gyr_unit`), never the flags
/// of a front-end; `option` and `value` say the same in a form a front-end can map to its own
/// names (the CLI turns them into "--gyr-unit rad_s").
struct Warning {
  std::string code;     ///< stable identifier, e.g. "gyr_unit_mismatch"
  std::string message;  ///< one or two sentences for a person
  std::string option;   ///< option member that fixes it, e.g. "ReadOptions::gyr_unit"; or empty
  std::string value;    ///< the value to give `option`, e.g. "rad_s"; or empty
};

/// @brief {"code", "message"} plus "option" and "value" when set.
[[nodiscard]] nlohmann::json to_json(const Warning& warning);
/// @brief An array of to_json(Warning).
[[nodiscard]] nlohmann::json to_json(const std::vector<Warning>& warnings);

/// @brief Options of the plausibility checks.
struct PlausibilityOptions {
  /// Rest detection for the accelerometer-norm and Allan checks (docs/conventions.md).
  StationaryOptions stationary;
  /// [m/s²] |g| the accelerometer is compared with at rest, > 0. Local gravity lies within
  /// 9.78–9.83 m/s², well inside the tolerance below.
  double gravity_m_s2 = kStandardGravity;
  /// [1] the mean accelerometer norm at rest may differ from |g| by this fraction, in (0, 1).
  /// An uncalibrated MEMS accelerometer is within 1–3 % (bias ~10 mg, scale ≤ 1 %).
  double acc_norm_tolerance = 0.05;
  /// [rad/s] a gyroscope bias beyond this is implausible, > 0: consumer MEMS parts stay below
  /// ~0.05 rad/s (3 °/s) uncalibrated.
  double gyr_bias_max_rad_s = 0.1;

  /// [s] centred window over which the accelerometer is averaged to find "quiet" instants,
  /// where it shows the gravity direction, > 0.
  double quiet_window_s = 0.1;
  /// [1] at a quiet instant the averaged accelerometer norm is within this fraction of the
  /// recording's median norm, in (0, 1); 3 % bounds the linear acceleration along gravity.
  double quiet_norm_tolerance = 0.03;
  /// [m/s²] at a quiet instant the spread of the accelerometer vector over the window,
  /// √(σ²_x + σ²_y + σ²_z), is below this, > 0 (a 1.5 rad/s turn gives ~0.4 over 0.1 s).
  double quiet_acc_std_max_m_s2 = 0.5;
  /// [deg] an interval between two quiet instants counts when gravity turned by at least this
  /// in the sensor frame, in (0, 180): large enough that a few degrees of linear acceleration
  /// or gyroscope drift cannot decide the outcome.
  double min_interval_rotation_deg = 20.0;
  /// [s] longest interval between two quiet instants, > 0. Long enough to span a fast turn
  /// between two pauses (BROAD's slow-rotation trials); the gyroscope's mean over the longest
  /// rest is removed first, so only its drift accumulates (well under 1° over 10 s for MEMS).
  double max_interval_s = 10.0;
  /// [1] the magnetometer shows the field's direction at a quiet instant when its averaged norm
  /// is within this fraction of the recording's median norm, in (0, 1): a disturbance (iron
  /// nearby) changes the norm as well as the direction.
  double field_norm_tolerance = 0.1;
  /// [deg] the magnetometer counts in an interval only when the angle between gravity and the
  /// field (the dip) differs by at most this at its two ends, > 0: a rotation keeps that angle,
  /// a disturbance does not.
  double max_dip_change_deg = 5.0;
  /// Fewest intervals for a verdict on the gyroscope unit, ≥ 1.
  int min_intervals = 4;
  /// [deg] least total gravity turn over the intervals for a verdict, > 0.
  double min_total_rotation_deg = 90.0;
  /// [1] the best scale must explain the accelerometer: its mean residual is at most this
  /// fraction of the mean gravity turn, in (0, 1); otherwise the check is undecided.
  double max_relative_residual = 0.4;
  /// [1] a scale within this factor of 1 is consistent, and within this factor of 180/π (or
  /// π/180) a deg/s–rad/s confusion, > 1.
  double scale_tolerance = 1.5;

  /// [s] an Allan deviation from less than this is flagged, > 0: MEMS bias instability sits at
  /// τ = 10–100 s, and a point at τ rests on ~T/τ independent clusters (IEEE 952: ≥ 10).
  double allan_min_duration_s = 600.0;
  /// [1] an Allan deviation over a range less than this fraction at rest is flagged, (0, 1].
  double allan_min_rest_fraction = 0.9;

  /// @brief Throws mova::ConfigError naming the member and the violated constraint.
  void validate() const;
};

/// @brief What check_gyroscope_unit() concluded.
enum class GyrUnitVerdict {
  kUndecided,          ///< too little rotation at quiet instants, or no scale explains it
  kConsistent,         ///< the stored rad/s agree with the accelerometer
  kRadPerSecondAsDeg,  ///< stored values ≈ π/180 too small: the file held rad/s, read as deg/s
  kDegPerSecondAsRad,  ///< stored values ≈ 180/π too large: the file held deg/s, read as rad/s
  kOtherScale,         ///< stored values off by another factor (a wrong gain, counts)
};

/// @brief Names of GyrUnitVerdict: "undecided", "consistent", "rad_s_read_as_deg_s",
/// "deg_s_read_as_rad_s", "other_scale" (core/enum_names.hpp).
inline constexpr EnumNames<GyrUnitVerdict, 5> kGyrUnitVerdictNames{
    "gyroscope-unit verdict",
    {{{GyrUnitVerdict::kUndecided, "undecided"},
      {GyrUnitVerdict::kConsistent, "consistent"},
      {GyrUnitVerdict::kRadPerSecondAsDeg, "rad_s_read_as_deg_s"},
      {GyrUnitVerdict::kDegPerSecondAsRad, "deg_s_read_as_rad_s"},
      {GyrUnitVerdict::kOtherScale, "other_scale"}}}};
[[nodiscard]] constexpr const auto& enum_names(GyrUnitVerdict) { return kGyrUnitVerdictNames; }
[[nodiscard]] inline std::string to_string(GyrUnitVerdict value) {
  return std::string(enum_name(value));
}

/// @brief Result of check_gyroscope_unit().
struct GyrUnitCheck {
  GyrUnitVerdict verdict = GyrUnitVerdict::kUndecided;
  /// [1] factor the stored gyroscope must be multiplied by so that its integrated rotation
  /// matches the gravity turn the accelerometer shows (1 when consistent; ≈ 57.3 for rad/s read
  /// as deg/s); NaN when there were too few intervals to fit it.
  double scale = 0.0;
  int intervals = 0;        ///< intervals between quiet instants used
  int field_intervals = 0;  ///< of those, the ones the magnetometer constrained too
  /// [deg] sum over the intervals of the larger of the gravity and field turns
  double total_rotation_deg = 0.0;
  double residual_deg = 0.0;           ///< [deg] mean misfit at `scale`
  double residual_unscaled_deg = 0.0;  ///< [deg] mean misfit at scale 1 (the stored values)
  std::string reason;                  ///< why the check is undecided (empty otherwise)
};

/// @brief Whether the gyroscope's unit agrees with the accelerometer (and the magnetometer) of
///        IMU `imu_index`.
///
/// At quiet instants (the averaged accelerometer norm near its median, little spread) the
/// accelerometer shows the gravity direction g_s in the sensor frame. Between two such instants
/// i < j that are at most max_interval_s apart and between which gravity turned by at least
/// min_interval_rotation_deg, the gyroscope, scaled by s and integrated (trapezoidal rates, the
/// rest bias removed), gives the rotation R_ij, which must map g_i onto g_j: g_j ≈ R_ijᵀ g_i.
/// Gravity shows only the rotation perpendicular to it; a magnetometer whose samples are all
/// finite adds the field direction m_s where it is undisturbed (its norm near the median, the
/// dip kept between i and j), which must map likewise, m_j ≈ R_ijᵀ m_i. It sees turns about the
/// vertical (a phone turned on a table), and an interval counts when gravity or the field
/// turned by min_interval_rotation_deg. The scale s minimising the mean misfit angle (over both
/// directions) is found on a logarithmic grid from 10⁻³ to 10³ and refined; its distance from 1
/// and from 180/π decides the verdict.
/// @param rec the recording; acc in m/s² and gyr in rad/s (counts give kUndecided)
/// @param options thresholds (validated)
/// @param imu_index which IMU
/// @throws mova::ConfigError for bad options, mova::Error for a missing IMU
[[nodiscard]] GyrUnitCheck check_gyroscope_unit(const Recording& rec,
                                                const PlausibilityOptions& options = {},
                                                std::size_t imu_index = 0);

/// @brief The warning for a GyrUnitCheck, or nullopt when it is consistent or undecided.
/// @param check a result of check_gyroscope_unit()
/// @param imu_label "" for a one-IMU recording, else e.g. "IMU 2: "
[[nodiscard]] std::optional<Warning> gyroscope_unit_warning(const GyrUnitCheck& check,
                                                            const std::string& imu_label = "");

/// @brief Warning "gyr_bias_large" when |bias| exceeds options.gyr_bias_max_rad_s.
/// @param bias_rad_s [rad/s] a bias estimate (e.g. the orientation filter's final one)
/// @param what what the bias is, e.g. "the orientation filter's final gyroscope bias"
/// @param options the threshold
[[nodiscard]] std::optional<Warning> check_gyroscope_bias(const Eigen::Vector3d& bias_rad_s,
                                                          const std::string& what,
                                                          const PlausibilityOptions& options = {});

/// @brief Every check a recording allows on its own, for each IMU: the gyroscope unit
///        (check_gyroscope_unit), the accelerometer norm at rest ("acc_norm_off", with the unit
///        it suggests when the norm is ≈ 1 or ≈ |g|²), and the gyroscope mean over
///        accelerometer-still stretches ("gyr_bias_large", when gravity did not turn as that
///        mean would make it). Sensors in raw counts are skipped.
/// @param rec the recording
/// @param options thresholds (validated)
/// @throws mova::ConfigError for bad options
[[nodiscard]] std::vector<Warning> check_plausibility(const Recording& rec,
                                                      const PlausibilityOptions& options = {});

/// @brief Warnings about an Allan deviation over samples [begin, end): "allan_moving" when less
///        than options.allan_min_rest_fraction of the range is at rest, "allan_short" when the
///        range lasts less than options.allan_min_duration_s.
/// @param rec the recording
/// @param begin first sample of the range
/// @param end one past the last sample
/// @param options thresholds (validated)
[[nodiscard]] std::vector<Warning> check_allan_input(const Recording& rec, Eigen::Index begin,
                                                     Eigen::Index end,
                                                     const PlausibilityOptions& options = {});

}  // namespace mova
