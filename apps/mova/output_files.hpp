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

#include <Eigen/Core>
#include <filesystem>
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
  io::FileTransaction transaction_;
};

}  // namespace mova::cli
