#pragma once
/// @file
/// @brief Atomic writers: a recording as CSV, a JSON document, a table of named columns.
///        Each writes a temporary file in the destination folder, fsyncs it and renames it over
///        the destination, so a reader never sees a half-written file; on failure the temporary
///        is removed and mova::Error is thrown.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mova/core/recording.hpp"

namespace mova::io {

/// @brief Several outputs written as one: each goes to a temporary file beside its
///        destination (`.NAME.tmp-PID-N`), and only when every temporary is complete and flushed
///        are they renamed into place. When writing any of them fails, every temporary is removed
///        and no destination is touched. (A failure of the renames themselves, after all
///        temporaries were written, is not expected on a local file system; the outputs renamed
///        before it stay.)
///
/// Before writing, temporaries of earlier runs that were killed are removed: a file
/// `.NAME.tmp-PID-N` beside a destination NAME whose process PID no longer runs.
class FileTransaction {
 public:
  /// @brief Add an output; nothing is written before commit().
  /// @param path destination; its folder must exist
  /// @param content the bytes to write
  void add(std::filesystem::path path, std::string content);

  /// @brief Write every output (see the class) and forget them.
  /// @throws mova::InputError naming the file and the system's reason
  void commit();

  /// @brief The outputs added so far.
  [[nodiscard]] const std::vector<std::pair<std::filesystem::path, std::string>>& files() const {
    return files_;
  }

 private:
  std::vector<std::pair<std::filesystem::path, std::string>> files_;
};

/// @brief Remove temporaries of killed runs beside `destination` (see FileTransaction).
/// @return how many were removed
int remove_stale_temporaries(const std::filesystem::path& destination);

/// @brief Write `content` to `path` atomically (temporary file in the same folder, fsync,
///        rename): a FileTransaction of one file.
/// @param path destination; its folder must exist
/// @param content the bytes to write
/// @throws mova::Error naming the file and the system's reason
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// @brief The text write_csv_table writes.
[[nodiscard]] std::string csv_table_text(const std::vector<std::string>& names,
                                         const Eigen::Ref<const Eigen::MatrixXd>& columns);

/// @brief The text write_recording_csv writes.
[[nodiscard]] std::string recording_csv_text(const Recording& recording);

/// @brief The text write_json writes.
[[nodiscard]] std::string json_text(const nlohmann::json& value);

/// @brief Write a table of named numeric columns as CSV (shortest round-trip decimal form,
///        `nan` for NaN), e.g. orientation output `t_s,qw,qx,qy,qz`.
/// @param path destination `.csv`
/// @param names one header name per column; one with a comma or a quote is written quoted (""
///        for a quote), so that read_csv reads it back; a line break is a ConfigError
/// @param columns N×k, one row per line
/// @throws mova::ConfigError when names.size() != columns.cols()
void write_csv_table(const std::filesystem::path& path, const std::vector<std::string>& names,
                     const Eigen::Ref<const Eigen::MatrixXd>& columns);

/// @brief Write a recording as CSV that read_csv reads back exactly: `t_s`, then per IMU
///        `acc_{x,y,z}_<unit>`, `gyr_…`, `mag_…` (numbered `acc1_…`, `acc2_…` for two IMUs, unit
///        suffix from enum_name(unit)), then the extra columns.
/// @param path destination `.csv`
/// @param recording every channel with one row per time stamp
void write_recording_csv(const std::filesystem::path& path, const Recording& recording);

/// @brief Write a JSON document (indented by 2, newline at the end).
/// @param path destination `.json`
/// @param value the document
void write_json(const std::filesystem::path& path, const nlohmann::json& value);

}  // namespace mova::io
