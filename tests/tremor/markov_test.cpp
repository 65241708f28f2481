#include "mova/tremor/markov.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mova/core/error.hpp"

// Thesis Table 8.3 (patient data, not public) cannot be reproduced here; every expected value
// below is either computed by hand from the definitions (8.19)–(8.30) or known by construction.

namespace mova::tremor {
namespace {

constexpr double kR = 0.5e-3;  // the thesis' ring width, 0.5 mm

/// Amplitudes in the middle of the given 1-based rings of width r.
Eigen::VectorXd amplitudes_of_states(const std::vector<int>& states, double r = kR) {
  Eigen::VectorXd a(static_cast<Eigen::Index>(states.size()));
  for (std::size_t k = 0; k < states.size(); ++k) {
    a[static_cast<Eigen::Index>(k)] = (states[k] - 0.5) * r;
  }
  return a;
}

MarkovOptions strict(double r = kR) {
  MarkovOptions o;
  o.state_radius_m = r;
  o.enlarge_until_irreducible = false;
  return o;
}

/// A simulated chain with transition matrix P (rows 0-based), amplitudes spread uniformly
/// within each ring; `cycles` cycles of `length` samples, each started from state 0.
std::vector<Eigen::VectorXd> simulate_chain(const Eigen::MatrixXd& p, int cycles, int length,
                                            std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::VectorXd> out;
  for (int c = 0; c < cycles; ++c) {
    Eigen::VectorXd a(length);
    Eigen::Index state = 0;
    for (int t = 0; t < length; ++t) {
      a[t] = (static_cast<double>(state) + 0.05 + 0.9 * unit(rng)) * kR;
      const double u = unit(rng);
      double cumulative = 0.0;
      Eigen::Index next = p.cols() - 1;
      for (Eigen::Index j = 0; j < p.cols(); ++j) {
        cumulative += p(state, j);
        if (u < cumulative) {
          next = j;
          break;
        }
      }
      state = next;
    }
    out.push_back(a);
  }
  return out;
}

/// Metropolis chain on 4 rings with uniform proposals and target π = [0.1 0.2 0.3 0.4]:
/// P_ij = ¼ min(1, π_j/π_i) for j ≠ i, so π is its invariant distribution by detailed balance.
Eigen::MatrixXd metropolis_chain(const Eigen::RowVector4d& target) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(4, 4);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (i != j) p(i, j) = 0.25 * std::min(1.0, target[j] / target[i]);
    }
    p(i, i) = 1.0 - p.row(i).sum();
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// Hand-computed chains

TEST(MarkovChain, TwoStateChainByHand) {
  // States 1,1,2,1,2,2,2,1: transitions 1→1, 1→2, 2→1, 1→2, 2→2, 2→2, 2→1, so
  // n = [[1 2] [2 2]], P = [[1/3 2/3] [1/2 1/2]]. A two-state chain [[1−a a] [b 1−b]] has
  // π = [b, a] / (a + b) = [3/7, 4/7]; d_mean = r(3/7 + 2·4/7) = 11r/7; d_std = r√(π₁π₂) =
  // r·√12/7; Σ_{i≤1} π = 3/7 < 0.95 so m̄ = 2, d_95 = 2r.
  const MarkovResult r =
      estimate_markov_chain({amplitudes_of_states({1, 1, 2, 1, 2, 2, 2, 1})}, strict());
  ASSERT_TRUE(r.irreducible) << r.brief_report();
  EXPECT_EQ(r.states, 2);
  EXPECT_FALSE(r.radius_enlarged);
  Eigen::Matrix2d counts;
  counts << 1, 2, 2, 2;
  EXPECT_EQ(r.transition_counts, Eigen::MatrixXd(counts));
  EXPECT_NEAR(r.transition_matrix(0, 1), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(r.transition_matrix(1, 0), 0.5, 1e-15);
  EXPECT_NEAR(r.invariant_distribution[0], 3.0 / 7.0, 1e-14);
  EXPECT_NEAR(r.invariant_distribution[1], 4.0 / 7.0, 1e-14);
  EXPECT_LT(r.invariant_residual, 1e-14);
  EXPECT_NEAR(r.d_mean_m, 11.0 * kR / 7.0, 1e-17);
  EXPECT_NEAR(r.d_std_m, kR * std::sqrt(12.0) / 7.0, 1e-17);
  EXPECT_EQ(r.percentile_state, 2);
  EXPECT_DOUBLE_EQ(r.d_95_m, 2.0 * kR);
}

TEST(MarkovChain, PeriodicChainSolvedDirectly) {
  // 1,2,3,1,2,3,1 is the deterministic cycle 1→2→3→1: P is a permutation (period 3), where
  // power iteration p(X_t)P^t never converges, but π = [⅓ ⅓ ⅓] is unique. d_mean = 2r,
  // d_std = r√(2/3), m̄ = 3 (Σ_{i≤2} π = ⅔).
  const MarkovResult r =
      estimate_markov_chain({amplitudes_of_states({1, 2, 3, 1, 2, 3, 1})}, strict());
  ASSERT_TRUE(r.irreducible);
  EXPECT_NEAR((r.invariant_distribution.array() - 1.0 / 3.0).abs().maxCoeff(), 0.0, 1e-15);
  EXPECT_NEAR(r.d_mean_m, 2.0 * kR, 1e-17);
  EXPECT_NEAR(r.d_std_m, kR * std::sqrt(2.0 / 3.0), 1e-17);
  EXPECT_DOUBLE_EQ(r.d_95_m, 3.0 * kR);
}

TEST(MarkovChain, PercentileStateIsTheFirstRingReachingNinetyFivePercent) {
  // Ring 1 twenty times, then ring 2, then ring 1: n11 = 19, n12 = 1, n21 = 1, i.e. the
  // two-state chain of the first test with a = 1/20, b = 1 → π = [b, a]/(a+b) =
  // [20/21, 1/21]; Σ_{i≤1} π = 0.952 ≥ 0.95, so m̄ = 1 and d_95 = r (8.30), although
  // d_mean = r(1 + 1/21).
  std::vector<int> states(20, 1);
  states.push_back(2);
  states.push_back(1);
  const MarkovResult r = estimate_markov_chain({amplitudes_of_states(states)}, strict());
  ASSERT_TRUE(r.irreducible);
  EXPECT_NEAR(r.invariant_distribution[0], 20.0 / 21.0, 1e-14);
  EXPECT_EQ(r.percentile_state, 1);
  EXPECT_DOUBLE_EQ(r.d_95_m, kR);
  EXPECT_NEAR(r.d_mean_m, kR * 22.0 / 21.0, 1e-17);
}

TEST(MarkovChain, TransitionsAreCountedWithinCyclesOnly) {
  // Cycle A: 1,2,3,2,1 and cycle B: 3,3,2. Across the boundary 1 → 3 would be a transition;
  // it must not be counted. Counts: 1→2, 2→3, 3→2, 2→1 (A) and 3→3, 3→2 (B).
  const MarkovResult r = estimate_markov_chain(
      {amplitudes_of_states({1, 2, 3, 2, 1}), amplitudes_of_states({3, 3, 2})}, strict());
  EXPECT_EQ(r.transition_counts(0, 2), 0.0);
  EXPECT_EQ(r.transition_counts.sum(), 6.0);  // (5 − 1) + (3 − 1)
  Eigen::Matrix3d counts;
  counts << 0, 1, 0, 1, 0, 1, 0, 2, 1;
  EXPECT_EQ(r.transition_counts, Eigen::MatrixXd(counts));
  EXPECT_EQ(r.visits, Eigen::Vector3d(2, 3, 3));
  // Rows sum to 1 with the denominator "transitions out of ring i" (file notes on (8.22)).
  EXPECT_NEAR((r.transition_matrix.rowwise().sum().array() - 1.0).abs().maxCoeff(), 0.0, 1e-15);
  // P = [[0 1 0] [½ 0 ½] [0 ⅔ ⅓]]: birth–death chain, π_{i+1}/π_i = P_{i,i+1}/P_{i+1,i}:
  // π ∝ [1, 2, 2·(½)/(⅔) = 3/2] → [2/9, 4/9, 3/9].
  EXPECT_NEAR(r.invariant_distribution[0], 2.0 / 9.0, 1e-14);
  EXPECT_NEAR(r.invariant_distribution[1], 4.0 / 9.0, 1e-14);
  EXPECT_NEAR(r.invariant_distribution[2], 3.0 / 9.0, 1e-14);
}

TEST(MarkovChain, RingBoundariesAndClamping) {
  // Half-open rings [r(i−1), r·i): a = r lies in ring 2; the largest amplitude (exactly 2r)
  // lies in the outermost ring M = ceil(2r / r) = 2, not in a ring 3 of its own.
  EXPECT_EQ(amplitude_state(0.0, kR, 2), 1);
  EXPECT_EQ(amplitude_state(0.999 * kR, kR, 2), 1);
  EXPECT_EQ(amplitude_state(kR, kR, 2), 2);
  EXPECT_EQ(amplitude_state(2.0 * kR, kR, 2), 2);
  EXPECT_EQ(amplitude_state(7.0 * kR, kR, 2), 2);
  Eigen::VectorXd a(4);
  a << 0.0, kR, 2.0 * kR, 0.2 * kR;
  const MarkovResult r = estimate_markov_chain({a}, strict());
  EXPECT_EQ(r.states, 2);
  EXPECT_EQ(r.visits, Eigen::Vector2d(2, 2));
}

TEST(MarkovChain, UnvisitedInnerRingsGetZeroProbability) {
  // Amplitudes 1.25 mm and 1.75 mm only (rings 3 and 4 of 0.5 mm), alternating: P on the
  // visited rings is [[0 1] [1 0]], π = [0 0 ½ ½], d_mean = r(3 + 4)/2 = 1.75 mm. The never
  // visited rings 1–2 do not make the chain reducible (file notes) but are reported.
  const MarkovResult r = estimate_markov_chain({amplitudes_of_states({3, 4, 3, 4, 3})}, strict());
  ASSERT_TRUE(r.irreducible);
  EXPECT_EQ(r.states, 4);
  EXPECT_EQ(r.lowest_visited_state, 3);
  EXPECT_EQ(r.invariant_distribution.head(2).norm(), 0.0);
  EXPECT_NEAR(r.d_mean_m, 1.75e-3, 1e-17);
  EXPECT_DOUBLE_EQ(r.d_95_m, 2e-3);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("never visited"), std::string::npos);
}

TEST(MarkovChain, InvariantDistributionOfAGivenMatrix) {
  // Non-reversible, doubly stochastic 3×3 matrix: its invariant distribution is uniform.
  Eigen::Matrix3d p;
  p << 0.1, 0.6, 0.3, 0.3, 0.1, 0.6, 0.6, 0.3, 0.1;
  double residual = 1.0;
  const Eigen::RowVectorXd pi = invariant_distribution(p, &residual);
  EXPECT_NEAR((pi.array() - 1.0 / 3.0).abs().maxCoeff(), 0.0, 1e-15);
  EXPECT_LT(residual, 1e-15);
  // A reducible matrix (two closed classes) has no unique π.
  Eigen::Matrix2d identity = Eigen::Matrix2d::Identity();
  EXPECT_THROW((void)invariant_distribution(identity), InputError);
}

// ---------------------------------------------------------------------------------------------
// Long simulated chains

TEST(MarkovChain, SimulatedChainConvergesToKnownTransitionsAndInvariant) {
  const Eigen::RowVector4d target(0.1, 0.2, 0.3, 0.4);
  const Eigen::MatrixXd p_true = metropolis_chain(target);
  // 20 cycles of 10 000 samples: 199 980 transitions, ≥ 20 000 from each ring, so each
  // estimated P_ij has a standard error ≤ √(¼/20 000) = 0.0035; 0.015 is > 4σ.
  const std::vector<Eigen::VectorXd> cycles = simulate_chain(p_true, 20, 10000, 7);
  const MarkovResult r = estimate_markov_chain(cycles, strict());
  ASSERT_TRUE(r.irreducible);
  ASSERT_EQ(r.states, 4);
  const double p_error = (r.transition_matrix - p_true).cwiseAbs().maxCoeff();
  EXPECT_LT(p_error, 0.015);
  // π of the estimate vs the target by construction (detailed balance): the empirical
  // frequencies of a chain this long have a standard error of ~0.003 (with correlation).
  const double pi_error =
      (r.invariant_distribution - Eigen::RowVectorXd(target)).cwiseAbs().maxCoeff();
  EXPECT_LT(pi_error, 0.015);
  // π of the direct solve vs the empirical state frequencies: for an empirical chain they
  // differ only by the first and last sample of each cycle (in-counts vs out-counts),
  // O(cycles / N) = 1e-4.
  const Eigen::RowVectorXd frequencies = r.visits.transpose() / r.visits.sum();
  EXPECT_LT((r.invariant_distribution - frequencies).cwiseAbs().maxCoeff(), 2e-4);
  // Parameters against those of the target: d_mean = r Σ iπ_i = 3r, d_std = r·1 = r
  // (Σ (i − 3)² π_i = 0.4 + 0.2 + 0 + 0.4 = 1), m̄ = 4.
  EXPECT_NEAR(r.d_mean_m, 3.0 * kR, 0.03 * kR);
  EXPECT_NEAR(r.d_std_m, kR, 0.03 * kR);
  EXPECT_DOUBLE_EQ(r.d_95_m, 4.0 * kR);
  std::printf("simulated 4-ring chain: max|P̂−P| = %.4f, max|π̂−π| = %.4f, d_mean = %.4f mm\n",
              p_error, pi_error, r.d_mean_m * 1e3);
}

// ---------------------------------------------------------------------------------------------
// Irreducibility and enlargement

TEST(MarkovChain, ReducibleChainIsEnlargedByWholeRings) {
  // 0.2, 0.3 mm (ring 1) then 0.7, 0.8, 0.9 mm (ring 2), never back: ring 2 is closed, the
  // chain reducible at 0.5 mm. At r = 1 mm (k = 2) all samples are in one ring: π = [1],
  // d_mean = d_95 = 1 mm, d_std = 0.
  Eigen::VectorXd a(5);
  a << 0.2e-3, 0.3e-3, 0.7e-3, 0.8e-3, 0.9e-3;
  const MarkovResult fixed = markov_chain_at_radius({a}, kR);
  EXPECT_FALSE(fixed.irreducible);
  EXPECT_TRUE(std::isnan(fixed.d_mean_m));
  EXPECT_EQ(fixed.invariant_distribution.size(), 0);

  const MarkovResult r = estimate_markov_chain({a}, MarkovOptions{});
  ASSERT_TRUE(r.irreducible);
  EXPECT_TRUE(r.radius_enlarged);
  EXPECT_DOUBLE_EQ(r.state_radius_m, 1e-3);
  EXPECT_EQ(r.states, 1);
  EXPECT_DOUBLE_EQ(r.d_mean_m, 1e-3);
  EXPECT_DOUBLE_EQ(r.d_std_m, 0.0);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].find("enlarged"), std::string::npos);
  EXPECT_NE(r.warnings[1].find("one ring"), std::string::npos);
  EXPECT_NE(r.brief_report().find("(enlarged)"), std::string::npos);

  try {
    (void)estimate_markov_chain({a}, strict());
    FAIL() << "a reducible chain without enlargement must throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("reducible"), std::string::npos) << e.what();
    EXPECT_NE(e.fix().find("enlarge_until_irreducible"), std::string::npos);
  }
}

TEST(MarkovChain, NeverVisitedIntermediateRingIsReducibleUntilMerged) {
  // States 1,3,1,3 at 0.5 mm: ring 2 is skipped (a jump over it), unreachable → reducible.
  // At r = 1 mm the amplitudes 0.25 and 1.25 mm are rings 1, 2, alternating: π = [½ ½].
  const Eigen::VectorXd a = amplitudes_of_states({1, 3, 1, 3, 1});
  EXPECT_FALSE(markov_chain_at_radius({a}, kR).irreducible);
  const MarkovResult r = estimate_markov_chain({a});
  EXPECT_TRUE(r.radius_enlarged);
  EXPECT_DOUBLE_EQ(r.state_radius_m, 1e-3);
  EXPECT_NEAR(r.invariant_distribution[0], 0.5, 1e-15);
  EXPECT_NEAR(r.d_mean_m, 1.5e-3, 1e-17);
}

TEST(MarkovChain, StaysReducibleUpToTheLargestRadius) {
  // 0.5 mm then 9.5 mm, never back: reducible up to r = 9.5 mm > max 5 mm.
  Eigen::VectorXd a(4);
  a << 0.5e-3, 0.6e-3, 9.5e-3, 9.6e-3;
  try {
    (void)estimate_markov_chain({a});
    FAIL() << "must throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stays reducible"), std::string::npos) << e.what();
    EXPECT_NE(e.fix().find("max_state_radius_m"), std::string::npos);
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(MarkovChainBadInput, ClearErrors) {
  const Eigen::VectorXd good = amplitudes_of_states({1, 2, 1});
  EXPECT_THROW((void)estimate_markov_chain({}), InputError);
  EXPECT_THROW((void)estimate_markov_chain({good, Eigen::VectorXd()}), InputError);
  EXPECT_THROW((void)estimate_markov_chain({Eigen::VectorXd::Constant(1, 1e-3)}), InputError);
  try {
    Eigen::VectorXd bad = good;
    bad[2] = std::numeric_limits<double>::quiet_NaN();
    (void)estimate_markov_chain({good, bad});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cycle 1"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().sample, 2);
  }
  try {
    Eigen::VectorXd bad = good;
    bad[1] = -1e-3;
    (void)estimate_markov_chain({bad});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("negative"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().sample, 1);
  }
  try {
    (void)estimate_markov_chain({Eigen::VectorXd::Zero(50)});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("every tremor amplitude is zero"), std::string::npos);
  }
  // Amplitudes in millimetres passed as metres: thousands of rings.
  EXPECT_THROW((void)estimate_markov_chain({Eigen::VectorXd::LinSpaced(10, 1.0, 8.0)}), InputError);
}

TEST(MarkovChainBadInput, BadOptions) {
  const Eigen::VectorXd good = amplitudes_of_states({1, 2, 1});
  for (const double r : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()}) {
    MarkovOptions o;
    o.state_radius_m = r;
    EXPECT_THROW(o.validate(), ConfigError) << r;
    EXPECT_THROW((void)estimate_markov_chain({good}, o), ConfigError) << r;
    EXPECT_THROW((void)markov_chain_at_radius({good}, r), ConfigError) << r;
  }
  MarkovOptions o;
  o.max_state_radius_m = 0.1e-3;  // below state_radius_m
  EXPECT_THROW(o.validate(), ConfigError);
  o.enlarge_until_irreducible = false;
  EXPECT_NO_THROW(o.validate());
  BootstrapOptions b;
  b.level = 1.0;
  EXPECT_THROW(b.validate(), ConfigError);
  b = BootstrapOptions{};
  b.resamples = 5;
  EXPECT_THROW(b.validate(), ConfigError);
}

// ---------------------------------------------------------------------------------------------
// Bootstrap over cycles

TEST(MarkovBootstrap, IntervalsCoverTheTruthAndShrinkWithMoreCycles) {
  const Eigen::RowVector4d target(0.1, 0.2, 0.3, 0.4);
  const Eigen::MatrixXd p_true = metropolis_chain(target);
  BootstrapOptions b;
  b.resamples = 400;
  b.level = 0.99;  // four coverage checks below: a miss of one in ~25 runs, not one in 5
  const MarkovBootstrapResult few =
      bootstrap_markov_parameters(simulate_chain(p_true, 10, 400, 11), strict(), b);
  const MarkovBootstrapResult many =
      bootstrap_markov_parameters(simulate_chain(p_true, 160, 400, 12), strict(), b);
  ASSERT_TRUE(few.available) << few.brief_report();
  ASSERT_TRUE(many.available) << many.brief_report();
  EXPECT_EQ(few.resamples_used + few.resamples_rejected, 400);
  // The truth d_mean = 3r, d_std = r (see the simulated-chain test) lies inside the 99 %
  // intervals, and so does the full-data estimate.
  for (const auto* res : {&few, &many}) {
    EXPECT_LE(res->d_mean_m.low, 3.0 * kR);
    EXPECT_GE(res->d_mean_m.high, 3.0 * kR);
    EXPECT_LE(res->d_std_m.low, kR);
    EXPECT_GE(res->d_std_m.high, kR);
    EXPECT_LE(res->d_mean_m.low, res->estimate.d_mean_m);
    EXPECT_GE(res->d_mean_m.high, res->estimate.d_mean_m);
  }
  // 16 times the cycles: the width shrinks like 1/√C, to about ¼.
  const double ratio =
      (many.d_mean_m.high - many.d_mean_m.low) / (few.d_mean_m.high - few.d_mean_m.low);
  EXPECT_GT(ratio, 0.15);
  EXPECT_LT(ratio, 0.4);
  std::printf(
      "bootstrap d_mean: 10 cycles [%.4f, %.4f] mm, 160 cycles [%.4f, %.4f] mm, "
      "width ratio %.3f\n",
      few.d_mean_m.low * 1e3, few.d_mean_m.high * 1e3, many.d_mean_m.low * 1e3,
      many.d_mean_m.high * 1e3, ratio);
}

TEST(MarkovBootstrap, SeedMakesItReproducible) {
  const std::vector<Eigen::VectorXd> cycles =
      simulate_chain(metropolis_chain(Eigen::RowVector4d(0.1, 0.2, 0.3, 0.4)), 8, 300, 5);
  BootstrapOptions b;
  b.resamples = 100;
  const MarkovBootstrapResult one = bootstrap_markov_parameters(cycles, strict(), b);
  const MarkovBootstrapResult two = bootstrap_markov_parameters(cycles, strict(), b);
  EXPECT_EQ(one.d_mean_m.low, two.d_mean_m.low);
  EXPECT_EQ(one.d_std_m.high, two.d_std_m.high);
  b.seed += 1;
  const MarkovBootstrapResult other = bootstrap_markov_parameters(cycles, strict(), b);
  EXPECT_NE(one.d_mean_m.low, other.d_mean_m.low);
}

TEST(MarkovBootstrap, SingleCycleHasNoIntervals) {
  const MarkovBootstrapResult r =
      bootstrap_markov_parameters({amplitudes_of_states({1, 2, 3, 2, 1, 2})}, strict());
  EXPECT_FALSE(r.available);
  EXPECT_TRUE(std::isnan(r.d_mean_m.low));
  EXPECT_TRUE(r.estimate.irreducible);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.brief_report().find("unavailable"), std::string::npos);
}

}  // namespace
}  // namespace mova::tremor
