#pragma once
/// @file
/// @brief Tremor severity from a Markov chain of amplitude rings, thesis (8.18)–(8.30)
///        (Paper IV; docs/tremor.md, step 7), with a bootstrap over movement cycles.
///
/// The tremor amplitude a(t) = |p_t2d(t)| [m] is quantised into rings of width r,
/// S_i = {d_{i−1} ≤ a < d_i}, d_i = r·i, i = 1..M (8.19)–(8.20). Transitions between rings are
/// counted within each movement cycle (never from the end of one cycle to the start of the
/// next) (8.22), the row-normalised counts form the stochastic matrix P (8.21), and the
/// invariant distribution π = πP (8.26) gives d_mean (8.27), d_std (8.28) and d_95 (8.29)–(8.30).
///
/// Choices where the thesis is silent (each is explained where it is implemented):
/// - Ring boundaries: a ring is half-open, [d_{i−1}, d_i), so an amplitude exactly on d_i
///   belongs to ring i+1; the largest amplitude always belongs to ring M = ceil(max a / r)
///   (the outermost ring is closed). Exact multiples of r are subject to floating-point
///   rounding of a / r.
/// - Denominator of (8.22): the number of samples of ring i that have a successor in the same
///   cycle (t = 1..N_c − 1), so every visited row of P sums to exactly 1. The thesis sums to N,
///   which would leave the row of a ring visited last in a cycle short of 1.
/// - Irreducibility (8.25) is checked as strong connectivity of the transition graph over the
///   rings from the lowest visited ring to M. A never-visited ring *between* visited rings is
///   unreachable, so the chain is reducible (enlarging r merges it with its neighbours). Rings
///   *below* the lowest visited ring (the amplitude never becomes that small, e.g. an elliptic
///   tremor) are kept in the state space with π_i = 0 and zero rows in P but do not count as
///   reducible: requiring them would force r above the smallest amplitude and destroy the
///   resolution, while π on the visited rings is unique either way.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace mova::tremor {

/// @brief Options of estimate_markov_chain().
struct MarkovOptions {
  /// [m] ring width r of (8.20), finite and > 0. Default 0.5 mm, the thesis' choice (8.6.2):
  /// 4–16 rings for tremor amplitudes of 2–8 mm.
  double state_radius_m = 0.5e-3;
  /// When the chain is reducible at `state_radius_m`, retry with r = k·state_radius_m,
  /// k = 2, 3, … (integer multiples, so the new rings are exact unions of k old rings and d_95
  /// stays on the grid of the requested radius) up to `max_state_radius_m`. The result says
  /// so (radius_enlarged and a warning). When false, a reducible chain is a mova::InputError.
  bool enlarge_until_irreducible = true;
  /// [m] largest ring width tried by the enlargement, finite and ≥ state_radius_m (checked
  /// only when enlarge_until_irreducible). Default 5 mm: wider rings than that no longer
  /// resolve a tremor of a few millimetres.
  double max_state_radius_m = 5e-3;

  /// @brief Throws mova::ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief The Markov chain of one ring width and the parameters (8.27)–(8.30).
struct MarkovResult {
  double state_radius_m = 0.0;  ///< [m] ring width r actually used
  Eigen::Index states = 0;      ///< M, number of rings; ring i (1-based) is [r(i−1), r·i)
  Eigen::Index lowest_visited_state = 0;  ///< 1-based index of the innermost visited ring
  Eigen::VectorXd visits;  ///< M samples per ring (integer values), all cycles together
  /// M×M transition counts n_ij of (8.22), integer values; row = from, column = to.
  Eigen::MatrixXd transition_counts;
  /// M×M stochastic matrix P (8.21)–(8.22): rows of rings with no outgoing transition are 0.
  Eigen::MatrixXd transition_matrix;
  /// 1×M invariant distribution π of (8.26), Σπ = 1; empty when the chain is reducible.
  Eigen::RowVectorXd invariant_distribution;
  double invariant_residual = 0.0;  ///< max |πP − π| and |Σπ − 1| of the direct solve
  double d_mean_m = 0.0;            ///< [m] mean distance (8.27); NaN when reducible
  double d_std_m = 0.0;             ///< [m] standard deviation distance (8.28); NaN when reducible
  double d_95_m = 0.0;  ///< [m] 95 % percentile distance r·m̄ (8.29); NaN when reducible
  Eigen::Index percentile_state = 0;  ///< m̄ of (8.30), 1-based; 0 when reducible
  bool irreducible = false;           ///< (8.25) holds at state_radius_m (see the file notes)
  bool radius_enlarged = false;       ///< state_radius_m is larger than the requested radius
  std::vector<std::string> warnings;  ///< what the caller should know (enlargement, …)

  /// @brief A few lines: r, M, irreducibility, the three distances in mm, the warnings.
  [[nodiscard]] std::string brief_report() const;
};

/// @brief 1-based ring of an amplitude, thesis (8.19): floor(a / r) + 1, clamped to M.
/// @param amplitude_m [m] amplitude, finite and ≥ 0
/// @param state_radius_m [m] ring width r, > 0
/// @param states M ≥ 1; amplitudes at or beyond r·M (the largest one) fall into ring M
[[nodiscard]] Eigen::Index amplitude_state(double amplitude_m, double state_radius_m,
                                           Eigen::Index states);

/// @brief The chain at one fixed ring width, without enlargement and without throwing for a
///        reducible chain (irreducible = false, π empty, distances NaN, a warning).
/// @param amplitude_per_cycle_m one vector of |p_t2d(t)| [m] per movement cycle, each with at
///        least 2 finite, non-negative samples; not all of them zero
/// @param state_radius_m [m] ring width r, finite and > 0
/// @throws mova::InputError for bad amplitudes (the message names cycle and sample),
///         mova::ConfigError for a bad radius
[[nodiscard]] MarkovResult markov_chain_at_radius(
    const std::vector<Eigen::VectorXd>& amplitude_per_cycle_m, double state_radius_m);

/// @brief Markov chain of tremor amplitude rings and its severity parameters,
///        thesis (8.18)–(8.30); enlarges r when the chain is reducible (see MarkovOptions).
/// @param amplitude_per_cycle_m one vector of |p_t2d(t)| [m] per movement cycle (≥ 2 finite,
///        non-negative samples each, not all amplitudes zero); transitions are counted within
///        a cycle only
/// @param options ring width and enlargement (validated)
/// @return an irreducible chain with π and d_mean, d_std, d_95
/// @throws mova::InputError for bad amplitudes or a chain that stays reducible (the fix text
///         says which radius to try); mova::ConfigError for bad options
[[nodiscard]] MarkovResult estimate_markov_chain(
    const std::vector<Eigen::VectorXd>& amplitude_per_cycle_m, const MarkovOptions& options = {});

/// @brief Invariant distribution of an irreducible stochastic matrix, thesis (8.26), by one
///        direct linear solve: (Pᵀ − I)πᵀ = 0 with its last equation replaced by Σπ = 1
///        (full-pivoting LU). Works for periodic chains, where power iteration never converges.
/// @param transition_matrix K×K row-stochastic, irreducible
/// @param[out] residual max |πP − π| and |Σπ − 1|, when not null
/// @return 1×K π
/// @throws mova::InputError when the system is singular (a reducible chain)
[[nodiscard]] Eigen::RowVectorXd invariant_distribution(
    const Eigen::Ref<const Eigen::MatrixXd>& transition_matrix, double* residual = nullptr);

/// @brief A two-sided interval [low, high].
struct Interval {
  double low = 0.0;   ///< lower end
  double high = 0.0;  ///< upper end
};

/// @brief Options of bootstrap_markov_parameters().
struct BootstrapOptions {
  int resamples = 1000;           ///< number of bootstrap resamples, ≥ 10
  double level = 0.95;            ///< coverage of the percentile intervals, in (0, 1)
  std::uint64_t seed = 20190601;  ///< seed of the std::mt19937_64 that draws the cycles

  /// @brief Throws mova::ConfigError naming the violated constraint.
  void validate() const;
};

/// @brief Percentile bootstrap intervals of d_mean, d_std, d_95 (beyond the thesis).
struct MarkovBootstrapResult {
  /// False with a single cycle (see bootstrap_markov_parameters()); the intervals are then NaN.
  bool available = false;
  MarkovResult estimate;              ///< the chain of all cycles, estimate_markov_chain()
  Interval d_mean_m;                  ///< [m] interval of d_mean (8.27)
  Interval d_std_m;                   ///< [m] interval of d_std (8.28)
  Interval d_95_m;                    ///< [m] interval of d_95 (8.29)
  double level = 0.95;                ///< coverage of the intervals (BootstrapOptions::level)
  int resamples_used = 0;             ///< resamples whose chain was irreducible
  int resamples_rejected = 0;         ///< resamples whose chain was reducible at the radius used
  std::vector<std::string> warnings;  ///< what the caller should know

  /// @brief A few lines: the estimate and the three intervals in mm.
  [[nodiscard]] std::string brief_report() const;
};

/// @brief Bootstrap over movement cycles: draws as many cycles as there are, with replacement,
///        re-estimates the chain at the ring width of the full-data estimate (so every
///        resample measures the same quantity on the same grid), and takes percentile
///        intervals (linear interpolation between order statistics) of the irreducible
///        resamples.
///
/// With a single cycle there is nothing to resample: `available` is false and the intervals
/// are NaN. A block bootstrap within the cycle was not chosen because the tremor amplitude is
/// modulated over seconds and a cycle lasts only a few seconds, so blocks long enough to keep
/// that dependence would be nearly the whole cycle, and shorter blocks would understate the
/// uncertainty.
/// @param amplitude_per_cycle_m as for estimate_markov_chain()
/// @param options chain options (validated)
/// @param bootstrap resamples, level, seed (validated)
/// @throws as estimate_markov_chain()
[[nodiscard]] MarkovBootstrapResult bootstrap_markov_parameters(
    const std::vector<Eigen::VectorXd>& amplitude_per_cycle_m, const MarkovOptions& options = {},
    const BootstrapOptions& bootstrap = {});

}  // namespace mova::tremor
