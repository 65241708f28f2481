// The postural tremor of a phone held with no rest (docs/tremor.md, step 9): the band-passed
// displacement chain on a hand-computed sinusoid, and the amplitude and frequency recovered from
// the simulated held phone (sim/held_phone.hpp) against its ground truth, with gaps and without a
// gyroscope.

#include "mova/tremor/postural.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mova/core/error.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/sim/held_phone.hpp"
#include "mova/tremor/analysis.hpp"

namespace mova {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool has_code(const tremor::TremorAnalysis& a, const std::string& code) {
  return std::any_of(a.warnings.begin(), a.warnings.end(),
                     [&](const tremor::TremorWarning& w) { return w.code == code; });
}

sim::SimulatedRecording held_phone(double amplitude_mm, double frequency_hz, std::uint64_t seed,
                                   std::vector<sim::TimeInterval> dropouts = {}) {
  sim::HeldPhoneOptions held;
  held.tremor_amplitude_mm = amplitude_mm;
  held.tremor_frequency_hz = frequency_hz;
  held.seed = seed;
  sim::SimulationOptions so;  // MEMS phone sensor: noise, bias, gain errors
  so.seed = seed + 100;
  so.dropouts = std::move(dropouts);
  return sim::simulate_held_phone(held, so);
}

TEST(TremorDisplacement, RecoversTheDisplacementOfASinusoidalAcceleration) {
  // a = -A w^2 sin(w t) is the second derivative of A sin(w t) (hand computation); 6 Hz lies in
  // the flat part of the band, where the chain's gain is 1 to 0.1 %.
  const double rate = 100.0;
  const double amplitude = 1.5e-3;
  const double w = 2.0 * kPi * 6.0;
  const Eigen::Index n = 3000;
  Eigen::MatrixXd acc(n, 3);
  Eigen::VectorXd truth(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate;
    truth(k) = amplitude * std::sin(w * t);
    // A slow voluntary movement (0.3 Hz, 5 cm) on the second axis must be removed.
    acc.row(k) << -amplitude * w * w * std::sin(w * t),
        -0.05 * std::pow(2.0 * kPi * 0.3, 2) * std::sin(2.0 * kPi * 0.3 * t), 0.0;
  }
  const Eigen::MatrixXd d = tremor::tremor_displacement(acc, rate);
  const Eigen::Index edge = 500;  // the zero-phase filters' transients at the ends, 5 s
  const Eigen::Index m = n - 2 * edge;
  // The trapezoid rule integrates sin(w t) with the gain x / tan x, x = w T / 2 (hand
  // computation of its frequency response), twice: 0.9763 at 6 Hz and 100 Hz.
  const double x = 0.5 * w / rate;
  const double gain = std::pow(x / std::tan(x), 2);
  EXPECT_NEAR(gain, 0.9763, 1e-4);
  const double error =
      (d.col(0).segment(edge, m) - gain * truth.segment(edge, m)).cwiseAbs().maxCoeff();
  EXPECT_LT(error, 0.002 * amplitude);
  EXPECT_LT(d.col(1).segment(edge, m).cwiseAbs().maxCoeff(), 1e-3 * amplitude);
  EXPECT_LT(d.col(2).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(TremorDisplacement, BadInputIsRefused) {
  EXPECT_THROW((void)tremor::tremor_displacement(Eigen::MatrixXd::Zero(20, 3), 100.0), InputError);
  EXPECT_THROW((void)tremor::tremor_displacement(Eigen::MatrixXd::Zero(2000, 3), 20.0),
               ConfigError);
  tremor::PosturalOptions o;
  o.drift_cutoff_hz = 4.0;
  EXPECT_THROW(o.validate(), ConfigError);
}

// The case postural_tremor() exists for: a held phone with no rest gives the spectra, a warning
// that no cycle was found, and the postural amplitude of the true tremor (simulator truth: peak
// amplitude of the sinusoid, its frequency) within 10 % and 0.2 Hz, in every 10 s window and
// overall.
TEST(PosturalTremor, HeldPhoneRecoversTheTrueAmplitudeAndFrequency) {
  struct Case {
    double amplitude_mm, frequency_hz;
    std::uint64_t seed;
  };
  for (const Case c : {Case{1.0, 5.0, 1}, Case{2.5, 8.0, 2}, Case{0.5, 4.2, 3}}) {
    const sim::SimulatedRecording s = held_phone(c.amplitude_mm, c.frequency_hz, c.seed);
    const tremor::TremorAnalysis a = tremor::analyse_tremor(s.recording);
    SCOPED_TRACE(c.amplitude_mm);
    EXPECT_FALSE(a.time_domain);
    EXPECT_TRUE(has_code(a, "no_cycles"));
    EXPECT_EQ(a.spectral.axes.size(), 6u);
    ASSERT_TRUE(a.postural.has_value());
    const tremor::PosturalResult& p = *a.postural;
    EXPECT_EQ(p.windows.size(), 6u);  // 58 s after the 1 s edges: six windows of 9.7 s
    EXPECT_NEAR(1e3 * p.amplitude_m, c.amplitude_mm, 0.1 * c.amplitude_mm);
    EXPECT_NEAR(p.frequency_hz, c.frequency_hz, 0.2);
    // A single direction: the 3-D RMS is the principal axis' RMS, amplitude / sqrt(2).
    EXPECT_NEAR(1e3 * p.rms_3d_m, c.amplitude_mm / std::sqrt(2.0), 0.1 * c.amplitude_mm);
    for (const tremor::PosturalWindow& w : p.windows) {
      EXPECT_NEAR(1e3 * w.amplitude_m, c.amplitude_mm, 0.1 * c.amplitude_mm) << w.t_start_s;
      EXPECT_NEAR(w.frequency_hz, c.frequency_hz, 0.2) << w.t_start_s;
      EXPECT_GE(w.t_end_s - w.t_start_s, 9.0);
    }
  }
}

// A held phone of 700 s (70 000 samples: the analysis filters the orientation in two blocks of
// 65 536 and keeps only the navigation-frame acceleration) gives what postural_tremor() gives on
// the whole estimate_orientation() result; and a recording given away (analyse_tremor(&&),
// which releases its sensor columns once used) gives the same again.
TEST(PosturalTremor, TheOrientationInBlocksAndAGivenAwayRecordingGiveTheWholeResult) {
  sim::HeldPhoneOptions held;
  held.duration_s = 700.0;
  held.tremor_amplitude_mm = 1.0;
  held.tremor_frequency_hz = 6.0;
  held.seed = 7;
  sim::SimulationOptions so;
  so.seed = 107;
  const Recording rec = sim::simulate_held_phone(held, so).recording;
  ASSERT_GT(rec.size(), Eigen::Index{1} << 16);
  const tremor::TremorOptions o;
  const tremor::TremorAnalysis a = tremor::analyse_tremor(rec, o);
  ASSERT_TRUE(a.postural.has_value());
  const orientation::OrientationResult q = orientation::estimate_orientation(rec, o.orientation);
  const tremor::PosturalResult whole = tremor::postural_tremor(
      {tremor::PosturalPart{rec.t_s, rec.imu().acc, q.q_ns}}, a.rate_hz, o.postural);
  ASSERT_EQ(a.postural->windows.size(), whole.windows.size());
  ASSERT_EQ(whole.windows.size(), 70u);            // 698 s after the 1 s edges, windows of ~10 s
  EXPECT_NEAR(1e3 * whole.amplitude_m, 1.0, 0.1);  // the simulator's tremor
  EXPECT_NEAR(a.postural->amplitude_m, whole.amplitude_m, 1e-12 * whole.amplitude_m);
  EXPECT_NEAR(a.postural->rms_3d_m, whole.rms_3d_m, 1e-12 * whole.rms_3d_m);
  EXPECT_EQ(a.postural->frequency_hz, whole.frequency_hz);
  for (std::size_t w = 0; w < whole.windows.size(); ++w) {
    EXPECT_NEAR(a.postural->windows[w].amplitude_m, whole.windows[w].amplitude_m,
                1e-12 * whole.amplitude_m)
        << w;
  }
  Recording given = rec;
  const tremor::TremorAnalysis b = tremor::analyse_tremor(std::move(given), o);
  EXPECT_TRUE(given.imus.empty());  // released once used
  ASSERT_TRUE(b.postural.has_value());
  EXPECT_EQ(b.postural->amplitude_m, a.postural->amplitude_m);
  EXPECT_EQ(b.postural->frequency_hz, a.postural->frequency_hz);
  EXPECT_EQ(b.warnings.size(), a.warnings.size());
}

// PosturalAccumulator overwrites acc_n with the displacement tremor_displacement() gives, and
// refuses a size that does not match the time stamps.
TEST(PosturalTremor, TheAccumulatorWorksInPlaceAndChecksSizes) {
  const Eigen::Index n = 2000;
  Eigen::MatrixXd acc(n, 3);
  Eigen::VectorXd t(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    t(k) = 0.01 * static_cast<double>(k);
    acc.row(k) << std::sin(2.0 * kPi * 5.0 * t(k)), std::cos(2.0 * kPi * 7.0 * t(k)), 0.1;
  }
  const Eigen::MatrixXd expected = tremor::tremor_displacement(acc, 100.0);
  tremor::PosturalAccumulator chain(100.0);
  Eigen::MatrixXd in_place = acc;
  chain.add(t, in_place);
  EXPECT_EQ((in_place - expected).cwiseAbs().maxCoeff(), 0.0);
  const tremor::PosturalResult r = chain.finish();
  EXPECT_EQ(r.windows.size(), 2u);        // 18 s after the 1 s edges: two windows of 9 s
  EXPECT_NEAR(r.frequency_hz, 5.0, 0.1);  // the larger displacement: 1/w^2 favours 5 Hz
  Eigen::MatrixXd short_rows = acc.topRows(10);
  EXPECT_THROW(chain.add(t, short_rows), InputError);
}

TEST(PosturalTremor, NoSpectrumOrWindowSpansAGap) {
  const sim::SimulatedRecording s = held_phone(1.0, 5.0, 4, {{25.0, 28.0}});
  const tremor::TremorAnalysis a = tremor::analyse_tremor(s.recording);
  EXPECT_EQ(a.parts, 2u);
  EXPECT_TRUE(has_code(a, "gaps"));
  ASSERT_TRUE(a.postural.has_value());
  ASSERT_FALSE(a.postural->windows.empty());
  for (const tremor::PosturalWindow& w : a.postural->windows) {
    EXPECT_TRUE(w.t_end_s < 25.0 || w.t_start_s >= 28.0) << w.t_start_s << "-" << w.t_end_s;
    EXPECT_NEAR(1e3 * w.amplitude_m, 1.0, 0.1);
  }
  EXPECT_NEAR(1e3 * a.postural->amplitude_m, 1.0, 0.1);
  EXPECT_NEAR(a.postural->frequency_hz, 5.0, 0.2);
  // Welch's segments of both parts pooled: 2 s segments, 50 % overlap.
  // Welch's segments of both parts pooled, none across the gap: floor((n - 200) / 100) + 1
  // segments of 2 s at 50 % overlap in each part of n samples.
  const Eigen::Index before = (s.recording.t_s.array() < 25.0).count();
  const Eigen::Index after = s.recording.size() - before;
  const tremor::AxisSpectrum& acc_x = a.spectral.axes.front();
  EXPECT_EQ(acc_x.spectrum.segments, (before - 200) / 100 + 1 + (after - 200) / 100 + 1);
  EXPECT_NEAR(acc_x.dominant_frequency_hz, 5.0, 0.4);
}

TEST(PosturalTremor, WithoutGyroscopeOnlyTheSpectraAndWhy) {
  sim::SimulatedRecording s = held_phone(1.0, 5.0, 5);
  s.recording.imu().gyr.resize(0, 3);
  const tremor::TremorAnalysis a = tremor::analyse_tremor(s.recording);
  EXPECT_EQ(a.spectral.axes.size(), 3u);
  EXPECT_TRUE(has_code(a, "no_gyroscope"));
  EXPECT_FALSE(a.postural.has_value());
}

}  // namespace
}  // namespace mova
