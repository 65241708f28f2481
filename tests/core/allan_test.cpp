#include "mova/core/allan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mova/core/error.hpp"

namespace mova {
namespace {

Eigen::VectorXd white_noise(Eigen::Index n, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) y[i] = normal(rng);
  return y;
}

/// Discrete rate random walk with coefficient k [u/√s]: increments of k·√τ0 per sample.
Eigen::VectorXd random_walk(Eigen::Index n, double k, double rate_hz, unsigned seed) {
  Eigen::VectorXd w = white_noise(n, k / std::sqrt(rate_hz), seed);
  for (Eigen::Index i = 1; i < n; ++i) w[i] += w[i - 1];
  return w;
}

TEST(AllanDeviation, AlternatingSignalMatchesHandComputation) {
  // y = +1, -1, +1, ... at 1 Hz: θ = 0, 1, 0, 1, ..., every second difference at m = 1 is ±2,
  // so σ²(1 s) = 4 / (2·1²) = 2 (analytic). At m = 2 θ_{k+4} - 2θ_{k+2} + θ_k = 0.
  Eigen::VectorXd y(16);
  for (Eigen::Index i = 0; i < 16; ++i) y[i] = i % 2 == 0 ? 1.0 : -1.0;
  y.array() += 100.0;  // a constant offset cancels exactly
  const AllanDeviation a = allan_deviation(y, 1.0);
  ASSERT_GE(a.tau_s.size(), 2);
  EXPECT_EQ(a.cluster_size[0], 1);
  EXPECT_EQ(a.cluster_size[1], 2);
  EXPECT_NEAR(a.adev[0], std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(a.adev[1], 0.0, 1e-12);
}

TEST(AllanDeviation, WhiteNoiseFollowsMinusHalfSlope) {
  // White noise of σ at fs: ADEV(τ) = σ / √(τ·fs) (IEEE 952, annex C), so the noise density
  // is N = σ/√fs. Every point must lie within 4 standard errors (adev_sigma, from the
  // overlapping-ADEV edf) of the analytic curve.
  const double sigma = 0.01;
  const double fs = 100.0;
  const Eigen::VectorXd y = white_noise(200000, sigma, 11);
  const AllanDeviation a = allan_deviation(y, fs);
  ASSERT_GT(a.tau_s.size(), 40);  // ~10 per decade over 1 .. N/3 samples: 4.8 decades
  EXPECT_NEAR(a.tau_s[0], 0.01, 1e-15);
  EXPECT_LE(a.cluster_size[a.cluster_size.size() - 1], 200000 / 3);
  for (Eigen::Index k = 0; k < a.tau_s.size(); ++k) {
    const double expected = sigma / std::sqrt(a.tau_s[k] * fs);
    EXPECT_NEAR(a.adev[k], expected, 4.0 * a.adev_sigma[k]) << "tau " << a.tau_s[k];
  }
  ASSERT_TRUE(a.noise_density.has_value());
  // The fit averages ~40 points; its scatter is dominated by the short-τ points (< 0.5 %).
  EXPECT_NEAR(*a.noise_density, sigma / std::sqrt(fs), 0.02 * sigma / std::sqrt(fs));
  EXPECT_FALSE(a.bias_instability.has_value());  // no floor in pure white noise
  EXPECT_FALSE(a.rate_random_walk.has_value());
}

TEST(AllanDeviation, RandomWalkFollowsPlusHalfSlope) {
  // Rate random walk of coefficient K: ADEV(τ) = K √(τ/3) (IEEE 952, annex C).
  const double k = 1e-3;
  const double fs = 100.0;
  const AllanDeviation a = allan_deviation(random_walk(200000, k, fs, 5), fs);
  // Log-log slope between τ = 0.1 s and 100 s (cluster sizes 10 and 10^4).
  Eigen::Index i0 = 0, i1 = 0;
  for (Eigen::Index i = 0; i < a.tau_s.size(); ++i) {
    if (std::abs(a.tau_s[i] - 0.1) < 1e-9) i0 = i;
    if (std::abs(a.tau_s[i] - 100.0) < 1e-9) i1 = i;
  }
  ASSERT_GT(i1, i0);
  const double slope = std::log(a.adev[i1] / a.adev[i0]) / std::log(a.tau_s[i1] / a.tau_s[i0]);
  EXPECT_NEAR(slope, 0.5, 0.1);
  ASSERT_TRUE(a.rate_random_walk.has_value());
  // Long-τ ADEV of a random walk scatters by ~20–30 % (few degrees of freedom).
  EXPECT_NEAR(*a.rate_random_walk, k, 0.3 * k);
  EXPECT_FALSE(a.noise_density.has_value());  // no −½ region
}

TEST(AllanDeviation, WhitePlusRandomWalkGivesAllThreeFigures) {
  // White noise N = 1e-3 u·√s plus rate random walk K = 1e-4 u/√s: the curves cross near
  // τ = √3·N/K ≈ 17 s, where the floor is; B = min/0.664 is reported there.
  const double fs = 100.0;
  const double n_density = 1e-3;
  const double k = 1e-4;
  const Eigen::Index n = 360000;
  const Eigen::VectorXd y =
      white_noise(n, n_density * std::sqrt(fs), 21) + random_walk(n, k, fs, 22);
  const AllanDeviation a = allan_deviation(y, fs);
  ASSERT_TRUE(a.noise_density.has_value());
  EXPECT_NEAR(*a.noise_density, n_density, 0.03 * n_density);
  ASSERT_TRUE(a.bias_instability.has_value());
  // At the crossing ADEV ≈ √2·N/√τ ≈ 3.4e-4 (analytic sum of the two variances).
  const double floor = std::sqrt(2.0) * n_density / std::sqrt(std::sqrt(3.0) * n_density / k);
  EXPECT_NEAR(*a.bias_instability * 0.664, floor, 0.3 * floor);
  EXPECT_GT(a.tau_at_minimum_s, 3.0);
  EXPECT_LT(a.tau_at_minimum_s, 100.0);
  // Only the few longest τ (edf ≲ 10 each) are on the +½ line here, and the fit includes the
  // bend: a factor of 2 is the honest bound (the pure random walk test checks 30 %).
  ASSERT_TRUE(a.rate_random_walk.has_value());
  EXPECT_GT(*a.rate_random_walk, 0.5 * k);
  EXPECT_LT(*a.rate_random_walk, 2.0 * k);
}

TEST(AllanDeviation, PerAxisAndErrors) {
  Samples3 x(1000, 3);
  x.col(0) = white_noise(1000, 1.0, 1);
  x.col(1) = 2.0 * x.col(0);
  x.col(2) = white_noise(1000, 3.0, 2);
  const auto axes = allan_deviation_per_axis(x, 10.0);
  EXPECT_NEAR(axes[1].adev[3], 2.0 * axes[0].adev[3], 1e-12);  // ADEV is linear in scale
  EXPECT_THROW((void)allan_deviation(Eigen::VectorXd::Zero(5), 1.0), InputError);
  EXPECT_THROW((void)allan_deviation(x.col(0), 0.0), ConfigError);
  AllanOptions bad;
  bad.max_cluster_fraction = 0.7;
  EXPECT_THROW((void)allan_deviation(x.col(0), 1.0, bad), ConfigError);
  Eigen::VectorXd with_nan = x.col(0);
  with_nan[17] = std::nan("");
  try {
    (void)allan_deviation(with_nan, 1.0);
    FAIL() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample, 17);
  }
}

}  // namespace
}  // namespace mova
