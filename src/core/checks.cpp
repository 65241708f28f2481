#include "mova/core/checks.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "mova/core/error.hpp"
#include "mova/core/format.hpp"

namespace mova {

namespace {

// 9 significant digits: enough to tell apart two stamps 1 ns apart at 10 s, unlike
// std::to_string's 6 decimals.
std::string seconds(double value) { return format_number(value, 9); }

// The first non-finite entry of x, earliest sample first whichever column it is in.
std::optional<std::pair<Eigen::Index, Eigen::Index>> first_non_finite(
    const Eigen::Ref<const Eigen::MatrixXd>& x) {
  if (x.allFinite()) return std::nullopt;
  for (Eigen::Index k = 0; k < x.rows(); ++k) {
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      if (!std::isfinite(x(k, c))) return std::pair{k, c};
    }
  }
  return std::nullopt;
}

}  // namespace

void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& x, std::string_view what,
                    std::string_view fix, std::optional<std::string_view> axis_prefix,
                    Eigen::Index first_sample) {
  const auto bad = first_non_finite(x);
  if (!bad) return;
  const auto [k, c] = *bad;
  Location where;
  where.sample = first_sample + k;
  if (axis_prefix && x.cols() == 3) {
    where.column_name = std::string(*axis_prefix) + "xyz"[c];
  } else if (x.cols() > 1) {
    where.column = c + 1;
  }
  throw InputError(std::string(what) + " has a non-finite value (" + format_number(x(k, c)) + ")",
                   where, std::string(fix));
}

void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& x, std::string_view what,
                    std::string_view fix, std::span<const std::string> column_names, Location where,
                    std::int64_t first_line) {
  const auto bad = first_non_finite(x);
  if (!bad) return;
  const auto [k, c] = *bad;
  std::string column = std::string(what) + " " + std::to_string(c + 1);
  if (static_cast<std::size_t>(c) < column_names.size()) {
    column += " '" + column_names[static_cast<std::size_t>(c)] + "'";
  }
  where.sample = k;
  if (first_line > 0) where.line = first_line + k;
  throw InputError(column + " has a non-finite value (" + format_number(x(k, c)) + ")", where,
                   std::string(fix));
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
