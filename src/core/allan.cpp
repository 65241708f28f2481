#include "mova/core/allan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "option_checks.hpp"

namespace mova {
namespace {

/// Local slope d log(adev) / d log(tau) at each grid point (central differences, one-sided at
/// the ends).
Eigen::VectorXd log_slopes(const Eigen::VectorXd& tau, const Eigen::VectorXd& adev) {
  const Eigen::Index k = tau.size();
  Eigen::VectorXd slope = Eigen::VectorXd::Zero(k);
  if (k < 2) return slope;
  for (Eigen::Index i = 0; i < k; ++i) {
    const Eigen::Index a = i == 0 ? 0 : i - 1;
    const Eigen::Index b = i == k - 1 ? k - 1 : i + 1;
    slope[i] = std::log(adev[b] / adev[a]) / std::log(tau[b] / tau[a]);
  }
  return slope;
}

/// Weighted least-squares fit of a line of fixed slope p through (log τ_i, log adev_i) over the
/// chosen points; returns the line's value at τ = tau_ref.
/// Each point is weighted by the inverse variance of log adev, (adev/adev_sigma)²: the short-τ
/// points, averaged over many clusters, are far more certain than the long-τ ones, where the
/// next noise term (rate random walk, flicker) already lifts the curve. Unweighted, those
/// lifted points bias the white-noise density upwards (by ~9 % for a MEMS gyroscope). An empty
/// adev_sigma weights all points equally: adev_sigma holds the white-noise uncertainty, which
/// does not describe the rate-random-walk region.
std::optional<double> fixed_slope_fit(const Eigen::VectorXd& tau, const Eigen::VectorXd& adev,
                                      const Eigen::VectorXd& adev_sigma,
                                      const std::vector<Eigen::Index>& points, double p,
                                      double tau_ref) {
  if (points.empty()) return std::nullopt;
  // With the slope fixed, the least-squares intercept is the weighted mean residual.
  double sum = 0.0;
  double weights = 0.0;
  for (const Eigen::Index i : points) {
    const double w =
        adev_sigma.size() > 0 && adev_sigma[i] > 0.0 ? std::pow(adev[i] / adev_sigma[i], 2) : 1.0;
    sum += w * (std::log(adev[i]) - p * std::log(tau[i] / tau_ref));
    weights += w;
  }
  return std::exp(sum / weights);
}

}  // namespace

void AllanOptions::validate() const {
  detail::require_option(points_per_decade >= 1 && points_per_decade <= 100,
                         "AllanOptions::points_per_decade", "in 1..100", points_per_decade,
                         "use e.g. 10");
  detail::require_option(max_cluster_fraction > 0.0 && max_cluster_fraction <= 0.5,
                         "AllanOptions::max_cluster_fraction", "in (0, 0.5]", max_cluster_fraction,
                         "use e.g. 1/3");
  detail::require_option(slope_tolerance > 0.0 && slope_tolerance < 0.5,
                         "AllanOptions::slope_tolerance", "in (0, 0.5)", slope_tolerance,
                         "use e.g. 0.2");
}

std::string AllanDeviation::brief_report(const std::string& unit) const {
  const std::string u = unit.empty() ? "u" : unit;
  auto fmt = [](const std::optional<double>& v) {
    return v ? format_number(*v, 4) : std::string("n/a");
  };
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "N=%lld at %.4g Hz: white noise %s %s*sqrt(s), bias instability %s %s "
                "(tau %.3g s), rate random walk %s %s/sqrt(s)",
                static_cast<long long>(samples), rate_hz, fmt(noise_density).c_str(), u.c_str(),
                fmt(bias_instability).c_str(), u.c_str(), tau_at_minimum_s,
                fmt(rate_random_walk).c_str(), u.c_str());
  return buf;
}

AllanDeviation allan_deviation(const Eigen::Ref<const Eigen::VectorXd>& y, double rate_hz,
                               const AllanOptions& options) {
  options.validate();
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw ConfigError("allan_deviation: rate_hz must be finite and > 0");
  }
  const Eigen::Index n = y.size();
  if (n < 8) {
    throw InputError("Allan deviation needs at least 8 samples, got " + std::to_string(n),
                     Location{}, "give a longer recording (hours for bias instability)");
  }
  require_finite(y, "the signal", "interpolate or drop the missing samples");

  const double tau0 = 1.0 / rate_hz;
  // θ: the integrated signal with θ_0 = 0 (N + 1 points). The mean is removed first: it only
  // adds a linear trend to θ, which the second difference cancels exactly.
  const double mean = y.mean();
  Eigen::VectorXd theta(n + 1);
  theta[0] = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) theta[i + 1] = theta[i] + (y[i] - mean) * tau0;

  const auto m_max = std::max<Eigen::Index>(
      1, std::min<Eigen::Index>(
             n / 2, static_cast<Eigen::Index>(std::floor(options.max_cluster_fraction * n))));
  std::vector<Eigen::Index> ms;
  for (int k = 0;; ++k) {
    const auto m = static_cast<Eigen::Index>(
        std::llround(std::pow(10.0, static_cast<double>(k) / options.points_per_decade)));
    if (m > m_max) break;
    if (ms.empty() || m > ms.back()) ms.push_back(m);
  }

  AllanDeviation r;
  r.rate_hz = rate_hz;
  r.samples = n;
  const auto kk = static_cast<Eigen::Index>(ms.size());
  r.tau_s.resize(kk);
  r.cluster_size.resize(kk);
  r.adev.resize(kk);
  r.adev_sigma.resize(kk);
  const auto n_phase = static_cast<double>(n + 1);
  for (Eigen::Index k = 0; k < kk; ++k) {
    const Eigen::Index m = ms[static_cast<std::size_t>(k)];
    const Eigen::Index terms = n + 1 - 2 * m;
    const double tau = static_cast<double>(m) * tau0;
    const double sum_sq =
        (theta.segment(2 * m, terms) - 2.0 * theta.segment(m, terms) + theta.head(terms))
            .squaredNorm();
    const double avar = sum_sq / (2.0 * tau * tau * static_cast<double>(terms));
    r.tau_s[k] = tau;
    r.cluster_size[k] = static_cast<int>(m);
    r.adev[k] = std::sqrt(avar);
    // Equivalent degrees of freedom of the overlapping estimator for white FM noise (Howe,
    // Allan, Barnes 1981, as tabulated in NIST SP 1065), with n_phase phase points.
    const auto md = static_cast<double>(m);
    double edf = (3.0 * (n_phase - 1.0) / (2.0 * md) - 2.0 * (n_phase - 2.0) / n_phase) *
                 (4.0 * md * md) / (4.0 * md * md + 5.0);
    edf = std::max(edf, 1.0);
    r.adev_sigma[k] = r.adev[k] / std::sqrt(2.0 * edf);
  }

  // The derived figures need a positive curve; a constant input gives ADEV = 0 everywhere.
  if (kk == 0 || !(r.adev.minCoeff() > 0.0)) return r;
  // The floor: the lowest point among those averaged over at least ten clusters (τ ≤ T/10,
  // beyond which a handful of differences make the estimate scatter too much to trust).
  const double record_s = static_cast<double>(n) * tau0;
  Eigen::Index eligible = 0;
  while (eligible < kk && r.tau_s[eligible] <= 0.1 * record_s) ++eligible;
  eligible = std::max<Eigen::Index>(eligible, std::min<Eigen::Index>(kk, 2));
  Eigen::Index i_min = 0;
  for (Eigen::Index j = 1; j < eligible; ++j) {
    if (r.adev[j] < r.adev[i_min]) i_min = j;
  }
  r.tau_at_minimum_s = r.tau_s[i_min];

  const Eigen::VectorXd slope = log_slopes(r.tau_s, r.adev);
  std::vector<Eigen::Index> white;
  for (Eigen::Index i = 0; i <= i_min; ++i) {
    if (std::abs(slope[i] + 0.5) <= options.slope_tolerance) white.push_back(i);
  }
  r.noise_density = fixed_slope_fit(r.tau_s, r.adev, r.adev_sigma, white, -0.5, 1.0);
  // A floor is real when the curve there stands clearly above the white-noise line N/√τ: in
  // pure white noise the lowest point lies on (or, being the lowest of many, just below) that
  // line; where flicker or rate random walk takes over it is at least √2 above it.
  if (r.noise_density && i_min > 0 &&
      r.adev[i_min] > 1.25 * *r.noise_density / std::sqrt(r.tau_s[i_min])) {
    // The lowest of several scattered points is biased low; the floor is the inverse-variance
    // mean of the points statistically level with it (within two of their sigmas).
    double sum = 0.0;
    double weights = 0.0;
    for (Eigen::Index j = 0; j < eligible; ++j) {
      if (r.adev[j] - 2.0 * r.adev_sigma[j] > r.adev[i_min]) continue;
      const double w = std::pow(r.adev[j] / r.adev_sigma[j], 2);
      sum += w * r.adev[j];
      weights += w;
    }
    r.bias_instability = sum / weights / 0.664;  // flicker floor = 0.664 B, IEEE 952
  }
  std::vector<Eigen::Index> rrw;
  for (Eigen::Index i = i_min; i < kk; ++i) {
    if (std::abs(slope[i] - 0.5) <= options.slope_tolerance) rrw.push_back(i);
  }
  r.rate_random_walk = fixed_slope_fit(r.tau_s, r.adev, Eigen::VectorXd(), rrw, 0.5, 3.0);
  return r;
}

std::array<AllanDeviation, 3> allan_deviation_per_axis(const Eigen::Ref<const Samples3>& samples,
                                                       double rate_hz,
                                                       const AllanOptions& options) {
  return {allan_deviation(samples.col(0), rate_hz, options),
          allan_deviation(samples.col(1), rate_hz, options),
          allan_deviation(samples.col(2), rate_hz, options)};
}

}  // namespace mova
