#include "mova/io/writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "mova/core/error.hpp"
#include "text_table.hpp"

namespace mova::io {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int error) {
  throw InputError(what + " (" + std::strerror(error) + ")",
                   Location{path.string(), {}, {}, {}, {}},
                   "check that the folder exists, is writable and has free space");
}

void append_number(std::string& out, double value) {
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  std::array<char, 32> buffer{};
  // Shortest representation that reads back to the same double.
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), result.ptr);
}

}  // namespace

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  // Replacing a file keeps its permissions (a 0600 file stays private); a new file gets
  // 0666 minus the umask, as any output file would.
  struct stat existing {};
  const bool replacing = ::stat(path.c_str(), &existing) == 0 && S_ISREG(existing.st_mode);
  // O_EXCL with a unique name instead of mkstemp: no change of the process-wide umask needed.
  static std::atomic<unsigned> counter{0};
  std::string temporary;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    std::string suffix = ".tmp-";
    suffix += std::to_string(::getpid());
    suffix += '-';
    suffix += std::to_string(counter.fetch_add(1));
    // "." + name + suffix must stay within NAME_MAX: shorten the name part when needed.
    std::string name = ".";
    name += path.filename().string();
    if (name.size() + suffix.size() > NAME_MAX) name.resize(NAME_MAX - suffix.size());
    name += suffix;
    temporary = (folder / name).string();
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) fail(path, "cannot create a temporary file beside the output", errno);
  auto abandon = [&](const std::string& what) {
    const int error = errno;
    ::close(fd);
    ::unlink(temporary.c_str());
    fail(path, what, error);
  };
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon("cannot write the output");
    }
    written += static_cast<std::size_t>(n);
  }
  if (replacing && ::fchmod(fd, existing.st_mode & 07777) != 0) {
    abandon("cannot give the output the permissions of the file it replaces");
  }
  if (::fsync(fd) != 0) abandon("cannot flush the output to disk");
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    fail(path, "cannot close the output", error);
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    fail(path, "cannot move the finished output into place", error);
  }
  // The rename is durable only once the folder's entry is on disk too.
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    const bool synced = ::fsync(dir) == 0;
    const int error = errno;
    ::close(dir);
    // EINVAL: the file system cannot sync folders (some network and FUSE ones); nothing to do.
    if (!synced && error != EINVAL) {
      fail(path, "the output is in place but its folder could not be flushed to disk", error);
    }
  }
}

void write_csv_table(const std::filesystem::path& path, const std::vector<std::string>& names,
                     const Eigen::Ref<const Eigen::MatrixXd>& columns) {
  if (static_cast<Eigen::Index>(names.size()) != columns.cols()) {
    throw ConfigError("write_csv_table: " + std::to_string(names.size()) + " names for " +
                      std::to_string(columns.cols()) + " columns; give one name per column");
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(columns.size()) * 20 + 256);
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (names[c].find_first_of("\n\r") != std::string::npos) {
      throw ConfigError("write_csv_table: the column name '" + names[c] +
                        "' contains a line break");
    }
    if (c > 0) out += ',';
    // A name with a comma or a quote (read_csv takes them from a ';' or tab separated file) is
    // quoted, "" for a quote, so that it reads back as one name.
    if (names[c].find_first_of(",\"") == std::string::npos) {
      out += names[c];
    } else {
      out += '"';
      for (const char ch : names[c]) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      out += '"';
    }
  }
  out += '\n';
  for (Eigen::Index r = 0; r < columns.rows(); ++r) {
    for (Eigen::Index c = 0; c < columns.cols(); ++c) {
      if (c > 0) out += ',';
      append_number(out, columns(r, c));
    }
    out += '\n';
  }
  write_file_atomically(path, out);
}

void write_recording_csv(const std::filesystem::path& path, const Recording& recording) {
  const Eigen::Index n = recording.size();
  std::vector<std::string> names{"t_s"};
  std::vector<const Samples3*> blocks;
  const bool numbered = recording.imus.size() > 1;
  for (std::size_t i = 0; i < recording.imus.size(); ++i) {
    const ImuSamples& imu = recording.imus[i];
    const std::string number = numbered ? std::to_string(i + 1) : "";
    const std::array<std::tuple<const Samples3*, std::string_view, std::string_view>, 3> sensors{
        {{&imu.acc, "acc", unit_suffix(imu.acc_unit)},
         {&imu.gyr, "gyr", unit_suffix(imu.gyr_unit)},
         {&imu.mag, "mag", unit_suffix(imu.mag_unit)}}};
    for (const auto& [samples, prefix, suffix] : sensors) {
      if (samples->rows() == 0) continue;
      if (samples->rows() != n) {
        throw ConfigError("write_recording_csv: " + std::string(prefix) + number + " has " +
                          std::to_string(samples->rows()) + " rows for " + std::to_string(n) +
                          " time stamps");
      }
      for (const char axis : {'x', 'y', 'z'}) {
        names.push_back(std::string(prefix) + number + "_" + axis + "_" + std::string(suffix));
      }
      blocks.push_back(samples);
    }
  }
  // Every extra column must come back from read_csv as that extra column: the reader's own
  // classification decides, and names are compared as it compares them (trimmed, any case).
  std::set<std::string> taken;
  for (const std::string& name : names) taken.insert(detail::to_lower(name));
  for (const ExtraColumn& column : recording.extra) {
    const std::string where = "write_recording_csv: extra column '" + column.name + "'";
    if (column.values.size() != n) {
      throw ConfigError(where + " has " + std::to_string(column.values.size()) + " values for " +
                        std::to_string(n) + " time stamps");
    }
    if (column.name.empty() || detail::trim_field(column.name) != column.name) {
      throw ConfigError(where +
                        " has an empty name or one with surrounding blanks or quotes; give it a "
                        "plain name");
    }
    const std::string lower = detail::to_lower(column.name);
    const detail::ColumnRole role = detail::classify_column(lower);
    // timestamp_ms / _ns come back as extra columns beside t_s (which outranks them).
    const bool reads_as_extra = role.kind == detail::ColumnKind::kExtra ||
                                (role.kind == detail::ColumnKind::kTime && role.time_rank > 0);
    if (!reads_as_extra) {
      throw ConfigError(where + " would be read back as a " +
                        (role.kind == detail::ColumnKind::kTime
                             ? std::string("time")
                             : "sensor (" + std::string(detail::sensor_word(role.kind)) + ")") +
                        " column; rename it (e.g. 'extra_" + column.name + "')");
    }
    if (!taken.insert(lower).second) {
      throw ConfigError(where +
                        " has the name of another column (names are compared ignoring case); "
                        "give every column its own name");
    }
    names.push_back(column.name);
  }
  Eigen::MatrixXd table(n, static_cast<Eigen::Index>(names.size()));
  table.col(0) = recording.t_s;
  Eigen::Index c = 1;
  for (const Samples3* block : blocks) {
    table.middleCols(c, 3) = *block;
    c += 3;
  }
  for (const ExtraColumn& column : recording.extra) table.col(c++) = column.values;
  write_csv_table(path, names, table);
}

void write_json(const std::filesystem::path& path, const nlohmann::json& value) {
  write_file_atomically(path, value.dump(2) + "\n");
}

}  // namespace mova::io
