#include "mova/core/checks.hpp"

#include <cmath>
#include <string>

#include "mova/core/error.hpp"

namespace mova {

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

}  // namespace mova
