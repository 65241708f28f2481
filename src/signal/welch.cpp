#include "mova/signal/welch.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <unsupported/Eigen/FFT>
#include <vector>

#include "checks.hpp"
#include "mova/core/format.hpp"
#include "mova/signal/integrate.hpp"

namespace mova::signal {
namespace {

// Segment lengths, overlap and FFT size resolved from the options and the sampling rate.
struct Plan {
  Eigen::Index length = 0;
  Eigen::Index overlap = 0;
  Eigen::Index nfft = 0;
  Eigen::Index segments = 0;
  Eigen::VectorXd window;
  double scale = 0.0;  // applied to conj(X)·Y of each windowed segment
};

// Segment length, overlap, FFT size, window and scale resolved from the options and the rate.
Plan resolve_plan(double fs_hz, const WelchOptions& o) {
  o.validate();
  if (!(std::isfinite(fs_hz) && fs_hz > 0.0)) {
    throw ConfigError("the sampling rate fs_hz must be finite and > 0, got " +
                      format_number(fs_hz) + ". Fix: pass the rate in Hz");
  }
  Plan p;
  p.length = o.segment_samples > 0 ? o.segment_samples
                                   : static_cast<Eigen::Index>(std::lround(2.0 * fs_hz));
  p.length = std::max<Eigen::Index>(p.length, 1);
  p.overlap =
      static_cast<Eigen::Index>(std::floor(o.overlap_fraction * static_cast<double>(p.length)));
  if (o.nfft > 0) {
    p.nfft = o.nfft;
  } else {
    // MATLAB pwelch: max(256, next power of two >= segment length).
    p.nfft = 256;
    while (p.nfft < p.length) p.nfft *= 2;
  }
  if (p.nfft < p.length) {
    throw ConfigError("Welch nfft (" + std::to_string(p.nfft) +
                      ") must be at least the segment length (" + std::to_string(p.length) +
                      "). Fix: raise nfft or set it to 0 for the default");
  }
  p.window = make_window(o.window, p.length);
  p.scale = o.scaling == SpectralScaling::kDensity ? 1.0 / (fs_hz * p.window.squaredNorm())
                                                   : 1.0 / (p.window.sum() * p.window.sum());
  return p;
}

void require_one_segment(Eigen::Index n, const Plan& p, double fs_hz) {
  if (n < p.length) {
    throw InputError("the signal has " + std::to_string(n) +
                         " samples, shorter than one Welch segment of " + std::to_string(p.length) +
                         " samples (" + format_number(static_cast<double>(p.length) / fs_hz, 6) +
                         " s)",
                     Location{},
                     "record for longer or choose a shorter segment_samples (the frequency "
                     "resolution becomes fs/segment_samples)");
  }
}

Plan make_plan(Eigen::Index n, double fs_hz, const WelchOptions& o) {
  Plan p = resolve_plan(fs_hz, o);
  require_one_segment(n, p, fs_hz);
  p.segments = (n - p.length) / (p.length - p.overlap) + 1;
  return p;
}

// Half spectrum (nfft/2 + 1 bins) of windowed segment s, zero-padded to nfft.
class SegmentTransform {
 public:
  explicit SegmentTransform(const Plan& plan)
      : plan_(plan), buffer_(static_cast<std::size_t>(plan.nfft), 0.0) {
    fft_.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  }

  // Segment s of x (segments of L samples, L − overlap apart).
  const std::vector<std::complex<double>>& operator()(const Eigen::VectorXd& x, Eigen::Index s,
                                                      DetrendType segment_detrend) {
    return (*this)(x.segment(s * (plan_.length - plan_.overlap), plan_.length), segment_detrend);
  }

  // One segment of L samples: detrended (segment_detrend), windowed, zero-padded, transformed.
  const std::vector<std::complex<double>>& operator()(
      const Eigen::Ref<const Eigen::VectorXd>& segment, DetrendType segment_detrend) {
    Eigen::Map<Eigen::VectorXd> head(buffer_.data(), plan_.length);
    if (segment_detrend == DetrendType::kNone) {
      head = segment.cwiseProduct(plan_.window);
    } else {
      head = detrend(segment, segment_detrend).cwiseProduct(plan_.window);
    }
    fft_.fwd(spectrum_, buffer_);
    return spectrum_;
  }

 private:
  const Plan& plan_;
  Eigen::FFT<double> fft_;
  std::vector<double> buffer_;
  std::vector<std::complex<double>> spectrum_;
};

// Doubles every bin but DC and (for even nfft) Nyquist: one-sided from two-sided energy.
template <typename Vec>
void fold_one_sided(Vec& v, Eigen::Index nfft) {
  const Eigen::Index last = nfft % 2 == 0 ? v.size() - 1 : v.size();
  for (Eigen::Index k = 1; k < last; ++k) v(k) *= 2.0;
}

Eigen::VectorXd frequencies(const Plan& p, double fs_hz) {
  const Eigen::Index bins = p.nfft / 2 + 1;
  Eigen::VectorXd f(bins);
  for (Eigen::Index k = 0; k < bins; ++k) {
    f(k) = static_cast<double>(k) * fs_hz / static_cast<double>(p.nfft);
  }
  return f;
}

Eigen::VectorXd prepare(const Eigen::Ref<const Eigen::VectorXd>& x, DetrendType signal_detrend,
                        const std::string& what) {
  require_finite(x, what, detail::kMissingSamplesFix);
  return signal_detrend == DetrendType::kNone ? Eigen::VectorXd(x) : detrend(x, signal_detrend);
}

// Bins with f_lo ≤ f ≤ f_hi: first index and count (f is increasing).
std::pair<Eigen::Index, Eigen::Index> band(const Eigen::Ref<const Eigen::VectorXd>& f_hz,
                                           const Eigen::Ref<const Eigen::VectorXd>& psd,
                                           double f_lo_hz, double f_hi_hz) {
  if (f_hz.size() != psd.size()) {
    throw InputError("there are " + std::to_string(f_hz.size()) + " frequencies but " +
                         std::to_string(psd.size()) + " PSD values",
                     Location{}, "pass the f_hz and psd of the same spectrum");
  }
  if (!(f_lo_hz <= f_hi_hz)) {
    throw ConfigError("the band [" + format_number(f_lo_hz) + ", " + format_number(f_hi_hz) +
                      "] Hz is empty. Fix: give f_lo_hz <= f_hi_hz");
  }
  Eigen::Index first = -1;
  Eigen::Index count = 0;
  for (Eigen::Index k = 0; k < f_hz.size(); ++k) {
    if (f_hz(k) >= f_lo_hz && f_hz(k) <= f_hi_hz) {
      if (first < 0) first = k;
      ++count;
    }
  }
  return {first, count};
}

// The frequency grid and segmentation that a PowerSpectrum or CrossSpectrum reports.
template <typename Spectrum>
void describe_plan(const Plan& p, double fs_hz, Spectrum& out) {
  out.f_hz = frequencies(p, fs_hz);
  out.segments = p.segments;
  out.segment_samples = p.length;
  out.overlap_samples = p.overlap;
  out.nfft = p.nfft;
}

}  // namespace

void WelchOptions::validate() const {
  using mova::detail::require_option;
  require_option(segment_samples >= 0, "Welch segment_samples", ">= 0 (0 = round(2 fs))",
                 static_cast<double>(segment_samples), "pass a positive length");
  require_option(overlap_fraction >= 0.0 && overlap_fraction < 1.0, "Welch overlap_fraction",
                 "in [0, 1)", overlap_fraction, "use e.g. 0.5 for 50 %");
  require_option(nfft >= 0, "Welch nfft", ">= 0 (0 = default)", static_cast<double>(nfft),
                 "pass 0 or a length >= the segment length");
}

Eigen::VectorXd make_window(WindowType type, Eigen::Index length) {
  if (length < 1) {
    throw ConfigError("a window needs at least one sample, got " + std::to_string(length) +
                      ". Fix: pass a positive length");
  }
  Eigen::VectorXd w = Eigen::VectorXd::Ones(length);
  if (type == WindowType::kRectangular || length == 1) return w;
  const bool symmetric =
      type == WindowType::kHammingSymmetric || type == WindowType::kHannSymmetric;
  const double a0 =
      (type == WindowType::kHammingSymmetric || type == WindowType::kHammingPeriodic) ? 0.54 : 0.5;
  const double denominator = static_cast<double>(symmetric ? length - 1 : length);
  for (Eigen::Index k = 0; k < length; ++k) {
    w(k) =
        a0 - (1.0 - a0) * std::cos(2.0 * std::numbers::pi * static_cast<double>(k) / denominator);
  }
  return w;
}

struct WelchAccumulator::Impl {
  Impl(double fs, const WelchOptions& o)
      : fs_hz(fs),
        options(o),
        plan(resolve_plan(fs, o)),
        transform(plan),
        sum(Eigen::VectorXd::Zero(plan.nfft / 2 + 1)) {
    carry.reserve(static_cast<std::size_t>(plan.length));
  }
  double fs_hz;
  WelchOptions options;
  Plan plan;
  SegmentTransform transform;
  std::vector<double> carry;  // samples of the segment under way, fewer than L between calls
  Eigen::VectorXd sum;        // Σ over the finished segments of |X_s(k)|²
  Eigen::Index samples = 0;
};

WelchAccumulator::WelchAccumulator(double fs_hz, const WelchOptions& options) {
  if (options.signal_detrend != DetrendType::kNone) {
    throw ConfigError(
        "a Welch accumulator cannot remove a trend of the whole signal (signal_detrend): the "
        "trend needs every sample. Fix: remove it before adding the samples (LinearTrendFit "
        "gives the line in a first pass) and set signal_detrend to none");
  }
  impl_ = std::make_unique<Impl>(fs_hz, options);
}
WelchAccumulator::~WelchAccumulator() = default;
WelchAccumulator::WelchAccumulator(WelchAccumulator&&) noexcept = default;
WelchAccumulator& WelchAccumulator::operator=(WelchAccumulator&&) noexcept = default;

void WelchAccumulator::add(const Eigen::Ref<const Eigen::VectorXd>& block) {
  Impl& m = *impl_;
  require_finite(block, "the signal for Welch's method", detail::kMissingSamplesFix, std::nullopt,
                 m.samples);
  const auto length = static_cast<std::size_t>(m.plan.length);
  const auto step = static_cast<std::size_t>(m.plan.length - m.plan.overlap);
  for (Eigen::Index k = 0; k < block.size(); ++k) {
    m.carry.push_back(block(k));
    if (m.carry.size() < length) continue;
    const auto& spectrum =
        m.transform(Eigen::Map<const Eigen::VectorXd>(m.carry.data(), m.plan.length),
                    m.options.segment_detrend);
    for (Eigen::Index b = 0; b < m.sum.size(); ++b)
      m.sum(b) += std::norm(spectrum[static_cast<std::size_t>(b)]);
    ++m.plan.segments;
    // The next segment starts `step` samples later: keep its first L − step samples.
    m.carry.erase(m.carry.begin(), m.carry.begin() + static_cast<std::ptrdiff_t>(step));
  }
  m.samples += block.size();
}

void WelchAccumulator::restart() { impl_->carry.clear(); }

Eigen::Index WelchAccumulator::segments() const { return impl_->plan.segments; }
Eigen::Index WelchAccumulator::samples() const { return impl_->samples; }
Eigen::Index WelchAccumulator::segment_samples() const { return impl_->plan.length; }

PowerSpectrum WelchAccumulator::result() const {
  const Impl& m = *impl_;
  if (m.plan.segments == 0) require_one_segment(m.samples, m.plan, m.fs_hz);
  if (m.plan.segments == 0) {
    throw InputError("no contiguous stretch of the signal (" + std::to_string(m.samples) +
                         " samples in all) is as long as one Welch segment of " +
                         std::to_string(m.plan.length) + " samples",
                     Location{},
                     "record for longer between the breaks or choose a shorter "
                     "segment_samples");
  }
  PowerSpectrum out;
  out.psd = m.sum * (m.plan.scale / static_cast<double>(m.plan.segments));
  fold_one_sided(out.psd, m.plan.nfft);
  describe_plan(m.plan, m.fs_hz, out);
  return out;
}

void LinearTrendFit::add(const Eigen::Ref<const Eigen::VectorXd>& block) {
  require_finite(block, "the signal to detrend", detail::kMissingSamplesFix, std::nullopt, n_);
  if (n_ == 0 && block.size() > 0) reference_ = block(0);
  for (Eigen::Index k = 0; k < block.size(); ++k) {
    const double d = block(k) - reference_;
    sum_ += d;
    sum_k_ += static_cast<double>(n_ + k) * d;
  }
  n_ += block.size();
}

double LinearTrendFit::at(Eigen::Index k) const {
  if (type_ == DetrendType::kNone || n_ == 0) return 0.0;
  const auto n = static_cast<double>(n_);
  const double mean_offset = sum_ / n;
  if (type_ == DetrendType::kConstant || n_ == 1) return reference_ + mean_offset;
  // detrend()'s line about the centre u = k − (N−1)/2: slope = Σ u (x − mean) / Σ u², with
  // Σ u (x − mean) = Σ k (x − ref) − (N−1)/2 · Σ (x − ref) and Σ u² = N (N² − 1) / 12.
  const double centre = 0.5 * (n - 1.0);
  const double slope = (sum_k_ - centre * sum_) / (n * (n * n - 1.0) / 12.0);
  return reference_ + mean_offset + slope * (static_cast<double>(k) - centre);
}

PowerSpectrum welch(const Eigen::Ref<const Eigen::VectorXd>& x, double fs_hz,
                    const WelchOptions& options) {
  WelchOptions per_segment = options;
  per_segment.signal_detrend = DetrendType::kNone;
  WelchAccumulator accumulator(fs_hz, per_segment);
  require_one_segment(x.size(), resolve_plan(fs_hz, options), fs_hz);
  accumulator.add(prepare(x, options.signal_detrend, "the signal for Welch's method"));
  return accumulator.result();
}

CrossSpectrum csd(const Eigen::Ref<const Eigen::VectorXd>& x,
                  const Eigen::Ref<const Eigen::VectorXd>& y, double fs_hz,
                  const WelchOptions& options) {
  if (x.size() != y.size()) {
    throw InputError("the two signals have " + std::to_string(x.size()) + " and " +
                         std::to_string(y.size()) + " samples",
                     Location{}, "pass signals sampled at the same instants");
  }
  const Plan p = make_plan(x.size(), fs_hz, options);
  const Eigen::VectorXd xs = prepare(x, options.signal_detrend, "the first signal for the CSD");
  const Eigen::VectorXd ys = prepare(y, options.signal_detrend, "the second signal for the CSD");
  SegmentTransform transform_x(p);
  SegmentTransform transform_y(p);
  Eigen::VectorXcd sum = Eigen::VectorXcd::Zero(p.nfft / 2 + 1);
  for (Eigen::Index s = 0; s < p.segments; ++s) {
    const auto& sx = transform_x(xs, s, options.segment_detrend);
    const auto& sy = transform_y(ys, s, options.segment_detrend);
    // SciPy's convention: S_xy = conj(X) · Y.
    for (Eigen::Index k = 0; k < sum.size(); ++k) {
      const auto i = static_cast<std::size_t>(k);
      sum(k) += std::conj(sx[i]) * sy[i];
    }
  }
  CrossSpectrum out;
  out.csd = sum * (p.scale / static_cast<double>(p.segments));
  fold_one_sided(out.csd, p.nfft);
  describe_plan(p, fs_hz, out);
  return out;
}

double band_power(const Eigen::Ref<const Eigen::VectorXd>& f_hz,
                  const Eigen::Ref<const Eigen::VectorXd>& psd, double f_lo_hz, double f_hi_hz) {
  const auto [first, count] = band(f_hz, psd, f_lo_hz, f_hi_hz);
  if (count < 2) {
    throw InputError("only " + std::to_string(count) + " spectral bin(s) lie in [" +
                         format_number(f_lo_hz) + ", " + format_number(f_hi_hz) + "] Hz",
                     Location{}, "widen the band or raise nfft for a finer frequency grid");
  }
  return trapezoid(psd.segment(first, count), f_hz.segment(first, count));  // thesis (8.1)
}

double dominant_frequency(const Eigen::Ref<const Eigen::VectorXd>& f_hz,
                          const Eigen::Ref<const Eigen::VectorXd>& psd, double f_lo_hz,
                          double f_hi_hz) {
  const auto [first, count] = band(f_hz, psd, f_lo_hz, f_hi_hz);
  if (count < 1) {
    throw InputError("no spectral bin lies in [" + format_number(f_lo_hz) + ", " +
                         format_number(f_hi_hz) + "] Hz",
                     Location{}, "widen the band or raise nfft for a finer frequency grid");
  }
  require_finite(psd.segment(first, count), "the PSD", detail::kMissingSamplesFix);
  Eigen::Index best = 0;
  psd.segment(first, count).maxCoeff(&best);  // thesis (8.2)
  return f_hz(first + best);
}

}  // namespace mova::signal
