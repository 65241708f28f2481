#pragma once
/// @file
/// @brief Settings of the orientation EKF (docs/orientation.md) and of the batch estimator on it.
///
/// One struct holds the filter's tuning (noise levels with their units) and the batch-only
/// choices (initialisation, smoothing). The defaults are the project's best online 9D
/// configuration; `OrientationOptions::thesis()` gives the plain filter of thesis 3.2.

#include <string>
#include <string_view>

#include "mova/core/enum_names.hpp"
#include "mova/core/frames.hpp"
#include "mova/core/stationary.hpp"

namespace mova::orientation {

/// @brief How the magnetometer is used.
enum class MagnetometerUse {
  kNone,            ///< 6D: gyroscope + accelerometer; heading is relative to the start
  kInitialHeading,  ///< heading from the magnetometer at initialisation only (Paper II's choice)
  kHeading,         ///< heading-only updates (cannot tilt the inclination); the default
  kVector,          ///< the thesis' full 3D update y = R(q)ᵀ m_n
};

/// @brief Names of MagnetometerUse: "none", "initial-heading", "heading", "vector"
/// (core/enum_names.hpp).
inline constexpr EnumNames<MagnetometerUse, 4> kMagnetometerUseNames{
    "magnetometer use",
    {{{MagnetometerUse::kNone, "none"},
      {MagnetometerUse::kInitialHeading, "initial-heading"},
      {MagnetometerUse::kHeading, "heading"},
      {MagnetometerUse::kVector, "vector"}}}};
[[nodiscard]] constexpr const auto& enum_names(MagnetometerUse) { return kMagnetometerUseNames; }
[[nodiscard]] inline std::string to_string(MagnetometerUse value) {
  return std::string(enum_name(value));
}

/// @brief How the initial orientation is found (batch estimator).
enum class InitialPose {
  kStationary,  ///< TRIAD on the mean acc (and mag) of the initial rest: vertical, north
  /// R(1) = I: the navigation frame is the sensor's first pose (Paper IV). The filter runs as
  /// kStationary; its quaternions are then expressed relative to the first one (the standard
  /// deviations stay on the axes of the TRIAD frame).
  kIdentity,
};

/// @brief Names of InitialPose: "stationary", "identity" (core/enum_names.hpp).
inline constexpr EnumNames<InitialPose, 2> kInitialPoseNames{
    "initial pose",
    {{{InitialPose::kStationary, "stationary"}, {InitialPose::kIdentity, "identity"}}}};
[[nodiscard]] constexpr const auto& enum_names(InitialPose) { return kInitialPoseNames; }
[[nodiscard]] inline std::string to_string(InitialPose value) {
  return std::string(enum_name(value));
}

/// @brief Options of OrientationEkf and estimate_orientation().
///
/// Noise levels are per axis. The white noises are densities (per-sample variance density²/T)
/// so that one default serves 50 Hz phones and 1 kHz IMUs alike; the two values given per
/// sample (gyr_scale_uncertainty, rest_gyr_noise_floor_rad_s) say so.
struct OrientationOptions {
  // --- frame and initialisation ---------------------------------------------------------
  NavFrame frame = NavFrame::kEnu;                           ///< navigation frame of q_ns
  MagnetometerUse magnetometer = MagnetometerUse::kHeading;  ///< see MagnetometerUse
  InitialPose initial_pose = InitialPose::kStationary;       ///< batch initialisation
  /// [m/s²] |g|, the norm the accelerometer reads at rest, > 0.
  double gravity_m_s2 = kStandardGravity;
  /// [s] the initial rest (for TRIAD and the initial bias) must start within this time of the
  /// first sample, ≥ 0; otherwise the filter starts from the first samples with a warning.
  double init_rest_max_start_s = 1.0;
  /// [s] without an initial rest, the first this-long of samples are averaged for TRIAD, > 0.
  double init_fallback_window_s = 0.05;
  /// [s] a time step longer than this (and than 5 median periods: a gap, see
  /// io::contiguous_segments) restarts the filter after it as at the start, > 0: across a longer
  /// one the gyroscope cannot be integrated. Shorter gaps (dropped samples) are predicted across.
  double restart_after_gap_s = 0.25;
  /// Detector for the initial rest (batch estimator only).
  StationaryOptions stationary = {};

  // --- time update ------------------------------------------------------------------------
  /// [rad/s/√Hz] gyroscope white-noise density, > 0; per-sample variance is density²/T.
  /// MEMS IMUs: 0.5e-4–3e-4 (BROAD's: ~1e-4). Raised above the sensor's figure it also
  /// absorbs model errors.
  double gyr_noise_density_rad_s_sqrt_hz = 2e-4;
  /// [-] relative gyroscope scale-factor and misalignment uncertainty, ≥ 0: adds
  /// (k·|ω|)² to the per-sample rate variance, so fast rotations trust the gyroscope less.
  /// Per sample, so its effect depends on the rate (weaker at higher rates); the default was
  /// chosen at BROAD's 286 Hz.
  double gyr_scale_uncertainty = 0.005;
  /// Integrate the mean of the two samples that bound each step (second order in T, exact for
  /// an instantaneous rate as the simulator's) instead of the current sample (the thesis'
  /// q̃ ⊙ exp_q(T/2 · ω_k), which lags an instantaneous rate by ω·T/2). Off by default: real
  /// gyroscopes low-pass internally, so their sample is closer to the mean over the step before
  /// it (on BROAD, bench/broad_eval.py, the mid-point raises the 6D inclination error from
  /// 0.69° to 0.85°).
  bool gyr_midpoint = false;

  // --- gyroscope bias -----------------------------------------------------------------------
  /// Estimate the gyroscope bias as three more states (6-state EKF); otherwise it stays at its
  /// initial value (3-state EKF of the thesis).
  bool estimate_bias = true;
  /// [rad/s] prior std of each bias component when no initial rest gives one, > 0.
  double bias_initial_std_rad_s = 0.01;
  /// [rad/s/√s] bias random walk, ≥ 0.
  double bias_random_walk_rad_s_sqrt_s = 1e-4;

  // --- accelerometer ----------------------------------------------------------------------
  /// [-] gate of thesis 6.6.3: the accelerometer measurement used (the low-passed specific
  /// force by default, which is rarely off by 5 %; raw samples with acc_lowpass_tau_s = 0) is
  /// used only when | |y| − |g| | ≤ gate·|g|, > 0.
  double acc_gate_rel = 0.05;
  /// [s] time constant of the low-pass applied to the specific force in the gyroscope's
  /// strapdown frame before the update, ≥ 0; 0 feeds raw samples (the thesis). Averaging in
  /// a frame that turns with the gyroscope removes accelerations of translation and vibration,
  /// which average to zero, but keeps gravity (Laidig & Seel 2023, VQF).
  double acc_lowpass_tau_s = 2.0;
  /// [m/s²/√Hz] noise density of the accelerometer measurement used in the update, > 0;
  /// per-sample variance density²/T, so the information per second does not depend on the
  /// rate. It covers what the low-pass leaves of translation and vibration (and, with
  /// acc_lowpass_tau_s = 0, the raw sensor noise: MEMS 1e-3–3e-3).
  double acc_noise_density_m_s2_sqrt_hz = 0.015;

  // --- rest detection -----------------------------------------------------------------------
  /// Detect rest in the stream and update the bias from the gyroscope while at rest.
  bool rest_detection = true;
  /// [rad/s] rest: |gyr − low-passed gyr| stays below this, > 0 (VQF's 2°/s).
  double rest_gyr_deviation_max_rad_s = 0.035;
  /// [rad/s] rest: |low-passed gyr| (bias + motion) stays below this, > 0.
  double rest_gyr_max_rad_s = 0.2;
  /// [m/s²] rest: |acc − low-passed acc| stays below this, > 0.
  double rest_acc_deviation_max_m_s2 = 0.5;
  /// [s] rest is declared after this long below the thresholds, > 0.
  double rest_min_duration_s = 1.5;
  /// [s] time constant of the rest detector's low-pass, > 0.
  double rest_filter_tau_s = 0.5;
  /// [rad/s] floor added to the per-sample gyroscope noise in the rest update, ≥ 0: the
  /// sensor is never perfectly still on a hand or a table that vibrates (per sample, so the
  /// rest information per second grows with the rate).
  double rest_gyr_noise_floor_rad_s = 0.002;

  // --- magnetometer -------------------------------------------------------------------------
  /// [rad/√Hz] noise density of the heading measurement (kHeading), > 0; per-sample
  /// variance density²/T. Far above the sensor's own noise: indoor fields are distorted by a
  /// few degrees wherever the sensor goes, so the heading follows the magnetometer slowly
  /// (a time constant of tens of seconds) and the gyroscope in between.
  double mag_heading_noise_density_rad_sqrt_hz = 0.03;
  /// [µT/√Hz] noise density of each magnetometer axis (kVector), > 0.
  double mag_noise_density_uT_sqrt_hz = 0.1;
  /// Reject magnetometer samples whose norm or dip angle disagree with the reference.
  bool mag_rejection = true;
  /// [-] disturbed when | |m| − ref | > tol · ref, > 0.
  double mag_norm_tolerance_rel = 0.1;
  /// [deg] disturbed when |dip − ref dip| > tol, > 0.
  double mag_dip_tolerance_deg = 10.0;
  /// [s] after a disturbance, updates resume once the field agrees for this long, ≥ 0.
  double mag_min_undisturbed_s = 0.5;
  /// [s] a field that disagrees with the reference but keeps its own norm and dip for this
  /// long while the sensor turns becomes the new reference (a new room, a new desk), > 0.
  double mag_new_reference_s = 20.0;
  /// [rad/s] the sensor "turns" above this rate, ≥ 0 (VQF's 20°/s).
  double mag_new_reference_min_rate_rad_s = 0.35;

  // --- batch only ---------------------------------------------------------------------------
  /// Run the RTS smoother after the filter (offline use; the result is no longer causal).
  bool smooth = false;

  /// @brief The plain filter of thesis 3.2: raw accelerometer, fixed noise, 3 states, the
  ///        full magnetometer vector, no rest detection or disturbance rejection.
  [[nodiscard]] static OrientationOptions thesis();

  /// @brief Throws mova::ConfigError naming the violated constraint and its value.
  void validate() const;

  /// @brief Sets a numeric or boolean member by its name (the CLI's `--param name=value`).
  /// @throws mova::ConfigError for an unknown name (listing the valid ones) or a bad value
  void set(std::string_view name, std::string_view value);
  /// @brief Names accepted by set(), comma-separated.
  [[nodiscard]] static std::string settable_names();
};

}  // namespace mova::orientation
