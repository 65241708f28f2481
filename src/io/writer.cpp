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

// A temporary beside `path`, opened for writing; the permissions it must get on completion.
struct OpenTemporary {
  Temporary temporary;
  int fd = -1;
  bool replacing = false;
  mode_t mode = 0;
};

OpenTemporary open_temporary(const std::filesystem::path& path) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  // Replacing a file keeps its permissions (a 0600 file stays private); a new file gets
  // 0666 minus the umask, as any output file would.
  struct stat existing {};
  OpenTemporary open;
  open.replacing = ::stat(path.c_str(), &existing) == 0 && S_ISREG(existing.st_mode);
  open.mode = existing.st_mode & 07777;
  // O_EXCL with a unique name instead of mkstemp: no change of the process-wide umask needed.
  static std::atomic<unsigned> counter{0};
  for (int attempt = 0; attempt < 100 && open.fd < 0; ++attempt) {
    open.temporary.path = (folder / temporary_name(path, counter.fetch_add(1))).string();
    open.fd = ::open(open.temporary.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (open.fd < 0 && errno != EEXIST) break;
  }
  if (open.fd < 0) fail(path, "cannot create a temporary file beside the output", errno);
  open.temporary.destination = path;
  return open;
}

// Closes and removes the temporary, then throws `what` with the error of the failed call.
[[noreturn]] void abandon(OpenTemporary& open, const std::string& what) {
  const int error = errno;
  if (open.fd >= 0) ::close(open.fd);
  open.fd = -1;
  ::unlink(open.temporary.path.c_str());
  fail(open.temporary.destination, what, error);
}

void write_all(OpenTemporary& open, std::string_view content) {
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(open.fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      abandon(open, "cannot write the output");
    }
    written += static_cast<std::size_t>(n);
  }
}

// Gives the temporary its permissions, flushes it to disk and closes it; on failure it is
// removed.
Temporary complete(OpenTemporary& open) {
  if (open.replacing && ::fchmod(open.fd, open.mode) != 0) {
    abandon(open, "cannot give the output the permissions of the file it replaces");
  }
  if (::fsync(open.fd) != 0) abandon(open, "cannot flush the output to disk");
  const int fd = open.fd;
  open.fd = -1;
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(open.temporary.path.c_str());
    fail(open.temporary.destination, "cannot close the output", error);
  }
  return open.temporary;
}

// Writes, flushes and closes a temporary beside `path`; on failure it is removed.
Temporary write_temporary(const std::filesystem::path& path, std::string_view content) {
  OpenTemporary open = open_temporary(path);
  write_all(open, content);
  return complete(open);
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

// Bytes are collected up to this size before they are written: few system calls, little
// memory.
constexpr std::size_t kStreamBufferBytes = std::size_t{1} << 20;

struct StreamedOutput::Impl {
  OpenTemporary open;
  std::string buffer;
  bool completed = false;

  void flush() {
    write_all(open, buffer);
    buffer.clear();
  }
  ~Impl() {
    if (open.fd >= 0) ::close(open.fd);
    // Not renamed into place by a commit: the temporary goes.
    if (!open.temporary.path.empty()) ::unlink(open.temporary.path.c_str());
  }
};

StreamedOutput::StreamedOutput(const std::filesystem::path& destination)
    : impl_(std::make_unique<Impl>()) {
  remove_stale_temporaries(destination);
  impl_->open = open_temporary(destination);
}

StreamedOutput::~StreamedOutput() = default;

void StreamedOutput::write(std::string_view bytes) {
  MOVA_ENSURE(impl_->open.fd >= 0, "StreamedOutput::write after the output was completed");
  impl_->buffer += bytes;
  if (impl_->buffer.size() >= kStreamBufferBytes) impl_->flush();
}

std::string& StreamedOutput::buffer() {
  MOVA_ENSURE(impl_->open.fd >= 0, "StreamedOutput::buffer after the output was completed");
  return impl_->buffer;
}

void StreamedOutput::flush_if_full() {
  if (impl_->buffer.size() >= kStreamBufferBytes) impl_->flush();
}

const std::filesystem::path& StreamedOutput::destination() const {
  return impl_->open.temporary.destination;
}

const std::string& StreamedOutput::temporary_path() const { return impl_->open.temporary.path; }

FileTransaction::FileTransaction() = default;
FileTransaction::~FileTransaction() = default;
FileTransaction::FileTransaction(FileTransaction&&) noexcept = default;
FileTransaction& FileTransaction::operator=(FileTransaction&&) noexcept = default;

void FileTransaction::add(std::filesystem::path path, std::string content) {
  files_.emplace_back(std::move(path), std::move(content));
}

StreamedOutput& FileTransaction::add_streamed(const std::filesystem::path& path) {
  streamed_.push_back(std::unique_ptr<StreamedOutput>(new StreamedOutput(path)));
  return *streamed_.back();
}

void FileTransaction::commit() {
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  files.swap(files_);
  std::vector<std::unique_ptr<StreamedOutput>> streamed;
  streamed.swap(streamed_);
  std::vector<Temporary> temporaries;
  try {
    for (const std::unique_ptr<StreamedOutput>& output : streamed) {
      StreamedOutput::Impl& impl = *output->impl_;
      impl.flush();
      temporaries.push_back(complete(impl.open));
    }
    for (const auto& [path, content] : files) {
      remove_stale_temporaries(path);
      temporaries.push_back(write_temporary(path, content));
    }
  } catch (...) {
    for (const Temporary& temporary : temporaries) ::unlink(temporary.path.c_str());
    throw;  // the streamed outputs' destructors remove the rest
  }
  // From here on the temporaries are this function's: the streamed outputs must not remove them.
  for (const std::unique_ptr<StreamedOutput>& output : streamed) {
    output->impl_->open.temporary.path.clear();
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

std::string csv_header_text(const std::vector<std::string>& names) {
  std::string out;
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
  return out;
}

void append_csv_rows(std::string& out, const Eigen::Ref<const Eigen::MatrixXd>& rows) {
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    for (Eigen::Index c = 0; c < rows.cols(); ++c) {
      if (c > 0) out += ',';
      append_number(out, rows(r, c));
    }
    out += '\n';
  }
}

std::string csv_table_text(const std::vector<std::string>& names,
                           const Eigen::Ref<const Eigen::MatrixXd>& columns) {
  if (static_cast<Eigen::Index>(names.size()) != columns.cols()) {
    throw ConfigError("write_csv_table: " + std::to_string(names.size()) + " names for " +
                      std::to_string(columns.cols()) + " columns; give one name per column");
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(columns.size()) * 20 + 256);
  out += csv_header_text(names);
  append_csv_rows(out, columns);
  return out;
}

void write_csv_table(const std::filesystem::path& path, const std::vector<std::string>& names,
                     const Eigen::Ref<const Eigen::MatrixXd>& columns) {
  write_file_atomically(path, csv_table_text(names, columns));
}

std::vector<std::string> recording_csv_names(const Recording& recording) {
  const Eigen::Index n = recording.size();
  std::vector<std::string> names{"t_s"};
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
  return names;
}

void append_recording_rows(std::string& out, const Recording& recording) {
  std::vector<const Samples3*> blocks;
  for (const ImuSamples& imu : recording.imus) {
    for (const Samples3* samples : {&imu.acc, &imu.gyr, &imu.mag}) {
      if (samples->rows() > 0) blocks.push_back(samples);
    }
  }
  const Eigen::Index n = recording.size();
  for (const Samples3* block : blocks) {
    if (block->rows() != n) {
      throw ConfigError("write_recording_csv: a sensor has " + std::to_string(block->rows()) +
                        " rows for " + std::to_string(n) + " time stamps");
    }
  }
  for (const ExtraColumn& column : recording.extra) {
    if (column.values.size() != n) {
      throw ConfigError("write_recording_csv: extra column '" + column.name + "' has " +
                        std::to_string(column.values.size()) + " values for " + std::to_string(n) +
                        " time stamps");
    }
  }
  for (Eigen::Index r = 0; r < n; ++r) {
    append_number(out, recording.t_s(r));
    for (const Samples3* block : blocks) {
      for (Eigen::Index c = 0; c < 3; ++c) {
        out += ',';
        append_number(out, (*block)(r, c));
      }
    }
    for (const ExtraColumn& column : recording.extra) {
      out += ',';
      append_number(out, column.values(r));
    }
    out += '\n';
  }
}

std::string recording_csv_text(const Recording& recording) {
  const std::vector<std::string> names = recording_csv_names(recording);
  std::string out;
  out.reserve(names.size() * static_cast<std::size_t>(recording.size()) * 20 + 256);
  out += csv_header_text(names);
  append_recording_rows(out, recording);
  return out;
}

void write_recording_csv(const std::filesystem::path& path, const Recording& recording) {
  write_file_atomically(path, recording_csv_text(recording));
}

std::string json_text(const nlohmann::json& value) { return value.dump(2) + "\n"; }

void write_json(const std::filesystem::path& path, const nlohmann::json& value) {
  write_file_atomically(path, json_text(value));
}

}  // namespace mova::io
