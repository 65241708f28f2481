#include "output_files.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>

#include "command.hpp"
#include "mova/core/error.hpp"
#include "report.hpp"

namespace mova::cli {

namespace {

namespace fs = std::filesystem;

// The path as the file system would resolve it: absolute, without "." and "..", and with the
// links of its existing part followed.
fs::path normalised(const fs::path& path) {
  std::error_code error;
  fs::path canonical = fs::weakly_canonical(fs::absolute(path, error), error);
  if (error) return fs::absolute(path).lexically_normal();
  return canonical;
}

// Two names of one file: the same normalised path, or the same existing inode (a hard link, a
// bind mount).
bool same_file(const fs::path& a, const fs::path& b) {
  if (normalised(a) == normalised(b)) return true;
  struct stat sa {};
  struct stat sb {};
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

// `path` (an existing file) lies inside the folder `folder`.
bool inside(const fs::path& path, const fs::path& folder) {
  const fs::path file = normalised(path);
  const fs::path root = normalised(folder);
  for (fs::path p = file.parent_path(); !p.empty(); p = p.parent_path()) {
    if (p == root) return true;
    if (p == p.parent_path()) break;
  }
  return false;
}

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

[[noreturn]] void not_finite(const std::string& what, const fs::path& path,
                             const std::string& likely_cause) {
  throw CommandFailure("the result is not finite: " + what + " (for " + path.string() +
                       "); likely cause: " + likely_cause + ". Nothing was written");
}

// The first non-finite number in `value`, as a JSON pointer ("/init/mag_norm"), or "".
std::string first_non_finite(const nlohmann::json& value, const std::string& where) {
  if (value.is_number_float()) {
    return std::isfinite(value.get<double>()) ? std::string() : (where.empty() ? "/" : where);
  }
  if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) {
      const std::string found = first_non_finite(value[i], where + "/" + std::to_string(i));
      if (!found.empty()) return found;
    }
  } else if (value.is_object()) {
    for (const auto& [key, item] : value.items()) {
      const std::string found = first_non_finite(item, where + "/" + key);
      if (!found.empty()) return found;
    }
  }
  return {};
}

// The first non-finite value of `table` in a column that must be finite: a CommandFailure naming
// the column and the row (counted from `first_row`).
void require_finite_rows(const Eigen::Ref<const Eigen::MatrixXd>& table,
                         const std::vector<std::string>& names, const std::vector<bool>& finite,
                         Eigen::Index first_row, const fs::path& path,
                         const std::string& likely_cause) {
  const bool has_time = !names.empty() && names.front() == "t_s";
  for (Eigen::Index c = 0; c < table.cols(); ++c) {
    const auto column = static_cast<std::size_t>(c);
    if (!finite.empty() && (column >= finite.size() || !finite[column])) continue;
    for (Eigen::Index r = 0; r < table.rows(); ++r) {
      if (std::isfinite(table(r, c))) continue;
      const std::string name = column < names.size() ? names[column] : std::to_string(c + 1);
      not_finite("column '" + name + "' is " + number(table(r, c)) + " at row " +
                     std::to_string(first_row + r) +
                     (has_time && c > 0 ? " (t = " + number(table(r, 0)) + " s)" : std::string()),
                 path, likely_cause);
    }
  }
}

// The time stamps, sensor samples and the extra columns named in `finite_extra` of `recording`
// are finite, else a CommandFailure naming the first other (its sample counted from
// `first_sample`).
void require_finite_recording(const Recording& recording,
                              const std::vector<std::string>& finite_extra,
                              Eigen::Index first_sample, const fs::path& path,
                              const std::string& likely_cause) {
  auto require = [&](const Eigen::Ref<const Eigen::MatrixXd>& values, const std::string& what) {
    for (Eigen::Index c = 0; c < values.cols(); ++c) {
      for (Eigen::Index r = 0; r < values.rows(); ++r) {
        if (std::isfinite(values(r, c))) continue;
        not_finite(
            what + " is " + number(values(r, c)) + " at sample " +
                std::to_string(first_sample + r) +
                (values.cols() > 1 ? " (axis " + std::string(1, static_cast<char>('x' + c)) + ")"
                                   : std::string()),
            path, likely_cause);
      }
    }
  };
  require(recording.t_s, "the time stamp");
  for (std::size_t i = 0; i < recording.imus.size(); ++i) {
    const ImuSamples& imu = recording.imus[i];
    const std::string number_of = recording.imus.size() > 1 ? std::to_string(i + 1) : "";
    require(imu.acc, "acc" + number_of);
    require(imu.gyr, "gyr" + number_of);
    require(imu.mag, "mag" + number_of);
  }
  for (const std::string& name : finite_extra) {
    if (const ExtraColumn* column = recording.find_extra(name)) {
      require(column->values, "column '" + name + "'");
    }
  }
}

}  // namespace

void OutputFiles::add_input(const fs::path& path) {
  if (!path.empty()) inputs_.push_back(path);
}

void OutputFiles::add_output(const std::optional<fs::path>& path, std::string option) {
  if (path) add_output(*path, std::move(option));
}

void OutputFiles::add_output(const fs::path& path, std::string option) {
  outputs_.push_back({path, std::move(option)});
}

void OutputFiles::check() const {
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    const Output& out = outputs_[i];
    const std::string name = quoted(out.path) + " (" + out.option + ")";
    if (out.path.empty() || !out.path.has_filename()) {
      throw ConfigError("the output " + name + " names no file. Fix: give a file name");
    }
    std::error_code error;
    const fs::file_status status = fs::status(out.path, error);
    if (fs::is_directory(status)) {
      throw ConfigError("the output " + name + " is a folder. Fix: give a file name, e.g. " +
                        (out.path / "result").string());
    }
    if (fs::exists(status) && !fs::is_regular_file(status)) {
      throw ConfigError("the output " + name +
                        " exists and is not a regular file. Fix: choose another path");
    }
    const fs::path folder = out.path.has_parent_path() ? out.path.parent_path() : fs::path(".");
    if (!fs::is_directory(folder, error) || ::access(folder.c_str(), W_OK | X_OK) != 0) {
      throw ConfigError("cannot write the output " + name + ": the folder " + quoted(folder) +
                        " does not exist or is not writable. Fix: create it or choose another "
                        "path");
    }
    for (const fs::path& input : inputs_) {
      const bool replaces =
          same_file(out.path, input) ||
          (fs::is_directory(input, error) && fs::exists(status) && inside(out.path, input));
      if (replaces) {
        throw ConfigError("the output " + name + " would overwrite the input " + quoted(input) +
                          ". Fix: give the output another name");
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (same_file(out.path, outputs_[j].path)) {
        throw ConfigError("the outputs " + quoted(outputs_[j].path) + " (" + outputs_[j].option +
                          ") and " + name +
                          " are the same file: one would overwrite the other. Fix: give each "
                          "output its own file");
      }
    }
  }
}

const OutputFiles::Output& OutputFiles::registered(const fs::path& path) const {
  for (const Output& out : outputs_) {
    if (out.path == path) return out;
  }
  throw InternalError("the output '" + path.string() + "' was staged without add_output()");
}

void OutputFiles::stage(const fs::path& path, std::string content) {
  (void)registered(path);
  transaction_.add(path, std::move(content));
}

void OutputFiles::stage_json(const std::optional<fs::path>& path, const nlohmann::json& document,
                             const std::string& likely_cause, bool allow_non_finite) {
  if (!path) return;
  if (!allow_non_finite) {
    if (const std::string where = first_non_finite(document, ""); !where.empty()) {
      not_finite("the value at " + where + " of the JSON summary is " +
                     number(document.at(nlohmann::json::json_pointer(where)).get<double>()),
                 *path, likely_cause);
    }
  }
  stage(*path, io::json_text(document));
}

void OutputFiles::stage_table(const fs::path& path, const std::vector<std::string>& names,
                              const Eigen::Ref<const Eigen::MatrixXd>& table,
                              const std::string& likely_cause, const std::vector<bool>& finite) {
  require_finite_rows(table, names, finite, 0, path, likely_cause);
  stage(path, io::csv_table_text(names, table));
}

void OutputFiles::stage_recording(const fs::path& path, const Recording& recording,
                                  const std::string& likely_cause,
                                  const std::vector<std::string>& finite_extra) {
  require_finite_recording(recording, finite_extra, 0, path, likely_cause);
  stage(path, io::recording_csv_text(recording));
}

OutputFiles::StreamedTable::StreamedTable(io::StreamedOutput& file, std::vector<std::string> names,
                                          std::string cause, std::vector<bool> finite)
    : file_(file), names_(std::move(names)), cause_(std::move(cause)), finite_(std::move(finite)) {}

void OutputFiles::StreamedTable::write(const Eigen::Ref<const Eigen::MatrixXd>& rows) {
  if (rows.cols() != static_cast<Eigen::Index>(names_.size())) {
    throw InternalError("a streamed table of " + std::to_string(names_.size()) +
                        " columns was given " + std::to_string(rows.cols()));
  }
  require_finite_rows(rows, names_, finite_, rows_, file_.destination(), cause_);
  io::append_csv_rows(file_.buffer(), rows);
  file_.flush_if_full();
  rows_ += rows.rows();
}

OutputFiles::StreamedRecording::StreamedRecording(io::StreamedOutput& file,
                                                  std::vector<std::string> names, std::string cause,
                                                  std::vector<std::string> finite_extra)
    : file_(file),
      names_(std::move(names)),
      cause_(std::move(cause)),
      finite_extra_(std::move(finite_extra)) {}

void OutputFiles::StreamedRecording::write(const Recording& block) {
  if (io::recording_csv_names(block) != names_) {
    throw InternalError("a block of a streamed recording has other columns than its first");
  }
  require_finite_recording(block, finite_extra_, samples_, file_.destination(), cause_);
  io::append_recording_rows(file_.buffer(), block);
  file_.flush_if_full();
  samples_ += block.size();
}

OutputFiles::StreamedTable& OutputFiles::stream_table(const fs::path& path,
                                                      const std::vector<std::string>& names,
                                                      const std::string& likely_cause,
                                                      const std::vector<bool>& finite) {
  (void)registered(path);
  const std::string header = io::csv_header_text(names);
  io::StreamedOutput& file = transaction_.add_streamed(path);
  file.write(header);
  tables_.push_back(
      std::unique_ptr<StreamedTable>(new StreamedTable(file, names, likely_cause, finite)));
  return *tables_.back();
}

OutputFiles::StreamedRecording& OutputFiles::stream_recording(
    const fs::path& path, const Recording& layout, const std::string& likely_cause,
    const std::vector<std::string>& finite_extra) {
  (void)registered(path);
  std::vector<std::string> names = io::recording_csv_names(layout);
  const std::string header = io::csv_header_text(names);
  io::StreamedOutput& file = transaction_.add_streamed(path);
  file.write(header);
  recordings_.push_back(std::unique_ptr<StreamedRecording>(
      new StreamedRecording(file, std::move(names), likely_cause, finite_extra)));
  return *recordings_.back();
}

void OutputFiles::commit() { transaction_.commit(); }

}  // namespace mova::cli
