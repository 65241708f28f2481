#pragma once
// Internal to the library: the option checks every area's validate() uses. Each failure is a
// ConfigError in one shape, "<Struct::member> must be <requirement> (got <value>). Fix: <fix>",
// so that the CLI (apps/mova/report.cpp, kFlagOfMember) and Python (python/bind_io.cpp,
// with_python_names) can map the member to their own names.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <string_view>

#include "mova/core/error.hpp"
#include "mova/core/format.hpp"

namespace mova::detail {

/// Throws ConfigError(message) unless ok: for checks that relate several options, whose
/// message does not fit the one shape below.
inline void require(bool ok, const std::string& message) {
  if (!ok) throw ConfigError(message);
}

/// The text of a value in a message (mova::format_number: 0.1, 1e-07, inf, nan).
inline std::string number(double value) { return format_number(value); }

/// " (got <value>)".
inline std::string got(double value) { return " (got " + number(value) + ")"; }

/// Throws "<name> must be <requirement> (got <value>). Fix: <fix>" unless ok.
/// @param name the member, e.g. "TremorOptions::band_high_hz"
/// @param requirement e.g. "finite and > band_low_hz"
inline void require_option(bool ok, std::string_view name, std::string_view requirement,
                           double value, std::string_view fix) {
  require(ok, std::string(name) + " must be " + std::string(requirement) + got(value) +
                  ". Fix: " + std::string(fix));
}

/// A duration or rate that must be finite and > 0.
inline void require_positive(double value, std::string_view name, std::string_view fix) {
  require_option(std::isfinite(value) && value > 0.0, name, "finite and > 0", value, fix);
}

/// An amplitude, rest time... that must be finite and >= 0.
inline void require_non_negative(double value, std::string_view name, std::string_view fix) {
  require_option(std::isfinite(value) && value >= 0.0, name, "finite and >= 0", value, fix);
}

/// "r×c" of a matrix, for shape messages.
inline std::string shape(const Eigen::MatrixXd& x) {
  return std::to_string(x.rows()) + "x" + std::to_string(x.cols());
}

/// A model matrix given as a setting whose entries must all be finite (a NaN would propagate
/// silently through the matrix exponential or the Schur form). Names the first non-finite entry
/// by its 0-based (row, column).
inline void require_finite_matrix(const Eigen::MatrixXd& x, std::string_view name) {
  if (x.allFinite()) return;
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      require(std::isfinite(x(i, j)),
              std::string(name) + " has a non-finite entry " + number(x(i, j)) + " at (" +
                  std::to_string(i) + ", " + std::to_string(j) +
                  ") (0-based). Fix: pass a model with finite coefficients");
    }
  }
}

/// q / |q| after checking that q is finite and not zero (a zero or NaN quaternion has no
/// rotation; a non-unit one is only scaled, so it is normalised rather than rejected).
inline Eigen::Quaterniond unit_quaternion(const Eigen::Quaterniond& q, std::string_view name) {
  const double n = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  require(std::isfinite(q.w()) && std::isfinite(q.x()) && std::isfinite(q.y()) &&
              std::isfinite(q.z()) && std::isfinite(n) && n > 0.0,
          std::string(name) +
              " must be a finite quaternion [w x y z] of non-zero norm (it is normalised); got |q| "
              "= " +
              number(n) + ". Fix: pass a unit quaternion, e.g. the identity [1 0 0 0]");
  return {q.w() / n, q.x() / n, q.y() / n, q.z() / n};
}

}  // namespace mova::detail
