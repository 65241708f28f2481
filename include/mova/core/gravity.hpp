#pragma once
/// @file
/// @brief The two values of |g| that mova uses, one per meaning (docs/conventions.md, Gravity).

namespace mova {

/// @brief Standard gravity [m/s²] (CGPM 1901, exact by definition): the default |g| of the
///        sensor conventions: calibration, orientation, plausibility checks, the simulator's
///        IMU recordings and the conversion of g-units on reading.
inline constexpr double kStandardGravity = 9.80665;

/// @brief |g| [m/s²] of the balance models of Paper III (the inverted single and double
///        pendulum of biomech, the segment IMUs of balance and the servo experiment of sim):
///        the rounded 9.81 these models were built and their figures pinned with. Kept apart
///        from kStandardGravity so that neither meaning changes the other's results.
inline constexpr double kPendulumGravity = 9.81;

}  // namespace mova
