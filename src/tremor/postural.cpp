#include "mova/tremor/postural.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "mova/signal/butterworth.hpp"
#include "mova/signal/detrend.hpp"
#include "mova/signal/integrate.hpp"
#include "mova/signal/welch.hpp"

namespace mova::tremor {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f s", s);
  return buf;
}

void require_order(int order, const char* name) {
  mova::detail::require_option(order >= 1 && order <= 10, std::string("PosturalOptions::") + name,
                               "in [1, 10]", order, "use the default (PosturalOptions{})");
}

void require_positive(double value, const char* name) {
  mova::detail::require_positive(value, std::string("PosturalOptions::") + name,
                                 "use the default (PosturalOptions{})");
}

// One integration step of the chain, on one axis: cumulative trapezoid from 0, linear detrend,
// drift high-pass (the integral of a band-limited signal drifts by its unknown initial value
// and by whatever noise is left below the band).
Eigen::VectorXd integrate_without_drift(const Eigen::VectorXd& x, double rate_hz,
                                        const signal::Sos& drift) {
  const Eigen::VectorXd integral = signal::cumulative_trapezoid(x, 1.0 / rate_hz);
  return signal::sosfiltfilt(drift, signal::detrend(integral, signal::DetrendType::kLinear));
}

// The largest eigenvalue of the covariance of the rows of x (N×3), and its eigenvector.
double principal_variance(const Eigen::MatrixXd& x, Eigen::Vector3d* axis = nullptr) {
  const Eigen::MatrixXd centred = x.rowwise() - x.colwise().mean();
  const Eigen::Matrix3d covariance = centred.transpose() * centred / static_cast<double>(x.rows());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  if (axis != nullptr) *axis = eig.eigenvectors().col(2);  // eigenvalues ascending
  return std::max(0.0, eig.eigenvalues()(2));
}

// The amplitude gain of the cumulative trapezoid at frequency f, applied twice: for
// x = π f / fs the trapezoid rule integrates a sinusoid with gain (x / tan x) relative to the
// exact integral (4.2 % low at 8 Hz and 100 Hz after two integrations).
double trapezoid_gain_twice(double f_hz, double rate_hz) {
  const double x = 3.14159265358979323846 * f_hz / rate_hz;
  const double g = x / std::tan(x);
  return g * g;
}

// Amplitude, 3-D RMS, frequency and summed periodogram of one window.
struct WindowSpectrum {
  PosturalWindow window;
  signal::PowerSpectrum spectrum;  ///< trace of the spectral matrix: Σ of the three axes' PSDs
};

WindowSpectrum analyse_window(const Eigen::MatrixXd& d, const Eigen::VectorXd& t, double rate_hz,
                              Eigen::Index nfft, const PosturalOptions& o) {
  WindowSpectrum out;
  PosturalWindow& w = out.window;
  const Eigen::Index n = d.rows();
  w.t_start_s = t(0);
  w.t_end_s = t(n - 1);
  w.samples = n;
  (void)principal_variance(d, &w.axis_n);
  // The principal axis is found in sub-windows of axis_window_s: the estimated navigation
  // frame turns slowly about the vertical (heading drift with the gyroscope bias, a few °/s
  // for a phone), which would spread one sinusoid over several axes of a 10 s window.
  const auto sub_target = std::max<Eigen::Index>(2, std::lround(o.axis_window_s * rate_hz));
  const Eigen::Index subs = std::max<Eigen::Index>(
      1, std::lround(static_cast<double>(n) / static_cast<double>(sub_target)));
  double principal = 0.0;
  for (Eigen::Index k = 0; k < subs; ++k) {
    const Eigen::Index b = k * n / subs;
    const Eigen::Index e = (k + 1) * n / subs;
    principal += static_cast<double>(e - b) * principal_variance(d.middleRows(b, e - b));
  }
  const Eigen::MatrixXd centred = d.rowwise() - d.colwise().mean();
  const double total_variance = centred.squaredNorm() / static_cast<double>(n);
  signal::WelchOptions periodogram;
  periodogram.window = signal::WindowType::kHannSymmetric;
  periodogram.segment_samples = n;
  periodogram.overlap_fraction = 0.0;
  periodogram.nfft = nfft;  // zero-padded: the peak to a small fraction of 1/window
  periodogram.segment_detrend = signal::DetrendType::kConstant;
  periodogram.signal_detrend = signal::DetrendType::kNone;
  periodogram.scaling = signal::SpectralScaling::kDensity;
  // The trace of the spectral matrix does not depend on the frame's rotation.
  for (int axis = 0; axis < 3; ++axis) {
    signal::PowerSpectrum p = signal::welch(centred.col(axis), rate_hz, periodogram);
    if (axis == 0) {
      out.spectrum = std::move(p);
    } else {
      out.spectrum.psd += p.psd;
    }
  }
  w.frequency_hz = total_variance > 0.0
                       ? signal::dominant_frequency(out.spectrum.f_hz, out.spectrum.psd,
                                                    o.band_low_hz, o.band_high_hz)
                       : kNaN;
  const double gain =
      std::isfinite(w.frequency_hz) ? trapezoid_gain_twice(w.frequency_hz, rate_hz) : 1.0;
  w.amplitude_m = std::sqrt(2.0 * principal / static_cast<double>(n)) / gain;
  w.rms_3d_m = std::sqrt(total_variance) / gain;
  return out;
}

}  // namespace

void PosturalOptions::validate() const {
  require_positive(band_low_hz, "band_low_hz");
  mova::detail::require_option(std::isfinite(band_high_hz) && band_high_hz > band_low_hz,
                               "PosturalOptions::band_high_hz", "finite and > band_low_hz",
                               band_high_hz, "use e.g. 12 Hz");
  require_order(band_order, "band_order");
  require_positive(drift_cutoff_hz, "drift_cutoff_hz");
  mova::detail::require_option(
      drift_cutoff_hz < band_low_hz, "PosturalOptions::drift_cutoff_hz",
      "below band_low_hz: the drift high-pass must not cut into the tremor "
      "band",
      drift_cutoff_hz, "use e.g. 1 Hz");
  require_order(drift_order, "drift_order");
  require_positive(window_s, "window_s");
  mova::detail::require_non_negative(edge_s, "PosturalOptions::edge_s", "use e.g. 1 s");
  require_positive(min_window_s, "min_window_s");
  require_positive(axis_window_s, "axis_window_s");
  require_positive(gravity_m_s2, "gravity_m_s2");
}

namespace {

// tremor_displacement() on acc_n itself: each column is replaced by its displacement once it is
// computed (the arithmetic of the copy, without a second N×3 matrix).
void displacement_in_place(Eigen::MatrixXd& acc_n, double rate_hz, const PosturalOptions& options) {
  options.validate();
  if (!(std::isfinite(rate_hz) && rate_hz > 2.0 * options.band_high_hz)) {
    throw ConfigError("the postural tremor band ends at " + format_number(options.band_high_hz) +
                      " Hz, not below the Nyquist frequency of " + format_number(0.5 * rate_hz) +
                      " Hz. Fix: lower the band's upper edge or record faster");
  }
  require_finite(acc_n, "the navigation-frame acceleration",
                 "remove or interpolate the bad samples first", "acc_");
  signal::Sos band(2 * ((options.band_order + 1) / 2), 6);
  const signal::Sos high = signal::butterworth(options.band_order, options.band_low_hz, rate_hz,
                                               /*highpass=*/true);
  const signal::Sos low = signal::butterworth(options.band_order, options.band_high_hz, rate_hz);
  band << high, low;
  const signal::Sos drift =
      signal::butterworth(options.drift_order, options.drift_cutoff_hz, rate_hz, true);
  const Eigen::Index needed =
      std::max(signal::sosfiltfilt_padlen(band), signal::sosfiltfilt_padlen(drift)) + 1;
  if (acc_n.rows() < needed) {
    throw InputError("a contiguous part of " + std::to_string(acc_n.rows()) +
                         " samples is too short for the tremor band-pass (it needs " +
                         std::to_string(needed) + ")",
                     Location{}, "record the phone held for several seconds without a gap");
  }
  // Axis by axis (each filter works on one column at a time anyway), so that a long part
  // holds one axis's intermediate signals, not three.
  for (Eigen::Index c = 0; c < acc_n.cols(); ++c) {
    const Eigen::VectorXd banded =
        signal::sosfiltfilt(band, signal::detrend(acc_n.col(c), signal::DetrendType::kLinear));
    const Eigen::VectorXd velocity = integrate_without_drift(banded, rate_hz, drift);
    acc_n.col(c) = integrate_without_drift(velocity, rate_hz, drift);
  }
}

}  // namespace

Eigen::MatrixXd tremor_displacement(const Eigen::Ref<const Eigen::MatrixXd>& acc_n, double rate_hz,
                                    const PosturalOptions& options) {
  Eigen::MatrixXd displacement = acc_n;
  displacement_in_place(displacement, rate_hz, options);
  return displacement;
}

Eigen::Vector3d navigation_acceleration(const Eigen::Ref<const Eigen::Vector4d>& q_ns,
                                        const Eigen::Ref<const Eigen::Vector3d>& acc_s,
                                        double gravity_m_s2) {
  const Eigen::Quaterniond q(q_ns(0), q_ns(1), q_ns(2), q_ns(3));
  return q.normalized() * Eigen::Vector3d(acc_s) - Eigen::Vector3d(0.0, 0.0, gravity_m_s2);
}

PosturalAccumulator::PosturalAccumulator(double rate_hz, const PosturalOptions& options)
    : rate_hz_(rate_hz), options_(options) {
  options_.validate();
  result_.band_low_hz = options_.band_low_hz;
  result_.band_high_hz = options_.band_high_hz;
  result_.window_s = options_.window_s;
  edge_ = static_cast<Eigen::Index>(std::lround(options_.edge_s * rate_hz_));
  min_window_ = static_cast<Eigen::Index>(std::ceil(options_.min_window_s * rate_hz_));
  target_ = std::max<Eigen::Index>(1, std::lround(options_.window_s * rate_hz_));
  // One FFT length for every window (so that their periodograms add up): at least 8 times the
  // longest window (equal windows of a part are shorter than 1.5 target).
  nfft_ = 256;
  while (nfft_ < 8 * (target_ + target_ / 2 + 1)) nfft_ *= 2;
}

bool PosturalAccumulator::long_enough(const Eigen::Ref<const Eigen::VectorXd>& t_s) {
  const Eigen::Index n = t_s.size();
  if (n == 0) return false;
  if (n - 2 * edge_ >= min_window_) return true;
  result_.warnings.push_back("the part " + seconds(t_s(0)) + "-" + seconds(t_s(n - 1)) +
                             " is too short for a postural window (" +
                             seconds(options_.min_window_s + 2.0 * options_.edge_s) +
                             " needed): left out");
  return false;
}

void PosturalAccumulator::add(const Eigen::Ref<const Eigen::VectorXd>& t_s,
                              Eigen::MatrixXd& acc_n) {
  const Eigen::Index n = t_s.size();
  if (acc_n.rows() != n || acc_n.cols() != 3) {
    throw InputError("a postural part has " + std::to_string(n) + " time stamps and " +
                         std::to_string(acc_n.rows()) + "×" + std::to_string(acc_n.cols()) +
                         " navigation-frame accelerations",
                     Location{}, "give one 3-D acceleration per time stamp");
  }
  if (!long_enough(t_s)) return;
  analyse_part(t_s, acc_n);
}

void PosturalAccumulator::analyse_part(const Eigen::Ref<const Eigen::VectorXd>& t_s,
                                       Eigen::MatrixXd& acc_n) {
  displacement_in_place(acc_n, rate_hz_, options_);
  const Eigen::MatrixXd& d = acc_n;
  const Eigen::Index usable = t_s.size() - 2 * edge_;
  const Eigen::Index count = std::max<Eigen::Index>(
      1, std::lround(static_cast<double>(usable) / static_cast<double>(target_)));
  for (Eigen::Index w = 0; w < count; ++w) {
    const Eigen::Index b = edge_ + w * usable / count;
    const Eigen::Index e = edge_ + (w + 1) * usable / count;
    const WindowSpectrum ws =
        analyse_window(d.middleRows(b, e - b), t_s.segment(b, e - b), rate_hz_, nfft_, options_);
    const double weight = static_cast<double>(ws.window.samples);
    if (summed_psd_.size() == 0) {
      summed_psd_ = Eigen::VectorXd::Zero(ws.spectrum.psd.size());
      f_hz_ = ws.spectrum.f_hz;
    }
    summed_psd_ += weight * ws.spectrum.psd;
    amplitude_sq_ += weight * ws.window.amplitude_m * ws.window.amplitude_m;
    rms_sq_ += weight * ws.window.rms_3d_m * ws.window.rms_3d_m;
    total_ += ws.window.samples;
    result_.windows.push_back(ws.window);
  }
}

PosturalResult PosturalAccumulator::finish() {
  PosturalResult out = std::move(result_);
  result_ = PosturalResult{};
  if (total_ == 0) {
    out.amplitude_m = out.rms_3d_m = out.frequency_hz = kNaN;
    return out;
  }
  out.amplitude_m = std::sqrt(amplitude_sq_ / static_cast<double>(total_));
  out.rms_3d_m = std::sqrt(rms_sq_ / static_cast<double>(total_));
  out.frequency_hz = summed_psd_.maxCoeff() > 0.0
                         ? signal::dominant_frequency(f_hz_, summed_psd_, options_.band_low_hz,
                                                      options_.band_high_hz)
                         : kNaN;
  return out;
}

PosturalResult postural_tremor(const std::vector<PosturalPart>& parts, double rate_hz,
                               const PosturalOptions& options) {
  PosturalAccumulator accumulator(rate_hz, options);
  for (const PosturalPart& part : parts) {
    const Eigen::Index n = part.t_s.size();
    if (part.acc_s.rows() != n || part.q_ns.rows() != n) {
      throw InputError("a postural part has " + std::to_string(n) + " time stamps, " +
                           std::to_string(part.acc_s.rows()) + " accelerometer and " +
                           std::to_string(part.q_ns.rows()) + " orientation samples",
                       Location{}, "give one orientation and one acceleration per time stamp");
    }
    if (!accumulator.long_enough(part.t_s)) continue;
    require_finite(part.q_ns, "the orientation", "estimate it again", std::nullopt);
    Eigen::MatrixXd acc_n(n, 3);
    for (Eigen::Index k = 0; k < n; ++k) {
      acc_n.row(k) = navigation_acceleration(part.q_ns.row(k).transpose(),
                                             part.acc_s.row(k).transpose(), options.gravity_m_s2)
                         .transpose();
    }
    accumulator.add(part.t_s, acc_n);
  }
  return accumulator.finish();
}

}  // namespace mova::tremor
