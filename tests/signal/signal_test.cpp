// Analytic checks of the signal area (the SciPy comparisons are in
// tests/python/test_signal_scipy.py).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "mova/core/error.hpp"
#include "mova/signal/derivative.hpp"
#include "mova/signal/detrend.hpp"
#include "mova/signal/integrate.hpp"
#include "mova/signal/savgol.hpp"
#include "mova/signal/welch.hpp"

namespace mova::signal {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::VectorXd times(Eigen::Index n, double dt) {
  return Eigen::VectorXd::LinSpaced(n, 0.0, static_cast<double>(n - 1) * dt);
}

TEST(Detrend, RemovesLineAndMeanExactly) {
  // Analytic: a straight line detrends (linearly) to zero; a constant shift to its slope only.
  const Eigen::VectorXd t = times(401, 0.01);
  const Eigen::VectorXd line = (2.0 - 0.7 * t.array()).matrix();
  const Eigen::VectorXd y = detrend(line, DetrendType::kLinear);
  EXPECT_LT(y.cwiseAbs().maxCoeff(), 1e-13);
  const Eigen::VectorXd c = detrend((line.array() + 3.0).matrix(), DetrendType::kConstant);
  EXPECT_NEAR(c.mean(), 0.0, 1e-13);
  EXPECT_NEAR(c(0) - c(400), 0.7 * 4.0, 1e-12);  // the slope is kept by constant detrending
}

TEST(Detrend, PiecewiseLinearWithBreakpoint) {
  // Two lines with a kink at sample 100: each piece is removed exactly.
  Eigen::VectorXd x(200);
  for (Eigen::Index k = 0; k < 200; ++k) x(k) = k < 100 ? 0.5 * k : 50.0 - 2.0 * (k - 100);
  EXPECT_GT(detrend(x).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT(detrend(x, DetrendType::kLinear, {100}).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_THROW(static_cast<void>(detrend(x, DetrendType::kLinear, {201})), InputError);
  EXPECT_THROW(static_cast<void>(detrend(x, DetrendType::kConstant, {50})), ConfigError);
}

TEST(Derivative, QuadraticIsExact) {
  // x = 3t² − t + 2 → ẋ = 6t − 1; the central difference is exact for a quadratic, and so
  // are the second-order ends; first-order ends err by ±3T (the T·ẍ/2 term).
  const double dt = 0.02;
  const Eigen::VectorXd t = times(50, dt);
  const Eigen::VectorXd x = (3.0 * t.array().square() - t.array() + 2.0).matrix();
  const Eigen::VectorXd truth = (6.0 * t.array() - 1.0).matrix();
  EXPECT_LT((gradient(x, dt, 2) - truth).cwiseAbs().maxCoeff(), 1e-11);
  const Eigen::VectorXd d1 = gradient(x, dt, 1);
  EXPECT_LT((d1 - truth).segment(1, 48).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_NEAR(d1(0) - truth(0), 3.0 * dt, 1e-11);
  EXPECT_NEAR(d1(49) - truth(49), -3.0 * dt, 1e-11);
  const Eigen::MatrixXd cd = central_difference(x, dt);
  EXPECT_LT((cd.col(0) - d1).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Derivative, NonUniformQuadraticIsExact) {
  Eigen::VectorXd t(8);
  t << 0.0, 0.1, 0.15, 0.4, 0.41, 0.7, 0.9, 1.3;
  const Eigen::VectorXd x = (t.array().square() * -2.0 + 5.0 * t.array()).matrix();
  const Eigen::VectorXd truth = (-4.0 * t.array() + 5.0).matrix();
  EXPECT_LT((gradient(x, t, 2) - truth).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::VectorXd bad = t;
  bad(3) = bad(2);
  EXPECT_THROW(static_cast<void>(gradient(x, bad, 1)), InputError);
}

TEST(Integrate, DoubleIntegrationOfConstantAcceleration) {
  // a = 2 m/s²: (8.5)–(8.6) are exact for constant acceleration: v = a t, p = a t²/2.
  const double dt = 0.01;
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(101, 3, 2.0);
  const DoubleIntegral r = double_integrate(a, dt);
  EXPECT_NEAR(r.velocity(100, 1), 2.0 * 1.0, 1e-12);
  EXPECT_NEAR(r.position(100, 2), 0.5 * 2.0 * 1.0, 1e-12);
  EXPECT_EQ(r.position(0, 0), 0.0);
}

TEST(Integrate, TrapezoidOfLineIsExact) {
  const double dt = 0.1;
  const Eigen::VectorXd t = times(11, dt);
  const Eigen::VectorXd x = (4.0 * t.array() + 1.0).matrix();
  // ∫₀¹ (4t + 1) dt = 3 (analytic); the trapezoidal rule is exact for a line.
  EXPECT_NEAR(cumulative_trapezoid(x, dt)(10), 3.0, 1e-13);
  EXPECT_NEAR(trapezoid(x, t), 3.0, 1e-13);
}

TEST(Savgol, PolynomialOfDegreeAtMostOrderIsExact) {
  // A cubic is reproduced exactly by a cubic SG fit, in the interior and at the 'interp' ends,
  // and its first derivative 3t² − 4t + 0.5 likewise.
  const double dt = 0.01;
  const Eigen::VectorXd t = times(300, dt);
  const Eigen::ArrayXd ta = t.array();
  const Eigen::VectorXd x = (ta.cube() - 2.0 * ta.square() + 0.5 * ta + 1.0).matrix();
  SavgolOptions o;
  o.window_length = 101;
  o.polyorder = 3;
  o.delta_s = dt;
  EXPECT_LT((SavitzkyGolay(o).apply(x) - x).cwiseAbs().maxCoeff(), 1e-10);
  o.deriv = 1;
  const Eigen::VectorXd dx = (3.0 * ta.square() - 4.0 * ta + 0.5).matrix();
  EXPECT_LT((SavitzkyGolay(o).apply(x) - dx).cwiseAbs().maxCoeff(), 1e-8);
  // Smoothing coefficients sum to one (a constant passes unchanged).
  o.deriv = 0;
  EXPECT_NEAR(SavitzkyGolay(o).coefficients().sum(), 1.0, 1e-13);
}

TEST(Savgol, BadConfigurationAndShortSignal) {
  SavgolOptions o;
  o.window_length = 10;
  EXPECT_THROW(o.validate(), ConfigError);
  o.window_length = 5;
  o.polyorder = 5;
  EXPECT_THROW(o.validate(), ConfigError);
  o.polyorder = 2;
  EXPECT_THROW(static_cast<void>(SavitzkyGolay(o).apply(Eigen::VectorXd::Zero(4))), InputError);
}

TEST(Welch, SinusoidBandPowerAndDominantFrequency) {
  // x = A sin(2π f0 t) with f0 on the frequency grid (16·fs/256 = 6.25 Hz): the PSD integrates
  // to the signal power A²/2 (analytic), and the peak bin is f0.
  const double fs = 100.0;
  const double amplitude = 1.7;
  const Eigen::VectorXd t = times(6000, 1.0 / fs);
  const Eigen::VectorXd x = (amplitude * (2.0 * kPi * 6.25 * t.array()).sin()).matrix();
  const PowerSpectrum s = welch(x, fs);
  EXPECT_EQ(s.nfft, 256);
  EXPECT_EQ(s.segment_samples, 200);
  EXPECT_EQ(s.overlap_samples, 100);
  EXPECT_EQ(s.segments, 59);
  EXPECT_NEAR(s.f_hz(1), 0.390625, 1e-15);  // thesis: multiples of 0.390625 Hz
  EXPECT_NEAR(band_power(s.f_hz, s.psd, 3.0, 12.0), amplitude * amplitude / 2.0, 1e-3);
  EXPECT_DOUBLE_EQ(dominant_frequency(s.f_hz, s.psd, 3.0, 12.0), 6.25);
}

TEST(Welch, ParsevalWithRectangularWindow) {
  // One segment, rectangular window, nfft = N: Σ P·Δf = mean(x²) (Parseval), for odd and even N.
  for (const Eigen::Index n : {512, 333}) {
    Eigen::VectorXd x = Eigen::VectorXd::Random(n);
    WelchOptions o;
    o.window = WindowType::kRectangular;
    o.segment_samples = n;
    o.nfft = n;
    const PowerSpectrum s = welch(x, 50.0, o);
    EXPECT_EQ(s.segments, 1);
    EXPECT_NEAR(s.psd.sum() * 50.0 / static_cast<double>(n), x.squaredNorm() / n, 1e-12);
  }
}

TEST(Welch, CrossSpectrumOfScaledCopy) {
  // y = 2x: S_xy = 2 S_xx exactly; and csd(x, x) is real and equals welch(x).
  Eigen::VectorXd x = Eigen::VectorXd::Random(3000);
  const CrossSpectrum c = csd(x, 2.0 * x, 100.0);
  const PowerSpectrum p = welch(x, 100.0);
  EXPECT_LT((c.csd.real() - 2.0 * p.psd).cwiseAbs().maxCoeff(), 1e-12 * p.psd.maxCoeff());
  EXPECT_LT(c.csd.imag().cwiseAbs().maxCoeff(), 1e-12 * p.psd.maxCoeff());
}

TEST(Welch, ShortSignalAndBadOptions) {
  EXPECT_THROW(static_cast<void>(welch(Eigen::VectorXd::Zero(199), 100.0)), InputError);
  WelchOptions o;
  o.overlap_fraction = 1.0;
  EXPECT_THROW(o.validate(), ConfigError);
  o = {};
  o.nfft = 128;  // shorter than the 200-sample segment
  EXPECT_THROW(static_cast<void>(welch(Eigen::VectorXd::Zero(1000), 100.0, o)), ConfigError);
  const Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(5, 0.0, 4.0);
  EXPECT_THROW(static_cast<void>(band_power(f, f, 1.2, 1.8)), InputError);
}

TEST(Welch, SymmetricHammingEndsAndPeriodicHann) {
  const Eigen::VectorXd w = make_window(WindowType::kHammingSymmetric, 200);
  EXPECT_NEAR(w(0), 0.08, 1e-15);  // MATLAB hamming(N): 0.54 − 0.46 at both ends
  EXPECT_NEAR(w(199), 0.08, 1e-15);
  const Eigen::VectorXd h = make_window(WindowType::kHannPeriodic, 256);
  EXPECT_NEAR(h(128), 1.0, 1e-15);  // periodic: the peak is at N/2
  EXPECT_NEAR(h(0), 0.0, 1e-15);
}

}  // namespace
}  // namespace mova::signal
