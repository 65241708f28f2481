#include "mova/core/stationary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mova/core/error.hpp"
#include "mova/io/reader.hpp"
#include "test_support.hpp"

namespace mova {
namespace {

// ---------------------------------------------------------------------------------------------
// Synthetic recording: rest 0–10 s, hand-like motion 10–15 s, rest 15–30 s, motion 30–32 s,
// rest 32–40 s, at 100 Hz; MEMS-like noise (gyr 0.005 rad/s, acc 0.02 m/s²).

constexpr double kRate = 100.0;

bool moving_at(double t) { return (t >= 10.0 && t < 15.0) || (t >= 30.0 && t < 32.0); }

Recording synthetic_recording() {
  const Eigen::Index n = 4000;
  std::mt19937 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  Recording rec;
  rec.t_s = Eigen::VectorXd::LinSpaced(n, 0.0, (n - 1) / kRate);
  rec.nominal_rate_hz = kRate;
  ImuSamples imu;
  imu.acc.resize(n, 3);
  imu.gyr.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double t = rec.t_s[i];
    const double m = moving_at(t) ? 1.0 : 0.0;
    imu.gyr.row(i) << 0.004 + m * 1.5 * std::sin(2 * M_PI * 0.8 * t),
        -0.002 + m * 0.7 * std::sin(2 * M_PI * 1.3 * t), 0.001;
    imu.acc.row(i) << m * 2.0 * std::sin(2 * M_PI * 1.1 * t), 0.0, 9.81;
    for (int j = 0; j < 3; ++j) {
      imu.gyr(i, j) += 0.005 * normal(rng);
      imu.acc(i, j) += 0.02 * normal(rng);
    }
  }
  rec.imus.push_back(imu);
  return rec;
}

void expect_three_synthetic_rests(const StationaryResult& r) {
  ASSERT_EQ(r.segments.size(), 3u) << r.brief_report();
  // Ground truth of the simulation; the centred window moves each boundary inward by about
  // half a window, so a boundary must be within one window length (0.5 s) of the truth.
  const double tol = 0.5;
  const double begins[3] = {0.0, 15.0, 32.0};
  const double ends[3] = {9.99, 29.99, 39.99};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.segments[k].begin_s, begins[k], tol) << k;
    EXPECT_NEAR(r.segments[k].end_s, ends[k], tol) << k;
    // Never extends into the motion: conservative for bias estimation.
    EXPECT_FALSE(moving_at(r.segments[k].begin_s));
    EXPECT_FALSE(moving_at(r.segments[k].end_s));
  }
}

TEST(DetectStationary, RecoversSyntheticRestPeriods) {
  const Recording rec = synthetic_recording();
  const StationaryResult r = detect_stationary(rec);
  EXPECT_EQ(r.window_samples, 51);  // 0.5 s at 100 Hz, odd
  EXPECT_NEAR(r.rate_hz, kRate, 1e-9);
  expect_three_synthetic_rests(r);
  // Segments are half-open and their times are those of the first and last sample.
  EXPECT_DOUBLE_EQ(r.segments[1].begin_s, rec.t_s[r.segments[1].begin]);
  EXPECT_DOUBLE_EQ(r.segments[1].end_s, rec.t_s[r.segments[1].end - 1]);
  // At rest the moving std of |gyr| is of the order of the noise (0.005 rad/s).
  EXPECT_LT(r.gyr_norm_std[500], 0.01);
}

TEST(DetectStationary, AWindowLongerThanTheRecordingSpansAllOfIt) {
  // 4000 samples with motion in them: one window over everything sees the motion, so nothing
  // is at rest; an absurd window must not overflow the conversion to samples.
  const Recording rec = synthetic_recording();
  StationaryOptions options;
  options.window_s = 1e300;
  options.max_gap_s = 1e300;
  const StationaryResult r = detect_stationary(rec, options);
  EXPECT_EQ(r.window_samples, 2 * rec.size() + 1);
  EXPECT_TRUE(r.segments.empty()) << r.brief_report();
}

TEST(DetectStationary, WorksWithTheAccelerometerAlone) {
  Recording rec = synthetic_recording();
  rec.imus[0].gyr.resize(0, 3);
  const StationaryResult r = detect_stationary(rec);
  EXPECT_TRUE(r.used_acc);
  EXPECT_FALSE(r.used_gyr);
  expect_three_synthetic_rests(r);
}

TEST(DetectStationary, ASingleSpikeDoesNotSplitARestPeriod) {
  Recording rec = synthetic_recording();
  rec.imus[0].acc(2000, 0) += 3.0;  // one glitch at t = 20 s, inside the second rest
  const StationaryResult r = detect_stationary(rec);
  expect_three_synthetic_rests(r);
  // With merging switched off the same glitch splits the rest in two: the default
  // max_gap_s = 0.1 s is what keeps it whole.
  StationaryOptions strict;
  strict.max_gap_s = 0.0;
  EXPECT_EQ(detect_stationary(rec, strict).segments.size(), 4u);
  // A disturbance of 0.3 s (longer than max_gap_s) is a real interruption.
  Recording rec2 = synthetic_recording();
  for (Eigen::Index i = 2000; i < 2030; ++i) rec2.imus[0].acc(i, 0) += 3.0;
  EXPECT_EQ(detect_stationary(rec2).segments.size(), 4u);
}

TEST(DetectStationary, ConstantRateRotationIsNotRest) {
  // 0.5 rad/s about z for 20 s: |gyr| and |acc| are steady, only the mean-|gyr| bound sees it.
  Recording rec = synthetic_recording();
  for (Eigen::Index i = 0; i < rec.size(); ++i) rec.imus[0].gyr(i, 2) += 0.5;
  EXPECT_TRUE(detect_stationary(rec).segments.empty());
}

TEST(DetectStationary, RefusesCountsAndBadOptions) {
  Recording rec = synthetic_recording();
  rec.imus[0].acc_unit = AccUnit::kCounts;
  EXPECT_THROW((void)detect_stationary(rec), InputError);
  rec = synthetic_recording();
  StationaryOptions bad;
  bad.window_s = 0.0;
  EXPECT_THROW((void)detect_stationary(rec, bad), ConfigError);
  rec.imus[0].gyr(7, 1) = std::nan("");
  try {
    (void)detect_stationary(rec);
    FAIL() << "NaN accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample, 7);
    EXPECT_EQ(e.where().column_name, "gyr_y");
  }
}

TEST(MovingStd, MatchesDirectComputationOnALongOffsetSignal) {
  // A 10^5-sample signal riding on a 1e4 offset: the sliding Welford update must agree with
  // the direct per-window two-pass variance (reference) to 1e-9 relative, everywhere.
  const Eigen::Index n = 100000;
  const Eigen::Index w = 31;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 0.01);
  Eigen::VectorXd x(n);
  for (Eigen::Index i = 0; i < n; ++i) x[i] = 1e4 + normal(rng) + 0.001 * std::sin(i * 1e-3);
  const Eigen::VectorXd s = moving_std(x, w);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < n; i += 97) {
    const Eigen::Index lo = std::max<Eigen::Index>(0, i - w / 2);
    const Eigen::Index hi = std::min(n, i + w / 2 + 1);
    const auto seg = x.segment(lo, hi - lo);
    const double ref =
        std::sqrt((seg.array() - seg.mean()).square().sum() / static_cast<double>(hi - lo - 1));
    worst = std::max(worst, std::abs(s[i] - ref) / ref);
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_THROW((void)moving_std(x, 4), ConfigError);
}

// ---------------------------------------------------------------------------------------------
// Real data: the imu_tk Xsens recording (calib/imu_tk_xsens/README.md): 0.5–51.9 s at rest,
// then 37 still poses, the intervals imu_tk itself found listed in imu_tk_static_intervals.csv.

struct XsensData {
  Recording rec;
  std::vector<std::vector<double>> intervals;  // start_idx, end_idx (inclusive)
};

XsensData load_xsens(const std::filesystem::path& dir) {
  const Recording raw = io::read_recording(dir / "xsens_acc_gyro.csv");
  const Recording gyr = io::read_recording(dir / "xsens_gyro_radps_imutk_calibrated.csv");
  io::ReadOptions index_table;
  index_table.rate_hz = 1.0;  // a table of intervals, not a recording: no time column
  const Recording table = io::read_recording(dir / "imu_tk_static_intervals.csv", index_table);
  XsensData d;
  d.rec.t_s = raw.t_s;
  ImuSamples imu;
  // Factory calibration, xsens_factory_calibration.txt: (counts - offset) / gain. The 1 %
  // misalignment is left out: it changes |acc| by < 0.003 m/s² (README), far below thresholds.
  const Eigen::Array3d gain(415, 413, 415);
  const Eigen::Array3d offset(33123, 33276, 32360);
  imu.acc = ((raw.imu().acc.array().rowwise() - offset.transpose()).rowwise() / gain.transpose())
                .matrix();
  imu.gyr = gyr.imu().gyr;
  d.rec.imus.push_back(imu);
  const Eigen::VectorXd& start = table.find_extra("start_idx")->values;
  const Eigen::VectorXd& end = table.find_extra("end_idx")->values;
  for (Eigen::Index k = 0; k < table.size(); ++k) d.intervals.push_back({start(k), end(k)});
  return d;
}

/// Number of imu_tk still poses (rows 1..37) of which a detected segment covers ≥ 50 %.
int matched_poses(const StationaryResult& r, const std::vector<std::vector<double>>& iv) {
  int matched = 0;
  for (std::size_t k = 1; k < iv.size(); ++k) {
    const auto b = static_cast<Eigen::Index>(iv[k][0]);
    const auto e = static_cast<Eigen::Index>(iv[k][1]) + 1;
    for (const auto& s : r.segments) {
      const Eigen::Index overlap = std::min(e, s.end) - std::max(b, s.begin);
      if (overlap >= (e - b) / 2) {
        ++matched;
        break;
      }
    }
  }
  return matched;
}

/// Fraction of detected rest samples that lie inside an imu_tk interval widened by `pad`.
double precision(const StationaryResult& r, const std::vector<std::vector<double>>& iv,
                 Eigen::Index pad) {
  Eigen::Index inside = 0;
  Eigen::Index total = 0;
  for (const auto& s : r.segments) {
    for (Eigen::Index i = s.begin; i < s.end; ++i) {
      ++total;
      for (const auto& row : iv) {
        if (i >= static_cast<Eigen::Index>(row[0]) - pad &&
            i <= static_cast<Eigen::Index>(row[1]) + pad) {
          ++inside;
          break;
        }
      }
    }
  }
  return total > 0 ? static_cast<double>(inside) / static_cast<double>(total) : 0.0;
}

TEST(DetectStationaryXsens, FindsInitialRestAndStillPosesWithDefaults) {
  MOVA_REQUIRE_DATA("calib/imu_tk_xsens");
  const XsensData d = load_xsens(data_dir);
  ASSERT_EQ(d.intervals.size(), 38u);
  const StationaryResult r = detect_stationary(d.rec);
  ASSERT_FALSE(r.segments.empty());
  // The initial rest 0.5–51.9 s (README) is found as one segment, within a window (0.5 s).
  EXPECT_LT(r.segments[0].begin_s, 0.53 + 0.5);
  EXPECT_NEAR(r.segments[0].end_s, 51.92, 0.5);
  // Measured with the defaults: 37 of the 37 poses (precision 0.9989); allow one miss.
  const int matched = matched_poses(r, d.intervals);
  std::printf("imu_tk Xsens, acc+gyr: %d of 37 poses, precision %.4f\n", matched,
              precision(r, d.intervals, 100));
  EXPECT_GE(matched, 36) << r.brief_report();
  // Detected rest lies inside imu_tk's (conservative) intervals widened by 1 s, ≥ 98 %.
  EXPECT_GT(precision(r, d.intervals, 100), 0.98);
  // (3.30) bias of the imu_tk-calibrated gyroscope over the initial rest: imu_tk removed its
  // own bias estimate from this rest, so what remains is noise: |b| < 5σ/√N ≈ 4e-4 rad/s.
  const auto bias = estimate_gyroscope_bias(d.rec);
  ASSERT_TRUE(bias.has_value());
  EXPECT_LT(bias->mean.norm(), 4e-4);
  EXPECT_NEAR(bias->std.x(), 0.0056, 0.001);  // noise figure: numpy std over the same rest
}

TEST(DetectStationaryXsens, AccelerometerAloneFindsMostPoses) {
  MOVA_REQUIRE_DATA("calib/imu_tk_xsens");
  XsensData d = load_xsens(data_dir);
  d.rec.imus[0].gyr.resize(0, 3);
  const StationaryResult r = detect_stationary(d.rec);
  const int matched = matched_poses(r, d.intervals);
  std::printf("imu_tk Xsens, acc only: %d of 37 poses, precision %.4f\n", matched,
              precision(r, d.intervals, 100));
  // Measured: 37 of 37 poses, precision 0.9955; allow one miss.
  EXPECT_GE(matched, 36) << r.brief_report();
  EXPECT_GT(precision(r, d.intervals, 100), 0.98);
}

TEST(DetectStationaryBroad, AgreesWithTheMovementColumn) {
  // BROAD (broad/README.md): `movement` = 0 in the rest phases and breaks. Trial 05 has
  // breaks between slow rotations. The detector must find most rest samples and flag almost no
  // moving sample.
  MOVA_REQUIRE_DATA("broad");
  const Recording rec =
      io::read_recording(data_dir / "05_undisturbed_slow_rotation_with_breaks_B.csv.gz");
  const auto n = rec.size();
  const Eigen::VectorXd& moving = rec.find_extra("movement")->values;
  const StationaryResult r = detect_stationary(rec);
  std::vector<char> rest(static_cast<std::size_t>(n), 0);
  for (const auto& s : r.segments) std::fill(rest.begin() + s.begin, rest.begin() + s.end, 1);
  Eigen::Index rest_total = 0, rest_found = 0, moving_total = 0, moving_flagged = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (moving(i) != 0.0) {
      ++moving_total;
      moving_flagged += rest[i];
    } else {
      ++rest_total;
      rest_found += rest[i];
    }
  }
  const double recall = static_cast<double>(rest_found) / static_cast<double>(rest_total);
  const double false_rest = static_cast<double>(moving_flagged) / static_cast<double>(moving_total);
  std::printf("BROAD 05: rest recall %.4f, moving flagged as rest %.4f\n", recall, false_rest);
  // Measured: recall 0.985, moving samples flagged as rest 0.0002.
  EXPECT_GT(recall, 0.95) << r.brief_report();
  EXPECT_LT(false_rest, 0.002);
}

}  // namespace
}  // namespace mova
