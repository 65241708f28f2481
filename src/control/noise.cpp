#include "mova/control/noise.hpp"

#include <cmath>
#include <string>

#include "../core/option_checks.hpp"

namespace mova::control {

void LowpassNoiseOptions::validate() const {
  detail::require_non_negative(variance, "the noise variance [unit^2]",
                               "pass the variance of the white input, e.g. 5e-3 (thesis 7.3)");
  detail::require_positive(time_constant_s, "the noise time_constant_s [s]",
                           "pass the low-pass time constant, e.g. 1 s (thesis 7.3)");
  detail::require(std::isfinite(gain), "the noise gain must be finite" + detail::got(gain) +
                                           ". Fix: pass the static gain of the filter, e.g. 1");
}

Eigen::MatrixXd lowpass_noise(Eigen::Index samples, int channels, double sample_time_s,
                              const LowpassNoiseOptions& options, std::mt19937_64& rng) {
  options.validate();
  detail::require(samples >= 0, "the number of noise samples must be >= 0" +
                                    detail::got(static_cast<double>(samples)) +
                                    ". Fix: pass the length of the simulation");
  detail::require(channels >= 1, "the noise needs channels >= 1" + detail::got(channels) +
                                     ". Fix: pass one channel per noise input");
  detail::require_positive(sample_time_s, "the noise sample time Ts [s]", "pass 1/fs in seconds");
  // Exact zero-order-hold discretisation of gain/(τ s + 1): the white sample is held over Ts.
  const double a = std::exp(-sample_time_s / options.time_constant_s);
  const double input_gain = options.gain * (1.0 - a);
  // Unit normal scaled afterwards: a distribution with standard deviation 0 is not allowed.
  std::normal_distribution<double> normal(0.0, 1.0);
  const double sigma = std::sqrt(options.variance);
  Eigen::MatrixXd out(samples, channels);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(channels);
  // Draws sample by sample, channel by channel: N·channels normal draws.
  for (Eigen::Index k = 0; k < samples; ++k) {
    out.row(k) = v.transpose();
    for (int c = 0; c < channels; ++c) v(c) = a * v(c) + input_gain * sigma * normal(rng);
  }
  return out;
}

}  // namespace mova::control
