#pragma once
/// @file
/// @brief Reading recordings: CSV (.csv, .csv.gz) with unit-suffixed column names, phyphox and
///        Sensor Logger export folders. Values are converted to the stored units of
///        mova::Recording on entry; every conversion and assumption is a provenance note.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <string>

#include "mova/core/recording.hpp"

namespace mova::io {

/// @brief How to read a recording. The defaults read every file that follows the naming rules.
struct ReadOptions {
  /// File column name (matched case-insensitively, trimmed) → the name to use instead, e.g.
  /// {"AccX", "acc_x_g"} or {"Zeit", "t_s"}. Applied before the columns are recognised.
  std::map<std::string, std::string> rename;
  /// Unit of every accelerometer column, overriding the header: "" (from the header), "m_s2",
  /// "mps2", "g" (× 9.80665 m/s²) or "counts".
  std::string acc_unit;
  /// Unit of every gyroscope column: "" (from the header), "rad_s", "radps", "deg_s", "dps",
  /// "counts".
  std::string gyr_unit;
  /// Unit of every magnetometer column: "" (from the header), "uT", "nT", "gauss", "au".
  std::string mag_unit;
  /// [Hz] the sampling rate, ≥ 0 (0 = none): for a file without a time column, t = k / rate;
  /// with `resample`, the rate of the grid. A file with time stamps otherwise ignores it (noted).
  double rate_hz = 0.0;
  /// Interpolate linearly onto t0 + k / fs (read_recording only): fs = rate_hz when given,
  /// else the median rate rounded to 1 Hz (see resample()). Noted in the provenance.
  bool resample = false;
  /// Accept gaps longer than max_gap_periods in any sensor stream (they are listed by
  /// analyse_timing); otherwise such a gap is an InputError. An accepted gap of one sensor of
  /// an export leaves that sensor NaN inside it (see merge_streams).
  bool allow_gaps = false;
  double max_gap_periods = 5.0;  ///< [median sample periods] longest accepted step, > 1
  /// [s] keep only the samples with from_s <= t <= to_s (read_recording only; t as read, i.e.
  /// from 0 for epoch-based clocks), applied before gaps are checked and before resampling, so
  /// that a gap outside the range does not matter. Not NaN; from_s <= to_s.
  double from_s = -std::numeric_limits<double>::infinity();
  double to_s = std::numeric_limits<double>::infinity();
  char delimiter = '\0';  ///< field separator; '\0' = ',' unless the header has only ';' or tab
  /// Numbers may be written "1,5". Always so when the separator is not ',' (phyphox's tab and
  /// semicolon exports, European spreadsheets); with the separator ',' it is a ConfigError.
  bool decimal_comma = false;
  /// [bytes] the most a gzip-compressed file may inflate to, > 0 (default 2 GiB): a few MB of
  /// .gz can hold gigabytes of text, so inflation stops at this size with an InputError. Raise
  /// it for a genuine larger recording.
  std::uint64_t max_decompressed_bytes = std::uint64_t{2} << 30;
  /// [bytes] the longest cell of a data line, > 0 (default 1 MiB; a number needs a few dozen):
  /// a longer one is an InputError (a damaged or binary file), and is not copied into messages.
  std::size_t max_cell_bytes = std::size_t{1} << 20;
  /// Accept acceleration with gravity removed (phyphox "Linear Acceleration", Sensor Logger's
  /// Accelerometer.csv without Gravity.csv) for a command that does not need the accelerometer
  /// (`mova info`, `mova stats`): it is kept as the extra columns linear_acc_{x,y,z}_m_s2, never
  /// as the accelerometer, and noted. Otherwise (default) such a file is an InputError, since
  /// orientation, calibration and tremor need the specific force.
  bool accept_linear_acceleration = false;

  /// @brief Throws mova::ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Read a recording, choosing the reader from the path: a `.csv` or `.csv.gz` file
///        (read_csv), a phyphox export folder (read_phyphox) or a Sensor Logger export folder
///        (read_sensor_logger).
/// @param path file or folder
/// @param options column names, units, rate, gap policy
/// @return the recording in stored units, with time stamps [s] from 0 for epoch-based clocks
/// @throws mova::InputError naming the file, line, column and a fix for malformed input
[[nodiscard]] Recording read_recording(const std::filesystem::path& path,
                                       const ReadOptions& options = {});

/// @brief Read a CSV (or gzip-compressed CSV) file with one header line.
///
/// gzip data are recognised by their first bytes (1f 8b), whatever the name; concatenated
/// members and zero padding after the last are accepted. Lines end in LF or CRLF (CR only is an
/// InputError); a UTF-8 byte-order mark is skipped. A field that starts with '"' is quoted (the
/// separator is data inside it, "" is a quote). With a separator other than ',' a decimal comma
/// is read ("9,81"). Numbers follow strtod: a leading '+', exponents, nan and inf; an underflow
/// reads as ±0, an overflow (beyond ±1.8e308) is an InputError. timestamp_ms / timestamp_ns are
/// subtracted as 64-bit integers when every cell is one (also written "+…" or "….0").
///
/// Columns recognised (case-insensitive): time `t`, `t_s`, `time_s` [s], `timestamp_ms`,
/// `timestamp_ns` (made relative to the first sample); `acc[1|2]_{x,y,z}_{m_s2,mps2,g,counts}`,
/// `gyr|gyro[1|2]_{x,y,z}_{rad_s,radps,deg_s,dps,counts}`,
/// `mag[1|2]_{x,y,z}_{uT,nT,gauss,au}`. The names of known apps and datasets are read too, each
/// noted: phyphox (`"Time (s)"`, `"Acceleration x (m/s^2)"`, `(g)`, `"Gyroscope x (deg/s)"`),
/// EuRoC/ASL (`#timestamp [ns]`, `w_RS_S_x [rad s^-1]`, `a_RS_S_x [m s^-2]`), logger styles
/// (`AccX`, `Accel_X`, `GyroX (dps)`; an accelerometer or magnetometer without a unit takes it
/// from the median norm of its samples, a gyroscope without one is an InputError), per-sensor
/// `x, y, z` files named after their sensor (Sensor Logger's `seconds_elapsed` is the time), a
/// time column without a unit (`timestamp`, `time`: s, ms, µs or ns by its median step), and
/// iOS CoreMotion device motion (`user_acc_x_g` / `userAcceleration.x` + `gravity_x_g`: the
/// accelerometer is −(user + gravity) · 9.80665 m/s²). Gravity-removed acceleration
/// (`"Linear Acceleration x (m/s^2)"`) is an InputError unless
/// ReadOptions::accept_linear_acceleration. Every other numeric column is kept in
/// Recording::extra (NaN allowed); an entirely non-numeric one is dropped with a note. A file
/// without sensor columns loads as a recording with only extra columns (for system
/// identification data).
///
/// The text is read (and inflated) on a second thread and parsed chunk by chunk: the whole
/// text is never in memory. io::RecordingStream reads such a file block by block; there the
/// first chunk decides what the whole file decides here (an inferred unit, the median period
/// of the gap check and the nominal rate): docs/file-formats.md, Reading speed and reading in
/// blocks.
/// @param path `.csv` or `.csv.gz`
/// @param options see ReadOptions
[[nodiscard]] Recording read_csv(const std::filesystem::path& path,
                                 const ReadOptions& options = {});

/// @brief Read a phyphox export folder (one CSV per sensor: Accelerometer.csv,
///        Gyroscope.csv, Magnetometer.csv; comma, tab or semicolon separated, decimal point or
///        comma; the file's own column names appear in error messages; ReadOptions::rename
///        renames on top of the app's names). Gyroscope and magnetometer are interpolated onto the
///        accelerometer's time stamps within the common time span; samples outside it are trimmed
///        (noted).
/// @param folder the unzipped export
/// @param options rate/gap/unit options (column names are phyphox's)
[[nodiscard]] Recording read_phyphox(const std::filesystem::path& folder,
                                     const ReadOptions& options = {});

/// @brief Read a Sensor Logger export folder (TotalAcceleration.csv — the specific force,
///        including gravity — Gyroscope.csv, Magnetometer.csv; columns `time` [ns, epoch],
///        `seconds_elapsed`, `z`, `y`, `x`). Merged onto the accelerometer's time stamps as in
///        read_phyphox. Without TotalAcceleration.csv the specific force is
///        AccelerometerUncalibrated.csv (g with iOS' sign or m/s², told by its norm), else
///        Accelerometer.csv + Gravity.csv with the sign that Metadata.csv's platform and
///        standardisation give (an InputError without it). A folder with only Accelerometer.csv
///        (gravity removed) is an InputError, unless ReadOptions::accept_linear_acceleration,
///        which keeps it as the extra columns linear_acc_*: orientation and calibration need the
///        specific force.
/// @param folder the unzipped export
/// @param options rate/gap/unit options
[[nodiscard]] Recording read_sensor_logger(const std::filesystem::path& folder,
                                           const ReadOptions& options = {});

}  // namespace mova::io
