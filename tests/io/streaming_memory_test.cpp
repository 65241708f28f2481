// The accumulators behind `mova info` and `mova stats` hold memory that does not grow with the
// recording: four hours of 100 Hz blocks (with gaps, rests and motion) after a first hour add
// (almost) nothing to the resident set.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include "mova/core/stationary_detector.hpp"
#include "mova/core/statistics_accumulator.hpp"
#include "mova/io/timing.hpp"

namespace mova::io {
namespace {

double resident_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return NAN;
}

TEST(StreamingMemory, AccumulatorsDoNotGrowWithTheRecording) {
  if (std::isnan(resident_mb())) GTEST_SKIP() << "no /proc/self/status";
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer keeps freed memory in quarantine, so the resident set says "
                  "nothing about the accumulators (the Release build runs this test)";
#endif
  constexpr Eigen::Index kBlock = 65536;
  constexpr double kRate = 100.0;
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  TimingAccumulator timing;
  StationaryDetector rest({}, kRate, true, true, 0, false, true);
  AxisStatisticsAccumulator acc_sums, gyr_sums;
  Recording block;
  block.imus.resize(1);
  block.provenance.source = "synthetic";
  double t = 0.0;
  Eigen::Index k = 0;
  auto feed = [&](double hours) {
    const auto total = static_cast<Eigen::Index>(hours * 3600.0 * kRate);
    for (Eigen::Index done = 0; done < total; done += kBlock) {
      const Eigen::Index m = std::min(kBlock, total - done);
      block.t_s.resize(m);
      block.imus[0].acc.resize(m, 3);
      block.imus[0].gyr.resize(m, 3);
      for (Eigen::Index j = 0; j < m; ++j, ++k) {
        t += (k % 60000 == 59999) ? 2.0 : 1.0 / kRate;  // a 2 s gap every 10 min
        // Alternating 5 min of rest and of motion: a segment every 10 min.
        const bool moving = (k / 30000) % 2 == 1;
        const double w = moving ? 0.5 + 0.3 * std::sin(0.7 * t) : 0.0;
        block.t_s(j) = t;
        block.imus[0].acc.row(j) << 0.02 * noise(rng) + (moving ? std::sin(9.0 * t) : 0.0),
            0.02 * noise(rng), 9.81 + 0.02 * noise(rng);
        block.imus[0].gyr.row(j) << w + 0.003 * noise(rng), 0.003 * noise(rng),
            0.01 + 0.003 * noise(rng);
      }
      timing.add(block);
      rest.add(block.t_s, block.imus[0].acc, block.imus[0].gyr);
      acc_sums.add(block.imus[0].acc);
      gyr_sums.add(block.imus[0].gyr);
    }
  };
  feed(1.0);
  const double after_one_hour = resident_mb();
  feed(4.0);
  const double after_five_hours = resident_mb();
  // What is kept: the step counts, the gaps (30 of 40 bytes), the segments (30 of 32 bytes),
  // one window of samples; 4 MB leaves room for the allocator's rounding, not for 4 h of
  // samples (4 × 29 MB).
  EXPECT_LT(after_five_hours - after_one_hour, 4.0)
      << after_one_hour << " MB after 1 h, " << after_five_hours << " MB after 5 h";
  const TimingReport report = timing.finish();
  EXPECT_EQ(report.gaps.size(), static_cast<std::size_t>(k / 60000));
  const StationaryResult r = rest.finish();
  EXPECT_NEAR(static_cast<double>(r.segments.size()), static_cast<double>(k) / 60000.0, 2.0);
  EXPECT_NEAR(gyr_sums.result().mean(2), 0.01, 1e-4);
  EXPECT_NEAR(acc_sums.result().mean(2), 9.81, 1e-4);
}

}  // namespace
}  // namespace mova::io
