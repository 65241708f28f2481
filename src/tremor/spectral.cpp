#include "mova/tremor/spectral.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"

namespace mova::tremor {

signal::WelchOptions thesis_welch_options() {
  signal::WelchOptions o;
  o.window = signal::WindowType::kHammingSymmetric;
  o.segment_samples = 0;  // round(2 fs)
  o.overlap_fraction = 0.5;
  o.nfft = 0;  // max(256, next power of two)
  o.segment_detrend = signal::DetrendType::kNone;
  o.signal_detrend = signal::DetrendType::kLinear;
  o.scaling = signal::SpectralScaling::kDensity;
  return o;
}

void SpectralOptions::validate() const {
  mova::detail::require(std::isfinite(band_low_hz) && std::isfinite(band_high_hz) &&
                            band_low_hz >= 0.0 && band_high_hz > band_low_hz,
                        "the tremor band must satisfy 0 <= low < high (got " +
                            mova::detail::number(band_low_hz) + ":" +
                            mova::detail::number(band_high_hz) +
                            " Hz). Fix: give it as LOW:HIGH in Hz, e.g. 3:12 (the thesis' band)");
  mova::detail::require(welch.scaling == signal::SpectralScaling::kDensity,
                        "the tremor power (8.1) integrates a density: the Welch scaling must be "
                        "'density'. Fix: use thesis_welch_options()");
  welch.validate();
}

namespace {

constexpr std::array<const char*, 6> kAxisNames{"acc_x", "acc_y", "acc_z",
                                                "gyr_x", "gyr_y", "gyr_z"};

void check_rate_and_band(double rate_hz, const SpectralOptions& options) {
  options.validate();
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) {
    throw ConfigError("the sampling rate must be finite and > 0, got " + format_number(rate_hz) +
                      " Hz");
  }
  if (options.band_high_hz > 0.5 * rate_hz) {
    throw ConfigError("the tremor band ends at " + format_number(options.band_high_hz) +
                      " Hz, above the Nyquist frequency " + format_number(0.5 * rate_hz) +
                      " Hz of this recording. Fix: lower the band's upper edge "
                      "(SpectralOptions::band_high_hz)");
  }
}

// An accelerometer in m/s², a gyroscope (if any) in rad/s, every sample finite; `first_sample`
// is the index of the block's first sample in the recording.
void check_samples(const ImuSamples& imu, Eigen::Index first_sample) {
  if (!imu.has_acc()) {
    throw InputError("the recording has no accelerometer", Location{},
                     "spectral tremor analysis needs acc_x, acc_y, acc_z");
  }
  if (imu.acc_unit != AccUnit::kMetersPerSecond2 ||
      (imu.has_gyr() && imu.gyr_unit != GyrUnit::kRadPerSecond)) {
    throw InputError("the accelerometer or gyroscope is in raw counts", Location{},
                     "calibrate the sensor first (calibration::calibrate_accelerometer) or give "
                     "the columns in SI units "
                     "(acc in m/s^2, gyr in rad/s): the tremor power is reported in SI units");
  }
  const auto finite = [first_sample](const Samples3& samples, const char* sensor) {
    require_finite(samples,
                   std::string("the ") + (sensor[0] == 'a' ? "accelerometer" : "gyroscope"),
                   "remove or interpolate the bad samples before the spectral analysis",
                   std::string(sensor) + "_", first_sample);
  };
  finite(imu.acc, "acc");
  if (imu.has_gyr()) finite(imu.gyr, "gyr");
}

// Band power (8.1) and dominant frequency (8.2) of one axis's spectrum.
AxisSpectrum finish_axis(std::size_t axis, signal::PowerSpectrum spectrum,
                         const SpectralOptions& options) {
  AxisSpectrum a;
  a.name = kAxisNames[axis];
  a.unit = axis < 3 ? "m/s^2" : "rad/s";
  a.spectrum = std::move(spectrum);
  a.power = signal::band_power(a.spectrum.f_hz, a.spectrum.psd, options.band_low_hz,
                               options.band_high_hz);
  // A flat zero spectrum (a constant axis) has no dominant frequency.
  a.dominant_frequency_hz =
      a.power > 0.0 ? signal::dominant_frequency(a.spectrum.f_hz, a.spectrum.psd,
                                                 options.band_low_hz, options.band_high_hz)
                    : std::numeric_limits<double>::quiet_NaN();
  return a;
}

// Column `axis` (0-5: acc x-z, gyr x-z) of a block.
auto axis_column(const ImuSamples& imu, std::size_t axis) {
  const auto c = static_cast<Eigen::Index>(axis % 3);
  return axis < 3 ? imu.acc.col(c) : imu.gyr.col(c);
}

}  // namespace

SpectralResult tremor_spectra(const ImuSamples& imu, double rate_hz,
                              const SpectralOptions& options) {
  check_rate_and_band(rate_hz, options);
  check_samples(imu, 0);
  SpectralResult out;
  out.rate_hz = rate_hz;
  out.band_low_hz = options.band_low_hz;
  out.band_high_hz = options.band_high_hz;
  const std::size_t axes = imu.has_gyr() ? 6 : 3;
  for (std::size_t axis = 0; axis < axes; ++axis) {
    out.axes.push_back(
        finish_axis(axis, signal::welch(axis_column(imu, axis), rate_hz, options.welch), options));
  }
  return out;
}

TremorSpectraStream::TremorSpectraStream(bool has_gyr, const SpectralOptions& options)
    : has_gyr_(has_gyr), options_(options) {
  options.validate();
  const std::size_t axes = has_gyr ? 6 : 3;
  for (std::size_t axis = 0; axis < axes; ++axis) {
    trends_.emplace_back(options.welch.signal_detrend);
  }
}

void TremorSpectraStream::begin_spectra(double rate_hz) {
  check_rate_and_band(rate_hz, options_);
  rate_hz_ = rate_hz;
  signal::WelchOptions per_segment = options_.welch;
  per_segment.signal_detrend = signal::DetrendType::kNone;
  spectra_.clear();
  for (std::size_t axis = 0; axis < trends_.size(); ++axis) {
    spectra_.emplace_back(rate_hz, per_segment);
  }
}

void TremorSpectraStream::add_to_trend(const ImuSamples& block) {
  check_samples(block, trend_samples_);
  if (block.has_gyr() != has_gyr_) {
    throw InputError("a block of the recording has " + std::string(block.has_gyr() ? "a" : "no") +
                         " gyroscope, unlike the first",
                     Location{}, "give blocks of one recording");
  }
  for (std::size_t axis = 0; axis < trends_.size(); ++axis) {
    trends_[axis].add(axis_column(block, axis));
  }
  trend_samples_ += block.acc.rows();
}

void TremorSpectraStream::add(const ImuSamples& block) {
  if (spectra_.empty()) {
    throw ConfigError(
        "TremorSpectraStream::add() before begin_spectra(). Fix: give every block to "
        "add_to_trend(), then call begin_spectra(rate_hz), then give the blocks again to add()");
  }
  if (samples_ + block.acc.rows() > trend_samples_) {
    throw InputError("the second pass over the recording has more samples (" +
                         std::to_string(samples_ + block.acc.rows()) + ") than the first (" +
                         std::to_string(trend_samples_) + ")",
                     Location{}, "give the same blocks to add_to_trend() and then to add()");
  }
  Eigen::VectorXd detrended(block.acc.rows());
  for (std::size_t axis = 0; axis < spectra_.size(); ++axis) {
    const auto column = axis_column(block, axis);
    for (Eigen::Index k = 0; k < block.acc.rows(); ++k) {
      detrended(k) = column(k) - trends_[axis].at(samples_ + k);
    }
    spectra_[axis].add(detrended);
  }
  samples_ += block.acc.rows();
}

SpectralResult TremorSpectraStream::result() const {
  if (spectra_.empty()) {
    throw ConfigError("TremorSpectraStream::result() before begin_spectra(). Fix: see add()");
  }
  if (samples_ != trend_samples_) {
    throw InputError("the second pass over the recording has " + std::to_string(samples_) +
                         " samples, the first " + std::to_string(trend_samples_),
                     Location{}, "give the same blocks to add_to_trend() and then to add()");
  }
  SpectralResult out;
  out.rate_hz = rate_hz_;
  out.band_low_hz = options_.band_low_hz;
  out.band_high_hz = options_.band_high_hz;
  for (std::size_t axis = 0; axis < spectra_.size(); ++axis) {
    out.axes.push_back(finish_axis(axis, spectra_[axis].result(), options_));
  }
  return out;
}

}  // namespace mova::tremor
