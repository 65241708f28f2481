#pragma once
// Internal to src/io: loading text (plain or gzip), splitting a delimited table, parsing numbers,
// recognising column names, time-step statistics and linear interpolation, shared by the readers
// and writers.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/timing.hpp"

namespace mova::io::detail {

/// The content of a file and whether it was gzip data (recognised by its magic bytes 1f 8b).
struct LoadedText {
  std::string text;
  bool gzip = false;
};

/// The whole content of a file, inflated when it is gzip data (whatever its name). Throws
/// InputError naming the file when it cannot be opened, when a `.gz` file is not gzip data, when
/// the compressed stream is damaged or truncated, or when it inflates to more than
/// `max_decompressed_bytes` (ReadOptions::max_decompressed_bytes; inflation stops there).
LoadedText load_text(const std::filesystem::path& path, std::uint64_t max_decompressed_bytes);

/// At most the first `max_bytes` bytes of an uncompressed file (to look at its header).
std::string load_head(const std::filesystem::path& path, std::size_t max_bytes);

/// Lower-case ASCII copy.
std::string to_lower(std::string_view text);
/// Without surrounding spaces, tabs, carriage returns and one pair of quotes.
std::string_view trim_field(std::string_view field);

/// What a column holds, by its name.
enum class ColumnKind { kExtra, kTime, kAcc, kGyr, kMag };

/// "acc", "gyr" or "mag" for kAcc, kGyr, kMag.
std::string_view sensor_word(ColumnKind kind);

/// The meaning of a column name (see classify_column).
struct ColumnRole {
  ColumnKind kind = ColumnKind::kExtra;
  int imu = 0;         ///< 0 or 1
  int axis = 0;        ///< 0 x, 1 y, 2 z
  std::string suffix;  ///< unit suffix as written (lower case), empty when the name has none
  int time_rank = 0;   ///< 0 seconds, 1 timestamp_ms, 2 timestamp_ns (lower wins)
  bool numbered = false;
  bool vendor = false;  ///< an app's or dataset's name (column_names.hpp), not mova's own
};

/// What a lower-case header name denotes: a time name (t, t_s, time_s, timestamp_ms,
/// timestamp_ns), a sensor name <acc|gyr|gyro|mag>[1|2]_<x|y|z>[_<unit>], one of the names of
/// known apps and datasets that vendor_column_name translates (role.vendor), or an extra column.
/// The one rule for read_csv and write_recording_csv.
ColumnRole classify_column(const std::string& lower);

/// A cell as a message quotes it: at most its first 40 bytes (not cutting a UTF-8 character),
/// then "… (N bytes)".
std::string shortened_cell(std::string_view cell);

/// A cell that did not parse as a number.
struct BadCell {
  std::int64_t line = 0;      ///< 1-based line in the file
  std::int64_t row = 0;       ///< 0-based data row (= sample index)
  std::string text;           ///< the cell, trimmed, shortened_cell()
  bool out_of_range = false;  ///< a number, but beyond ±1.8e308
};

/// A delimited table with one header line, parsed column by column.
struct Table {
  std::string source;                           ///< file name for messages
  char delimiter = ',';                         ///< the separator that was used
  std::vector<std::string> names;               ///< header names, trimmed and unquoted
  std::vector<std::vector<double>> values;      ///< one vector per column (NaN where bad)
  std::vector<std::vector<std::int64_t>> ints;  ///< integer parse of the columns asked for
  std::vector<bool> ints_exact;                 ///< per asked-for column: every cell was an integer
  std::vector<std::optional<BadCell>> first_bad;    ///< first non-numeric, non-empty cell
  std::vector<std::optional<BadCell>> first_empty;  ///< first empty cell per column
  std::vector<std::int64_t> bad_count;  ///< number of non-numeric cells per column, empty ones too
  /// Per column, which rows are empty; sized (to the rows) only for a column with an empty cell.
  std::vector<std::vector<bool>> empty;
  std::vector<std::int64_t> line_of_row;  ///< 1-based file line of each data row
  std::int64_t header_line = 1;           ///< 1-based line of the header
  [[nodiscard]] std::size_t rows() const { return line_of_row.size(); }
};

/// Header of `text`: the names and, when `delimiter` is 0, the detected separator (',' unless the
/// header has none and has ';' or a tab). Throws InputError for an empty file and for CR-only
/// line breaks.
Table read_header(std::string_view text, const std::string& source, char delimiter);

/// Parses the data rows of a table chunk by chunk (whole lines, in file order, from the file's
/// start: the lines up to the header are skipped) into `table`, which read_header filled.
/// Columns whose index is in `integer_columns` are also parsed as 64-bit integers into
/// table.ints (exact for epoch ns). Ragged rows and cells longer than `max_cell_bytes` throw
/// InputError with the line; non-numeric cells are NaN, recorded in first_bad (or first_empty
/// and empty when empty).
class RowReader {
 public:
  RowReader(Table& table, bool decimal_comma, const std::vector<std::size_t>& integer_columns,
            std::size_t max_cell_bytes);
  /// The rows of the next lines.
  void add(std::string_view text);
  /// Completes table.empty to the rows read.
  void finish();
  /// Room for `rows` rows in every column.
  void reserve(std::size_t rows);
  /// Forgets the rows read so far (keeping the line count and the columns' capacity), so that
  /// the table holds the rows of the next chunks only; `rows_before` counts the data rows
  /// forgotten so far, for the sample index of messages.
  void clear_rows(std::int64_t rows_before);
  /// The 1-based number of the last line read (0 before any).
  [[nodiscard]] std::int64_t line_number() const { return line_number_; }

 private:
  Table& table_;
  bool decimal_comma_;
  std::size_t max_cell_bytes_;
  std::size_t n_columns_;
  std::vector<int> integer_slot_;
  std::int64_t line_number_ = 0;
  std::int64_t rows_before_ = 0;
};

/// The data rows of `text`, the whole file, with a RowReader.
void read_rows(std::string_view text, Table& table, bool decimal_comma,
               const std::vector<std::size_t>& integer_columns, std::size_t max_cell_bytes);

/// Parse one trimmed cell as a double (leading '+' allowed, "1,5" when `decimal_comma`;
/// underflow gives ±0 as strtod does). Returns false for anything else; `out_of_range` tells a
/// number beyond the range of a double from a non-number.
bool parse_double(std::string_view field, bool decimal_comma, double& out, bool& out_of_range);

/// Parse one trimmed cell as a 64-bit integer; a leading '+' and a trailing ".0…" are allowed.
bool parse_integer(std::string_view field, std::int64_t& out);

/// numpy.interp-compatible linear interpolation of the rows of `values` (N×k, one row per
/// sample at `t`) onto `t_new`; `t` strictly increasing, t_new increasing and inside
/// [t(0), t(N-1)] (MOVA_ENSURE).
Eigen::MatrixXd interpolate_rows(const Eigen::VectorXd& t, const Eigen::MatrixXd& values,
                                 const Eigen::VectorXd& t_new);

/// Median of a copy of `values` (the mean of the two middle ones for an even count).
double median(std::vector<double> values);

/// The steps of strictly increasing time stamps (at least two), their median and the steps
/// longer than `gap_periods` median periods.
struct TimeSteps {
  std::vector<double> dt;  ///< [s] t(k+1) − t(k)
  double median_dt = 0.0;  ///< [s]
  std::vector<TimeGap> gaps;
};
TimeSteps time_steps(const Eigen::VectorXd& t, double gap_periods);

/// What to do about a gap: every gap message ends with it.
inline constexpr std::string_view kGapFix =
    "accept the gaps and process the contiguous segments between them "
    "(ReadOptions::allow_gaps), keep a stretch without gaps (ReadOptions::from_s and "
    "ReadOptions::to_s), or write each segment to a file of its own (io::split); "
    "io::analyse_timing lists the gaps of every sensor";

/// What to do about time stamps that are not finite or do not increase strictly.
inline constexpr std::string_view kTimeOrderFix =
    "repair or remove this line: time stamps must be finite and increase strictly; sort the "
    "file by time, remove duplicated lines, or split the recording where the clock was reset";

/// Check that `t` (column `column_name` of `source`) is finite, strictly increasing and, unless
/// `allow_gaps`, without gaps longer than `max_gap_periods` median periods. `lines` (may be
/// empty) maps the sample index to the file line for the message. Returns the median step [s].
double check_time_stamps(const Eigen::VectorXd& t, const std::string& source,
                         const std::vector<std::int64_t>& lines, const std::string& column_name,
                         double max_gap_periods, bool allow_gaps);

/// The CSV reader on text already in memory whose header `table` read_header parsed; `format`
/// is recorded in the provenance. Does not validate `options` (the public readers do, once).
Recording read_csv_table(std::string_view text, Table table, const std::string& format,
                         const ReadOptions& options);

/// read_csv without validating `options`.
Recording read_csv_file(const std::filesystem::path& path, const ReadOptions& options);

/// The CSV reader chunk by chunk, RecordingStream's body for a CSV file: the header and the
/// first chunk of text decide the layout (units inferred from a median norm, the time column's
/// unit, the columns dropped for holding no numbers, the median period for the gap check and
/// the nominal rate); every chunk is then converted alike, its time stamps checked against the
/// previous chunk's, cropped to ReadOptions::from_s .. to_s and, with ReadOptions::resample,
/// interpolated onto t0 + k / fs on the fly (the bracket carried across chunks).
class CsvStream {
 public:
  /// nullptr when the file must be read whole: its first chunk shows a multi-rate file (each
  /// sensor on lines of its own, merged onto one time base).
  /// @throws InputError / ConfigError as read_recording, for what the header and first chunk show
  static std::unique_ptr<CsvStream> open(const std::filesystem::path& path,
                                         const ReadOptions& options, std::size_t chunk_bytes);
  ~CsvStream();
  CsvStream(const CsvStream&) = delete;
  CsvStream& operator=(const CsvStream&) = delete;

  /// The next samples (at least one) into `part`; false, `part` empty, at the end (after the
  /// checks that need the end: the crop's and the resampling's sample counts).
  bool next(Recording& part);
  /// The notes so far (complete once next() has returned false).
  [[nodiscard]] const std::vector<std::string>& notes() const;

  struct Impl;

 private:
  explicit CsvStream(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mova::io::detail
