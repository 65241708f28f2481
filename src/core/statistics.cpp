#include "mova/core/statistics.hpp"
#include "mova/core/statistics_accumulator.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"

namespace mova {
namespace {

void check_range(Eigen::Index rows, Eigen::Index begin, Eigen::Index end) {
  if (begin < 0 || end > rows || end - begin < 2) {
    throw InputError("sample range [" + std::to_string(begin) + ", " + std::to_string(end) +
                         ") is not within the " + std::to_string(rows) +
                         " samples or holds fewer than 2 samples",
                     Location{}, "give 0 <= begin, begin + 2 <= end <= " + std::to_string(rows));
  }
}

}  // namespace

std::string AxisStatistics::brief_report(const std::string& unit) const {
  char buf[256];
  const std::string u = unit.empty() ? "" : " " + unit;
  std::snprintf(buf, sizeof buf, "N=%lld  mean=(%.6g, %.6g, %.6g)%s  std=(%.6g, %.6g, %.6g)%s",
                static_cast<long long>(count), mean.x(), mean.y(), mean.z(), u.c_str(), std.x(),
                std.y(), std.z(), u.c_str());
  return buf;
}

AxisStatistics axis_statistics(const Eigen::Ref<const Samples3>& samples, Eigen::Index begin,
                               Eigen::Index end) {
  check_range(samples.rows(), begin, end);
  // One code path with the single-pass form (long recordings read in blocks): sums in
  // double-double, so (3.10) and (3.12) are those of exact arithmetic, rounded once.
  AxisStatisticsAccumulator accumulator(begin);
  accumulator.add(samples.middleRows(begin, end - begin));
  return accumulator.result();
}

AxisStatistics axis_statistics(const Eigen::Ref<const Samples3>& samples) {
  return axis_statistics(samples, 0, samples.rows());
}

namespace {

// Double-double arithmetic (Dekker, Knuth): a value hi + lo with |lo| <= ulp(hi) / 2.
struct DoubleDouble {
  double hi = 0.0;
  double lo = 0.0;
};

// a + b = s + e exactly (Knuth's TwoSum: no condition on the magnitudes).
inline DoubleDouble two_sum(double a, double b) {
  const double s = a + b;
  const double v = s - a;
  const double e = (a - (s - v)) + (b - v);
  return {s, e};
}

inline DoubleDouble dd_add(const DoubleDouble& a, const DoubleDouble& b) {
  DoubleDouble s = two_sum(a.hi, b.hi);
  const DoubleDouble t = two_sum(a.lo, b.lo);
  s.lo += t.hi;
  s = two_sum(s.hi, s.lo);
  s.lo += t.lo;
  return two_sum(s.hi, s.lo);
}

inline DoubleDouble dd_mul(const DoubleDouble& a, const DoubleDouble& b) {
  const double p = a.hi * b.hi;
  const double e = std::fma(a.hi, b.hi, -p) + (a.hi * b.lo + a.lo * b.hi);
  return two_sum(p, e);
}

inline DoubleDouble dd_div(const DoubleDouble& a, double b) {
  const double q1 = a.hi / b;
  // The remainder a − q1·b, exact in its leading part thanks to the fused multiply-add.
  const DoubleDouble r = dd_add(a, DoubleDouble{-q1 * b, -std::fma(q1, b, -q1 * b)});
  const double q2 = (r.hi + r.lo) / b;
  return two_sum(q1, q2);
}

}  // namespace

void AxisStatisticsAccumulator::add_one(const Eigen::Vector3d& sample) {
  if (!sample.allFinite()) {
    require_finite(Samples3(sample.transpose()), "the sample range",
                   "remove or interpolate the missing samples, or choose a range without them", "",
                   begin_ + count_);
  }
  for (int a = 0; a < 3; ++a) {
    const double x = sample(a);
    DoubleDouble s = dd_add(DoubleDouble{sum_hi_(a), sum_lo_(a)}, DoubleDouble{x, 0.0});
    sum_hi_(a) = s.hi;
    sum_lo_(a) = s.lo;
    const double square = x * x;
    s = dd_add(DoubleDouble{sq_hi_(a), sq_lo_(a)}, DoubleDouble{square, std::fma(x, x, -square)});
    sq_hi_(a) = s.hi;
    sq_lo_(a) = s.lo;
  }
  ++count_;
}

void AxisStatisticsAccumulator::add(const Eigen::Ref<const Samples3>& samples) {
  require_finite(samples, "the sample range",
                 "remove or interpolate the missing samples, or choose a range without them", "",
                 begin_ + count_);
  for (Eigen::Index k = 0; k < samples.rows(); ++k) add_one(Eigen::Vector3d(samples.row(k)));
}

void AxisStatisticsAccumulator::merge(const AxisStatisticsAccumulator& next) {
  MOVA_ENSURE(count_ == 0 || next.count_ == 0 || next.begin_ == begin_ + count_,
              "AxisStatisticsAccumulator::merge: the ranges must be adjacent");
  if (count_ == 0) begin_ = next.begin_;
  for (int a = 0; a < 3; ++a) {
    DoubleDouble s = dd_add(DoubleDouble{sum_hi_(a), sum_lo_(a)},
                            DoubleDouble{next.sum_hi_(a), next.sum_lo_(a)});
    sum_hi_(a) = s.hi;
    sum_lo_(a) = s.lo;
    s = dd_add(DoubleDouble{sq_hi_(a), sq_lo_(a)}, DoubleDouble{next.sq_hi_(a), next.sq_lo_(a)});
    sq_hi_(a) = s.hi;
    sq_lo_(a) = s.lo;
  }
  count_ += next.count_;
}

AxisStatistics AxisStatisticsAccumulator::result() const {
  check_range(begin_ + count_, begin_, begin_ + count_);
  AxisStatistics s;
  s.begin = begin_;
  s.end = begin_ + count_;
  s.count = count_;
  const auto n = static_cast<double>(count_);
  for (int a = 0; a < 3; ++a) {
    const DoubleDouble sum{sum_hi_(a), sum_lo_(a)};
    const DoubleDouble mean = dd_div(sum, n);  // thesis (3.10)
    s.mean(a) = mean.hi + mean.lo;
    // thesis (3.12): (Σx² − (Σx)²/N) / (N − 1), the cancellation carried in double-double.
    const DoubleDouble deviation = dd_add(DoubleDouble{sq_hi_(a), sq_lo_(a)},
                                          dd_mul(dd_mul(sum, mean), DoubleDouble{-1.0, 0.0}));
    const DoubleDouble variance = dd_div(deviation, n - 1.0);
    s.variance(a) = std::max(variance.hi + variance.lo, 0.0);
  }
  s.covariance = s.variance.asDiagonal();  // thesis (3.11): axes assumed independent
  s.std = s.variance.cwiseSqrt();
  return s;
}

AxisStatistics gyroscope_bias(const Eigen::Ref<const Samples3>& gyr, Eigen::Index begin,
                              Eigen::Index end) {
  // thesis (3.30): with ω = 0 the ML estimate of b_g is the sample mean.
  return axis_statistics(gyr, begin, end);
}

}  // namespace mova
