#pragma once
/// @file
/// @brief Multisine excitation signals for closed-loop identification (thesis 3.5.1, 7.3, 7.4).

#include <Eigen/Core>
#include <cstdint>

namespace mova::control {

/// @brief Design of a periodic multisine with log-spaced frequencies and random phases.
struct MultisineOptions {
  double f_min_hz = 0.05;        ///< [Hz] lowest excited frequency, > 0 (7.3: 0.05)
  double f_max_hz = 5.0;         ///< [Hz] highest excited frequency, > f_min (7.3: 5)
  int frequencies = 27;          ///< number of excited frequencies ≥ 1 (7.3: 27; 7.4: 9)
  double amplitude = 10.0;       ///< amplitude of each component [signal unit] > 0 (7.3: 10 Nm)
  double period_s = 0.0;         ///< [s] period; 0 → 1/f_min_hz (7.3: 20 s). Every frequency
                                 ///< lies on the grid k/period so the signal is periodic
  int channels = 1;              ///< number of output channels ≥ 1 (7.3: 2)
  int invert_after_periods = 0;  ///< channels 2… change sign from this many periods on (7.3: 2
                                 ///< periods = 40 s, the multiple-experiment design); 0 = never
  std::uint64_t seed = 1;        ///< seed of the phases: std::mt19937_64(seed) draws them
                                 ///< uniform in [0, 2π), channel by channel (so the phases of
                                 ///< channel 1 do not depend on `channels`)

  /// @brief Throws ConfigError naming the violated constraint (also: more frequencies than the
  /// grid k/period holds between f_min and f_max).
  void validate() const;
};

/// @brief A designed multisine: d_c(t) = s_c(t) Σ_k A sin(2π f_k t + ϕ_{k,c}), s_c = ±1.
struct Multisine {
  Eigen::VectorXd f_hz;       ///< the K excited frequencies [Hz], increasing, on the grid k/period
  Eigen::MatrixXd phase_rad;  ///< K × channels phases [rad]
  double amplitude = 0;       ///< amplitude of each component
  double period_s = 0;        ///< [s]
  int invert_after_periods = 0;

  /// @brief The value of channel c (0-based) at time t [s]; channels ≥ 1 are negated for
  /// t ≥ invert_after_periods·period_s when invert_after_periods > 0.
  /// @throws ConfigError for a channel outside [0, phase_rad.cols())
  [[nodiscard]] double value(double t_s, int channel) const;
  /// @brief All channels at the times t (N) → N × channels.
  [[nodiscard]] Eigen::MatrixXd sample(const Eigen::Ref<const Eigen::VectorXd>& t_s) const;
};

/// @brief Log-spaced frequencies f_min·(f_max/f_min)^{i/(K−1)} rounded to the nearest harmonic
/// of 1/period; a harmonic taken twice moves up to the next free one, so the K frequencies are
/// distinct (the low end of a log grid is denser than the harmonics).
/// @throws ConfigError when the options are invalid
[[nodiscard]] Multisine design_multisine(const MultisineOptions& options);

}  // namespace mova::control
