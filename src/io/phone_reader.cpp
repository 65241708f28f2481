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
    if (unit == "g") suffix = "g";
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

// How a per-sensor file's columns are named before the CSV reader recognises them.
enum class FileNames {
  kPhyphox,       // phyphox_names
  kSensorLogger,  // sensor_logger_names: x, y, z in the sensor's SI unit
  kOwnLayout,     // the CSV reader's own layouts (the file name tells the sensor and unit)
};

SensorFile read_sensor_file(const std::filesystem::path& path, Sensor sensor, FileNames names,
                            const ReadOptions& options) {
  const bool phyphox = names == FileNames::kPhyphox;
  const detail::LoadedText loaded = detail::load_text(path, options.max_decompressed_bytes);
  detail::Table header = detail::read_header(loaded.text, path.string(), options.delimiter);
  const std::int64_t header_line = header.header_line;
  ReadOptions file_options = options;
  file_options.delimiter = header.delimiter;
  // The app's names first; the user's renames (--column) win over them.
  file_options.rename = phyphox                             ? phyphox_names(header.names, sensor)
                        : names == FileNames::kSensorLogger ? sensor_logger_names(sensor)
                                                            : std::map<std::string, std::string>{};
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
    throw InputError(
        "no " + word + " x, y, z columns found", Location{path.string(), header_line, {}, {}, {}},
        (phyphox ? std::string("export the raw sensor data from phyphox as CSV "
                               "(columns like \"Time (s)\", \"Acceleration x "
                               "(m/s^2)\")")
                 : std::string("export from Sensor Logger as CSV (columns time, "
                               "seconds_elapsed, z, y, x)")) +
            ", or rename the file's columns to " + word + "_x_<unit>, … (ReadOptions::rename)");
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
      files.push_back(read_sensor_file(*path, sensor, FileNames::kPhyphox, options));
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

// Sensor Logger's sign of acceleration and gravity: Android's (the specific force; gravity +z
// when lying screen up), or iOS' opposite one unless "Standardise Units & Frames" was on
// (awesome-sensor-logger, CROSSPLATFORM.md and COORDINATES.md). Told by Metadata.csv's
// `platform` and `standardisation`; nullopt without it.
struct LoggerPlatform {
  double sign = 1.0;  // multiplies Accelerometer + Gravity to give the specific force
  std::string words;  // for the notes
};

std::optional<LoggerPlatform> sensor_logger_platform(const std::filesystem::path& folder) {
  const auto path = find_file(folder, "Metadata.csv");
  if (!path) return std::nullopt;
  const std::string text = detail::load_head(*path, 1 << 16);
  const detail::Table header = detail::read_header(text, path->string(), ',');
  // The one data line, split as a header is (names are trimmed and unquoted).
  std::size_t second = text.find('\n');
  if (second == std::string::npos) return std::nullopt;
  const std::string rest = text.substr(second + 1);
  if (rest.find_first_not_of(" \t\r\n") == std::string::npos) return std::nullopt;
  const detail::Table values = detail::read_header(rest, path->string(), ',');
  std::string platform;
  std::string standardised;
  for (std::size_t c = 0; c < header.names.size() && c < values.names.size(); ++c) {
    const std::string name = detail::to_lower(header.names[c]);
    if (name == "platform") platform = detail::to_lower(values.names[c]);
    if (name == "standardisation") standardised = detail::to_lower(values.names[c]);
  }
  if (platform == "android") return LoggerPlatform{1.0, "Android (Metadata.csv)"};
  if (platform == "ios") {
    if (standardised == "true" || standardised == "1" || standardised == "yes") {
      return LoggerPlatform{1.0, "iOS with \"Standardise Units & Frames\" (Metadata.csv)"};
    }
    return LoggerPlatform{-1.0, "iOS without \"Standardise Units & Frames\" (Metadata.csv)"};
  }
  return std::nullopt;
}

// Accelerometer.csv (gravity removed) + Gravity.csv, on the accelerometer's time stamps inside
// the span that both cover: the acceleration including gravity, times `sign`.
SensorFile add_gravity(SensorFile linear, const SensorFile& gravity, const LoggerPlatform& platform,
                       const std::filesystem::path& folder) {
  const Recording& acc = linear.recording;
  const Recording& grav = gravity.recording;
  const double lo = grav.t_s(0);
  const double hi = grav.t_s(grav.size() - 1);
  Eigen::Index first = 0;
  while (first < acc.size() && acc.t_s(first) < lo) ++first;
  Eigen::Index last = acc.size() - 1;
  while (last >= 0 && acc.t_s(last) > hi) --last;
  if (last - first + 1 < 2) {
    throw InputError("Accelerometer.csv and Gravity.csv do not overlap in time",
                     Location{folder.string(), {}, {}, {}, {}},
                     "export both sensors from the same recording session");
  }
  const Eigen::Index count = last - first + 1;
  Recording sum;
  sum.t_s = acc.t_s.segment(first, count);
  sum.nominal_rate_hz = acc.nominal_rate_hz;
  sum.imus.resize(1);
  sum.imus[0].acc = platform.sign * (acc.imu(0).acc.middleRows(first, count) +
                                     detail::interpolate_rows(grav.t_s, grav.imu(0).acc, sum.t_s));
  sum.provenance.notes = acc.provenance.notes;
  for (const auto& note : grav.provenance.notes) sum.provenance.notes.push_back("Gravity: " + note);
  sum.provenance.notes.push_back(
      "the acceleration including gravity is Accelerometer.csv + Gravity.csv (interpolated "
      "linearly onto Accelerometer.csv's time stamps" +
      std::string(first > 0 || last < acc.size() - 1
                      ? "; " + std::to_string(acc.size() - count) +
                            " samples outside Gravity.csv's span dropped"
                      : "") +
      ")" +
      (platform.sign < 0 ? ", negated: " + platform.words +
                               " gives both with the opposite sign of the specific force"
                         : ", with Android's sign, that of the specific force: " + platform.words));
  return SensorFile{Sensor::kAcc, linear.path, std::move(sum)};
}

Recording sensor_logger_export(const std::filesystem::path& folder, const ReadOptions& options) {
  require_folder(folder);
  std::vector<SensorFile> files;
  std::vector<std::string> notes;
  // The acceleration including gravity, from the first of: TotalAcceleration.csv (Android's
  // accelerometer), AccelerometerUncalibrated.csv (the raw accelerometer; iOS writes it in g with
  // the opposite sign unless standardised), Accelerometer.csv + Gravity.csv (iOS' device motion).
  const auto total = find_file(folder, "TotalAcceleration.csv");
  const auto uncalibrated = find_file(folder, "AccelerometerUncalibrated.csv");
  const auto linear = find_file(folder, "Accelerometer.csv");
  const auto gravity = find_file(folder, "Gravity.csv");
  bool linear_kept = false;
  if (total) {
    files.push_back(read_sensor_file(*total, Sensor::kAcc, FileNames::kSensorLogger, options));
    notes.emplace_back(
        "Sensor Logger export: TotalAcceleration.csv (including gravity) is the specific force, "
        "in m/s²" +
        std::string(linear ? "; Accelerometer.csv (gravity removed) is not used" : ""));
  } else if (uncalibrated) {
    // The CSV reader's own layout: the unit (g or m/s²) and with it the sign are told by the
    // samples' norm.
    files.push_back(read_sensor_file(*uncalibrated, Sensor::kAcc, FileNames::kOwnLayout, options));
    notes.emplace_back(
        "Sensor Logger export without TotalAcceleration.csv: AccelerometerUncalibrated.csv (the "
        "raw accelerometer, including gravity) is the specific force");
  } else if (linear && gravity) {
    const auto platform = sensor_logger_platform(folder);
    if (!platform) {
      throw InputError(
          "Accelerometer.csv + Gravity.csv give the acceleration including gravity, but its sign "
          "depends on the platform (iOS writes both negated) and Metadata.csv, which says it, is "
          "missing or has no 'platform'",
          Location{folder.string(), {}, {}, {}, {}},
          "copy Metadata.csv of the same export into the folder, or record TotalAcceleration "
          "(Android) or AccelerometerUncalibrated");
    }
    files.push_back(
        add_gravity(read_sensor_file(*linear, Sensor::kAcc, FileNames::kSensorLogger, options),
                    read_sensor_file(*gravity, Sensor::kAcc, FileNames::kSensorLogger, options),
                    *platform, folder));
    notes.emplace_back(
        "Sensor Logger export without TotalAcceleration.csv: the specific force is "
        "Accelerometer.csv (gravity removed) + Gravity.csv");
  } else if (linear) {
    if (!options.accept_linear_acceleration) {
      throw InputError(
          "Accelerometer.csv of Sensor Logger has gravity removed, and neither "
          "TotalAcceleration.csv, AccelerometerUncalibrated.csv nor Gravity.csv is there",
          Location{folder.string(), {}, {}, {}, {}},
          "record again with 'Total Acceleration' (Android), 'Gravity' or 'Accelerometer "
          "Uncalibrated' enabled in Sensor Logger: orientation and calibration need the "
          "acceleration including gravity; the timing and noise statistics can read the folder as "
          "it is (ReadOptions::accept_linear_acceleration)");
    }
    files.push_back(read_sensor_file(*linear, Sensor::kAcc, FileNames::kSensorLogger, options));
    linear_kept = true;
  }
  for (const auto& [name, sensor] :
       {std::pair<std::string_view, Sensor>{"Gyroscope.csv", Sensor::kGyr},
        std::pair<std::string_view, Sensor>{"Magnetometer.csv", Sensor::kMag}}) {
    if (const auto path = find_file(folder, name)) {
      files.push_back(read_sensor_file(*path, sensor, FileNames::kSensorLogger, options));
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
  Recording out = merge(std::move(files), folder, "sensor-logger", std::move(notes), options);
  if (linear_kept) {
    // Never the accelerometer: the extra columns say what it is.
    ImuSamples& imu = out.imu(0);
    for (Eigen::Index axis = 0; axis < 3; ++axis) {
      out.extra.push_back(ExtraColumn{
          std::string("linear_acc_") + static_cast<char>('x' + axis) + "_m_s2", imu.acc.col(axis)});
    }
    imu.acc.resize(0, 3);
    for (SensorStream& stream : out.streams) {
      if (stream.sensor == "acc") stream.sensor = "linear_acc";
    }
    out.provenance.notes.emplace_back(
        "Accelerometer.csv has gravity removed: kept as the extra columns linear_acc_x_m_s2, "
        "linear_acc_y_m_s2, linear_acc_z_m_s2, not as the accelerometer");
  }
  return out;
}

Recording read_by_format(const std::filesystem::path& path, const ReadOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    for (const std::string_view name :
         {"TotalAcceleration.csv", "AccelerometerUncalibrated.csv", "Gravity.csv"}) {
      if (find_file(path, name)) return sensor_logger_export(path, options);
    }
    // phyphox's export of one experiment: "Raw Data.csv" (and meta/). EuRoC/ASL: imu0/data.csv.
    if (const auto raw = find_file(path, "Raw Data.csv")) {
      Recording recording = detail::read_csv_file(*raw, options);
      recording.provenance.format = "phyphox";
      return recording;
    }
    for (const char* imu : {"imu0/data.csv", "mav0/imu0/data.csv"}) {
      if (std::filesystem::is_regular_file(path / imu, ec)) {
        Recording recording = detail::read_csv_file(path / imu, options);
        recording.provenance.format = "euroc";
        return recording;
      }
    }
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
                     "Accelerometer.csv / TotalAcceleration.csv, Gyroscope.csv, Magnetometer.csv, "
                     "or phyphox's Raw Data.csv, or EuRoC's imu0/data.csv)");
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
