#pragma once
/// @file
/// @brief Postural tremor of a phone held in the hand with no rest and no lift-to-ear cycle
///        (beyond the thesis; docs/tremor.md): the tremor displacement amplitude in the tremor
///        band and its frequency, per window and over the recording.
///
/// This is NOT the thesis' d_mean (8.27): d_mean is the mean of a Markov chain's invariant
/// distribution over rings of the planar tremor ⟂ the voluntary velocity within closed
/// table-to-ear cycles, which need rests to start the integration at zero velocity. Here the
/// phone never rests, so the displacement is band-limited instead: the navigation-frame
/// acceleration (gravity removed by the orientation filter) is band-passed to the tremor band
/// and integrated twice, each integral high-passed so that its drift does not dominate.
///
/// Amplitude of a window: the peak amplitude of the dominant sinusoid, √2 · the RMS of the
/// band-passed displacement along its principal axis (the eigenvector of the largest eigenvalue
/// of its 3×3 covariance), the axis found anew in every sub-window of axis_window_s (2 s) so that
/// a slowly turning heading does not spread the sinusoid over several axes; a sinusoid of peak A
/// along any fixed direction gives A. The 3-D RMS (√ trace of the covariance) is given beside
/// it. Frequency: the peak in the band of the sum of the three axes' Hann-windowed, zero-padded
/// periodograms (the trace of the spectral matrix, which no rotation of the frame changes). Both
/// amplitudes are divided by the trapezoid rule's gain at that frequency, ((x / tan x))² with
/// x = π f / fs for the two integrations (0.984 at 5 Hz, 0.958 at 8 Hz, at 100 Hz), which is
/// exact for a narrow-band tremor.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mova/core/frames.hpp"
#include "mova/core/recording.hpp"

namespace mova::tremor {

/// @brief Settings of tremor_displacement() and postural_tremor().
struct PosturalOptions {
  double band_low_hz = 3.0;    ///< [Hz] lower edge of the tremor band, > 0, < band_high_hz
  double band_high_hz = 12.0;  ///< [Hz] upper edge, < fs/2
  /// Butterworth order of each band edge (a high-pass at band_low_hz and a low-pass at
  /// band_high_hz, zero-phase), in [1, 10]. Default 8: after the forward-backward pass a
  /// sinusoid keeps ≥ 99 % of its amplitude from 4.0 to 9.0 Hz, 92 % at 3.5 Hz, 95 % at 10 Hz,
  /// 50 % at the edges.
  int band_order = 8;
  /// [Hz] cut-off of the zero-phase high-pass after each integration (drift removal), > 0 and
  /// < band_low_hz; default 1 Hz (its 4th order leaves 3 Hz at 99.98 %).
  double drift_cutoff_hz = 1.0;
  int drift_order = 4;     ///< Butterworth order of the drift high-pass, in [1, 10]
  double window_s = 10.0;  ///< [s] analysis window, > 0; each part is cut into equal windows
                           ///< of about this length
  /// [s] left out at both ends of each contiguous part, ≥ 0: the zero-phase filters' start-up
  /// transients (about 1 s for the 3 Hz edge of order 8).
  double edge_s = 1.0;
  /// [s] sub-window in which the principal axis is found, > 0: the estimated heading may turn
  /// by a few °/s (gyroscope bias about the vertical), 2 s keeps that turn within ~10°.
  double axis_window_s = 2.0;
  /// [s] shortest window, > 0; a part whose usable length (after edge_s) is shorter gives no
  /// window (a warning says so).
  double min_window_s = 2.0;
  double gravity_m_s2 = kStandardGravity;  ///< [m/s²] |g| removed along +z, finite, > 0

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief The band-passed tremor displacement of one contiguous, regularly sampled part:
///        d = H(∫ H(∫ B(detrend(a)))) with B the zero-phase Butterworth band-pass (the
///        band_order high-pass then low-pass sections in one sosfiltfilt), ∫ the cumulative
///        trapezoid from 0, H = sosfiltfilt of the drift high-pass after a linear detrend.
///        Equals, with SciPy: a = detrend(acc_n, axis=0); sos = vstack(butter(order, low,
///        'high'), butter(order, high, 'low')); v = cumulative_trapezoid(sosfiltfilt(sos, a),
///        dx=1/fs, initial=0); v = sosfiltfilt(hp, detrend(v)); d likewise from v.
/// @param acc_n [m/s²] N×3 navigation-frame acceleration with gravity removed
/// @param rate_hz [Hz] sampling rate, finite, > 2 · band_high_hz
/// @param options settings (validated)
/// @return [m] N×3 displacement in the band
/// @throws InputError for non-finite samples or a part too short for the filters' padding;
///         ConfigError for bad options or a band above fs/2
[[nodiscard]] Eigen::MatrixXd tremor_displacement(const Eigen::Ref<const Eigen::MatrixXd>& acc_n,
                                                  double rate_hz,
                                                  const PosturalOptions& options = {});

/// @brief One analysis window.
struct PosturalWindow {
  double t_start_s = 0.0;     ///< [s] first sample's time
  double t_end_s = 0.0;       ///< [s] last sample's time
  Eigen::Index samples = 0;   ///< samples in the window
  double amplitude_m = 0.0;   ///< [m] √2 · RMS along the principal axes (see the file comment)
  double rms_3d_m = 0.0;      ///< [m] 3-D RMS of the displacement
  double frequency_hz = 0.0;  ///< [Hz] peak in the band of the three axes' summed periodograms
  Eigen::Vector3d axis_n = Eigen::Vector3d::UnitX();  ///< principal axis of the whole window, nav
                                                      ///< frame (sign arbitrary)
};

/// @brief Result of postural_tremor().
struct PosturalResult {
  std::vector<PosturalWindow> windows;  ///< in time order
  double band_low_hz = 0.0;             ///< [Hz] band used
  double band_high_hz = 0.0;            ///< [Hz]
  double window_s = 0.0;                ///< [s] target window length used
  /// [m] over the recording: √(Σ n_w A_w² / Σ n_w), the windows' amplitudes pooled by samples
  /// (each along its own axis, so a slowly drifting heading does not blur it); NaN without window
  double amplitude_m = 0.0;
  double rms_3d_m = 0.0;      ///< [m] 3-D RMS over every window's samples; NaN without window
  double frequency_hz = 0.0;  ///< [Hz] peak of the windows' periodograms summed; NaN without
  std::vector<std::string> warnings;  ///< parts too short for a window, …
};

/// @brief One contiguous, regularly sampled part of a recording with its orientation.
struct PosturalPart {
  Eigen::VectorXd t_s;  ///< [s] N time stamps
  Samples3 acc_s;       ///< [m/s²] N×3 specific force, sensor frame
  Quaternions q_ns;     ///< N×4 [w x y z] sensor → navigation frame (up = +z)
};

/// @brief The navigation-frame acceleration of one sample, gravity removed:
///        R(q_ns) acc_s − [0 0 |g|] (q_ns [w x y z] is normalised first).
[[nodiscard]] Eigen::Vector3d navigation_acceleration(
    const Eigen::Ref<const Eigen::Vector4d>& q_ns, const Eigen::Ref<const Eigen::Vector3d>& acc_s,
    double gravity_m_s2);

/// @brief postural_tremor() one part at a time, from each part's navigation-frame acceleration
///        (navigation_acceleration()): a long recording's sensor samples and orientation need
///        not be held with it. The same result as postural_tremor() on the same parts.
///
///     PosturalAccumulator chain(rate_hz, options);
///     for (each part) chain.add(part_t_s, part_acc_n);  // acc_n is overwritten
///     PosturalResult r = chain.finish();
class PosturalAccumulator {
 public:
  /// @param rate_hz [Hz] sampling rate of every part
  /// @param options settings (validated here)
  /// @throws ConfigError for bad options
  PosturalAccumulator(double rate_hz, const PosturalOptions& options = {});

  /// @brief false, with a warning in the result, for a part too short for one window (after
  ///        edge_s at both ends); false without a warning for an empty part.
  [[nodiscard]] bool long_enough(const Eigen::Ref<const Eigen::VectorXd>& t_s);

  /// @brief One contiguous part: its windows. acc_n [m/s²] (N×3, gravity removed) is
  ///        overwritten by the displacement (tremor_displacement()) to save a copy.
  /// @throws InputError for mismatched sizes, non-finite samples, a part too short for the
  ///         filters' padding; ConfigError for a band above fs/2
  void add(const Eigen::Ref<const Eigen::VectorXd>& t_s, Eigen::MatrixXd& acc_n);

  /// @brief The windows and the pooled amplitude and frequency of every part added.
  [[nodiscard]] PosturalResult finish();

 private:
  void analyse_part(const Eigen::Ref<const Eigen::VectorXd>& t_s, Eigen::MatrixXd& acc_n);

  double rate_hz_;
  PosturalOptions options_;
  PosturalResult result_;
  Eigen::Index edge_ = 0;
  Eigen::Index min_window_ = 0;
  Eigen::Index target_ = 1;
  Eigen::Index nfft_ = 256;
  Eigen::VectorXd summed_psd_;
  Eigen::VectorXd f_hz_;
  double amplitude_sq_ = 0.0;
  double rms_sq_ = 0.0;
  Eigen::Index total_ = 0;
};

/// @brief Postural tremor amplitude and frequency per window and over all parts: per part,
///        acc_n = R(q_ns) acc_s − [0 0 |g|], tremor_displacement(), edge_s cut at both ends, the
///        rest split into round(L / window_s) (at least 1) equal windows.
/// @param parts contiguous parts (no gap inside), each regularly sampled at rate_hz
/// @param rate_hz [Hz] sampling rate
/// @param options settings (validated)
/// @throws InputError for mismatched sizes or non-finite samples; ConfigError for bad options
[[nodiscard]] PosturalResult postural_tremor(const std::vector<PosturalPart>& parts, double rate_hz,
                                             const PosturalOptions& options = {});

}  // namespace mova::tremor
