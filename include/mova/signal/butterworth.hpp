#pragma once
/// @file
/// @brief Butterworth low- and high-pass design in second-order sections and zero-phase
/// (forward-backward) filtering, as scipy.signal.butter(..., output='sos') and
/// scipy.signal.sosfiltfilt; the tremor pipeline's 2 Hz low-pass at 100 Hz is order 4.

#include <Eigen/Core>

namespace mova::signal {

/// @brief Second-order sections, one row [b0 b1 b2 a0 a1 a2] per section (SciPy's sos layout):
/// section s is H_s(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (a0 + a1 z⁻¹ + a2 z⁻²), the filter is the
/// product of the sections, applied in row order.
using Sos = Eigen::Matrix<double, Eigen::Dynamic, 6>;

/// @brief Digital Butterworth filter of the given order, in second-order sections; equals
/// `scipy.signal.butter(order, cutoff_hz, btype='low'|'high', fs=fs_hz, output='sos')`
/// (same sections in the same order, the gain in the first section).
///
/// Design: analog prototype with poles −exp(iπm/(2N)), m = −N+1, −N+3, …, N−1; cutoff
/// pre-warped to 2·fs'·tan(π·Wn/fs') with Wn = 2·cutoff/fs and fs' = 2; low-pass or high-pass
/// transform in zero-pole-gain form; bilinear transform; poles and zeros grouped into sections
/// by SciPy's 'nearest' pairing (the poles closest to the unit circle in the last section).
/// The magnitude response is |H(f)|² = 1/(1 + (f/fc)^(2N)) in the pre-warped frequency, so
/// exactly 1/√2 at the cutoff.
/// @param order filter order N, 1 ≤ N ≤ 10; ⌈N/2⌉ sections
/// @param cutoff_hz [Hz] −3 dB frequency, 0 < cutoff_hz < fs_hz/2
/// @param fs_hz [Hz] sampling rate, finite and > 0
/// @param highpass false: low-pass (DC gain 1); true: high-pass (gain 1 at Nyquist)
/// @return ⌈N/2⌉ × 6 sections
/// @throws ConfigError for an order, cutoff or rate out of range
[[nodiscard]] Sos butterworth(int order, double cutoff_hz, double fs_hz, bool highpass = false);

/// @brief Zero-phase filtering: filter forward, then backward, each column of x; equals
/// `scipy.signal.sosfiltfilt(sos, x, axis=0)` with its defaults.
///
/// Each column is extended at both ends by odd reflection about its end samples
/// (2·x₀ − x[padlen…1] before, 2·x_{N−1} − x[N−2…N−padlen−1] after) with
/// padlen = 3·(2·n_sections + 1 − min(#{b2 = 0}, #{a2 = 0})); each pass starts from the
/// steady state of a step (SciPy's sosfilt_zi) scaled by the first sample it filters; the
/// extension is cut off again. The magnitude response is |H|², the phase zero.
/// @param sos filter sections (e.g. from butterworth()), ≥ 1 row, finite, a0 = 1 in every row
/// @param x N×k samples [unit], one sample per row; finite; N ≥ padlen + 1
/// @return N×k filtered samples [unit]
/// @throws ConfigError for empty or non-finite sections or a0 ≠ 1
/// @throws InputError for a signal of at most padlen samples or non-finite samples
[[nodiscard]] Eigen::MatrixXd sosfiltfilt(const Sos& sos,
                                          const Eigen::Ref<const Eigen::MatrixXd>& x);

/// @brief The padding length sosfiltfilt() uses for `sos` (SciPy's default padlen); the
/// signal must have at least sosfiltfilt_padlen(sos) + 1 samples.
[[nodiscard]] Eigen::Index sosfiltfilt_padlen(const Sos& sos);

/// @brief Steady-state initial conditions of the sections for a unit step input; equals
/// `scipy.signal.sosfilt_zi(sos)`: row s solves (I − A_s)·zi_s = B_s for the transposed direct
/// form II state of section s, scaled by the DC gain of sections 0 … s−1.
/// @param sos filter sections, a0 = 1 in every row
/// @return n_sections × 2 states
[[nodiscard]] Eigen::MatrixX2d sosfilt_zi(const Sos& sos);

}  // namespace mova::signal
