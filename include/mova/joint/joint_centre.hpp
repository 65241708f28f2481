#pragma once
/// @file
/// @brief Joint-centre estimation from two IMUs on two links joined by a spherical joint
///        (Paper II, thesis chapter 6, (6.1)–(6.23); docs/joint.md).
///
/// Sign convention: r_i is the vector from the joint centre to the origin of sensor i,
/// expressed in sensor i's frame, so that the rigid-body kinematics read (6.1)–(6.2)
///   a_i = a0_i + ω_i × (ω_i × r_i) + ω̇_i × r_i = a0_i + K(ω_i, ω̇_i) r_i,
/// and the joint centre seen from sensor i is −r_i. r = [r_1; r_2] ∈ R⁶, in metres.
///
/// Estimators:
/// - LS (6.9)–(6.14): linear least squares on R_1 a_1 − R_2 a_2 = R_1 K_1 r_1 − R_2 K_2 r_2,
///   needs the orientations R_i (sensor → a common frame).
/// - SS (6.15)–(6.19): Gauss–Newton on e(k, r) = |a_1 − K_1 r_1| − |a_2 − K_2 r_2|, needs no
///   orientation.
/// - SA (6.20)–(6.23): Σ |e(k, r)|, by the thesis' sub-gradient descent (kept as the reference)
///   or by iteratively reweighted Gauss–Newton (IRLS) on the smoothed Σ (√(δ² + e²) − δ), δ a
///   hundredth of the median residual, which converges in tens of iterations instead of
///   thousands to the same point, far inside the noise.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mova/core/enum_names.hpp"
#include "mova/core/recording.hpp"

namespace mova::joint {

/// @brief r = [r_1; r_2] [m].
using JointVector = Eigen::Matrix<double, 6, 1>;

/// @brief K(ω, ω̇) of (6.5): K r = ω × (ω × r) + ω̇ × r.
[[nodiscard]] Eigen::Matrix3d kinematic_matrix(const Eigen::Vector3d& omega,
                                               const Eigen::Vector3d& omega_dot);

/// @brief Angular acceleration by the central difference (6.8), (ω(k+1) − ω(k−1)) / (t(k+1) −
///        t(k−1)); one-sided at the two ends.
/// @param t_s N ≥ 2 time stamps [s], strictly increasing
/// @param gyr N×3 angular rate [rad/s]
/// @throws mova::InputError for fewer than 2 samples or one rate per time stamp missing
[[nodiscard]] Samples3 angular_acceleration(const Eigen::VectorXd& t_s, const Samples3& gyr);

/// @brief The measurements the estimators use, one row per selected sample.
struct JointData {
  Samples3 acc1, gyr1, gyr_dot1;  ///< sensor 1: [m/s²], [rad/s], [rad/s²]
  Samples3 acc2, gyr2, gyr_dot2;  ///< sensor 2
  /// Orientations q (sensor → common frame, [w x y z]) of each sensor, for LS only; empty
  /// otherwise.
  Quaternions q1, q2;
  [[nodiscard]] Eigen::Index size() const { return acc1.rows(); }
  /// @brief Throws InputError when the arrays disagree in size or hold a non-finite value.
  void validate() const;
};

/// @brief The estimators.
enum class JointMethod {
  kLeastSquares,   ///< LS, (6.14)
  kSumOfSquares,   ///< SS, Gauss–Newton on (6.15)
  kSumOfAbsolute,  ///< SA, the thesis' sub-gradient descent on (6.20)
  kIrls,           ///< SA by iteratively reweighted Gauss–Newton
};

/// @brief Names of JointMethod: "ls", "ss", "sa", "irls" (core/enum_names.hpp).
inline constexpr EnumNames<JointMethod, 4> kJointMethodNames{"joint-centre method",
                                                             {{{JointMethod::kLeastSquares, "ls"},
                                                               {JointMethod::kSumOfSquares, "ss"},
                                                               {JointMethod::kSumOfAbsolute, "sa"},
                                                               {JointMethod::kIrls, "irls"}}}};
[[nodiscard]] constexpr const auto& enum_names(JointMethod) { return kJointMethodNames; }
[[nodiscard]] inline std::string to_string(JointMethod value) {
  return std::string(enum_name(value));
}

/// @brief Settings of estimate_joint_centre().
struct JointOptions {
  JointMethod method = JointMethod::kSumOfSquares;  ///< estimator
  int starts = 5;            ///< random starts of the iterative methods, the best kept, ≥ 1
  double start_std_m = 1.0;  ///< [m] std of each start's components (thesis: N(0, I)), > 0
  std::uint64_t seed = 1;    ///< seed of the starts
  /// Start of the first run; the others are random. Empty (size 0) = random too.
  Eigen::VectorXd initial_guess;
  int max_iterations = 100;           ///< Gauss–Newton / IRLS iterations, ≥ 1
  int subgradient_iterations = 5000;  ///< sub-gradient steps (SA), ≥ 1
  double step_tol_m = 1e-10;          ///< [m] stop when a step is shorter, > 0
  double irls_delta = 1e-6;           ///< [m/s²] smallest smoothing δ of IRLS, > 0
  /// Refused as not excited above this condition number of the problem, > 1
  double max_condition = 1e6;
  /// [m] refused as not determined when r's standard deviation along its worst direction (from
  /// the residuals, see JointResult::worst_std_m) exceeds this, > 0
  double max_std_m = 0.005;
  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Result of estimate_joint_centre().
struct JointResult {
  JointMethod method = JointMethod::kSumOfSquares;
  Eigen::Vector3d r1 = Eigen::Vector3d::Zero();  ///< [m] joint centre → sensor 1, sensor-1 frame
  Eigen::Vector3d r2 = Eigen::Vector3d::Zero();  ///< [m] joint centre → sensor 2, sensor-2 frame
  double cost = 0.0;  ///< the method's cost at the result (LS: Σ‖K̃r − ã‖², SS: Σe², SA: Σ|e|)
  int iterations = 0;      ///< of the best start
  bool converged = false;  ///< the best start met the step tolerance
  Eigen::Index samples_used = 0;
  /// Smallest singular value of the (LS) design or of the (SS) Jacobian at the result, divided
  /// by √N [m/s² per m]: how well the motion excites r; near zero when it does not
  double excitation = 0.0;
  double condition = 0.0;  ///< its largest over its smallest singular value
  /// The same smallest singular value / √N for the columns of r_1 and of r_2 alone: which
  /// sensor the motion failed to excite (thesis 6.5.5, Fig. 6.5: a flat valley along r_1 when
  /// mostly sensor 2 turned)
  double excitation1 = 0.0, excitation2 = 0.0;
  /// [m] standard deviations of r = [r_1; r_2], σ̂²(JᵀJ)⁻¹ with σ̂² the residuals' mean square
  /// (the statistical spread only: gyroscope scale errors and soft tissue add to it)
  JointVector r_std_m = JointVector::Zero();
  /// [m] the standard deviation along the worst-determined direction of r (the largest
  /// eigenvalue of that covariance): a motion in one plane leaves one direction undetermined
  double worst_std_m = 0.0;
  /// condition ≤ JointOptions::max_condition and worst_std_m ≤ JointOptions::max_std_m
  bool well_conditioned = false;
  /// Costs of the starts, in order (the spread shows multiple minima, thesis 6.5.5)
  std::vector<double> start_costs;
  /// @brief The joint centre in sensor i's frame, −r_i.
  [[nodiscard]] Eigen::Vector3d joint_in_sensor1() const { return -r1; }
  [[nodiscard]] Eigen::Vector3d joint_in_sensor2() const { return -r2; }
};

/// @brief Estimates r_1, r_2.
/// @throws mova::ConfigError for bad options; mova::InputError for bad data (LS without
///         orientations, fewer than 2 samples, arrays of different lengths, a non-finite value)
[[nodiscard]] JointResult estimate_joint_centre(const JointData& data,
                                                const JointOptions& options = {});

/// @brief How joint_data() turns a two-IMU recording into JointData.
struct JointDataOptions {
  /// [rad/s] samples are kept where either gyroscope turns faster than this (thesis 6.5.3:
  /// 1.2), ≥ 0: slow samples carry no information on r but noise.
  double threshold_rad_s = 1.2;
  /// Subtract each gyroscope's bias, the mean of its longest still segment (3.30), when it has
  /// one.
  bool remove_gyr_bias = true;
  /// Estimate both orientations with the EKF (needed by LS): 9D when both sensors have a
  /// magnetometer (a common heading: magnetic north), else refused.
  bool orientations = false;
  /// @brief Throws ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief One recording of two IMUs from two recordings of one each (sensors that log to
///        separate files): the second sensor's samples are interpolated linearly onto the first
///        one's time stamps, within the span both cover (the rest is trimmed, and noted).
/// @throws mova::InputError when a recording has not exactly one IMU with acc and gyr, or the
///         two do not overlap by at least 1 s
[[nodiscard]] Recording merge_sensors(const Recording& first, const Recording& second);

/// @brief JointData from a recording of two IMUs (imus[0] = sensor 1, imus[1] = sensor 2),
///        with ω̇ by (6.8) and the samples over the threshold.
/// @param selected when given, receives the recording's index of every selected sample
/// @throws mova::InputError for a recording without two IMUs with acc and gyr in SI units, or
///         fewer than 20 samples over the threshold; ConfigError for bad options
[[nodiscard]] JointData joint_data(const Recording& rec, const JointDataOptions& options = {},
                                   std::vector<Eigen::Index>* selected = nullptr);

/// @brief The SS and SA costs on a grid of the x-coordinates of r_1 and r_2 around a point, the
///        other coordinates held (thesis 6.5.5, Figs. 6.4–6.5).
struct CostSurface {
  Eigen::VectorXd x1_m, x2_m;        ///< [m] grid of r_1's and r_2's x-coordinate
  Eigen::MatrixXd ss, sa;            ///< costs, ss(i, j) at (x1_m(i), x2_m(j))
  int ss_minima = 0, sa_minima = 0;  ///< grid points below all their 8 neighbours
  /// Curvature of each cost along x1 over its curvature along x2 at the centre: far from 1 when
  /// one sensor was hardly turned (a valley flat along that sensor's coordinate, Fig. 6.5)
  double ss_curvature_ratio = 0.0, sa_curvature_ratio = 0.0;
};

/// @brief The cost surface of 6.5.5.
/// @param centre the point [r_1; r_2] the grid is centred on (the estimate or the truth)
/// @param half_width_m [m] the grid spans centre ± this along each axis, > 0
/// @param steps points per axis, odd, ≥ 3
[[nodiscard]] CostSurface cost_surface(const JointData& data, const JointVector& centre,
                                       double half_width_m, int steps);

/// @brief The SS residuals e(k, r) of (6.16), for cost-surface analysis.
[[nodiscard]] Eigen::VectorXd joint_residuals(const JointData& data, const JointVector& r);

}  // namespace mova::joint
