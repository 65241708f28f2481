#pragma once
/// @file
/// @brief Numerical integration of sampled signals: the thesis' double integration of
/// acceleration (8.5)–(8.6), cumulative and definite trapezoidal integrals.

#include <Eigen/Core>

namespace mova::signal {

/// @brief Velocity and position from the double integration of acceleration.
struct DoubleIntegral {
  Eigen::MatrixXd velocity;  ///< N×k [m/s] (or [unit·s]); row 0 is zero
  Eigen::MatrixXd position;  ///< N×k [m] (or [unit·s²]); row 0 is zero
};

/// @brief Double integration of acceleration, thesis (8.5)–(8.6):
/// `v(t+1) = v(t) + T a(t)`, `p(t+1) = p(t) + T v(t) + T²/2 a(t)`, with v(1) = p(1) = 0 (the
/// sensor at rest at the start). The last acceleration sample does not enter the result.
/// @param acc N×k acceleration, one sample per row [m/s²]; N ≥ 1, finite
/// @param dt_s sample period T [s], > 0
/// @return velocity and position, each N×k
[[nodiscard]] DoubleIntegral double_integrate(const Eigen::Ref<const Eigen::MatrixXd>& acc,
                                              double dt_s);

/// @brief Cumulative trapezoidal integral starting at 0; equals
/// `scipy.integrate.cumulative_trapezoid(x, dx=dt_s, initial=0)`.
/// @param x signal, N samples [unit]; N ≥ 1, finite
/// @param dt_s sample period [s], > 0
/// @return running integral, N samples [unit·s]; element 0 is 0
[[nodiscard]] Eigen::VectorXd cumulative_trapezoid(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                   double dt_s);

/// @brief Definite trapezoidal integral of y over the abscissae x; equals `numpy.trapz(y, x)`.
/// @param y ordinates, N values [unit]; finite
/// @param x abscissae, N values [xunit], finite (decreasing x gives a negative integral)
/// @return the integral [unit·xunit]; 0 for N < 2
[[nodiscard]] double trapezoid(const Eigen::Ref<const Eigen::VectorXd>& y,
                               const Eigen::Ref<const Eigen::VectorXd>& x);

}  // namespace mova::signal
