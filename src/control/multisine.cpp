#include "mova/control/multisine.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "../core/option_checks.hpp"

namespace mova::control {
namespace {

using detail::got;
using detail::require;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double resolved_period(const MultisineOptions& o) {
  return o.period_s > 0.0 ? o.period_s : 1.0 / o.f_min_hz;
}

// The harmonics k of 1/period that the design may use: the nearest ones to f_min and f_max
// (never DC, which is no sinusoid).
struct HarmonicRange {
  long first = 1;
  long last = 1;
  [[nodiscard]] long count() const { return last - first + 1; }
};

HarmonicRange harmonic_range(const MultisineOptions& o) {
  const double period = resolved_period(o);
  HarmonicRange r;
  r.first = std::max(1L, std::lround(o.f_min_hz * period));
  r.last = std::lround(o.f_max_hz * period);
  return r;
}

}  // namespace

void MultisineOptions::validate() const {
  detail::require_positive(f_min_hz, "the multisine f_min_hz [Hz]",
                           "pass the lowest excited frequency, e.g. 0.05 (thesis 7.3)");
  require(
      std::isfinite(f_max_hz) && f_max_hz > f_min_hz,
      "the multisine f_max_hz [Hz] must be finite and > f_min_hz = " + detail::number(f_min_hz) +
          got(f_max_hz) + ". Fix: pass the highest excited frequency, e.g. 5 (thesis 7.3)");
  require(frequencies >= 1, "the multisine needs frequencies >= 1" + got(frequencies) +
                                ". Fix: pass the number of excited frequencies, e.g. 27");
  detail::require_positive(amplitude, "the multisine amplitude",
                           "pass the amplitude of each component, e.g. 10 (Nm, thesis 7.3)");
  detail::require_non_negative(period_s, "the multisine period_s [s]",
                               "pass the period in seconds, or 0 for 1/f_min_hz");
  require(channels >= 1, "the multisine needs channels >= 1" + got(channels) +
                             ". Fix: pass one channel per actuator");
  require(invert_after_periods >= 0,
          "the multisine invert_after_periods must be >= 0 (0 = never)" +
              got(invert_after_periods) +
              ". Fix: pass the number of periods after which channels 2... change sign");
  const double period = resolved_period(*this);
  require(std::isfinite(period) && period > 0.0,
          "the multisine period must be finite" + got(period) +
              ". Fix: pass period_s > 0 or a larger f_min_hz");
  const HarmonicRange r = harmonic_range(*this);
  require(r.count() >= frequencies,
          "the multisine asks for " + std::to_string(frequencies) +
              " distinct frequencies, but the grid k/period (period " + detail::number(period) +
              " s) holds only " + std::to_string(std::max(0L, r.count())) + " between " +
              detail::number(f_min_hz) + " and " + detail::number(f_max_hz) +
              " Hz. Fix: lengthen period_s, widen [f_min_hz, f_max_hz] or ask for fewer "
              "frequencies");
}

Multisine design_multisine(const MultisineOptions& options) {
  options.validate();
  const double period = resolved_period(options);
  const HarmonicRange range = harmonic_range(options);
  const int count = options.frequencies;
  Multisine out;
  out.amplitude = options.amplitude;
  out.period_s = period;
  out.invert_after_periods = options.invert_after_periods;
  out.f_hz.resize(count);
  long previous = range.first - 1;
  for (int i = 0; i < count; ++i) {
    // Log spacing as in thesis 7.3; the harmonic nearest the target, or the next free one.
    const double fraction = count > 1 ? static_cast<double>(i) / (count - 1) : 0.0;
    const double target =
        options.f_min_hz * std::pow(options.f_max_hz / options.f_min_hz, fraction) * period;
    const long k = std::max({std::lround(target), range.first, previous + 1});
    require(k <= range.last,
            "the multisine cannot place " + std::to_string(count) +
                " distinct harmonics of 1/period between f_min and f_max (the log grid is "
                "too dense at the low end). Fix: lengthen period_s or ask for fewer "
                "frequencies");
    out.f_hz(i) = static_cast<double>(k) / period;
    previous = k;
  }
  // Phases channel by channel, so that adding a channel keeps the phases of the others.
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> uniform(0.0, kTwoPi);
  out.phase_rad.resize(count, options.channels);
  for (int c = 0; c < options.channels; ++c) {
    for (int i = 0; i < count; ++i) {
      double phase = uniform(rng);
      if (phase >= kTwoPi) phase = 0.0;  // generate_canonical may round up to the bound
      out.phase_rad(i, c) = phase;
    }
  }
  return out;
}

double Multisine::value(double t_s, int channel) const {
  require(channel >= 0 && channel < phase_rad.cols(),
          "multisine channel " + std::to_string(channel) + " does not exist (0-based, " +
              std::to_string(phase_rad.cols()) + " channel(s)). Fix: pass 0 ... channels - 1");
  double sum = 0.0;
  for (Eigen::Index k = 0; k < f_hz.size(); ++k) {
    // Whole cycles removed before the sine, so that d(t + period) = d(t) holds to rounding
    // of the fraction rather than degrading with the size of 2π f t.
    const double cycles = f_hz(k) * t_s;
    const double fraction = cycles - std::floor(cycles);
    sum += std::sin(kTwoPi * fraction + phase_rad(k, channel));
  }
  // Channels 2... change sign from invert_after_periods periods on: the second experiment of
  // the multiple-experiment design (thesis 7.3), which makes S_dφ invertible.
  const bool inverted = channel >= 1 && invert_after_periods > 0 &&
                        t_s >= static_cast<double>(invert_after_periods) * period_s;
  return (inverted ? -amplitude : amplitude) * sum;
}

Eigen::MatrixXd Multisine::sample(const Eigen::Ref<const Eigen::VectorXd>& t_s) const {
  const auto channels = static_cast<int>(phase_rad.cols());
  Eigen::MatrixXd out(t_s.size(), channels);
  for (int c = 0; c < channels; ++c) {
    for (Eigen::Index n = 0; n < t_s.size(); ++n) out(n, c) = value(t_s(n), c);
  }
  return out;
}

}  // namespace mova::control
