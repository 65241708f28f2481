#pragma once
/// @file
/// @brief Atomic writers: a recording as CSV, a JSON document, a table of named columns.
///        Each writes a temporary file in the destination folder, fsyncs it and renames it over
///        the destination, so a reader never sees a half-written file; on failure the temporary
///        is removed and mova::Error is thrown.

#include <Eigen/Core>
#include <filesystem>
#include <memory>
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
class StreamedOutput;

class FileTransaction {
 public:
  FileTransaction();
  /// Removes the temporaries of streamed outputs not committed (a failed or abandoned command).
  ~FileTransaction();
  FileTransaction(FileTransaction&&) noexcept;
  FileTransaction& operator=(FileTransaction&&) noexcept;

  /// @brief Add an output; nothing is written before commit().
  /// @param path destination; its folder must exist
  /// @param content the bytes to write
  void add(std::filesystem::path path, std::string content);

  /// @brief Add an output written piece by piece (an output too large to hold in memory): its
  ///        temporary is created now (stale temporaries of killed runs removed first), the
  ///        StreamedOutput's bytes go into it as they come, and commit() flushes it and renames
  ///        it into place with the others. Without commit() it is removed.
  /// @throws mova::InputError when the temporary cannot be created
  StreamedOutput& add_streamed(const std::filesystem::path& path);

  /// @brief Write every output (see the class) and forget them.
  /// @throws mova::InputError naming the file and the system's reason
  void commit();

  /// @brief The outputs added so far.
  [[nodiscard]] const std::vector<std::pair<std::filesystem::path, std::string>>& files() const {
    return files_;
  }

 private:
  std::vector<std::pair<std::filesystem::path, std::string>> files_;
  std::vector<std::unique_ptr<StreamedOutput>> streamed_;
};

/// @brief The temporary file of one streamed output of a FileTransaction (see add_streamed).
class StreamedOutput {
 public:
  ~StreamedOutput();
  StreamedOutput(const StreamedOutput&) = delete;
  StreamedOutput& operator=(const StreamedOutput&) = delete;

  /// @brief Append bytes (buffered; written to the temporary in pieces of about 1 MB).
  /// @throws mova::InputError naming the file when writing fails (the temporary is removed)
  void write(std::string_view bytes);
  /// @brief The pending bytes, for formatting into directly; call flush_if_full() after.
  [[nodiscard]] std::string& buffer();
  /// @brief Writes the pending bytes when they are more than the buffer size.
  void flush_if_full();
  /// @brief Where the output goes on commit.
  [[nodiscard]] const std::filesystem::path& destination() const;
  /// @brief The temporary being written (empty once committed).
  [[nodiscard]] const std::string& temporary_path() const;

 private:
  friend class FileTransaction;
  explicit StreamedOutput(const std::filesystem::path& destination);
  struct Impl;
  std::unique_ptr<Impl> impl_;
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

/// @brief The header line of csv_table_text (with its newline).
/// @throws mova::ConfigError for a name with a line break
[[nodiscard]] std::string csv_header_text(const std::vector<std::string>& names);

/// @brief Appends `rows` as csv_table_text formats its rows (one line each).
void append_csv_rows(std::string& out, const Eigen::Ref<const Eigen::MatrixXd>& rows);

/// @brief The column names write_recording_csv writes for `recording` (its layout: IMUs,
///        sensors, units, extra columns); a streamed recording's blocks share them.
/// @throws mova::ConfigError as write_recording_csv for columns it cannot write
[[nodiscard]] std::vector<std::string> recording_csv_names(const Recording& recording);

/// @brief Appends the samples of `recording` as write_recording_csv formats its rows.
void append_recording_rows(std::string& out, const Recording& recording);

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
