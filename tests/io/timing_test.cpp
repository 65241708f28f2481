#include <gtest/gtest.h>

#include <cmath>

#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"

namespace mova::io {
namespace {

Recording ramp_recording(const Eigen::VectorXd& t) {
  Recording r;
  r.t_s = t;
  r.imus.resize(1);
  r.imus[0].acc = Samples3(t.size(), 3);
  r.imus[0].acc.col(0) = 2.0 * t;
  r.imus[0].acc.col(1) = -t;
  r.imus[0].acc.col(2).setConstant(9.81);
  r.extra.push_back(
      ExtraColumn{"movement", t.unaryExpr([](double v) { return v > 0.045 ? 1.0 : 0.0; })});
  r.provenance.source = "test";
  return r;
}

TEST(Timing, RegularRecording) {
  const Recording r = ramp_recording(Eigen::VectorXd::LinSpaced(101, 0.0, 1.0));
  const TimingReport report = analyse_timing(r);
  // dt = 1/100 s exactly by construction.
  EXPECT_NEAR(report.median_dt_s, 0.01, 1e-12);
  EXPECT_NEAR(report.median_rate_hz, 100.0, 1e-9);
  EXPECT_NEAR(report.min_dt_s, 0.01, 1e-12);
  EXPECT_NEAR(report.max_dt_s, 0.01, 1e-12);
  EXPECT_TRUE(report.regular);
  EXPECT_TRUE(report.gaps.empty());
  EXPECT_EQ(report.samples, 101);
  EXPECT_NE(report.brief_report().find("regular"), std::string::npos);
}

TEST(Timing, IrregularWithGap) {
  Eigen::VectorXd t(8);
  t << 0.0, 0.01, 0.02, 0.031, 0.04, 0.05, 0.15, 0.16;
  const TimingReport report = analyse_timing(ramp_recording(t));
  EXPECT_FALSE(report.regular);  // 0.011 s differs from 0.01 s by 10 % > 5 %
  ASSERT_EQ(report.gaps.size(), 1U);
  EXPECT_EQ(report.gaps[0].sample, 6);  // the step 0.05 → 0.15 s lands on sample 6
  EXPECT_NEAR(report.gaps[0].duration_s, 0.10, 1e-12);
  EXPECT_NEAR(report.max_dt_s, 0.10, 1e-12);
  EXPECT_NEAR(report.min_dt_s, 0.009, 1e-12);
}

TEST(Timing, RepeatedStampIsAnInputError) {
  Eigen::VectorXd t(4);
  t << 0.0, 0.01, 0.01, 0.02;
  try {
    static_cast<void>(analyse_timing(ramp_recording(t)));
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.where().sample, 2);
    EXPECT_NE(std::string(error.what()).find("repeated"), std::string::npos);
  }
}

TEST(Timing, SaturationRunsAreReported) {
  Recording r = ramp_recording(Eigen::VectorXd::LinSpaced(20, 0.0, 0.19));
  // gyr_y clipped at +34.9 rad/s for 4 samples and at -34.9 for 3; gyr_x peaks once only.
  r.imus[0].gyr = Samples3::Zero(20, 3);
  r.imus[0].gyr(10, 0) = 5.0;
  r.imus[0].gyr.col(1) = Eigen::VectorXd::LinSpaced(20, -3.0, 3.0);  // no value repeats
  r.imus[0].gyr.col(1).segment(5, 4).setConstant(34.9);
  r.imus[0].gyr.col(1).segment(12, 3).setConstant(-34.9);
  const TimingReport report = analyse_timing(r);
  ASSERT_EQ(report.saturation.size(), 2U);
  EXPECT_EQ(report.saturation[0].channel, "gyr_y");
  EXPECT_EQ(report.saturation[0].first_sample, 5);
  EXPECT_EQ(report.saturation[0].length, 4);
  EXPECT_DOUBLE_EQ(report.saturation[0].value, 34.9);
  EXPECT_EQ(report.saturation[1].first_sample, 12);
  EXPECT_EQ(report.saturation[1].length, 3);
}

TEST(Timing, HeldSamplesOfASlowerSensorAreNotSaturation) {
  // A magnetometer updated at a third of the recording rate repeats each value three times
  // (as in BROAD); its extreme is repeated three times too and is no sign of clipping. A run at
  // the extreme longer than every hold is.
  Recording r = ramp_recording(Eigen::VectorXd::LinSpaced(30, 0.0, 0.29));
  Samples3 mag(30, 3);
  for (Eigen::Index k = 0; k < 30; ++k) {
    const double held = std::sin(0.7 * static_cast<double>(k / 3));
    mag.row(k) << 20.0 + held, -10.0 + 2.0 * held, 40.0 - held;
  }
  r.imus[0].mag = mag;
  EXPECT_TRUE(analyse_timing(r).saturation.empty());
  r.imus[0].mag.col(0).segment(20, 6).setConstant(25.0);  // clipped at +25 µT for 6 samples
  const TimingReport report = analyse_timing(r);
  ASSERT_EQ(report.saturation.size(), 1U);
  EXPECT_EQ(report.saturation[0].channel, "mag_x");
  EXPECT_EQ(report.saturation[0].first_sample, 20);
  EXPECT_EQ(report.saturation[0].length, 6);
}

TEST(Timing, ResampleRefusesToInterpolateAcrossAGap) {
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(40, 0.0, 0.39);
  t.tail(20).array() += 0.5;  // 50 sample periods missing before sample 20
  try {
    static_cast<void>(resample(ramp_recording(t), 100.0));
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.where().sample, 20);
    EXPECT_NE(std::string(error.what()).find("gap"), std::string::npos) << error.what();
  }
}

TEST(Timing, ResampleLinearRamp) {
  Eigen::VectorXd t(6);
  t << 0.0, 0.013, 0.019, 0.032, 0.041, 0.05;  // irregular
  const Recording r = ramp_recording(t);
  const Recording out = resample(r, 200.0);
  // Grid 0, 5, …, 50 ms: 11 samples; a linear signal is reproduced exactly by linear
  // interpolation, so acc_x = 2 t on the grid.
  ASSERT_EQ(out.size(), 11);
  EXPECT_TRUE(out.resampled);
  EXPECT_DOUBLE_EQ(out.nominal_rate_hz, 200.0);
  for (Eigen::Index k = 0; k < out.size(); ++k) {
    EXPECT_NEAR(out.t_s(k), 0.005 * static_cast<double>(k), 1e-15);
    EXPECT_NEAR(out.imu().acc(k, 0), 2.0 * out.t_s(k), 1e-14);
    EXPECT_NEAR(out.imu().acc(k, 1), -out.t_s(k), 1e-14);
    EXPECT_DOUBLE_EQ(out.imu().acc(k, 2), 9.81);
  }
  // Extra column: step 0 → 1 between 0.041 and 0.05 s; at 0.045 s it is (0.045−0.041)/0.009.
  EXPECT_NEAR(out.find_extra("movement")->values(9), 0.004 / 0.009, 1e-12);
  EXPECT_THROW(static_cast<void>(resample(r, 0.0)), ConfigError);
  EXPECT_THROW(static_cast<void>(resample(r, std::nan(""))), ConfigError);
}

TEST(Timing, ResampleRefusesAbsurdGrids) {
  // 0.05 s of samples (6 of them).
  Eigen::VectorXd t(6);
  t << 0.0, 0.01, 0.02, 0.03, 0.04, 0.05;
  const Recording r = ramp_recording(t);
  auto message = [&](double rate_hz) {
    try {
      static_cast<void>(resample(r, rate_hz));
    } catch (const ConfigError& error) {
      return std::string(error.what());
    }
    return std::string("no ConfigError");
  };
  // 1e12 Hz × 0.05 s = 5e10 samples (400 GB): more than max(1e6, 1000 × 6) = 1e6.
  std::string text = message(1e12);
  EXPECT_NE(text.find("more than the 1000000 allowed"), std::string::npos) << text;
  EXPECT_NE(text.find("1e+12 Hz"), std::string::npos) << text;
  EXPECT_NE(text.find("0.05 s"), std::string::npos) << text;
  // 1e300 Hz: the count does not even fit an integer; refused the same way.
  text = message(1e300);
  EXPECT_NE(text.find("allowed"), std::string::npos) << text;
  // 10 Hz × 0.05 s = 0.5 → a grid of 1 sample: nothing to interpolate between.
  text = message(10.0);
  EXPECT_NE(text.find("gives 1 sample"), std::string::npos) << text;
  EXPECT_NE(text.find("above 20 Hz"), std::string::npos) << text;  // 1 / 0.05 s
  // Just under the limit: 1.9e7 Hz × 0.05 s gives floor(950000) + 1 = 950001 samples.
  EXPECT_EQ(resample(r, 1.9e7).size(), 950001);
}

TEST(Timing, DefaultResampleRateChecksTheTimeStamps) {
  Eigen::VectorXd t(4);
  t << 0.0, 0.01, 0.005, 0.02;
  try {
    static_cast<void>(default_resample_rate_hz(ramp_recording(t)));
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(error.where().sample, 2);
    EXPECT_NE(std::string(error.what()).find("decreasing time stamp (0.005 s after 0.01 s)"),
              std::string::npos)
        << error.what();
  }
  EXPECT_THROW(
      static_cast<void>(default_resample_rate_hz(ramp_recording(Eigen::VectorXd::Zero(1)))),
      InputError);
}

TEST(Timing, DefaultResampleRateRoundsTheMedian) {
  Eigen::VectorXd t(5);
  t << 0.0, 0.0099, 0.0201, 0.0300, 0.0402;
  // Steps 0.0099, 0.0102, 0.0099, 0.0102: median (even count) = 0.01005 s → 99.50 Hz → 100 Hz.
  EXPECT_DOUBLE_EQ(default_resample_rate_hz(ramp_recording(t)), 100.0);
}

}  // namespace
}  // namespace mova::io
