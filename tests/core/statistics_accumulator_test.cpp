// AxisStatisticsAccumulator fed in blocks against a long-double two-pass reference, and against
// axis_statistics (which runs on it: one code path) for the block-size invariance.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mova/core/error.hpp"
#include "mova/core/statistics.hpp"
#include "mova/core/statistics_accumulator.hpp"

namespace mova {
namespace {

// Two-pass mean and unbiased variance in 80-bit long double: ~3 more decimal digits than the
// double results, so it decides which of them is rounded correctly.
void long_double_reference(const Samples3& x, Eigen::Vector3d& mean, Eigen::Vector3d& var) {
  for (int a = 0; a < 3; ++a) {
    long double s = 0.0L;
    for (Eigen::Index k = 0; k < x.rows(); ++k) s += x(k, a);
    const long double m = s / x.rows();
    long double q = 0.0L;
    for (Eigen::Index k = 0; k < x.rows(); ++k) q += (x(k, a) - m) * (x(k, a) - m);
    mean(a) = static_cast<double>(m);
    var(a) = static_cast<double>(q / (x.rows() - 1));
  }
}

Samples3 signal(Eigen::Index n, double offset, double spread, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, spread);
  Samples3 x(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    x.row(k) << offset + noise(rng), -offset + noise(rng), 0.5 * offset + noise(rng);
  }
  return x;
}

TEST(AxisStatisticsAccumulator, BlocksGiveTheTwoPassStatistics) {
  // Gravity-sized offset with 0.01 noise, and raw counts (32768 ± 3), where the naive
  // Σx² − (Σx)²/N loses 8 and 10 digits in double.
  for (const auto& [offset, spread] : {std::pair{9.81, 0.01}, std::pair{32768.0, 3.0}}) {
    const Samples3 x = signal(20000, offset, spread, 11);
    const AxisStatistics two_pass = axis_statistics(x);
    Eigen::Vector3d ref_mean, ref_var;
    long_double_reference(x, ref_mean, ref_var);
    for (const Eigen::Index block :
         {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{1000}, x.rows()}) {
      SCOPED_TRACE("offset " + std::to_string(offset) + ", block " + std::to_string(block));
      AxisStatisticsAccumulator accumulator;
      for (Eigen::Index b = 0; b < x.rows(); b += block) {
        accumulator.add(x.middleRows(b, std::min(block, x.rows() - b)));
      }
      const AxisStatistics s = accumulator.result();
      EXPECT_EQ(s.count, 20000);
      EXPECT_EQ(s.begin, 0);
      EXPECT_EQ(s.end, 20000);
      for (int a = 0; a < 3; ++a) {
        // Within one rounding of the long-double value, and of the two-pass result.
        EXPECT_NEAR(s.mean(a), ref_mean(a), 2e-16 * std::abs(ref_mean(a)));
        EXPECT_NEAR(s.variance(a), ref_var(a), 4e-16 * ref_var(a));
        EXPECT_NEAR(s.mean(a), two_pass.mean(a), 4e-16 * std::abs(two_pass.mean(a)));
        EXPECT_NEAR(s.variance(a), two_pass.variance(a), 1e-14 * two_pass.variance(a));
        EXPECT_EQ(s.std(a), std::sqrt(s.variance(a)));
        EXPECT_EQ(s.covariance(a, a), s.variance(a));
      }
    }
  }
}

TEST(AxisStatisticsAccumulator, MergedRangesEqualOneRange) {
  const Samples3 x = signal(3001, 1.0, 0.5, 2);
  AxisStatisticsAccumulator first(100), second(1100), whole(100);
  first.add(x.middleRows(0, 1000));
  second.add(x.middleRows(1000, 2001));
  whole.add(x);
  first.merge(second);
  const AxisStatistics merged = first.result();
  const AxisStatistics one = whole.result();
  EXPECT_EQ(merged.begin, 100);
  EXPECT_EQ(merged.end, 3101);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(merged.mean(a), one.mean(a), 1e-16 * std::abs(one.mean(a)) + 1e-300);
    EXPECT_NEAR(merged.variance(a), one.variance(a), 2e-16 * one.variance(a));
  }
}

TEST(AxisStatisticsAccumulator, NonFiniteSampleIsNamedAndFewSamplesRefused) {
  Samples3 x = signal(10, 0.0, 1.0, 5);
  x(3, 1) = NAN;
  AxisStatisticsAccumulator accumulator(50);
  accumulator.add(x.topRows(2));
  try {
    accumulator.add(x.bottomRows(8));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 53"), std::string::npos) << e.what();
  }
  AxisStatisticsAccumulator one;
  one.add_one(Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_THROW((void)one.result(), InputError);
}

}  // namespace
}  // namespace mova
