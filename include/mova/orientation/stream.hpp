#pragma once
/// @file
/// @brief estimate_orientation() over a recording fed block by block, for recordings too long
///        to hold in memory (docs/orientation.md, "Long recordings").

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/orientation/options.hpp"

namespace mova::orientation {

/// @brief Consecutive rows of an OrientationResult (the per-sample values).
struct OrientationRows {
  Eigen::VectorXd t_s;              ///< [s] time stamps
  Quaternions q_ns;                 ///< [w x y z]
  Samples3 gyr_bias;                ///< [rad/s]
  Samples3 orientation_std_rad;     ///< [rad]
  std::vector<std::uint8_t> flags;  ///< OrientationFlag bit sets
  [[nodiscard]] Eigen::Index size() const { return t_s.size(); }
};

/// @brief The orientation of IMU `imu_index` of a recording given block by block: the same
///        result as estimate_orientation() on the whole recording (which is this class fed one
///        block), in memory that does not grow with the recording's length.
///
///     OrientationStream s(options, imu, [&](const OrientationRows& rows) { write(rows); });
///     do { for (each block) s.survey(block); } while (!s.end_survey());
///     for (each block) s.filter(block);
///     OrientationResult summary = s.finish();
///
/// Some choices the filter makes before its first sample depend on the whole of a contiguous
/// segment: where the segments are (gaps longer than 5 median periods), whether the magnetometer
/// is a measurement at all, the clipping levels of the accelerometer and gyroscope (the longest
/// hold of the extreme, io::clipping_levels). The survey passes collect them (counts, sums,
/// extremes and runs; the median step from a count of each distinct step); usually one pass,
/// a second one when a gap longer than restart_after_gap_s turns out not to be a gap once the
/// median step is known. The initial rest is found on the samples kept from the start of each
/// segment, until the first rest is over (at most 600 s or 2^18 samples; a rest that lasts
/// longer is taken over that much; and the rest detector's window is from the rate of the kept
/// samples, which for a regular recording is the segment's rate).
///
/// The rows go to `sink` as they are estimated: online, the rows of each block during filter()
/// (rows of left-out single samples are not sent); with options.smooth, the forward pass
/// (state, covariance, gyroscope, step) goes to an unnamed temporary file in `scratch_folder`
/// (about 270 bytes per sample), the RTS backward pass reads it from the end and writes the
/// smoothed rows to a second one (about 100 bytes per sample), which finish() reads backwards
/// to send the rows in time order. Memory: a few MB besides the blocks.
///
/// The result of finish() holds the summary (init, options, warnings, segments, flag counts,
/// final bias) and no per-sample rows.
class OrientationStream {
 public:
  using RowSink = std::function<void(const OrientationRows&)>;

  /// @param options settings (validated here)
  /// @param imu_index which IMU
  /// @param sink receives the rows in time order
  /// @param scratch_folder where the temporary files of the smoother go (default: the system's
  ///        temporary folder); they have no name and vanish when closed or the process ends
  /// @throws mova::ConfigError for bad options
  OrientationStream(const OrientationOptions& options, std::size_t imu_index, RowSink sink,
                    std::filesystem::path scratch_folder = {});
  ~OrientationStream();
  OrientationStream(const OrientationStream&) = delete;
  OrientationStream& operator=(const OrientationStream&) = delete;

  /// @brief The next block of a survey pass (the blocks in time order, each pass from the first).
  /// @throws mova::InputError as estimate_orientation for the samples of the block (sample
  ///         numbers count from the recording's first)
  void survey(const Recording& block);
  /// @brief Ends a survey pass.
  /// @return true when the filter can start; false: feed the recording to survey() once more
  /// @throws mova::InputError as estimate_orientation (too few samples, no vertical at a start)
  [[nodiscard]] bool end_survey();
  /// @brief The next block of the filter pass (the same blocks as surveyed, in order).
  void filter(const Recording& block);
  /// @brief After the filter pass: sends the remaining rows (all of them when smoothing) and
  ///        returns the summary.
  /// @throws mova::InputError when the blocks filtered were not the blocks surveyed, or a
  ///         temporary file cannot be written or read
  [[nodiscard]] OrientationResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mova::orientation
