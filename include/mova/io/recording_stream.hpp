#pragma once
/// @file
/// @brief Reading a recording block by block, so that a command over a day or a week of data
///        runs in memory that does not grow with the recording's length.

#include <Eigen/Core>
#include <cstddef>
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
///
/// A CSV or CSV.gz file is read as it goes: the text is read (and inflated) on a second thread
/// in chunks of `chunk_bytes`, each parsed into samples and handed out; memory holds a few
/// chunks whatever the file's length. The header and the first chunk decide what the whole
/// file needs to decide (documented in docs/file-formats.md, Reading in blocks): a unit inferred
/// from the median norm, the unit of a time column without one, the median period against
/// which gaps are told (ReadOptions::max_gap_periods), Recording::nominal_rate_hz and the
/// resampling rate without ReadOptions::rate_hz (the first chunk's median rate rounded to
/// 1 Hz), the extra columns dropped for holding no numbers. On a regular recording this gives
/// the samples read_recording gives, exactly (and a resampled recording to ~1e-12). Time order
/// and gaps are checked across chunks; ReadOptions::from_s / to_s crop as read;
/// ReadOptions::resample interpolates onto t0 + k / fs as it goes. A block never spans two
/// chunks, so a block may hold fewer than `block_samples` samples before the last.
///
/// What cannot stream is read whole and handed out in blocks: export folders (phyphox, Sensor
/// Logger: their sensor files are merged onto one time base) and CSV files whose first chunk
/// has sensors on lines of their own (multi-rate, merged likewise); a later chunk with empty
/// sensor cells is an InputError naming the line.
class RecordingStream {
 public:
  /// @param path file or folder, as read_recording
  /// @param options as read_recording
  /// @param block_samples > 0, the most samples a block holds
  /// @param chunk_bytes > 0, the text parsed at a time (a CSV file): the first chunk decides
  ///        the layout (see above); a line longer than a chunk is read whole
  /// @throws mova::InputError / mova::ConfigError as read_recording, for what the header or the
  ///         first block shows
  explicit RecordingStream(const std::filesystem::path& path, const ReadOptions& options = {},
                           Eigen::Index block_samples = Eigen::Index{1} << 16,
                           std::size_t chunk_bytes = std::size_t{4} << 20);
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
