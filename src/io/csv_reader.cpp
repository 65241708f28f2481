#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <string_view>
#include <unordered_map>

#include "../core/option_checks.hpp"
#include "column_names.hpp"
#include "mova/core/error.hpp"
#include "mova/core/format.hpp"
#include "mova/core/frames.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/timing.hpp"
#include "text_source.hpp"
#include "text_table.hpp"

namespace mova::io {

namespace {

using detail::ColumnKind;
using detail::ColumnRole;
using detail::sensor_word;

struct Unit {
  std::string_view suffix;
  double scale;            // multiply to get the stored unit
  bool raw;                // counts (acc, gyr) or arbitrary units (mag)
  std::string_view words;  // for the provenance note
};

constexpr std::array<Unit, 4> kAccUnits{{{"m_s2", 1.0, false, "m/s²"},
                                         {"mps2", 1.0, false, "m/s²"},
                                         {"g", kStandardGravity, false, "g"},
                                         {"counts", 1.0, true, "counts"}}};
constexpr std::array<Unit, 5> kGyrUnits{{{"rad_s", 1.0, false, "rad/s"},
                                         {"radps", 1.0, false, "rad/s"},
                                         {"deg_s", std::numbers::pi / 180.0, false, "deg/s"},
                                         {"dps", std::numbers::pi / 180.0, false, "deg/s"},
                                         {"counts", 1.0, true, "counts"}}};
constexpr std::array<Unit, 4> kMagUnits{{{"ut", 1.0, false, "µT"},
                                         {"nt", 1e-3, false, "nT"},
                                         {"gauss", 100.0, false, "gauss"},
                                         {"au", 1.0, true, "arbitrary units"}}};

template <std::size_t N>
const Unit* find_unit(const std::array<Unit, N>& units, std::string_view suffix) {
  for (const auto& unit : units) {
    if (unit.suffix == suffix) return &unit;
  }
  return nullptr;
}

template <std::size_t N>
std::string list_units(const std::array<Unit, N>& units) {
  std::string list;
  for (const auto& unit : units) list += (list.empty() ? "" : ", ") + std::string(unit.suffix);
  return list;
}

const Unit* lookup_unit(ColumnKind kind, std::string_view suffix) {
  const std::string lower = detail::to_lower(suffix);
  if (kind == ColumnKind::kAcc) return find_unit(kAccUnits, lower);
  if (kind == ColumnKind::kGyr) return find_unit(kGyrUnits, lower);
  return find_unit(kMagUnits, lower);
}

std::string known_units(ColumnKind kind) {
  if (kind == ColumnKind::kAcc) return list_units(kAccUnits);
  if (kind == ColumnKind::kGyr) return list_units(kGyrUnits);
  return "uT, nT, gauss, au";
}

// The ReadOptions member that states a sensor's unit (each front-end names it its own way).
std::string unit_option(ColumnKind kind) {
  return "ReadOptions::" + std::string(sensor_word(kind)) + "_unit";
}

// A value computed from the samples (a median norm, a step), to nine significant digits.
std::string number_text(double value) { return format_number(value, 9); }

// A value the user gave or the file holds, to fifteen: a stated rate reads as typed.
std::string fmt(double value) { return format_number(value, 15); }

// The unit of a sensor whose column names have none (AccX, MagX), from the median norm of its
// samples: at rest or in ordinary movement an accelerometer reads about 1 g and a magnetometer
// the geomagnetic field, 25–65 µT. A gyroscope's rad/s and deg/s cannot be told apart so.
const Unit* infer_unit(ColumnKind kind, double norm, const std::string& column,
                       const Location& where, const std::string& who,
                       std::vector<std::string>& notes) {
  const std::string units = kind == ColumnKind::kAcc   ? "m_s2, g or counts"
                            : kind == ColumnKind::kGyr ? "rad_s, deg_s or counts"
                                                       : "uT, nT, gauss or au";
  const std::string word(sensor_word(kind));
  const std::string fix = "state the unit (ReadOptions::" + word + "_unit: " + units +
                          "), or name the columns with it (ReadOptions::rename: " +
                          column.substr(1, column.find('\'', 1) - 1) + "=" + word + "_x_" +
                          (kind == ColumnKind::kAcc   ? "g"
                           : kind == ColumnKind::kGyr ? "deg_s"
                                                      : "uT") +
                          ", …)";
  if (kind == ColumnKind::kGyr) {
    throw InputError("the gyroscope columns (" + column +
                         ", …) have no unit in their names, and rad/s cannot be told from deg/s "
                         "by the values",
                     where, fix);
  }
  const Unit* unit = nullptr;
  if (kind == ColumnKind::kAcc) {
    if (norm >= 0.5 && norm <= 2.0) unit = find_unit(kAccUnits, "g");
    if (norm >= 5.0 && norm <= 20.0) unit = find_unit(kAccUnits, "m_s2");
  } else {
    if (norm >= 10.0 && norm <= 200.0) unit = find_unit(kMagUnits, "ut");
    if (norm >= 0.1 && norm <= 2.0) unit = find_unit(kMagUnits, "gauss");
    if (norm >= 1e4 && norm <= 2e5) unit = find_unit(kMagUnits, "nt");
  }
  if (unit == nullptr) {
    throw InputError("the " + word + " columns (" + column + ", …) have no unit in their names, " +
                         "and their median norm " + number_text(norm) + " fits no unit",
                     where, fix);
  }
  notes.push_back(who + " has no unit in its column names: " + std::string(unit->words) +
                  " assumed, since the median norm of its samples is " + number_text(norm) +
                  (kind == ColumnKind::kAcc ? " (gravity is 1 g = 9.80665 m/s²)"
                                            : " (the geomagnetic field is 25–65 µT)"));
  return unit;
}

// What the layout of a known app or dataset adds to mova's naming rule (column_names.hpp).
struct Layout {
  std::optional<detail::DeviceMotionColumns> device_motion;  // summed into the accelerometer
  std::vector<bool> consumed;      // columns used by device_motion (neither sensor nor extra)
  std::vector<bool> unit_unknown;  // sensor columns whose name has no unit (AccX)
  std::optional<std::size_t> inferred_time;  // a time column whose name has no unit
  bool uncalibrated_acc = false;             // Sensor Logger's AccelerometerUncalibrated.csv
  std::string who;                           // the app, for the notes
};

bool is_free(const std::vector<std::string>& lower_names, const std::vector<bool>& named_by_user,
             std::size_t c) {
  if (named_by_user[c]) return false;
  const ColumnRole role = detail::classify_column(lower_names[c]);
  return role.kind == ColumnKind::kExtra || role.vendor;
}

std::string join_names(const std::vector<std::string>& list) {
  std::string out;
  for (const auto& item : list) out += (out.empty() ? "" : ", ") + item;
  return out;
}

// Renames the columns of known layouts to mova's names (in `table.names` and `lower_names`),
// leaving alone those the user renamed; the notes say what was assumed. Throws InputError for a
// layout that cannot be read without a name or a unit from the user.
Layout recognise_layout(detail::Table& table, const std::vector<std::string>& file_names,
                        std::vector<std::string>& lower_names,
                        const std::vector<bool>& named_by_user, const ReadOptions& options,
                        std::vector<std::string>& notes) {
  const std::size_t n_columns = lower_names.size();
  Layout layout;
  layout.consumed.assign(n_columns, false);
  layout.unit_unknown.assign(n_columns, false);
  auto where = [&](std::size_t c) {
    return Location{
        table.source, table.header_line, static_cast<std::int64_t>(c + 1), file_names[c], {}};
  };
  auto rename_to = [&](std::size_t c, const std::string& name) {
    table.names[c] = name;
    lower_names[c] = detail::to_lower(name);
  };
  auto find = [&](std::string_view name) -> std::optional<std::size_t> {
    for (std::size_t c = 0; c < n_columns; ++c) {
      if (lower_names[c] == name && is_free(lower_names, named_by_user, c)) return c;
    }
    return std::nullopt;
  };
  const std::string file_name = std::filesystem::path(table.source).filename().string();

  // iOS CoreMotion device motion: userAcceleration + gravity, summed below.
  if (auto motion = detail::find_device_motion(lower_names)) {
    bool free = true;
    for (std::size_t a = 0; a < 3; ++a) {
      free = free && !named_by_user[motion->user[a]] && !named_by_user[motion->gravity[a]];
    }
    if (free) {
      for (std::size_t a = 0; a < 3; ++a) {
        layout.consumed[motion->user[a]] = true;
        layout.consumed[motion->gravity[a]] = true;
      }
      layout.device_motion = motion;
      layout.who = "iOS CoreMotion device motion";
    }
  }

  // Per-sensor files whose axes are plain x, y, z: the file name tells the sensor.
  const auto x = find("x");
  const auto y = find("y");
  const auto z = find("z");
  if (x && y && z) {
    const bool logger = find("seconds_elapsed").has_value();
    const detail::FileQuantity quantity = detail::quantity_of_file(table.source, logger);
    std::string stem;
    std::string suffix;
    std::string assumed;
    switch (quantity) {
      case detail::FileQuantity::kNone:
        throw InputError(
            "the columns 'x', 'y', 'z' do not say which sensor they hold, and neither does the "
            "file name '" +
                file_name + "'",
            where(*x),
            "name the columns (ReadOptions::rename: x=acc_x_m_s2, y=acc_y_m_s2, z=acc_z_m_s2, "
            "or gyr_x_rad_s …, mag_x_uT …), or name the "
            "file after its sensor (Accelerometer.csv, Gyroscope.csv, Magnetometer.csv)");
      case detail::FileQuantity::kSpecificForce:
        stem = "acc";
        suffix = logger ? "m_s2" : "";
        break;
      case detail::FileQuantity::kLinearAcceleration:
        stem = "linear_acc";
        suffix = "m_s2";
        break;
      case detail::FileQuantity::kGravity:
        stem = "gravity";
        suffix = "m_s2";
        break;
      case detail::FileQuantity::kUncalibratedAcceleration:
        stem = "acc";
        layout.uncalibrated_acc = true;
        break;
      case detail::FileQuantity::kAngularRate:
        stem = "gyr";
        suffix = "rad_s";
        assumed = logger ? "" : " (rad/s assumed: the unit of Android's sensor API)";
        break;
      case detail::FileQuantity::kMagneticField:
        stem = "mag";
        suffix = "uT";
        assumed = logger ? "" : " (µT assumed: the unit of Android's sensor API)";
        break;
    }
    std::vector<std::string> as;
    for (const auto& [column, axis] :
         {std::pair{*x, 'x'}, std::pair{*y, 'y'}, std::pair{*z, 'z'}}) {
      rename_to(column, stem + "_" + axis + (suffix.empty() ? "" : "_" + suffix));
      layout.unit_unknown[column] = suffix.empty();
      as.push_back(table.names[column]);
    }
    layout.who = logger ? "Sensor Logger" : "per-sensor file";
    notes.push_back("columns 'x', 'y', 'z' read as " + join_names(as) +
                    ", told by the file name '" + file_name + "'" +
                    (logger ? " (a Sensor Logger export)" : "") + assumed);
    if (logger) {
      if (const auto elapsed = find("seconds_elapsed")) {
        rename_to(*elapsed, "t_s");
        notes.push_back(
            "time from Sensor Logger's seconds_elapsed (s since the start of the recording); "
            "its epoch clock 'time' [ns] is kept as an extra column");
      }
    }
  }

  // The names of known apps and datasets (phyphox, EuRoC/ASL, AccX-style loggers).
  std::map<std::string, std::vector<std::string>> renamed;  // layout → "'file name' as name"
  for (std::size_t c = 0; c < n_columns; ++c) {
    if (named_by_user[c] || layout.consumed[c]) continue;
    if (detail::classify_column(lower_names[c]).kind != ColumnKind::kExtra &&
        !detail::classify_column(lower_names[c]).vendor) {
      continue;  // mova's own name
    }
    const auto vendor = detail::vendor_column_name(lower_names[c]);
    if (!vendor) continue;
    std::string name = vendor->name;
    bool unknown = vendor->unit_unknown;
    // CoreMotion's rotationRate is in rad/s and its magneticField in µT.
    if (unknown && layout.device_motion && (name[0] == 'g' || name[0] == 'm')) {
      name += name[0] == 'g' ? "_rad_s" : "_uT";
      unknown = false;
    }
    layout.unit_unknown[c] = unknown;
    if (name == lower_names[c]) continue;  // mova's spelling already (linear_acc_x_m_s2)
    rename_to(c, name);
    renamed[vendor->layout].push_back("'" + file_names[c] + "' as " + name);
  }
  for (const auto& [who, list] : renamed) {
    notes.push_back("columns read by their " + who + " names: " + join_names(list));
  }

  // Acceleration with gravity removed is never the accelerometer.
  std::vector<std::string> linear;
  for (std::size_t c = 0; c < n_columns; ++c) {
    if (lower_names[c].rfind("linear_acc_", 0) != 0) continue;
    if (!options.accept_linear_acceleration) {
      throw InputError(
          "column '" + file_names[c] +
              "' is acceleration with gravity removed (linear acceleration), not the specific "
              "force that orientation, calibration and tremor analysis need",
          where(c),
          "record the acceleration including gravity (phyphox: \"Acceleration with g\"; Sensor "
          "Logger: TotalAcceleration, or Accelerometer together with Gravity); the timing and "
          "noise statistics can read this file as it is "
          "(ReadOptions::accept_linear_acceleration)");
    }
    linear.push_back(table.names[c]);
  }
  if (!linear.empty()) {
    notes.push_back("acceleration with gravity removed kept as the extra columns " +
                    join_names(linear) + ", not as the accelerometer");
  }

  // A time column without a unit: the unit is told by the step between its stamps (below).
  bool has_time = false;
  for (std::size_t c = 0; c < n_columns; ++c) {
    has_time = has_time || detail::classify_column(lower_names[c]).kind == ColumnKind::kTime;
  }
  if (!has_time) {
    for (const std::string_view name : {"timestamp", "timestamps", "time", "ts", "time_stamp"}) {
      if (const auto c = find(name)) {
        layout.inferred_time = *c;
        lower_names[*c] = "timestamp_ns";  // parsed as 64-bit integers; the unit is chosen later
        break;
      }
    }
  }
  return layout;
}

// The median over the samples of |(a, b, c)| for three columns (NaN cells skipped).
double median_norm(const detail::Table& table, const std::array<std::size_t, 3>& columns) {
  std::vector<double> norms;
  norms.reserve(table.rows());
  for (std::size_t k = 0; k < table.rows(); ++k) {
    double sum = 0.0;
    for (const std::size_t c : columns) sum += table.values[c][k] * table.values[c][k];
    if (std::isfinite(sum)) norms.push_back(std::sqrt(sum));
  }
  return norms.empty() ? std::numeric_limits<double>::quiet_NaN() : detail::median(norms);
}

}  // namespace

void ReadOptions::validate() const {
  using mova::detail::require;
  using mova::detail::require_option;
  auto check_unit = [](const std::string& unit, ColumnKind kind) {
    require(unit.empty() || lookup_unit(kind, unit) != nullptr,
            "the " + std::string(sensor_word(kind)) + " unit '" + unit + "' (" + unit_option(kind) +
                ") is not known; use one of: " + known_units(kind));
  };
  check_unit(acc_unit, ColumnKind::kAcc);
  check_unit(gyr_unit, ColumnKind::kGyr);
  check_unit(mag_unit, ColumnKind::kMag);
  require_option(std::isfinite(rate_hz) && rate_hz >= 0.0,
                 "the sampling rate (ReadOptions::rate_hz)",
                 "finite and >= 0 Hz (0 = no stated rate)", rate_hz,
                 "give the rate in Hz, or 0 to use the time column");
  require_option(std::isfinite(max_gap_periods) && max_gap_periods > 1.0,
                 "ReadOptions::max_gap_periods", "finite and > 1", max_gap_periods,
                 "use e.g. 5 median sample periods");
  require(!std::isnan(from_s) && !std::isnan(to_s) && from_s <= to_s,
          "the time range ReadOptions::from_s .. ReadOptions::to_s must be two numbers with "
          "from_s <= to_s (got " +
              fmt(from_s) + " .. " + fmt(to_s) + "). Fix: give the start before the end");
  require(!(decimal_comma && delimiter == ','),
          "ReadOptions::decimal_comma needs a delimiter other than ','. Fix: use ';' or a tab");
  require_option(max_decompressed_bytes > 0, "ReadOptions::max_decompressed_bytes", "> 0",
                 static_cast<double>(max_decompressed_bytes), "use the default 2 GiB");
  require_option(max_cell_bytes > 0, "ReadOptions::max_cell_bytes", "> 0",
                 static_cast<double>(max_cell_bytes), "use the default 1 MiB");
}

namespace {

// A multi-rate file (each sensor on lines of its own, read into `all` with NaN on the other
// lines): each sensor's lines become a stream of its own, with its own gap check, merged onto
// the densest stream's time stamps as the files of an export are (merge_streams). `rows[s]`
// lists the lines of sensor s (acc, gyr, mag); empty: every line. Extra columns are kept at the
// lines of the densest stream.
Recording merge_sensor_lines(Recording all, const std::array<std::vector<Eigen::Index>, 3>& rows,
                             const std::vector<std::int64_t>& line_of_row,
                             const std::string& time_name, const ReadOptions& options) {
  const std::string& source = all.provenance.source;
  const ImuSamples& imu = all.imus[0];
  const Samples3* samples[3] = {&imu.acc, &imu.gyr, &imu.mag};
  struct Stream {
    std::size_t sensor;
    std::vector<Eigen::Index> rows;
  };
  std::vector<Stream> streams;
  for (std::size_t sensor = 0; sensor < 3; ++sensor) {
    if (samples[sensor]->rows() == 0) continue;
    std::vector<Eigen::Index> lines = rows[sensor];
    if (lines.empty()) {
      lines.resize(static_cast<std::size_t>(all.size()));
      std::iota(lines.begin(), lines.end(), Eigen::Index{0});
    }
    streams.push_back({sensor, std::move(lines)});
  }
  // The densest stream is the time base (the accelerometer's among equals).
  std::stable_sort(streams.begin(), streams.end(),
                   [](const Stream& a, const Stream& b) { return a.rows.size() > b.rows.size(); });
  std::vector<Recording> parts;
  std::string summary = "each sensor has lines of its own (a multi-rate file):";
  for (const Stream& stream : streams) {
    const auto m = static_cast<Eigen::Index>(stream.rows.size());
    const std::string word(sensor_word(static_cast<ColumnKind>(stream.sensor + 2)));
    Recording part;
    part.provenance.source = source;
    part.t_s.resize(m);
    std::vector<std::int64_t> lines(stream.rows.size());
    Samples3 values(m, 3);
    for (Eigen::Index i = 0; i < m; ++i) {
      const Eigen::Index row = stream.rows[static_cast<std::size_t>(i)];
      part.t_s(i) = all.t_s(row);
      lines[static_cast<std::size_t>(i)] = line_of_row[static_cast<std::size_t>(row)];
      values.row(i) = samples[stream.sensor]->row(row);
    }
    const double median_dt =
        detail::check_time_stamps(part.t_s, source, lines, time_name + " (" + word + " lines)",
                                  options.max_gap_periods, options.allow_gaps);
    part.nominal_rate_hz = 1.0 / median_dt;
    part.imus.resize(1);
    ImuSamples& own = part.imus[0];
    if (stream.sensor == 0) {
      own.acc = std::move(values);
      own.acc_unit = imu.acc_unit;
    } else if (stream.sensor == 1) {
      own.gyr = std::move(values);
      own.gyr_unit = imu.gyr_unit;
    } else {
      own.mag = std::move(values);
      own.mag_unit = imu.mag_unit;
    }
    summary += (&stream == &streams.front() ? " " : ", ") + word + " on " + std::to_string(m) +
               " lines (" + number_text(part.nominal_rate_hz) + " Hz)";
    parts.push_back(std::move(part));
  }
  Recording merged = merge_streams(parts, options.max_gap_periods);
  // The extra columns at the base stream's lines that the merge kept (a contiguous range).
  const Eigen::VectorXd& base_t = parts.front().t_s;
  const auto first = static_cast<std::size_t>(
      std::lower_bound(base_t.data(), base_t.data() + base_t.size(), merged.t_s(0)) -
      base_t.data());
  const std::vector<Eigen::Index>& base_rows = streams.front().rows;
  for (ExtraColumn& column : all.extra) {
    Eigen::VectorXd kept(merged.size());
    for (Eigen::Index i = 0; i < merged.size(); ++i) {
      kept(i) = column.values(base_rows[first + static_cast<std::size_t>(i)]);
    }
    column.values = std::move(kept);
  }
  merged.extra = std::move(all.extra);
  merged.provenance.format = all.provenance.format;
  std::vector<std::string> notes = std::move(all.provenance.notes);
  notes.push_back(
      summary + "; each is a stream of its own" +
      (merged.extra.empty()
           ? std::string()
           : std::string(", the extra columns are taken on the ") +
                 std::string(sensor_word(static_cast<ColumnKind>(streams.front().sensor + 2))) +
                 " lines"));
  notes.insert(notes.end(), merged.provenance.notes.begin(), merged.provenance.notes.end());
  merged.provenance.notes = std::move(notes);
  return merged;
}

}  // namespace

namespace detail {

// A chunk's first block showed a multi-rate file (sensors on lines of their own): it is merged
// only when read whole, so RecordingStream reads it so.
struct NotStreamable {};

// The CSV reader in two steps: the constructor recognises the columns from the header (names,
// units, time column, layout); convert() turns the rows in `table` into samples. read_csv
// converts the whole file at once; RecordingStream converts chunk after chunk (`streaming`),
// keeping what the first chunk decided (an inferred unit, the time's origin and unit, the
// columns dropped for holding no numbers).
class CsvConverter {
 public:
  CsvConverter(Table header, const std::string& format, const ReadOptions& options);
  // Parses rows into `table` as this header needs.
  RowReader row_reader() {
    // A decimal comma cannot be told from a separator in a comma-separated file; with any other
    // separator (phyphox's tab and semicolon exports, European spreadsheets) "1,5" is 1.5.
    return RowReader(table, options.decimal_comma || table.delimiter != ',', integer_columns,
                     options.max_cell_bytes);
  }
  // The samples of the rows in `table`; `rows_before` counts the data rows of earlier chunks
  // (for a stream: the sample index in messages, t = k / rate without a time column).
  Recording convert(Eigen::Index rows_before);

  Table table;
  bool streaming = false;
  // The time column as the file names it (messages).
  [[nodiscard]] std::string time_name() const {
    return time_column ? file_names[*time_column] : std::string("t");
  }
  [[nodiscard]] bool has_time_column() const { return time_column.has_value(); }

 private:
  [[nodiscard]] std::string quoted_name(std::size_t column) const;
  [[nodiscard]] Location header_location(std::size_t column) const;

  std::string source;
  std::string format;
  ReadOptions options;
  std::size_t n_columns = 0;
  // The names as written in the file, for every message and Location; table.names become the
  // names after ReadOptions::rename (what the columns are recognised and stored as).
  std::vector<std::string> file_names;
  std::vector<std::string> header_notes;
  std::vector<ColumnRole> roles;
  Layout layout;
  std::optional<std::size_t> time_column;
  std::vector<std::size_t> integer_columns;
  // Sensor columns: slot[imu][sensor][axis] = column.
  std::array<std::array<std::array<std::optional<std::size_t>, 3>, 3>, 2> slot{};
  std::array<std::array<const Unit*, 3>, 2> unit_of{};
  std::array<std::array<bool, 3>, 2> unit_to_infer{};  // a vendor name without a unit (AccX)
  int n_imus = 0;
  // What the first convert() decided, kept for the chunks after it.
  bool converted = false;
  std::array<std::array<const Unit*, 3>, 2> inferred{};
  std::array<std::array<double, 3>, 2> inferred_sign{};
  double per_second = 1.0;
  std::string unit_words;
  bool first_exact = false;
  std::int64_t first_int = 0;
  double first_value = 0.0;
  std::vector<bool> dropped;  // extra columns without a number in the first chunk
};

// Reads chunks of `text` into `head` until it holds a non-blank line (or the file ends), and
// returns the header read_header finds there.
Table first_lines(TextSource& text, std::string& head, const std::filesystem::path& path,
                  const ReadOptions& options) {
  std::string chunk;
  auto has_line = [&] {
    return std::any_of(head.begin(), head.end(),
                       [](char c) { return c != ' ' && c != '\t' && c != '\n' && c != '\r'; });
  };
  while (!has_line() && text.next(chunk)) head += chunk;
  return read_header(head, path.string(), options.delimiter);
}

std::string CsvConverter::quoted_name(std::size_t column) const {
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on the operator+ chain.
  std::string quoted = "'";
  quoted += shortened_cell(file_names[column]);
  quoted += "'";
  if (table.names[column] != file_names[column]) {
    quoted += " (read as '";
    quoted += shortened_cell(table.names[column]);
    quoted += "')";
  }
  return quoted;
}

Location CsvConverter::header_location(std::size_t column) const {
  return Location{source,
                  table.header_line,
                  static_cast<std::int64_t>(column + 1),
                  shortened_cell(file_names[column]),
                  {}};
}

CsvConverter::CsvConverter(Table header, const std::string& file_format,
                           const ReadOptions& read_options)
    : table(std::move(header)),
      source(table.source),
      format(file_format),
      options(read_options),
      n_columns(table.names.size()),
      file_names(table.names) {
  auto& notes = header_notes;

  // ---- recognise the columns ----
  std::map<std::string, std::string> rename;
  for (const auto& [from, to] : options.rename) rename[to_lower(trim_field(from))] = to;
  roles.assign(n_columns, {});
  std::vector<std::string> lower_names(n_columns);
  std::vector<bool> named_by_user(n_columns, false);
  // pandas' to_csv writes its index as a first column without a name.
  if (n_columns > 1 && table.names[0].empty()) {
    table.names[0] = "index";
    notes.push_back("the first column has no name (an index, as pandas writes): kept as 'index'");
  }
  for (std::size_t c = 0; c < n_columns; ++c) {
    lower_names[c] = to_lower(table.names[c]);
    if (const auto it = rename.find(lower_names[c]); it != rename.end()) {
      notes.push_back("column '" + table.names[c] + "' read as '" + it->second + "'");
      table.names[c] = it->second;
      lower_names[c] = to_lower(it->second);
      named_by_user[c] = true;
    }
  }
  layout = recognise_layout(table, file_names, lower_names, named_by_user, options, notes);
  for (std::size_t c = 0; c < n_columns; ++c) roles[c] = classify_column(lower_names[c]);
  // A hash of the names seen: linear in the number of columns, where a pairwise comparison
  // is quadratic and a hostile header has hundreds of thousands (docs/file-formats.md, Limits).
  std::unordered_map<std::string_view, std::size_t> first_with_name;
  first_with_name.reserve(n_columns);
  for (std::size_t c = 0; c < n_columns; ++c) {
    if (lower_names[c].empty()) {
      throw InputError("a column has an empty name", header_location(c),
                       "give every column a name in the header line");
    }
    const auto [seen, added] = first_with_name.emplace(lower_names[c], c);
    if (!added) {
      const std::size_t d = seen->second;
      throw InputError("duplicate column " + quoted_name(c) + " (also column " +
                           std::to_string(d + 1) + " " + quoted_name(d) + ")",
                       header_location(c),
                       "rename or remove one of the two columns (in the file, or with "
                       "ReadOptions::rename)");
    }
  }

  // The time column: the best-ranked of the time names; the others become extra columns.
  for (std::size_t c = 0; c < n_columns; ++c) {
    if (roles[c].kind != ColumnKind::kTime) continue;
    if (time_column && roles[*time_column].time_rank == roles[c].time_rank) {
      throw InputError(
          "two time columns (" + quoted_name(*time_column) + " and " + quoted_name(c) + ")",
          header_location(c),
          "remove one, or rename it (in the file, or with ReadOptions::rename)");
    }
    if (!time_column || roles[c].time_rank < roles[*time_column].time_rank) time_column = c;
  }
  for (std::size_t c = 0; c < n_columns; ++c) {
    if (roles[c].kind == ColumnKind::kTime && c != *time_column) {
      roles[c].kind = ColumnKind::kExtra;
      notes.push_back("'" + table.names[c] + "' kept as an extra column; '" +
                      table.names[*time_column] + "' is the time");
    }
  }

  // Sensor columns: slot[imu][sensor][axis] = column.
  bool plain = false;
  bool numbered = false;
  for (std::size_t c = 0; c < n_columns; ++c) {
    const ColumnRole& role = roles[c];
    if (role.kind != ColumnKind::kAcc && role.kind != ColumnKind::kGyr &&
        role.kind != ColumnKind::kMag) {
      continue;
    }
    (role.numbered ? numbered : plain) = true;
    const auto sensor =
        static_cast<std::size_t>(role.kind) - static_cast<std::size_t>(ColumnKind::kAcc);
    const std::string& override_unit = role.kind == ColumnKind::kAcc   ? options.acc_unit
                                       : role.kind == ColumnKind::kGyr ? options.gyr_unit
                                                                       : options.mag_unit;
    const Unit* unit = nullptr;
    if (!override_unit.empty()) {
      unit = lookup_unit(role.kind, override_unit);
    } else if (role.suffix.empty()) {
      unit = lookup_unit(role.kind, role.kind == ColumnKind::kAcc   ? "m_s2"
                                    : role.kind == ColumnKind::kGyr ? "rad_s"
                                                                    : "ut");
    } else {
      unit = lookup_unit(role.kind, role.suffix);
      if (unit == nullptr) {
        throw InputError("unknown unit suffix '" + role.suffix + "' for " +
                             std::string(sensor_word(role.kind)) + " in column " + quoted_name(c),
                         header_location(c),
                         "use one of " + known_units(role.kind) +
                             " as the suffix, or state the unit (" + unit_option(role.kind) + ")");
      }
    }
    auto& cell =
        slot[static_cast<std::size_t>(role.imu)][sensor][static_cast<std::size_t>(role.axis)];
    if (cell) {
      throw InputError("duplicate column for " + std::string(sensor_word(role.kind)) +
                           (role.imu == 1 ? "2" : "") + " axis " +
                           std::string(1, static_cast<char>('x' + role.axis)) + ": " +
                           quoted_name(c) + " (also column " + std::to_string(*cell + 1) + " " +
                           quoted_name(*cell) + ")",
                       header_location(c), "remove one of the two columns");
    }
    auto& sensor_unit = unit_of[static_cast<std::size_t>(role.imu)][sensor];
    if (sensor_unit != nullptr && sensor_unit->scale != unit->scale) {
      throw InputError("the axes of one sensor are in different units ('" +
                           std::string(sensor_unit->suffix) + "' and '" +
                           std::string(unit->suffix) + "')",
                       header_location(c), "write all three axes of a sensor in the same unit");
    }
    if (sensor_unit != nullptr && sensor_unit->raw != unit->raw) {
      throw InputError("the axes of one sensor mix raw and physical units", header_location(c),
                       "write all three axes of a sensor in the same unit");
    }
    sensor_unit = unit;
    cell = c;
    if (layout.unit_unknown[c] && override_unit.empty()) {
      unit_to_infer[static_cast<std::size_t>(role.imu)][sensor] = true;
    }
  }
  if (plain && numbered) {
    throw InputError("the header mixes numbered (acc1_…) and unnumbered (acc_…) sensor columns",
                     Location{source, table.header_line, {}, {}, {}},
                     "number every sensor column (acc1_…, acc2_…) or none of them");
  }
  for (int imu = 0; imu < 2; ++imu) {
    for (std::size_t sensor = 0; sensor < 3; ++sensor) {
      const auto& axes = slot[static_cast<std::size_t>(imu)][sensor];
      const auto present =
          std::count_if(axes.begin(), axes.end(), [](const auto& a) { return a.has_value(); });
      if (present == 0) continue;
      n_imus = std::max(n_imus, imu + 1);
      if (present < 3) {
        std::string have;
        std::string missing;
        for (std::size_t axis = 0; axis < 3; ++axis) {
          const std::string axis_name =
              std::string(sensor_word(static_cast<ColumnKind>(sensor + 2))) +
              (numbered ? std::to_string(imu + 1) : "") + "_" + static_cast<char>('x' + axis);
          std::string& list = axes[axis] ? have : missing;
          list += (list.empty() ? "" : ", ") + axis_name;
          if (axes[axis] && table.names[*axes[axis]] != file_names[*axes[axis]]) {
            list += " = '" + file_names[*axes[axis]] + "'";
          }
        }
        throw InputError("column " + missing + " is missing (" + have + " present)",
                         Location{source, table.header_line, {}, missing, {}},
                         "add the missing axis, or rename the file's column for it to " +
                             missing.substr(0, missing.find(',')) + " (ReadOptions::rename)");
      }
    }
  }
  if (layout.device_motion) {
    if (slot[0][0][0]) {
      throw InputError("the file has both accelerometer columns (" + quoted_name(*slot[0][0][0]) +
                           ", …) and CoreMotion's userAcceleration and gravity",
                       header_location(*slot[0][0][0]),
                       "remove one of them, or rename the accelerometer columns "
                       "(ReadOptions::rename)");
    }
    n_imus = std::max(n_imus, 1);
  }
  if (n_imus == 2) {
    const bool first_empty = std::none_of(slot[0].begin(), slot[0].end(),
                                          [](const auto& axes) { return axes[0].has_value(); });
    if (first_empty) {
      throw InputError("there are columns for sensor 2 but none for sensor 1",
                       Location{source, table.header_line, {}, {}, {}},
                       "name the first sensor's columns acc1_…, gyr1_…");
    }
  }
  if (time_column && roles[*time_column].time_rank > 0) integer_columns.push_back(*time_column);
  dropped.assign(n_columns, false);
}

Recording CsvConverter::convert(Eigen::Index rows_before) {
  const bool first = !converted;
  converted = true;
  Recording recording;
  recording.provenance.source = source;
  recording.provenance.format = format;
  auto& notes = recording.provenance.notes;
  notes = header_notes;
  const auto n = static_cast<Eigen::Index>(table.rows());
  if (!first && n == 0) return recording;  // a later chunk of blank lines
  if (first && n == 0) {
    throw InputError("the file has a header but no data lines",
                     Location{source, table.header_line, {}, {}, {}},
                     "export the recording again; it needs at least two samples");
  }
  if (first && n < 2) {
    throw InputError("the file has only one sample",
                     Location{source, table.line_of_row[0], {}, {}, 0},
                     "a recording needs at least two samples");
  }
  auto cell_location = [&](std::size_t column, std::int64_t row) {
    return Location{source, table.line_of_row[static_cast<std::size_t>(row)],
                    static_cast<std::int64_t>(column + 1), shortened_cell(file_names[column]),
                    rows_before + row};
  };
  auto bad_value = [&](const BadCell& bad) {
    return bad.text.empty() ? std::string("empty value")
           : bad.out_of_range
               ? "value '" + bad.text + "' is outside the range of a double (about ±1.8e308)"
               : "non-numeric value '" + bad.text + "'";
  };
  const std::string number_fix =
      table.delimiter == ','
          ? "write a number in every time and sensor cell, with '.' as the decimal point (a "
            "decimal comma is read when the separator is ';' or a tab)"
          : "write a number in every time and sensor cell ('.' or ',' as the decimal point)";
  // A non-numeric cell; an empty one too unless `empty_allowed` (a multi-rate file's sensor
  // columns, whose rows without that sensor's sample are empty).
  auto first_bad_cell = [&](std::size_t column, bool empty_allowed) {
    std::optional<BadCell> bad = table.first_bad[column];
    const auto& empty = table.first_empty[column];
    if (empty && !empty_allowed && (!bad || empty->row < bad->row)) bad = empty;
    return bad;
  };
  auto require_numeric = [&](std::size_t column, bool empty_allowed = false) {
    if (const auto bad = first_bad_cell(column, empty_allowed)) {
      throw InputError(bad_value(*bad), cell_location(column, bad->row), number_fix);
    }
  };

  // Read whole, a column's numbers are freed once converted: the peak memory is the table and
  // one sensor's samples, not the table and the whole recording. (A stream reuses them.)
  auto release = [&](std::size_t column) {
    if (!streaming) std::vector<double>().swap(table.values[column]);
  };

  // ---- sensors with rows of their own (a multi-rate file) ----
  // A file that logs each sensor at its own rate leaves the other sensors' cells empty on a
  // row: the rows where a sensor's three cells are filled are its stream, read as an export's
  // file would be (merge_streams). A row with one or two of the three filled is an error.
  if (streaming) {
    // A sensor column with empty cells: a multi-rate file, merged only when read whole.
    for (std::size_t c = 0; c < n_columns; ++c) {
      const ColumnKind kind = roles[c].kind;
      const bool sensor =
          kind == ColumnKind::kAcc || kind == ColumnKind::kGyr || kind == ColumnKind::kMag;
      if (!sensor || !table.first_empty[c]) continue;
      if (first) throw NotStreamable{};
      require_numeric(c);
    }
  }
  std::array<std::array<std::vector<Eigen::Index>, 3>, 2> own_rows;  // empty: every row
  std::optional<std::size_t> first_sparse;  // a column of the first sensor with empty cells
  for (std::size_t imu = 0; imu < 2; ++imu) {
    for (std::size_t sensor = 0; sensor < 3; ++sensor) {
      const auto& axes = slot[imu][sensor];
      if (!axes[0]) continue;
      const bool any_empty = std::any_of(axes.begin(), axes.end(), [&](const auto& c) {
        return table.first_empty[*c].has_value();
      });
      if (!any_empty) continue;
      if (!first_sparse) first_sparse = *axes[0];
      std::vector<Eigen::Index>& rows = own_rows[imu][sensor];
      for (Eigen::Index k = 0; k < n; ++k) {
        int filled = 0;
        for (const auto& c : axes) {
          const std::vector<bool>& empty = table.empty[*c];
          filled += empty.empty() || !empty[static_cast<std::size_t>(k)] ? 1 : 0;
        }
        if (filled == 3) rows.push_back(k);
        if (filled == 1 || filled == 2) {
          const auto missing = std::find_if(axes.begin(), axes.end(), [&](const auto& c) {
            return !table.empty[*c].empty() && table.empty[*c][static_cast<std::size_t>(k)];
          });
          throw InputError("empty value, while the same sensor's other axes on the line are filled",
                           cell_location(**missing, k),
                           "fill in the missing value, or leave all three axes of the sensor empty "
                           "on a line without a sample of it");
        }
      }
      if (rows.size() < 2) {
        throw InputError(std::string(sensor_word(static_cast<ColumnKind>(sensor + 2))) +
                             " has a sample on " + std::to_string(rows.size()) + " of " +
                             std::to_string(n) + " lines",
                         cell_location(*axes[0], table.first_empty[*axes[0]]->row),
                         "a sensor needs at least two samples; remove its columns if it was not "
                         "recorded");
      }
    }
  }
  const bool multi_rate = first_sparse.has_value();
  if (multi_rate && (n_imus == 2 || layout.device_motion || !time_column)) {
    throw InputError(
        "empty value: some lines have no sample of this sensor" +
            std::string(!time_column ? ", and the file has no time column to place them"
                                     : "; sensors with lines of their own are read in files of "
                                       "one IMU with accelerometer, gyroscope or magnetometer "
                                       "columns"),
        cell_location(*first_sparse, table.first_empty[*first_sparse]->row), number_fix);
  }

  // Time.
  if (time_column) {
    const std::size_t c = *time_column;
    require_numeric(c);
    const std::vector<double>& values = table.values[c];
    recording.t_s.resize(n);
    const int rank = roles[c].time_rank;
    if (rank == 0) {
      recording.t_s = Eigen::Map<const Eigen::VectorXd>(values.data(), n);
    } else {
      // Divided, not multiplied by 1e-3 / 1e-9 (not exact in binary): the result is the
      // correctly rounded quotient.
      if (first) {
        per_second = rank == 1 ? 1e3 : 1e9;
        unit_words = rank == 1 ? "ms" : "ns";
        first_exact = table.ints_exact[0];
        first_int = table.ints[0][0];
        first_value = values[0];
      }
      if (first && layout.inferred_time == c) {
        // No unit in the name: phone and IMU rates are 1 Hz–1 kHz, so the median step tells s
        // (< 1), ms (1–1000), µs (10³–10⁶) and ns (≥ 10⁶) apart.
        // Positive steps only: the sensors of a multi-rate file may share a stamp.
        std::vector<double> steps;
        for (std::size_t k = 1; k < values.size(); ++k) {
          if (values[k] > values[k - 1]) steps.push_back(values[k] - values[k - 1]);
        }
        const double step = steps.empty() ? 1.0 : median(steps);
        per_second = step < 1.0 ? 1.0 : step < 1e3 ? 1e3 : step < 1e6 ? 1e6 : 1e9;
        unit_words = per_second == 1.0   ? "s"
                     : per_second == 1e3 ? "ms"
                     : per_second == 1e6 ? "µs"
                                         : "ns";
        notes.push_back("the time column '" + file_names[c] +
                        "' has no unit in its name: read as " + unit_words +
                        ", since its median step is " + number_text(step) + " (" +
                        number_text(per_second / step) +
                        " Hz); name it if that is wrong (ReadOptions::rename: " + file_names[c] +
                        "=t_s, =timestamp_ms or =timestamp_ns)");
      }
      // Subtract in integers when possible: epoch nanoseconds exceed double's 2^53.
      if (first_exact && table.ints_exact[0]) {
        for (Eigen::Index k = 0; k < n; ++k) {
          std::int64_t diff = 0;
          if (__builtin_sub_overflow(table.ints[0][static_cast<std::size_t>(k)], first_int,
                                     &diff)) {
            throw InputError("the time stamp is more than 2^63 units away from the first one (" +
                                 std::to_string(first_int) + ")",
                             cell_location(c, k),
                             "repair the time stamp; it cannot belong to the same recording");
          }
          recording.t_s(k) = static_cast<double>(diff) / per_second;
        }
      } else {
        for (Eigen::Index k = 0; k < n; ++k) {
          recording.t_s(k) = (values[static_cast<std::size_t>(k)] - first_value) / per_second;
        }
      }
      const std::string first_text = first_exact ? std::to_string(first_int) : fmt(first_value);
      notes.push_back("time from '" + table.names[c] + "' in " + unit_words +
                      ", made relative to the first sample (its stamp " + first_text + " " +
                      unit_words + " is t = 0)");
    }
    // A multi-rate file's stamps are checked per sensor stream (below).
    if (!multi_rate && !streaming) {
      const double median_dt =
          check_time_stamps(recording.t_s, source, table.line_of_row, file_names[c],
                            options.max_gap_periods, options.allow_gaps);
      recording.nominal_rate_hz = 1.0 / median_dt;
    }
    release(c);
    if (!streaming && !table.ints.empty()) std::vector<std::int64_t>().swap(table.ints[0]);
    if (options.rate_hz > 0.0 && !options.resample) {
      notes.push_back(
          "the stated rate " + fmt(options.rate_hz) +
          " Hz is not used: the file has time stamps ('" + table.names[c] +
          "'); ask for resampling (ReadOptions::resample) to interpolate onto that rate");
    }
  } else if (options.rate_hz > 0.0) {
    recording.t_s = Eigen::VectorXd::LinSpaced(n, static_cast<double>(rows_before),
                                               static_cast<double>(rows_before + n - 1)) /
                    options.rate_hz;
    recording.nominal_rate_hz = options.rate_hz;
    recording.provenance.time_from_file = false;
    notes.push_back("no time column: t = k / " + fmt(options.rate_hz) + " Hz (stated rate)");
  } else {
    throw InputError("no time column", Location{source, table.header_line, {}, {}, {}},
                     "add a time column named t_s (seconds), timestamp_ms or timestamp_ns, "
                     "rename the file's time column to t_s (ReadOptions::rename), or state the "
                     "sampling rate (ReadOptions::rate_hz)");
  }

  // Sensors.
  recording.imus.resize(static_cast<std::size_t>(n_imus));
  for (std::size_t imu = 0; imu < static_cast<std::size_t>(n_imus); ++imu) {
    ImuSamples& samples = recording.imus[imu];
    for (std::size_t sensor = 0; sensor < 3; ++sensor) {
      if (!slot[imu][sensor][0]) continue;
      const Unit* unit = unit_of[imu][sensor];
      const std::string who = std::string(sensor_word(static_cast<ColumnKind>(sensor + 2))) +
                              (n_imus == 2 ? std::to_string(imu + 1) : "");
      double sign = 1.0;
      if (unit_to_infer[imu][sensor] && inferred[imu][sensor] != nullptr) {
        unit = inferred[imu][sensor];  // from the first chunk
        sign = inferred_sign[imu][sensor];
      } else if (unit_to_infer[imu][sensor]) {
        const std::array<std::size_t, 3> columns{*slot[imu][sensor][0], *slot[imu][sensor][1],
                                                 *slot[imu][sensor][2]};
        for (const std::size_t c : columns) require_numeric(c, multi_rate);
        unit = infer_unit(static_cast<ColumnKind>(sensor + 2), median_norm(table, columns),
                          quoted_name(columns[0]), header_location(columns[0]), who, notes);
        // Sensor Logger's AccelerometerUncalibrated.csv is in g only on iOS without "Standardise
        // Units & Frames", and then with iOS' sign: a device at rest reads −1 g upwards.
        if (layout.uncalibrated_acc && sensor == 0 && unit->scale != 1.0) {
          sign = -1.0;
          notes.push_back(who +
                          " in g: Sensor Logger on iOS without \"Standardise Units & Frames\", "
                          "whose sign is the opposite of the specific force; negated");
        }
        inferred[imu][sensor] = unit;
        inferred_sign[imu][sensor] = sign;
      }
      Samples3 matrix(n, 3);
      for (std::size_t axis = 0; axis < 3; ++axis) {
        const std::size_t c = *slot[imu][sensor][axis];
        require_numeric(c, multi_rate);
        const std::vector<double>& values = table.values[c];
        const std::vector<bool>& empty = table.empty[c];
        for (Eigen::Index k = 0; k < n; ++k) {
          const double v = values[static_cast<std::size_t>(k)];
          // An empty cell of a multi-rate file: no sample of this sensor on the line (NaN).
          const bool no_sample = !empty.empty() && empty[static_cast<std::size_t>(k)];
          // Not mova::require_finite: the message needs the file line of the cell.
          if (!no_sample && !std::isfinite(v)) {
            throw InputError("non-finite value '" + number_text(v) + "' in a sensor column",
                             cell_location(c, k),
                             "sensor samples must be finite: remove the line, or repair the "
                             "value; a line without a sample of this sensor (a multi-rate file) "
                             "leaves its three cells empty");
          }
          matrix(k, static_cast<Eigen::Index>(axis)) = sign * v * unit->scale;
        }
        release(c);
      }
      const bool overridden = !(sensor == 0   ? options.acc_unit
                                : sensor == 1 ? options.gyr_unit
                                              : options.mag_unit)
                                   .empty();
      const std::string& suffix = roles[*slot[imu][sensor][0]].suffix;
      if (overridden) {
        notes.push_back(who + " read as " + std::string(unit->words) + " (stated in the options" +
                        (suffix.empty() ? "" : "; the header said '" + suffix + "'") + ")");
      } else if (suffix.empty() && !unit_to_infer[imu][sensor]) {
        notes.push_back(who + " has no unit suffix: assumed " + std::string(unit->words));
      }
      if (unit->scale != 1.0) {
        notes.push_back(who + " converted from " + std::string(unit->words) + " to " +
                        (sensor == 0 ? std::string("m/s² (1 g = 9.80665 m/s², standard gravity)")
                         : sensor == 1 ? std::string("rad/s")
                                       : std::string("µT")));
      }
      if (sensor == 0) {
        samples.acc = std::move(matrix);
        samples.acc_unit = unit->raw ? AccUnit::kCounts : AccUnit::kMetersPerSecond2;
      } else if (sensor == 1) {
        samples.gyr = std::move(matrix);
        samples.gyr_unit = unit->raw ? GyrUnit::kCounts : GyrUnit::kRadPerSecond;
      } else {
        samples.mag = std::move(matrix);
        samples.mag_unit = unit->raw ? MagUnit::kArbitrary : MagUnit::kMicroTesla;
      }
    }
  }
  if (const auto& motion = layout.device_motion) {
    // thesis: the accelerometer measures the specific force, +|g| upwards at rest. CoreMotion's
    // userAcceleration and gravity are in g and sum to what the accelerometer reads, with the
    // opposite sign (at rest, screen up, gravity = (0, 0, −1) g: Apple's UIAcceleration and
    // CMDeviceMotion documentation), hence f = −(user + gravity) · g0.
    const double scale = motion->in_g ? -kStandardGravity : -1.0;
    Samples3 force(n, 3);
    for (std::size_t axis = 0; axis < 3; ++axis) {
      for (const std::size_t c : {motion->user[axis], motion->gravity[axis]}) require_numeric(c);
      for (Eigen::Index k = 0; k < n; ++k) {
        const auto row = static_cast<std::size_t>(k);
        const double sum =
            table.values[motion->user[axis]][row] + table.values[motion->gravity[axis]][row];
        if (!std::isfinite(sum)) {
          throw InputError("non-finite userAcceleration or gravity value",
                           cell_location(motion->user[axis], k),
                           "sensor samples must be finite: remove the line, or repair the value");
        }
        force(k, static_cast<Eigen::Index>(axis)) = scale * sum;
      }
    }
    recording.imus[0].acc = std::move(force);
    recording.imus[0].acc_unit = AccUnit::kMetersPerSecond2;
    for (std::size_t axis = 0; axis < 3; ++axis) {
      release(motion->user[axis]);
      release(motion->gravity[axis]);
    }
    notes.push_back(
        "iOS CoreMotion device motion: the accelerometer is the specific force −(userAcceleration "
        "+ gravity)" +
        std::string(motion->in_g ? " × 9.80665 m/s² (" +
                                       std::string(motion->unit_stated ? "" : "unit g assumed, ") +
                                       "CoreMotion's unit)"
                                 : " (in m/s², as the names say)") +
        ", columns " + quoted_name(motion->user[0]) + " … and " + quoted_name(motion->gravity[0]) +
        " …: CoreMotion gives both with the opposite sign (gravity = (0, 0, −1) g at rest, screen "
        "up); its attitude quaternion [w x y z], kept as extra columns, maps device to reference "
        "frame (Z vertical), so it turns this specific force to (0, 0, +9.81) m/s² at rest");
  }
  if (n_imus == 0) {
    notes.push_back("no sensor columns: loaded as a table of extra columns");
  }

  // Extra columns.
  for (std::size_t c = 0; c < n_columns; ++c) {
    if (roles[c].kind != ColumnKind::kExtra || layout.consumed[c] || dropped[c]) continue;
    if (first && table.bad_count[c] == n) {
      dropped[c] = true;
      notes.push_back("column '" + table.names[c] + "' dropped: it holds no numbers");
      continue;
    }
    // A multi-rate file leaves cells empty on the lines of other sensors: NaN there.
    if (const auto bad = first_bad_cell(c, multi_rate)) {
      throw InputError(bad_value(*bad), cell_location(c, bad->row),
                       "write a number (or nan) in every cell of a numeric column");
    }
    recording.extra.push_back(
        ExtraColumn{table.names[c], Eigen::Map<const Eigen::VectorXd>(table.values[c].data(), n)});
    release(c);
  }
  if (multi_rate) {
    return merge_sensor_lines(std::move(recording), own_rows[0], table.line_of_row,
                              file_names[*time_column], options);
  }
  return recording;
}

Recording read_csv_table(std::string_view text, Table table, const std::string& format,
                         const ReadOptions& options) {
  CsvConverter converter(std::move(table), format, options);
  RowReader rows = converter.row_reader();
  rows.add(text);
  rows.finish();
  return converter.convert(0);
}

// Inflates the rest of `text`, throwing its error if it has one.
void throw_source_error_first(TextSource& text) {
  std::string chunk;
  while (text.next(chunk)) {
  }
}

Recording read_csv_file(const std::filesystem::path& path, const ReadOptions& options) {
  TextSource text(path, options.max_decompressed_bytes);
  try {
    std::string head;
    CsvConverter converter(first_lines(text, head, path, options), text.gzip() ? "csv.gz" : "csv",
                           options);
    RowReader rows = converter.row_reader();
    // A plain file's size tells roughly how many rows it holds: reserved once, the columns need
    // not grow by doubling (which would need half as much again for a moment).
    if (!text.gzip() && !head.empty()) {
      std::error_code ec;
      const auto size = std::filesystem::file_size(path, ec);
      const auto lines = std::count(head.begin(), head.end(), '\n');
      if (!ec && lines > 1) {
        rows.reserve(
            static_cast<std::size_t>(static_cast<double>(size) / static_cast<double>(head.size()) *
                                         static_cast<double>(lines) * 1.02 +
                                     16));
      }
    }
    rows.add(head);
    head = std::string();
    std::string chunk;
    while (text.next(chunk)) rows.add(chunk);
    rows.finish();
    return converter.convert(0);
  } catch (const InputError&) {
    // A damaged or oversized .gz is reported as such, as when the file was inflated before
    // parsing: its broken text would otherwise be reported as a malformed table.
    throw_source_error_first(text);
    throw;
  }
}

}  // namespace detail

Recording read_csv(const std::filesystem::path& path, const ReadOptions& options) {
  options.validate();
  return detail::read_csv_file(path, options);
}

}  // namespace mova::io

namespace mova::io::detail {

namespace {

// The sample values of a recording as one matrix, a column per channel: each IMU's
// accelerometer, gyroscope and magnetometer (those present), then the extra columns.
Eigen::MatrixXd channel_matrix(const Recording& recording) {
  Eigen::Index m = static_cast<Eigen::Index>(recording.extra.size());
  for (const ImuSamples& imu : recording.imus) {
    for (const Samples3* sensor : {&imu.acc, &imu.gyr, &imu.mag}) m += sensor->rows() > 0 ? 3 : 0;
  }
  Eigen::MatrixXd values(recording.size(), m);
  Eigen::Index c = 0;
  for (const ImuSamples& imu : recording.imus) {
    for (const Samples3* sensor : {&imu.acc, &imu.gyr, &imu.mag}) {
      if (sensor->rows() == 0) continue;
      values.middleCols(c, 3) = *sensor;
      c += 3;
    }
  }
  for (const ExtraColumn& column : recording.extra) values.col(c++) = column.values;
  return values;
}

// A recording shaped as `shape` (IMUs, the sensors it has samples of, units, extra names,
// provenance) holding `values` (channel_matrix's columns) at `t`.
Recording from_channels(const Recording& shape, Eigen::VectorXd t, const Eigen::MatrixXd& values) {
  Recording out;
  out.t_s = std::move(t);
  out.imus.resize(shape.imus.size());
  Eigen::Index c = 0;
  for (std::size_t i = 0; i < shape.imus.size(); ++i) {
    const ImuSamples& from = shape.imus[i];
    ImuSamples& imu = out.imus[i];
    imu.acc_unit = from.acc_unit;
    imu.gyr_unit = from.gyr_unit;
    imu.mag_unit = from.mag_unit;
    for (const auto& [source, target] :
         {std::pair{&from.acc, &imu.acc}, std::pair{&from.gyr, &imu.gyr},
          std::pair{&from.mag, &imu.mag}}) {
      if (source->rows() == 0) continue;
      *target = values.middleCols(c, 3);
      c += 3;
    }
  }
  for (const ExtraColumn& column : shape.extra) {
    out.extra.push_back(ExtraColumn{column.name, values.col(c++)});
  }
  out.provenance = shape.provenance;
  return out;
}

// The fewest samples of a stream's first chunk (which decides the layout).
constexpr std::size_t kFirstChunkRows = 1000;

// The upper bound of resampled samples (as resample() has it).
constexpr double kMaxStreamedResampled = 1e9;
constexpr double kMaxStreamedUpsampling = 1000.0;

}  // namespace

struct CsvStream::Impl {
  ReadOptions options;
  std::string source;
  std::unique_ptr<TextSource> text;
  std::optional<CsvConverter> converter;
  std::optional<RowReader> rows;
  Eigen::Index rows_before = 0;  // data rows of the chunks converted so far
  std::vector<std::string> notes;
  std::optional<Recording> pending;  // the first chunk's samples, read by open()
  bool text_done = false;
  bool finished = false;
  double median_dt = 0.0;  // [s] of the first chunk: the gap check's period
  double nominal_rate_hz = 0.0;
  bool have_prev = false;  // the last sample read (time order across chunks)
  double prev_t = 0.0;
  // Cropping.
  bool cropped = false;
  Eigen::Index total = 0;  // samples read
  Eigen::Index kept = 0;   // samples inside from_s .. to_s
  Eigen::Index first_kept = -1;
  Eigen::Index last_kept = -1;
  double first_t = 0.0;  // span of the samples read, for the crop's message
  double last_t = 0.0;
  // The last kept sample (gap check and interpolation bracket across chunks).
  double prev_kept_t = 0.0;
  Eigen::RowVectorXd prev_kept_values;
  Recording shape;  // the last kept sample: the layout of the resampled tail
  // Resampling.
  double fs = 0.0;
  double t0 = 0.0;
  Eigen::Index next_k = 0;

  // Reads the next chunk into the table; false at the end of the text.
  std::string chunk;  // the text of the chunk last read (its memory is reused)

  bool read_chunk() {
    try {
      if (!text->next(chunk)) return false;
      rows->clear_rows(rows_before);
      rows->add(chunk);
      rows->finish();
    } catch (const InputError&) {
      throw_source_error_first(*text);
      throw;
    }
    return true;
  }

  [[noreturn]] void time_error(const std::string& what, Eigen::Index k, std::string_view fix) {
    const auto& lines = converter->table.line_of_row;
    throw InputError(what,
                     Location{source,
                              lines[static_cast<std::size_t>(k)],
                              {},
                              converter->time_name(),
                              rows_before + k},
                     std::string(fix));
  }

  // Time order within the chunk and across its start.
  void check_order(const Recording& part) {
    if (!converter->has_time_column()) return;
    const std::string what = " in the time column";
    for (Eigen::Index k = 0; k < part.size(); ++k) {
      const double t = part.t_s(k);
      if (!std::isfinite(t)) {
        time_error("non-finite time stamp (" + format_number(t, 9) + ")" + what, k, kTimeOrderFix);
      }
      const double before = k > 0 ? part.t_s(k - 1) : prev_t;
      if ((k > 0 || have_prev) && !(t > before)) {
        time_error(std::string(t == before ? "repeated" : "decreasing") + " time stamp (" +
                       format_number(t, 9) + " s after " + format_number(before, 9) + " s)" + what +
                       ": time stamps must increase strictly",
                   k, kTimeOrderFix);
      }
    }
    have_prev = part.size() > 0 || have_prev;
    if (part.size() > 0) prev_t = part.t_s(part.size() - 1);
  }

  // Gaps between the kept samples [lo, hi) of the chunk and the kept sample before them.
  void check_gaps(const Recording& part, Eigen::Index lo, Eigen::Index hi) {
    if (!converter->has_time_column()) return;
    const double resample_gap = TimingOptions{}.gap_periods;
    for (Eigen::Index k = lo; k < hi; ++k) {
      if (k == lo && kept == 0) continue;
      const double before = k > lo ? part.t_s(k - 1) : prev_kept_t;
      const double dt = part.t_s(k) - before;
      if (!options.allow_gaps && dt > options.max_gap_periods * median_dt) {
        char what[220];
        std::snprintf(what, sizeof what,
                      "a gap of %.6g s in the time stamps, from %.3f s to %.3f s (%.3g median "
                      "sample periods of the file's first block; the first gap found)",
                      dt, before, part.t_s(k), dt / median_dt);
        time_error(what, k, kGapFix);
      }
      if (options.resample && dt > resample_gap * median_dt) {
        time_error("cannot resample across a gap of " + format_number(dt, 6) + " s (from " +
                       format_number(before, 6) + " s to " + format_number(part.t_s(k), 6) +
                       " s): the interpolated samples would be invented",
                   k, "split the recording at its gaps (io::split) and resample each part");
      }
    }
  }

  // The grid points t0 + k / fs up to `t_end` (inclusive), interpolated linearly between the
  // kept sample before the chunk and the chunk's samples, as interpolate_rows does.
  Recording resample_part(const Recording& part) {
    const Eigen::MatrixXd values = channel_matrix(part);
    const Eigen::Index n = part.size();
    const bool bracket = kept > part.size();  // a kept sample before this chunk
    auto t_at = [&](Eigen::Index j) { return j < 0 ? prev_kept_t : part.t_s(j); };
    auto v_at = [&](Eigen::Index j, Eigen::Index c) {
      return j < 0 ? prev_kept_values(c) : values(j, c);
    };
    std::vector<double> grid;
    const double t_last = part.t_s(n - 1);
    // Counted in double first, as resample() does: an absurd rate is refused before its grid
    // is made (at 1e300 Hz, t0 + k / fs never passes t_last).
    limit_resampled(std::floor((t_last - t0) * fs) + 1.0);
    for (Eigen::Index k = next_k;; ++k) {
      const double x = t0 + static_cast<double>(k) / fs;
      if (x > t_last) break;
      grid.push_back(x);
    }
    Eigen::MatrixXd out(static_cast<Eigen::Index>(grid.size()), values.cols());
    // A table of time stamps only (no sensor, no extra column): nothing to interpolate (and
    // no row of an empty matrix to take).
    const bool no_channels = values.cols() == 0;
    Eigen::Index j = bracket ? -1 : 0;
    const Eigen::Index last = n - 1;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const double x = grid[i];
      const auto row = static_cast<Eigen::Index>(i);
      while (j < last && t_at(j + 1) <= x) ++j;
      if (no_channels) continue;
      if (j == last) {
        out.row(row) = values.row(last);
        continue;
      }
      // Same operation order as numpy.interp (and interpolate_rows).
      const double dx = t_at(j + 1) - t_at(j);
      for (Eigen::Index c = 0; c < values.cols(); ++c) {
        const double slope = (v_at(j + 1, c) - v_at(j, c)) / dx;
        out(row, c) = slope * (x - t_at(j)) + v_at(j, c);
        if (x == t_at(j)) out(row, c) = v_at(j, c);
      }
    }
    next_k += static_cast<Eigen::Index>(grid.size());
    Recording resampled = from_channels(
        part,
        Eigen::Map<const Eigen::VectorXd>(grid.data(), static_cast<Eigen::Index>(grid.size())),
        out);
    if (no_channels) {
      prev_kept_values.resize(0);
    } else {
      prev_kept_values = values.row(last);
    }
    return resampled;
  }

  // Throws ConfigError when `count` grid samples (from t0) are more than allowed.
  void limit_resampled(double count) const {
    const double limit = std::min(
        kMaxStreamedResampled, std::max(1e6, kMaxStreamedUpsampling * static_cast<double>(kept)));
    if (!(count <= limit)) {
      throw ConfigError("resampling at " + fmt(fs) + " Hz gives more than " +
                        format_number(limit, 6) + " samples (the larger of 1e6 and " +
                        format_number(kMaxStreamedUpsampling, 6) + " × the " +
                        std::to_string(kept) + " samples read, at most " +
                        format_number(kMaxStreamedResampled, 6) +
                        "). Fix: choose a rate (ReadOptions::rate_hz) of at most " +
                        format_number(kMaxStreamedUpsampling / median_dt, 6) + " Hz");
    }
  }

  // The chunk's samples checked, cropped and resampled (possibly none).
  Recording process(Recording part) {
    const bool first = total == 0;
    check_order(part);
    if (first) {
      if (converter->has_time_column()) {
        median_dt = time_steps(part.t_s, options.max_gap_periods).median_dt;
        nominal_rate_hz = 1.0 / median_dt;
      } else {
        nominal_rate_hz = options.rate_hz;
        median_dt = 1.0 / options.rate_hz;
      }
      first_t = part.t_s(0);
    }
    const Eigen::Index n = part.size();
    if (n > 0) last_t = part.t_s(n - 1);
    const double* t = part.t_s.data();
    const auto lo = static_cast<Eigen::Index>(std::lower_bound(t, t + n, options.from_s) - t);
    const auto hi = static_cast<Eigen::Index>(std::upper_bound(t, t + n, options.to_s) - t);
    check_gaps(part, lo, std::max(lo, hi));
    part.nominal_rate_hz = nominal_rate_hz;
    part.provenance.notes = notes;
    if (hi > lo) {
      if (first_kept < 0) first_kept = total + lo;
      last_kept = total + hi - 1;
    }
    total += n;
    if (hi <= lo) return slice_samples(part, 0, 0);
    if (lo > 0 || hi < n) part = slice_samples(part, lo, hi);
    const bool first_kept_chunk = kept == 0;
    kept += part.size();
    const double last_kept_t = part.t_s(part.size() - 1);
    shape = slice_samples(part, part.size() - 1, part.size());
    Recording out;
    if (options.resample) {
      if (first_kept_chunk) {
        t0 = part.t_s(0);
        fs = options.rate_hz > 0.0 ? options.rate_hz : std::max(1.0, std::round(1.0 / median_dt));
      }
      out = resample_part(part);
      out.nominal_rate_hz = fs;
      out.resampled = true;
    } else {
      prev_kept_values.resize(0);
      out = std::move(part);
    }
    prev_kept_t = last_kept_t;
    return out;
  }

  // The checks and notes that need the end; the resampled samples after the last chunk.
  Recording finish() {
    Recording tail;
    if (cropped && kept < 2) {
      throw InputError("the time range " + format_number(options.from_s, 6) + " .. " +
                           format_number(options.to_s, 6) + " s holds " + std::to_string(kept) +
                           " sample(s); the recording spans " + format_number(first_t, 6) + " .. " +
                           format_number(last_t, 6) + " s",
                       Location{source, {}, {}, "t_s", {}},
                       "choose a range (ReadOptions::from_s and ReadOptions::to_s) inside the "
                       "recording, with at least two samples");
    }
    if (cropped && (first_kept > 0 || last_kept < total - 1)) {
      char note[160];
      std::snprintf(note, sizeof note, "cropped to %.6g .. %.6g s: samples %ld to %ld of %ld kept",
                    options.from_s, options.to_s, static_cast<long>(first_kept),
                    static_cast<long>(last_kept), static_cast<long>(total));
      notes.emplace_back(note);
    }
    if (options.resample) {
      // The grid's last points, within resample()'s tolerance of the last sample: the last
      // sample's values (the grid stops there).
      const double t_end = prev_kept_t;
      const double count = std::floor((t_end - t0) * fs * (1.0 + 1e-12)) + 1.0;
      if (!(count >= 2.0)) {
        const double span = t_end - t0;
        throw ConfigError("resampling at " + fmt(fs) + " Hz over the recording's span of " +
                          format_number(span, 6) + " s gives " + format_number(count, 6) +
                          " sample; at least 2 are needed. Fix: choose a rate "
                          "(ReadOptions::rate_hz) above " +
                          format_number(1.0 / span, 6) + " Hz");
      }
      const auto n = static_cast<Eigen::Index>(count);
      if (n > next_k) {
        Eigen::VectorXd t(n - next_k);
        Eigen::MatrixXd values(n - next_k, prev_kept_values.size());
        for (Eigen::Index k = next_k; k < n; ++k) {
          t(k - next_k) = std::min(t0 + static_cast<double>(k) / fs, t_end);
          if (prev_kept_values.size() > 0) values.row(k - next_k) = prev_kept_values;
        }
        tail = from_channels(shape, std::move(t), values);
        tail.nominal_rate_hz = fs;
        tail.resampled = true;
        next_k = n;
      }
      char note[160];
      std::snprintf(note, sizeof note,
                    "resampled by linear interpolation onto t0 + k / %.6g Hz (%ld samples, "
                    "from %ld)",
                    fs, static_cast<long>(next_k), static_cast<long>(kept));
      notes.emplace_back(note);
    }
    tail.provenance.notes = notes;
    return tail;
  }
};

CsvStream::CsvStream(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CsvStream::~CsvStream() = default;

std::unique_ptr<CsvStream> CsvStream::open(const std::filesystem::path& path,
                                           const ReadOptions& options, std::size_t chunk_bytes) {
  auto impl = std::make_unique<Impl>();
  Impl& s = *impl;
  s.options = options;
  s.source = path.string();
  s.cropped = std::isfinite(options.from_s) || std::isfinite(options.to_s);
  s.text = std::make_unique<TextSource>(path, options.max_decompressed_bytes, chunk_bytes);
  try {
    std::string head;
    s.converter.emplace(first_lines(*s.text, head, path, options),
                        s.text->gzip() ? "csv.gz" : "csv", options);
    s.converter->streaming = true;
    s.rows.emplace(s.converter->row_reader());
    s.rows->add(head);
    // The first chunk decides the layout: at least kFirstChunkRows samples (or the whole file),
    // however small the chunks, so that its medians are those of many samples.
    std::string chunk;
    while (s.converter->table.rows() < kFirstChunkRows && s.text->next(chunk)) {
      s.rows->add(chunk);
    }
    s.rows->finish();
  } catch (const InputError&) {
    throw_source_error_first(*s.text);
    throw;
  }
  Recording first;
  try {
    first = s.converter->convert(0);
  } catch (const NotStreamable&) {
    return nullptr;
  }
  s.notes = first.provenance.notes;
  const auto n = first.size();
  s.pending = s.process(std::move(first));
  s.rows_before = n;
  return std::unique_ptr<CsvStream>(new CsvStream(std::move(impl)));
}

bool CsvStream::next(Recording& part) {
  Impl& s = *impl_;
  while (true) {
    if (s.pending) {
      part = std::move(*s.pending);
      s.pending.reset();
      if (part.size() > 0) return true;
      continue;
    }
    if (s.finished) break;
    if (!s.text_done && s.read_chunk()) {
      Recording converted = s.converter->convert(s.rows_before);
      const auto n = converted.size();
      s.pending = s.process(std::move(converted));
      s.rows_before += n;
      continue;
    }
    s.text_done = true;
    s.finished = true;
    s.pending = s.finish();
  }
  part = Recording{};
  return false;
}

const std::vector<std::string>& CsvStream::notes() const { return impl_->notes; }

}  // namespace mova::io::detail
