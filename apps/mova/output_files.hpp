#pragma once
// The output files of one command, written as one transaction (docs/cli.md, "Outputs"):
//
//   OutputFiles outputs;
//   outputs.add_input(input.path);
//   outputs.add_output(output, "-o");
//   outputs.add_output(json_path, "--json");
//   outputs.check();                       // before anything is read or computed
//   ... compute ...
//   outputs.stage_table(output, names, table, cause);
//   outputs.stage_json(json_path, summary, cause);
//   outputs.commit();                      // all are renamed into place, or none is
//
// A result with a non-finite number where a finite one is promised is a CommandFailure (exit 1)
// thrown while staging, so nothing is written.
//
// An output too long to hold in memory (a quaternion per sample of a day) is streamed: its
// rows go block by block into its temporary beside the destination, which commit() renames
// into place with the others; when the command fails or throws before commit() (a non-finite
// row late in the file included), the temporary is removed and no output appears:
//
//   OutputFiles::StreamedTable& q = outputs.stream_table(output, names, cause);
//   while (...) q.write(block_rows);
//   outputs.commit();

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/io/writer.hpp"

namespace mova::cli {

class OutputFiles {
 public:
  /// A file or export folder the command reads: no output may replace it.
  void add_input(const std::filesystem::path& path);
  /// An output (when given) and the option that names it, e.g. "-o" or "--json".
  void add_output(const std::optional<std::filesystem::path>& path, std::string option);
  void add_output(const std::filesystem::path& path, std::string option);

  /// Throws ConfigError when an output is an input (the same path after normalisation, the same
  /// file through a link, or an existing file inside an input folder), is another output, is a
  /// folder or other non-regular file, or lies in a folder that does not exist or cannot be
  /// written.
  void check() const;

  /// Keeps `content` for `path` (an output added before) until commit().
  void stage(const std::filesystem::path& path, std::string content);
  /// stage() of the JSON text when `path` was given. Unless `allow_non_finite` (a result kept
  /// for inspection), a NaN or infinite number in `document` is a CommandFailure naming it and
  /// `likely_cause`.
  void stage_json(const std::optional<std::filesystem::path>& path, const nlohmann::json& document,
                  const std::string& likely_cause, bool allow_non_finite = false);
  /// stage() of a CSV table; a non-finite value in a column whose `finite[c]` is true (every
  /// column when `finite` is empty) is a CommandFailure naming the column, the row and
  /// `likely_cause`.
  void stage_table(const std::filesystem::path& path, const std::vector<std::string>& names,
                   const Eigen::Ref<const Eigen::MatrixXd>& table, const std::string& likely_cause,
                   const std::vector<bool>& finite = {});
  /// stage() of a recording; its time stamps and sensor samples must be finite (a file with
  /// others does not read back), and so must the extra columns named in `finite_extra`.
  void stage_recording(const std::filesystem::path& path, const Recording& recording,
                       const std::string& likely_cause,
                       const std::vector<std::string>& finite_extra = {});

  /// A CSV table written block by block (see the top of this file).
  class StreamedTable {
   public:
    /// Appends `rows` (one column per name), checked as stage_table checks a table; the row
    /// numbers of a message count from the table's first row.
    void write(const Eigen::Ref<const Eigen::MatrixXd>& rows);
    /// Rows written so far.
    [[nodiscard]] Eigen::Index rows() const { return rows_; }

   private:
    friend class OutputFiles;
    StreamedTable(io::StreamedOutput& file, std::vector<std::string> names, std::string cause,
                  std::vector<bool> finite);
    io::StreamedOutput& file_;
    std::vector<std::string> names_;
    std::string cause_;
    std::vector<bool> finite_;
    Eigen::Index rows_ = 0;
  };

  /// A recording written block by block, with the header and layout of write_recording_csv.
  class StreamedRecording {
   public:
    /// Appends the samples of `block` (the layout of the recording given to stream_recording),
    /// checked as stage_recording checks a recording; sample numbers count from the first.
    void write(const Recording& block);
    /// Samples written so far.
    [[nodiscard]] Eigen::Index samples() const { return samples_; }

   private:
    friend class OutputFiles;
    StreamedRecording(io::StreamedOutput& file, std::vector<std::string> names, std::string cause,
                      std::vector<std::string> finite_extra);
    io::StreamedOutput& file_;
    std::vector<std::string> names_;
    std::string cause_;
    std::vector<std::string> finite_extra_;
    Eigen::Index samples_ = 0;
  };

  /// Opens the streamed table `path` (an output added before): the header now, the rows
  /// through write(); `finite` as for stage_table.
  StreamedTable& stream_table(const std::filesystem::path& path,
                              const std::vector<std::string>& names,
                              const std::string& likely_cause,
                              const std::vector<bool>& finite = {});
  /// Opens the streamed recording `path` with the layout (IMUs, sensors, units, extra columns)
  /// of `layout` (e.g. the first block); `finite_extra` as for stage_recording.
  StreamedRecording& stream_recording(const std::filesystem::path& path, const Recording& layout,
                                      const std::string& likely_cause,
                                      const std::vector<std::string>& finite_extra = {});

  /// Writes every staged output (temporaries first, then the renames) and clears the stage.
  void commit();

 private:
  struct Output {
    std::filesystem::path path;
    std::string option;
  };
  [[nodiscard]] const Output& registered(const std::filesystem::path& path) const;

  std::vector<std::filesystem::path> inputs_;
  std::vector<Output> outputs_;
  std::vector<std::unique_ptr<StreamedTable>> tables_;
  std::vector<std::unique_ptr<StreamedRecording>> recordings_;
  io::FileTransaction transaction_;
};

}  // namespace mova::cli
