#pragma once
/// @file
/// @brief The time-domain tremor signal of one movement cycle, Paper IV (thesis 8.4, (8.4)–(8.13);
///        docs/tremor.md, step 5).
///
/// One closed cycle (phone lifted from the table, to the ear, back to the table) is turned into
/// a planar tremor displacement: navigation-frame acceleration with its linear trend removed
/// (8.4), double integration (8.5)–(8.6), voluntary movement by a cubic Savitzky–Golay filter,
/// the 3-D tremor p_t3d = p_v − p̂ (8.7), its projection onto the plane perpendicular to the
/// voluntary velocity (8.8) and the chain of rotations (8.9)–(8.13) that turns every such plane
/// into the horizontal plane, where the first two components are the 2-D tremor.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "mova/core/enum_names.hpp"
#include "mova/core/frames.hpp"
#include "mova/core/recording.hpp"

namespace mova::tremor {

/// @brief How the voluntary movement p_v is separated from p̂.
enum class VoluntaryFilter {
  /// The thesis' (8.4.4): a cubic Savitzky–Golay filter over window_periods periods of the
  /// lowest tremor frequency (101 samples at 100 Hz), mode interp as scipy.signal.savgol_filter.
  kSavitzkyGolay,
  /// Beyond the thesis: a zero-phase Butterworth low-pass (scipy.signal.sosfiltfilt of
  /// butter(butterworth_order, voluntary_cutoff_hz)). Its flat pass band follows a quick lift to
  /// the ear that the 1 s cubic cannot (which leaves 1–2 mm of the voluntary movement in p_t3d),
  /// and its steep edge passes the tremor above f_low almost unchanged.
  kButterworth,
};

/// @brief Names of VoluntaryFilter: "savgol", "butterworth" (core/enum_names.hpp).
inline constexpr EnumNames<VoluntaryFilter, 2> kVoluntaryFilterNames{
    "voluntary-movement filter",
    {{{VoluntaryFilter::kSavitzkyGolay, "savgol"},
      {VoluntaryFilter::kButterworth, "butterworth"}}}};
[[nodiscard]] constexpr const auto& enum_names(VoluntaryFilter) { return kVoluntaryFilterNames; }
[[nodiscard]] inline std::string to_string(VoluntaryFilter value) {
  return std::string(enum_name(value));
}

/// @brief Settings of tremor_signal().
struct TremorSignalOptions {
  /// Voluntary-movement filter. Default the Butterworth low-pass: on the simulated task it
  /// recovers d_mean within 4 % on average where the thesis' Savitzky–Golay (kSavitzkyGolay)
  /// is off by 10 % (bench/tremor_sim_eval.py, docs/tremor.md).
  VoluntaryFilter voluntary_filter = VoluntaryFilter::kButterworth;
  /// [Hz] cut-off of the Butterworth voluntary filter, finite, in (0, lowest_tremor_frequency_hz).
  /// Default 2 Hz: after the forward-backward pass (|H|²) a 4 Hz tremor keeps 99.6 % of its
  /// amplitude, and 97 % of the 1.3 Hz of a 1.5 s lift goes to p_v.
  double voluntary_cutoff_hz = 2.0;
  /// Order of the Butterworth voluntary filter, in [1, 10]; default 4.
  int butterworth_order = 4;
  /// [Hz] lowest tremor frequency f_low, > 0 and finite, default 3 (the 3–12 Hz tremor band of
  /// 8.4.4). Everything slower belongs to the voluntary movement.
  double lowest_tremor_frequency_hz = 3.0;
  /// [periods] length of the Savitzky–Golay window in periods of f_low, > 0 and finite, default
  /// 3 (the thesis' rule of thumb, 8.4.4). The window is round(periods · fs / f_low) samples,
  /// made odd by adding one: 101 samples at 100 Hz with the defaults.
  double window_periods = 3.0;
  /// [m/s²] |g|, finite, > 0, default standard gravity. g_up = [0 0 |g|] is removed from the
  /// navigation-frame specific force (8.4); the navigation frame's up must be +z.
  double gravity_m_s2 = kStandardGravity;
  /// [m/s] voluntary speed |v_v| below which the plane normal of the previous sample is kept,
  /// finite, > 0; the first normal falls back to n(0) = e_z. At the cycle's ends and at the
  /// turn at the ear the phone is momentarily still and the direction of v_v is undefined (the
  /// thesis' (8.8) divides by |v_v|²). Default 0.15 m/s: an uncalibrated phone accelerometer
  /// (bias ~10 mg, gain errors ≤ 1 %, turning with the phone) leaves ~0.1 m/s of error in v_v
  /// by the middle of a cycle, so a slower v_v points anywhere; the plane found on the way up
  /// is kept through the slow turn at the ear, where the path reverses along itself. On the
  /// simulated task this halves the sessions whose d_mean is off by more than 10 % (8 → 4 of
  /// 120) and leaves calibrated ones unchanged (docs/tremor.md).
  double min_voluntary_speed_m_s = 0.15;
  /// [1] largest relative deviation of any time step from the mean step, in (0, 0.5), default
  /// 1e-3. The method assumes one sample period T (8.5)–(8.6); resample irregular recordings
  /// first.
  double max_step_deviation_rel = 1e-3;

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
  /// @brief The Savitzky–Golay window [samples] at the sampling rate rate_hz: window_periods
  ///        periods of the lowest tremor frequency, odd, at least 5 (a cubic needs more than 4).
  /// @param rate_hz [Hz] sampling rate, > 0
  [[nodiscard]] int savgol_window(double rate_hz) const;
};

/// @brief The intermediate and final signals of tremor_signal(), one row per sample.
struct TremorSignal {
  Eigen::VectorXd t_s;  ///< [s] N time stamps (the input's)
  Samples3 acc_n;       ///< [m/s²] N×3 detrended navigation-frame acceleration â (8.4)
  Samples3 p_hat;       ///< [m] N×3 double-integrated position p̂ (8.5)–(8.6), p̂(1) = 0
  Samples3 p_v;         ///< [m] N×3 voluntary movement: cubic Savitzky–Golay of p̂ (8.4.4)
  Samples3 v_v;         ///< [m/s] N×3 voluntary velocity, numerical gradient of p_v
  Samples3 p_t3d;       ///< [m] N×3 3-D tremor p_v − p̂ (8.7)
  /// N×3 unit plane normals n(k) (8.12): ±v_v/|v_v| (the sign on the side of the previous
  /// normal, so that n(k−1)·n(k) ≥ 0 also where the movement reverses), or the previous normal
  /// (e_z before the first one) where |v_v| < min_voluntary_speed_m_s.
  Samples3 normals;
  /// [m] N×2 planar tremor (8.8): p_t3d projected onto the plane ⟂ n(k), rotated by R2d(k)
  /// (8.9) into the horizontal plane, first two components.
  Eigen::Matrix<double, Eigen::Dynamic, 2> p_t2d;
  Eigen::VectorXd amplitude_m;        ///< [m] N, |p_t2d| = |projected p_t3d|
  int savgol_window = 0;              ///< [samples] Savitzky–Golay window used
  Eigen::Index held_normals = 0;      ///< samples whose normal was kept from the previous sample
  std::vector<std::string> warnings;  ///< things the user should know, in plain words
};

/// @brief The time-domain tremor signal of one closed movement cycle, thesis (8.4)–(8.13) with
///        the two corrections listed below.
///
/// Steps: â = detrend_linear(R(q_ns) y_a − g_up) over the cycle (8.4); p̂ by (8.5)–(8.6);
/// p_v = Savitzky–Golay (cubic, window of TremorSignalOptions::savgol_window(), mode interp as
/// scipy.signal.savgol_filter); v_v = numpy.gradient(p_v); p_t3d = p_v − p̂ (8.7); projection
/// onto the plane ⟂ n(k) = v_v/|v_v| (8.8); R2d(k) = Ralign(q(1)) ⋯ Ralign(q(k)) (8.9) with
/// Ralign(q(k)) the shortest rotation taking n(k) to n(k−1) and n(0) = e_z, so that R2d(k) n(k)
/// = e_z and the rotated projection has no vertical component.
///
/// Deviations from the thesis (docs/tremor.md): (8.11)'s q̃ = [n(k−1)·n(k), n(k−1)×n(k)] rotates
/// by twice the angle between the normals; the shortest arc normalize([1 + n(k−1)·n(k),
/// n(k−1)×n(k)]) is used. (8.12)'s n(0) = [1/√2 1/√2 0] is a vertical plane's normal; n(0) = e_z
/// (horizontal plane) is used. (8.13) prints the transpose of R(q) of (3.4); with (3.4),
/// Ralign(q(k)) = R(q(k))ᵀ.
/// @param t_s [s] N time stamps, strictly increasing, at a regular rate (every step within
///        max_step_deviation_rel of the mean step)
/// @param acc_s [m/s²] N×3 specific force in the sensor frame (+|g| up at rest)
/// @param q_ns N×4 [w x y z] orientation per sample, sensor → navigation frame with up = +z
///        (estimate_orientation() with InitialPose::kIdentity for the thesis' first-pose frame);
///        normalised here
/// @param options settings (validated)
/// @throws InputError for mismatched sizes, non-finite values, a zero quaternion, non-increasing
///         or irregular time stamps, or a cycle shorter than the Savitzky–Golay window;
///         ConfigError for bad options
[[nodiscard]] TremorSignal tremor_signal(const Eigen::VectorXd& t_s, const Samples3& acc_s,
                                         const Quaternions& q_ns,
                                         const TremorSignalOptions& options = {});

}  // namespace mova::tremor
