#pragma once
/// @file
/// @brief Numerical differentiation of sampled signals: the thesis' central difference (6.8)
/// and the numerical gradient of numpy.gradient (uniform and non-uniform sample times).

#include <Eigen/Core>

namespace mova::signal {

/// @brief Numerical derivative on a uniform grid; equals `numpy.gradient(x, dt_s,
/// edge_order=edge_order)`.
///
/// Interior samples use the second-order central difference `(x[k+1] − x[k−1]) / 2T`; the two
/// end samples use a one-sided difference of first (edge_order 1) or second (edge_order 2)
/// order accuracy.
/// @param x signal, N samples [unit]; N ≥ edge_order + 1, finite
/// @param dt_s sample period T [s], > 0
/// @param edge_order 1 or 2
/// @return derivative, N samples [unit/s]
/// @throws InputError for too few or non-finite samples, ConfigError for dt_s ≤ 0 or a bad
///         edge_order
[[nodiscard]] Eigen::VectorXd gradient(const Eigen::Ref<const Eigen::VectorXd>& x, double dt_s,
                                       int edge_order = 1);

/// @brief Numerical derivative at arbitrary, strictly increasing sample times; equals
/// `numpy.gradient(x, t_s, edge_order=edge_order)` (second-order accurate in the interior on a
/// non-uniform grid).
/// @param x signal, N samples [unit]; N ≥ edge_order + 1, finite
/// @param t_s sample times, N values [s], strictly increasing
/// @param edge_order 1 or 2
/// @return derivative, N samples [unit/s]
/// @throws InputError for mismatched lengths, non-increasing times or non-finite samples
[[nodiscard]] Eigen::VectorXd gradient(const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Ref<const Eigen::VectorXd>& t_s,
                                       int edge_order = 1);

/// @brief The thesis' symmetric difference quotient (6.8), `ẋ(k) ≈ (x(k+1) − x(k−1)) / 2T`,
/// e.g. angular acceleration from gyroscope samples, applied to each column.
///
/// The thesis does not define the end samples; they use the one-sided first difference
/// (`(x(2) − x(1)) / T` and `(x(N) − x(N−1)) / T`), so the result has N rows and equals
/// `numpy.gradient(x, T, axis=0)`.
/// @param x N×k samples, one sample per row [unit]; N ≥ 2
/// @param dt_s sample period T [s], > 0
/// @return N×k derivative [unit/s]
[[nodiscard]] Eigen::MatrixXd central_difference(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                                 double dt_s);

}  // namespace mova::signal
