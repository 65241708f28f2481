#include "mova/signal/derivative.hpp"

#include <string>

#include "checks.hpp"
#include "mova/core/checks.hpp"

namespace mova::signal {
namespace {

void check_edge_order(int edge_order, Eigen::Index n) {
  if (edge_order != 1 && edge_order != 2) {
    throw ConfigError("gradient edge_order must be 1 or 2, got " + std::to_string(edge_order) +
                      ". Fix: pass 1 (first-order ends) or 2 (second-order ends)");
  }
  detail::require_length(n, edge_order + 1, "the signal to differentiate",
                         "use a longer signal or edge_order 1");
}

}  // namespace

Eigen::VectorXd gradient(const Eigen::Ref<const Eigen::VectorXd>& x, double dt_s, int edge_order) {
  detail::require_period(dt_s, "the sample period dt_s");
  const Eigen::Index n = x.size();
  check_edge_order(edge_order, n);
  require_finite(x, "the signal to differentiate", detail::kMissingSamplesFix);
  Eigen::VectorXd d(n);
  // thesis (6.8): symmetric difference quotient in the interior.
  if (n > 2) d.segment(1, n - 2) = (x.tail(n - 2) - x.head(n - 2)) / (2.0 * dt_s);
  if (edge_order == 1) {
    d(0) = (x(1) - x(0)) / dt_s;
    d(n - 1) = (x(n - 1) - x(n - 2)) / dt_s;
  } else {
    // Second-order one-sided differences (derivative of the parabola through three samples).
    d(0) = (-1.5 * x(0) + 2.0 * x(1) - 0.5 * x(2)) / dt_s;
    d(n - 1) = (0.5 * x(n - 3) - 2.0 * x(n - 2) + 1.5 * x(n - 1)) / dt_s;
  }
  return d;
}

Eigen::VectorXd gradient(const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& t_s, int edge_order) {
  const Eigen::Index n = x.size();
  if (t_s.size() != n) {
    throw InputError("the signal has " + std::to_string(n) + " samples but " +
                         std::to_string(t_s.size()) + " sample times were given",
                     Location{}, "pass one time stamp per sample");
  }
  check_edge_order(edge_order, n);
  require_finite(x, "the signal to differentiate", detail::kMissingSamplesFix);
  require_finite(t_s, "the sample times", detail::kMissingSamplesFix);
  const Eigen::VectorXd h = t_s.tail(n - 1) - t_s.head(n - 1);
  require_increasing(t_s, "the sample times",
                     "sort the samples by time and drop duplicated time stamps");
  Eigen::VectorXd d(n);
  // Derivative at the middle node of the parabola through three neighbouring samples.
  for (Eigen::Index k = 1; k + 1 < n; ++k) {
    const double hs = h(k - 1);
    const double hd = h(k);
    d(k) = (-hd / (hs * (hs + hd))) * x(k - 1) + ((hd - hs) / (hs * hd)) * x(k) +
           (hs / (hd * (hs + hd))) * x(k + 1);
  }
  if (edge_order == 1) {
    d(0) = (x(1) - x(0)) / h(0);
    d(n - 1) = (x(n - 1) - x(n - 2)) / h(n - 2);
  } else {
    // Derivative at the end node of the parabola through the three end samples.
    double h1 = h(0);
    double h2 = h(1);
    d(0) = (-(2.0 * h1 + h2) / (h1 * (h1 + h2))) * x(0) + ((h1 + h2) / (h1 * h2)) * x(1) +
           (-h1 / (h2 * (h1 + h2))) * x(2);
    h1 = h(n - 3);
    h2 = h(n - 2);
    d(n - 1) = (h2 / (h1 * (h1 + h2))) * x(n - 3) + (-(h1 + h2) / (h1 * h2)) * x(n - 2) +
               ((2.0 * h2 + h1) / (h2 * (h1 + h2))) * x(n - 1);
  }
  return d;
}

Eigen::MatrixXd central_difference(const Eigen::Ref<const Eigen::MatrixXd>& x, double dt_s) {
  require_finite(x, "the signals to differentiate", detail::kMissingSamplesFix);
  Eigen::MatrixXd d(x.rows(), x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c) d.col(c) = gradient(x.col(c), dt_s, 1);
  return d;
}

}  // namespace mova::signal
