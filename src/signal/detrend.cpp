#include "mova/signal/detrend.hpp"

#include <algorithm>
#include <string>

#include "checks.hpp"

namespace mova::signal {
namespace {

// Least-squares line through one piece, written about the piece's centre so that the normal
// equations are diagonal (same solution as SciPy's lstsq, better conditioned).
void remove_line(Eigen::Ref<Eigen::VectorXd> piece) {
  const Eigen::Index n = piece.size();
  if (n == 0) return;
  const double mean = piece.mean();
  if (n == 1) {
    piece.setZero();
    return;
  }
  const Eigen::ArrayXd u = Eigen::ArrayXd::LinSpaced(n, 0.0, static_cast<double>(n - 1)) -
                           0.5 * static_cast<double>(n - 1);
  const double slope = (u * (piece.array() - mean)).sum() / u.square().sum();
  piece.array() -= mean + slope * u;
}

}  // namespace

Eigen::VectorXd detrend(const Eigen::Ref<const Eigen::VectorXd>& x, DetrendType type,
                        const std::vector<Eigen::Index>& breakpoints) {
  const Eigen::Index n = x.size();
  detail::require_length(n, 1, "the signal to detrend", "pass a non-empty signal");
  require_finite(x, "the signal to detrend", detail::kMissingSamplesFix);
  if (!breakpoints.empty() && type != DetrendType::kLinear) {
    throw ConfigError(
        "detrend breakpoints apply to linear detrending only. Fix: use DetrendType::kLinear or "
        "pass no breakpoints");
  }
  Eigen::VectorXd y = x;
  switch (type) {
    case DetrendType::kNone:
      return y;
    case DetrendType::kConstant:
      y.array() -= y.mean();
      return y;
    case DetrendType::kLinear:
      break;
  }
  std::vector<Eigen::Index> edges{0, n};
  for (const Eigen::Index b : breakpoints) {
    if (b < 0 || b > n) {
      Location where;
      where.sample = b;
      throw InputError(
          "detrend breakpoint " + std::to_string(b) + " is outside [0, " + std::to_string(n) + "]",
          where, "give breakpoints as sample indices within the signal");
    }
    edges.push_back(b);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    remove_line(y.segment(edges[i], edges[i + 1] - edges[i]));
  }
  return y;
}

Eigen::MatrixXd detrend_columns(const Eigen::Ref<const Eigen::MatrixXd>& x, DetrendType type) {
  require_finite(x, "the signals to detrend", detail::kMissingSamplesFix);
  Eigen::MatrixXd y(x.rows(), x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c) y.col(c) = detrend(x.col(c), type);
  return y;
}

}  // namespace mova::signal
