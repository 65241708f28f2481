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

SpectralResult tremor_spectra(const ImuSamples& imu, double rate_hz,
                              const SpectralOptions& options) {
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

  SpectralResult out;
  out.rate_hz = rate_hz;
  out.band_low_hz = options.band_low_hz;
  out.band_high_hz = options.band_high_hz;
  const auto add = [&](const Samples3& samples, const char* sensor, const char* unit) {
    static constexpr std::array<char, 3> kAxes{'x', 'y', 'z'};
    require_finite(samples,
                   std::string("the ") + (sensor[0] == 'a' ? "accelerometer" : "gyroscope"),
                   "remove or interpolate the bad samples before the spectral analysis",
                   std::string(sensor) + "_");
    for (int axis = 0; axis < 3; ++axis) {
      AxisSpectrum a;
      a.name = std::string(sensor) + "_" + kAxes[static_cast<std::size_t>(axis)];
      a.unit = unit;
      a.spectrum = signal::welch(samples.col(axis), rate_hz, options.welch);
      a.power = signal::band_power(a.spectrum.f_hz, a.spectrum.psd, options.band_low_hz,
                                   options.band_high_hz);
      // A flat zero spectrum (a constant axis) has no dominant frequency.
      a.dominant_frequency_hz =
          a.power > 0.0 ? signal::dominant_frequency(a.spectrum.f_hz, a.spectrum.psd,
                                                     options.band_low_hz, options.band_high_hz)
                        : std::numeric_limits<double>::quiet_NaN();
      out.axes.push_back(std::move(a));
    }
  };
  add(imu.acc, "acc", "m/s^2");
  if (imu.has_gyr()) add(imu.gyr, "gyr", "rad/s");
  return out;
}

}  // namespace mova::tremor
