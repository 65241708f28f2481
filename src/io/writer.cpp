#include "mova/io/writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "mova/core/error.hpp"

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
  // O_EXCL with a unique name instead of mkstemp: the file gets mode 0666 minus the umask, as
  // any output file would, without touching the process-wide umask.
  static std::atomic<unsigned> counter{0};
  std::string temporary;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    std::string name = ".";
    name += path.filename().string();
    name += ".tmp-";
    name += std::to_string(::getpid());
    name += '-';
    name += std::to_string(counter.fetch_add(1));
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
    if (names[c].find_first_of(",\"\n") != std::string::npos) {
      throw ConfigError("write_csv_table: the column name '" + names[c] +
                        "' contains a comma, quote or line break");
    }
    if (c > 0) out += ',';
    out += names[c];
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
  std::vector<std::pair<const Samples3*, std::string>> blocks;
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
      blocks.emplace_back(samples, "");
    }
  }
  for (const ExtraColumn& column : recording.extra) {
    if (column.values.size() != n) {
      throw ConfigError("write_recording_csv: extra column '" + column.name + "' has " +
                        std::to_string(column.values.size()) + " values for " + std::to_string(n) +
                        " time stamps");
    }
    names.push_back(column.name);
  }
  Eigen::MatrixXd table(n, static_cast<Eigen::Index>(names.size()));
  table.col(0) = recording.t_s;
  Eigen::Index c = 1;
  for (const auto& block : blocks) {
    table.middleCols(c, 3) = *block.first;
    c += 3;
  }
  for (const ExtraColumn& column : recording.extra) table.col(c++) = column.values;
  write_csv_table(path, names, table);
}

void write_json(const std::filesystem::path& path, const nlohmann::json& value) {
  write_file_atomically(path, value.dump(2) + "\n");
}

}  // namespace mova::io
