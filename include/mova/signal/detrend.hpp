#pragma once
/// @file
/// @brief Removal of a constant or a (piecewise) linear trend, as scipy.signal.detrend.

#include <Eigen/Core>
#include <vector>

namespace mova::signal {

/// @brief Which trend to remove.
enum class DetrendType {
  kNone,      ///< leave the signal unchanged
  kConstant,  ///< subtract the mean
  kLinear,    ///< subtract the least-squares straight line (per piece between breakpoints)
};

/// @brief Remove a trend from a signal; equals `scipy.signal.detrend(x, type=..., bp=...)`.
///
/// Used by the tremor pipeline (thesis (8.4)) to remove the linear trend of the navigation-frame
/// acceleration over a closed movement cycle.
/// @param x signal, N samples (any unit); must be finite and non-empty
/// @param type trend to remove
/// @param breakpoints sample indices in [0, N] where a new linear piece starts (kLinear only);
///        unordered and repeated indices are allowed, as in SciPy
/// @return the detrended signal, N samples, same unit as x
/// @throws InputError for an empty or non-finite signal or a breakpoint outside [0, N]
/// @throws ConfigError for breakpoints with a type other than kLinear
[[nodiscard]] Eigen::VectorXd detrend(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      DetrendType type = DetrendType::kLinear,
                                      const std::vector<Eigen::Index>& breakpoints = {});

/// @brief detrend() applied to each column of an N×k matrix (e.g. N×3 sensor samples).
/// @param x N×k samples, one sample per row
/// @param type trend to remove
/// @return N×k detrended samples
[[nodiscard]] Eigen::MatrixXd detrend_columns(const Eigen::Ref<const Eigen::MatrixXd>& x,
                                              DetrendType type = DetrendType::kLinear);

}  // namespace mova::signal
