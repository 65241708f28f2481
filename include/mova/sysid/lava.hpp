#pragma once
/// @file
/// @brief Recursive LAVA (latent variable) identification, Paper III (7.2)–(7.5) after Mattsson,
/// Zachariah and Stoica (Automatica 2018): ŷ(t) = Θ φ(t) + Z γ(t), with Θ by recursive least
/// squares and Z sparse by a data-adaptive (SPICE-like) regulariser, solved by warm-started
/// cyclic coordinate descent after each sample. The recursion is methods.md §8's.

#include <Eigen/Core>
#include <vector>

namespace mova::sysid {

/// @brief Options of Lava.
struct LavaOptions {
  int sweeps = 3;                   ///< coordinate-descent passes over Z per sample, ≥ 1
  double initial_covariance = 1e5;  ///< P(0) = p0·I of the least-squares part, > 0

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief The estimator's state: the data's second moments, the least-squares part and Z.
///
/// Per sample it costs one symmetric rank-2 update of the latent residual Gram T (nγ²/2
/// multiply-adds on its lower triangle) plus O(sweeps · nγ · |active|) for the coordinate
/// descent, |active| the columns of Z that are non-zero. T is kept up to date instead of
/// being formed from its definition T = Ψγγ − ΨφγᵀH − HᵀΨφγ + HᵀΨφφH, which costs O(nφ nγ²):
/// with H the recursive least-squares fit of γ on φ from H(0) = 0, P(0) = p0·I, the definition
/// equals V − HᵀH/p0 with V = Ψγγ − ΨφγᵀPΨφγ, the fit's regularised cost (its residual Gram
/// plus HᵀH/p0), and both parts have exact rank-one recursions (docs/identification.md). Only the lower triangle of T is kept, and
/// the whole column for the functions in use, which the descent reads. Memory: nγ² doubles
/// for T (625 functions: 3.1 MB).
class Lava {
 public:
  /// @param n_phi nφ ≥ 1, @param n_gamma nγ ≥ 0 (0: plain recursive least squares),
  /// @param n_outputs ny ≥ 1
  Lava(Eigen::Index n_phi, Eigen::Index n_gamma, Eigen::Index n_outputs,
       const LavaOptions& options = {});

  /// @brief One sample: φ(t), γ(t) from data up to t − 1 (and the current inputs), y(t).
  void update(const Eigen::Ref<const Eigen::VectorXd>& phi,
              const Eigen::Ref<const Eigen::VectorXd>& gamma,
              const Eigen::Ref<const Eigen::VectorXd>& y);

  /// @brief Θ = Θ̄ − Z Hᵀ (ny × nφ): the linear part once the latent part is accounted for.
  [[nodiscard]] Eigen::MatrixXd theta() const;
  /// @brief Z (ny × nγ).
  [[nodiscard]] const Eigen::MatrixXd& z() const { return z_; }
  /// @brief Samples seen.
  [[nodiscard]] Eigen::Index samples() const { return n_; }
  /// @brief Ψφφ = Σ φφᵀ: the ARX normal matrix (its conditioning tells whether Θ is determined).
  [[nodiscard]] const Eigen::MatrixXd& phi_gram() const { return psi_phi_phi_; }
  /// @brief The latent residual Gram T (nγ × nγ), as maintained recursively (a copy).
  [[nodiscard]] Eigen::MatrixXd latent_gram() const;
  [[nodiscard]] Eigen::Index n_phi() const { return p_.rows(); }    ///< nφ
  [[nodiscard]] Eigen::Index n_gamma() const { return t_.rows(); }  ///< nγ

 private:
  void update_z(Eigen::Index output);
  void activate(Eigen::Index column);

  LavaOptions options_;
  Eigen::Index n_ = 0;
  Eigen::MatrixXd psi_phi_phi_;           // nφ × nφ
  Eigen::MatrixXd psi_phi_gamma_;         // nφ × nγ
  Eigen::MatrixXd psi_phi_y_;             // nφ × ny
  Eigen::MatrixXd psi_gamma_y_;           // nγ × ny
  Eigen::VectorXd psi_yy_;                // ny: the diagonal of Ψyy
  Eigen::VectorXd psi_gamma_gamma_diag_;  // nγ: the diagonal of Ψγγ (the weights w)
  Eigen::MatrixXd p_;                     // nφ × nφ
  Eigen::MatrixXd h_;                     // nφ × nγ
  Eigen::MatrixXd theta_bar_;             // ny × nφ
  Eigen::MatrixXd z_;                     // ny × nγ
  Eigen::MatrixXd t_;         // nγ × nγ: the lower triangle, and whole columns where active_
  std::vector<char> active_;  // nγ: column j of t_ is whole (Z uses function j)
  Eigen::MatrixXd tz_;        // nγ × ny: column i is T zᵢ (zᵢ row i of Z)
  // Per-sample scratch, kept to avoid allocations.
  Eigen::VectorXd p_phi_, k_, residual_, h_k_, rank2_, zeta_, rho_, weight_sq_;
  Eigen::VectorXd theta_row_, psi_phi_theta_, lin_residual_;
};

}  // namespace mova::sysid
