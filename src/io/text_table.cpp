#include "text_table.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>

#include "mova/core/error.hpp"

namespace mova::io::detail {

namespace {

bool ends_with_gz(const std::filesystem::path& path) {
  return to_lower(path.extension().string()) == ".gz";
}

std::string load_plain(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError("cannot open the file", Location{path.string(), {}, {}, {}, {}},
                     "check the path and the read permission");
  }
  std::string text;
  in.seekg(0, std::ios::end);
  text.resize(static_cast<std::size_t>(in.tellg()));
  in.seekg(0, std::ios::beg);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  return text;
}

// Inflate with the raw zlib stream API (not gzread) so that a file that ends before the gzip
// trailer is reported instead of silently yielding a shorter table.
std::string load_gzip(const std::filesystem::path& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                       &std::fclose);
  if (!file) {
    throw InputError("cannot open the file", Location{path.string(), {}, {}, {}, {}},
                     "check the path and the read permission");
  }
  z_stream stream{};
  // 15 + 32: a zlib or gzip header, detected automatically.
  if (inflateInit2(&stream, 15 + 32) != Z_OK) {
    throw Error("zlib could not be initialised while reading '" + path.string() + "'");
  }
  std::string text;
  std::vector<unsigned char> in_buffer(1 << 18);
  std::array<unsigned char, 1 << 18> out_buffer{};
  int status = Z_OK;
  bool any_input = false;
  auto damaged = [&](const std::string& what) {
    inflateEnd(&stream);
    throw InputError(what, Location{path.string(), {}, {}, {}, {}},
                     "the .gz file is incomplete or corrupt: copy or download it again, or "
                     "check it with 'gzip -t'");
  };
  while (true) {
    const std::size_t got = std::fread(in_buffer.data(), 1, in_buffer.size(), file.get());
    if (got == 0) break;
    any_input = true;
    stream.next_in = in_buffer.data();
    stream.avail_in = static_cast<uInt>(got);
    while (stream.avail_in > 0) {
      if (status == Z_STREAM_END) {
        // A further gzip member follows (concatenated .gz files are valid gzip).
        inflateReset(&stream);
      }
      stream.next_out = out_buffer.data();
      stream.avail_out = static_cast<uInt>(out_buffer.size());
      status = inflate(&stream, Z_NO_FLUSH);
      if (status != Z_OK && status != Z_STREAM_END) {
        damaged(std::string("the compressed data are damaged (zlib: ") +
                (stream.msg != nullptr ? stream.msg : "error") + ")");
      }
      text.append(reinterpret_cast<const char*>(out_buffer.data()),
                  out_buffer.size() - stream.avail_out);
    }
  }
  // Drain output that did not fit in the last call.
  while (status == Z_OK && any_input) {
    stream.next_out = out_buffer.data();
    stream.avail_out = static_cast<uInt>(out_buffer.size());
    status = inflate(&stream, Z_NO_FLUSH);
    const std::size_t produced = out_buffer.size() - stream.avail_out;
    text.append(reinterpret_cast<const char*>(out_buffer.data()), produced);
    if (produced == 0) break;
  }
  if (!any_input) damaged("the .gz file is empty");
  if (status != Z_STREAM_END) damaged("the compressed stream ends early (truncated .gz)");
  inflateEnd(&stream);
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

// Split on `delimiter`, honouring double quotes around a field (phyphox quotes its headers).
template <typename Fn>
std::size_t for_each_field(std::string_view line, char delimiter, Fn&& fn) {
  std::size_t index = 0;
  std::size_t start = 0;
  bool quoted = false;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i < line.size() && line[i] == '"') quoted = !quoted;
    if (i == line.size() || (!quoted && line[i] == delimiter)) {
      fn(index++, line.substr(start, i - start));
      start = i + 1;
    }
  }
  return index;
}

bool parse_double(std::string_view field, bool decimal_comma, double& out) {
  if (field.empty()) return false;
  std::array<char, 64> buffer{};
  if (decimal_comma && field.find(',') != std::string_view::npos) {
    if (field.size() >= buffer.size()) return false;
    std::copy(field.begin(), field.end(), buffer.begin());
    std::replace(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(field.size()), ',',
                 '.');
    field = std::string_view(buffer.data(), field.size());
  }
  const char* first = field.data();
  const char* last = first + field.size();
  if (*first == '+') ++first;  // from_chars rejects a leading '+', spreadsheets write it
  const auto [end, error] = std::from_chars(first, last, out);
  return error == std::errc{} && end == last;
}

}  // namespace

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

std::string load_text(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(
        "no such file", Location{path.string(), {}, {}, {}, {}},
        "check the path; a recording is a .csv or .csv.gz file or an app-export folder");
  }
  return ends_with_gz(path) ? load_gzip(path) : load_plain(path);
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
    table.names.emplace_back(trim_field(field));
  });
  return table;
}

void read_rows(std::string_view text, Table& table, bool decimal_comma,
               const std::vector<std::size_t>& integer_columns) {
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  const std::size_t n_columns = table.names.size();
  // Reserve from the line count so that the columns never reallocate.
  const auto n_lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')) + 1;
  table.values.assign(n_columns, {});
  for (auto& column : table.values) column.reserve(n_lines);
  table.first_bad.assign(n_columns, std::nullopt);
  table.bad_count.assign(n_columns, 0);
  std::vector<int> integer_slot(n_columns, -1);
  table.ints.assign(integer_columns.size(), {});
  table.ints_exact.assign(integer_columns.size(), true);
  for (std::size_t k = 0; k < integer_columns.size(); ++k) {
    integer_slot.at(integer_columns[k]) = static_cast<int>(k);
    table.ints[k].reserve(n_lines);
  }
  table.line_of_row.reserve(n_lines);

  std::size_t pos = 0;
  std::int64_t line_number = 0;
  while (pos < text.size() && line_number < table.header_line) {
    next_line(text, pos);
    ++line_number;
  }
  while (pos < text.size()) {
    const std::string_view line = next_line(text, pos);
    ++line_number;
    if (is_blank(line)) continue;
    const auto row = static_cast<std::int64_t>(table.line_of_row.size());
    const std::size_t n_fields =
        for_each_field(line, table.delimiter, [&](std::size_t index, std::string_view raw) {
          if (index >= n_columns) return;
          const std::string_view field = trim_field(raw);
          double value = 0.0;
          if (!parse_double(field, decimal_comma, value)) {
            value = std::numeric_limits<double>::quiet_NaN();
            if (!table.first_bad[index]) {
              table.first_bad[index] = BadCell{line_number, row, std::string(field)};
            }
            ++table.bad_count[index];
          }
          table.values[index].push_back(value);
          if (const int slot = integer_slot[index]; slot >= 0) {
            std::int64_t integer = 0;
            const auto [end, error] =
                std::from_chars(field.data(), field.data() + field.size(), integer);
            if (error != std::errc{} || end != field.data() + field.size()) {
              table.ints_exact[static_cast<std::size_t>(slot)] = false;
            }
            table.ints[static_cast<std::size_t>(slot)].push_back(integer);
          }
        });
    if (n_fields != n_columns) {
      throw InputError(
          "the line has " + std::to_string(n_fields) + " fields, the header has " +
              std::to_string(n_columns),
          Location{table.source, line_number, {}, {}, row},
          "every line needs one value per header column, separated by '" +
              std::string(table.delimiter == '\t' ? "\\t" : std::string(1, table.delimiter)) +
              "'; remove the extra or fill in the missing values");
    }
    table.line_of_row.push_back(line_number);
  }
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
    // t_new is increasing in every caller, so the bracket only moves forward.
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

void check_time_stamps(const Eigen::VectorXd& t, const std::string& source,
                       const std::vector<std::int64_t>* lines, const std::string& column_name,
                       double max_gap_periods, bool allow_gaps) {
  auto where = [&](Eigen::Index k) {
    Location location{source, {}, {}, column_name, k};
    if (lines != nullptr && static_cast<std::size_t>(k) < lines->size()) {
      location.line = (*lines)[static_cast<std::size_t>(k)];
    }
    return location;
  };
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t(k))) {
      throw InputError("the time stamp is not finite", where(k),
                       "remove or repair this line; time stamps must be finite numbers");
    }
    if (k > 0 && t(k) <= t(k - 1)) {
      throw InputError(std::string(t(k) == t(k - 1) ? "repeated" : "decreasing") + " time stamp (" +
                           std::to_string(t(k)) + " s after " + std::to_string(t(k - 1)) + " s)",
                       where(k),
                       "time stamps must increase strictly: sort the file by time, remove "
                       "duplicated lines, or split the recording where the clock was reset");
    }
  }
  if (allow_gaps || t.size() < 3) return;
  std::vector<double> dt(static_cast<std::size_t>(t.size() - 1));
  for (Eigen::Index k = 1; k < t.size(); ++k) dt[static_cast<std::size_t>(k - 1)] = t(k) - t(k - 1);
  const double period = median(dt);
  for (std::size_t k = 0; k < dt.size(); ++k) {
    if (dt[k] > max_gap_periods * period) {
      throw InputError("a gap of " + std::to_string(dt[k]) + " s (" +
                           std::to_string(dt[k] / period) +
                           " median sample periods) in the time stamps",
                       where(static_cast<Eigen::Index>(k + 1)),
                       "split the recording at the gap, or allow gaps (ReadOptions::allow_gaps; "
                       "'mova info' lists them)");
    }
  }
}

}  // namespace mova::io::detail
