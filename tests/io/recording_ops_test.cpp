// The recording operations of io/timing.hpp: per-sensor timing, merging without interpolating
// across a sensor's own gap, cropping, contiguous segments, splitting, the saturation rule; and
// the orientation filter restarting after a gap instead of bridging it.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

#include "io_test_support.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/timing.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/sim/scenarios.hpp"
#include "sensor_logger_fixture.hpp"
#include "test_support.hpp"

namespace mova::io {
namespace {

using test::Hole;
using test::in_hole;
using test::write_logger_export;

// Straight lines in t for every channel: interpolation between two samples is exact, so any
// value that is not the line's was interpolated across a gap.
Recording lines(double duration_s, double rate_hz) {
  Recording rec;
  const auto n = static_cast<Eigen::Index>(std::round(duration_s * rate_hz)) + 1;
  rec.t_s = Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1) / rate_hz);
  rec.imus.resize(1);
  ImuSamples& imu = rec.imu();
  imu.acc.resize(n, 3);
  imu.gyr.resize(n, 3);
  imu.mag.resize(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = rec.t_s(k);
    imu.acc.row(k) << 0.1 * t, -0.2 * t, 9.8;
    imu.gyr.row(k) << 0.5 + 0.01 * t, -0.02 * t, 0.03 * t;
    imu.mag.row(k) << 20 + t, 5 - t, -40 + 0.5 * t;
  }
  return rec;
}

TEST(RecordingOps, AGapOfOneSensorIsRefusedNamingTheSensorItsFileAndTheSpan) {
  test::TempDir dir;
  write_logger_export(dir / "export", lines(20.0, 50.0), {{5.0, 13.5}}, {{2.0, 4.4}});
  Location where;
  const std::string message =
      test::input_error_message([&] { (void)read_recording(dir / "export"); }, &where);
  // The files are read in the order TotalAcceleration, Gyroscope, Magnetometer: the first gap
  // met is the gyroscope's, 5.0 to 13.5 s; the message names the file and the line of the
  // first sample after it (the header is line 1, sample k is line k + 2, and the samples
  // 0 … 250 come before the gap).
  EXPECT_NE(where.file.find("Gyroscope.csv"), std::string::npos) << where.file;
  EXPECT_EQ(where.line, 253) << message;
  EXPECT_NE(message.find("from 5.000 s to 13.500 s"), std::string::npos) << message;
}

TEST(RecordingOps, WithGapsAllowedNoSensorIsInterpolatedAcrossItsOwnGap) {
  test::TempDir dir;
  const Recording truth = lines(20.0, 50.0);
  write_logger_export(dir / "export", truth, {{5.0, 13.5}}, {{2.0, 4.4}, {15.0, 17.8}});
  ReadOptions options;
  options.allow_gaps = true;
  const Recording rec = read_recording(dir / "export", options);
  ASSERT_EQ(rec.size(), truth.size());  // the accelerometer runs on: its time base is whole
  ASSERT_EQ(rec.streams.size(), 3U);
  Eigen::Index nan_gyr = 0;
  Eigen::Index nan_mag = 0;
  for (Eigen::Index k = 0; k < rec.size(); ++k) {
    const double t = rec.t_s(k);
    const bool gyr_missing = in_hole(t, {{5.0, 13.5}});
    const bool mag_missing = in_hole(t, {{2.0, 4.4}, {15.0, 17.8}});
    EXPECT_EQ(std::isnan(rec.imu().gyr(k, 0)), gyr_missing) << t;
    EXPECT_EQ(std::isnan(rec.imu().mag(k, 2)), mag_missing) << t;
    nan_gyr += gyr_missing;
    nan_mag += mag_missing;
    if (!gyr_missing) {
      EXPECT_NEAR(rec.imu().gyr(k, 0), 0.5 + 0.01 * t, 1e-12) << t;
    }
    if (!mag_missing) {
      EXPECT_NEAR(rec.imu().mag(k, 0), 20 + t, 1e-12) << t;
    }
  }
  // 5.0 < t < 13.5 at 50 Hz: 5.02 … 13.48, 424 samples; the magnetometer 119 + 139.
  EXPECT_EQ(nan_gyr, 424);
  EXPECT_EQ(nan_mag, 119 + 139);

  // Each stream's own timing: the gyroscope's gap is 8.5 s, the magnetometer's two 5.2 s.
  const TimingReport timing = analyse_timing(rec);
  ASSERT_EQ(timing.streams.size(), 3U);
  EXPECT_EQ(timing.streams[0].sensor, "acc");
  EXPECT_TRUE(timing.streams[0].gaps.empty());
  EXPECT_TRUE(timing.gaps.empty());  // the common time base has none
  const StreamTiming& gyr = timing.streams[1];
  EXPECT_EQ(gyr.sensor, "gyr");
  EXPECT_EQ(gyr.source, "Gyroscope.csv");
  ASSERT_EQ(gyr.gaps.size(), 1U);
  EXPECT_NEAR(gyr.gaps[0].begin_s, 5.0, 1e-9);
  EXPECT_NEAR(gyr.gaps[0].end_s, 13.5, 1e-9);
  EXPECT_NEAR(gyr.longest_gap_s(), 8.5, 1e-9);
  const StreamTiming& mag = timing.streams[2];
  ASSERT_EQ(mag.gaps.size(), 2U);
  EXPECT_NEAR(mag.total_gap_s(), 2.4 + 2.8, 1e-9);
  EXPECT_NE(mag.summary_line().find("2 gap(s), longest 2.8 s"), std::string::npos)
      << mag.summary_line();
  EXPECT_NE(mag.summary_line().find("2.000–4.400 s, 15.000–17.800 s"), std::string::npos)
      << mag.summary_line();

  // Leaving out the incomplete samples gives a recording with time gaps, and its contiguous
  // segments are the spans where every sensor has data.
  const Recording complete = drop_incomplete_samples(rec);
  EXPECT_EQ(complete.size(), truth.size() - 424 - 119 - 139);
  EXPECT_TRUE(complete.imu().gyr.allFinite());
  EXPECT_TRUE(complete.imu().mag.allFinite());
  const std::vector<SampleSpan> segments = contiguous_segments(complete);
  // Every sensor has data over 0–2, 4.4–5.0, 13.5–15.0 and 17.8–20 s (the holes are open).
  ASSERT_EQ(segments.size(), 4U);
  const double bounds[4][2] = {{0.0, 2.0}, {4.4, 5.0}, {13.5, 15.0}, {17.8, 20.0}};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(complete.t_s(segments[i].begin), bounds[i][0], 1e-9) << i;
    EXPECT_NEAR(complete.t_s(segments[i].end - 1), bounds[i][1], 1e-9) << i;
  }
  bool noted = false;
  for (const std::string& note : complete.provenance.notes) {
    noted = noted || note.find(
                         "424 samples left out where gyr has a gap of its own: "
                         "5.020–13.480 s") != std::string::npos;
  }
  EXPECT_TRUE(noted);
  // Resampling would invent the missing gyroscope samples: refused, naming it.
  const std::string message = test::input_error_message([&] { (void)resample(rec, 50.0); });
  EXPECT_NE(message.find("gyr has no samples from 5.020 s to 13.480 s"), std::string::npos)
      << message;
}

TEST(RecordingOps, CroppingBeforeTheGapCheckKeepsAStretchWithoutGaps) {
  test::TempDir dir;
  write_logger_export(dir / "export", lines(20.0, 50.0), {{5.0, 13.5}}, {{2.0, 4.4}});
  ReadOptions options;
  options.from_s = 0.5;
  options.to_s = 1.9;
  const Recording rec = read_recording(dir / "export", options);
  ASSERT_EQ(rec.size(), 71);  // 0.50, 0.52, …, 1.90 s
  EXPECT_NEAR(rec.t_s(0), 0.5, 1e-12);
  EXPECT_NEAR(rec.t_s(70), 1.9, 1e-12);
  EXPECT_TRUE(rec.imu().gyr.allFinite());
  EXPECT_NEAR(rec.imu().gyr(0, 0), 0.505, 1e-12);
  // The streams are cropped too: a crop that holds a gap still names it.
  options.to_s = 15.0;
  Location where;
  const std::string message =
      test::input_error_message([&] { (void)read_recording(dir / "export", options); }, &where);
  EXPECT_TRUE(where.column_name.empty());
  EXPECT_EQ(where.file, (dir / "export" / "Gyroscope.csv").string());
  EXPECT_NE(message.find("gyr (Gyroscope.csv) has a gap of 8.5 s, 5.000–13.500 s"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("mag (Magnetometer.csv) has 1 gap(s), the first 2.000–4.400 s"),
            std::string::npos)
      << message;
  // An end inside one sensor's gap moves to the gap's edge (noted), as the span all sensors
  // cover is kept at a recording's ends: 6–20 s starts at 13.5 s, where the gyroscope resumes.
  options.from_s = 6.0;
  options.to_s = 20.0;
  const Recording late = read_recording(dir / "export", options);
  EXPECT_NEAR(late.t_s(0), 13.5, 1e-12);
  EXPECT_TRUE(late.imu().gyr.allFinite());
  const auto& notes = late.provenance.notes;
  EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& note) {
    return note.find("the range starts inside a gap: gyr (Gyroscope.csv) has a gap") !=
           std::string::npos;
  })) << notes.back();
  // 0.5–8 s ends at 5 s; what is left still holds the magnetometer's gap, and only that one.
  options.from_s = 0.5;
  options.to_s = 8.0;
  const std::string mag_only =
      test::input_error_message([&] { (void)read_recording(dir / "export", options); });
  EXPECT_NE(mag_only.find("mag (Magnetometer.csv) has a gap"), std::string::npos) << mag_only;
  EXPECT_EQ(mag_only.find("gyr"), std::string::npos) << mag_only;
  // A range without two samples says where the recording is.
  options.from_s = 30.0;
  options.to_s = 40.0;
  const std::string outside =
      test::input_error_message([&] { (void)read_recording(dir / "export", options); });
  EXPECT_NE(outside.find("the recording spans 0 .. 20 s"), std::string::npos) << outside;
  // NaN is not a time.
  options.from_s = std::nan("");
  EXPECT_THROW((void)read_recording(dir / "export", options), ConfigError);
}

TEST(RecordingOps, SplitCutsAtGapsAndByDuration) {
  Recording rec = lines(20.0, 50.0);
  // A time gap: the samples 8 s < t < 9 s are left out (marked missing, then dropped).
  for (Eigen::Index k = 0; k < rec.size(); ++k) {
    if (in_hole(rec.t_s(k), {{8.0, 9.0}})) rec.imu().gyr.row(k).setConstant(NAN);
  }
  const Recording holed = drop_incomplete_samples(rec);
  ASSERT_EQ(holed.size(), rec.size() - 49);
  SplitOptions options;
  std::vector<Recording> pieces = split(holed, options);
  ASSERT_EQ(pieces.size(), 2U);
  EXPECT_NEAR(pieces[0].t_s(pieces[0].size() - 1), 8.0, 1e-12);
  EXPECT_NEAR(pieces[1].t_s(0), 9.0, 1e-12);
  EXPECT_EQ(pieces[0].size() + pieces[1].size(), holed.size());
  // Pieces of 5 s from the start of each segment: 0–5, 5–8, 9–14, 14–19, 19–20.
  options.every_s = 5.0;
  pieces = split(holed, options);
  ASSERT_EQ(pieces.size(), 5U);
  EXPECT_EQ(pieces[0].size(), 250);  // 0.00 … 4.98 s
  EXPECT_NEAR(pieces[2].t_s(0), 9.0, 1e-12);
  EXPECT_NEAR(pieces[3].t_s(0), 14.0, 1e-12);
  EXPECT_EQ(pieces[4].size(), 51);  // 19.00 … 20.00 s
  // Without cutting at gaps, a recording with one is refused.
  options.at_gaps = false;
  EXPECT_THROW((void)split(holed, options), InputError);
  options.every_s = -1.0;
  EXPECT_THROW((void)split(holed, options), ConfigError);
}

TEST(RecordingOps, OneSaturationRuleForEveryArea) {
  // A 4 g, 2 Hz sinusoid clipped at ±2.5 g (a ±2 g part reads a little beyond its nominal
  // range): both rails flagged, every clipped sample and no other.
  const double g = 9.80665;
  const Eigen::Index n = 1000;
  Samples3 acc(n, 3);
  std::vector<bool> truth(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double raw = 4 * g * std::sin(2 * M_PI * 2.0 * static_cast<double>(k) / 100.0);
    const double clipped = std::clamp(raw, -2.5 * g, 2.5 * g);
    acc.row(k) << clipped, 0.1 * raw, g;
    truth[static_cast<std::size_t>(k)] = clipped != raw;
  }
  const ClippingLevels levels = clipping_levels(acc, kMinAccRange_m_s2);
  EXPECT_DOUBLE_EQ(levels.upper(0), 2.5 * g);
  EXPECT_DOUBLE_EQ(levels.lower(0), -2.5 * g);
  EXPECT_FALSE(std::isfinite(levels.upper(1)));  // a smooth 0.4 g peak: no run at it
  EXPECT_FALSE(std::isfinite(levels.upper(2)));  // constant: says nothing
  EXPECT_EQ(clipped_samples(acc, levels), truth);
  // analyse_timing reports the same runs (the rule is shared with the orientation filter).
  Recording rec;
  rec.t_s = Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1) / 100.0);
  rec.imus.resize(1);
  rec.imu().acc = acc;
  const TimingReport report = analyse_timing(rec);
  Eigen::Index flagged = 0;
  for (const SaturationRun& run : report.saturation) {
    EXPECT_EQ(run.channel, "acc_x");
    flagged += run.length;
  }
  EXPECT_EQ(flagged, std::count(truth.begin(), truth.end(), true));
  // Below the smallest sensor range a repeated extreme is quantisation, not clipping; and a
  // slowly updated channel that holds every value three times is not clipping either.
  Samples3 small = acc / 10.0;
  EXPECT_FALSE(clipping_levels(small, kMinAccRange_m_s2).any());
  Samples3 held(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) held.row(k) = acc.row(k / 3 * 3) * 0.6;
  EXPECT_FALSE(clipping_levels(held, kMinAccRange_m_s2).upper.array().isFinite().any());
}

// What was seen on a real export: with the gyroscope's 85 s hole interpolated, the orientation
// after it and the bias were wrong (0.4 rad/s) without a warning. Now the filter restarts after the
// gap.
TEST(RecordingOps, OrientationRestartsAfterAGyroscopeGapInsteadOfBridgingIt) {
  sim::ScenarioOptions so;
  so.rate_hz = 100.0;
  const sim::SimulatedRecording sim = sim::simulate_scenario("poses", so);
  test::TempDir dir;
  // The gyroscope is missing from 30 to 60 s, while the phone turns between poses.
  write_logger_export(dir / "export", sim.recording, {{30.0, 60.0}}, {});
  ReadOptions read;
  read.allow_gaps = true;
  const Recording rec = drop_incomplete_samples(read_recording(dir / "export", read));
  orientation::OrientationOptions o;
  o.magnetometer = orientation::MagnetometerUse::kNone;
  const orientation::OrientationResult r = orientation::estimate_orientation(rec, o);
  ASSERT_EQ(r.segments.size(), 2U);
  EXPECT_EQ(r.q_ns.rows(), rec.size());
  EXPECT_NEAR(r.t_s(r.segments[1].begin), 60.0, 0.011);
  bool warned = false;
  for (const std::string& w : r.warnings) {
    warned = warned || w.find("restarted after a gap of 30.0") != std::string::npos;
  }
  EXPECT_TRUE(warned);
  // Inclination after the gap against the simulator's truth (the heading of 6D is relative):
  // once the restarted filter has met a rest and learnt the bias (within 10 s; 3° before that,
  // without an initial rest), within 2°, as over the same span without the gap (1.4°).
  double worst_deg = 0.0;
  const double settled_s = r.t_s(r.segments[1].begin) + 10.0;
  Eigen::Index j = 0;
  for (Eigen::Index k = r.segments[1].begin; k < r.q_ns.rows(); ++k) {
    while (sim.recording.t_s(j) < r.t_s(k) - 1e-9) ++j;
    const Eigen::Vector4d qe = r.q_ns.row(k).transpose();
    const Eigen::Vector4d qt = sim.truth.q_ns.row(j).transpose();
    const Eigen::Quaterniond est(qe(0), qe(1), qe(2), qe(3));
    const Eigen::Quaterniond tru(qt(0), qt(1), qt(2), qt(3));
    // The sensor's up direction in each: the angle between them is the inclination error.
    const Eigen::Vector3d up_est = est.conjugate() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d up_true = tru.conjugate() * Eigen::Vector3d::UnitZ();
    if (r.t_s(k) < settled_s) continue;
    worst_deg =
        std::max(worst_deg, std::acos(std::clamp(up_est.dot(up_true), -1.0, 1.0)) * 180.0 / M_PI);
  }
  EXPECT_LT(worst_deg, 2.0);
  // The final bias estimate stays near the simulated sensor's bias.
  const Eigen::Vector3d bias_error =
      r.gyr_bias.bottomRows<1>().transpose() - sim.truth.gyr_bias.bottomRows<1>().transpose();
  EXPECT_LT(bias_error.norm(), 0.02) << r.gyr_bias.bottomRows<1>();
}

}  // namespace
}  // namespace mova::io
