#pragma once
/// @file
/// @brief The regressors of Paper III's predictor ŷ(t) = Θ φ(t) + Z γ(t) (7.2)–(7.5): the ARX
/// regressor φ (7.3) and the latent basis γ (the Laplace-operator basis of Solin and Särkkä
/// 2014, as in Mattsson, Zachariah and Stoica 2018, or a Fourier basis).
///
/// Naming: the model's *inputs* x are what it is driven by (Paper III: the controller's input,
/// the IMU-derived states ŷ) and its *outputs* y are what it predicts (the controller output û).

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "mova/core/enum_names.hpp"

namespace mova::sysid {

/// @brief Orders of the ARX regressor (7.3):
/// φ(t) = [y(t−1)ᵀ … y(t−na)ᵀ, x(t−nk)ᵀ … x(t−nk−nb+1)ᵀ, 1]ᵀ.
struct ArxOrders {
  int na = 0;             ///< past outputs, ≥ 0 (Paper III balance: 0)
  int nb = 1;             ///< input lags, ≥ 0 (nb = 1: only x(t−nk))
  int nk = 0;             ///< delay of the first input lag, ≥ 0 ((7.3): 0)
  bool intercept = true;  ///< the trailing 1

  /// @brief Throws ConfigError naming the violated constraint (also na = nb = 0 without an
  /// intercept: an empty regressor).
  void validate() const;
  /// @brief Samples of history φ(t) needs: max(na, nk + nb − 1).
  [[nodiscard]] int max_lag() const;
  /// @brief nφ for nx inputs and ny outputs.
  [[nodiscard]] Eigen::Index size(Eigen::Index nx, Eigen::Index ny) const;
};

/// @brief φ(t) of (7.3) from inputs x (N × nx) and outputs y (N × ny); t ≥ max_lag().
void arx_regressor(const ArxOrders& orders, const Eigen::Ref<const Eigen::MatrixXd>& x,
                   const Eigen::Ref<const Eigen::MatrixXd>& y, Eigen::Index t,
                   Eigen::Ref<Eigen::VectorXd> phi);

/// @brief What the latent basis γ is a function of: the outputs y(t−1) … y(t−min(lags, na))
/// and the inputs x(t−nk) … x(t−nk−min(lags, nb)+1). The lags are capped by the linear orders,
/// so that Paper III's counts follow: balance (na, nb) = (0, 6) with lags 1 is a function of the
/// current 4 states (nγ = M⁴), servo (1, 2) with lags 2 of y(t−1) and two lags of [φ̂, φ̇̂] (M⁵).
/// @return the number of variables D (nγ = M^D)
[[nodiscard]] Eigen::Index latent_dimension(const ArxOrders& orders, int lags, Eigen::Index nx,
                                            Eigen::Index ny);

/// @brief The latent variables at sample t (t ≥ orders.max_lag()), in the order above.
void latent_variables(const ArxOrders& orders, int lags, const Eigen::Ref<const Eigen::MatrixXd>& x,
                      const Eigen::Ref<const Eigen::MatrixXd>& y, Eigen::Index t,
                      Eigen::Ref<Eigen::VectorXd> v);

/// @brief The family of basis functions.
enum class BasisKind {
  kNone,     ///< no latent part: the ARX model
  kLaplace,  ///< ϕ_j(s) = sin(π j (s + L) / (2L)) / √L, j = 1 … M: the eigenfunctions of the
             ///< Laplace operator on [−L, L] with Dirichlet boundaries (thesis 7.2.3)
  kFourier,  ///< 1/√(2L), cos(π m s / L)/√L, sin(π m s / L)/√L, m = 1, 2, …: M functions
};

/// @brief Names of BasisKind: "laplace", "fourier", "none" (core/enum_names.hpp).
inline constexpr EnumNames<BasisKind, 3> kBasisKindNames{"basis",
                                                         {{{BasisKind::kLaplace, "laplace"},
                                                           {BasisKind::kFourier, "fourier"},
                                                           {BasisKind::kNone, "none"}}}};
[[nodiscard]] constexpr const auto& enum_names(BasisKind) { return kBasisKindNames; }
[[nodiscard]] inline std::string to_string(BasisKind value) {
  return std::string(enum_name(value));
}

/// @brief A tensor-product basis γ(v) = Π_k ϕ_{j_k}((v_k − c_k)) on the box c ± L, j_1 varying
/// fastest; M^D functions.
class LatentBasis {
 public:
  LatentBasis() = default;
  /// @param centre c (D), @param half_width L (D, each > 0), @param functions M ≥ 1 per variable
  /// @throws ConfigError for bad sizes, L ≤ 0 or M^D above 10000 (the latent Gram alone would take
  /// 0.8 GB)
  LatentBasis(BasisKind kind, int functions, Eigen::VectorXd centre, Eigen::VectorXd half_width);

  /// @brief Centre c_k = mean of column k of `samples` (rows are samples), half-width
  /// L_k = scale · max|v_k − c_k| (scale 1.2–1.5: docs/identification.md). A constant column gets
  /// L_k = 1 (its functions are then constant and LAVA leaves them out).
  [[nodiscard]] static LatentBasis fit(BasisKind kind, int functions,
                                       const Eigen::Ref<const Eigen::MatrixXd>& samples,
                                       double scale = 1.3);

  [[nodiscard]] BasisKind kind() const { return kind_; }
  [[nodiscard]] int functions() const { return functions_; }               ///< M
  [[nodiscard]] Eigen::Index dimension() const { return centre_.size(); }  ///< D
  [[nodiscard]] Eigen::Index size() const { return size_; }  ///< nγ = M^D (0 for kNone)
  [[nodiscard]] const Eigen::VectorXd& centre() const { return centre_; }
  [[nodiscard]] const Eigen::VectorXd& half_width() const { return half_width_; }

  /// @brief γ(v) into gamma (size()). A variable outside its box is clamped to the edge.
  /// @return true when some variable was clamped
  bool evaluate(const Eigen::Ref<const Eigen::VectorXd>& v,
                Eigen::Ref<Eigen::VectorXd> gamma) const;

 private:
  BasisKind kind_ = BasisKind::kNone;
  int functions_ = 0;
  Eigen::VectorXd centre_;
  Eigen::VectorXd half_width_;
  Eigen::Index size_ = 0;
};

}  // namespace mova::sysid
