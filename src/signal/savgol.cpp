#include "mova/signal/savgol.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <string>

#include "checks.hpp"

namespace mova::signal {
namespace {

// Rows = linear maps from the window_length samples of a window to the deriv-th derivative,
// at the given positions, of the least-squares polynomial fitted to that window. Positions are
// in samples from the window start. The fit is done in the abscissa u = (j − h)/h ∈ [−1, 1],
// which keeps the Vandermonde matrix well conditioned for long windows.
Eigen::MatrixXd fit_and_evaluate(const SavgolOptions& o, const Eigen::VectorXd& positions) {
  const Eigen::Index w = o.window_length;
  const Eigen::Index p1 = o.polyorder + 1;
  const double h = w > 1 ? 0.5 * static_cast<double>(w - 1) : 1.0;
  Eigen::MatrixXd vander(w, p1);
  for (Eigen::Index j = 0; j < w; ++j) {
    const double u = (static_cast<double>(j) - 0.5 * static_cast<double>(w - 1)) / h;
    double power = 1.0;
    for (Eigen::Index k = 0; k < p1; ++k, power *= u) vander(j, k) = power;
  }
  // Least-squares fit: polynomial coefficients = pinv(V) · samples (V has full column rank).
  const Eigen::MatrixXd pinv =
      vander.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(w, w));  // p1 × w
  // d^deriv/du^deriv of u^k, evaluated at each position.
  Eigen::MatrixXd eval = Eigen::MatrixXd::Zero(positions.size(), p1);
  for (Eigen::Index r = 0; r < positions.size(); ++r) {
    const double u = (positions(r) - 0.5 * static_cast<double>(w - 1)) / h;
    for (Eigen::Index k = o.deriv; k < p1; ++k) {
      double factor = 1.0;
      for (Eigen::Index m = k - o.deriv + 1; m <= k; ++m) factor *= static_cast<double>(m);
      eval(r, k) = factor * std::pow(u, static_cast<double>(k - o.deriv));
    }
  }
  // Chain rule from u back to time: du/dt = 1/(h·delta).
  const double scale = std::pow(h * o.delta_s, -static_cast<double>(o.deriv));
  return scale * eval * pinv;
}

// Index of the padded sample i (may be outside [0, n)) for the extension modes.
Eigen::Index extended_index(Eigen::Index i, Eigen::Index n, SavgolMode mode) {
  switch (mode) {
    case SavgolMode::kNearest:
      return std::clamp<Eigen::Index>(i, 0, n - 1);
    case SavgolMode::kWrap:
      return ((i % n) + n) % n;
    case SavgolMode::kMirror: {
      if (n == 1) return 0;
      const Eigen::Index period = 2 * (n - 1);
      Eigen::Index m = ((i % period) + period) % period;
      return m < n ? m : period - m;
    }
    case SavgolMode::kConstant:
    case SavgolMode::kInterp:
      break;
  }
  return (i >= 0 && i < n) ? i : -1;  // -1: a zero sample
}

}  // namespace

void SavgolOptions::validate() const {
  using mova::detail::require_option;
  require_option(window_length >= 1 && window_length % 2 == 1, "Savitzky-Golay window_length",
                 "a positive odd number", window_length, "use an odd number of samples");
  require_option(polyorder >= 0 && polyorder < window_length, "Savitzky-Golay polyorder",
                 "in [0, window_length = " + std::to_string(window_length) + ")", polyorder,
                 "lower polyorder or lengthen the window");
  require_option(deriv >= 0 && deriv <= polyorder, "Savitzky-Golay deriv",
                 "in [0, polyorder = " + std::to_string(polyorder) + "]", deriv,
                 "raise polyorder (a higher derivative of the fit is zero)");
  detail::require_period(delta_s, "the Savitzky-Golay sample period delta_s");
}

SavitzkyGolay::SavitzkyGolay(const SavgolOptions& options) : options_(options) {
  options_.validate();
  const Eigen::Index w = options_.window_length;
  const Eigen::Index h = w / 2;
  centre_ = fit_and_evaluate(options_, Eigen::VectorXd::Constant(1, static_cast<double>(h)))
                .row(0)
                .transpose();
  if (options_.mode == SavgolMode::kInterp && h > 0) {
    head_ =
        fit_and_evaluate(options_, Eigen::VectorXd::LinSpaced(h, 0.0, static_cast<double>(h - 1)));
    tail_ = fit_and_evaluate(options_, Eigen::VectorXd::LinSpaced(h, static_cast<double>(w - h),
                                                                  static_cast<double>(w - 1)));
  }
}

Eigen::VectorXd SavitzkyGolay::apply(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  const Eigen::Index n = x.size();
  const Eigen::Index w = options_.window_length;
  const Eigen::Index h = w / 2;
  if (options_.mode == SavgolMode::kInterp) {
    detail::require_length(n, w, "the signal to smooth (Savitzky-Golay, mode 'interp')",
                           "shorten window_length to at most the signal length, or use mode "
                           "'mirror' or 'nearest'");
  } else {
    detail::require_length(n, 1, "the signal to smooth", "pass a non-empty signal");
  }
  require_finite(x, "the signal to smooth", detail::kMissingSamplesFix);
  Eigen::VectorXd y(n);
  for (Eigen::Index k = h; k + h < n; ++k) y(k) = centre_.dot(x.segment(k - h, w));
  if (options_.mode == SavgolMode::kInterp) {
    if (h > 0) {
      y.head(h) = head_ * x.head(w);
      y.tail(h) = tail_ * x.tail(w);
    }
    return y;
  }
  // Samples whose window reaches past an end: extend the signal as the mode says.
  auto edge_value = [&](Eigen::Index k) {
    double acc = 0.0;
    for (Eigen::Index j = 0; j < w; ++j) {
      const Eigen::Index i = extended_index(k - h + j, n, options_.mode);
      if (i >= 0) acc += centre_(j) * x(i);
    }
    return acc;
  };
  for (Eigen::Index k = 0; k < std::min(h, n); ++k) y(k) = edge_value(k);
  for (Eigen::Index k = std::max(h, n - h); k < n; ++k) y(k) = edge_value(k);
  return y;
}

Eigen::MatrixXd SavitzkyGolay::apply_columns(const Eigen::Ref<const Eigen::MatrixXd>& x) const {
  require_finite(x, "the signals to smooth", detail::kMissingSamplesFix);
  Eigen::MatrixXd y(x.rows(), x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c) y.col(c) = apply(x.col(c));
  return y;
}

Eigen::VectorXd savgol_filter(const Eigen::Ref<const Eigen::VectorXd>& x,
                              const SavgolOptions& options) {
  return SavitzkyGolay(options).apply(x);
}

}  // namespace mova::signal
