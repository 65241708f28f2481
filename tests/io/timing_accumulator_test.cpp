// The single-pass timing analysis (TimingAccumulator and its parts) fed in blocks against a
// direct whole-array reference: the median of the list of steps, the steps longer than
// gap_periods medians, the regularity predicate and the clipping rule, written out here.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"

namespace mova::io {
namespace {

struct Reference {
  double median = 0.0, min = 0.0, max = 0.0;
  bool regular = true;
  std::vector<TimeGap> gaps;
};

// analyse_stream as a whole-array computation (sorting every step).
Reference reference_timing(const Eigen::VectorXd& t, const TimingOptions& o = {}) {
  std::vector<double> dt;
  for (Eigen::Index k = 1; k < t.size(); ++k) dt.push_back(t(k) - t(k - 1));
  std::vector<double> sorted = dt;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t mid = sorted.size() / 2;
  Reference r;
  r.median = sorted.size() % 2 ? sorted[mid] : 0.5 * (sorted[mid - 1] + sorted[mid]);
  r.min = sorted.front();
  r.max = sorted.back();
  for (std::size_t k = 0; k < dt.size(); ++k) {
    const bool gap = dt[k] > o.gap_periods * r.median;
    if (gap) {
      const auto after = static_cast<Eigen::Index>(k + 1);
      r.gaps.push_back({after, dt[k], t(after - 1), t(after)});
    }
    if (!gap && std::abs(dt[k] - r.median) > o.regular_tolerance * r.median) r.regular = false;
  }
  return r;
}

void expect_matches(const StreamTiming& got, const Reference& want) {
  EXPECT_EQ(got.median_dt_s, want.median);  // exact: the same steps, counted
  EXPECT_EQ(got.min_dt_s, want.min);
  EXPECT_EQ(got.max_dt_s, want.max);
  EXPECT_EQ(got.regular, want.regular);
  ASSERT_EQ(got.gaps.size(), want.gaps.size());
  for (std::size_t g = 0; g < want.gaps.size(); ++g) {
    EXPECT_EQ(got.gaps[g].sample, want.gaps[g].sample);
    EXPECT_EQ(got.gaps[g].duration_s, want.gaps[g].duration_s);
    EXPECT_EQ(got.gaps[g].begin_s, want.gaps[g].begin_s);
    EXPECT_EQ(got.gaps[g].end_s, want.gaps[g].end_s);
  }
}

// 100 Hz with ±0.3 ms jitter (stamps on a 1 µs clock), gaps after samples 999 (a block edge
// for blocks of 1000), 2500 and 4003.
Recording jittered_recording(Eigen::Index n) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> jitter(-300, 300);
  Recording r;
  r.t_s.resize(n);
  double t_us = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (k == 1000 || k == 2501 || k == 4004) t_us += 80000.0;  // 80 ms gaps
    r.t_s(k) = (t_us + jitter(rng)) * 1e-6;
    t_us += 10000.0;
  }
  r.imus.resize(1);
  r.imus[0].acc = Samples3::Random(n, 3);
  r.imus[0].acc.col(2).array() += 9.81;
  // acc_x clipped at 40 m/s² for samples 995..1004: one run across the edge at sample 1000.
  r.imus[0].acc.block(995, 0, 10, 1).setConstant(40.0);
  r.imus[0].acc(3000, 0) = 30.0;  // a single extreme below the level: no second run
  r.imus[0].gyr = Samples3::Random(n, 3);
  r.provenance.source = "jittered.csv";
  return r;
}

TimingReport in_blocks(const Recording& r, Eigen::Index block) {
  TimingAccumulator accumulator;
  for (Eigen::Index b = 0; b < r.size(); b += block) {
    accumulator.add(slice_samples(r, b, std::min(r.size(), b + block)));
  }
  return accumulator.finish();
}

TEST(TimingAccumulator, BlocksGiveTheWholeRecordingsTiming) {
  const Recording r = jittered_recording(6000);
  const Reference want = reference_timing(r.t_s);
  ASSERT_EQ(want.gaps.size(), 3u);
  EXPECT_EQ(want.gaps[0].sample, 1000);
  for (const Eigen::Index block :
       {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{1000}, r.size()}) {
    SCOPED_TRACE("block " + std::to_string(block));
    const TimingReport report = in_blocks(r, block);
    ASSERT_EQ(report.streams.size(), 1u);
    expect_matches(report.streams[0], want);
    EXPECT_EQ(report.median_dt_s, want.median);
    EXPECT_EQ(report.samples, 6000);
    // The clipped run across the block edge is one run, with its start and length.
    ASSERT_EQ(report.saturation.size(), 1u);
    EXPECT_EQ(report.saturation[0].channel, "acc_x");
    EXPECT_EQ(report.saturation[0].first_sample, 995);
    EXPECT_EQ(report.saturation[0].length, 10);
    EXPECT_EQ(report.saturation[0].value, 40.0);
  }
}

TEST(TimingAccumulator, SensorStreamsOfBlocksAreCountedOnce) {
  // A merged recording whose gyroscope stream has its own 50 ms gap and a 200 Hz rate.
  Recording r = jittered_recording(3000);
  Eigen::VectorXd gyr_t(5000);
  double t = r.t_s(0);
  for (Eigen::Index k = 0; k < gyr_t.size(); ++k) {
    gyr_t(k) = t;
    t += k == 1999 ? 0.05 : 0.005;
  }
  r.streams.push_back(SensorStream{"acc", "Accelerometer.csv", r.t_s});
  r.streams.push_back(SensorStream{"gyr", "Gyroscope.csv", gyr_t});
  const TimingReport whole = in_blocks(r, r.size());
  ASSERT_EQ(whole.streams.size(), 2u);
  expect_matches(whole.streams[1], reference_timing(gyr_t));
  for (const Eigen::Index block : {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{1000}}) {
    SCOPED_TRACE("block " + std::to_string(block));
    // Each block repeats the stream's stamps just outside its span: the stamps the blocks
    // hold, each once, are what the accumulator must time.
    std::vector<double> union_t;
    for (Eigen::Index b = 0; b < r.size(); b += block) {
      const Recording piece = slice_samples(r, b, std::min(r.size(), b + block));
      for (Eigen::Index k = 0; k < piece.streams[1].t_s.size(); ++k) {
        const double s = piece.streams[1].t_s(k);
        if (union_t.empty() || s > union_t.back()) union_t.push_back(s);
      }
    }
    const TimingReport report = in_blocks(r, block);
    ASSERT_EQ(report.streams.size(), 2u);
    EXPECT_EQ(report.streams[1].samples, static_cast<Eigen::Index>(union_t.size()));
    expect_matches(report.streams[1],
                   reference_timing(Eigen::Map<const Eigen::VectorXd>(
                       union_t.data(), static_cast<Eigen::Index>(union_t.size()))));
    expect_matches(report.streams[0], reference_timing(r.t_s));
  }
}

TEST(TimingAccumulator, RepeatedStampAcrossBlocksNamesTheSample) {
  StreamTimingAccumulator accumulator;
  accumulator.add(Eigen::Vector3d(0.0, 0.01, 0.02));
  try {
    accumulator.add(Eigen::Vector2d(0.02, 0.03));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("repeated time stamp"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sample 3"), std::string::npos) << e.what();
  }
}

TEST(TimingAccumulator, AGapBeforeTheRateRoseTwofoldIsCountedAsNotLocated) {
  // 2000 steps of 40 ms (one of 60 ms at step 1500), then 100000 of 10 ms: the final median is
  // 10 ms and the 60 ms step a gap (> 50 ms); when it came, the median was 40 ms and the step
  // was not a candidate. The documented limit: it is counted, not listed.
  Eigen::VectorXd t(102001);
  t(0) = 0.0;
  for (Eigen::Index k = 1; k < t.size(); ++k) {
    t(k) = t(k - 1) + (k <= 2000 ? (k == 1500 ? 0.06 : 0.04) : 0.01);
  }
  StreamTimingAccumulator accumulator;
  for (Eigen::Index b = 0; b < t.size(); b += 4096) {
    accumulator.add(t.segment(b, std::min<Eigen::Index>(4096, t.size() - b)));
  }
  const Reference want = reference_timing(t);
  ASSERT_EQ(want.gaps.size(), 1u);
  const StreamTiming got = accumulator.finish("all", "");
  EXPECT_EQ(got.median_dt_s, want.median);
  EXPECT_TRUE(got.gaps.empty());
  EXPECT_EQ(accumulator.gaps_not_located(), 1);
}

TEST(TimingAccumulator, ManyDistinctStepsAreCountedOnAGrid) {
  // 400000 steps of 10 ms ± up to 1 ms on a nanosecond clock: more distinct steps than the
  // 2^18 kept exactly. The median is then exact to the grid, the gaps and extremes exactly.
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> jitter(-1000000, 1000000);
  Eigen::VectorXd t(400001);
  long long ns = 0;
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    t(k) = static_cast<double>(ns) * 1e-9;
    ns += 10000000 + jitter(rng) + (k == 200000 ? 100000000 : 0);
  }
  StreamTimingAccumulator accumulator;
  accumulator.add(t);
  const Reference want = reference_timing(t);
  const StreamTiming got = accumulator.finish("all", "");
  EXPECT_FALSE(accumulator.exact());
  // Grid spacing: 2^-30 of the median, doubled a few times; 1e-6 relative is far looser.
  EXPECT_NEAR(got.median_dt_s, want.median, 1e-6 * want.median);
  EXPECT_EQ(got.min_dt_s, want.min);
  EXPECT_EQ(got.max_dt_s, want.max);
  EXPECT_EQ(got.regular, want.regular);
  ASSERT_EQ(got.gaps.size(), 1u);
  EXPECT_EQ(got.gaps[0].sample, want.gaps[0].sample);
}

TEST(ClippingAccumulator, LevelsInBlocksEqualTheWholeChannelRule) {
  // A channel held at +20 for 4 samples twice (one run across the edge of blocks of 7), at −20
  // for 3, and one other value held 3 times: the lower rail needs a longer run than that.
  Samples3 x = Samples3::Random(50, 3) * 5.0;
  x.block(5, 0, 4, 1).setConstant(20.0);
  x.block(12, 0, 4, 1).setConstant(20.0);  // samples 12..15: blocks of 7 cut at 14
  x.block(30, 0, 3, 1).setConstant(-20.0);
  x.block(40, 0, 3, 1).setConstant(1.5);
  for (const Eigen::Index block : {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{50}}) {
    ClippingAccumulator accumulator(2.0, 3);
    for (Eigen::Index b = 0; b < 50; b += block) {
      accumulator.add(x.middleRows(b, std::min<Eigen::Index>(block, 50 - b)));
    }
    const ClippingLevels levels = accumulator.levels();
    EXPECT_EQ(levels.upper(0), 20.0);
    EXPECT_TRUE(std::isinf(levels.lower(0)));  // held 3 times, as long as 1.5: not clipping
    const auto runs = accumulator.runs(0, "acc");
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].first_sample, 5);
    EXPECT_EQ(runs[1].first_sample, 12);
    EXPECT_EQ(runs[1].length, 4);
  }
}

}  // namespace
}  // namespace mova::io
