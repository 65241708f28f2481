#pragma once
/// @file
/// @brief Input checks shared by every area, reporting through mova::InputError.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "mova/core/error.hpp"

namespace mova {

/// @brief Throws mova::InputError at the first non-finite value (NaN, ±Inf) of `x`.
/// @param x N×k samples, one per row
/// @param what what `x` is, e.g. "the signal to detrend"; the message is "<what> has a
///        non-finite value (nan)"
/// @param fix what the user can do about it
/// @param axis_prefix for a 3-axis signal, names the column `<prefix>x|y|z` (e.g. "gyr_" →
///        "gyr_y", "" → "y"); nullopt reports the 1-based column number when k > 1
/// @param first_sample sample index of row 0 of `x`, when `x` is part of a recording
void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& x, std::string_view what,
                    std::string_view fix,
                    std::optional<std::string_view> axis_prefix = std::nullopt,
                    Eigen::Index first_sample = 0);

/// @brief As above, for a table whose columns have names: the message is "<what> <c> '<name>'
///        has a non-finite value (nan)" (c 1-based; the name left out past the end of
///        `column_names`), and the location is `where` (a file) with the sample, and the line
///        `first_line` + sample when `first_line` > 0.
/// @param first_line 1-based file line of row 0 of `x`, or 0 when `x` did not come from a file
void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& x, std::string_view what,
                    std::string_view fix, std::span<const std::string> column_names, Location where,
                    std::int64_t first_line = 0);

/// @brief Throws mova::InputError at the first time stamp of `t` that is not finite or not
///        greater than the one before it. The message is "non-finite time stamp (nan) in
///        <what>" or "repeated|decreasing time stamp (0.010000001 s after 0.0100000015 s) in
///        <what>: time stamps must increase strictly" (values with 9 significant digits).
/// @param t [s] time stamps, N×1
/// @param what where `t` comes from, e.g. "the sample times", "the time column"
/// @param fix what the user can do about it
/// @param where file and column name for the message; the sample index (and, with
///        `line_of_sample`, the line) of the offending stamp is filled in
/// @param line_of_sample empty, or the 1-based file line of every sample (size N)
void require_increasing(const Eigen::Ref<const Eigen::VectorXd>& t, std::string_view what,
                        std::string_view fix, Location where = {},
                        std::span<const std::int64_t> line_of_sample = {});

}  // namespace mova
