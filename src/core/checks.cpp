#include "mova/core/checks.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "mova/core/error.hpp"

namespace mova {

namespace {

// 9 significant digits: enough to tell apart two stamps 1 ns apart at 10 s, unlike
// std::to_string's 6 decimals.
std::string seconds(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

}  // namespace

void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& x, std::string_view what,
                    std::string_view fix, std::optional<std::string_view> axis_prefix,
                    Eigen::Index first_sample) {
  if (x.allFinite()) return;
  // Report the earliest sample, whichever column it is in.
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      if (std::isfinite(x(k, c))) continue;
      Location where;
      where.sample = first_sample + k;
      if (axis_prefix && x.cols() == 3) {
        where.column_name = std::string(*axis_prefix) + "xyz"[c];
      } else if (x.cols() > 1) {
        where.column = c + 1;
      }
      throw InputError(
          std::string(what) + " has a non-finite value (" + std::to_string(x(k, c)) + ")", where,
          std::string(fix));
    }
  }
}

void require_increasing(const Eigen::Ref<const Eigen::VectorXd>& t, std::string_view what,
                        std::string_view fix, Location where,
                        std::span<const std::int64_t> line_of_sample) {
  auto fail = [&](Eigen::Index k, const std::string& message) {
    where.sample = k;
    if (static_cast<std::size_t>(k) < line_of_sample.size()) {
      where.line = line_of_sample[static_cast<std::size_t>(k)];
    }
    throw InputError(message, where, std::string(fix));
  };
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t(k))) {
      fail(k, "non-finite time stamp (" + seconds(t(k)) + ") in " + std::string(what));
    }
    if (k > 0 && !(t(k) > t(k - 1))) {
      fail(k, std::string(t(k) == t(k - 1) ? "repeated" : "decreasing") + " time stamp (" +
                  seconds(t(k)) + " s after " + seconds(t(k - 1)) + " s) in " + std::string(what) +
                  ": time stamps must increase strictly");
    }
  }
}

}  // namespace mova
