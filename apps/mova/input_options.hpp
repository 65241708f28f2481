#pragma once
// Options shared by every command that reads a recording.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <limits>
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
  double from_s = -std::numeric_limits<double>::infinity();
  double to_s = std::numeric_limits<double>::infinity();
  io::ReadOptions limits;  // only max_decompressed_bytes and max_cell_bytes are set from flags
  /// Set by commands that do not need the accelerometer (info, stats): gravity-removed
  /// acceleration is then read as extra columns instead of being refused.
  bool accept_linear_acceleration = false;

  /// Adds the positional REC and the reading options to `command`; `--resample` unless the
  /// command always resamples.
  void add_to(CLI::App* command, bool with_allow_gaps_flag = true, bool with_resample_flag = true);
  [[nodiscard]] io::ReadOptions read_options() const;
  /// What a command does with the magnetometer.
  enum class Mag {
    kUse,           ///< its gaps cost samples like any sensor's
    kLeaveOut,      ///< dropped first: the command does not use it, so its gaps cost nothing
    kUnlessGapped,  ///< used when it has no gap, else dropped (noted): it helps, is not needed
  };
  /// The recording, cropped to --from/--to. Samples in which a sensor has a gap of its own
  /// (accepted with --allow-gaps) are left out, so that every sensor value is finite and the
  /// recording is the contiguous segments between its time gaps.
  [[nodiscard]] Recording read(Mag mag = Mag::kUse) const;
};

/// Prints the reader's notes (conversions, assumptions, resampling) under a heading.
void print_notes(const Recording& rec);

}  // namespace mova::cli
