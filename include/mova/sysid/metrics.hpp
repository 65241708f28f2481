#pragma once
/// @file
/// @brief How well an estimated signal matches the truth: RMSE (7.8) and FIT (7.9), the
/// figures Paper III reports for every identified input and output.

#include <Eigen/Core>

namespace mova::sysid {

/// @brief RMSE (7.8) and FIT (7.9) of an estimate against the truth, per column.
struct FitMetrics {
  Eigen::VectorXd rmse;     ///< per column, in the signal's unit
  Eigen::VectorXd fit_pct;  ///< per column, 100 (1 − ‖u − û‖ / ‖u − ū‖) [%]
};

/// @brief See FitMetrics. @throws InputError for mismatched sizes or no rows
[[nodiscard]] FitMetrics fit_metrics(const Eigen::Ref<const Eigen::MatrixXd>& truth,
                                     const Eigen::Ref<const Eigen::MatrixXd>& estimate);

}  // namespace mova::sysid
