#pragma once
/// @file
/// @brief The input of a discrete linear model from its states by regularised inversion, Paper III
/// (7.13)–(7.15): the input û that best explains the states through y(t+1) = F y(t) + G u(t),
/// with a smoothness penalty, and T̂ = û − d. Generic in the model; balance/torque.hpp applies it
/// to the joint torques of standing balance.

#include <Eigen/Core>

#include "mova/control/lti.hpp"

namespace mova::sysid {

/// @brief Options of estimate_torque().
struct TorqueEstimationOptions {
  double smoothing = 1e-4;  ///< λ of (7.14) ≥ 0 [input unit⁻¹·state unit] (Paper III: 1e-4)
  Eigen::Index window_samples = 0;    ///< 0: one problem over the whole record (exact); else
                                      ///< windows of this many samples (Paper III: 1000), ≥ 3
  Eigen::Index overlap_samples = 50;  ///< overlap of consecutive windows (Paper III: 50),
                                      ///< 1 ≤ overlap < window; each half of it is taken
                                      ///< from the nearer window

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief The estimated input.
struct TorqueEstimate {
  Eigen::MatrixXd input;          ///< N × m û: the plant input (for the balance loop T + d)
  Eigen::MatrixXd torque;         ///< N × m T̂ = û − d (7.15)
  double model_residual_rms = 0;  ///< rms of G û(t) + F ŷ(t) − ŷ(t+1) [state units]
  Eigen::Index windows = 0;       ///< problems solved
};

/// @brief Solves (7.14) directly. The problem is linear least squares in û; its normal equations
/// are block tridiagonal (blocks GᵀG + λ²·(1 or 2)·I on the diagonal, −λ²I beside it), solved by
/// block Cholesky in O(N m³). û(N) only enters the smoothness term, so it equals û(N−1).
/// @param model discrete plant (n states, m inputs); G must have full column rank
/// @param y N × n IMU-derived states ŷ
/// @param d N × m known disturbance (zeros when there is none)
/// @throws InputError for mismatched sizes, N < 3, or non-finite samples (names the sample);
///         ConfigError for bad options or a G without full column rank
[[nodiscard]] TorqueEstimate estimate_torque(const control::DiscreteSystem& model,
                                             const Eigen::Ref<const Eigen::MatrixXd>& y,
                                             const Eigen::Ref<const Eigen::MatrixXd>& d,
                                             const TorqueEstimationOptions& options = {});

}  // namespace mova::sysid
