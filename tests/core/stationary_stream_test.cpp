// StationaryDetector fed in blocks against detect_stationary on the whole arrays, and against
// the rest periods a synthetic recording was built with.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mova/core/error.hpp"
#include "mova/core/stationary.hpp"
#include "mova/core/stationary_detector.hpp"
#include "mova/core/statistics.hpp"

namespace mova {
namespace {

struct Synthetic {
  Eigen::VectorXd t;
  Samples3 acc, gyr;
};

// 100 Hz, 60 s: at rest on [0, 10) s, [12, 30) s (across the block edge at sample 1000 and
// 2000 for blocks of 1000), [30.05, 30.1) a 50 ms knock that must not split the rest, and
// [40, 60) s; moving (0.5 rad/s turns, 1 m/s² shake) elsewhere. Noise 0.003 rad/s, 0.02 m/s².
Synthetic synthetic() {
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::Index n = 6000;
  Synthetic s{Eigen::VectorXd(n), Samples3(n, 3), Samples3(n, 3)};
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    s.t(k) = t;
    const bool knock = t >= 30.05 && t < 30.1;
    const bool moving = (t >= 10.0 && t < 12.0) || (t >= 32.0 && t < 40.0) || knock;
    const double turn = moving ? 0.5 * std::sin(3.0 * t) + 0.6 : 0.0;
    const double shake = moving ? 1.0 * std::sin(31.0 * t) : 0.0;
    s.gyr.row(k) << turn + 0.003 * noise(rng), 0.003 * noise(rng), 0.01 + 0.003 * noise(rng);
    s.acc.row(k) << shake + 0.02 * noise(rng), 0.02 * noise(rng), 9.81 + 0.02 * noise(rng);
  }
  return s;
}

TEST(StationaryDetector, BlocksGiveTheWholeRecordingsSegments) {
  const Synthetic s = synthetic();
  const StationaryResult whole = detect_stationary(s.t, s.acc, s.gyr);
  // The rest periods built in, each shortened by about half a window (0.25 s) at each end;
  // the knock is bridged (50 ms < max_gap_s 0.1 s).
  ASSERT_EQ(whole.segments.size(), 3u);
  EXPECT_NEAR(whole.segments[0].end_s, 10.0 - 0.25, 0.05);
  EXPECT_NEAR(whole.segments[1].begin_s, 12.0 + 0.25, 0.05);
  EXPECT_NEAR(whole.segments[1].end_s, 32.0 - 0.25, 0.05);
  EXPECT_NEAR(whole.segments[2].begin_s, 40.0 + 0.25, 0.05);
  EXPECT_EQ(whole.segments[2].end, 6000);
  const double rate = 5999.0 / (s.t(5999) - s.t(0));
  for (const Eigen::Index block :
       {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{1000}, Eigen::Index{6000}}) {
    SCOPED_TRACE("block " + std::to_string(block));
    StationaryDetector detector({}, rate, true, true, 6000, /*keep_per_sample=*/true,
                                /*track_gyr_statistics=*/true);
    for (Eigen::Index b = 0; b < 6000; b += block) {
      const Eigen::Index m = std::min<Eigen::Index>(block, 6000 - b);
      detector.add(s.t.segment(b, m), s.acc.middleRows(b, m), s.gyr.middleRows(b, m));
    }
    const StationaryResult r = detector.finish();
    ASSERT_EQ(r.segments.size(), whole.segments.size());
    for (std::size_t k = 0; k < r.segments.size(); ++k) {
      EXPECT_EQ(r.segments[k].begin, whole.segments[k].begin);
      EXPECT_EQ(r.segments[k].end, whole.segments[k].end);
      EXPECT_EQ(r.segments[k].begin_s, whole.segments[k].begin_s);
      EXPECT_EQ(r.segments[k].end_s, whole.segments[k].end_s);
    }
    EXPECT_EQ(r.window_samples, whole.window_samples);
    // The moving statistics to the bit: the same operations in the same order.
    EXPECT_EQ(r.gyr_norm_std, whole.gyr_norm_std);
    EXPECT_EQ(r.acc_std, whole.acc_std);
    // Thesis (3.30) over the longest segment, against the two-pass mean of its samples.
    const auto& bias = detector.longest_gyr_statistics();
    ASSERT_TRUE(bias.has_value());
    const StationarySegment longest = *whole.longest();
    const AxisStatistics want = gyroscope_bias(s.gyr, longest.begin, longest.end);
    EXPECT_EQ(bias->begin, longest.begin);
    EXPECT_EQ(bias->end, longest.end);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(bias->mean(a), want.mean(a), 1e-17 + 1e-14 * std::abs(want.mean(a)));
      EXPECT_NEAR(bias->variance(a), want.variance(a), 1e-13 * want.variance(a));
    }
    EXPECT_NEAR(bias->mean(2), 0.01, 0.001);  // the bias built in, to its noise
  }
}

TEST(StationaryDetector, GyroscopeOnlyAndErrors) {
  const Synthetic s = synthetic();
  const StationaryResult whole = detect_stationary(s.t, Samples3(0, 3), s.gyr);
  StationaryDetector detector({}, 5999.0 / (s.t(5999) - s.t(0)), false, true, 6000);
  for (Eigen::Index b = 0; b < 6000; b += 777) {
    const Eigen::Index m = std::min<Eigen::Index>(777, 6000 - b);
    detector.add(s.t.segment(b, m), Samples3(0, 3), s.gyr.middleRows(b, m));
  }
  const StationaryResult r = detector.finish();
  ASSERT_EQ(r.segments.size(), whole.segments.size());
  for (std::size_t k = 0; k < r.segments.size(); ++k) {
    EXPECT_EQ(r.segments[k].begin, whole.segments[k].begin);
    EXPECT_EQ(r.segments[k].end, whole.segments[k].end);
  }
  EXPECT_EQ(r.gyr_norm_std.size(), 0);  // not kept unless asked
  // A repeated stamp across blocks names the sample in the whole stream.
  StationaryDetector bad({}, 100.0, false, true);
  bad.add(s.t.head(10), Samples3(0, 3), s.gyr.topRows(10));
  try {
    bad.add(s.t.segment(9, 5), Samples3(0, 3), s.gyr.middleRows(9, 5));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 10"), std::string::npos) << e.what();
  }
  EXPECT_THROW(StationaryDetector({}, 100.0, false, false), InputError);
}

}  // namespace
}  // namespace mova
