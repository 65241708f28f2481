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

/// @brief tremor_spectra() of a recording read in blocks (io::RecordingStream), in memory that
///        does not grow with its length: per axis a LinearTrendFit and a WelchAccumulator
///        (nfft/2 + 1 sums and at most one segment of samples).
///
/// The whole signal's trend (the thesis' linear detrend, welch.signal_detrend) needs every
/// sample, so the blocks are given twice: first to add_to_trend(), then, after
/// begin_spectra() with the rate (known once the time stamps have been seen), in the same order
/// to add(). The result equals tremor_spectra() of the concatenated blocks to rounding (the line
/// is fitted from running sums instead of detrend()'s passes over an array; ≤ 1e-12 of the
/// largest PSD value, tests/tremor/spectral_stream_test.cpp).
class TremorSpectraStream {
 public:
  /// @param has_gyr whether the blocks have a gyroscope (every block alike)
  /// @param options band and Welch settings (validated)
  /// @throws ConfigError for bad options
  TremorSpectraStream(bool has_gyr, const SpectralOptions& options = {});

  /// @brief First pass: the next block's samples enter the trend of each axis.
  /// @throws InputError as tremor_spectra() for raw counts, no accelerometer or non-finite
  ///         samples (the sample counted from the first block), or a block whose gyroscope
  ///         differs from the first's
  void add_to_trend(const ImuSamples& block);
  /// @brief Ends the first pass.
  /// @param rate_hz [Hz] the (regular) sampling rate, finite and > 0
  /// @throws ConfigError for a bad rate or a band above fs/2
  void begin_spectra(double rate_hz);
  /// @brief Second pass: the next block, detrended by the first pass's line, enters the
  ///        spectra.
  /// @throws InputError if more samples arrive than the first pass saw; ConfigError before
  ///         begin_spectra()
  void add(const ImuSamples& block);

  /// @brief The spectra, once the second pass is complete.
  /// @throws InputError if the second pass saw fewer samples than the first, or the recording
  ///         is shorter than one Welch segment
  [[nodiscard]] SpectralResult result() const;

 private:
  double rate_hz_ = 0.0;
  bool has_gyr_;
  SpectralOptions options_;
  std::vector<signal::LinearTrendFit> trends_;
  std::vector<signal::WelchAccumulator> spectra_;
  Eigen::Index trend_samples_ = 0;
  Eigen::Index samples_ = 0;
};

}  // namespace mova::tremor
