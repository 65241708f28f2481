// Welch's method fed in blocks (WelchAccumulator) against SciPy and against the whole-signal
// welch(); the streamed linear trend (LinearTrendFit) against detrend().
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include "mova/core/error.hpp"
#include "mova/signal/detrend.hpp"
#include "mova/signal/welch.hpp"

namespace mova::signal {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFs = 100.0;

// The test signal of the SciPy references below: two tones, a ramp, gravity's offset and a
// chirp-like term, 1234 samples at 100 Hz.
//   n = np.arange(1234); fs = 100.0
//   x = (np.sin(2*np.pi*5*n/fs) + 0.3*np.cos(2*np.pi*11.3*n/fs) + 0.01*n + 9.81
//        + 0.2*np.sin(0.7*n*n/1234.0))
Eigen::VectorXd test_signal() {
  Eigen::VectorXd x(1234);
  for (Eigen::Index k = 0; k < x.size(); ++k) {
    const auto n = static_cast<double>(k);
    x(k) = std::sin(2 * kPi * 5 * n / kFs) + 0.3 * std::cos(2 * kPi * 11.3 * n / kFs) + 0.01 * n +
           9.81 + 0.2 * std::sin(0.7 * n * n / 1234.0);
  }
  return x;
}

struct Reference {
  Eigen::Index bin;
  double f_hz;
  double psd;
};

// SciPy 1.10.1:
//   xd = scipy.signal.detrend(x, type='linear')
//   f, p = scipy.signal.welch(xd, fs, window=scipy.signal.get_window('hamming', 200,
//          fftbins=False), nperseg=200, noverlap=100, nfft=256, detrend=False)
constexpr std::array<Reference, 5> kThesisReference{{{0, 0.0, 0.0001518294140610965},
                                                     {1, 0.390625, 0.00033867182076086853},
                                                     {13, 5.078125, 0.7089027008678443},
                                                     {51, 19.921875, 0.00120018490191392},
                                                     {128, 50.0, 8.974036541145599e-08}}};
// SciPy 1.10.1:
//   f, p = scipy.signal.welch(x, fs, window='hann', nperseg=64, noverlap=19, nfft=256,
//          detrend='linear')
constexpr std::array<Reference, 5> kSegmentDetrendReference{{{0, 0.0, 0.0011472618129115568},
                                                             {1, 0.390625, 0.0024087764578895926},
                                                             {13, 5.078125, 0.2145792545867849},
                                                             {51, 19.921875, 0.0009091681016584452},
                                                             {128, 50.0, 4.615074957479319e-12}}};

WelchOptions thesis_options() {  // MATLAB pwelch's defaults on a linearly detrended signal
  WelchOptions o;
  o.signal_detrend = DetrendType::kLinear;
  return o;
}

WelchOptions segment_detrend_options() {
  WelchOptions o;
  o.window = WindowType::kHannPeriodic;
  o.segment_samples = 64;
  o.overlap_fraction = 0.3;  // floor(0.3 * 64) = 19
  o.nfft = 256;
  o.segment_detrend = DetrendType::kLinear;
  return o;
}

// The accumulator fed with x in blocks of `block` samples (the last block shorter).
PowerSpectrum streamed(const Eigen::VectorXd& x, Eigen::Index block, const WelchOptions& o) {
  WelchAccumulator accumulator(kFs, o);
  for (Eigen::Index k = 0; k < x.size(); k += block) {
    accumulator.add(x.segment(k, std::min(block, x.size() - k)));
  }
  return accumulator.result();
}

void expect_reference(const PowerSpectrum& s, const std::array<Reference, 5>& reference) {
  ASSERT_EQ(s.psd.size(), 129);
  // Within 1e-12 of the peak (bin 13, the 5 Hz tone): SciPy's FFT rounds differently, which
  // shows as 3e-11 relative in the bins 10 decades below it.
  double peak = 0.0;
  for (const Reference& r : reference) peak = std::max(peak, r.psd);
  for (const Reference& r : reference) {
    EXPECT_DOUBLE_EQ(s.f_hz(r.bin), r.f_hz);
    EXPECT_NEAR(s.psd(r.bin), r.psd, 1e-12 * peak) << "bin " << r.bin;
  }
}

TEST(WelchAccumulator, BlocksOfAnyLengthEqualScipyAndTheWholeSignalWelch) {
  const Eigen::VectorXd x = test_signal();
  // The thesis' settings: the whole signal's line removed first, then segments of 2 s.
  const Eigen::VectorXd detrended = detrend(x, DetrendType::kLinear);
  WelchOptions per_segment = thesis_options();
  per_segment.signal_detrend = DetrendType::kNone;
  const PowerSpectrum whole = welch(x, kFs, thesis_options());
  expect_reference(whole, kThesisReference);
  EXPECT_EQ(whole.segments, 11);  // (1234 - 200) / 100 + 1
  for (const Eigen::Index block :
       {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{1000}, x.size()}) {
    const PowerSpectrum s = streamed(detrended, block, per_segment);
    expect_reference(s, kThesisReference);
    EXPECT_EQ(s.segments, whole.segments);
    // The same arithmetic in the same order: equal to the last bit.
    for (Eigen::Index k = 0; k < s.psd.size(); ++k) {
      EXPECT_EQ(s.psd(k), whole.psd(k)) << "block " << block << ", bin " << k;
    }
  }
  // Per-segment linear detrend, Hann, an overlap that does not divide the segment.
  const PowerSpectrum whole_segments = welch(x, kFs, segment_detrend_options());
  expect_reference(whole_segments, kSegmentDetrendReference);
  for (const Eigen::Index block :
       {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{1000}, x.size()}) {
    const PowerSpectrum s = streamed(x, block, segment_detrend_options());
    expect_reference(s, kSegmentDetrendReference);
    EXPECT_EQ(s.segments, whole_segments.segments);
    for (Eigen::Index k = 0; k < s.psd.size(); ++k) EXPECT_EQ(s.psd(k), whole_segments.psd(k));
  }
}

TEST(WelchAccumulator, RestartKeepsSegmentsOffTheBreak) {
  // Two pieces with a break: the segments of each piece, none across the break, averaged
  // together; equal to the two pieces' welch() weighted by their segment counts.
  const Eigen::VectorXd x = test_signal();
  const Eigen::VectorXd a = x.head(650);
  const Eigen::VectorXd b = x.tail(584);
  WelchAccumulator accumulator(kFs);
  accumulator.add(a);
  accumulator.restart();
  accumulator.add(b);
  const PowerSpectrum s = accumulator.result();
  const PowerSpectrum pa = welch(a, kFs);
  const PowerSpectrum pb = welch(b, kFs);
  ASSERT_EQ(s.segments, pa.segments + pb.segments);  // 5 + 4, not 11
  EXPECT_EQ(s.segments, 9);
  const Eigen::VectorXd pooled =
      (static_cast<double>(pa.segments) * pa.psd + static_cast<double>(pb.segments) * pb.psd) /
      static_cast<double>(s.segments);
  for (Eigen::Index k = 0; k < s.psd.size(); ++k) {
    EXPECT_NEAR(s.psd(k), pooled(k), 1e-13 * pooled.maxCoeff());
  }
}

TEST(WelchAccumulator, RefusesTooShortNonFiniteAndWholeSignalTrend) {
  WelchAccumulator accumulator(kFs);
  accumulator.add(Eigen::VectorXd::Zero(199));
  EXPECT_EQ(accumulator.segments(), 0);
  EXPECT_THROW(static_cast<void>(accumulator.result()), InputError);
  Eigen::VectorXd bad = Eigen::VectorXd::Zero(10);
  bad(3) = std::nan("");
  try {
    accumulator.add(bad);
    ADD_FAILURE() << "a NaN was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().sample,
              std::optional<std::int64_t>{202});  // counted from the first sample added
  }
  EXPECT_THROW(WelchAccumulator(kFs, thesis_options()), ConfigError);
  EXPECT_THROW(WelchAccumulator(-1.0), ConfigError);
}

TEST(LinearTrendFit, StreamedLineEqualsDetrendToRounding) {
  // detrend() removes the least-squares line; the line fitted from running sums about the
  // first sample leaves the same residual to rounding, whatever the blocks.
  const Eigen::VectorXd x = test_signal();
  const Eigen::VectorXd expected = detrend(x, DetrendType::kLinear);
  for (const Eigen::Index block : {Eigen::Index{1}, Eigen::Index{7}, Eigen::Index{1000}}) {
    LinearTrendFit fit;
    for (Eigen::Index k = 0; k < x.size(); k += block) {
      fit.add(x.segment(k, std::min(block, x.size() - k)));
    }
    ASSERT_EQ(fit.samples(), x.size());
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      EXPECT_NEAR(x(k) - fit.at(k), expected(k), 1e-12) << "sample " << k;
    }
  }
  LinearTrendFit mean_only(DetrendType::kConstant);
  mean_only.add(x);
  EXPECT_NEAR(mean_only.at(17), x.mean(), 1e-12);
}

}  // namespace
}  // namespace mova::signal
