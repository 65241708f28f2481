// Paper III's identification experiments (thesis 7.3.1, 7.4.1) in brief: the trends of
// Tables 7.1-7.4 on our simulations. bench/lava_paper3.cpp prints the full tables; the numbers
// quoted here are what it measured (seed 1; it scores balance models from sample 12 and servo
// models from sample 2, this test from sample 6), and the margins cover that and rounding.

#include <gtest/gtest.h>

#include "mova/balance/servo_states.hpp"
#include "mova/balance/torque.hpp"
#include "mova/sim/balance.hpp"
#include "mova/sim/servo.hpp"
#include "mova/sysid/metrics.hpp"
#include "mova/sysid/model.hpp"

namespace mova::balance {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using sysid::BasisKind;
using sysid::IdentificationData;
using sysid::IdentificationOptions;
using sysid::IdentifiedModel;
using sysid::ModelResponse;

struct Split {
  IdentificationData train, valid;
};

double validation_fit(const Split& d, int na, int nb, int m, int lags, Index output,
                      Index* nonzero = nullptr) {
  IdentificationOptions o;
  o.orders = {na, nb, 0, true};
  o.basis = m > 0 ? BasisKind::kLaplace : BasisKind::kNone;
  o.basis_functions = m;
  o.latent_lags = lags;
  const IdentifiedModel model = sysid::identify({d.train}, o);
  if (nonzero != nullptr) *nonzero = model.nonzero();
  const Index init = 6;
  const ModelResponse r = sysid::simulate(model, d.valid.input, d.valid.output, init);
  const Index rows = d.valid.output.rows() - init;
  return sysid::fit_metrics(d.valid.output.bottomRows(rows), r.output.bottomRows(rows))
      .fit_pct(output);
}

Split servo(bool nonlinear) {
  sim::ServoOptions o;
  o.nonlinear = nonlinear;
  const sim::ServoSimulation s = sim::simulate_servo(o);
  const MatrixXd x = estimate_servo_states(sim::servo_recording(s), s.phi_rad(0));
  const Index h = x.rows() / 2;  // first half estimation, second validation (7.4.1)
  return {{.input = x.topRows(h), .output = s.u_V.head(h)},
          {.input = x.bottomRows(x.rows() - h), .output = s.u_V.tail(x.rows() - h)}};
}

IdentificationData balance_run(bool nonlinear, std::uint64_t seed) {
  sim::BalanceOptions o;
  o.seed = seed;
  o.controller.nonlinear = nonlinear;
  const sim::BalanceSimulation s = sim::simulate_balance(o);
  const BalanceTorqueResult r = estimate_balance_torque(sim::balance_recording(s, o));
  const Index n = s.t_s.size() - 1;  // the last sample has no successor in (7.14)
  return {.input = r.states.topRows(n), .output = r.estimate.torque.topRows(n)};
}

TEST(PaperIII, ServoLinearControllerIsFoundLinear) {
  const Split d = servo(false);
  // Table 7.3: (0, 1) 58.6 %, (1, 2) 98.6 %. Ours: 70.9 and 99.5 %.
  EXPECT_LT(validation_fit(d, 0, 1, 0, 2, 0), 80.0);
  EXPECT_GT(validation_fit(d, 1, 2, 0, 2, 0), 98.6);
  // With 243 latent parameters the FIT stays (the thesis: Z all zero; ours: 8 non-zero).
  Index nonzero = 0;
  EXPECT_GT(validation_fit(d, 1, 2, 3, 2, 0, &nonzero), 98.6);
  EXPECT_LT(nonzero, 25);
}

TEST(PaperIII, ServoNonlinearControllerNeedsTheLatentPart) {
  const Split d = servo(true);
  // Table 7.4: linear models 33-54 %, LAVA (1, 2) with 243 parameters 87.8 %.
  // Ours: (1, 2) linear 66.4 %, with 243 latent parameters 95.4 % (49 non-zero).
  const double linear = validation_fit(d, 1, 2, 0, 2, 0);
  Index nonzero = 0;
  const double lava = validation_fit(d, 1, 2, 3, 2, 0, &nonzero);
  EXPECT_LT(linear, 75.0);
  EXPECT_GT(lava, 90.0);
  EXPECT_GT(nonzero, 10);
  EXPECT_LT(nonzero, 243 / 2);
}

TEST(PaperIII, BalanceControllersFromTheImuEstimates) {
  // Separate estimation and validation runs (7.3.1). Ours differ from Tables 7.1-7.2: our
  // controller's 0.1 s delay and activation dynamics are not static in the current state, so
  // linear models reach 81/86 % at nb = 6 (the thesis: 94.5/96.2 %), and more with nb = 12.
  const Split lin{balance_run(false, 1), balance_run(false, 2)};
  const double nb1 = validation_fit(lin, 0, 1, 0, 1, 0);
  const double nb6 = validation_fit(lin, 0, 6, 0, 1, 0);
  EXPECT_NEAR(nb1, 70.1, 3.0);
  EXPECT_NEAR(nb6, 81.4, 3.0);
  // The latent part does not improve on the linear controller (Table 7.1's last row).
  EXPECT_NEAR(validation_fit(lin, 0, 6, 3, 1, 0), nb6, 1.0);

  const Split nl{balance_run(true, 3), balance_run(true, 4)};
  // Table 7.2: the nonlinear controller gains from the latent part (our 84.8 -> 85.2 % at the
  // ankle with 162 parameters; the thesis 74.2 -> 76.8 %).
  EXPECT_GT(validation_fit(nl, 0, 6, 3, 1, 0), validation_fit(nl, 0, 6, 0, 1, 0) + 0.2);
}

}  // namespace
}  // namespace mova::balance
