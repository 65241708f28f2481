#pragma once
// Input checks shared by the signal area (internal, not installed).

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <string_view>

#include "../core/option_checks.hpp"

#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"

namespace mova::signal::detail {

/// The fix of every non-finite sample found by mova::require_finite in this area.
inline constexpr std::string_view kMissingSamplesFix =
    "remove or interpolate missing samples before filtering";

/// Throws InputError if `x` has fewer than `min_samples` samples.
inline void require_length(Eigen::Index n, Eigen::Index min_samples, const std::string& what,
                           const std::string& fix) {
  if (n < min_samples) {
    throw InputError(what + " has " + std::to_string(n) + " sample(s), at least " +
                         std::to_string(min_samples) + " are needed",
                     Location{}, fix);
  }
}

/// Throws ConfigError unless dt_s is finite and positive.
inline void require_period(double dt_s, const std::string& name) {
  mova::detail::require_positive(dt_s, name, "pass the sample period in seconds (1/fs)");
}

}  // namespace mova::signal::detail
