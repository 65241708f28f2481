#pragma once
/// @file
/// @brief Removal of a constant or a (piecewise) linear trend, as scipy.signal.detrend.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "mova/core/enum_names.hpp"

namespace mova::signal {

/// @brief Which trend to remove.
enum class DetrendType {
  kNone,      ///< leave the signal unchanged
  kConstant,  ///< subtract the mean
  kLinear,    ///< subtract the least-squares straight line (per piece between breakpoints)
};

/// @brief Names of DetrendType: "none", "constant", "linear"; also accepted: "false"
/// (core/enum_names.hpp).
inline constexpr EnumNames<DetrendType, 4> kDetrendTypeNames{"detrend type",
                                                             {{{DetrendType::kNone, "none"},
                                                               {DetrendType::kConstant, "constant"},
                                                               {DetrendType::kLinear, "linear"},
                                                               {DetrendType::kNone, "false"}}}};
[[nodiscard]] constexpr const auto& enum_names(DetrendType) { return kDetrendTypeNames; }
[[nodiscard]] inline std::string to_string(DetrendType value) {
  return std::string(enum_name(value));
}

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
