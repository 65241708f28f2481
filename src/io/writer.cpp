#include "mova/io/writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "mova/core/error.hpp"
#include "mova/core/format.hpp"
#include "text_table.hpp"

namespace mova::io {

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what, int error) {
  throw InputError(what + " (" + std::strerror(error) + ")",
                   Location{path.string(), {}, {}, {}, {}},
                   "check that the folder exists, is writable and has free space");
}

}  // namespace

namespace {

constexpr std::string_view kTemporaryMark = ".tmp-";

// ".NAME.tmp-PID-N", the name part shortened so that the whole stays within NAME_MAX.
std::string temporary_name(const std::filesystem::path& path, unsigned number) {
  std::string suffix(kTemporaryMark);
  suffix += std::to_string(::getpid());
  suffix += '-';
  suffix += std::to_string(number);
  std::string name = ".";
  name += path.filename().string();
  if (name.size() + suffix.size() > NAME_MAX) name.resize(NAME_MAX - suffix.size());
  return name + suffix;
}

bool all_digits(std::string_view text) {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The PID of `entry` when it is a temporary of the destination named `name`, else 0.
pid_t temporary_owner(std::string_view entry, std::string_view name) {
  if (entry.size() < 2 || entry.front() != '.') return 0;
  const std::size_t mark = entry.rfind(kTemporaryMark);
  if (mark == std::string_view::npos || mark == 0) return 0;
  const std::string_view stem = entry.substr(1, mark - 1);
  // A shortened name part: the entry is exactly NAME_MAX long and begins the destination's name.
  const bool same =
      stem == name || (entry.size() == NAME_MAX && name.substr(0, stem.size()) == stem);
  if (!same) return 0;
  const std::string_view numbers = entry.substr(mark + kTemporaryMark.size());
  const std::size_t dash = numbers.find('-');
  if (dash == std::string_view::npos || !all_digits(numbers.substr(0, dash)) ||
      !all_digits(numbers.substr(dash + 1))) {
    return 0;
  }
  long long pid = 0;
  const auto [end, error] = std::from_chars(numbers.data(), numbers.data() + dash, pid);
  if (error != std::errc{} || end != numbers.data() + dash || pid <= 0 ||
      pid > std::numeric_limits<pid_t>::max()) {
    return 0;
  }
  return static_cast<pid_t>(pid);
}

struct Temporary {
  std::string path;
  std::filesystem::path destination;
};

// Writes, flushes and closes a temporary beside `path`; on failure it is removed.
Temporary write_temporary(const std::filesystem::path& path, std::string_view content) {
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
    temporary = (folder / temporary_name(path, counter.fetch_add(1))).string();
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
  return {temporary, path};
}

void move_into_place(const Temporary& temporary) {
  if (::rename(temporary.path.c_str(), temporary.destination.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.path.c_str());
    fail(temporary.destination, "cannot move the finished output into place", error);
  }
}

// The renames are durable only once the folder's entries are on disk too.
void sync_folder(const std::filesystem::path& path) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) return;
  const bool synced = ::fsync(dir) == 0;
  const int error = errno;
  ::close(dir);
  // EINVAL: the file system cannot sync folders (some network and FUSE ones); nothing to do.
  if (!synced && error != EINVAL) {
    fail(path, "the output is in place but its folder could not be flushed to disk", error);
  }
}

}  // namespace

int remove_stale_temporaries(const std::filesystem::path& destination) {
  const std::filesystem::path folder =
      destination.has_parent_path() ? destination.parent_path() : ".";
  const std::string name = destination.filename().string();
  int removed = 0;
  std::error_code error;
  for (std::filesystem::directory_iterator it(folder, error), end; !error && it != end;
       it.increment(error)) {
    const std::string entry = it->path().filename().string();
    const pid_t owner = temporary_owner(entry, name);
    if (owner == 0 || owner == ::getpid()) continue;
    // ESRCH: no such process, so nobody will finish or remove this temporary. (EPERM means the
    // process exists under another user: leave its file alone.)
    if (::kill(owner, 0) != 0 && errno == ESRCH && ::unlink(it->path().c_str()) == 0) ++removed;
  }
  return removed;
}

void FileTransaction::add(std::filesystem::path path, std::string content) {
  files_.emplace_back(std::move(path), std::move(content));
}

void FileTransaction::commit() {
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  files.swap(files_);
  std::vector<Temporary> temporaries;
  try {
    for (const auto& [path, content] : files) {
      remove_stale_temporaries(path);
      temporaries.push_back(write_temporary(path, content));
    }
  } catch (...) {
    for (const Temporary& temporary : temporaries) ::unlink(temporary.path.c_str());
    throw;
  }
  for (std::size_t i = 0; i < temporaries.size(); ++i) {
    try {
      move_into_place(temporaries[i]);
    } catch (...) {
      for (std::size_t j = i + 1; j < temporaries.size(); ++j) {
        ::unlink(temporaries[j].path.c_str());
      }
      throw;
    }
  }
  for (const Temporary& temporary : temporaries) sync_folder(temporary.destination);
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  FileTransaction transaction;
  transaction.add(path, std::string(content));
  transaction.commit();
}

std::string csv_table_text(const std::vector<std::string>& names,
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
  return out;
}

void write_csv_table(const std::filesystem::path& path, const std::vector<std::string>& names,
                     const Eigen::Ref<const Eigen::MatrixXd>& columns) {
  write_file_atomically(path, csv_table_text(names, columns));
}

std::string recording_csv_text(const Recording& recording) {
  const Eigen::Index n = recording.size();
  std::vector<std::string> names{"t_s"};
  std::vector<const Samples3*> blocks;
  const bool numbered = recording.imus.size() > 1;
  for (std::size_t i = 0; i < recording.imus.size(); ++i) {
    const ImuSamples& imu = recording.imus[i];
    const std::string number = numbered ? std::to_string(i + 1) : "";
    const std::array<std::tuple<const Samples3*, std::string_view, std::string_view>, 3> sensors{
        {{&imu.acc, "acc", enum_name(imu.acc_unit)},
         {&imu.gyr, "gyr", enum_name(imu.gyr_unit)},
         {&imu.mag, "mag", enum_name(imu.mag_unit)}}};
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
  return csv_table_text(names, table);
}

void write_recording_csv(const std::filesystem::path& path, const Recording& recording) {
  write_file_atomically(path, recording_csv_text(recording));
}

std::string json_text(const nlohmann::json& value) { return value.dump(2) + "\n"; }

void write_json(const std::filesystem::path& path, const nlohmann::json& value) {
  write_file_atomically(path, json_text(value));
}

}  // namespace mova::io
