#pragma once
// Small helpers shared by the commands: JSON conversion of Eigen values and terminal formatting.

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mova/core/allan.hpp"
#include "mova/core/plausibility.hpp"
#include "mova/core/recording.hpp"
#include "mova/core/stationary.hpp"
#include "mova/core/statistics.hpp"
#include "mova/core/statistics_json.hpp"

namespace mova::cli {

/// A vector (one column) as a flat array; a matrix as an array of rows.
template <typename Derived>
[[nodiscard]] nlohmann::json to_json(const Eigen::DenseBase<Derived>& m) {
  auto row_json = [&m](Eigen::Index i) {
    auto row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(static_cast<double>(m(i, j)));
    return row;
  };
  auto out = nlohmann::json::array();
  if (m.cols() == 1) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(static_cast<double>(m(i, 0)));
  } else {
    for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(row_json(i));
  }
  return out;
}
// The library's results as JSON (found by argument-dependent lookup from here).
using mova::to_json;

/// "acc (m/s²)", "gyr (rad/s)", … for a human summary.
[[nodiscard]] std::string unit_label(AccUnit unit);
[[nodiscard]] std::string unit_label(GyrUnit unit);
[[nodiscard]] std::string unit_label(MagUnit unit);

/// The comma-separated items of an option's value ("a,b" → {"a", "b"}; empty items kept).
[[nodiscard]] std::vector<std::string> split_commas(const std::string& list);

/// Every line of `text` prefixed with `prefix` (for the multi-line brief_report()s).
[[nodiscard]] std::string indent(const std::string& text, const std::string& prefix = "  ");

/// A number for a message: six significant digits, %g style ("0.1", "1e+300", "1e-07", "nan");
/// never an integer conversion that could overflow.
[[nodiscard]] std::string number(double value);

/// `message` with the library's option members ("ReadOptions::rate_hz") named by the CLI flags
/// that set them ("--rate"), from the one table in report.cpp; for errors and notes.
[[nodiscard]] std::string with_cli_flags(std::string message);

/// A message's echo of a value the user gave: at most 40 characters, then "… (N bytes)".
[[nodiscard]] std::string shortened(const std::string& text);

/// Option checks for CLI11 that accept only finite numbers and say so in a short message (CLI11's
/// own ranges print the limits of a double with 309 digits and let "nan" through).
[[nodiscard]] CLI::Validator finite_number();
[[nodiscard]] CLI::Validator positive_number();      ///< finite and > 0
[[nodiscard]] CLI::Validator non_negative_number();  ///< finite and >= 0

/// Fixed-point formatting with `digits` after the point.
[[nodiscard]] std::string fixed(double value, int digits);

// ---- Plausibility warnings (docs/file-formats.md): in every command's summary and JSON. ----

/// This CLI's flag for a library option member ("ReadOptions::gyr_unit" → "--gyr-unit"), or
/// "" when the option has no flag.
[[nodiscard]] std::string flag_for_option(const std::string& member);

/// check_plausibility() of a recording, with the library's default thresholds.
[[nodiscard]] std::vector<Warning> plausibility_warnings(const Recording& rec);

/// Prints "warnings:" and one line per warning, "  - [code] message (fix: --flag value)";
/// nothing when there is none.
void print_warnings(const std::vector<Warning>& warnings);

/// Appends the warnings to out["warnings"] as {code, message[, option, value, flag]} objects.
/// Plain-text warnings already there (a result's own) become {code: plain_code, message}.
void add_warnings_json(nlohmann::json& out, const std::vector<Warning>& warnings,
                       const std::string& plain_code = "note");

/// Plain-text warnings of a library result as Warning objects with one code.
[[nodiscard]] std::vector<Warning> as_warnings(const std::vector<std::string>& messages,
                                               const std::string& code);

}  // namespace mova::cli
