// Analytic checks of the Butterworth design and zero-phase filtering (the SciPy comparisons
// are in tests/python/test_signal_scipy.py).
#include "mova/signal/butterworth.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "mova/core/error.hpp"

namespace mova::signal {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::VectorXd sinusoid(Eigen::Index n, double f_hz, double fs_hz, double phase = 0.0) {
  Eigen::VectorXd x(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    x(k) = std::sin(2.0 * kPi * f_hz * static_cast<double>(k) / fs_hz + phase);
  }
  return x;
}

// Amplitude and phase [rad] of the f_hz component of y(first … first+count−1), by projection
// on sin and cos over a whole number of periods (count·f/fs an integer).
struct Tone {
  double amplitude;
  double phase;
};

Tone tone(const Eigen::VectorXd& y, Eigen::Index first, Eigen::Index count, double f_hz,
          double fs_hz) {
  double s = 0.0;
  double c = 0.0;
  for (Eigen::Index k = first; k < first + count; ++k) {
    const double w = 2.0 * kPi * f_hz * static_cast<double>(k) / fs_hz;
    s += y(k) * std::sin(w);
    c += y(k) * std::cos(w);
  }
  s *= 2.0 / static_cast<double>(count);
  c *= 2.0 / static_cast<double>(count);
  return {std::hypot(s, c), std::atan2(c, s)};
}

// |H(f)|² of the digital Butterworth filter: the analog 1/(1 + (f/fc)^(2N)) at the pre-warped
// frequencies tan(π f/fs).
double digital_power_gain(double f_hz, double fc_hz, double fs_hz, int order, bool highpass) {
  double r = std::tan(kPi * f_hz / fs_hz) / std::tan(kPi * fc_hz / fs_hz);
  if (highpass) r = 1.0 / r;
  return 1.0 / (1.0 + std::pow(r, 2 * order));
}

TEST(Butterworth, SectionsMatchScipyReference) {
  // scipy.signal.butter(4, 2, fs=100, output='sos') and butter(5, 2, fs=100, output='sos'),
  // printed with 17 digits (SciPy 1.10): same sections in the same order.
  Sos ref4(2, 6);
  ref4 << 1.3293728898752900e-05, 2.6587457797505801e-05, 1.3293728898752900e-05, 1.0,
      -1.7783134881394349e+00, 7.9244747183294684e-01,  //
      1.0, 2.0, 1.0, 1.0, -1.8934156010225003e+00, 9.0846441294929525e-01;
  EXPECT_LT((butterworth(4, 2.0, 100.0) - ref4).cwiseAbs().maxCoeff(), 1e-14);
  Sos ref5(3, 6);
  ref5 << 8.0423564219711703e-07, 1.6084712843942341e-06, 8.0423564219711703e-07, 1.0,
      -8.8161859236318896e-01, 0.0,                                         //
      1.0, 2.0, 1.0, 1.0, -1.8015573988553768e+00, 8.1587612447275293e-01,  //
      1.0, 1.0, 0.0, 1.0, -1.9102454085891221e+00, 9.2542798333518261e-01;
  EXPECT_LT((butterworth(5, 2.0, 100.0) - ref5).cwiseAbs().maxCoeff(), 1e-14);
  // Odd orders carry a first-order section, which shortens the padding by 3 samples.
  EXPECT_EQ(sosfiltfilt_padlen(ref4), 15);
  EXPECT_EQ(sosfiltfilt_padlen(ref5), 18);
}

TEST(Butterworth, ConstantSignalIsUnchangedByLowPassAndRemovedByHighPass) {
  // DC gain 1 (low-pass) or 0 (high-pass); the steady-state initial conditions leave no
  // transient at the ends.
  for (int order = 1; order <= 10; ++order) {
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(300, 3.7);
    const Eigen::MatrixXd low = sosfiltfilt(butterworth(order, 2.0, 100.0), x);
    EXPECT_LT((low.array() - 3.7).abs().maxCoeff(), 1e-12) << "order " << order;
    const Eigen::MatrixXd high = sosfiltfilt(butterworth(order, 2.0, 100.0, true), x);
    EXPECT_LT(high.cwiseAbs().maxCoeff(), 1e-12) << "order " << order;
  }
}

TEST(Butterworth, HalfAmplitudeAtCutoff) {
  // |H(fc)| = 1/√2 per pass, so forward-backward filtering halves a sinusoid at the cutoff.
  const double fs = 100.0;
  const double fc = 2.0;
  const Eigen::Index n = 4000;  // 40 s; the middle 20 s are far from the end transients
  for (const bool highpass : {false, true}) {
    for (const int order : {1, 2, 4, 7}) {
      const Eigen::VectorXd x = sinusoid(n, fc, fs);
      const Eigen::VectorXd y = sosfiltfilt(butterworth(order, fc, fs, highpass), x).col(0);
      EXPECT_NEAR(tone(y, 1000, 2000, fc, fs).amplitude, 0.5, 1e-3)
          << "order " << order << (highpass ? " high" : " low");
    }
  }
}

TEST(Butterworth, AttenuationFollowsButterworthFormula) {
  // filtfilt squares |H|²: a 10·fc sinusoid comes out with amplitude 1/(1 + (f/fc)^(2N)) in
  // the pre-warped frequency; at 10 kHz the warping is negligible and the plain analog
  // formula holds.
  const double fc = 2.0;
  const double f = 20.0;
  for (const int order : {1, 2, 4}) {
    const double fs = 100.0;
    const Eigen::VectorXd y = sosfiltfilt(butterworth(order, fc, fs), sinusoid(4000, f, fs));
    const double expected = digital_power_gain(f, fc, fs, order, false);
    EXPECT_NEAR(tone(y, 1000, 2000, f, fs).amplitude / expected, 1.0, 1e-3) << "order " << order;
    // The high-pass mirror image: fc/10 through a high-pass at fc.
    const Eigen::VectorXd yh =
        sosfiltfilt(butterworth(order, f, fs, true), sinusoid(4000, fc, fs)).col(0);
    const double expected_h = digital_power_gain(fc, f, fs, order, true);
    EXPECT_NEAR(tone(yh, 1000, 2000, fc, fs).amplitude / expected_h, 1.0, 1e-3)
        << "order " << order;
  }
  const double fs = 10000.0;
  const int order = 2;
  const Eigen::VectorXd y = sosfiltfilt(butterworth(order, fc, fs), sinusoid(100000, f, fs));
  const double analog = 1.0 / (1.0 + std::pow(f / fc, 2 * order));
  EXPECT_NEAR(tone(y, 25000, 50000, f, fs).amplitude / analog, 1.0, 1e-3);
}

TEST(Butterworth, ZeroPhaseDoesNotDelay) {
  // A single pass of the order-4 2 Hz low-pass delays a 0.5 Hz sinusoid by ~0.1 s; forward-
  // backward filtering does not delay it at all: y = |H|²·x sample by sample.
  const double fs = 100.0;
  const double f = 0.5;
  const Eigen::VectorXd x = sinusoid(6000, f, fs, 0.3);
  const Eigen::VectorXd y = sosfiltfilt(butterworth(4, 2.0, fs), x).col(0);
  const double gain = digital_power_gain(f, 2.0, fs, 4, false);
  const Eigen::Index first = 1000;
  const Eigen::Index count = 4000;
  EXPECT_LT((y.segment(first, count) - gain * x.segment(first, count)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(tone(y, first, count, f, fs).phase, tone(x, first, count, f, fs).phase, 1e-9);
}

TEST(Butterworth, ColumnsAreFilteredIndependently) {
  const double fs = 100.0;
  Eigen::MatrixXd x(500, 3);
  x.col(0) = sinusoid(500, 1.0, fs);
  x.col(1) = sinusoid(500, 7.0, fs, 1.0);
  x.col(2) = Eigen::VectorXd::LinSpaced(500, -2.0, 5.0);
  const Sos sos = butterworth(4, 2.0, fs);
  const Eigen::MatrixXd y = sosfiltfilt(sos, x);
  ASSERT_EQ(y.rows(), 500);
  ASSERT_EQ(y.cols(), 3);
  for (Eigen::Index c = 0; c < 3; ++c) {
    const Eigen::VectorXd one = x.col(c);
    EXPECT_EQ(y.col(c), sosfiltfilt(sos, one).col(0));
  }
  // A straight line passes the low-pass unchanged away from the ends (the initial conditions
  // are the steady state of a step, not of a ramp: a transient of ~1e-2 decays within ~2 s).
  EXPECT_LT((y.col(2) - x.col(2)).segment(200, 100).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(Butterworth, BadDesignIsAConfigError) {
  EXPECT_THROW(static_cast<void>(butterworth(0, 2.0, 100.0)), ConfigError);
  EXPECT_THROW(static_cast<void>(butterworth(11, 2.0, 100.0)), ConfigError);
  EXPECT_THROW(static_cast<void>(butterworth(4, 0.0, 100.0)), ConfigError);
  EXPECT_THROW(static_cast<void>(butterworth(4, -1.0, 100.0)), ConfigError);
  EXPECT_THROW(static_cast<void>(butterworth(4, 50.0, 100.0)), ConfigError);
  EXPECT_THROW(static_cast<void>(butterworth(4, std::nan(""), 100.0)), ConfigError);
  EXPECT_THROW(static_cast<void>(butterworth(4, 2.0, 0.0)), ConfigError);
  EXPECT_THROW(static_cast<void>(butterworth(4, 2.0, INFINITY)), ConfigError);
  try {
    static_cast<void>(butterworth(4, 60.0, 100.0));
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("0 < cutoff < fs/2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Fix:"), std::string::npos) << e.what();
  }
  Sos bad = butterworth(2, 2.0, 100.0);
  bad(0, 3) = 2.0;
  EXPECT_THROW(static_cast<void>(sosfiltfilt(bad, Eigen::VectorXd::Zero(100))), ConfigError);
  EXPECT_THROW(static_cast<void>(sosfiltfilt(Sos(0, 6), Eigen::VectorXd::Zero(100))), ConfigError);
}

TEST(Butterworth, ShortOrNonFiniteSignalIsAnInputError) {
  const Sos sos = butterworth(4, 2.0, 100.0);  // padlen 15: at least 16 samples
  EXPECT_NO_THROW(static_cast<void>(sosfiltfilt(sos, Eigen::VectorXd::Ones(16))));
  try {
    static_cast<void>(sosfiltfilt(sos, Eigen::VectorXd::Ones(15)));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 16"), std::string::npos) << e.what();
    EXPECT_NE(e.fix().find("at least 16 samples"), std::string::npos) << e.fix();
  }
  Eigen::VectorXd x = Eigen::VectorXd::Ones(100);
  x(42) = std::nan("");
  try {
    static_cast<void>(sosfiltfilt(sos, x));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    ASSERT_TRUE(e.where().sample.has_value());
    EXPECT_EQ(*e.where().sample, 42);
  }
}

}  // namespace
}  // namespace mova::signal
