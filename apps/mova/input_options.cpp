#include "input_options.hpp"

#include <algorithm>
#include <iostream>
#include <limits>

#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"
#include "report.hpp"

namespace mova::cli {

void InputOptions::add_to(CLI::App* command, bool with_allow_gaps_flag, bool with_resample_flag) {
  command
      ->add_option("REC", path,
                   "recording: .csv or .csv.gz with a header row, or a phyphox / Sensor Logger "
                   "export folder")
      ->required();
  command
      ->add_option("--rate", rate_hz,
                   "[Hz] sample rate of a file without a time column; with resampling, the "
                   "rate of the regular grid")
      ->check(positive_number());
  command->add_option("--acc-unit", acc_unit,
                      "unit of the accelerometer columns (overrides "
                      "the header): m_s2, g, counts");
  command->add_option("--gyr-unit", gyr_unit,
                      "unit of the gyroscope columns: rad_s, deg_s, counts");
  command->add_option("--mag-unit", mag_unit,
                      "unit of the magnetometer columns: uT, nT, gauss, au");
  command->add_option("--column", renames,
                      "rename a file column before recognition, FILE_NAME=mova_name "
                      "(e.g. --column AccX=acc_x_g); repeatable");
  command
      ->add_option("--from", from_s,
                   "[s] crop: keep the samples from this time on (t as read, from 0 for epoch "
                   "clocks), before gaps are checked")
      ->check(finite_number());
  command->add_option("--to", to_s, "[s] crop: keep the samples up to this time")
      ->check(finite_number());
  command->add_option("--max-decompressed-bytes", limits.max_decompressed_bytes,
                      "the most a .gz file may inflate to (default 2 GiB = 2147483648)");
  command->add_option("--max-cell-bytes", limits.max_cell_bytes,
                      "the longest cell of a data line (default 1 MiB = 1048576)");
  if (with_resample_flag) {
    command->add_flag("--resample", resample,
                      "interpolate linearly onto a regular grid t0 + k/fs, fs = --rate or the "
                      "median rate rounded to 1 Hz");
  }
  if (with_allow_gaps_flag) {
    command->add_flag("--allow-gaps", allow_gaps,
                      "accept gaps (steps longer than 5 sample periods) in any sensor instead of "
                      "refusing the file: the contiguous segments between them are processed, "
                      "and samples in a gap of any sensor give no result");
  }
}

io::ReadOptions InputOptions::read_options() const {
  io::ReadOptions options;
  options.rate_hz = rate_hz;
  options.acc_unit = acc_unit;
  options.gyr_unit = gyr_unit;
  options.mag_unit = mag_unit;
  options.allow_gaps = allow_gaps;
  options.resample = resample;
  options.from_s = from_s;
  options.to_s = to_s;
  options.max_decompressed_bytes = limits.max_decompressed_bytes;
  options.max_cell_bytes = limits.max_cell_bytes;
  options.accept_linear_acceleration = accept_linear_acceleration;
  for (const auto& rename : renames) {
    const auto eq = rename.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == rename.size()) {
      throw ConfigError("--column '" + rename +
                        "' is not of the form FILE_NAME=mova_name. Fix: e.g. --column "
                        "AccX=acc_x_g");
    }
    options.rename[rename.substr(0, eq)] = rename.substr(eq + 1);
  }
  return options;
}

Recording InputOptions::read(Mag mag) const {
  Recording rec = io::read_recording(path, read_options());
  const bool gapped = std::any_of(rec.imus.begin(), rec.imus.end(), [](const ImuSamples& imu) {
    return imu.has_mag() && !imu.mag.allFinite();
  });
  if (mag == Mag::kLeaveOut || (mag == Mag::kUnlessGapped && gapped)) {
    for (ImuSamples& imu : rec.imus) imu.mag.resize(0, 3);
    std::erase_if(rec.streams, [](const SensorStream& s) { return s.sensor == "mag"; });
    if (mag == Mag::kUnlessGapped) {
      rec.provenance.notes.push_back(
          "the magnetometer has gaps of its own: left out, so that the other sensors keep their "
          "samples inside them (this command needs it only for the heading)");
    }
  }
  // A complete recording is returned as it is: drop_incomplete_samples() would return a copy
  // (a second 80 bytes per sample of a long recording).
  const bool complete = std::all_of(rec.imus.begin(), rec.imus.end(), [](const ImuSamples& imu) {
    return imu.acc.allFinite() && imu.gyr.allFinite() && imu.mag.allFinite();
  });
  if (complete) return rec;
  return io::drop_incomplete_samples(rec);
}

void print_notes(const Recording& rec) {
  if (rec.provenance.notes.empty()) return;
  std::cout << "  notes:\n";
  for (const auto& note : rec.provenance.notes) {
    std::cout << "    - " << with_cli_flags(note) << "\n";
  }
}

}  // namespace mova::cli
