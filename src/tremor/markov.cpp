#include "mova/tremor/markov.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"

namespace mova::tremor {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A dense M×M solve is O(M³); 2000 rings (1 m of amplitude at 0.5 mm) is already far beyond a
// tremor and almost surely amplitudes in millimetres passed as metres' numbers or a drift.
constexpr Eigen::Index kMaxStates = 2000;
// The direct solve of a well-posed chain leaves residuals of order 1e-15·M; anything above
// this means an ill-conditioned (nearly decomposable) chain whose π should not be trusted.
constexpr double kResidualWarning = 1e-9;
// Cumulative sums of π that should reach 0.95 exactly may fall short by rounding.
constexpr double kCumulativeSlack = 1e-12;

using CyclePointers = std::vector<const Eigen::VectorXd*>;

std::string millimetres(double metres) { return format_number(metres * 1e3, 4) + " mm"; }

void require_radius(double state_radius_m, const char* name) {
  mova::detail::require_positive(state_radius_m, name,
                                 "pass the ring width in metres, e.g. 0.5e-3 for 0.5 mm");
}

/// Checks every cycle; returns the largest amplitude.
double validate_amplitudes(const std::vector<Eigen::VectorXd>& cycles) {
  if (cycles.empty()) {
    throw InputError("no movement cycles given", Location{},
                     "pass one vector of tremor amplitudes |p_t2d| [m] per movement cycle");
  }
  double max_amplitude = 0.0;
  for (std::size_t c = 0; c < cycles.size(); ++c) {
    const Eigen::VectorXd& a = cycles[c];
    const std::string name = "cycle " + std::to_string(c) + " (0-based)";
    if (a.size() < 2) {
      throw InputError(name + " has " + std::to_string(a.size()) +
                           " amplitude sample(s); a transition (8.22) needs at least 2",
                       Location{}, "drop empty or one-sample cycles before estimating the chain");
    }
    require_finite(a, "the tremor amplitude of " + name,
                   "interpolate or drop the missing samples of p_t2d before estimating the chain");
    for (Eigen::Index k = 0; k < a.size(); ++k) {
      if (a[k] < 0.0) {
        Location where;
        where.sample = k;
        throw InputError(
            "the tremor amplitude of " + name + " is negative (" + std::to_string(a[k]) + " m)",
            where, "pass the norm |p_t2d(t)| (≥ 0), not a coordinate of p_t2d");
      }
    }
    max_amplitude = std::max(max_amplitude, a.maxCoeff());
  }
  if (max_amplitude == 0.0) {
    throw InputError(
        "every tremor amplitude is zero: the chain would have a single ring and "
        "d_mean = r would measure the ring width, not the tremor",
        Location{},
        "pass |p_t2d(t)| of the tremor component (p_v − p̂, (8.7)), not of the "
        "voluntary movement");
  }
  return max_amplitude;
}

Eigen::Index state_count(double max_amplitude_m, double state_radius_m) {
  const double rings = std::ceil(max_amplitude_m / state_radius_m);
  if (!(rings <= static_cast<double>(kMaxStates))) {
    throw InputError("the largest amplitude " + format_number(max_amplitude_m, 6) +
                         " m needs more than " + std::to_string(kMaxStates) + " rings of width " +
                         format_number(state_radius_m) + " m",
                     Location{},
                     "check that the amplitudes are in metres and free of drift, or pass a "
                     "larger MarkovOptions::state_radius_m");
  }
  return std::max<Eigen::Index>(1, static_cast<Eigen::Index>(rings));
}

/// Forward (or, with `reverse`, backward) reachability from ring `from` over edges with a
/// positive count, restricted to rings [first, M).
std::vector<char> reachable(const Eigen::MatrixXd& counts, Eigen::Index first, Eigen::Index from,
                            bool reverse) {
  const Eigen::Index m = counts.rows();
  std::vector<char> seen(static_cast<std::size_t>(m), 0);
  std::vector<Eigen::Index> stack{from};
  seen[static_cast<std::size_t>(from)] = 1;
  while (!stack.empty()) {
    const Eigen::Index i = stack.back();
    stack.pop_back();
    for (Eigen::Index j = first; j < m; ++j) {
      const double n = reverse ? counts(j, i) : counts(i, j);
      if (n > 0.0 && seen[static_cast<std::size_t>(j)] == 0) {
        seen[static_cast<std::size_t>(j)] = 1;
        stack.push_back(j);
      }
    }
  }
  return seen;
}

/// The chain of already validated cycles at ring width r (the body of markov_chain_at_radius).
/// One cycle's visits and transitions (8.22) at one ring width, stored sparsely so that a
/// bootstrap resample adds up the counts of its drawn cycles instead of recounting samples.
/// Rings are 0-based floor(a/r), not yet clamped to the chain's M (which depends on the largest
/// amplitude of the cycles a chain is made of; see amplitude_state()).
struct CycleCounts {
  double max_amplitude = 0.0;
  std::vector<std::pair<Eigen::Index, double>> visits;
  std::vector<std::tuple<Eigen::Index, Eigen::Index, double>> transitions;
};

CycleCounts count_cycle(const Eigen::VectorXd& a, double state_radius_m) {
  CycleCounts c;
  c.max_amplitude = a.maxCoeff();
  const Eigen::Index rings = state_count(c.max_amplitude, state_radius_m) + 1;
  Eigen::VectorXd visits = Eigen::VectorXd::Zero(rings);
  Eigen::MatrixXd transitions = Eigen::MatrixXd::Zero(rings, rings);
  Eigen::Index previous = -1;  // ring of the previous sample of this cycle
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    const Eigen::Index ring = amplitude_state(a[k], state_radius_m, rings) - 1;
    visits[ring] += 1.0;
    // (8.22): X_t → X_{t+1} within the cycle; a new cycle starts without a predecessor.
    if (previous >= 0) transitions(previous, ring) += 1.0;
    previous = ring;
  }
  for (Eigen::Index i = 0; i < rings; ++i) {
    if (visits[i] > 0.0) c.visits.emplace_back(i, visits[i]);
    for (Eigen::Index j = 0; j < rings; ++j) {
      if (transitions(i, j) > 0.0) c.transitions.emplace_back(i, j, transitions(i, j));
    }
  }
  return c;
}

using CountPointers = std::vector<const CycleCounts*>;

/// The chain of cycles already counted at ring width r.
MarkovResult chain_from_counts(const CountPointers& cycles, double state_radius_m) {
  double max_amplitude = 0.0;
  for (const auto* c : cycles) max_amplitude = std::max(max_amplitude, c->max_amplitude);
  const Eigen::Index m = state_count(max_amplitude, state_radius_m);

  MarkovResult r;
  r.state_radius_m = state_radius_m;
  r.states = m;
  r.visits = Eigen::VectorXd::Zero(m);
  r.transition_counts = Eigen::MatrixXd::Zero(m, m);
  r.d_mean_m = r.d_std_m = r.d_95_m = kNaN;
  // Amplitudes at or beyond r·M fall into ring M (amplitude_state()).
  const auto clamp = [m](Eigen::Index ring) { return std::min(ring, m - 1); };
  for (const auto* c : cycles) {
    for (const auto& [ring, n] : c->visits) r.visits[clamp(ring)] += n;
    for (const auto& [i, j, n] : c->transitions) r.transition_counts(clamp(i), clamp(j)) += n;
  }

  Eigen::Index first = 0;
  while (r.visits[first] == 0.0) ++first;  // ring M holds the maximum, so this stops
  r.lowest_visited_state = first + 1;

  // Row-normalise by the transitions out of each ring (see the header on the denominator).
  r.transition_matrix = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double out = r.transition_counts.row(i).sum();
    if (out > 0.0) r.transition_matrix.row(i) = r.transition_counts.row(i) / out;
  }

  // (8.25) as strong connectivity over rings first..M: every ring reachable from ring `first`
  // and ring `first` reachable from every ring. A never-visited ring in between fails both.
  const std::vector<char> forward = reachable(r.transition_counts, first, first, false);
  const std::vector<char> backward = reachable(r.transition_counts, first, first, true);
  Eigen::Index unvisited = 0;
  Eigen::Index disconnected = 0;
  for (Eigen::Index i = first; i < m; ++i) {
    if (r.visits[i] == 0.0) {
      ++unvisited;
    } else if (forward[static_cast<std::size_t>(i)] == 0 ||
               backward[static_cast<std::size_t>(i)] == 0) {
      ++disconnected;
    }
  }
  r.irreducible = unvisited == 0 && disconnected == 0;
  if (!r.irreducible) {
    r.warnings.push_back("the chain is reducible at r = " + millimetres(state_radius_m) + ": " +
                         std::to_string(unvisited) +
                         " ring(s) between the innermost visited "
                         "ring and the outermost are never visited, " +
                         std::to_string(disconnected) +
                         " visited ring(s) cannot reach or be reached from the others (8.25)");
    return r;
  }
  if (m == 1) {
    r.warnings.push_back("every amplitude is below r = " + millimetres(state_radius_m) +
                         ": one ring, so d_mean = d_95 = r only bound the tremor from above");
  }
  if (first > 0) {
    r.warnings.push_back("rings 1.." + std::to_string(first) + " (amplitudes below " +
                         millimetres(static_cast<double>(first) * state_radius_m) +
                         ") are never visited; they get π = 0");
  }

  const Eigen::Index k = m - first;
  const Eigen::RowVectorXd pi_visited =
      invariant_distribution(r.transition_matrix.block(first, first, k, k), &r.invariant_residual);
  r.invariant_distribution = Eigen::RowVectorXd::Zero(m);
  r.invariant_distribution.tail(k) = pi_visited;
  if (r.invariant_residual > kResidualWarning) {
    r.warnings.push_back("the invariant distribution has a residual of " +
                         std::to_string(r.invariant_residual) +
                         " (ill-conditioned chain); a larger ring width gives a better-posed one");
  }

  // (8.27) d_mean = r Σ i π_i and (8.28) d_std, with ring i represented by its upper bound
  // d_i = r·i as in the thesis (so d_mean exceeds the mean amplitude by about r/2).
  const Eigen::ArrayXd ring_bound =
      state_radius_m * Eigen::ArrayXd::LinSpaced(m, 1.0, static_cast<double>(m));
  const Eigen::ArrayXd pi = r.invariant_distribution.transpose().array();
  r.d_mean_m = (ring_bound * pi).sum();
  r.d_std_m = std::sqrt(((ring_bound - r.d_mean_m).square() * pi).sum());

  // (8.30) m̄ = min m subject to Σ_{i=1}^{m} π_i ≥ 95 %: the number of innermost rings that
  // first hold at least 95 % of the invariant probability. (8.29) d_95 = r·m̄ = d_m̄ is that
  // ring's outer boundary, so the disk of radius d_95 contains the tremor with probability
  // ≥ 95 %. Not interpolated inside the ring: d_95 is a multiple of r, as in Table 8.3.
  double cumulative = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    cumulative += pi[i];
    if (cumulative >= 0.95 - kCumulativeSlack) {
      r.percentile_state = i + 1;
      break;
    }
  }
  MOVA_ENSURE(r.percentile_state > 0, "the invariant distribution must sum to 1");
  r.d_95_m = state_radius_m * static_cast<double>(r.percentile_state);
  return r;
}

MarkovResult chain_at_radius(const CyclePointers& cycles, double state_radius_m) {
  std::vector<CycleCounts> counts;
  counts.reserve(cycles.size());
  for (const auto* a : cycles) counts.push_back(count_cycle(*a, state_radius_m));
  CountPointers p;
  for (const auto& c : counts) p.push_back(&c);
  return chain_from_counts(p, state_radius_m);
}

CyclePointers pointers(const std::vector<Eigen::VectorXd>& cycles) {
  CyclePointers out;
  out.reserve(cycles.size());
  for (const auto& c : cycles) out.push_back(&c);
  return out;
}

MarkovResult estimate_validated(const CyclePointers& cycles, const MarkovOptions& options) {
  const double r0 = options.state_radius_m;
  MarkovResult first = chain_at_radius(cycles, r0);
  if (first.irreducible) return first;
  if (!options.enlarge_until_irreducible) {
    throw InputError(first.warnings.front(), Location{},
                     "set MarkovOptions::enlarge_until_irreducible, or pass a larger "
                     "state_radius_m (rings merge), or longer cycles");
  }
  // r = k·r0: each new ring is the union of k old ones, d_95 stays on the r0 grid.
  const double slack = 1e-12 * options.max_state_radius_m;
  for (int k = 2; static_cast<double>(k) * r0 <= options.max_state_radius_m + slack; ++k) {
    MarkovResult r = chain_at_radius(cycles, static_cast<double>(k) * r0);
    if (!r.irreducible) continue;
    r.radius_enlarged = true;
    r.warnings.insert(r.warnings.begin(),
                      "the chain is reducible at the requested r = " + millimetres(r0) +
                          "; the ring width was enlarged to " + millimetres(r.state_radius_m));
    return r;
  }
  throw InputError(first.warnings.front() +
                       "; it stays reducible up to r = " + millimetres(options.max_state_radius_m),
                   Location{},
                   "raise MarkovOptions::max_state_radius_m, or pass longer cycles or more of "
                   "them (every ring must be left and re-entered)");
}

/// Percentile of sorted values with linear interpolation between order statistics.
double percentile(const std::vector<double>& sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Interval interval_of(std::vector<double> values, double level) {
  std::sort(values.begin(), values.end());
  return {percentile(values, (1.0 - level) / 2.0), percentile(values, (1.0 + level) / 2.0)};
}

void append_distances(std::string& out, const MarkovResult& r) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "  d_mean %.3f mm, d_std %.3f mm, d_95 %.3f mm (m̄ = %lld)\n",
                r.d_mean_m * 1e3, r.d_std_m * 1e3, r.d_95_m * 1e3,
                static_cast<long long>(r.percentile_state));
  out += buf;
}

}  // namespace

void MarkovOptions::validate() const {
  require_radius(state_radius_m, "MarkovOptions::state_radius_m");
  if (enlarge_until_irreducible) {
    mova::detail::require_option(
        std::isfinite(max_state_radius_m) && max_state_radius_m >= state_radius_m,
        "MarkovOptions::max_state_radius_m",
        "finite and >= state_radius_m when enlarge_until_irreducible is set", max_state_radius_m,
        "raise it or disable the enlargement");
  }
}

void BootstrapOptions::validate() const {
  mova::detail::require_option(resamples >= 10, "BootstrapOptions::resamples", ">= 10",
                               static_cast<double>(resamples),
                               "use 1000 or more for 95 % intervals");
  mova::detail::require_option(level > 0.0 && level < 1.0, "BootstrapOptions::level", "in (0, 1)",
                               level, "use e.g. 0.95");
}

Eigen::Index amplitude_state(double amplitude_m, double state_radius_m, Eigen::Index states) {
  MOVA_ENSURE(states >= 1 && state_radius_m > 0.0 && amplitude_m >= 0.0,
              "amplitude_state needs states >= 1, r > 0 and a >= 0");
  // (8.19) with half-open rings [d_{i−1}, d_i); the outermost ring also takes a ≥ d_M.
  const double ring = std::floor(amplitude_m / state_radius_m);
  if (!(ring < static_cast<double>(states))) return states;
  return static_cast<Eigen::Index>(ring) + 1;
}

Eigen::RowVectorXd invariant_distribution(
    const Eigen::Ref<const Eigen::MatrixXd>& transition_matrix, double* residual) {
  const Eigen::Index k = transition_matrix.rows();
  MOVA_ENSURE(k >= 1 && transition_matrix.cols() == k, "the transition matrix must be square");
  // πP = π ⇔ (Pᵀ − I)πᵀ = 0; the K equations are linearly dependent (the columns of Pᵀ − I sum
  // to zero), so the last one is replaced by the normalisation Σπ = 1. For an irreducible P
  // the result is non-singular and π unique (Perron–Frobenius).
  Eigen::MatrixXd a = transition_matrix.transpose() - Eigen::MatrixXd::Identity(k, k);
  a.row(k - 1).setOnes();
  Eigen::VectorXd b = Eigen::VectorXd::Zero(k);
  b[k - 1] = 1.0;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  if (!lu.isInvertible()) {
    throw InputError("the transition matrix has no unique invariant distribution (rank " +
                         std::to_string(lu.rank()) + " < " + std::to_string(k) +
                         "): the chain is reducible (8.25)",
                     Location{}, "enlarge the ring width so that every ring communicates");
  }
  const Eigen::RowVectorXd pi = lu.solve(b).transpose();
  if (residual != nullptr) {
    *residual =
        std::max((pi * transition_matrix - pi).cwiseAbs().maxCoeff(), std::abs(pi.sum() - 1.0));
  }
  return pi;
}

MarkovResult markov_chain_at_radius(const std::vector<Eigen::VectorXd>& amplitude_per_cycle_m,
                                    double state_radius_m) {
  require_radius(state_radius_m, "the state radius r");
  validate_amplitudes(amplitude_per_cycle_m);
  return chain_at_radius(pointers(amplitude_per_cycle_m), state_radius_m);
}

MarkovResult estimate_markov_chain(const std::vector<Eigen::VectorXd>& amplitude_per_cycle_m,
                                   const MarkovOptions& options) {
  options.validate();
  validate_amplitudes(amplitude_per_cycle_m);
  return estimate_validated(pointers(amplitude_per_cycle_m), options);
}

MarkovBootstrapResult bootstrap_markov_parameters(
    const std::vector<Eigen::VectorXd>& amplitude_per_cycle_m, const MarkovOptions& options,
    const BootstrapOptions& bootstrap) {
  options.validate();
  bootstrap.validate();
  validate_amplitudes(amplitude_per_cycle_m);
  const CyclePointers all = pointers(amplitude_per_cycle_m);
  MarkovBootstrapResult out;
  out.level = bootstrap.level;
  out.estimate = estimate_validated(all, options);
  out.d_mean_m = out.d_std_m = out.d_95_m = Interval{kNaN, kNaN};
  const std::size_t cycles = all.size();
  if (cycles < 2) {
    out.warnings.push_back(
        "a single movement cycle: no bootstrap intervals (cycles are the "
        "resampled unit)");
    return out;
  }
  if (cycles < 5) {
    out.warnings.push_back("only " + std::to_string(cycles) +
                           " cycles: the percentile intervals are coarse");
  }

  std::vector<CycleCounts> counts;
  counts.reserve(cycles);
  for (const auto* a : all) counts.push_back(count_cycle(*a, out.estimate.state_radius_m));
  std::mt19937_64 rng(bootstrap.seed);
  std::vector<double> d_mean, d_std, d_95;
  CountPointers drawn(cycles);
  for (int b = 0; b < bootstrap.resamples; ++b) {
    // rng() % C instead of std::uniform_int_distribution: the same draws with every standard
    // library; the modulo bias is at most C / 2⁶⁴.
    for (auto& p : drawn) p = &counts[static_cast<std::size_t>(rng() % cycles)];
    const MarkovResult r = chain_from_counts(drawn, out.estimate.state_radius_m);
    if (!r.irreducible) {
      ++out.resamples_rejected;
      continue;
    }
    d_mean.push_back(r.d_mean_m);
    d_std.push_back(r.d_std_m);
    d_95.push_back(r.d_95_m);
  }
  out.resamples_used = static_cast<int>(d_mean.size());
  if (out.resamples_used < 10) {
    out.warnings.push_back("fewer than 10 resamples gave an irreducible chain: no intervals");
    return out;
  }
  if (out.resamples_rejected * 10 > bootstrap.resamples) {
    out.warnings.push_back(std::to_string(out.resamples_rejected) +
                           " resamples were reducible and dropped: the intervals may be too "
                           "narrow; a larger ring width avoids that");
  }
  out.available = true;
  out.d_mean_m = interval_of(std::move(d_mean), bootstrap.level);
  out.d_std_m = interval_of(std::move(d_std), bootstrap.level);
  out.d_95_m = interval_of(std::move(d_95), bootstrap.level);
  return out;
}

std::string MarkovResult::brief_report() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "Markov chain of tremor amplitude: r = %.4g mm%s, M = %lld rings, %s\n",
                state_radius_m * 1e3, radius_enlarged ? " (enlarged)" : "",
                static_cast<long long>(states), irreducible ? "irreducible" : "REDUCIBLE");
  std::string out = buf;
  if (irreducible) append_distances(out, *this);
  for (const auto& w : warnings) out += "  warning: " + w + "\n";
  return out;
}

std::string MarkovBootstrapResult::brief_report() const {
  std::string out = estimate.brief_report();
  if (available) {
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "  bootstrap over cycles (%d resamples, %d reducible dropped):\n"
                  "    d_mean [%.3f, %.3f] mm, d_std [%.3f, %.3f] mm, d_95 [%.3f, %.3f] mm\n",
                  resamples_used, resamples_rejected, d_mean_m.low * 1e3, d_mean_m.high * 1e3,
                  d_std_m.low * 1e3, d_std_m.high * 1e3, d_95_m.low * 1e3, d_95_m.high * 1e3);
    out += buf;
  } else {
    out += "  bootstrap intervals unavailable\n";
  }
  for (const auto& w : warnings) out += "  warning: " + w + "\n";
  return out;
}

}  // namespace mova::tremor
