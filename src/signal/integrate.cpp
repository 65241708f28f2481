#include "mova/signal/integrate.hpp"

#include <string>

#include "checks.hpp"

namespace mova::signal {

DoubleIntegral double_integrate(const Eigen::Ref<const Eigen::MatrixXd>& acc, double dt_s) {
  detail::require_period(dt_s, "the sample period dt_s");
  const Eigen::Index n = acc.rows();
  detail::require_length(n, 1, "the acceleration to integrate", "pass at least one sample");
  require_finite(acc, "the acceleration to integrate", detail::kMissingSamplesFix);
  DoubleIntegral out{Eigen::MatrixXd::Zero(n, acc.cols()), Eigen::MatrixXd::Zero(n, acc.cols())};
  const double half_t2 = 0.5 * dt_s * dt_s;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    out.velocity.row(k + 1) = out.velocity.row(k) + dt_s * acc.row(k);  // (8.5)
    out.position.row(k + 1) =
        out.position.row(k) + dt_s * out.velocity.row(k) + half_t2 * acc.row(k);  // (8.6)
  }
  return out;
}

Eigen::VectorXd cumulative_trapezoid(const Eigen::Ref<const Eigen::VectorXd>& x, double dt_s) {
  detail::require_period(dt_s, "the sample period dt_s");
  const Eigen::Index n = x.size();
  detail::require_length(n, 1, "the signal to integrate", "pass at least one sample");
  require_finite(x, "the signal to integrate", detail::kMissingSamplesFix);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 1; k < n; ++k) out(k) = out(k - 1) + 0.5 * dt_s * (x(k - 1) + x(k));
  return out;
}

double trapezoid(const Eigen::Ref<const Eigen::VectorXd>& y,
                 const Eigen::Ref<const Eigen::VectorXd>& x) {
  const Eigen::Index n = y.size();
  if (x.size() != n) {
    throw InputError("trapezoid: " + std::to_string(n) + " ordinates but " +
                         std::to_string(x.size()) + " abscissae",
                     Location{}, "pass one abscissa per ordinate");
  }
  require_finite(y, "the ordinates", detail::kMissingSamplesFix);
  require_finite(x, "the abscissae", detail::kMissingSamplesFix);
  if (n < 2) return 0.0;
  const Eigen::ArrayXd dx = x.tail(n - 1) - x.head(n - 1);
  return 0.5 * (dx * (y.tail(n - 1) + y.head(n - 1)).array()).sum();
}

}  // namespace mova::signal
