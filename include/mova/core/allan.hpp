#pragma once
/// @file
/// @brief Overlapping Allan deviation of a rate signal (gyroscope, accelerometer) and the noise
///        figures read off it: white-noise density (ARW / VRW), bias instability, rate random
///        walk (IEEE Std 952-1997, annex C; beyond the thesis).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "mova/core/recording.hpp"

namespace mova {

/// @brief Options of allan_deviation().
struct AllanOptions {
  int points_per_decade = 10;  ///< τ grid density, 1..100; cluster sizes m are log-spaced
  /// Largest cluster size as a fraction of N, in (0, 0.5]. At m = N/2 a single difference is
  /// left; the default N/3 keeps at least N/3 overlapping terms at the longest τ.
  double max_cluster_fraction = 1.0 / 3.0;
  /// Points whose local log-log slope lies within this of −½ (or +½) are used in the
  /// noise-density (or rate-random-walk) line fit, in (0, 0.5).
  double slope_tolerance = 0.2;

  /// @brief Throws mova::ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Allan deviation of one axis and the figures derived from it.
///
/// With the input in unit u (rad/s, m/s²), adev is in u, noise_density in u·√s (= u/√Hz; for a
/// gyroscope in rad/√s this is the angle random walk), bias_instability in u, and
/// rate_random_walk in u/√s.
struct AllanDeviation {
  Eigen::VectorXd tau_s;         ///< [s] K averaging times m/rate
  Eigen::VectorXi cluster_size;  ///< K cluster sizes m (samples)
  Eigen::VectorXd adev;          ///< [u] K overlapping Allan deviations
  /// [u] K 1-σ uncertainties of adev for white noise: adev/√(2·edf) with the overlapping-ADEV
  /// equivalent degrees of freedom for white frequency noise (Howe, Allan, Barnes 1981).
  Eigen::VectorXd adev_sigma;
  /// [u·√s] white-noise coefficient N = ADEV at τ = 1 s of the least-squares −½ line fitted
  /// through the short-τ points with slope ≈ −½; nullopt when there are none.
  std::optional<double> noise_density;
  /// [u] bias instability B = ADEV floor / 0.664 (flicker floor, IEEE 952). The floor is read
  /// at the lowest point with τ ≤ T/10 (T the record length), as the inverse-variance mean of
  /// the points within two sigmas of it; it counts only when it lies more than 1.25× above the
  /// white-noise line N/√τ, so nullopt for a record too short to leave the white-noise region,
  /// and when there is no −½ region before it. Flicker realisations scatter: expect ±30 %
  /// from a few hours of data.
  std::optional<double> bias_instability;
  double tau_at_minimum_s = 0.0;  ///< [s] τ of the lowest point with τ ≤ T/10
  /// [u/√s] rate-random-walk coefficient K = ADEV at τ = 3 s of the least-squares +½ line
  /// through the long-τ points with slope ≈ +½; nullopt when there are none.
  std::optional<double> rate_random_walk;
  double rate_hz = 0.0;      ///< [Hz] sample rate of the input
  Eigen::Index samples = 0;  ///< N

  /// @brief One line: N, B (with τ), K, e.g. for `mova stats --allan`.
  /// @param unit unit label u of the input, e.g. "rad/s"
  [[nodiscard]] std::string brief_report(const std::string& unit = "") const;
};

/// @brief Overlapping Allan deviation of a rate signal sampled at `rate_hz`.
///
/// σ²(τ) = Σ_k (θ_{k+2m} − 2θ_{k+m} + θ_k)² / (2 τ² (N + 1 − 2m)), τ = m/rate, with θ the
/// integrated signal (θ_0 = 0), computed from one cumulative sum: O(N) per τ. The mean is
/// removed before integrating (it cancels in the second difference) so that a large offset,
/// e.g. raw counts, does not cost precision.
/// @param y N samples of one axis, any unit u, N ≥ 8
/// @param rate_hz [Hz] sample rate, > 0
/// @param options τ grid and fit settings (validated)
/// @throws mova::InputError for too few or non-finite samples, mova::ConfigError for bad
///         options or rate
[[nodiscard]] AllanDeviation allan_deviation(const Eigen::Ref<const Eigen::VectorXd>& y,
                                             double rate_hz, const AllanOptions& options = {});

/// @brief allan_deviation() of each column of an N×3 signal.
/// @param samples N×3 signal, one sample per row
/// @param rate_hz [Hz] sample rate, > 0
/// @param options τ grid and fit settings
[[nodiscard]] std::array<AllanDeviation, 3> allan_deviation_per_axis(
    const Eigen::Ref<const Samples3>& samples, double rate_hz, const AllanOptions& options = {});

}  // namespace mova
