#pragma once
/// @file
/// @brief Tremor frequency from the extreme points of the curvature of the 2-D tremor signal,
///        thesis (8.15)–(8.17) (Paper IV; docs/tremor.md, step 6).
///
/// The turning points of the tremor trajectory p_t2d(t) are the local maxima of its curvature
/// κ(t) (8.15), found in sliding windows of 2l+1 samples (8.16). A tremor oscillation has two
/// turning points per period (one at each end of its excursion; for an elliptic tremor the two
/// ends of the major axis), so one period spans three consecutive extreme points and
/// f̂_k = 1 / (τ_{k+2} − τ_k) (8.17). Frequencies are formed within a movement cycle only.
///
/// On l: a sample that is the strict maximum of its window is at least l+1 samples from the
/// next one, so f̂ ≤ fs / (2(l+1)), 10 Hz for l = 4 at 100 Hz. The thesis argues fs/(2l) > 12 Hz
/// (8.16); the attainable bound is slightly lower. The default l is the thesis' rule, the
/// largest integer l < fs/24.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace mova::tremor {

/// @brief Options of estimate_tremor_frequency().
struct FrequencyOptions {
  /// Half window l of the local-maximum search (8.16), window 2l+1 samples; ≥ 1, or 0 for the
  /// thesis' rule, the largest integer l < fs/24 (4 at 100 Hz), per cycle from its rate.
  int half_window_samples = 0;
  /// Place each τ_k at the vertex of the parabola through κ at the maximum and its two
  /// neighbours instead of at the sample time (beyond the thesis). Default false (thesis): at
  /// 100 Hz the sample times quantise a 6 Hz estimate in steps of about 0.37 Hz.
  bool refine_peak_times = false;
  /// [Hz] histogram bin width, > 0. Default 0.25 Hz.
  double histogram_bin_hz = 0.25;
  /// [Hz] upper end of the histogram (its lower end is 0 Hz), > histogram_bin_hz. Default
  /// 20 Hz, above any tremor and above the largest estimate fs/(2(l+1)) at usual rates.
  double histogram_max_hz = 20.0;

  /// @brief Throws mova::ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Frequency estimates of all cycles and their histogram.
struct FrequencyResult {
  /// Per cycle: curvature κ(t) [1/m], one value per sample (+∞ where the velocity is zero).
  std::vector<Eigen::VectorXd> curvature;
  /// Per cycle: [s] times τ_k of the curvature maxima.
  std::vector<Eigen::VectorXd> extremum_times_s;
  /// Per cycle: the half window l used (from the cycle's rate unless set).
  std::vector<int> half_window_samples;
  Eigen::VectorXd frequencies_hz;      ///< [Hz] all f̂_k (8.17), cycle after cycle
  Eigen::VectorXd frequency_times_s;   ///< [s] (τ_k + τ_{k+2}) / 2 of each f̂_k
  Eigen::VectorXd histogram_edges_hz;  ///< [Hz] B+1 bin edges 0, w, 2w, …
  Eigen::VectorXd histogram_counts;    ///< B counts (integer values), bins [e_j, e_{j+1})
  /// B normalised histogram: counts / number of estimates (sums to 1 − the share outside).
  Eigen::VectorXd histogram_probability;
  Eigen::Index estimates_outside_histogram = 0;  ///< f̂ ≥ histogram_max_hz
  double mean_hz = 0.0;                          ///< [Hz] mean of all f̂ (NaN without any)
  double median_hz = 0.0;                        ///< [Hz] median of all f̂ (NaN without any)
  std::vector<std::string> warnings;             ///< what the caller should know

  /// @brief A few lines: number of estimates, mean and median, l, the warnings.
  [[nodiscard]] std::string brief_report() const;
};

/// @brief Curvature of a sampled 2-D trajectory, thesis (8.15).
///
/// γ′ and γ″ are numpy.gradient-style central differences in time (signal::gradient, first
/// order at the ends). In 2-D, √(|γ′|²|γ″|² − (γ′·γ″)²) equals |γ′_x γ″_y − γ′_y γ″_x|, which is
/// used because it does not cancel; where |γ′| = 0 the trajectory stops and turns: κ = +∞.
/// @param position_m N×2 trajectory p_t2d [m], N ≥ 3, finite
/// @param t_s N sample times [s], strictly increasing
/// @return N curvatures [1/m]
/// @throws mova::InputError for bad shapes, too few samples, non-finite values or times
[[nodiscard]] Eigen::VectorXd curvature(const Eigen::Ref<const Eigen::MatrixXd>& position_m,
                                        const Eigen::Ref<const Eigen::VectorXd>& t_s);

/// @brief Indices of the local maxima of `values` in windows of 2l+1 samples, thesis (8.16).
///
/// Sample k (l ≤ k < N−l, full windows only: the ends use one-sided differences) is a maximum
/// when it is larger than the l samples before it and not smaller than the l samples after
/// it, so a plateau yields its first sample once.
/// @param values N samples (NaN never is a maximum)
/// @param half_window_samples l ≥ 1
[[nodiscard]] std::vector<Eigen::Index> local_maxima(
    const Eigen::Ref<const Eigen::VectorXd>& values, int half_window_samples);

/// @brief The thesis' default half window: the largest integer l < fs/24 (8.16).
/// @param rate_hz [Hz] sample rate fs, > 24 (else no l ≥ 1 satisfies the rule)
/// @throws mova::InputError for fs ≤ 24 Hz
[[nodiscard]] int default_half_window(double rate_hz);

/// @brief Tremor frequency estimates (8.17) from the curvature maxima of each cycle.
/// @param position_per_cycle_m per cycle, N_c×2 tremor signal p_t2d [m]
/// @param t_per_cycle_s per cycle, N_c sample times [s], strictly increasing; the cycle's rate
///        is (N_c − 1)/(t_end − t_0)
/// @param options window, refinement and histogram (validated)
/// @throws mova::InputError for no cycles, mismatched sizes, bad samples or a rate ≤ 24 Hz with
///         the default l; mova::ConfigError for bad options
[[nodiscard]] FrequencyResult estimate_tremor_frequency(
    const std::vector<Eigen::MatrixXd>& position_per_cycle_m,
    const std::vector<Eigen::VectorXd>& t_per_cycle_s, const FrequencyOptions& options = {});

}  // namespace mova::tremor
