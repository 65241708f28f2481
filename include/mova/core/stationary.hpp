#pragma once
/// @file
/// @brief Detection of stationary segments (sensor at rest) from the moving variance of the
///        accelerometer and gyroscope norms (docs/conventions.md, Rest detection).
///
/// A sample is at rest when, over a centred window, the standard deviation of |gyr| and the
/// spread of the accelerometer vector (√ of the summed per-axis variances) stay below
/// thresholds, and the mean |gyr| stays small (which catches a constant-rate rotation that
/// leaves |gyr| steady). Runs of such samples separated by short gaps are merged,
/// and runs shorter than `min_duration_s` are dropped. Because the window is centred, a
/// detected segment starts and ends about half a window inside the true rest period.
///
/// The thresholds are in SI units and the data must be too: the Recording overload refuses raw
/// counts (calibrate first, Paper I); the array overload trusts the caller.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/core/statistics.hpp"

namespace mova {

/// @brief Options of detect_stationary().
struct StationaryOptions {
  /// [s] length of the centred moving window, > 0. 0.5 s spans several cycles of hand tremor
  /// and physiological sway (4–12 Hz) yet shortens each rest period by only ~0.25 s per end.
  double window_s = 0.5;
  /// [rad/s] max moving std of |gyr|, > 0. Typical MEMS gyroscope noise is 0.003–0.006 rad/s
  /// per sample at 100–300 Hz (imu_tk Xsens: 0.0056); hand-held motion gives ≥ 0.1.
  double gyr_norm_std_max_rad_s = 0.02;
  /// [rad/s] max moving mean of |gyr|, > 0 (infinity disables). Above any MEMS bias
  /// (≲ 0.1 rad/s uncalibrated), below a deliberate slow rotation; needed because a steady
  /// rotation has a steady |gyr|.
  double gyr_norm_mean_max_rad_s = 0.2;
  /// [m/s²] max moving spread of the accelerometer vector, √(σ²_x + σ²_y + σ²_z), > 0. Low-cost
  /// IMU and phone accelerometers show 0.01–0.06 m/s² of noise per axis (imu_tk Xsens 0.008;
  /// BROAD's spread at rest is 0.09–0.11), hand-held motion and re-orientation give ≥ 0.3.
  /// The spread of the vector rather than of |acc| is used because a slow rotation by hand
  /// turns gravity without changing |acc|, which matters when there is no gyroscope.
  double acc_std_max_m_s2 = 0.2;
  /// [s] minimum duration of a segment, > 0; shorter runs are dropped.
  double min_duration_s = 1.0;
  /// [s] a disturbance of at most this length does not split a rest period, ≥ 0. A glitch of
  /// d seconds lifts the moving std over d + window_s, so two runs are merged when the gap
  /// between them minus the window spread is at most max_gap_s. 0.1 s covers a single spike
  /// or a dropped packet but not a real movement between two poses.
  double max_gap_s = 0.1;

  /// @brief Throws mova::ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief One stationary segment: samples [begin, end).
struct StationarySegment {
  Eigen::Index begin = 0;  ///< first sample index at rest
  Eigen::Index end = 0;    ///< one past the last sample index at rest
  double begin_s = 0.0;    ///< [s] time stamp of sample `begin`
  double end_s = 0.0;      ///< [s] time stamp of sample `end - 1`
  /// @brief [s] end_s - begin_s.
  [[nodiscard]] double duration_s() const { return end_s - begin_s; }
  /// @brief Number of samples, end - begin.
  [[nodiscard]] Eigen::Index count() const { return end - begin; }
};

/// @brief Result of detect_stationary().
struct StationaryResult {
  std::vector<StationarySegment> segments;  ///< in time order, non-overlapping
  Eigen::VectorXd gyr_norm_std;  ///< [rad/s] N moving std of |gyr| (empty without gyroscope)
  Eigen::VectorXd acc_std;       ///< [m/s²] N moving spread of the acc vector (empty without acc)
  Eigen::Index window_samples = 0;  ///< window length used, in samples (odd)
  double rate_hz = 0.0;             ///< [Hz] sample rate used to turn seconds into samples
  bool used_acc = false;            ///< accelerometer criterion applied
  bool used_gyr = false;            ///< gyroscope criteria applied

  /// @brief Total duration of the segments [s].
  [[nodiscard]] double stationary_duration_s() const;
  /// @brief The longest segment, or nullopt when none was found.
  [[nodiscard]] std::optional<StationarySegment> longest() const;
  /// @brief Multi-line summary (one line per segment), e.g. for `mova info`.
  [[nodiscard]] std::string brief_report() const;
};

/// @brief Stationary segments of IMU `imu_index` of a recording.
///
/// Uses the accelerometer and the gyroscope when present; one of them suffices (phones without
/// a gyroscope). The rate is derived from the time stamps, as in the array overload.
/// @param rec the recording; acc in m/s², gyr in rad/s (counts are refused)
/// @param options detector settings (validated)
/// @param imu_index which IMU of a two-IMU recording
/// @throws mova::InputError for raw counts, no acc and no gyr, non-finite values or fewer than
///         2 samples; mova::ConfigError for bad options
[[nodiscard]] StationaryResult detect_stationary(const Recording& rec,
                                                 const StationaryOptions& options = {},
                                                 std::size_t imu_index = 0);

/// @brief Stationary segments from arrays.
/// @param t_s N time stamps [s], strictly increasing; the rate is (N-1)/(t_s(N-1)-t_s(0))
/// @param acc N×3 specific force [m/s²], or 0 rows when absent
/// @param gyr N×3 angular rate [rad/s], or 0 rows when absent
/// @param options detector settings (validated)
[[nodiscard]] StationaryResult detect_stationary(const Eigen::VectorXd& t_s,
                                                 const Eigen::Ref<const Samples3>& acc,
                                                 const Eigen::Ref<const Samples3>& gyr,
                                                 const StationaryOptions& options = {});

/// @brief Centred moving (unbiased) standard deviation of a signal, O(N).
///
/// Near the ends the window is truncated to the available samples. The running update is
/// Welford's add/remove form (no large running sums to cancel), re-seeded exactly every few
/// thousand samples so rounding cannot drift over long recordings.
/// @param x N samples, any unit
/// @param window_samples window length in samples, odd, ≥ 3
/// @return N moving standard deviations, same unit as x
[[nodiscard]] Eigen::VectorXd moving_std(const Eigen::Ref<const Eigen::VectorXd>& x,
                                         Eigen::Index window_samples);

/// @brief Gyroscope bias, thesis (3.30), over the longest stationary segment of a recording.
/// @param rec recording with a gyroscope in rad/s
/// @param options detector settings
/// @param imu_index which IMU
/// @return the bias statistics, or nullopt when no stationary segment was found
[[nodiscard]] std::optional<AxisStatistics> estimate_gyroscope_bias(
    const Recording& rec, const StationaryOptions& options = {}, std::size_t imu_index = 0);

}  // namespace mova
