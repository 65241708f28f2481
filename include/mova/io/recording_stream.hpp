#pragma once
/// @file
/// @brief Reading a recording block by block, so that a command over a day or a week of data
///        runs in memory that does not grow with the recording's length.

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/io/reader.hpp"

namespace mova::io {

/// @brief Reads a recording as consecutive blocks of at most `block_samples` samples.
///
/// Every block is a complete Recording: the same IMUs, sensors, units and extra columns in
/// every block, time stamps strictly increasing within and across blocks (on the clock
/// read_recording gives: from 0 for epoch-based clocks), the provenance's source and format.
/// The options mean what they mean for read_recording; checks that need the samples (time
/// order, gaps, non-numeric cells) are made as each block is read and throw mova::InputError
/// naming the file and line, so a consumer may have processed earlier blocks already (it
/// writes its outputs to temporary files and commits them only at the end).
class RecordingStream {
 public:
  /// @param path file or folder, as read_recording
  /// @param options as read_recording
  /// @param block_samples > 0, the most samples a block holds
  /// @throws mova::InputError / mova::ConfigError as read_recording, for what the header or the
  ///         first block shows
  explicit RecordingStream(const std::filesystem::path& path, const ReadOptions& options = {},
                           Eigen::Index block_samples = Eigen::Index{1} << 16);
  ~RecordingStream();
  RecordingStream(RecordingStream&&) noexcept;
  RecordingStream& operator=(RecordingStream&&) noexcept;

  /// @brief The next block into `block` (its previous content replaced).
  /// @return false, leaving `block` empty, when the recording has no more samples
  bool next(Recording& block);

  /// @brief Samples handed out so far (the index of the next block's first sample).
  [[nodiscard]] Eigen::Index samples_read() const;

  /// @brief The reader's notes (conversions, assumptions, gaps accepted), complete once next()
  ///        has returned false; a block's own provenance holds those known when it was read.
  [[nodiscard]] const std::vector<std::string>& notes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mova::io
