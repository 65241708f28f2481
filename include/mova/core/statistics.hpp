#pragma once
/// @file
/// @brief Per-axis sample statistics of a 3-axis sensor signal: thesis (3.10)–(3.12), and the
///        gyroscope bias as the sample mean over a stationary segment, thesis (3.30).

#include <Eigen/Core>
#include <string>

#include "mova/core/recording.hpp"

namespace mova {

/// @brief Sample statistics of samples [begin, end) of an N×3 signal, per axis.
///
/// The unit of every member is the unit of the input (squared for variances).
struct AxisStatistics {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();      ///< sample mean µ̄, thesis (3.10)
  Eigen::Vector3d variance = Eigen::Vector3d::Zero();  ///< unbiased sample variance σ̄², (3.12)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< diagonal Σ = diag(σ̄²), (3.11)
  Eigen::Vector3d std = Eigen::Vector3d::Zero();         ///< √σ̄² per axis
  Eigen::Index count = 0;                                ///< number of samples N used
  Eigen::Index begin = 0;                                ///< first sample index used
  Eigen::Index end = 0;                                  ///< one past the last sample index used

  /// @brief One line: count, mean and std per axis, e.g. for `mova stats`.
  /// @param unit unit label printed after the numbers, e.g. "rad/s"
  [[nodiscard]] std::string brief_report(const std::string& unit = "") const;
};

/// @brief Sample mean (3.10), unbiased per-axis variance (3.12) and diagonal Σ (3.11) of rows
///        [begin, end) of `samples`.
///
/// Runs on AxisStatisticsAccumulator (statistics_accumulator.hpp): the sums of the samples and
/// of their squares in double-double arithmetic, so the mean and the variance are those of
/// exact arithmetic rounded once, and a large common offset such as gravity or raw-count
/// offsets of ~32768 does not cancel digits away.
/// @param samples N×3 signal, one sample per row, any unit
/// @param begin first row (0-based), 0 ≤ begin
/// @param end one past the last row, begin + 2 ≤ end ≤ N (two samples for a variance)
/// @throws mova::InputError for an invalid range or a non-finite value (names the sample)
[[nodiscard]] AxisStatistics axis_statistics(const Eigen::Ref<const Samples3>& samples,
                                             Eigen::Index begin, Eigen::Index end);

/// @brief axis_statistics() over all rows of `samples` (N ≥ 2).
/// @param samples N×3 signal, one sample per row, any unit
[[nodiscard]] AxisStatistics axis_statistics(const Eigen::Ref<const Samples3>& samples);

/// @brief Gyroscope bias b_g as the sample mean over a stationary segment (ω = 0), thesis
///        (3.30); the variance members are Σ_g of (3.29).
///
/// The caller vouches that [begin, end) is stationary, e.g. a segment from detect_stationary().
/// @param gyr N×3 angular rate [rad/s] (or counts: the bias is then in counts)
/// @param begin first row of the stationary segment
/// @param end one past the last row of the stationary segment
[[nodiscard]] AxisStatistics gyroscope_bias(const Eigen::Ref<const Samples3>& gyr,
                                            Eigen::Index begin, Eigen::Index end);

}  // namespace mova
