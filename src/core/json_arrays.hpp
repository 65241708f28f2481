#pragma once
// Eigen values in the library's JSON (private to src/): the one convention every *_json.cpp
// writes, documented in docs/file-formats.md.

#include <Eigen/Core>
#include <cmath>
#include <nlohmann/json.hpp>

namespace mova::detail {

/// A vector (one column) as a flat array; any other matrix, a row vector included, as an array
/// of rows.
template <typename Derived>
[[nodiscard]] nlohmann::json json_array(const Eigen::DenseBase<Derived>& m) {
  auto out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    if (m.cols() == 1) {
      out.push_back(static_cast<double>(m(i, 0)));
      continue;
    }
    auto row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(static_cast<double>(m(i, j)));
    out.push_back(row);
  }
  return out;
}

/// A finite number, or null (JSON has no NaN or infinity).
[[nodiscard]] inline nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace mova::detail
