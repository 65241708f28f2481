#pragma once
/// @file
/// @brief Linear time-invariant systems: zero-order-hold discretisation, stability, and the
/// LQ controller by the continuous algebraic Riccati equation (thesis (2.38)–(2.41)).

#include <Eigen/Core>

namespace mova::control {

/// @brief Continuous-time state-space model ẋ = A x + B u, thesis (2.25).
struct LinearSystem {
  Eigen::MatrixXd A;  ///< n×n state matrix
  Eigen::MatrixXd B;  ///< n×m input matrix
};

/// @brief Discrete-time model x(t+1) = F x(t) + G u(t), thesis (7.13).
struct DiscreteSystem {
  Eigen::MatrixXd F;         ///< n×n
  Eigen::MatrixXd G;         ///< n×m
  double sample_time_s = 0;  ///< [s] the step the model was discretised with
};

/// @brief Zero-order-hold discretisation: F = e^{A Ts}, G = ∫₀^Ts e^{A s} ds B, both read off
/// the exponential of the block matrix [[A, B], [0, 0]]·Ts (equals
/// `scipy.signal.cont2discrete((A, B, C, D), Ts, method='zoh')`).
/// @param system continuous model; A square, B with as many rows
/// @param sample_time_s [s] > 0
/// @throws ConfigError for mismatched shapes, non-finite entries or Ts ≤ 0
[[nodiscard]] DiscreteSystem zero_order_hold(const LinearSystem& system, double sample_time_s);

/// @brief Largest real part of the eigenvalues of A [1/s] (< 0: asymptotically stable).
[[nodiscard]] double spectral_abscissa(const Eigen::MatrixXd& A);

/// @brief Largest modulus of the eigenvalues of F (< 1: asymptotically stable).
[[nodiscard]] double spectral_radius(const Eigen::MatrixXd& F);

/// @brief Solution of the CARE Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q = 0, thesis (2.41), and the LQ
/// gain of (2.39)–(2.40).
struct CareSolution {
  Eigen::MatrixXd P;    ///< n×n symmetric positive semi-definite stabilising solution
  Eigen::MatrixXd K;    ///< m×n gain R⁻¹ Bᵀ P; the LQ control law is u = −K x
  double residual = 0;  ///< ‖Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q‖_F / max(1, ‖Q‖_F)
  double closed_loop_abscissa = 0;  ///< spectral_abscissa(A − B K) [1/s], < 0
};

/// @brief Solves the CARE by the Schur method of the Hamiltonian matrix (Laub 1979): the
/// ordered complex Schur form of [[A, −B R⁻¹ Bᵀ], [−Q, −Aᵀ]] puts the n stable eigenvalues
/// first; with [U11; U21] their Schur vectors, P = U21 U11⁻¹ (real part, symmetrised).
/// One Newton step (a Lyapunov equation with the closed-loop matrix) then refines P when it
/// lowers the residual.
/// Matches `scipy.linalg.solve_continuous_are(A, B, Q, R)`.
/// @param A n×n, B n×m, Q n×n symmetric PSD, R m×m symmetric positive definite
/// @throws ConfigError for mismatched shapes, non-finite entries, R not positive definite, a
///         Hamiltonian with eigenvalues on the imaginary axis ((A, B) not stabilisable or
///         (A, Q) with undetectable modes there: the message says which check failed), or a
///         residual above 1e-8 (ill-conditioned: scale Q and R)
[[nodiscard]] CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                      const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

}  // namespace mova::control
