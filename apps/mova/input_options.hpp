#pragma once
// Options shared by every command that reads a recording.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/io/reader.hpp"

namespace mova::cli {

struct InputOptions {
  std::filesystem::path path;
  double rate_hz = 0.0;
  std::string acc_unit;
  std::string gyr_unit;
  std::string mag_unit;
  std::vector<std::string> renames;  // "FILE_COLUMN=mova_name"
  bool allow_gaps = false;
  bool resample = false;
  /// Set by commands that do not need the accelerometer (info, stats): gravity-removed
  /// acceleration is then read as extra columns instead of being refused.
  bool accept_linear_acceleration = false;

  /// Adds the positional REC and the reading options to `command`; `--resample` unless the
  /// command always resamples.
  void add_to(CLI::App* command, bool with_allow_gaps_flag = true, bool with_resample_flag = true);
  [[nodiscard]] io::ReadOptions read_options() const;
  [[nodiscard]] Recording read() const;
};

/// Prints the reader's notes (conversions, assumptions, resampling) under a heading.
void print_notes(const Recording& rec);

/// The half-open sample range [begin, end) of the samples with from_s <= t <= to_s.
struct SampleRange {
  Eigen::Index begin = 0;
  Eigen::Index end = 0;
};
/// Throws mova::ConfigError when the range holds fewer than `min_samples` samples.
[[nodiscard]] SampleRange time_range(const Recording& rec, double from_s, double to_s,
                                     Eigen::Index min_samples);

}  // namespace mova::cli
