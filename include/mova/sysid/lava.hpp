#pragma once
/// @file
/// @brief Recursive LAVA (latent variable) identification, Paper III (7.2)–(7.5) after Mattsson,
/// Zachariah and Stoica (Automatica 2018): ŷ(t) = Θ φ(t) + Z γ(t), with Θ by recursive least
/// squares and Z sparse by a data-adaptive (SPICE-like) regulariser, solved by warm-started
/// cyclic coordinate descent after each sample. docs/identification.md lists the recursion.

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace mova::sysid {

/// @brief Options of Lava.
struct LavaOptions {
  int sweeps = 3;                   ///< coordinate-descent passes over Z per sample, ≥ 1
  double initial_covariance = 1e5;  ///< P(0) = p0·I of the least-squares part, > 0

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief The recursive estimator: the data's second moments, the least-squares part (Θ̄, H, P)
///        and the sparse latent part Z, updated sample by sample without allocating.
///
/// The latent residual Gram T that the descent reads is never formed; per sample the work grows
/// as nγ²/2 multiply-adds plus nγ per function Z uses, and the memory as nγ² doubles.
/// docs/identification.md (Cost) and src/sysid/lava.cpp give the recursion that makes this so.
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
  [[nodiscard]] Eigen::Index n_phi() const { return p_.rows(); }          ///< nφ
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
  Eigen::MatrixXd v_lower_;  // nγ × nγ: V's lower triangle, without the pending samples
  Eigen::MatrixXd pending_;  // nγ × 32: ẽ of the samples not yet in v_lower_
  Eigen::Index pending_count_ = 0;
  Eigen::VectorXd v_diagonal_;              // nγ: V's diagonal, current
  std::vector<Eigen::VectorXd> v_columns_;  // nγ: V[:, j] for j in active_, but for the
                                            // pending samples from applied_[j] on
  std::vector<Eigen::Index> applied_;       // nγ: how many pending samples column j has had
  std::vector<Eigen::Index> active_;        // the functions whose column is kept
  std::vector<Eigen::Index> last_used_;     // nγ: last sample Z used function j; −1 if not kept
  Eigen::MatrixXd vz_;                      // nγ × ny: column i is V zᵢ (zᵢ row i of Z)

  // The per-sample work vectors (lava.cpp), allocated once; a copy of Lava gets its own.
  struct Scratch;
  class ScratchBuffers {
   public:
    ScratchBuffers();
    ScratchBuffers(const ScratchBuffers& other);
    ScratchBuffers& operator=(const ScratchBuffers& other);
    ScratchBuffers(ScratchBuffers&& other) noexcept;
    ScratchBuffers& operator=(ScratchBuffers&& other) noexcept;
    ~ScratchBuffers();
    [[nodiscard]] Scratch& get() const { return *buffers_; }

   private:
    std::unique_ptr<Scratch> buffers_;
  };
  ScratchBuffers scratch_;
};

}  // namespace mova::sysid
