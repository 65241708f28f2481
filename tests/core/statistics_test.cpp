#include "mova/core/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "mova/core/error.hpp"

namespace mova {
namespace {

TEST(AxisStatistics, MatchesHandComputedMeanAndUnbiasedVariance) {
  Samples3 x(4, 3);
  x << 1, 2, 3, 2, 4, 6, 3, 6, 9, 4, 8, 12;
  const AxisStatistics s = axis_statistics(x);
  // Analytic: mean of 1..4 is 2.5; Σ(k - 2.5)² = 5, /(N-1) = 5/3; columns scale by 1, 2, 3.
  EXPECT_EQ(s.count, 4);
  EXPECT_NEAR(s.mean.x(), 2.5, 1e-15);
  EXPECT_NEAR(s.mean.y(), 5.0, 1e-15);
  EXPECT_NEAR(s.mean.z(), 7.5, 1e-15);
  EXPECT_NEAR(s.variance.x(), 5.0 / 3.0, 1e-14);
  EXPECT_NEAR(s.variance.y(), 4.0 * 5.0 / 3.0, 1e-14);
  EXPECT_NEAR(s.variance.z(), 9.0 * 5.0 / 3.0, 1e-14);
  EXPECT_NEAR(s.std.z(), std::sqrt(15.0), 1e-14);
  // (3.11): diagonal with the variances, zero off the diagonal.
  EXPECT_NEAR(s.covariance(1, 1), s.variance.y(), 0.0);
  EXPECT_EQ(s.covariance(0, 1), 0.0);
  EXPECT_EQ(s.covariance(2, 0), 0.0);
}

TEST(AxisStatistics, SubRangeUsesOnlyThoseRows) {
  Samples3 x(5, 3);
  x << 100, 100, 100, 1, 1, 1, 2, 3, 4, 3, 5, 7, -100, -100, -100;
  const AxisStatistics s = axis_statistics(x, 1, 4);
  // Analytic over rows 1..3: means (2, 3, 4), variances (1, 4, 9).
  EXPECT_EQ(s.begin, 1);
  EXPECT_EQ(s.end, 4);
  EXPECT_NEAR(s.mean.y(), 3.0, 1e-14);
  EXPECT_NEAR(s.variance.x(), 1.0, 1e-14);
  EXPECT_NEAR(s.variance.y(), 4.0, 1e-14);
  EXPECT_NEAR(s.variance.z(), 9.0, 1e-14);
}

TEST(AxisStatistics, LargeOffsetDoesNotCancelTheVariance) {
  // Values 1e9 + {-1, 0, 1}: analytic variance 1. The one-pass formula Σx² - N·µ² loses all
  // digits here (x² ~ 1e18 > 2^53), the corrected two-pass algorithm loses none.
  Samples3 x(3, 3);
  x.col(0) << 1e9 - 1, 1e9, 1e9 + 1;
  x.col(1) << 32768 - 1, 32768, 32768 + 1;
  x.col(2) << -1, 0, 1;
  const AxisStatistics s = axis_statistics(x);
  EXPECT_NEAR(s.variance.x(), 1.0, 1e-12);
  EXPECT_NEAR(s.variance.y(), 1.0, 1e-12);
  EXPECT_NEAR(s.variance.z(), 1.0, 1e-15);
  EXPECT_NEAR(s.mean.x(), 1e9, 1e-6);
}

TEST(AxisStatistics, GaussianSampleRecoversTrueMoments) {
  // 20 000 samples of N(µ, σ²): the sample mean is within 4σ/√N of µ, the sample variance
  // within 4·σ²·√(2/(N-1)) of σ² (chi-square spread), for the fixed seed and any other.
  const Eigen::Index n = 20000;
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  Samples3 x(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) x(i, j) = (j + 1) * 0.01 * normal(rng) + 9.81 * (j == 2);
  }
  const AxisStatistics s = axis_statistics(x);
  for (int j = 0; j < 3; ++j) {
    const double sigma = (j + 1) * 0.01;
    EXPECT_NEAR(s.mean[j], 9.81 * (j == 2), 4.0 * sigma / std::sqrt(n));
    EXPECT_NEAR(s.variance[j], sigma * sigma, 4.0 * sigma * sigma * std::sqrt(2.0 / (n - 1)));
  }
}

TEST(AxisStatistics, GyroscopeBiasIsTheSampleMean) {
  // thesis (3.30): at rest the ML bias is the sample mean; here a known bias plus ±noise that
  // averages to exactly zero over the segment.
  Samples3 gyr(6, 3);
  gyr << 0.01, -0.02, 0.003, 0.012, -0.018, 0.004, 0.008, -0.022, 0.002, 5, 5, 5, 0.011, -0.02,
      0.003, 0.009, -0.02, 0.003;
  const AxisStatistics b = gyroscope_bias(gyr, 0, 3);
  EXPECT_NEAR(b.mean.x(), 0.01, 1e-15);
  EXPECT_NEAR(b.mean.y(), -0.02, 1e-15);
  EXPECT_NEAR(b.mean.z(), 0.003, 1e-15);
}

TEST(AxisStatistics, RejectsBadRangeAndNonFiniteValues) {
  Samples3 x = Samples3::Ones(5, 3);
  EXPECT_THROW((void)axis_statistics(x, 3, 4), InputError);  // one sample: no variance
  EXPECT_THROW((void)axis_statistics(x, -1, 4), InputError);
  EXPECT_THROW((void)axis_statistics(x, 0, 6), InputError);
  x(3, 1) = std::numeric_limits<double>::quiet_NaN();
  try {
    (void)axis_statistics(x, 1, 5);
    FAIL() << "NaN was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample, 3);
    EXPECT_EQ(e.where().column_name, "y");
  }
  EXPECT_NO_THROW((void)axis_statistics(x, 0, 3));  // the NaN is outside this range
}

}  // namespace
}  // namespace mova
