// Phone-app exports: one CSV per sensor, each with its own time stamps, merged onto the
// accelerometer's. Each file is read by the CSV reader after its columns are renamed to mova's
// names, so that every check of read_csv applies to them too.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/timing.hpp"
#include "text_table.hpp"

namespace mova::io {

namespace {

// The sensor of a file: kAcc, kGyr or kMag.
using Sensor = detail::ColumnKind;

struct SensorFile {
  Sensor sensor;
  std::filesystem::path path;
  Recording recording;
};

const Samples3& channel(const Recording& recording, Sensor sensor) {
  const ImuSamples& imu = recording.imu(0);
  return sensor == Sensor::kAcc ? imu.acc : sensor == Sensor::kGyr ? imu.gyr : imu.mag;
}

// phyphox writes e.g. "Acceleration x (m/s^2)", "Gyroscope y (rad/s)", "Magnetic field z (µT)",
// "Time (s)"; older versions "X (m/s^2)". The axis is the word before the unit in parentheses.
std::map<std::string, std::string> phyphox_names(const std::vector<std::string>& names,
                                                 Sensor sensor) {
  std::map<std::string, std::string> rename;
  for (const std::string& name : names) {
    const std::string lower = detail::to_lower(name);
    const std::size_t open = lower.find('(');
    if (open == std::string::npos) continue;
    const std::string unit = lower.substr(open + 1, lower.find(')', open) - open - 1);
    std::string words = lower.substr(0, open);
    while (!words.empty() && words.back() == ' ') words.pop_back();
    if (words == "time" && unit == "s") {
      rename[name] = "t_s";
      continue;
    }
    if (words.empty() || words.find("absolute") != std::string::npos) continue;
    const char axis = words.back();
    if ((axis != 'x' && axis != 'y' && axis != 'z') ||
        (words.size() > 1 && words[words.size() - 2] != ' ')) {
      continue;
    }
    std::string suffix;
    if (unit == "m/s^2" || unit == "m/s²") suffix = "m_s2";
    if (unit == "rad/s") suffix = "rad_s";
    if (unit == "deg/s" || unit == "°/s") suffix = "deg_s";
    if (unit == "µt" || unit == "μt" || unit == "ut") suffix = "uT";
    if (suffix.empty()) continue;  // an unknown unit stays an extra column
    rename[name] = std::string(detail::sensor_word(sensor)) + "_" + axis + "_" + suffix;
  }
  return rename;
}

// Sensor Logger writes "time" (ns since the epoch), "seconds_elapsed" (s since the start of the
// recording, common to all its files) and the axes as "z", "y", "x".
std::map<std::string, std::string> sensor_logger_names(Sensor sensor) {
  const std::string unit = sensor == Sensor::kAcc   ? "m_s2"
                           : sensor == Sensor::kGyr ? "rad_s"
                                                    : "uT";
  std::map<std::string, std::string> rename{{"seconds_elapsed", "t_s"}};
  for (const char axis : {'x', 'y', 'z'}) {
    rename[std::string(1, axis)] =
        std::string(detail::sensor_word(sensor)) + "_" + axis + "_" + unit;
  }
  return rename;
}

SensorFile read_sensor_file(const std::filesystem::path& path, Sensor sensor, bool phyphox,
                            const ReadOptions& options) {
  const detail::LoadedText loaded = detail::load_text(path, options.max_decompressed_bytes);
  detail::Table header = detail::read_header(loaded.text, path.string(), options.delimiter);
  const std::int64_t header_line = header.header_line;
  ReadOptions file_options = options;
  file_options.delimiter = header.delimiter;
  // The app's names first; the user's renames (--column) win over them.
  file_options.rename = phyphox ? phyphox_names(header.names, sensor) : sensor_logger_names(sensor);
  for (const auto& [from, to] : options.rename) {
    const std::string key = detail::to_lower(detail::trim_field(from));
    std::erase_if(file_options.rename,
                  [&](const auto& entry) { return detail::to_lower(entry.first) == key; });
    file_options.rename[from] = to;
  }
  Recording recording = detail::read_csv_table(loaded.text, std::move(header),
                                               loaded.gzip ? "csv.gz" : "csv", file_options);
  if (recording.imus.empty() || channel(recording, sensor).rows() == 0) {
    const std::string word(detail::sensor_word(sensor));
    throw InputError("no " + word + " x, y, z columns found",
                     Location{path.string(), header_line, {}, {}, {}},
                     (phyphox ? std::string("export the raw sensor data from phyphox as CSV "
                                            "(columns like \"Time (s)\", \"Acceleration x "
                                            "(m/s^2)\")")
                              : std::string("export from Sensor Logger as CSV (columns time, "
                                            "seconds_elapsed, z, y, x)")) +
                         ", or rename the file's columns to " + word +
                         "_x_<unit>, … (ReadOptions::rename)");
  }
  return SensorFile{sensor, path, std::move(recording)};
}

// Put every sensor onto the first file's time stamps (the accelerometer's when there is one);
// io::merge_streams keeps each file's own time stamps and never interpolates across a gap.
Recording merge(std::vector<SensorFile> files, const std::filesystem::path& folder,
                const std::string& format, std::vector<std::string> notes,
                const ReadOptions& options) {
  std::vector<Recording> parts;
  for (SensorFile& file : files) {
    // Only the file's own sensor: a --column rename cannot smuggle in a second one.
    ImuSamples& imu = file.recording.imus[0];
    if (file.sensor != Sensor::kAcc) imu.acc.resize(0, 3);
    if (file.sensor != Sensor::kGyr) imu.gyr.resize(0, 3);
    if (file.sensor != Sensor::kMag) imu.mag.resize(0, 3);
    parts.push_back(std::move(file.recording));
  }
  Recording out = merge_streams(parts, options.max_gap_periods);
  out.provenance.source = folder.string();
  out.provenance.format = format;
  notes.insert(notes.end(), out.provenance.notes.begin(), out.provenance.notes.end());
  out.provenance.notes = std::move(notes);
  return out;
}

std::optional<std::filesystem::path> find_file(const std::filesystem::path& folder,
                                               std::string_view name) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() &&
        detail::to_lower(entry.path().filename().string()) == detail::to_lower(name)) {
      return entry.path();
    }
  }
  return std::nullopt;
}

void require_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec)) {
    throw InputError("not a folder", Location{folder.string(), {}, {}, {}, {}},
                     "give the folder of the unzipped export");
  }
}

Recording phyphox_export(const std::filesystem::path& folder, const ReadOptions& options) {
  require_folder(folder);
  std::vector<SensorFile> files;
  const std::array<std::pair<std::string_view, Sensor>, 3> names{
      {{"Accelerometer.csv", Sensor::kAcc},
       {"Gyroscope.csv", Sensor::kGyr},
       {"Magnetometer.csv", Sensor::kMag}}};
  for (const auto& [name, sensor] : names) {
    if (const auto path = find_file(folder, name)) {
      files.push_back(read_sensor_file(*path, sensor, true, options));
    }
  }
  if (files.empty()) {
    throw InputError("no Accelerometer.csv, Gyroscope.csv or Magnetometer.csv in the folder",
                     Location{folder.string(), {}, {}, {}, {}},
                     "export the experiment's data from phyphox as CSV and unzip it; "
                     "\"Acceleration with g\" writes Accelerometer.csv");
  }
  std::vector<std::string> notes{
      "phyphox export: Accelerometer.csv is the acceleration with g (specific force), in m/s²"};
  if (find_file(folder, "Linear Acceleration.csv")) {
    notes.emplace_back("Linear Acceleration.csv (gravity removed) not used");
  }
  return merge(std::move(files), folder, "phyphox", std::move(notes), options);
}

Recording sensor_logger_export(const std::filesystem::path& folder, const ReadOptions& options) {
  require_folder(folder);
  std::vector<SensorFile> files;
  std::vector<std::string> notes;
  if (const auto total = find_file(folder, "TotalAcceleration.csv")) {
    files.push_back(read_sensor_file(*total, Sensor::kAcc, false, options));
    notes.emplace_back(
        "Sensor Logger export: TotalAcceleration.csv (including gravity) is the specific force, "
        "in m/s²; Accelerometer.csv (gravity removed) is not used");
  } else if (find_file(folder, "Accelerometer.csv")) {
    throw InputError(
        "Accelerometer.csv of Sensor Logger has gravity removed and "
        "TotalAcceleration.csv is missing",
        Location{folder.string(), {}, {}, {}, {}},
        "enable 'Total Acceleration' in Sensor Logger and record again; "
        "orientation and calibration need the acceleration including gravity");
  }
  for (const auto& [name, sensor] :
       {std::pair<std::string_view, Sensor>{"Gyroscope.csv", Sensor::kGyr},
        std::pair<std::string_view, Sensor>{"Magnetometer.csv", Sensor::kMag}}) {
    if (const auto path = find_file(folder, name)) {
      files.push_back(read_sensor_file(*path, sensor, false, options));
    }
  }
  if (files.empty()) {
    throw InputError("no TotalAcceleration.csv, Gyroscope.csv or Magnetometer.csv in the folder",
                     Location{folder.string(), {}, {}, {}, {}},
                     "export the recording from Sensor Logger as CSV and unzip it");
  }
  notes.emplace_back(
      "time stamps are Sensor Logger's seconds_elapsed (s since the start of the "
      "recording); the epoch clock 'time' [ns] is not used");
  return merge(std::move(files), folder, "sensor-logger", std::move(notes), options);
}

Recording read_by_format(const std::filesystem::path& path, const ReadOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    if (find_file(path, "TotalAcceleration.csv")) return sensor_logger_export(path, options);
    for (const std::string_view name : {"Accelerometer.csv", "Gyroscope.csv", "Magnetometer.csv"}) {
      if (const auto file = find_file(path, name)) {
        // The header is all that tells the two apps apart: read the start of the file only.
        const detail::Table header =
            detail::read_header(detail::load_head(*file, 1 << 16), file->string(), '\0');
        const bool logger = std::any_of(
            header.names.begin(), header.names.end(),
            [](const std::string& n) { return detail::to_lower(n) == "seconds_elapsed"; });
        return logger ? sensor_logger_export(path, options) : phyphox_export(path, options);
      }
    }
    throw InputError("the folder is not a phyphox or Sensor Logger export",
                     Location{path.string(), {}, {}, {}, {}},
                     "give a .csv/.csv.gz file, or the unzipped export folder (with "
                     "Accelerometer.csv / TotalAcceleration.csv, Gyroscope.csv, Magnetometer.csv)");
  }
  const std::string name = detail::to_lower(path.filename().string());
  auto ends_with = [&](std::string_view suffix) {
    return name.size() >= suffix.size() &&
           name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with(".csv") || ends_with(".csv.gz") || ends_with(".txt") || ends_with(".txt.gz")) {
    return detail::read_csv_file(path, options);
  }
  if (ends_with(".zip")) {
    throw InputError("zip archives are not read directly", Location{path.string(), {}, {}, {}, {}},
                     "unzip the export and give the folder");
  }
  throw InputError(
      "unknown recording format", Location{path.string(), {}, {}, {}, {}},
      "give a .csv or .csv.gz file (rename a comma-separated text file to .csv), or an "
      "unzipped phyphox / Sensor Logger export folder");
}

}  // namespace

Recording read_phyphox(const std::filesystem::path& folder, const ReadOptions& options) {
  options.validate();
  return phyphox_export(folder, options);
}

Recording read_sensor_logger(const std::filesystem::path& folder, const ReadOptions& options) {
  options.validate();
  return sensor_logger_export(folder, options);
}

Recording read_recording(const std::filesystem::path& path, const ReadOptions& options) {
  options.validate();
  // A time range is applied before the gaps are checked: a gap outside it does not matter.
  const bool cropped = std::isfinite(options.from_s) || std::isfinite(options.to_s);
  ReadOptions lenient = options;
  lenient.allow_gaps = options.allow_gaps || cropped;
  Recording recording = read_by_format(path, lenient);
  if (cropped) {
    recording = crop(recording, options.from_s, options.to_s);
    if (!options.allow_gaps) require_no_gaps(recording, options.max_gap_periods);
  }
  if (!options.resample) return recording;
  // A stated rate is the target; without one, the median rate rounded to a whole Hz.
  const double rate_hz =
      options.rate_hz > 0.0 ? options.rate_hz : default_resample_rate_hz(recording);
  return resample(recording, rate_hz);
}

}  // namespace mova::io
