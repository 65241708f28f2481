// The identification on the shared benchmark data (skipped when the data are absent): the
// free-run simulation RMSEs on Silverbox and Cascaded Tanks against the data README's reference
// results, and recursive LAVA against the independent test vector.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "mova/io/reader.hpp"
#include "mova/sysid/lava.hpp"
#include "mova/sysid/metrics.hpp"
#include "mova/sysid/model.hpp"
#include "test_support.hpp"

namespace mova::sysid {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

VectorXd column(const Recording& r, const char* name) {
  const ExtraColumn* c = r.find_extra(name);
  if (c == nullptr) throw InputError(std::string("no column ") + name, {}, "use the shared file");
  return c->values;
}

IdentificationOptions orders(int na, int nb, int nk, BasisKind basis, int m = 3) {
  IdentificationOptions o;
  o.orders.na = na;
  o.orders.nb = nb;
  o.orders.nk = nk;
  o.basis = basis;
  o.basis_functions = m;
  return o;
}

// Free-run RMSE over the test record after `init` samples.
double simulation_rmse(const IdentifiedModel& model, const MatrixXd& u, const MatrixXd& y,
                       Index init) {
  const ModelResponse r = simulate(model, u, y, init);
  EXPECT_EQ(r.diverged_at, -1);
  const Index n = y.rows() - init;
  return fit_metrics(y.bottomRows(n), r.output.bottomRows(n)).rmse(0);
}

// Silverbox (README: the official multisine split, train [40650, 105712), test [105712,
// 127400), 50 initial samples, RMSE in mV).
class SysidBenchmarkSilverbox : public ::testing::Test {
 protected:
  void load(const std::filesystem::path& dir) {
    io::ReadOptions ro;
    ro.rate_hz = 1e7 / 16384.0;
    const Recording r = io::read_csv(dir / "silverbox_SNLS80mV.csv", ro);
    const VectorXd u = column(r, "u_V"), y = column(r, "y_V");
    ASSERT_EQ(u.size(), 131072);
    train.input = u.segment(40650, 105712 - 40650);
    train.output = y.segment(40650, 105712 - 40650);
    test_u = u.segment(105712, 127400 - 105712);
    test_y = y.segment(105712, 127400 - 105712);
  }
  double rmse_mv(const IdentificationOptions& o) {
    const IdentifiedModel m = identify({train}, o);
    return 1e3 * simulation_rmse(m, test_u, test_y, 50);
  }
  IdentificationData train;
  MatrixXd test_u, test_y;
};

// README: ARX (na = nb = 2) 7.79 mV. That is the ARX with the input lags u(t−1), u(t−2)
// (nk = 1: we get 7.788 mV; nk = 0 gives 7.724). Least squares has one answer (P(0)'s ridge of
// 1e-5 is negligible against Σ φφᵀ), so the figure must be reproduced to its two decimals:
// ±0.02 mV is the rounding (0.005) plus a margin for the platform, and it is tight enough to
// tell the delay apart (nk = 0 is 0.066 mV off).
TEST_F(SysidBenchmarkSilverbox, ArxMatchesTheReference) {
  MOVA_REQUIRE_DATA("sysid");
  load(data_dir);
  EXPECT_NEAR(rmse_mv(orders(2, 2, 1, BasisKind::kNone)), 7.79, 0.02);
}

// README: LAVA with na = nb = 4, M = 6 on centred [y(t−1), u(t−1)] (nk = 1) 4.02 mV, and the
// target "≤ 4.02 mV". The README does not state the domain scale: over scales of 1.2–1.5 we
// get 4.02–3.87 mV (1.3, the default: 3.961), so ±0.1 mV covers that choice; a latent part that
// does nothing gives the linear model's 8.45 mV, a wrong delay (nk = 0) 1.2 mV.
TEST_F(SysidBenchmarkSilverbox, LavaMatchesTheReference) {
  MOVA_REQUIRE_DATA("sysid");
  load(data_dir);
  const IdentifiedModel m = identify({train}, orders(4, 4, 1, BasisKind::kLaplace, 6));
  const double lava = 1e3 * simulation_rmse(m, test_u, test_y, 50);
  EXPECT_NEAR(lava, 4.02, 0.1);
  EXPECT_LE(lava, 4.02);
  EXPECT_EQ(m.nz(), 36);
  EXPECT_GT(m.nonzero(), 0);
  EXPECT_LT(m.nonzero(), 36);  // sparse: 9 of 36 here
}

// Cascaded Tanks (README: estimate on *_est, test on *_val, 5 initial samples, RMSE in V):
// ARX (na = nb = 3) 0.65 V. We get 0.652 V (nk = 0; nk = 1: 0.648): ±0.01 V is the rounding
// plus a margin.
TEST(SysidBenchmarkTanks, ArxMatchesTheReference) {
  MOVA_REQUIRE_DATA("sysid");
  const Recording r = io::read_csv(data_dir / "cascaded_tanks.csv");
  IdentificationData train;
  train.input = column(r, "u_est_V");
  train.output = column(r, "y_est_V");
  const IdentifiedModel m = identify({train}, orders(3, 3, 0, BasisKind::kNone));
  EXPECT_NEAR(simulation_rmse(m, column(r, "u_val_V"), column(r, "y_val_V"), 5), 0.65, 0.01);
}

// The independent test vector (its README): Θ and Z after 50 and 300 steps to 1e-12; after 10
// steps the reference itself is good to about 5e-12 (P(0) = 1e5 makes the first steps
// ill-conditioned), so 2e-11 there.
TEST(SysidBenchmarkData, LavaTestVector) {
  MOVA_REQUIRE_DATA("sysid");
  const Recording r = io::read_csv(data_dir / "lava_testvector_siso.csv");
  const VectorXd u = column(r, "u"), y = column(r, "y");
  std::ifstream file(data_dir / "lava_testvector_siso_expected.json");
  const nlohmann::json expected = nlohmann::json::parse(file);
  ASSERT_EQ(u.size(), 300);
  const LatentBasis basis(BasisKind::kLaplace, 4, VectorXd::Zero(2), VectorXd::Constant(2, 3.0));
  Lava lava(3, 16, 1);
  VectorXd phi(3), gamma(16), v(2), out(1);
  for (Index t = 0; t < u.size(); ++t) {
    gamma.setZero();  // φ(0) = [0, 0, 1], γ(0) = 0
    phi << 0.0, 0.0, 1.0;
    if (t > 0) {
      phi << y(t - 1), u(t - 1), 1.0;
      v << y(t - 1), u(t - 1);
      basis.evaluate(v, gamma);
    }
    out(0) = y(t);
    lava.update(phi, gamma, out);
    const std::string step = std::to_string(t + 1);
    if (!expected["expected_after_steps"].contains(step)) continue;
    const nlohmann::json& e = expected["expected_after_steps"][step];
    const double tol = t + 1 == 10 ? 2e-11 : 1e-12;
    const MatrixXd theta = lava.theta();
    for (Index k = 0; k < 3; ++k)
      EXPECT_NEAR(theta(0, k), e["Theta"][0][k].get<double>(), tol) << "step " << step;
    for (Index k = 0; k < 16; ++k)
      EXPECT_NEAR(lava.z()(0, k), e["Z"][0][k].get<double>(), tol) << "step " << step << " Z" << k;
  }
}

}  // namespace
}  // namespace mova::sysid
