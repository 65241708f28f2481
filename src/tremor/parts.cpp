#include "parts.hpp"

#include <algorithm>

namespace mova::tremor::detail {

double median_step_s(const Eigen::VectorXd& t_s) {
  std::vector<double> steps(static_cast<std::size_t>(t_s.size() - 1));
  for (Eigen::Index k = 0; k + 1 < t_s.size(); ++k) {
    steps[static_cast<std::size_t>(k)] = t_s(k + 1) - t_s(k);
  }
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

std::vector<IndexRange> contiguous_parts(const Eigen::VectorXd& t_s, double gap_periods) {
  const Eigen::Index n = t_s.size();
  if (n < 2) return {IndexRange{0, n}};
  const double limit = gap_periods * median_step_s(t_s);
  std::vector<IndexRange> parts;
  Eigen::Index begin = 0;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    if (t_s(k + 1) - t_s(k) > limit) {
      parts.push_back({begin, k + 1});
      begin = k + 1;
    }
  }
  parts.push_back({begin, n});
  return parts;
}

}  // namespace mova::tremor::detail
