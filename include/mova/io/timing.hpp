#pragma once
/// @file
/// @brief Time-stamp and quality analysis of a recording, and resampling onto a regular grid.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "mova/core/recording.hpp"

namespace mova::io {

/// @brief Thresholds of analyse_timing.
struct TimingOptions {
  double regular_tolerance = 0.05;     ///< [fraction of the median period] |dt − median| allowed
                                       ///< for "regular", in (0, 1)
  double gap_periods = 5.0;            ///< [median periods] a step longer than this is a gap, > 1
  std::size_t saturation_min_run = 3;  ///< [samples] consecutive identical extreme samples that
                                       ///< flag saturation, >= 2

  /// @brief Throws mova::ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief A step in the time stamps longer than TimingOptions::gap_periods median periods.
struct TimeGap {
  Eigen::Index sample = 0;  ///< index of the first sample after the gap
  double duration_s = 0.0;  ///< [s] t(sample) − t(sample − 1)
};

/// @brief A run of identical samples at a channel's extreme value (probably clipped).
struct SaturationRun {
  std::size_t imu = 0;            ///< sensor index in Recording::imus
  std::string channel;            ///< "acc_x", "gyr_z", "mag_y", ...
  Eigen::Index first_sample = 0;  ///< index of the first sample of the run
  Eigen::Index length = 0;        ///< [samples]
  double value = 0.0;             ///< the repeated value, in the stored unit
};

/// @brief Time-stamp statistics and warnings about a recording.
struct TimingReport {
  Eigen::Index samples = 0;               ///< number of samples
  double median_dt_s = 0.0;               ///< [s] median time step
  double min_dt_s = 0.0;                  ///< [s] shortest step
  double max_dt_s = 0.0;                  ///< [s] longest step
  double median_rate_hz = 0.0;            ///< [Hz] 1 / median_dt_s
  bool regular = false;                   ///< every step within regular_tolerance of the median
  std::vector<TimeGap> gaps;              ///< steps longer than gap_periods median periods
  std::vector<SaturationRun> saturation;  ///< warnings: possibly clipped samples

  /// @brief A few lines for a terminal: rate, regularity, gaps, saturation.
  [[nodiscard]] std::string brief_report() const;
};

/// @brief Analyse the time stamps (and saturation) of a recording.
/// @param recording at least two samples
/// @param options thresholds
/// @throws mova::InputError for non-finite, repeated or decreasing time stamps (with the sample)
[[nodiscard]] TimingReport analyse_timing(const Recording& recording,
                                          const TimingOptions& options = {});

/// @brief The median rate of the time stamps rounded to a whole Hz (at least 1 Hz).
/// @param recording at least two samples
/// @return [Hz]
[[nodiscard]] double default_resample_rate_hz(const Recording& recording);

/// @brief Linear interpolation of every IMU channel and extra column onto t0 + k / rate_hz,
///        k = 0, 1, … while inside the recording (numpy.interp semantics; NaN in an extra
///        column stays NaN next to it). Sets `resampled`, `nominal_rate_hz` and a note.
/// @param recording strictly increasing time stamps, at least two samples
/// @param rate_hz [Hz] the new rate, finite and > 0
[[nodiscard]] Recording resample(const Recording& recording, double rate_hz);

}  // namespace mova::io
