#pragma once
/// @file
/// @brief Input checks shared by every area, reporting through mova::InputError.

#include <Eigen/Core>
#include <optional>
#include <string_view>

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

}  // namespace mova
