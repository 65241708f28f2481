#pragma once
// Input checks shared by the signal area (internal, not installed).

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"

namespace mova::signal::detail {

/// Throws InputError naming the first non-finite sample of `x` (and its 1-based column when x
/// has more than one).
inline void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& x, const std::string& what) {
  mova::require_finite(x, what, "remove or interpolate missing samples before filtering");
}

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
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) {
    throw ConfigError(name + " must be finite and > 0, got " + std::to_string(dt_s) +
                      ". Fix: pass the sample period in seconds (1/fs)");
  }
}

}  // namespace mova::signal::detail
