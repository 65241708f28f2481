#include "text_table.hpp"

#include <fast_float/fast_float.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>

#include "column_names.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "text_source.hpp"

namespace mova::io::detail {

namespace {

using File = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

File open_file(const std::filesystem::path& path) {
  File file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) {
    throw InputError("cannot open the file", Location{path.string(), {}, {}, {}, {}},
                     "check the path and the read permission");
  }
  return file;
}

std::string read_rest(std::FILE* file, std::size_t max_bytes) {
  std::string text;
  std::array<char, 1 << 16> buffer{};
  while (text.size() < max_bytes) {
    const std::size_t want = std::min(buffer.size(), max_bytes - text.size());
    const std::size_t got = std::fread(buffer.data(), 1, want, file);
    if (got == 0) break;
    text.append(buffer.data(), got);
  }
  return text;
}

// Next line of `text` from `pos`, without the line break; advances `pos` past it.
std::string_view next_line(std::string_view text, std::size_t& pos) {
  const std::size_t start = pos;
  const void* found = std::memchr(text.data() + start, '\n', text.size() - start);
  const std::size_t end =
      found == nullptr ? text.size()
                       : static_cast<std::size_t>(static_cast<const char*>(found) - text.data());
  pos = found == nullptr ? text.size() : end + 1;
  std::string_view line = text.substr(start, end - start);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

bool is_blank(std::string_view line) {
  return std::all_of(line.begin(), line.end(), [](char c) { return c == ' ' || c == '\t'; });
}

// Split on `delimiter`. A double quote opens a quoted field (in which the delimiter is data and
// "" is a quote) only as the field's first non-blank character; anywhere else it is an
// ordinary character, so that a stray quote cannot swallow the rest of the line.
template <typename Fn>
std::size_t for_each_field(std::string_view line, char delimiter, Fn&& fn) {
  std::size_t index = 0;
  std::size_t start = 0;
  const std::size_t n = line.size();
  while (true) {
    std::size_t i = start;
    while (i < n && line[i] != delimiter && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i < n && line[i] == '"') {
      for (++i; i < n; ++i) {
        if (line[i] != '"') continue;
        if (i + 1 < n && line[i + 1] == '"') {
          ++i;  // an escaped quote
          continue;
        }
        ++i;  // the closing quote
        break;
      }
    }
    while (i < n && line[i] != delimiter) ++i;
    fn(index++, line.substr(start, i - start));
    if (i >= n) break;
    start = i + 1;
  }
  return index;
}

// A header name: trimmed, without its quotes, with "" inside a quoted name read as ".
std::string header_name(std::string_view raw) {
  std::string name(trim_field(raw));
  const auto first = raw.find_first_not_of(" \t\r");
  if (first != std::string_view::npos && raw[first] == '"') {
    for (std::size_t at = name.find("\"\""); at != std::string::npos;
         at = name.find("\"\"", at + 1)) {
      name.erase(at, 1);
    }
  }
  return name;
}

}  // namespace

bool parse_double(std::string_view field, bool decimal_comma, double& out, bool& out_of_range) {
  out_of_range = false;
  if (field.empty()) return false;
  const char* first = field.data();
  const char* last = first + field.size();
  if (*first == '+') {  // from_chars rejects a leading '+', spreadsheets write it
    ++first;
    if (first == last || *first == '+' || *first == '-') return false;  // "+-1" is no number
  }
  // fast_float (the from_chars of the C++17 standard, ~1.3× std::from_chars of GCC 12 here):
  // correctly rounded like strtod, nan and inf(inity) accepted, an underflow gives ±0 or the
  // subnormal strtod gives. A decimal comma is its decimal point when the cell has a comma, so
  // that "1.5" still reads in a ';' file, as strtod on the comma-replaced cell did.
  const char point =
      decimal_comma && std::memchr(first, ',', static_cast<std::size_t>(last - first)) ? ',' : '.';
  const fast_float::parse_options format(fast_float::chars_format::general, point);
  const auto result = fast_float::from_chars_advanced(first, last, out, format);
  if (result.ptr != last || result.ec != std::errc{}) return false;
  if (std::isinf(out)) {
    // fast_float gives ±inf for an overflow; only "inf" and "infinity" are an infinity.
    const char c = *first == '-' ? (first + 1 < last ? first[1] : '\0') : *first;
    if (c != 'i' && c != 'I') {
      out_of_range = true;
      return false;
    }
  }
  return true;
}

bool parse_integer(std::string_view field, std::int64_t& out) {
  if (!field.empty() && field.front() == '+') {
    field.remove_prefix(1);
    if (field.empty() || field.front() == '+' || field.front() == '-') return false;
  }
  // "…001.0" as a spreadsheet writes an integer.
  if (const std::size_t dot = field.find('.'); dot != std::string_view::npos) {
    const std::string_view fraction = field.substr(dot + 1);
    if (!std::all_of(fraction.begin(), fraction.end(), [](char c) { return c == '0'; })) {
      return false;
    }
    field = field.substr(0, dot);
  }
  if (field.empty()) return false;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), out);
  return error == std::errc{} && end == field.data() + field.size();
}

std::string_view sensor_word(ColumnKind kind) {
  MOVA_ENSURE(kind == ColumnKind::kAcc || kind == ColumnKind::kGyr || kind == ColumnKind::kMag,
              "sensor_word of a non-sensor column");
  return kind == ColumnKind::kAcc ? "acc" : kind == ColumnKind::kGyr ? "gyr" : "mag";
}

namespace {

// mova's own names (docs/file-formats.md).
ColumnRole classify_mova_name(const std::string& lower) {
  ColumnRole role;
  if (lower == "t" || lower == "t_s" || lower == "time_s") {
    role.kind = ColumnKind::kTime;
    return role;
  }
  if (lower == "timestamp_ms" || lower == "timestamp_ns") {
    role.kind = ColumnKind::kTime;
    role.time_rank = lower == "timestamp_ms" ? 1 : 2;
    return role;
  }
  static const std::array<std::pair<std::string_view, ColumnKind>, 4> prefixes{
      {{"acc", ColumnKind::kAcc},
       {"gyro", ColumnKind::kGyr},
       {"gyr", ColumnKind::kGyr},
       {"mag", ColumnKind::kMag}}};
  for (const auto& [prefix, kind] : prefixes) {
    if (lower.rfind(prefix, 0) != 0) continue;
    std::size_t pos = prefix.size();
    int imu = 0;
    bool numbered = false;
    if (pos < lower.size() && (lower[pos] == '1' || lower[pos] == '2')) {
      imu = lower[pos] - '1';
      numbered = true;
      ++pos;
    }
    if (pos + 1 >= lower.size() || lower[pos] != '_') return role;
    const char axis = lower[pos + 1];
    if (axis != 'x' && axis != 'y' && axis != 'z') return role;
    pos += 2;
    if (pos < lower.size() && lower[pos] != '_') return role;
    role.kind = kind;
    role.imu = imu;
    role.numbered = numbered;
    role.axis = axis - 'x';
    role.suffix = pos < lower.size() ? lower.substr(pos + 1) : std::string();
    return role;
  }
  return role;
}

}  // namespace

ColumnRole classify_column(const std::string& lower) {
  ColumnRole role = classify_mova_name(lower);
  if (role.kind != ColumnKind::kExtra) return role;
  // The names of known apps and datasets read as what they denote, so that the writer never
  // writes an extra column that would be read back as a sensor.
  if (const auto vendor = vendor_column_name(lower)) {
    role = classify_mova_name(to_lower(vendor->name));
    role.vendor = true;
  }
  return role;
}

std::string to_lower(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) {
    return static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  });
  return lower;
}

std::string_view trim_field(std::string_view field) {
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!field.empty() && is_space(field.front())) field.remove_prefix(1);
  while (!field.empty() && is_space(field.back())) field.remove_suffix(1);
  if (field.size() >= 2 && ((field.front() == '"' && field.back() == '"') ||
                            (field.front() == '\'' && field.back() == '\''))) {
    field = field.substr(1, field.size() - 2);
    while (!field.empty() && is_space(field.front())) field.remove_prefix(1);
    while (!field.empty() && is_space(field.back())) field.remove_suffix(1);
  }
  return field;
}

std::string shortened_cell(std::string_view cell) {
  constexpr std::size_t kShown = 40;
  if (cell.size() <= kShown) return std::string(cell);
  std::size_t cut = kShown;
  while (cut > 0 && (static_cast<unsigned char>(cell[cut]) & 0xC0) == 0x80) --cut;
  return std::string(cell.substr(0, cut)) + "… (" + std::to_string(cell.size()) + " bytes)";
}

LoadedText load_text(const std::filesystem::path& path, std::uint64_t max_decompressed_bytes) {
  TextSource source(path, max_decompressed_bytes);
  LoadedText loaded;
  loaded.gzip = source.gzip();
  std::string chunk;
  while (source.next(chunk)) loaded.text += chunk;
  return loaded;
}

std::string load_head(const std::filesystem::path& path, std::size_t max_bytes) {
  const File file = open_file(path);
  return read_rest(file.get(), max_bytes);
}

Table read_header(std::string_view text, const std::string& source, char delimiter) {
  Table table;
  table.source = source;
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 BOM
  std::size_t pos = 0;
  std::int64_t line_number = 0;
  std::string_view header;
  while (pos < text.size()) {
    header = next_line(text, pos);
    ++line_number;
    if (!is_blank(header)) break;
    header = {};
  }
  if (header.empty()) {
    throw InputError("the file is empty (no header line)", Location{source, {}, {}, {}, {}},
                     "export the recording again; a CSV needs a header line such as "
                     "'t_s,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2' and one line per sample");
  }
  // A carriage return inside the first line: the lines end in CR only (classic Mac OS), which
  // would otherwise read as one endless header line.
  if (header.find('\r') != std::string_view::npos) {
    throw InputError("line breaks are CR only", Location{source, line_number, {}, {}, {}},
                     "convert the line breaks to LF (or CRLF), e.g. with "
                     "tr '\\r' '\\n' < in.csv > out.csv, or save the file again with "
                     "Unix (LF) or Windows (CRLF) line endings");
  }
  if (delimiter == '\0') {
    delimiter = ',';
    if (header.find(',') == std::string_view::npos) {
      if (header.find('\t') != std::string_view::npos)
        delimiter = '\t';
      else if (header.find(';') != std::string_view::npos)
        delimiter = ';';
    }
  }
  table.delimiter = delimiter;
  table.header_line = line_number;
  for_each_field(header, delimiter, [&](std::size_t, std::string_view field) {
    table.names.push_back(header_name(field));
  });
  return table;
}

RowReader::RowReader(Table& table, bool decimal_comma,
                     const std::vector<std::size_t>& integer_columns, std::size_t max_cell_bytes)
    : table_(table),
      decimal_comma_(decimal_comma),
      max_cell_bytes_(max_cell_bytes),
      n_columns_(table.names.size()) {
  table.values.assign(n_columns_, {});
  table.first_bad.assign(n_columns_, std::nullopt);
  table.first_empty.assign(n_columns_, std::nullopt);
  table.bad_count.assign(n_columns_, 0);
  table.empty.assign(n_columns_, {});
  table.line_of_row.clear();
  integer_slot_.assign(n_columns_, -1);
  table.ints.assign(integer_columns.size(), {});
  table.ints_exact.assign(integer_columns.size(), true);
  for (std::size_t k = 0; k < integer_columns.size(); ++k) {
    integer_slot_.at(integer_columns[k]) = static_cast<int>(k);
  }
}

void RowReader::reserve(std::size_t rows) {
  for (auto& column : table_.values) column.reserve(rows);
  for (auto& column : table_.ints) column.reserve(rows);
  table_.line_of_row.reserve(rows);
}

void RowReader::clear_rows(std::int64_t rows_before) {
  rows_before_ = rows_before;
  for (auto& column : table_.values) column.clear();
  for (auto& column : table_.ints) column.clear();
  for (auto& column : table_.empty) column.clear();
  table_.line_of_row.clear();
  table_.first_bad.assign(n_columns_, std::nullopt);
  table_.first_empty.assign(n_columns_, std::nullopt);
  table_.bad_count.assign(n_columns_, 0);
  table_.ints_exact.assign(table_.ints.size(), true);
}

void RowReader::add(std::string_view text) {
  if (line_number_ == 0 && text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") {
    text.remove_prefix(3);
  }
  Table& table = table_;
  const std::size_t n_columns = n_columns_;
  // Grow the columns by this chunk's lines at most once, but never by more rows than the text
  // can hold: a data row of c columns takes at least c bytes (c − 1 separators and a line
  // break), so blank lines cannot inflate the reservation.
  const std::size_t rows_now = table.line_of_row.size();
  const auto chunk_lines =
      std::min(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1,
               text.size() / std::max<std::size_t>(n_columns, 1) + 1);
  if (table.line_of_row.capacity() < rows_now + chunk_lines) {
    reserve(std::max(rows_now + chunk_lines, table.line_of_row.capacity() * 3 / 2));
  }
  std::size_t pos = 0;
  while (pos < text.size() && line_number_ < table.header_line) {
    next_line(text, pos);
    ++line_number_;
  }
  while (pos < text.size()) {
    const std::string_view line = next_line(text, pos);
    ++line_number_;
    const std::int64_t line_number = line_number_;
    if (is_blank(line)) continue;
    const auto row = static_cast<std::int64_t>(table.line_of_row.size());
    const std::size_t n_fields =
        for_each_field(line, table.delimiter, [&](std::size_t index, std::string_view raw) {
          if (index >= n_columns) return;
          if (raw.size() > max_cell_bytes_) {
            throw InputError(
                "a cell of " + std::to_string(raw.size()) + " bytes, longer than the limit of " +
                    std::to_string(max_cell_bytes_) + " (ReadOptions::max_cell_bytes): '" +
                    shortened_cell(raw) + "'",
                Location{table.source, line_number, static_cast<std::int64_t>(index + 1),
                         index < table.names.size() ? table.names[index] : "", rows_before_ + row},
                "the file is damaged or not a table of numbers; if the cell is "
                "genuine, raise the limit (ReadOptions::max_cell_bytes)");
          }
          const std::string_view field = trim_field(raw);
          double value = 0.0;
          bool out_of_range = false;
          if (!parse_double(field, decimal_comma_, value, out_of_range)) {
            value = std::numeric_limits<double>::quiet_NaN();
            if (field.empty()) {
              std::vector<bool>& empty = table.empty[index];
              if (!table.first_empty[index]) {
                table.first_empty[index] = BadCell{line_number, row, "", false};
              }
              empty.resize(static_cast<std::size_t>(row) + 1, false);
              empty.back() = true;
            } else if (!table.first_bad[index]) {
              table.first_bad[index] =
                  BadCell{line_number, row, shortened_cell(field), out_of_range};
            }
            ++table.bad_count[index];
          }
          table.values[index].push_back(value);
          if (const int slot = integer_slot_[index]; slot >= 0) {
            std::int64_t integer = 0;
            if (!parse_integer(field, integer)) {
              table.ints_exact[static_cast<std::size_t>(slot)] = false;
            }
            table.ints[static_cast<std::size_t>(slot)].push_back(integer);
          }
        });
    if (n_fields != n_columns) {
      throw InputError(
          "the line has " + std::to_string(n_fields) + " fields, the header has " +
              std::to_string(n_columns),
          Location{table.source, line_number, {}, {}, rows_before_ + row},
          "every line needs one value per header column, separated by '" +
              std::string(table.delimiter == '\t' ? "\\t" : std::string(1, table.delimiter)) +
              "'; remove the extra or fill in the missing values");
    }
    table.line_of_row.push_back(line_number);
  }
}

void RowReader::finish() {
  for (std::vector<bool>& empty : table_.empty) {
    if (!empty.empty()) empty.resize(table_.rows(), false);
  }
}

void read_rows(std::string_view text, Table& table, bool decimal_comma,
               const std::vector<std::size_t>& integer_columns, std::size_t max_cell_bytes) {
  RowReader reader(table, decimal_comma, integer_columns, max_cell_bytes);
  reader.add(text);
  reader.finish();
}

double median(std::vector<double> values) {
  MOVA_ENSURE(!values.empty(), "median of no values");
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

Eigen::MatrixXd interpolate_rows(const Eigen::VectorXd& t, const Eigen::MatrixXd& values,
                                 const Eigen::VectorXd& t_new) {
  MOVA_ENSURE(t.size() == values.rows() && t.size() >= 1, "interpolation needs one row per time");
  Eigen::MatrixXd out(t_new.size(), values.cols());
  Eigen::Index j = 0;
  const Eigen::Index last = t.size() - 1;
  for (Eigen::Index i = 0; i < t_new.size(); ++i) {
    const double x = t_new(i);
    // Every caller keeps t_new inside the samples; below t(0) the bracket would extrapolate.
    MOVA_ENSURE(x >= t(0) && x <= t(last) && (i == 0 || x >= t_new(i - 1)),
                "interpolate_rows: the new times must be increasing and inside the samples");
    // t_new is increasing, so the bracket only moves forward.
    while (j < last && t(j + 1) <= x) ++j;
    if (j == last) {
      out.row(i) = values.row(last);
      continue;
    }
    // Same operation order as numpy.interp: slope * (x - xp[j]) + fp[j].
    const double dx = t(j + 1) - t(j);
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      const double slope = (values(j + 1, c) - values(j, c)) / dx;
      out(i, c) = slope * (x - t(j)) + values(j, c);
      if (x == t(j)) out(i, c) = values(j, c);  // exact hit, also where the next value is NaN
    }
  }
  return out;
}

TimeSteps time_steps(const Eigen::VectorXd& t, double gap_periods) {
  MOVA_ENSURE(t.size() >= 2, "time_steps needs two time stamps");
  TimeSteps steps;
  steps.dt.resize(static_cast<std::size_t>(t.size() - 1));
  for (Eigen::Index k = 1; k < t.size(); ++k) {
    steps.dt[static_cast<std::size_t>(k - 1)] = t(k) - t(k - 1);
  }
  steps.median_dt = median(steps.dt);
  for (std::size_t k = 0; k < steps.dt.size(); ++k) {
    if (steps.dt[k] > gap_periods * steps.median_dt) {
      const auto after = static_cast<Eigen::Index>(k + 1);
      steps.gaps.push_back(TimeGap{after, steps.dt[k], t(after - 1), t(after)});
    }
  }
  return steps;
}

double check_time_stamps(const Eigen::VectorXd& t, const std::string& source,
                         const std::vector<std::int64_t>& lines, const std::string& column_name,
                         double max_gap_periods, bool allow_gaps) {
  require_increasing(t, "the time column", kTimeOrderFix, Location{source, {}, {}, column_name, {}},
                     lines);
  const TimeSteps steps = time_steps(t, max_gap_periods);
  if (!allow_gaps && !steps.gaps.empty()) {
    const TimeGap& gap = steps.gaps.front();
    char what[200];
    std::snprintf(what, sizeof what,
                  "a gap of %.6g s in the time stamps, from %.3f s to %.3f s (%.3g median sample "
                  "periods; %zu gap(s) in all)",
                  gap.duration_s, gap.begin_s, gap.end_s, gap.duration_s / steps.median_dt,
                  steps.gaps.size());
    Location where{source, {}, {}, column_name, gap.sample};
    if (static_cast<std::size_t>(gap.sample) < lines.size()) {
      where.line = lines[static_cast<std::size_t>(gap.sample)];
    }
    throw InputError(what, where, std::string(kGapFix));
  }
  return steps.median_dt;
}

}  // namespace mova::io::detail
