#pragma once
/// @file
/// @brief The per-axis sample statistics of statistics.hpp, thesis (3.10)–(3.12), in a single
///        pass over blocks of samples (long recordings read block by block).

#include <Eigen/Core>

#include "mova/core/recording.hpp"
#include "mova/core/statistics.hpp"

namespace mova {

/// @brief axis_statistics in a single pass: samples fed block by block, in constant memory.
///
/// Per axis the sums of the samples and of their squares are kept in double-double arithmetic
/// (about 106 bits, each square formed exactly with a fused multiply-add), so the mean and the
/// variance are those of exact arithmetic rounded once to double, apart from cases within
/// ~1e-30 of a rounding tie: they agree with the corrected two-pass result of axis_statistics
/// to its own rounding (≲ 1 unit in the last place). Accumulators of adjacent ranges merge.
class AxisStatisticsAccumulator {
 public:
  /// @param first_sample the index of the first sample that will be added (for the result's
  ///        begin/end and the messages)
  explicit AxisStatisticsAccumulator(Eigen::Index first_sample = 0) : begin_(first_sample) {}
  /// @brief Adds the next samples (M×3).
  /// @throws mova::InputError for a non-finite value (names the sample)
  void add(const Eigen::Ref<const Samples3>& samples);
  /// @brief Adds one sample (a row).
  void add_one(const Eigen::Vector3d& sample);
  /// @brief Appends the samples of `next`, which must start where these end.
  void merge(const AxisStatisticsAccumulator& next);
  [[nodiscard]] Eigen::Index count() const { return count_; }
  [[nodiscard]] Eigen::Index begin() const { return begin_; }
  /// @brief The statistics of the samples added (at least 2).
  /// @throws mova::InputError with fewer than two samples
  [[nodiscard]] AxisStatistics result() const;

 private:
  Eigen::Index begin_ = 0;
  Eigen::Index count_ = 0;
  // Double-double sums per axis: value = hi + lo, |lo| <= ulp(hi) / 2.
  Eigen::Array3d sum_hi_ = Eigen::Array3d::Zero(), sum_lo_ = Eigen::Array3d::Zero();
  Eigen::Array3d sq_hi_ = Eigen::Array3d::Zero(), sq_lo_ = Eigen::Array3d::Zero();
};

}  // namespace mova
