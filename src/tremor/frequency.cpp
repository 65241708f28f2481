#include "mova/tremor/frequency.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "mova/signal/derivative.hpp"

namespace mova::tremor {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// τ at the vertex of the parabola through the maximum at k and its neighbours.
double refined_time(const Eigen::VectorXd& kappa, const Eigen::VectorXd& t, Eigen::Index k) {
  const double left = kappa[k - 1];
  const double centre = kappa[k];
  const double right = kappa[k + 1];
  const double bend = left - 2.0 * centre + right;
  if (!std::isfinite(left + centre + right) || !(bend < 0.0)) return t[k];
  const double offset = std::clamp(0.5 * (left - right) / bend, -0.5, 0.5);
  const double step = offset > 0.0 ? t[k + 1] - t[k] : t[k] - t[k - 1];
  return t[k] + offset * step;
}

double median_of(Eigen::VectorXd v) {
  const auto n = static_cast<std::size_t>(v.size());
  std::sort(v.data(), v.data() + v.size());
  return n % 2 == 1 ? v[static_cast<Eigen::Index>(n / 2)]
                    : 0.5 * (v[static_cast<Eigen::Index>(n / 2 - 1)] +
                             v[static_cast<Eigen::Index>(n / 2)]);
}

}  // namespace

void FrequencyOptions::validate() const {
  mova::detail::require_option(half_window_samples >= 0, "FrequencyOptions::half_window_samples",
                               ">= 1, or 0 for the thesis' rule l < fs/24", half_window_samples,
                               "use 0 (the thesis' rule)");
  mova::detail::require_positive(histogram_bin_hz, "FrequencyOptions::histogram_bin_hz",
                                 "use e.g. 0.25 Hz");
  mova::detail::require_option(
      std::isfinite(histogram_max_hz) && histogram_max_hz > histogram_bin_hz,
      "FrequencyOptions::histogram_max_hz", "finite and > histogram_bin_hz", histogram_max_hz,
      "use e.g. 20 Hz");
  mova::detail::require(
      histogram_max_hz / histogram_bin_hz <= 1e6,
      "FrequencyOptions: more than 1e6 histogram bins. Fix: widen histogram_bin_hz");
}

Eigen::VectorXd curvature(const Eigen::Ref<const Eigen::MatrixXd>& position_m,
                          const Eigen::Ref<const Eigen::VectorXd>& t_s) {
  if (position_m.cols() != 2) {
    throw InputError("the tremor signal has " + std::to_string(position_m.cols()) +
                         " columns, the curvature (8.15) needs the 2-D signal p_t2d",
                     Location{}, "pass an N×2 matrix, one sample per row");
  }
  const Eigen::Index n = position_m.rows();
  if (n < 3) {
    throw InputError(
        "the tremor signal has " + std::to_string(n) + " sample(s), the curvature needs at least 3",
        Location{}, "pass a longer segment");
  }
  // signal::gradient checks the lengths, finiteness and increasing times.
  const Eigen::VectorXd vx = signal::gradient(position_m.col(0), t_s);
  const Eigen::VectorXd vy = signal::gradient(position_m.col(1), t_s);
  const Eigen::VectorXd ax = signal::gradient(vx, t_s);
  const Eigen::VectorXd ay = signal::gradient(vy, t_s);
  Eigen::VectorXd kappa(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    // (8.15): √(|γ′|²|γ″|² − (γ′·γ″)²) / |γ′|³ = |γ′ × γ″| / |γ′|³ (Lagrange's identity).
    const double speed = std::hypot(vx[k], vy[k]);
    const double cross = std::abs(vx[k] * ay[k] - vy[k] * ax[k]);
    kappa[k] =
        speed > 0.0 ? cross / (speed * speed * speed) : std::numeric_limits<double>::infinity();
  }
  return kappa;
}

std::vector<Eigen::Index> local_maxima(const Eigen::Ref<const Eigen::VectorXd>& values,
                                       int half_window_samples) {
  if (half_window_samples < 1) {
    throw ConfigError("local_maxima: the half window l must be >= 1, got " +
                      std::to_string(half_window_samples));
  }
  const Eigen::Index l = half_window_samples;
  const Eigen::Index n = values.size();
  std::vector<Eigen::Index> maxima;
  for (Eigen::Index k = l; k + l < n; ++k) {
    const double v = values[k];
    if (std::isnan(v)) continue;
    bool is_max = true;
    // (8.16): the middle sample of the 2l+1 window is the largest; ties go to the first.
    for (Eigen::Index j = k - l; j < k && is_max; ++j) is_max = values[j] < v;
    for (Eigen::Index j = k + 1; j <= k + l && is_max; ++j) is_max = !(values[j] > v);
    if (is_max) maxima.push_back(k);
  }
  return maxima;
}

int default_half_window(double rate_hz) {
  if (!(std::isfinite(rate_hz) && rate_hz > 24.0)) {
    throw InputError("a sample rate of " + format_number(rate_hz, 9) +
                         " Hz leaves no half window l >= 1 with l < fs/24 (8.16)",
                     Location{},
                     "record at more than 24 Hz (the tremor band reaches 12 Hz), or set "
                     "FrequencyOptions::half_window_samples explicitly");
  }
  // Largest integer strictly below fs/24: 4 at 100 Hz, 4 at 120 Hz (fs/24 = 5 is excluded).
  return static_cast<int>(std::ceil(rate_hz / 24.0)) - 1;
}

FrequencyResult estimate_tremor_frequency(const std::vector<Eigen::MatrixXd>& position_per_cycle_m,
                                          const std::vector<Eigen::VectorXd>& t_per_cycle_s,
                                          const FrequencyOptions& options) {
  options.validate();
  if (position_per_cycle_m.empty()) {
    throw InputError("no movement cycles given", Location{},
                     "pass one N×2 tremor signal p_t2d and its time stamps per cycle");
  }
  if (position_per_cycle_m.size() != t_per_cycle_s.size()) {
    throw InputError(std::to_string(position_per_cycle_m.size()) + " signals but " +
                         std::to_string(t_per_cycle_s.size()) + " time vectors were given",
                     Location{}, "pass one time vector per cycle");
  }
  FrequencyResult r;
  std::vector<double> frequencies;
  std::vector<double> times;
  for (std::size_t c = 0; c < position_per_cycle_m.size(); ++c) {
    const Eigen::MatrixXd& p = position_per_cycle_m[c];
    const Eigen::VectorXd& t = t_per_cycle_s[c];
    const std::string cycle = "cycle " + std::to_string(c) + " (0-based)";
    // The cycle's own checks first, so that the messages name the cycle.
    if (p.rows() != t.size()) {
      throw InputError(cycle + " has " + std::to_string(p.rows()) + " samples but " +
                           std::to_string(t.size()) + " time stamps",
                       Location{}, "pass one time stamp per sample");
    }
    require_finite(p, "the tremor signal of " + cycle,
                   "interpolate or drop the missing samples of p_t2d");
    require_increasing(t, "the time stamps of " + cycle,
                       "sort the samples and drop repeated time stamps");
    Eigen::VectorXd kappa = curvature(p, t);
    const double rate_hz = static_cast<double>(t.size() - 1) / (t[t.size() - 1] - t[0]);
    int l = options.half_window_samples;
    if (l == 0) {
      l = default_half_window(rate_hz);
    } else if (!(static_cast<double>(l) < rate_hz / 24.0)) {
      r.warnings.push_back(cycle + ": l = " + std::to_string(l) +
                           " is not below fs/24 = " + std::to_string(rate_hz / 24.0) +
                           " (8.16); frequencies up to 12 Hz cannot all be resolved");
    }
    const std::vector<Eigen::Index> maxima = local_maxima(kappa, l);
    Eigen::VectorXd tau(static_cast<Eigen::Index>(maxima.size()));
    for (std::size_t k = 0; k < maxima.size(); ++k) {
      tau[static_cast<Eigen::Index>(k)] =
          options.refine_peak_times ? refined_time(kappa, t, maxima[k]) : t[maxima[k]];
    }
    if (tau.size() < 3) {
      r.warnings.push_back(cycle + ": fewer than 3 curvature maxima, no frequency estimate");
    }
    // (8.17): two turning points per tremor period, so a period spans τ_k to τ_{k+2}.
    for (Eigen::Index k = 0; k + 2 < tau.size(); ++k) {
      frequencies.push_back(1.0 / (tau[k + 2] - tau[k]));
      times.push_back(0.5 * (tau[k] + tau[k + 2]));
    }
    r.curvature.push_back(std::move(kappa));
    r.extremum_times_s.push_back(std::move(tau));
    r.half_window_samples.push_back(l);
  }
  r.frequencies_hz = Eigen::Map<const Eigen::VectorXd>(
      frequencies.data(), static_cast<Eigen::Index>(frequencies.size()));
  r.frequency_times_s =
      Eigen::Map<const Eigen::VectorXd>(times.data(), static_cast<Eigen::Index>(times.size()));

  const auto bins = static_cast<Eigen::Index>(
      std::ceil(options.histogram_max_hz / options.histogram_bin_hz - 1e-9));
  r.histogram_edges_hz = Eigen::VectorXd::LinSpaced(
      bins + 1, 0.0, static_cast<double>(bins) * options.histogram_bin_hz);
  r.histogram_counts = Eigen::VectorXd::Zero(bins);
  for (const double f : frequencies) {
    const double bin = std::floor(f / options.histogram_bin_hz);
    if (bin < static_cast<double>(bins)) {
      r.histogram_counts[static_cast<Eigen::Index>(bin)] += 1.0;
    } else {
      ++r.estimates_outside_histogram;
    }
  }
  const auto count = static_cast<double>(frequencies.size());
  r.histogram_probability =
      count > 0.0 ? Eigen::VectorXd(r.histogram_counts / count) : Eigen::VectorXd::Zero(bins);
  if (r.estimates_outside_histogram > 0) {
    r.warnings.push_back(std::to_string(r.estimates_outside_histogram) +
                         " estimate(s) at or above histogram_max_hz are not in the histogram");
  }
  r.mean_hz = count > 0.0 ? r.frequencies_hz.mean() : kNaN;
  r.median_hz = count > 0.0 ? median_of(r.frequencies_hz) : kNaN;
  return r;
}

std::string FrequencyResult::brief_report() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "tremor frequency from curvature maxima: %lld estimate(s) in %zu cycle(s), "
                "mean %.3f Hz, median %.3f Hz\n",
                static_cast<long long>(frequencies_hz.size()), curvature.size(), mean_hz,
                median_hz);
  std::string out = buf;
  for (std::size_t c = 0; c < half_window_samples.size(); ++c) {
    std::snprintf(buf, sizeof buf, "  cycle %zu: l = %d, %lld extreme points\n", c,
                  half_window_samples[c], static_cast<long long>(extremum_times_s[c].size()));
    out += buf;
  }
  for (const auto& w : warnings) out += "  warning: " + w + "\n";
  return out;
}

}  // namespace mova::tremor
