#pragma once
/// @file
/// @brief Savitzky–Golay smoothing and differentiation (Savitzky and Golay 1964), as
/// scipy.signal.savgol_filter; the tremor pipeline's voluntary-movement estimate (thesis 8.4.4).

#include <Eigen/Core>
#include <string>

#include "mova/core/enum_names.hpp"

namespace mova::signal {

/// @brief How the samples within half a window of either end are computed.
enum class SavgolMode {
  kInterp,    ///< fit one polynomial to the first/last window and evaluate it (SciPy default)
  kMirror,    ///< extend by reflection about the end sample, excluding it (d c b | a b c d)
  kNearest,   ///< extend by repeating the end sample
  kConstant,  ///< extend with zeros
  kWrap,      ///< extend periodically
};

/// @brief Names of SavgolMode: "interp", "mirror", "nearest", "constant", "wrap"
/// (core/enum_names.hpp).
inline constexpr EnumNames<SavgolMode, 5> kSavgolModeNames{"Savitzky-Golay mode",
                                                           {{{SavgolMode::kInterp, "interp"},
                                                             {SavgolMode::kMirror, "mirror"},
                                                             {SavgolMode::kNearest, "nearest"},
                                                             {SavgolMode::kConstant, "constant"},
                                                             {SavgolMode::kWrap, "wrap"}}}};
[[nodiscard]] constexpr const auto& enum_names(SavgolMode) { return kSavgolModeNames; }
[[nodiscard]] inline std::string to_string(SavgolMode value) {
  return std::string(enum_name(value));
}

/// @brief Options of the Savitzky–Golay filter.
struct SavgolOptions {
  int window_length = 101;  ///< [samples] odd, > polyorder; 101 = 1 s at 100 Hz (thesis 8.4.4)
  int polyorder = 3;        ///< [-] order of the local polynomial, 0 ≤ polyorder < window_length
  int deriv = 0;            ///< [-] order of the derivative, 0 ≤ deriv ≤ polyorder
  double delta_s = 1.0;     ///< [s] sample period, > 0; scales derivatives by 1/delta^deriv
  SavgolMode mode = SavgolMode::kInterp;  ///< edge handling

  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief A Savitzky–Golay filter whose coefficients are computed once at construction;
/// apply() costs O(N·window_length).
class SavitzkyGolay {
 public:
  /// @param options validated here (ConfigError on a violated constraint)
  explicit SavitzkyGolay(const SavgolOptions& options);

  /// @brief Filter one signal; equals `scipy.signal.savgol_filter(x, window_length, polyorder,
  /// deriv=deriv, delta=delta_s, mode=...)`.
  /// @param x signal, N samples [unit]; finite; N ≥ window_length in mode kInterp
  /// @return filtered signal (or its deriv-th derivative), N samples [unit/s^deriv]
  /// @throws InputError for a signal shorter than the window (kInterp) or non-finite samples
  [[nodiscard]] Eigen::VectorXd apply(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  /// @brief apply() to each column of an N×k matrix (e.g. N×3 positions).
  /// @param x N×k samples, one sample per row
  /// @return N×k filtered samples
  [[nodiscard]] Eigen::MatrixXd apply_columns(const Eigen::Ref<const Eigen::MatrixXd>& x) const;

  /// @brief The window_length coefficients for the centre of the window, to be dotted with
  /// samples k − h … k + h (h = half window); equals `scipy.signal.savgol_coeffs(..., use='dot')`.
  [[nodiscard]] const Eigen::VectorXd& coefficients() const noexcept { return centre_; }

  [[nodiscard]] const SavgolOptions& options() const noexcept { return options_; }

 private:
  SavgolOptions options_;
  Eigen::VectorXd centre_;  // window_length coefficients for the window centre
  Eigen::MatrixXd head_;    // h × window_length: fit of the first window, evaluated at 0…h−1
  Eigen::MatrixXd tail_;    // h × window_length: fit of the last window at W−h…W−1
};

/// @brief One-shot convenience: SavitzkyGolay(options).apply(x).
/// @param x signal, N samples [unit]
/// @param options filter options
/// @return filtered signal, N samples
[[nodiscard]] Eigen::VectorXd savgol_filter(const Eigen::Ref<const Eigen::VectorXd>& x,
                                            const SavgolOptions& options = {});

}  // namespace mova::signal
