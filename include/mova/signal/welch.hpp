#pragma once
/// @file
/// @brief Welch's averaged-periodogram estimates of power and cross spectral densities, band
/// power (thesis (8.1)) and dominant frequency (thesis (8.2)); docs/tremor.md gives the defaults.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "mova/core/enum_names.hpp"
#include "mova/signal/detrend.hpp"

namespace mova::signal {

/// @brief Data window applied to each segment.
enum class WindowType {
  kHammingSymmetric,  ///< 0.54 − 0.46 cos(2πn/(L−1)); MATLAB `hamming(L)` (the thesis' window)
  kHammingPeriodic,   ///< 0.54 − 0.46 cos(2πn/L); `scipy.signal.get_window('hamming', L)`
  kHannSymmetric,     ///< 0.5 − 0.5 cos(2πn/(L−1)); MATLAB `hann(L)`
  kHannPeriodic,      ///< 0.5 − 0.5 cos(2πn/L); SciPy's default for welch
  kRectangular,       ///< all ones (boxcar)
};

/// @brief Names of WindowType: "hamming_symmetric", "hamming", "hann_symmetric", "hann", "boxcar";
/// also accepted: "hamming_periodic", "hann_periodic", "rectangular" (core/enum_names.hpp).
inline constexpr EnumNames<WindowType, 8> kWindowTypeNames{
    "window",
    {{{WindowType::kHammingSymmetric, "hamming_symmetric"},
      {WindowType::kHammingPeriodic, "hamming"},
      {WindowType::kHannSymmetric, "hann_symmetric"},
      {WindowType::kHannPeriodic, "hann"},
      {WindowType::kRectangular, "boxcar"},
      {WindowType::kHammingPeriodic, "hamming_periodic"},
      {WindowType::kHannPeriodic, "hann_periodic"},
      {WindowType::kRectangular, "rectangular"}}}};
[[nodiscard]] constexpr const auto& enum_names(WindowType) { return kWindowTypeNames; }
[[nodiscard]] inline std::string to_string(WindowType value) {
  return std::string(enum_name(value));
}

/// @brief Normalisation of the spectral estimate.
enum class SpectralScaling {
  kDensity,   ///< power spectral density [unit²/Hz]
  kSpectrum,  ///< power spectrum [unit²] (peak height of a sinusoid of amplitude A: A²/2)
};

/// @brief Names of SpectralScaling: "density", "spectrum" (core/enum_names.hpp).
inline constexpr EnumNames<SpectralScaling, 2> kSpectralScalingNames{
    "scaling",
    {{{SpectralScaling::kDensity, "density"}, {SpectralScaling::kSpectrum, "spectrum"}}}};
[[nodiscard]] constexpr const auto& enum_names(SpectralScaling) { return kSpectralScalingNames; }
[[nodiscard]] inline std::string to_string(SpectralScaling value) {
  return std::string(enum_name(value));
}

/// @brief Options of Welch's method. The defaults are MATLAB `pwelch`'s, used by the thesis.
struct WelchOptions {
  WindowType window = WindowType::kHammingSymmetric;  ///< segment window
  Eigen::Index segment_samples = 0;  ///< [samples] segment length L ≥ 1; 0 → round(2·fs) (2 s)
  double overlap_fraction = 0.5;     ///< [-] in [0, 1); overlap = floor(fraction·L) samples
  Eigen::Index nfft = 0;  ///< [samples] FFT length ≥ L; 0 → max(256, next power of two ≥ L)
  DetrendType segment_detrend = DetrendType::kNone;     ///< trend removed from each segment
  DetrendType signal_detrend = DetrendType::kNone;      ///< trend removed from the whole signal
  SpectralScaling scaling = SpectralScaling::kDensity;  ///< density or spectrum

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief One-sided power spectral density estimate.
struct PowerSpectrum {
  Eigen::VectorXd f_hz;       ///< nfft/2 + 1 frequencies k·fs/nfft [Hz]
  Eigen::VectorXd psd;        ///< one-sided estimate at f_hz [unit²/Hz] or [unit²] (see scaling)
  Eigen::Index segments = 0;  ///< number of averaged segments
  Eigen::Index segment_samples = 0;  ///< segment length L used [samples]
  Eigen::Index overlap_samples = 0;  ///< overlap used [samples]
  Eigen::Index nfft = 0;             ///< FFT length used [samples]
};

/// @brief One-sided cross spectral density estimate S_xy (conj(X)·Y, SciPy's convention).
struct CrossSpectrum {
  Eigen::VectorXd f_hz;  ///< nfft/2 + 1 frequencies [Hz]
  Eigen::VectorXcd csd;  ///< one-sided estimate at f_hz [unit_x·unit_y/Hz] or [unit_x·unit_y]
  Eigen::Index segments = 0;         ///< number of averaged segments
  Eigen::Index segment_samples = 0;  ///< segment length L used [samples]
  Eigen::Index overlap_samples = 0;  ///< overlap used [samples]
  Eigen::Index nfft = 0;             ///< FFT length used [samples]
};

/// @brief The window of a given type and length.
/// @param type window type
/// @param length number of samples L ≥ 1
/// @return L window values (dimensionless)
[[nodiscard]] Eigen::VectorXd make_window(WindowType type, Eigen::Index length);

/// @brief Welch's PSD estimate of a signal fed in blocks of any length, in memory that does not
///        grow with the signal: the samples of the segment under way are carried across blocks
///        (at most one segment), each finished segment is detrended (segment_detrend), windowed
///        and transformed as welch() does, and its periodogram is added to a running sum.
///
/// welch() is this accumulator fed with the whole signal, so the two agree to the last bit for
/// any split into blocks. A whole-signal trend (WelchOptions::signal_detrend) needs the whole
/// signal: remove it before feeding (LinearTrendFit gives it in a first pass over the blocks).
class WelchAccumulator {
 public:
  /// @param fs_hz sampling rate [Hz], > 0
  /// @param options Welch options; signal_detrend must be kNone (see the class comment)
  /// @throws ConfigError for bad options or a signal_detrend other than kNone
  WelchAccumulator(double fs_hz, const WelchOptions& options = {});
  ~WelchAccumulator();
  WelchAccumulator(WelchAccumulator&&) noexcept;
  WelchAccumulator& operator=(WelchAccumulator&&) noexcept;

  /// @brief Adds the next samples of the signal [unit]; finite.
  /// @throws InputError naming the sample (counted from the first one added) if one is not
  ///         finite
  void add(const Eigen::Ref<const Eigen::VectorXd>& block);

  /// @brief A break in the signal (a time gap): the samples carried so far are dropped, so that
  ///        no segment spans the break; the running sum is kept.
  void restart();

  /// @brief Segments averaged so far.
  [[nodiscard]] Eigen::Index segments() const;
  /// @brief Samples added so far.
  [[nodiscard]] Eigen::Index samples() const;
  /// @brief Segment length L [samples].
  [[nodiscard]] Eigen::Index segment_samples() const;

  /// @brief The averaged one-sided periodogram of every segment finished so far.
  /// @throws InputError if no segment is complete (the signal is shorter than one segment)
  [[nodiscard]] PowerSpectrum result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// @brief The least-squares line through a signal fed in blocks (a first pass), as detrend()
///        with DetrendType::kLinear removes it (or its mean, for kConstant): the line
///        mean + slope · (k − (N−1)/2) at sample k. Equal to detrend()'s to rounding
///        (the sums are taken about the first sample, so an offset such as gravity costs no
///        precision).
class LinearTrendFit {
 public:
  /// @param type kNone (the line is zero), kConstant (the mean) or kLinear
  explicit LinearTrendFit(DetrendType type = DetrendType::kLinear) : type_(type) {}
  /// @brief Adds the next samples (finite).
  void add(const Eigen::Ref<const Eigen::VectorXd>& block);
  /// @brief Samples added so far.
  [[nodiscard]] Eigen::Index samples() const { return n_; }
  /// @brief The line's value at sample k (counted from the first sample added), once every
  ///        sample has been added.
  [[nodiscard]] double at(Eigen::Index k) const;

 private:
  DetrendType type_;
  Eigen::Index n_ = 0;
  double reference_ = 0.0;  // the first sample
  double sum_ = 0.0;        // Σ (x_k − reference)
  double sum_k_ = 0.0;      // Σ k (x_k − reference)
};

/// @brief Welch PSD estimate, thesis (8.3); equals `scipy.signal.welch(x, fs, window=w,
/// nperseg=L, noverlap=floor(fraction·L), nfft=nfft, detrend=..., scaling=...)` with mean
/// averaging (after `scipy.signal.detrend` of the whole signal if signal_detrend is set).
/// @param x signal, N samples [unit]; finite; N ≥ segment length
/// @param fs_hz sampling rate [Hz], > 0
/// @param options Welch options
/// @throws InputError for a signal shorter than one segment or non-finite samples
[[nodiscard]] PowerSpectrum welch(const Eigen::Ref<const Eigen::VectorXd>& x, double fs_hz,
                                  const WelchOptions& options = {});

/// @brief Welch cross spectral density of x and y; equals `scipy.signal.csd(x, y, fs, ...)`
/// with the same conventions as welch() (welch(x) is the real part of csd(x, x)).
/// @param x first signal, N samples [unit_x]
/// @param y second signal, N samples [unit_y]
/// @param fs_hz sampling rate [Hz], > 0
/// @param options Welch options
[[nodiscard]] CrossSpectrum csd(const Eigen::Ref<const Eigen::VectorXd>& x,
                                const Eigen::Ref<const Eigen::VectorXd>& y, double fs_hz,
                                const WelchOptions& options = {});

/// @brief Power in a frequency band, thesis (8.1): trapezoidal integral of the PSD over the
/// bins with f_lo ≤ f ≤ f_hi (= `numpy.trapz(P[mask], f[mask])`).
/// @param f_hz frequencies, increasing [Hz]
/// @param psd density at f_hz [unit²/Hz], same length
/// @param f_lo_hz lower band edge [Hz]
/// @param f_hi_hz upper band edge [Hz], > f_lo_hz
/// @return band power [unit²]
/// @throws InputError if fewer than two bins fall in the band (widen the band or raise nfft)
[[nodiscard]] double band_power(const Eigen::Ref<const Eigen::VectorXd>& f_hz,
                                const Eigen::Ref<const Eigen::VectorXd>& psd, double f_lo_hz,
                                double f_hi_hz);

/// @brief Dominant frequency, thesis (8.2): the bin frequency of the largest PSD value with
/// f_lo ≤ f ≤ f_hi (the first one on ties).
/// @param f_hz frequencies, increasing [Hz]
/// @param psd density at f_hz, same length
/// @param f_lo_hz lower band edge [Hz]
/// @param f_hi_hz upper band edge [Hz], ≥ f_lo_hz
/// @return the dominant frequency [Hz]
/// @throws InputError if no bin falls in the band
[[nodiscard]] double dominant_frequency(const Eigen::Ref<const Eigen::VectorXd>& f_hz,
                                        const Eigen::Ref<const Eigen::VectorXd>& psd,
                                        double f_lo_hz, double f_hi_hz);

}  // namespace mova::signal
