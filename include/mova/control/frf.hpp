#pragma once
/// @file
/// @brief Frequency response function of a controller in closed loop by the joint input–output
/// method, thesis (2.44): H(iω) = −S_dT(iω) S_dφ(iω)⁻¹ from Welch cross-spectra with the
/// external disturbance d.

#include <Eigen/Core>
#include <vector>

#include "mova/signal/welch.hpp"

namespace mova::control {

/// @brief Options of the joint input–output FRF estimate.
struct FrfOptions {
  /// Welch options of every cross spectrum. The default (rectangular window, segment 0 → one
  /// period of the multisine given to estimate_frf, no overlap, no detrend) has no leakage at
  /// the harmonics of a periodic excitation. nfft 0 means nfft = the segment length here (not
  /// Welch's power of two), so that every harmonic of the period is a bin.
  signal::WelchOptions welch{signal::WindowType::kRectangular,
                             0,
                             0.0,
                             0,
                             signal::DetrendType::kNone,
                             signal::DetrendType::kNone,
                             signal::SpectralScaling::kDensity};
  double skip_s = 0.0;  ///< [s] ≥ 0 leading samples left out (the start-up transient)
  /// [s] times at which the excitation changes (7.3: 40 s, where d2 changes sign). Each Welch
  /// segment that overlaps [t, t + one segment) is left out: the loop is still settling there,
  /// and its transient leaks into every bin (most visibly where the response is weak).
  std::vector<double> settle_after_s;

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief An FRF at a set of frequencies.
struct FrequencyResponse {
  Eigen::VectorXd f_hz;             ///< K frequencies [Hz] (the Welch bins nearest the request)
  std::vector<Eigen::MatrixXcd> H;  ///< K matrices n_out × n_in, with T = −H φ at each f
  Eigen::VectorXd condition;        ///< K condition numbers σ_max/σ_min of S_dφ (large: d does
                                    ///< not excite φ there; ∞ with H all NaN when σ_min = 0)
  Eigen::Index segments = 0;        ///< Welch segments averaged
};

/// @brief Joint input–output estimate (2.44) of the controller T = −H φ operating in closed loop,
/// from the disturbance d, the controller output T and its input φ, all sampled together.
/// With S_xy = Welch csd (conj(X)·Y, SciPy's convention) collected in m×n matrices
/// S_dT[i,j] = S(d_i, T_j), S_dφ[i,j] = S(d_i, φ_j): Hᵀ = −S_dφ⁺ S_dT (least squares when
/// m > n), which for one channel is H = −S_dT / S_dφ, the thesis' (2.44).
/// @param d N × m disturbance (m ≥ n; m = n for the thesis' square design)
/// @param T N × n controller output
/// @param phi N × n controller input
/// @param fs_hz sampling rate [Hz] > 0
/// @param f_hz frequencies [Hz] to report (each taken at its nearest Welch bin); typically the
///        multisine's excited frequencies
/// @param segment_samples Welch segment length used when options.welch.segment_samples is 0
///        (pass one multisine period in samples)
/// @param options Welch options and transient skip
/// @throws InputError for mismatched lengths, non-finite samples, too few samples after the
///         skip for one segment; ConfigError for m < n
[[nodiscard]] FrequencyResponse estimate_frf(const Eigen::Ref<const Eigen::MatrixXd>& d,
                                             const Eigen::Ref<const Eigen::MatrixXd>& T,
                                             const Eigen::Ref<const Eigen::MatrixXd>& phi,
                                             double fs_hz,
                                             const Eigen::Ref<const Eigen::VectorXd>& f_hz,
                                             Eigen::Index segment_samples,
                                             const FrfOptions& options = {});

}  // namespace mova::control
