#pragma once
/// @file
/// @brief Recursive LAVA (latent variable) identification, Paper III (7.2)–(7.5) after Mattsson,
/// Zachariah and Stoica (Automatica 2018): ŷ(t) = Θ φ(t) + Z γ(t), with Θ by recursive least
/// squares and Z sparse by a data-adaptive (SPICE-like) regulariser, solved by warm-started
/// cyclic coordinate descent after each sample. docs/identification.md lists the recursion.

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
/// T = Ψγγ − ΨφγᵀH − HᵀΨφγ + HᵀΨφφH, whose definition costs O(nφ nγ²) per sample, is never
/// formed: with H the recursive least-squares fit of γ on φ from H(0) = 0, P(0) = p0·I, it
/// equals V − HᵀH/p0 with V = Ψγγ − ΨφγᵀPΨφγ, the fit's regularised cost (its residual Gram
/// plus HᵀH/p0), which has an exact rank-one recursion (docs/identification.md). The descent
/// reads T's diagonal, T z and the columns of the functions Z uses. V's diagonal and V z are
/// kept current every sample; V's lower triangle, and the columns kept whole for Z, take the
/// samples 32 at a time (a column earlier when the descent reads it), so that the O(nγ²) part
/// runs at the processor's speed rather than the memory's. Per sample: nγ²/2 multiply-adds for
/// the triangle, about nγ·|kept| to keep the columns, and sweeps · nγ · |changed| for the
/// descent. Memory: nγ² doubles for the triangle, 32·nγ for the waiting samples and nγ per
/// kept column (625 functions: 3.1 MB + 160 kB + 5 kB a column).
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
  /// @brief The latent residual Gram T = V − HᵀH/p0 (nγ × nγ), from the recursion's V.
  [[nodiscard]] Eigen::MatrixXd latent_gram() const;
  [[nodiscard]] Eigen::Index n_phi() const { return p_.rows(); }    ///< nφ
  [[nodiscard]] Eigen::Index n_gamma() const { return v_lower_.rows(); }  ///< nγ
  /// @brief Functions whose column of V is kept whole now (those Z uses or used lately).
  [[nodiscard]] Eigen::Index kept_columns() const {
    return static_cast<Eigen::Index>(active_.size());
  }

 private:
  void update_z(Eigen::Index output);
  void activate(Eigen::Index column);
  void flush_pending();
  void bring_up_to_date(Eigen::Index column, double* y, double a);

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
  Eigen::MatrixXd v_lower_;     // nγ × nγ: V's lower triangle, without the pending samples
  Eigen::MatrixXd pending_;     // nγ × 32: ẽ of the samples not yet in v_lower_
  Eigen::Index pending_count_ = 0;
  Eigen::VectorXd v_diagonal_;  // nγ: V's diagonal, current
  std::vector<Eigen::VectorXd> v_columns_;  // nγ: V[:, j] for j in active_, but for the
                                            // pending samples from applied_[j] on
  std::vector<Eigen::Index> applied_;       // nγ: how many pending samples column j has had
  std::vector<Eigen::Index> active_;        // the functions whose column is kept
  std::vector<Eigen::Index> last_used_;     // nγ: last sample Z used function j; −1 if not kept
  Eigen::MatrixXd vz_;                      // nγ × ny: column i is V zᵢ (zᵢ row i of Z)
  // Per-sample scratch, kept to avoid allocations.
  Eigen::VectorXd p_phi_, k_, residual_, zeta_, rho_, weight_sq_, t_diagonal_, h_norm_;
  Eigen::VectorXd theta_row_, psi_phi_theta_, lin_residual_, hz_, hu_, y_error_;
};

}  // namespace mova::sysid
