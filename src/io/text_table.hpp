#pragma once
// Internal to src/io: loading text (plain or gzip), splitting a delimited table, parsing numbers,
// linear interpolation and atomic file writing, shared by the readers and writers.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/io/reader.hpp"

namespace mova::io::detail {

/// The whole content of a file; `.gz` files are inflated chunk by chunk. Throws InputError naming
/// the file when it cannot be opened or the compressed stream is damaged or truncated.
std::string load_text(const std::filesystem::path& path);

/// Lower-case ASCII copy.
std::string to_lower(std::string_view text);
/// Without surrounding spaces, tabs, carriage returns and one pair of quotes.
std::string_view trim_field(std::string_view field);

/// A cell that did not parse as a number.
struct BadCell {
  std::int64_t line = 0;  ///< 1-based line in the file
  std::int64_t row = 0;   ///< 0-based data row (= sample index)
  std::string text;       ///< the cell, trimmed
};

/// A delimited table with one header line, parsed column by column.
struct Table {
  std::string source;                           ///< file name for messages
  char delimiter = ',';                         ///< the separator that was used
  std::vector<std::string> names;               ///< header names, trimmed, as in the file
  std::vector<std::vector<double>> values;      ///< one vector per column (NaN where bad)
  std::vector<std::vector<std::int64_t>> ints;  ///< integer parse of the columns asked for
  std::vector<bool> ints_exact;                 ///< per asked-for column: every cell was an integer
  std::vector<std::optional<BadCell>> first_bad;  ///< first non-numeric cell per column
  std::vector<std::int64_t> bad_count;            ///< number of non-numeric cells per column
  std::vector<std::int64_t> line_of_row;          ///< 1-based file line of each data row
  std::int64_t header_line = 1;                   ///< 1-based line of the header
  [[nodiscard]] std::size_t rows() const { return line_of_row.size(); }
};

/// Header of `text`: the names and, when `delimiter` is 0, the detected separator (',' unless the
/// header has none and has ';' or a tab). Throws InputError for an empty file.
Table read_header(std::string_view text, const std::string& source, char delimiter);

/// Parse the data rows of `text` into `table` (which read_header filled). Columns whose index is
/// in `integer_columns` are also parsed as 64-bit integers into table.ints (exact for epoch ns).
/// Ragged rows throw InputError with the line; non-numeric cells are recorded in first_bad.
void read_rows(std::string_view text, Table& table, bool decimal_comma,
               const std::vector<std::size_t>& integer_columns);

/// numpy.interp-compatible linear interpolation of the rows of `values` (N×k, one row per
/// sample at `t`) onto `t_new`; `t` strictly increasing and t_new inside [t(0), t(N-1)].
Eigen::MatrixXd interpolate_rows(const Eigen::VectorXd& t, const Eigen::MatrixXd& values,
                                 const Eigen::VectorXd& t_new);

/// Median of a copy of `values` (the mean of the two middle ones for an even count).
double median(std::vector<double> values);

/// Check that `t` is finite, strictly increasing and without gaps longer than
/// `max_gap_periods` median periods (unless `allow_gaps`). `lines` (may be null) maps the sample
/// index to the file line for the message.
void check_time_stamps(const Eigen::VectorXd& t, const std::string& source,
                       const std::vector<std::int64_t>* lines, const std::string& column_name,
                       double max_gap_periods, bool allow_gaps);

/// The CSV reader on text already in memory; `format` is recorded in the provenance.
Recording read_csv_text(std::string_view text, const std::string& source, const std::string& format,
                        const ReadOptions& options);

}  // namespace mova::io::detail
