#include "mova/tremor/frequency.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "mova/core/error.hpp"

namespace mova::tremor {
namespace {

constexpr double kFs = 100.0;  // the thesis' sensor rate
constexpr double kA = 2e-3;    // [m] semi-major axis of the elliptic tremor
constexpr double kB = 0.8e-3;  // [m] semi-minor axis

struct Track {
  Eigen::MatrixXd p;
  Eigen::VectorXd t;
};

/// Elliptic tremor p = [A cos φ(t), B sin φ(t)] at fs, with white noise of `noise_m` per axis.
/// Its curvature peaks at the two ends of the major axis, twice per revolution.
Track ellipse(const std::function<double(double)>& phase, double duration_s, double noise_m,
              std::uint64_t seed, double t0 = 0.0, double fs = kFs) {
  const auto n = static_cast<Eigen::Index>(std::llround(duration_s * fs));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, noise_m);
  Track tr{Eigen::MatrixXd(n, 2), Eigen::VectorXd(n)};
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / fs;
    tr.t[k] = t0 + t;
    tr.p(k, 0) = kA * std::cos(phase(t)) + (noise_m > 0.0 ? normal(rng) : 0.0);
    tr.p(k, 1) = kB * std::sin(phase(t)) + (noise_m > 0.0 ? normal(rng) : 0.0);
  }
  return tr;
}

std::function<double(double)> constant(double f_hz) {
  return [f_hz](double t) { return 2.0 * M_PI * f_hz * t; };
}

FrequencyResult run(const std::vector<Track>& tracks, const FrequencyOptions& o = {}) {
  std::vector<Eigen::MatrixXd> p;
  std::vector<Eigen::VectorXd> t;
  for (const auto& tr : tracks) {
    p.push_back(tr.p);
    t.push_back(tr.t);
  }
  return estimate_tremor_frequency(p, t, o);
}

TEST(CurvatureOfTrajectory, CircleAndEllipseExactInTheInterior) {
  // Central differences scale a sinusoid of angular step ωT by sinc-like factors s (first
  // derivative) and s² (second); in (8.15) they cancel for a circle and an ellipse, so the
  // interior curvature equals the analytic one to rounding: 1/R for a circle, A/B² at the ends
  // of the major axis and B/A² at the ends of the minor axis.
  const Track circle = [] {
    Track tr{Eigen::MatrixXd(200, 2), Eigen::VectorXd(200)};
    for (Eigen::Index k = 0; k < 200; ++k) {
      tr.t[k] = static_cast<double>(k) / kFs;
      tr.p.row(k) << 3e-3 * std::cos(2 * M_PI * 5.0 * tr.t[k]),
          3e-3 * std::sin(2 * M_PI * 5.0 * tr.t[k]);
    }
    return tr;
  }();
  const Eigen::VectorXd kc = curvature(circle.p, circle.t);
  EXPECT_NEAR(kc.segment(2, 196).maxCoeff(), 1.0 / 3e-3, 1e-9 / 3e-3);
  EXPECT_NEAR(kc.segment(2, 196).minCoeff(), 1.0 / 3e-3, 1e-9 / 3e-3);

  // 5 Hz at 100 Hz: φ = 0 at k = 0, 20, 40, … (major axis), φ = π/2 at k = 5, 25, …
  const Track e = ellipse(constant(5.0), 2.0, 0.0, 1);
  const Eigen::VectorXd ke = curvature(e.p, e.t);
  EXPECT_NEAR(ke[20], kA / (kB * kB), 1e-9 * kA / (kB * kB));
  EXPECT_NEAR(ke[30], kA / (kB * kB), 1e-9 * kA / (kB * kB));
  EXPECT_NEAR(ke[25], kB / (kA * kA), 1e-9 * kB / (kA * kA));
}

TEST(CurvatureOfTrajectory, LocalMaximaInWindows) {
  Eigen::VectorXd v(11);
  v << 0, 5, 1, 2, 3, 9, 3, 3, 3, 1, 0;
  // l = 1: maxima at 1 (5 > 0, 1), 5 (9); the plateau 3,3,3 at 6–8 is not a maximum (6 is
  // not larger than its left neighbour 9). l = 4: only 5 (k = 1 lacks a full window).
  EXPECT_EQ(local_maxima(v, 1), (std::vector<Eigen::Index>{1, 5}));
  EXPECT_EQ(local_maxima(v, 4), (std::vector<Eigen::Index>{5}));
  Eigen::VectorXd plateau(5);
  plateau << 0, 2, 2, 0, 0;
  EXPECT_EQ(local_maxima(plateau, 1), (std::vector<Eigen::Index>{1}));  // first of a tie
  EXPECT_THROW((void)local_maxima(v, 0), ConfigError);
}

TEST(TremorFrequency, DefaultHalfWindowFollowsTheThesisRule) {
  // (8.16): the largest integer l < fs/24.
  EXPECT_EQ(default_half_window(100.0), 4);  // 4.17 → 4, the thesis' l at 100 Hz
  EXPECT_EQ(default_half_window(120.0), 4);  // fs/24 = 5 exactly is excluded
  EXPECT_EQ(default_half_window(200.0), 8);
  EXPECT_EQ(default_half_window(50.0), 2);
  EXPECT_EQ(default_half_window(25.0), 1);
  EXPECT_THROW((void)default_half_window(24.0), InputError);
  const FrequencyResult r = run({ellipse(constant(6.0), 3.0, 0.0, 1)});
  EXPECT_EQ(r.half_window_samples.front(), 4);
}

TEST(TremorFrequency, EllipseAtKnownFrequencyWithNoise) {
  // 10 s elliptic tremor with 10 µm of noise per axis (0.5 % of the 2 mm amplitude).
  for (const double f : {4.0, 5.5, 7.0, 8.0}) {
    const Track tr = ellipse(constant(f), 10.0, 10e-6, 3);
    const FrequencyResult thesis = run({tr});
    // Two turning points per revolution: 2·f·10 s extreme points (± the ends).
    EXPECT_NEAR(static_cast<double>(thesis.extremum_times_s[0].size()), 20.0 * f, 2.0) << f;
    // τ on the sample grid (thesis): single estimates are quantised, the mean is not biased.
    EXPECT_NEAR(thesis.mean_hz, f, 0.1) << f;
    FrequencyOptions refined;
    refined.refine_peak_times = true;
    const FrequencyResult r = run({tr}, refined);
    EXPECT_NEAR(r.mean_hz, f, 0.1) << f;
    EXPECT_NEAR(r.median_hz, f, 0.1) << f;
    // The histogram bin [f − 0.25, f + 0.25) holds most estimates; all are in 0–20 Hz.
    EXPECT_EQ(r.estimates_outside_histogram, 0);
    EXPECT_NEAR(r.histogram_probability.sum(), 1.0, 1e-12);
    const auto bin = static_cast<Eigen::Index>(std::floor(f / 0.25));
    EXPECT_GT(r.histogram_probability.segment(bin - 1, 2).sum(), 0.8) << f;
    std::printf("f = %.1f Hz: thesis mean %.4f median %.4f, refined mean %.4f median %.4f\n", f,
                thesis.mean_hz, thesis.median_hz, r.mean_hz, r.median_hz);
  }
}

TEST(TremorFrequency, DriftingFrequencyIsTracked) {
  // Linear chirp 4 → 8 Hz over 10 s: φ = 2π(4t + 0.2t²), f(t) = 4 + 0.4t. Each estimate spans
  // one period and is compared with f at the middle of its span.
  const Track tr =
      ellipse([](double t) { return 2.0 * M_PI * (4.0 * t + 0.2 * t * t); }, 10.0, 10e-6, 4);
  FrequencyOptions refined;
  refined.refine_peak_times = true;
  const FrequencyResult r = run({tr}, refined);
  ASSERT_GT(r.frequencies_hz.size(), 100);
  double worst = 0.0;
  double sum_sq = 0.0;
  for (Eigen::Index k = 0; k < r.frequencies_hz.size(); ++k) {
    const double truth = 4.0 + 0.4 * r.frequency_times_s[k];
    worst = std::max(worst, std::abs(r.frequencies_hz[k] - truth));
    sum_sq += std::pow(r.frequencies_hz[k] - truth, 2);
  }
  const double rms = std::sqrt(sum_sq / static_cast<double>(r.frequencies_hz.size()));
  EXPECT_LT(rms, 0.1);
  EXPECT_LT(worst, 0.4);
  // The first estimates are near 4 Hz, the last near 8 Hz.
  EXPECT_NEAR(r.frequencies_hz.head(5).mean(), 4.1, 0.2);
  EXPECT_NEAR(r.frequencies_hz.tail(5).mean(), 7.9, 0.2);
  std::printf("chirp 4→8 Hz: %lld estimates, rms error %.4f Hz, worst %.4f Hz\n",
              static_cast<long long>(r.frequencies_hz.size()), rms, worst);
}

TEST(TremorFrequency, FrequenciesAreFormedWithinCyclesOnly) {
  // Cycle A at 5 Hz for 3 s, cycle B at 7 Hz for 3 s right after it. No estimate may span
  // the boundary (it would lie between the two); the count is (L_A − 2) + (L_B − 2).
  FrequencyOptions refined;
  refined.refine_peak_times = true;
  const FrequencyResult r =
      run({ellipse(constant(5.0), 3.0, 0.0, 1), ellipse(constant(7.0), 3.0, 0.0, 2, 3.0)}, refined);
  const auto la = r.extremum_times_s[0].size();
  const auto lb = r.extremum_times_s[1].size();
  ASSERT_EQ(r.frequencies_hz.size(), (la - 2) + (lb - 2));
  // Each estimate lies within one period of its own cycle (a span across the boundary would
  // end in the other) and near that cycle's frequency; single refined estimates of this
  // noiseless, sharply peaked curvature alternate by ±0.12 Hz at 7 Hz (parabolic vertex
  // bias), their means are within 0.05 Hz.
  double sum_a = 0.0;
  double sum_b = 0.0;
  for (Eigen::Index k = 0; k < r.frequencies_hz.size(); ++k) {
    const bool in_a = k < la - 2;
    EXPECT_NEAR(r.frequencies_hz[k], in_a ? 5.0 : 7.0, 0.2) << k;
    EXPECT_EQ(r.frequency_times_s[k] < 3.0, in_a) << k;
    (in_a ? sum_a : sum_b) += r.frequencies_hz[k];
  }
  EXPECT_NEAR(sum_a / static_cast<double>(la - 2), 5.0, 0.05);
  EXPECT_NEAR(sum_b / static_cast<double>(lb - 2), 7.0, 0.05);
}

TEST(TremorFrequency, ChoiceOfHalfWindow) {
  // A 12 Hz ellipse at 100 Hz: consecutive maxima of a strict 2l+1 window are ≥ l+1 samples
  // apart, so f̂ ≤ fs/(2(l+1)): 10 Hz for the default l = 4, which therefore cannot report
  // 12 Hz; l = 3 (bound 12.5 Hz) recovers it.
  const Track fast = ellipse(constant(12.0), 5.0, 0.0, 1);
  const FrequencyResult l4 = run({fast});
  EXPECT_LE(l4.frequencies_hz.maxCoeff(), 10.0 + 1e-9);
  EXPECT_LT(l4.mean_hz, 10.5);  // measured 2.0 Hz: the window skips peaks (aliasing)
  FrequencyOptions o;
  o.half_window_samples = 3;
  o.refine_peak_times = true;
  const FrequencyResult l3 = run({fast}, o);
  EXPECT_NEAR(l3.mean_hz, 12.0, 0.1);
  EXPECT_TRUE(l3.warnings.empty());  // 3 < 100/24

  // With noise, too small a window finds spurious maxima of the noisy curvature: l = 1 on a
  // 4 Hz tremor with 20 µm noise reports far more than 4 Hz, l = 4 does not.
  const Track noisy = ellipse(constant(4.0), 10.0, 20e-6, 9);
  const FrequencyResult good = run({noisy});
  o.half_window_samples = 1;
  o.refine_peak_times = false;
  const FrequencyResult bad = run({noisy}, o);
  EXPECT_NEAR(good.mean_hz, 4.0, 0.1);
  EXPECT_GT(bad.mean_hz, 6.0);
  std::printf(
      "l = 4: %.3f Hz, l = 1: %.3f Hz on a noisy 4 Hz ellipse; 12 Hz: l = 4 mean "
      "%.3f, l = 3 mean %.3f\n",
      good.mean_hz, bad.mean_hz, l4.mean_hz, l3.mean_hz);
  // l at or above fs/24 is allowed but flagged.
  o.half_window_samples = 5;
  EXPECT_FALSE(run({noisy}, o).warnings.empty());
}

TEST(TremorFrequencyBadInput, ClearErrors) {
  const Track good = ellipse(constant(6.0), 2.0, 0.0, 1);
  EXPECT_THROW((void)estimate_tremor_frequency({}, {}), InputError);
  EXPECT_THROW((void)estimate_tremor_frequency({good.p}, {}), InputError);
  EXPECT_THROW((void)estimate_tremor_frequency({Eigen::MatrixXd(good.p.rows(), 3)}, {good.t}),
               InputError);
  EXPECT_THROW((void)estimate_tremor_frequency({good.p.topRows(2)}, {good.t.head(2)}), InputError);
  EXPECT_THROW((void)estimate_tremor_frequency({good.p}, {good.t.head(10)}), InputError);
  Track nan = good;
  nan.p(7, 1) = std::numeric_limits<double>::quiet_NaN();
  try {
    (void)run({good, nan});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cycle 1"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().sample, 7);
  }
  Track repeated = good;
  repeated.t[5] = repeated.t[4];
  EXPECT_THROW((void)run({repeated}), InputError);
  // 20 Hz sampling: no l ≥ 1 with l < fs/24.
  EXPECT_THROW((void)run({ellipse(constant(3.0), 5.0, 0.0, 1, 0.0, 20.0)}), InputError);
  FrequencyOptions o;
  o.half_window_samples = -1;
  EXPECT_THROW(o.validate(), ConfigError);
  o = FrequencyOptions{};
  o.histogram_bin_hz = 0.0;
  EXPECT_THROW((void)run({good}, o), ConfigError);
  o = FrequencyOptions{};
  o.histogram_max_hz = 0.1;
  EXPECT_THROW(o.validate(), ConfigError);
  // Too short for three maxima: no estimate, NaN mean, a warning (an outcome, not an error).
  const FrequencyResult short_cycle = run({ellipse(constant(6.0), 0.12, 0.0, 1)});
  EXPECT_EQ(short_cycle.frequencies_hz.size(), 0);
  EXPECT_TRUE(std::isnan(short_cycle.mean_hz));
  EXPECT_FALSE(short_cycle.warnings.empty());
}

}  // namespace
}  // namespace mova::tremor
