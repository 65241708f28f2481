#pragma once
/// @file
/// @brief Spectral tremor analysis, Paper IV (thesis 8.3, (8.1)–(8.3); docs/tremor.md): per
///        axis of the accelerometer and the gyroscope, Welch's PSD of the detrended signal, the
///        tremor power in a band and the dominant frequency.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/signal/welch.hpp"

namespace mova::tremor {

/// @brief The thesis' Welch settings (8.3): a symmetric Hamming window of 2 s, 50 % overlap,
///        nfft = max(256, next power of two ≥ window) (256 at 100 Hz, bins of 0.390625 Hz), no
///        per-segment detrending; the whole signal's linear trend is removed first.
[[nodiscard]] signal::WelchOptions thesis_welch_options();

/// @brief Settings of tremor_spectra(). The defaults are the thesis' (MATLAB `pwelch`).
struct SpectralOptions {
  double band_low_hz = 3.0;    ///< [Hz] lower edge of the tremor band (8.1), ≥ 0
  double band_high_hz = 12.0;  ///< [Hz] upper edge, > band_low_hz and ≤ fs/2
  signal::WelchOptions welch = thesis_welch_options();  ///< Welch settings
  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief The spectrum of one sensor axis.
struct AxisSpectrum {
  std::string name;                ///< "acc_x" … "acc_z", "gyr_x" … "gyr_z"
  std::string unit;                ///< unit of the signal: "m/s^2" or "rad/s" (power is in unit²)
  signal::PowerSpectrum spectrum;  ///< one-sided PSD [unit²/Hz]
  double power = 0.0;              ///< [unit²] trapezoidal integral over the band (8.1)
  double dominant_frequency_hz = 0.0;  ///< [Hz] argmax of the PSD in the band (8.2); NaN
                                       ///< when the band holds no power (a constant axis)
};

/// @brief Spectra of every available axis.
struct SpectralResult {
  double rate_hz = 0.0;            ///< [Hz] sampling rate used
  double band_low_hz = 0.0;        ///< [Hz] band used
  double band_high_hz = 0.0;       ///< [Hz]
  std::vector<AxisSpectrum> axes;  ///< acc_x, acc_y, acc_z, then gyr_x, gyr_y, gyr_z if present
};

/// @brief Welch PSD, band power and dominant frequency of each accelerometer and gyroscope
///        axis of a regularly sampled IMU; equals SciPy to rounding (tests/python/test_tremor.py).
/// @param imu accelerometer [m/s²] (required) and gyroscope [rad/s] (optional), N samples
/// @param rate_hz [Hz] the (regular) sampling rate, finite and > 0
/// @param options band and Welch settings (validated)
/// @throws InputError for raw counts, no accelerometer, non-finite samples, or a recording
///         shorter than one Welch segment; ConfigError for bad options or a band above fs/2
[[nodiscard]] SpectralResult tremor_spectra(const ImuSamples& imu, double rate_hz,
                                            const SpectralOptions& options = {});

}  // namespace mova::tremor
