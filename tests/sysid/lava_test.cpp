// Recursive LAVA (docs/identification.md): against the reference test vector, against a direct
// implementation that forms every quantity from its definition, and the bases' properties.

#include "mova/sysid/lava.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>

#include "mova/core/error.hpp"
#include "mova/sysid/regressors.hpp"
#include "test_support.hpp"

namespace mova::sysid {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// The recursion of docs/identification.md step by step, with T formed from its definition
// every sample: O(nφ nγ²) per sample, the cost Lava avoids (see lava.hpp). Written separately
// from src/sysid/lava.cpp.
class DirectLava {
 public:
  DirectLava(Index n_phi, Index n_gamma, Index ny, double p0 = 1e5)
      : pff(MatrixXd::Zero(n_phi, n_phi)),
        pgg(MatrixXd::Zero(n_gamma, n_gamma)),
        pyy(MatrixXd::Zero(ny, ny)),
        pfg(MatrixXd::Zero(n_phi, n_gamma)),
        pfy(MatrixXd::Zero(n_phi, ny)),
        pgy(MatrixXd::Zero(n_gamma, ny)),
        p(MatrixXd::Identity(n_phi, n_phi) * p0),
        h(MatrixXd::Zero(n_phi, n_gamma)),
        theta_bar(MatrixXd::Zero(ny, n_phi)),
        z(MatrixXd::Zero(ny, n_gamma)) {}

  void update(const VectorXd& phi, const VectorXd& gamma, const VectorXd& y) {
    pff += phi * phi.transpose();
    pgg += gamma * gamma.transpose();
    pyy += y * y.transpose();
    pfg += phi * gamma.transpose();
    pfy += phi * y.transpose();
    pgy += gamma * y.transpose();
    p -= p * phi * phi.transpose() * p / (1.0 + phi.dot(p * phi));
    h += p * phi * (gamma.transpose() - phi.transpose() * h);
    theta_bar += (y - theta_bar * phi) * phi.transpose() * p;
    const MatrixXd t = pgg - pfg.transpose() * h - h.transpose() * pfg + h.transpose() * pff * h;
    ++n;
    for (Index i = 0; i < z.rows(); ++i) {
      const VectorXd th = theta_bar.row(i).transpose();
      VectorXd zi = z.row(i).transpose();
      const double kappa = pyy(i, i) + th.dot(pff * th) - 2 * th.dot(pfy.col(i));
      const VectorXd rho =
          pgy.col(i) - pfg.transpose() * th - h.transpose() * pfy.col(i) + h.transpose() * pff * th;
      double eta = kappa - 2 * rho.dot(zi) + zi.dot(t * zi);
      VectorXd zeta = rho - t * zi;
      for (int sweep = 0; sweep < 3; ++sweep) {
        for (Index j = 0; j < zi.size(); ++j) {
          const double w = std::sqrt(pgg(j, j) / static_cast<double>(n));
          const double beta = t(j, j);
          const double alpha = eta + beta * zi(j) * zi(j) + 2 * zeta(j) * zi(j);
          const double g = zeta(j) + beta * zi(j);
          double z_new = 0;
          if (beta > w * w && alpha * beta - g * g > 0 && alpha * w * w < g * g) {
            z_new = (g > 0 ? 1 : -1) * (std::abs(g) / beta - w / (beta * std::sqrt(beta - w * w)) *
                                                                 std::sqrt(alpha * beta - g * g));
          }
          const double delta = zi(j) - z_new;
          eta += beta * delta * delta + 2 * delta * zeta(j);
          zeta += t.col(j) * delta;
          zi(j) = z_new;
        }
      }
      z.row(i) = zi.transpose();
    }
    last_t = t;
  }
  [[nodiscard]] MatrixXd theta() const { return theta_bar - z * h.transpose(); }

  MatrixXd pff, pgg, pyy, pfg, pfy, pgy, p, h, theta_bar, z, last_t;
  Index n = 0;
};

// A nonlinear two-output system with three inputs, its regressors [y(t−1), x(t), 1] and a
// Laplace basis of [y1(t−1), x1(t)].
struct Sequence {
  std::vector<VectorXd> phi, gamma, y;
};
Sequence nonlinear_sequence(Index n, int m) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const LatentBasis basis(BasisKind::kLaplace, m, VectorXd::Zero(2), VectorXd::Constant(2, 3.0));
  Sequence s;
  VectorXd y_prev = VectorXd::Zero(2);
  for (Index t = 0; t < n; ++t) {
    VectorXd x(3);
    x << std::sin(0.1 * static_cast<double>(t)) + 0.3 * noise(rng), noise(rng), 0.5 * noise(rng);
    VectorXd phi(6);
    phi << y_prev, x, 1.0;
    VectorXd v(2);
    v << y_prev(0), x(0);
    VectorXd gamma(basis.size());
    basis.evaluate(v, gamma);
    VectorXd y(2);
    y << 0.6 * y_prev(0) + 0.4 * x(0) - 0.5 * std::tanh(2 * y_prev(0)) * x(0) + 0.01 * noise(rng),
        0.3 * y_prev(1) + 0.2 * x(1) + 0.1 * x(2) * x(2) + 0.01 * noise(rng);
    s.phi.push_back(phi);
    s.gamma.push_back(gamma);
    s.y.push_back(y);
    y_prev = y;
  }
  return s;
}

TEST(Lava, MatchesTheDirectFormOfEveryStep) {
  const Sequence s = nonlinear_sequence(400, 4);
  Lava lava(6, 16, 2);
  DirectLava direct(6, 16, 2);
  for (std::size_t t = 0; t < s.y.size(); ++t) {
    lava.update(s.phi[t], s.gamma[t], s.y[t]);
    direct.update(s.phi[t], s.gamma[t], s.y[t]);
  }
  // The recursive T against its definition: equal up to rounding (relative to its size).
  EXPECT_LT((lava.latent_gram() - direct.last_t).norm(), 1e-10 * direct.last_t.norm());
  EXPECT_LT((lava.z() - direct.z).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((lava.theta() - direct.theta()).cwiseAbs().maxCoeff(), 1e-9);
  // Not a vacuous comparison: the nonlinearity gives some non-zero latent parameters in both
  // outputs, and far fewer than all of them.
  const Index nonzero = (lava.z().array() != 0.0).count();
  EXPECT_GT(nonzero, 2);
  EXPECT_LT(nonzero, 32);
  EXPECT_EQ(lava.samples(), 400);
}

// Lava keeps V's lower triangle up to 31 samples behind, keeps whole columns only for the
// functions Z has used in the last 64 samples and recomputes V z once in 1024 samples. Over a
// long record whose nonlinearity changes halfway, functions are let go and taken up again;
// every sample must still equal the direct form's. With P(0) = I instead of 1e5·I the terms
// HᵀH/p0 by which V differs from T are large, so that their signs and scale are checked too.
TEST(Lava, MatchesTheDirectFormOverALongRecordWhoseNonlinearityChanges) {
  Sequence s = nonlinear_sequence(2500, 6);
  for (std::size_t t = 1250; t < s.y.size(); ++t) s.y[t](0) += 0.8 * std::cos(2 * s.phi[t](2));
  for (const double p0 : {1e5, 1.0}) {
    Lava lava(6, 36, 2, LavaOptions{3, p0});
    DirectLava direct(6, 36, 2, p0);
    Index released = 0, taken_up_after_release = 0, previous_kept = 0;
    double worst = 0.0;
    for (std::size_t t = 0; t < s.y.size(); ++t) {
      lava.update(s.phi[t], s.gamma[t], s.y[t]);
      direct.update(s.phi[t], s.gamma[t], s.y[t]);
      worst = std::max(worst, (lava.z() - direct.z).cwiseAbs().maxCoeff());
      if (lava.kept_columns() < previous_kept) ++released;
      if (lava.kept_columns() > previous_kept && released > 0) ++taken_up_after_release;
      previous_kept = lava.kept_columns();
      // The V z recomputed from the kept columns at samples 1024 and 2048 is used.
      if (t + 1 == 1024 || t + 1 == 2048) {
        EXPECT_GT((lava.z().array() != 0.0).count(), 0);
      }
    }
    EXPECT_LT(worst, 1e-8) << "p0 " << p0;
    EXPECT_LT((lava.theta() - direct.theta()).cwiseAbs().maxCoeff(), 1e-9) << "p0 " << p0;
    EXPECT_LT((lava.latent_gram() - direct.last_t).norm(), 1e-10 * direct.last_t.norm());
    EXPECT_GT(released, 0) << "p0 " << p0;
    EXPECT_GT(taken_up_after_release, 0) << "p0 " << p0;
  }
}

// Odd sizes, one function, and blocks of 16 rows with tails: the triangle's kernel.
TEST(Lava, MatchesTheDirectFormForOddAndTinyBases) {
  for (const int m : {1, 7}) {
    const Sequence s = nonlinear_sequence(300, m);
    const Index n_gamma = static_cast<Index>(m) * m;
    Lava lava(6, n_gamma, 2);
    DirectLava direct(6, n_gamma, 2);
    for (std::size_t t = 0; t < s.y.size(); ++t) {
      lava.update(s.phi[t], s.gamma[t], s.y[t]);
      direct.update(s.phi[t], s.gamma[t], s.y[t]);
    }
    EXPECT_LT((lava.latent_gram() - direct.last_t).norm(), 1e-10 * direct.last_t.norm()) << m;
    EXPECT_LT((lava.z() - direct.z).cwiseAbs().maxCoeff(), 1e-9) << m;
    EXPECT_LT((lava.theta() - direct.theta()).cwiseAbs().maxCoeff(), 1e-9) << m;
  }
}

TEST(Lava, WithoutALatentPartIsRegularisedLeastSquares) {
  const Sequence s = nonlinear_sequence(300, 2);
  Lava lava(6, 0, 2);
  MatrixXd pff = MatrixXd::Zero(6, 6), pfy = MatrixXd::Zero(6, 2);
  for (std::size_t t = 0; t < s.y.size(); ++t) {
    lava.update(s.phi[t], VectorXd(0), s.y[t]);
    pff += s.phi[t] * s.phi[t].transpose();
    pfy += s.phi[t] * s.y[t].transpose();
  }
  // RLS from P(0) = 1e5·I is least squares with the ridge I/1e5, exactly.
  const MatrixXd expected = (pff + MatrixXd::Identity(6, 6) * 1e-5).ldlt().solve(pfy).transpose();
  EXPECT_LT((lava.theta() - expected).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(Lava, ReproducesTheReferenceTestVector) {
  const auto dir = test::shared_data_dir();
  if (dir.empty()) GTEST_SKIP() << "../shared/data is absent: the LAVA test vector is not checked";
  std::ifstream csv(dir / "sysid/lava_testvector_siso.csv");
  std::ifstream json_file(dir / "sysid/lava_testvector_siso_expected.json");
  ASSERT_TRUE(csv && json_file);
  const nlohmann::json expected = nlohmann::json::parse(json_file);
  std::vector<double> u, y;
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::stringstream fields(line);
    std::string t, ui, yi;
    std::getline(fields, t, ',');
    std::getline(fields, ui, ',');
    std::getline(fields, yi, ',');
    u.push_back(std::stod(ui));
    y.push_back(std::stod(yi));
  }
  ASSERT_EQ(u.size(), 300u);
  // The vector's configuration: φ = [y(t−1), u(t−1), 1], γ the Laplace basis of the same two
  // on [−3, 3]² with M = 4, both zero at t = 0 (no history).
  const LatentBasis basis(BasisKind::kLaplace, 4, VectorXd::Zero(2), VectorXd::Constant(2, 3.0));
  VectorXd at(16);
  basis.evaluate(Eigen::Vector2d(0.5, -1.0), at);
  for (Index j = 0; j < 16; ++j) EXPECT_NEAR(at(j), expected["gamma_at_x=[0.5,-1.0]"][j], 1e-15);

  Lava lava(3, 16, 1);
  for (std::size_t t = 0; t < u.size(); ++t) {
    VectorXd phi = Eigen::Vector3d(0, 0, 1);
    VectorXd gamma = VectorXd::Zero(16);
    if (t > 0) {
      phi << y[t - 1], u[t - 1], 1.0;
      basis.evaluate(Eigen::Vector2d(y[t - 1], u[t - 1]), gamma);
    }
    lava.update(phi, gamma, VectorXd::Constant(1, y[t]));
    const std::string step = std::to_string(t + 1);
    if (!expected["expected_after_steps"].contains(step)) continue;
    // After 10 steps P(0) = 1e5·I still dominates and the problem is ill-conditioned: two
    // exact-arithmetic-equivalent orders of operations (ours and the direct form) differ by
    // ~4e-12 there, so the reference itself is only good to that. Later steps: 1e-12.
    const double tolerance = t + 1 == 10 ? 1e-11 : 1e-12;
    const nlohmann::json& e = expected["expected_after_steps"][step];
    const MatrixXd theta = lava.theta();
    for (Index j = 0; j < 3; ++j) EXPECT_NEAR(theta(0, j), e["Theta"][0][j], tolerance) << step;
    for (Index j = 0; j < 16; ++j) EXPECT_NEAR(lava.z()(0, j), e["Z"][0][j], tolerance) << step;
  }
}

// ∫ϕ_i ϕ_j over [−L, L] by the midpoint rule.
MatrixXd basis_inner_products(BasisKind kind, int m, double l) {
  const LatentBasis basis(kind, m, VectorXd::Zero(1), VectorXd::Constant(1, l));
  const int steps = 20000;
  MatrixXd g = MatrixXd::Zero(m, m);
  VectorXd values(m);
  for (int k = 0; k < steps; ++k) {
    const double s = -l + (k + 0.5) * 2 * l / steps;
    basis.evaluate(VectorXd::Constant(1, s), values);
    g += values * values.transpose() * (2 * l / steps);
  }
  return g;
}

TEST(LatentBasis, LaplaceAndFourierFunctionsAreOrthonormalOnTheirBox) {
  for (BasisKind kind : {BasisKind::kLaplace, BasisKind::kFourier}) {
    const MatrixXd g = basis_inner_products(kind, 7, 2.5);
    EXPECT_LT((g - MatrixXd::Identity(7, 7)).cwiseAbs().maxCoeff(), 1e-6) << enum_name(kind);
  }
  // The Laplace functions vanish at the box' edges (Dirichlet boundary).
  const LatentBasis basis(BasisKind::kLaplace, 5, VectorXd::Constant(1, 1.0), VectorXd::Ones(1));
  VectorXd values(5);
  basis.evaluate(VectorXd::Constant(1, 2.0), values);
  EXPECT_LT(values.cwiseAbs().maxCoeff(), 1e-15);
}

TEST(LatentBasis, TensorProductRunsTheFirstVariableFastestAndClampsOutsideTheBox) {
  const LatentBasis basis(BasisKind::kLaplace, 3, Eigen::Vector2d(1.0, -1.0),
                          Eigen::Vector2d(2.0, 0.5));
  ASSERT_EQ(basis.size(), 9);
  VectorXd gamma(9);
  const Eigen::Vector2d v(1.7, -1.2);
  EXPECT_FALSE(basis.evaluate(v, gamma));
  const auto phi = [](int j, double s, double l) {
    return std::sin(std::numbers::pi * j * (s + l) / (2 * l)) / std::sqrt(l);
  };
  for (int j2 = 1; j2 <= 3; ++j2)
    for (int j1 = 1; j1 <= 3; ++j1)
      EXPECT_NEAR(gamma((j2 - 1) * 3 + (j1 - 1)), phi(j1, 0.7, 2.0) * phi(j2, -0.2, 0.5), 1e-15);
  VectorXd edge(9);
  EXPECT_TRUE(basis.evaluate(Eigen::Vector2d(10.0, -1.2), gamma));
  basis.evaluate(Eigen::Vector2d(3.0, -1.2), edge);
  EXPECT_EQ(gamma, edge);
}

TEST(LatentBasis, FitCentresTheDataAndPadsItsRange) {
  MatrixXd samples(4, 2);
  samples << 0, 10, 1, 10, 2, 10, 5, 10;  // the second variable is constant
  const LatentBasis basis = LatentBasis::fit(BasisKind::kLaplace, 3, samples, 1.5);
  EXPECT_DOUBLE_EQ(basis.centre()(0), 2.0);
  EXPECT_DOUBLE_EQ(basis.half_width()(0), 1.5 * 3.0);
  EXPECT_DOUBLE_EQ(basis.centre()(1), 10.0);
  EXPECT_DOUBLE_EQ(basis.half_width()(1), 1.0);
}

TEST(LatentBasis, RefusesBadDomainsAndBasesTooLargeToStore) {
  test::expect_config_error(
      [] { LatentBasis(BasisKind::kLaplace, 3, VectorXd::Zero(2), VectorXd::Constant(2, 0.0)); },
      {"half-width"});
  test::expect_config_error(
      [] { LatentBasis(BasisKind::kLaplace, 5, VectorXd::Zero(8), VectorXd::Ones(8)); },
      {"390625", "IdentificationOptions::basis_functions"});
  test::expect_config_error([] { (void)parse_enum<sysid::BasisKind>("wavelet"); },
                            {"wavelet", "laplace"});
  test::expect_config_error([] { Lava(3, 4, 1, LavaOptions{0, 1e5}); }, {"sweep"});
}

}  // namespace
}  // namespace mova::sysid
