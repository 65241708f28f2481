#pragma once
/// @file
/// @brief Paper I's likelihood of the accelerometer calibration θ = {D, b_a}, evaluated by the
///        EKF (thesis (5.1)–(5.8); docs/calibration.md), with its exact derivatives, and the
///        Gauss–Newton solver that maximises it.
///
/// The filter runs over segment 2 with the bias-corrected gyroscope as input (5.1) and the
/// accelerometer model y = D R(q)ᵀ g_up + b_a + e (5.3). Its innovations ε_t = y_t − ŷ_t|t−1 and
/// covariances S_t give the negative log-likelihood (5.8)
///   V(θ) = ½ Σ_t ( ε_tᵀ S_t⁻¹ ε_t + log det S_t ).
/// The derivatives of every ε_t and S_t come from Ceres Jets through the templated filter
/// (exact), or from central finite differences (the thesis' approach, kept to measure the
/// difference). Both feed the same gradient and the same Gauss–Newton (Fisher) matrix
///   F = Σ_t ( ∂ε_tᵀ S_t⁻¹ ∂ε_t + ½ tr(S_t⁻¹ ∂S_t S_t⁻¹ ∂S_t) ),
/// the expected Hessian of V, whose inverse is the Cramér–Rao bound (thesis 5.4.4).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "mova/core/enum_names.hpp"
#include "mova/core/gravity.hpp"
#include "mova/core/recording.hpp"

namespace mova::calibration {

/// @brief θ = [vec(D) (column-major, D(0,0), D(1,0), … as thesis Fig. 5.4 numbers them); b_a].
using CalibrationParameters = Eigen::Matrix<double, 12, 1>;
/// @brief A 12×12 matrix over θ (Fisher information, covariance).
using CalibrationMatrix = Eigen::Matrix<double, 12, 12>;

/// @brief θ from D and b_a.
[[nodiscard]] CalibrationParameters pack_calibration(const Eigen::Matrix3d& D,
                                                     const Eigen::Vector3d& b);
/// @brief D from θ.
[[nodiscard]] Eigen::Matrix3d calibration_gain(const CalibrationParameters& theta);
/// @brief b_a from θ.
[[nodiscard]] Eigen::Vector3d calibration_bias(const CalibrationParameters& theta);

/// @brief Everything the likelihood needs, prepared once (Algorithm 1, step 1).
///
/// Samples are indexed as in the recording; the filter starts at `begin` (the first sample
/// after the initial rest) and ends before `end`.
struct CalibrationData {
  Samples3 acc;          ///< N×3 raw accelerometer [the sensor's unit]
  Eigen::VectorXd dt_s;  ///< N, [s] t_k − t_{k−1} (0 at `begin`)
  /// N increments exp_q(dt_k/2 · ω_k) of the bias-corrected gyroscope, (5.1)
  std::vector<Eigen::Quaterniond> gyr_increment;
  std::vector<unsigned char> acc_used;  ///< N, 1 where the accelerometer update is made
  /// N, [rad] at each update, the angle the gyroscope turned since the previous update (or the
  /// start of segment 2); 0 elsewhere
  Eigen::VectorXd turn_since_update_rad;
  /// [-] relative gyroscope scale and misalignment uncertainty k, ≥ 0: before each update the
  /// tilt variance grows by (k · turn)², the error a gain or axis error of that size leaves
  /// after the turn. 0 is the thesis' model (white rate noise only).
  double gyr_scale_uncertainty = 0.0;
  Eigen::Index begin = 0;  ///< first sample of segment 2
  Eigen::Index end = 0;    ///< one past the last sample of segment 2
  Eigen::Vector3d acc_variance = Eigen::Vector3d::Ones();   ///< diag Σ_a [unit²], from the rest
  Eigen::Vector3d gyr_variance = Eigen::Vector3d::Ones();   ///< diag Σ_ω [rad²/s²], per sample
  Eigen::Vector3d rest_mean_acc = Eigen::Vector3d::Zero();  ///< ȳ₀, mean raw acc at rest
  Eigen::Index rest_count = 1;                              ///< N₀, samples in that mean
  double gravity_m_s2 = kStandardGravity;                   ///< |g|

  [[nodiscard]] bool use_acc(Eigen::Index k) const {
    return acc_used[static_cast<std::size_t>(k)] != 0;
  }
  [[nodiscard]] double dt(Eigen::Index k) const { return dt_s(k); }
  /// [rad²] the variance the gyroscope's scale uncertainty adds before the update at k
  [[nodiscard]] double scale_variance(Eigen::Index k) const {
    const double s = gyr_scale_uncertainty * turn_since_update_rad(k);
    return s * s;
  }
  /// @brief Number of accelerometer updates in segment 2.
  [[nodiscard]] Eigen::Index update_count() const;
};

/// @brief Builds CalibrationData from arrays.
/// @param t_s N time stamps [s], strictly increasing
/// @param acc N×3 raw accelerometer
/// @param gyr N×3 gyroscope [rad/s], bias already removed
/// @param begin first sample of segment 2 (the filter starts in the pose of sample begin − 1)
/// @param end one past the last sample of segment 2
/// @param acc_used N flags: accelerometer update at this sample (ignored outside segment 2)
/// @param midpoint integrate the mean rate of the two samples that bound each step
[[nodiscard]] CalibrationData make_calibration_data(const Eigen::VectorXd& t_s, const Samples3& acc,
                                                    const Samples3& gyr, Eigen::Index begin,
                                                    Eigen::Index end,
                                                    std::vector<unsigned char> acc_used,
                                                    bool midpoint);

/// @brief The filter's orientation q_ns after each sample of segment 2 (rows begin … end − 1;
///        NaN elsewhere). Its heading is arbitrary (the filter starts from the tilt alone), its
///        roll and pitch are the estimates Paper I compares (thesis 5.4.3).
[[nodiscard]] Quaternions filter_orientations(const CalibrationData& data,
                                              const CalibrationParameters& theta);

/// @brief How the derivatives of the innovations are obtained.
enum class DerivativeMethod {
  kExact,             ///< Ceres Jets through the filter
  kFiniteDifference,  ///< central differences, 24 extra filter runs (the thesis' approach)
};

/// @brief Names of DerivativeMethod: "exact", "finite-difference" (core/enum_names.hpp).
inline constexpr EnumNames<DerivativeMethod, 2> kDerivativeMethodNames{
    "derivative method",
    {{{DerivativeMethod::kExact, "exact"},
      {DerivativeMethod::kFiniteDifference, "finite-difference"}}}};
[[nodiscard]] constexpr const auto& enum_names(DerivativeMethod) { return kDerivativeMethodNames; }
[[nodiscard]] inline std::string to_string(DerivativeMethod value) {
  return std::string(enum_name(value));
}

/// @brief V(θ), its gradient and the Gauss–Newton (Fisher) matrix.
struct LikelihoodEvaluation {
  double cost = 0.0;                                               ///< V(θ), (5.8)
  CalibrationParameters gradient = CalibrationParameters::Zero();  ///< ∂V/∂θ
  CalibrationMatrix fisher = CalibrationMatrix::Zero();            ///< F(θ), see the file comment
  Eigen::Index updates = 0;          ///< accelerometer updates that entered V
  double squared_innovations = 0.0;  ///< Σ ε_tᵀ S_t⁻¹ ε_t (≈ 3 · updates when the model fits)
};

/// @brief V(θ) alone (one filter run in double), +∞ when θ is not usable (singular D).
[[nodiscard]] double negative_log_likelihood(const CalibrationData& data,
                                             const CalibrationParameters& theta);

/// @brief V(θ) with gradient and Fisher matrix.
[[nodiscard]] LikelihoodEvaluation evaluate_likelihood(const CalibrationData& data,
                                                       const CalibrationParameters& theta,
                                                       DerivativeMethod method);

/// @brief Settings of the Gauss–Newton solver (thesis 5.3).
struct GaussNewtonOptions {
  DerivativeMethod derivatives = DerivativeMethod::kExact;  ///< how ∂ε, ∂S are obtained
  int max_iterations = 50;  ///< iterations at most, ≥ 1 (the thesis' Monte Carlo used 10)
  /// ε₁: stop when half the squared Newton decrement, gᵀF⁻¹g / 2 (the predicted decrease of V,
  /// in nats), falls below this, > 0.
  double newton_decrement_tol = 1e-6;
  /// ε₂: stop when the line search has halved the step below this fraction without meeting
  /// the sufficient-decrease (Armijo) condition, in (0, 1).
  double min_step = 1e-6;
  double armijo_c1 = 1e-4;  ///< sufficient-decrease constant of the line search, in (0, 1)
  /// Called after each iteration (progress display); may be empty.
  std::function<void(int iteration, double cost, double decrement)> progress;
  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Why the solver stopped.
enum class Termination {
  kNewtonDecrement,   ///< ε₁ met: converged
  kLineSearchFailed,  ///< ε₂: no step below the tolerance decreases V
  kMaxIterations,     ///< iteration cap reached
};

/// @brief Names of Termination: "newton-decrement", "line-search-failed", "max-iterations"
/// (core/enum_names.hpp).
inline constexpr EnumNames<Termination, 3> kTerminationNames{
    "termination",
    {{{Termination::kNewtonDecrement, "newton-decrement"},
      {Termination::kLineSearchFailed, "line-search-failed"},
      {Termination::kMaxIterations, "max-iterations"}}}};
[[nodiscard]] constexpr const auto& enum_names(Termination) { return kTerminationNames; }
[[nodiscard]] inline std::string to_string(Termination value) {
  return std::string(enum_name(value));
}

/// @brief One Gauss–Newton iteration.
struct GaussNewtonIteration {
  double cost = 0.0;       ///< V before the step
  double decrement = 0.0;  ///< gᵀF⁻¹g / 2 before the step
  double step = 0.0;       ///< line-search fraction accepted (0 if none)
};

/// @brief Result of maximum_likelihood().
struct GaussNewtonResult {
  CalibrationParameters theta = CalibrationParameters::Zero();  ///< θ̂
  double cost = 0.0;                                            ///< V(θ̂)
  CalibrationMatrix fisher = CalibrationMatrix::Zero();         ///< F(θ̂)
  /// Σ εᵀS⁻¹ε / (3 · updates) at θ̂: the mean normalised innovation, ≈ 1 when the model fits
  double mean_normalized_innovation = 0.0;
  int iterations = 0;                                     ///< steps taken
  Termination termination = Termination::kMaxIterations;  ///< why it stopped
  std::vector<GaussNewtonIteration> history;              ///< one entry per iteration
  [[nodiscard]] bool converged() const { return termination == Termination::kNewtonDecrement; }
};

/// @brief Minimises V(θ) from θ₀ by Gauss–Newton with a backtracking line search (Algorithm 1,
///        steps 3–7).
/// @throws mova::ConfigError for bad options, a non-finite V(θ₀) or no accelerometer update
[[nodiscard]] GaussNewtonResult maximum_likelihood(const CalibrationData& data,
                                                   const CalibrationParameters& theta0,
                                                   const GaussNewtonOptions& options = {});

}  // namespace mova::calibration
