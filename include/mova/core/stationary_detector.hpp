#pragma once
/// @file
/// @brief The rest detection of stationary.hpp in a single pass over blocks of samples (long
///        recordings read block by block).

#include <Eigen/Core>
#include <memory>
#include <optional>

#include "mova/core/recording.hpp"
#include "mova/core/stationary.hpp"
#include "mova/core/statistics.hpp"

namespace mova {

/// @brief detect_stationary in a single pass: the samples fed block by block, in memory that
///        does not grow with the recording's length (a window of samples and the segment in
///        progress; the segments found, 32 bytes each, and with keep_per_sample the N moving
///        statistics).
///
/// The window and the merge gap are set in samples from `rate_hz` (detect_stationary uses the
/// whole recording's mean rate, (N−1)/(t(N−1) − t(0))); fed that rate and the number of
/// samples, the result is detect_stationary's, to the bit. With track_gyr_statistics the
/// gyroscope's statistics (thesis 3.30) over the longest segment are accumulated as well.
class StationaryDetector {
 public:
  /// @param rate_hz [Hz] finite, > 0
  /// @param use_acc, use_gyr which criteria apply (at least one); add() then takes N×3 samples
  ///        of that sensor, or 0 rows for the other
  /// @param expected_samples the recording's length when known (a window longer than the
  ///        recording is clamped to it, as in detect_stationary), else 0
  StationaryDetector(const StationaryOptions& options, double rate_hz, bool use_acc, bool use_gyr,
                     Eigen::Index expected_samples = 0, bool keep_per_sample = false,
                     bool track_gyr_statistics = false);
  ~StationaryDetector();
  StationaryDetector(StationaryDetector&&) noexcept;
  StationaryDetector& operator=(StationaryDetector&&) noexcept;

  /// @brief The next samples: M time stamps after the last ones, M×3 acc (m/s²) and gyr (rad/s).
  /// @throws mova::InputError for non-finite samples or time stamps that do not increase
  void add(const Eigen::Ref<const Eigen::VectorXd>& t_s, const Eigen::Ref<const Samples3>& acc,
           const Eigen::Ref<const Samples3>& gyr);
  /// @brief Ends the recording: the segments (rate_hz the one given), at least 2 samples.
  [[nodiscard]] StationaryResult finish();
  /// @brief After finish(), with track_gyr_statistics: the gyroscope's statistics over the
  ///        longest segment (StationaryResult::longest()), or nullopt without one.
  [[nodiscard]] const std::optional<AxisStatistics>& longest_gyr_statistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mova
