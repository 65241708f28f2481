#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "mova/core/error.hpp"
#include "mova/core/frames.hpp"
#include "mova/io/reader.hpp"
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

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string fmt(double value) {
  std::ostringstream out;
  out.precision(15);
  out << value;
  return out.str();
}

}  // namespace

void ReadOptions::validate() const {
  auto check_unit = [](const std::string& unit, ColumnKind kind) {
    if (!unit.empty() && lookup_unit(kind, unit) == nullptr) {
      throw ConfigError("the " + std::string(sensor_word(kind)) + " unit '" + unit + "' (" +
                        unit_option(kind) + ") is not known; use one of: " + known_units(kind));
    }
  };
  check_unit(acc_unit, ColumnKind::kAcc);
  check_unit(gyr_unit, ColumnKind::kGyr);
  check_unit(mag_unit, ColumnKind::kMag);
  if (!(rate_hz >= 0.0) || !std::isfinite(rate_hz)) {
    throw ConfigError(
        "the sampling rate (ReadOptions::rate_hz) must be finite and >= 0 Hz (0 = no "
        "stated rate), got " +
        fmt(rate_hz));
  }
  if (!(max_gap_periods > 1.0) || !std::isfinite(max_gap_periods)) {
    throw ConfigError("ReadOptions::max_gap_periods must be finite and > 1, got " +
                      fmt(max_gap_periods));
  }
  if (std::isnan(from_s) || std::isnan(to_s) || !(from_s <= to_s)) {
    throw ConfigError("the time range ReadOptions::from_s .. ReadOptions::to_s must be two numbers with from_s "
                      "<= to_s, got " + fmt(from_s) + " .. " + fmt(to_s));
  }
  if (decimal_comma && delimiter == ',') {
    throw ConfigError("ReadOptions::decimal_comma needs a delimiter other than ','");
  }
  if (max_decompressed_bytes == 0) {
    throw ConfigError("ReadOptions::max_decompressed_bytes must be > 0 (default 2 GiB)");
  }
  if (max_cell_bytes == 0) {
    throw ConfigError("ReadOptions::max_cell_bytes must be > 0 (default 1 MiB)");
  }
}

namespace detail {

Recording read_csv_table(std::string_view text, Table table, const std::string& format,
                         const ReadOptions& options) {
  const std::string source = table.source;
  const std::size_t n_columns = table.names.size();
  // The names as written in the file, for every message and Location; table.names become the
  // names after ReadOptions::rename (what the columns are recognised and stored as).
  const std::vector<std::string> file_names = table.names;
  auto quoted_name = [&](std::size_t column) {
    return "'" + shortened_cell(file_names[column]) + "'" +
           (table.names[column] != file_names[column]
                ? " (read as '" + shortened_cell(table.names[column]) + "')"
                : "");
  };
  auto header_location = [&](std::size_t column) {
    return Location{source,
                    table.header_line,
                    static_cast<std::int64_t>(column + 1),
                    shortened_cell(file_names[column]),
                    {}};
  };

  Recording recording;
  recording.provenance.source = source;
  recording.provenance.format = format;
  auto& notes = recording.provenance.notes;

  // ---- recognise the columns ----
  std::map<std::string, std::string> rename;
  for (const auto& [from, to] : options.rename) rename[to_lower(trim_field(from))] = to;
  std::vector<ColumnRole> roles(n_columns);
  std::vector<std::string> lower_names(n_columns);
  for (std::size_t c = 0; c < n_columns; ++c) {
    lower_names[c] = to_lower(table.names[c]);
    if (const auto it = rename.find(lower_names[c]); it != rename.end()) {
      notes.push_back("column '" + table.names[c] + "' read as '" + it->second + "'");
      table.names[c] = it->second;
      lower_names[c] = to_lower(it->second);
    }
    roles[c] = classify_column(lower_names[c]);
  }
  // A hash of the names seen: linear in the number of columns (a pairwise comparison took
  // 24 s for a header of 200 000 columns).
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
  std::optional<std::size_t> time_column;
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
  std::array<std::array<std::array<std::optional<std::size_t>, 3>, 3>, 2> slot{};
  std::array<std::array<const Unit*, 3>, 2> unit_of{};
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
  }
  if (plain && numbered) {
    throw InputError("the header mixes numbered (acc1_…) and unnumbered (acc_…) sensor columns",
                     Location{source, table.header_line, {}, {}, {}},
                     "number every sensor column (acc1_…, acc2_…) or none of them");
  }
  int n_imus = 0;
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
  if (n_imus == 2) {
    const bool first_empty = std::none_of(slot[0].begin(), slot[0].end(),
                                          [](const auto& axes) { return axes[0].has_value(); });
    if (first_empty) {
      throw InputError("there are columns for sensor 2 but none for sensor 1",
                       Location{source, table.header_line, {}, {}, {}},
                       "name the first sensor's columns acc1_…, gyr1_…");
    }
  }

  // ---- the numbers ----
  std::vector<std::size_t> integer_columns;
  if (time_column && roles[*time_column].time_rank > 0) integer_columns.push_back(*time_column);
  // A decimal comma cannot be told from a separator in a comma-separated file; with any other
  // separator (phyphox's tab and semicolon exports, European spreadsheets) "1,5" is 1.5.
  read_rows(text, table, options.decimal_comma || table.delimiter != ',', integer_columns,
            options.max_cell_bytes);
  const auto n = static_cast<Eigen::Index>(table.rows());
  if (n == 0) {
    throw InputError("the file has a header but no data lines",
                     Location{source, table.header_line, {}, {}, {}},
                     "export the recording again; it needs at least two samples");
  }
  if (n < 2) {
    throw InputError("the file has only one sample",
                     Location{source, table.line_of_row[0], {}, {}, 0},
                     "a recording needs at least two samples");
  }
  auto cell_location = [&](std::size_t column, std::int64_t row) {
    return Location{source, table.line_of_row[static_cast<std::size_t>(row)],
                    static_cast<std::int64_t>(column + 1), shortened_cell(file_names[column]), row};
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
  auto require_numeric = [&](std::size_t column) {
    if (const auto& bad = table.first_bad[column]) {
      throw InputError(bad_value(*bad), cell_location(column, bad->row), number_fix);
    }
  };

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
      const double per_second = rank == 1 ? 1e3 : 1e9;
      // Subtract in integers when possible: epoch nanoseconds exceed double's 2^53.
      if (table.ints_exact[0]) {
        const std::int64_t first = table.ints[0][0];
        for (Eigen::Index k = 0; k < n; ++k) {
          std::int64_t diff = 0;
          if (__builtin_sub_overflow(table.ints[0][static_cast<std::size_t>(k)], first, &diff)) {
            throw InputError("the time stamp is more than 2^63 units away from the first one (" +
                                 std::to_string(first) + ")",
                             cell_location(c, k),
                             "repair the time stamp; it cannot belong to the same recording");
          }
          recording.t_s(k) = static_cast<double>(diff) / per_second;
        }
      } else {
        for (Eigen::Index k = 0; k < n; ++k) {
          recording.t_s(k) = (values[static_cast<std::size_t>(k)] - values[0]) / per_second;
        }
      }
      const std::string first_text =
          table.ints_exact[0] ? std::to_string(table.ints[0][0]) : fmt(values[0]);
      notes.push_back("time from '" + table.names[c] + "' in " + (rank == 1 ? "ms" : "ns") +
                      ", made relative to the first sample (its stamp " + first_text +
                      (rank == 1 ? " ms" : " ns") + " is t = 0)");
    }
    const double median_dt =
        check_time_stamps(recording.t_s, source, table.line_of_row, file_names[c],
                          options.max_gap_periods, options.allow_gaps);
    recording.nominal_rate_hz = 1.0 / median_dt;
    if (options.rate_hz > 0.0 && !options.resample) {
      notes.push_back(
          "the stated rate " + fmt(options.rate_hz) +
          " Hz is not used: the file has time stamps ('" + table.names[c] +
          "'); ask for resampling (ReadOptions::resample) to interpolate onto that rate");
    }
  } else if (options.rate_hz > 0.0) {
    recording.t_s =
        Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1)) / options.rate_hz;
    recording.nominal_rate_hz = options.rate_hz;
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
      Samples3 matrix(n, 3);
      for (std::size_t axis = 0; axis < 3; ++axis) {
        const std::size_t c = *slot[imu][sensor][axis];
        require_numeric(c);
        const std::vector<double>& values = table.values[c];
        for (Eigen::Index k = 0; k < n; ++k) {
          const double v = values[static_cast<std::size_t>(k)];
          // Not mova::require_finite: the message needs the file line of the cell.
          if (!std::isfinite(v)) {
            throw InputError("non-finite value '" + number_text(v) + "' in a sensor column",
                             cell_location(c, k),
                             "sensor samples must be finite: remove the line, or repair the value");
          }
          matrix(k, static_cast<Eigen::Index>(axis)) = v * unit->scale;
        }
      }
      const std::string who = std::string(sensor_word(static_cast<ColumnKind>(sensor + 2))) +
                              (n_imus == 2 ? std::to_string(imu + 1) : "");
      const bool overridden = !(sensor == 0   ? options.acc_unit
                                : sensor == 1 ? options.gyr_unit
                                              : options.mag_unit)
                                   .empty();
      const std::string& suffix = roles[*slot[imu][sensor][0]].suffix;
      if (overridden) {
        notes.push_back(who + " read as " + std::string(unit->words) + " (stated in the options" +
                        (suffix.empty() ? "" : "; the header said '" + suffix + "'") + ")");
      } else if (suffix.empty()) {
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
  if (n_imus == 0) {
    notes.push_back("no sensor columns: loaded as a table of extra columns");
  }

  // Extra columns.
  for (std::size_t c = 0; c < n_columns; ++c) {
    if (roles[c].kind != ColumnKind::kExtra) continue;
    if (table.bad_count[c] == n) {
      notes.push_back("column '" + table.names[c] + "' dropped: it holds no numbers");
      continue;
    }
    if (const auto& bad = table.first_bad[c]) {
      throw InputError(bad_value(*bad), cell_location(c, bad->row),
                       "write a number (or nan) in every cell of a numeric column");
    }
    recording.extra.push_back(
        ExtraColumn{table.names[c], Eigen::Map<const Eigen::VectorXd>(table.values[c].data(), n)});
  }
  return recording;
}

Recording read_csv_file(const std::filesystem::path& path, const ReadOptions& options) {
  const LoadedText loaded = load_text(path, options.max_decompressed_bytes);
  return read_csv_table(loaded.text, read_header(loaded.text, path.string(), options.delimiter),
                        loaded.gzip ? "csv.gz" : "csv", options);
}

}  // namespace detail

Recording read_csv(const std::filesystem::path& path, const ReadOptions& options) {
  options.validate();
  return detail::read_csv_file(path, options);
}

}  // namespace mova::io
