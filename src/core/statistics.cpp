#include "mova/core/statistics.hpp"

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
  const auto block = samples.middleRows(begin, end - begin);
  require_finite(block, "the sample range",
                 "remove or interpolate the missing samples, or choose a range without them", "",
                 begin);
  AxisStatistics s;
  s.begin = begin;
  s.end = end;
  s.count = end - begin;
  const auto n = static_cast<double>(s.count);
  // thesis (3.10)
  const Eigen::Vector3d mean0 = block.colwise().sum().transpose() / n;
  // thesis (3.12), corrected two-pass: the sum of deviations (zero in exact arithmetic) removes
  // the rounding error left in mean0.
  const Samples3 dev = block.rowwise() - mean0.transpose();
  const Eigen::Vector3d sum_dev = dev.colwise().sum().transpose();
  const Eigen::Vector3d sum_sq = dev.colwise().squaredNorm().transpose();
  s.mean = mean0 + sum_dev / n;
  s.variance = ((sum_sq.array() - sum_dev.array().square() / n) / (n - 1.0)).max(0.0).matrix();
  s.covariance = s.variance.asDiagonal();  // thesis (3.11): axes assumed independent
  s.std = s.variance.cwiseSqrt();
  return s;
}

AxisStatistics axis_statistics(const Eigen::Ref<const Samples3>& samples) {
  return axis_statistics(samples, 0, samples.rows());
}

AxisStatistics gyroscope_bias(const Eigen::Ref<const Samples3>& gyr, Eigen::Index begin,
                              Eigen::Index end) {
  // thesis (3.30): with ω = 0 the ML estimate of b_g is the sample mean.
  return axis_statistics(gyr, begin, end);
}

}  // namespace mova
