#include "input_options.hpp"

#include <algorithm>
#include <iostream>
#include <limits>

#include "mova/core/error.hpp"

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
      ->check(CLI::PositiveNumber);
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
  if (with_resample_flag) {
    command->add_flag("--resample", resample,
                      "interpolate linearly onto a regular grid t0 + k/fs, fs = --rate or the "
                      "median rate rounded to 1 Hz");
  }
  if (with_allow_gaps_flag) {
    command->add_flag("--allow-gaps", allow_gaps,
                      "accept gaps longer than 5 sample periods instead of refusing the file");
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

Recording InputOptions::read() const { return io::read_recording(path, read_options()); }

void print_notes(const Recording& rec) {
  if (rec.provenance.notes.empty()) return;
  std::cout << "  notes:\n";
  for (const auto& note : rec.provenance.notes) std::cout << "    - " << note << "\n";
}

SampleRange time_range(const Recording& rec, double from_s, double to_s, Eigen::Index min_samples) {
  const double* first = rec.t_s.data();
  const double* last = first + rec.size();
  SampleRange range{std::lower_bound(first, last, from_s) - first,
                    std::upper_bound(first, last, to_s) - first};
  if (range.end - range.begin < min_samples) {
    throw ConfigError(
        "the time range [" + std::to_string(from_s) + ", " + std::to_string(to_s) + "] s holds " +
        std::to_string(std::max<Eigen::Index>(range.end - range.begin, 0)) + " samples, at least " +
        std::to_string(min_samples) + " are needed; the recording spans " +
        std::to_string(rec.t_s(0)) + " to " + std::to_string(rec.t_s(rec.size() - 1)) +
        " s. Fix: choose --from/--to inside the recording");
  }
  return range;
}

}  // namespace mova::cli
