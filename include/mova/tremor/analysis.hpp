#pragma once
/// @file
/// @brief The whole tremor analysis of a smartphone recording of Paper IV's task (thesis
///        chapter 8; docs/tremor.md): spectra of every axis, and, with a gyroscope, the
///        time-domain tremor signal of each movement cycle, its Markov-chain severity
///        parameters with bootstrap intervals, its frequency, and the amplitude over time, for
///        all cycles and for each hand.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "mova/core/recording.hpp"
#include "mova/orientation/options.hpp"
#include "mova/tremor/cycles.hpp"
#include "mova/tremor/frequency.hpp"
#include "mova/tremor/markov.hpp"
#include "mova/tremor/postural.hpp"
#include "mova/tremor/spectral.hpp"
#include "mova/tremor/tremor_signal.hpp"

namespace mova::tremor {

/// @brief Everything analyse_tremor() can be told.
struct TremorOptions {
  SpectralOptions spectral;  ///< band and Welch settings (8.1)–(8.3)
  /// [Hz] resample onto this rate first; 0: only when the time stamps are irregular (any step
  /// off the mean by more than TremorSignalOptions::max_step_deviation_rel), at the median rate
  /// rounded to 1 Hz. ≥ 0, finite.
  double resample_rate_hz = 0.0;
  /// Explicit cycles; empty: found at the rests (find_movement_cycles()).
  std::vector<TimeRange> cycle_ranges;
  /// Hand order (see assign_hands()); empty: the hands are unknown and only the pooled result
  /// is given.
  std::vector<Hand> hands;
  CycleOptions cycles;  ///< segmentation settings
  /// Orientation filter (docs/orientation.md). The navigation frame is set by the first rest: its
  /// vertical from gravity, its heading from the magnetometer when there is one (which the
  /// amplitudes do not depend on). A recording without magnetometer runs 6D.
  orientation::OrientationOptions orientation;
  TremorSignalOptions signal;  ///< (8.4)–(8.13)
  FrequencyOptions frequency;  ///< (8.15)–(8.17)
  MarkovOptions markov;        ///< (8.18)–(8.30)
  BootstrapOptions bootstrap;  ///< intervals over cycles
  /// [s] window of the moving RMS of the amplitude over time, > 0.
  double amplitude_window_s = 1.0;
  /// Postural tremor of a phone that is held throughout (no cycle analysed): band, windows
  /// (postural.hpp). Its band is independent of `spectral`'s.
  PosturalOptions postural;
  /// [m/s] voluntary speed that separates kinetic tremor (moving to or from the ear) from
  /// postural tremor (holding the phone still, at the ear), > 0.
  double postural_speed_m_s = 0.05;
  /// Only the spectra (8.1)–(8.3): no cycles, orientation, time-domain severity or postural
  /// tremor (warning `spectra_only`). A regular recording without gaps is then analysed in
  /// memory that does not grow with its length (analyse_tremor_spectra_streamed()).
  bool spectra_only = false;
  /// false: each cycle's TremorSignal keeps only what the summaries and `mova tremor -o` use
  /// (t_s, v_v, p_t2d, amplitude_m, warnings); acc_n, p_hat, p_v, p_t3d and normals are
  /// released once the cycle is analysed (112 of its 176 bytes per sample), for long
  /// recordings. The results do not change.
  bool keep_signal_intermediates = true;

  /// @brief Ring width r of the chain (8.20) [m]; the enlargement may then go at least as far
  ///        (MarkovOptions requires max_state_radius_m ≥ state_radius_m).
  void set_state_radius(double state_radius_m);
  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Something the user should know about the analysis.
struct TremorWarning {
  /// Stable identifier for tools: resampled, gaps, short_part, gyroscope_constant,
  /// spectra_only, no_gyroscope, no_magnetometer, orientation, cycles, no_cycles,
  /// no_rest_before_cycle, cycle_left_out, no_cycle_analysed, severity, postural (docs/tremor.md).
  std::string code;
  std::string message;  ///< in plain words
};

/// @brief The time-domain signal of one cycle.
struct CycleSignal {
  std::size_t cycle = 0;         ///< index into TremorAnalysis::cycles
  TremorSignal signal;           ///< over the cycle's samples [begin, end)
  Eigen::Index held_offset = 0;  ///< first held sample, relative to the cycle's begin
  Eigen::Index held_count = 0;   ///< number of held samples
  /// [m] moving RMS of |p_t2d| over amplitude_window_s, one value per held sample.
  Eigen::VectorXd amplitude_rms_m;
};

/// @brief Severity of one hand (or of all cycles).
struct TremorSummary {
  Hand hand = Hand::kUnknown;         ///< kUnknown for the pooled summary
  std::vector<std::size_t> cycles;    ///< indices into TremorAnalysis::cycles
  MarkovBootstrapResult markov;       ///< chain, d_mean/d_std/d_95 and their intervals
  FrequencyResult frequency;          ///< curvature-extrema frequency and histogram
  double kinetic_rms_m = 0.0;         ///< [m] RMS of |p_t2d| where |v_v| ≥ postural_speed
  double postural_rms_m = 0.0;        ///< [m] RMS where |v_v| < postural_speed (NaN if none)
  Eigen::Index kinetic_samples = 0;   ///< samples of the kinetic part
  Eigen::Index postural_samples = 0;  ///< samples of the postural part
};

/// @brief Result of analyse_tremor().
struct TremorAnalysis {
  SpectralResult spectral;             ///< every axis of the (resampled) recording
  std::optional<double> resampled_hz;  ///< [Hz] the rate resampled onto; nullopt if not
  double rate_hz = 0.0;                ///< [Hz] rate of the analysed samples
  VoluntaryFilter voluntary_filter = VoluntaryFilter::kButterworth;  ///< filter used (8.4.4)
  /// All cycles found or given; begin/end are indices of the analysed samples, the contiguous
  /// parts (resampled if needed) one after the other.
  std::vector<MovementCycle> cycles;
  /// False without a gyroscope (or when no cycle could be analysed); the reason is in warnings.
  bool time_domain = false;
  std::vector<CycleSignal> signals;  ///< cycles that were analysed, in time order
  std::optional<TremorSummary> all;  ///< all analysed cycles pooled
  std::vector<TremorSummary> hands;  ///< per hand, right before left, when hands are known
  /// Postural tremor (postural.hpp) when the recording has a gyroscope but no cycle could be
  /// analysed (a phone held throughout): not the thesis' d_mean. nullopt otherwise.
  std::optional<PosturalResult> postural;
  std::size_t parts = 1;                ///< contiguous parts between gaps (≥ 2 samples each)
  std::vector<TremorWarning> warnings;  ///< for the report, each with a code

  /// @brief A few lines for a terminal: spectra, cycles, severity per hand, warnings.
  [[nodiscard]] std::string brief_report() const;
};

/// @brief The tremor analysis of IMU 0 of a recording, thesis chapter 8.
///
/// Steps: split at time gaps (steps longer than 5 median periods) into contiguous parts that
/// are analysed one by one (nothing spans a gap); resample when needed (and say so); spectra
/// (8.1)–(8.3), Welch's segments pooled over the parts; then, when there is a gyroscope, cycles
/// (at the rests or as given) and their hands, orientation (the EKF), per cycle the tremor
/// signal (8.4)–(8.13), and per hand and pooled the frequency (8.15)–(8.17), the chain
/// (8.18)–(8.30) with bootstrap intervals over cycles, and the kinetic and postural amplitude.
/// A cycle that cannot be analysed (shorter than the Savitzky–Golay window, …) is left out with
/// a warning. When no cycle is found (no rest, no closed cycle) or none could be analysed, the
/// warnings say why and the postural tremor of the held phone (postural_tremor()) is given
/// instead; an accelerometer-only recording gets the spectra and a warning.
/// @param rec acc [m/s²] required; gyr [rad/s] for the time domain; mag optional
/// @param options settings (validated)
/// @throws InputError when the recording cannot be analysed at all (no accelerometer, raw counts,
///         non-finite samples, no part as long as one Welch segment, explicit cycles outside
///         the recording or across a gap, hands that do not fit the cycles); ConfigError for
///         bad options
[[nodiscard]] TremorAnalysis analyse_tremor(const Recording& rec,
                                            const TremorOptions& options = {});

/// @brief analyse_tremor() of a recording given away: the same result, in less memory for a
///        long one. Its sensor samples are released as soon as they are used (a held phone's
///        once its navigation-frame acceleration is made), so the recording's columns and the
///        postural chain are not held at once (docs/tremor.md, "Memory").
[[nodiscard]] TremorAnalysis analyse_tremor(Recording&& rec, const TremorOptions& options = {});

}  // namespace mova::tremor
