#include "mova/control/lti.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "../core/option_checks.hpp"

namespace mova::control {
namespace {

using detail::got;
using detail::number;
using detail::require;
using detail::shape;
using Complex = std::complex<double>;

// Tolerances of the CARE checks, relative to the norm of the matrix concerned. The rank tests
// use 1e-8 rather than a few eps because an eigenvalue that is computed with error δ leaves
// σ_min([A − λI, B]) ≈ δ, and a mode that weakly controllable would need a gain ~1e8 anyway.
constexpr double kRankTolerance = 1e-8;
constexpr double kAxisTolerance = 1e-8;  // |Re λ| below this·‖H‖_F counts as on the axis
constexpr double kSymmetryTolerance = 1e-10;
constexpr double kResidualLimit = 1e-8;  // documented in lti.hpp
constexpr double kMinReciprocalCondition = 1e-12;

std::string complex_text(Complex z) {
  return number(z.real()) + (z.imag() < 0 ? " - " : " + ") + number(std::abs(z.imag())) + "i";
}

void require_square(const Eigen::MatrixXd& x, const std::string& name) {
  require(x.rows() >= 1 && x.rows() == x.cols(), name + " must be square and non-empty, got " +
                                                     shape(x) +
                                                     ". Fix: pass the n x n state matrix");
  detail::require_finite_matrix(x, name);
}

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A, false);
  require(solver.info() == Eigen::Success,
          "the eigenvalue iteration of a " + shape(A) +
              " matrix did not converge. Fix: check the matrix for extreme scaling");
  return solver.eigenvalues();
}

double smallest_singular_value(const Eigen::MatrixXcd& M) {
  const Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M);
  const Eigen::VectorXd& s = svd.singularValues();
  return s.size() == 0 ? 0.0 : s(s.size() - 1);
}

// X scaled to Frobenius norm `target` (0 stays 0): the PBH rank tests below do not depend on
// how B or Q is scaled, so they are made comparable with A first.
Eigen::MatrixXcd scaled_to(const Eigen::MatrixXd& X, double target) {
  const double norm = X.norm();
  if (norm == 0.0) return Eigen::MatrixXcd::Zero(X.rows(), X.cols());
  return (X * (target / norm)).cast<Complex>();
}

// Popov–Belevitch–Hautus tests that explain why the Hamiltonian method cannot work: an
// unstable or marginal mode that B cannot move makes (A, B) not stabilisable; a mode on the
// imaginary axis that Q does not see puts an eigenvalue of the Hamiltonian on the axis.
void check_stabilisable_and_detectable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                       const Eigen::MatrixXd& Q) {
  const Eigen::Index n = A.rows();
  const double a = A.norm() > 0.0 ? A.norm() : 1.0;
  const Eigen::MatrixXcd Bn = scaled_to(B, a);
  const Eigen::MatrixXcd Qn = scaled_to(Q, a);
  const Eigen::VectorXcd lambda = eigenvalues(A);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Complex l = lambda(k);
    if (l.real() < -kRankTolerance * a) continue;  // strictly stable: needs no control
    const Eigen::MatrixXcd shifted = A.cast<Complex>() - l * Eigen::MatrixXcd::Identity(n, n);
    Eigen::MatrixXcd AB(n, n + Bn.cols());
    AB << shifted, Bn;
    if (smallest_singular_value(AB) <= kRankTolerance * a) {
      throw ConfigError(
          "the CARE has no stabilising solution: (A, B) is not stabilisable, the mode lambda = " +
          complex_text(l) +
          " of A (real part >= 0) is uncontrollable (PBH test: rank [A - lambda I, B] < n). "
          "Fix: add an actuator (a column of B) that moves this mode, or remove the mode from "
          "the model");
    }
    if (std::abs(l.real()) <= kRankTolerance * a) {
      Eigen::MatrixXcd AQ(2 * n, n);
      AQ << shifted, Qn;
      if (smallest_singular_value(AQ) <= kRankTolerance * a) {
        throw ConfigError(
            "the CARE has no stabilising solution: the mode lambda = " + complex_text(l) +
            " of A on the imaginary axis is not seen by Q ((A, Q) is not detectable there: "
            "rank [A - lambda I; Q] < n), so the Hamiltonian has an eigenvalue on the imaginary "
            "axis. Fix: weight this mode in Q (e.g. a positive diagonal Q)");
      }
    }
  }
}

// Swaps the adjacent diagonal entries j and j+1 of the upper-triangular complex Schur factor T
// (H = U T U*) by one Givens rotation Z, T ← Zᴴ T Z, U ← U Z: the first column of Z is the
// eigenvector (t12, t22 − t11) of the 2×2 block for t22, so Zᴴ [[t11, t12], [0, t22]] Z is
// upper triangular with t22 first (the step of LAPACK's ztrexc).
void swap_adjacent(Eigen::MatrixXcd& T, Eigen::MatrixXcd& U, Eigen::Index j) {
  const Complex t11 = T(j, j);
  const Complex t22 = T(j + 1, j + 1);
  if (t11 == t22) return;  // equal eigenvalues: nothing to reorder
  const Complex x = T(j, j + 1);
  const Complex y = t22 - t11;
  const double r = std::hypot(std::abs(x), std::abs(y));  // > 0 since y ≠ 0
  const Complex c = x / r;
  const Complex s = y / r;
  // Z = [[c, −conj(s)], [s, conj(c)]], unitary.
  const Eigen::Index N = T.rows();
  for (Eigen::Index col = j; col < N; ++col) {  // rows j, j+1 ← Zᴴ · rows
    const Complex a = T(j, col);
    const Complex b = T(j + 1, col);
    T(j, col) = std::conj(c) * a + std::conj(s) * b;
    T(j + 1, col) = -s * a + c * b;
  }
  auto rotate_columns = [&](Eigen::MatrixXcd& M, Eigen::Index rows) {
    for (Eigen::Index row = 0; row < rows; ++row) {  // columns j, j+1 ← columns · Z
      const Complex a = M(row, j);
      const Complex b = M(row, j + 1);
      M(row, j) = a * c + b * s;
      M(row, j + 1) = -a * std::conj(s) + b * std::conj(c);
    }
  };
  rotate_columns(T, j + 2);
  rotate_columns(U, U.rows());
  // Exact in exact arithmetic; set so that rounding does not leave a subdiagonal entry.
  T(j + 1, j) = 0.0;
  T(j, j) = t22;
  T(j + 1, j + 1) = t11;
}

// The solution X of the Lyapunov equation M X + X Mᵀ = −C for a real M whose eigenvalues
// λ_i satisfy λ_i + conj(λ_j) ≠ 0 (here M = (A − S P)ᵀ, stable), by Bartels–Stewart on the
// complex Schur form M = W T Wᴴ: T Y + Y Tᴴ = −Wᴴ C W is solved entry by entry from the
// bottom-right corner, then X = W Y Wᴴ.
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& M, const Eigen::MatrixXd& C) {
  const Eigen::ComplexSchur<Eigen::MatrixXd> schur(M);
  require(schur.info() == Eigen::Success,
          "the complex Schur iteration of the closed-loop matrix did not converge. Fix: scale A, "
          "B, Q and R to similar magnitudes");
  const Eigen::MatrixXcd& T = schur.matrixT();
  const Eigen::MatrixXcd& W = schur.matrixU();
  const Eigen::MatrixXcd rhs = -(W.adjoint() * C.cast<Complex>() * W);
  const Eigen::Index n = M.rows();
  Eigen::MatrixXcd Y = Eigen::MatrixXcd::Zero(n, n);
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    for (Eigen::Index j = n - 1; j >= 0; --j) {
      Complex sum = rhs(i, j);
      for (Eigen::Index k = i + 1; k < n; ++k) sum -= T(i, k) * Y(k, j);
      for (Eigen::Index k = j + 1; k < n; ++k) sum -= Y(i, k) * std::conj(T(j, k));
      Y(i, j) = sum / (T(i, i) + std::conj(T(j, j)));
    }
  }
  const Eigen::MatrixXd X = (W * Y * W.adjoint()).real();
  return 0.5 * (X + X.transpose());
}

}  // namespace

DiscreteSystem zero_order_hold(const LinearSystem& system, double sample_time_s) {
  const Eigen::MatrixXd& A = system.A;
  const Eigen::MatrixXd& B = system.B;
  require_square(A, "the state matrix A");
  require(B.rows() == A.rows(), "the input matrix B must have as many rows as A (" +
                                    std::to_string(A.rows()) + "), got " + shape(B) +
                                    ". Fix: pass B as n x m, one column per input");
  detail::require_finite_matrix(B, "the input matrix B");
  detail::require_positive(sample_time_s, "the sample time Ts [s]", "pass 1/fs in seconds");
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  // exp([[A, B], [0, 0]] Ts) = [[F, G], [0, I]]: F = e^{A Ts} and G = ∫₀^Ts e^{A s} ds B in one
  // exponential, without inverting A (which may be singular, e.g. integrators).
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * sample_time_s;
  M.topRightCorner(n, m) = B * sample_time_s;
  const Eigen::MatrixXd E = M.exp();
  DiscreteSystem out;
  out.F = E.topLeftCorner(n, n);
  out.G = E.topRightCorner(n, m);
  out.sample_time_s = sample_time_s;
  return out;
}

double spectral_abscissa(const Eigen::MatrixXd& A) {
  require_square(A, "the matrix of spectral_abscissa");
  return eigenvalues(A).real().maxCoeff();
}

double spectral_radius(const Eigen::MatrixXd& F) {
  require_square(F, "the matrix of spectral_radius");
  return eigenvalues(F).cwiseAbs().maxCoeff();
}

namespace {

// The weights, symmetrised after the checks that they were symmetric to rounding.
struct CareWeights {
  Eigen::MatrixXd Qs;  ///< (Q + Qᵀ)/2, positive semi-definite
  Eigen::MatrixXd Rs;  ///< (R + Rᵀ)/2, positive definite
};

CareWeights check_care_problem(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                               const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  require_square(A, "the CARE state matrix A");
  const Eigen::Index n = A.rows();
  require(B.rows() == n && B.cols() >= 1,
          "the CARE input matrix B must be " + std::to_string(n) + " x m with m >= 1, got " +
              shape(B) + ". Fix: pass B with one row per state and one column per input");
  const Eigen::Index m = B.cols();
  require(Q.rows() == n && Q.cols() == n,
          "the CARE state weight Q must be " + std::to_string(n) + " x " + std::to_string(n) +
              " like A, got " + shape(Q) + ". Fix: pass one weight row/column per state");
  require(R.rows() == m && R.cols() == m, "the CARE input weight R must be " + std::to_string(m) +
                                              " x " + std::to_string(m) +
                                              " (one row/column per column of B), got " + shape(R) +
                                              ". Fix: pass one weight per input");
  detail::require_finite_matrix(B, "the CARE input matrix B");
  detail::require_finite_matrix(Q, "the CARE state weight Q");
  detail::require_finite_matrix(R, "the CARE input weight R");
  require((Q - Q.transpose()).norm() <= kSymmetryTolerance * Q.norm(),
          "the CARE state weight Q must be symmetric, ||Q - Q^T||_F / ||Q||_F" +
              got((Q - Q.transpose()).norm() / Q.norm()) + ". Fix: pass (Q + Q^T)/2");
  require((R - R.transpose()).norm() <= kSymmetryTolerance * R.norm(),
          "the CARE input weight R must be symmetric, ||R - R^T||_F / ||R||_F" +
              got((R - R.transpose()).norm() / R.norm()) + ". Fix: pass (R + R^T)/2");
  CareWeights out{0.5 * (Q + Q.transpose()), 0.5 * (R + R.transpose())};
  const Eigen::MatrixXd& Qs = out.Qs;
  const Eigen::MatrixXd& Rs = out.Rs;

  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> r_eig(Rs, Eigen::EigenvaluesOnly);
  const double r_min = r_eig.eigenvalues()(0);
  const double r_max = r_eig.eigenvalues()(m - 1);
  require(r_min > 1e-14 * std::abs(r_max) && r_min > 0.0,
          "the CARE input weight R must be positive definite, its smallest eigenvalue is " +
              number(r_min) + " (largest " + number(r_max) +
              "). Fix: give every input a positive cost, e.g. R = r I with r > 0");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> q_eig(Qs, Eigen::EigenvaluesOnly);
  const double q_min = q_eig.eigenvalues()(0);
  require(q_min >= -1e-12 * q_eig.eigenvalues().cwiseAbs().maxCoeff(),
          "the CARE state weight Q must be positive semi-definite, its smallest eigenvalue is " +
              number(q_min) + ". Fix: pass Q = C^T C or a non-negative diagonal");
  return out;
}

// The first n Schur vectors of the Hamiltonian H (2n × 2n), reordered so that they span its
// stable invariant subspace.
Eigen::MatrixXcd stable_schur_vectors(const Eigen::MatrixXd& H, Eigen::Index n) {
  const Eigen::ComplexSchur<Eigen::MatrixXd> schur(H);
  require(schur.info() == Eigen::Success,
          "the complex Schur iteration of the " + std::to_string(2 * n) + "x" +
              std::to_string(2 * n) +
              " CARE Hamiltonian did not converge. Fix: scale A, B, Q and R to similar "
              "magnitudes");
  Eigen::MatrixXcd T = schur.matrixT();
  Eigen::MatrixXcd U = schur.matrixU();

  const double axis = kAxisTolerance * H.norm();
  Eigen::Index stable = 0;
  for (Eigen::Index k = 0; k < 2 * n; ++k) {
    const Complex l = T(k, k);
    if (std::abs(l.real()) <= axis) {
      throw ConfigError(
          "the CARE has no stabilising solution: the Hamiltonian has the eigenvalue " +
          complex_text(l) +
          " on the imaginary axis, so (A, B) has an uncontrollable or (A, Q) an unobservable "
          "mode there (numerically). Fix: make every marginal mode controllable through B and "
          "weighted in Q");
    }
    if (l.real() < 0.0) ++stable;
  }
  require(stable == n,
          "the CARE Hamiltonian has " + std::to_string(stable) +
              " eigenvalues with negative real part instead of n = " + std::to_string(n) +
              " (it is not numerically Hamiltonian). Fix: scale A, B, Q and R to "
              "similar magnitudes");

  // Reorder the Schur form so that the n stable eigenvalues come first, each moved up by
  // adjacent swaps past the unstable ones before it; the first n Schur vectors then span the
  // stable invariant subspace.
  Eigen::Index placed = 0;
  for (Eigen::Index k = 0; k < 2 * n; ++k) {
    if (T(k, k).real() < 0.0) {
      for (Eigen::Index j = k; j > placed; --j) swap_adjacent(T, U, j - 1);
      ++placed;
    }
  }
  for (Eigen::Index k = 0; k < 2 * n; ++k) {
    MOVA_ENSURE((T(k, k).real() < 0.0) == (k < n), "the reordered Schur form is not ordered");
  }
  return U;
}

// The stable subspace span[U11; U21] as the graph [I; P]: P = U21 U11⁻¹, symmetrised.
Eigen::MatrixXd riccati_solution(const Eigen::MatrixXcd& U, Eigen::Index n) {
  const Eigen::MatrixXcd U11 = U.topLeftCorner(n, n);
  const Eigen::MatrixXcd U21 = U.bottomLeftCorner(n, n);
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(U11.transpose());
  require(lu.rcond() > kMinReciprocalCondition,
          "the CARE has no stabilising solution: the stable Schur vectors have a singular upper "
          "block U11 (reciprocal condition " +
              number(lu.rcond()) +
              "), so the stable subspace is not a graph [I; P]. Fix: check that (A, B) is "
              "stabilisable and scale A, B, Q and R to similar magnitudes");
  // P = U21 U11⁻¹ ⇔ U11ᵀ Pᵀ = U21ᵀ.
  const Eigen::MatrixXd P_raw = lu.solve(U21.transpose()).transpose().real();
  return 0.5 * (P_raw + P_raw.transpose());
}

struct RefinedSolution {
  Eigen::MatrixXd P;
  Eigen::MatrixXd residual;  ///< Aᵀ P + P A − P S P + Q
};

// One Newton (Kleinman) step: the Schur vectors carry rounding errors of order eps·‖H‖ that
// a large P amplifies in the residual; the correction Δ of (A − S P)ᵀ Δ + Δ (A − S P) =
// −residual removes them (quadratic convergence), and is kept only if it helps.
RefinedSolution newton_refined(const Eigen::MatrixXd& A, const Eigen::MatrixXd& S,
                               const Eigen::MatrixXd& Qs, Eigen::MatrixXd P) {
  auto residual_of = [&](const Eigen::MatrixXd& X) -> Eigen::MatrixXd {
    return A.transpose() * X + X * A - X * S * X + Qs;
  };
  RefinedSolution out{std::move(P), {}};
  out.residual = residual_of(out.P);
  if (spectral_abscissa(A - S * out.P) < 0.0) {
    const Eigen::MatrixXd refined =
        out.P + solve_lyapunov((A - S * out.P).transpose(), out.residual);
    const Eigen::MatrixXd refined_residual = residual_of(refined);
    if (refined.allFinite() && refined_residual.norm() < out.residual.norm()) {
      out.P = refined;
      out.residual = refined_residual;
    }
  }
  return out;
}

}  // namespace

CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const CareWeights weights = check_care_problem(A, B, Q, R);
  const Eigen::MatrixXd& Qs = weights.Qs;
  const Eigen::Index n = A.rows();

  check_stabilisable_and_detectable(A, B, Qs);

  // Hamiltonian of (2.41): its stable invariant subspace span[I; P] gives the solution.
  const Eigen::LLT<Eigen::MatrixXd> r_llt(weights.Rs);
  const Eigen::MatrixXd S = B * r_llt.solve(B.transpose());
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A, -S, -Qs, -A.transpose();

  const RefinedSolution solution =
      newton_refined(A, S, Qs, riccati_solution(stable_schur_vectors(H, n), n));
  CareSolution out;
  out.P = solution.P;
  out.K = r_llt.solve(B.transpose() * out.P);  // (2.40)
  out.residual = solution.residual.norm() / std::max(1.0, Qs.norm());
  require(out.residual <= kResidualLimit,
          "the CARE solution has the relative residual " + number(out.residual) +
              " > 1e-8 (an ill-conditioned problem). Fix: scale Q and R (and the state and "
              "input units) so that their entries are of similar magnitude");
  out.closed_loop_abscissa = spectral_abscissa(A - B * out.K);
  require(out.closed_loop_abscissa < 0.0,
          "the CARE solution does not stabilise A - B K (spectral abscissa " +
              number(out.closed_loop_abscissa) +
              " >= 0). Fix: check that (A, B) is stabilisable and (A, Q) detectable");
  return out;
}

}  // namespace mova::control
