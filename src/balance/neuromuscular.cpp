#include "mova/balance/neuromuscular.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include "mova/control/lti.hpp"

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"

namespace mova::balance {
namespace {

using mova::detail::number;

}  // namespace

std::complex<double> ActivationDynamics::response(double omega) const {
  if (!enabled) return 1.0;
  const double w0 = natural_frequency_rad_s;
  return w0 * w0 / std::complex<double>(w0 * w0 - omega * omega, 2.0 * damping * w0 * omega);
}

void SigmoidNonlinearity::validate() const {
  detail::require_option(std::isfinite(gain) && gain > 1.0, "sigmoid gain K",
                         "> 1, as (7.12) takes ln(K - 1)", gain, "use K = 1.2 (Paper III)");
  detail::require_option(std::isfinite(flatness) && flatness >= 0.0, "sigmoid flatness b", ">= 0",
                         flatness, "use b = 5 (Paper III)");
  detail::require_option(std::isfinite(threshold_rad) && threshold_rad > 0.0,
                         "sigmoid threshold phi0", "> 0 rad", threshold_rad,
                         "use 10 deg = 0.1745 rad (Paper III)");
}

double SigmoidNonlinearity::operator()(double phi) const {
  // (7.12), then (7.11) written with the logistic 1/(1 + e^{b−φ'}), which cannot overflow.
  const double phi_prime = std::abs(phi) / threshold_rad * (flatness - std::log(gain - 1.0));
  return gain * phi / (1.0 + std::exp(flatness - phi_prime));
}

double sensory_weighting(const Eigen::Vector3d& weights, const Eigen::Vector3d& channels) {
  return weights.dot(channels);  // (2.46)
}

void NeuromuscularController::validate() const {
  detail::require(passive_gain.allFinite() && active_gain.allFinite(),
                  "controller gains must be finite. Fix: check the gain matrices");
  detail::require_option(std::isfinite(delay_s) && delay_s >= 0.0, "controller delay", ">= 0 s",
                         delay_s, "use e.g. 0.1 s");
  if (activation.enabled) {
    detail::require_option(std::isfinite(activation.natural_frequency_rad_s) &&
                               activation.natural_frequency_rad_s > 0.0,
                           "activation omega0", "> 0 rad/s", activation.natural_frequency_rad_s,
                           "use 16.8 rad/s");
    detail::require_option(std::isfinite(activation.damping) && activation.damping > 0.0,
                           "activation zeta", "> 0", activation.damping, "use 0.99");
  }
  if (nonlinear) nonlinearity.validate();
}

Eigen::Matrix2cd NeuromuscularController::frequency_response(double omega) const {
  using C = std::complex<double>;
  const C iw(0.0, omega);
  const C active = std::exp(-iw * delay_s) * activation.response(omega);
  const Eigen::Matrix2cd passive =
      passive_gain.leftCols<2>().cast<C>() + iw * passive_gain.rightCols<2>().cast<C>();
  const Eigen::Matrix2cd reflex =
      active_gain.leftCols<2>().cast<C>() + iw * active_gain.rightCols<2>().cast<C>();
  return passive + active * reflex;
}

Eigen::Matrix<double, 2, 4> joint_pd_gain(double k1, double b1, double k2, double b2) {
  // Joint angles θ = J φ with J = [[1, 0], [−1, 1]] (ankle φ1, hip φ2 − φ1).
  Eigen::Matrix<double, 2, 4> gain;
  gain << k1, 0.0, b1, 0.0, -k2, k2, -b2, b2;
  return gain;
}

NeuromuscularController default_balance_controller() {
  NeuromuscularController c;
  c.passive_gain = joint_pd_gain(40.5, 68.8, 20.0, 20.0);
  c.active_gain << 831.0, 266.0, 348.0, 123.0, 129.0, 256.0, 92.0, 83.0;
  c.delay_s = 0.1;
  c.activation = {true, 16.8, 0.99};
  return c;
}

NeuromuscularController pd_controller(const Eigen::Matrix<double, 2, 4>& gain) {
  NeuromuscularController c;
  c.passive_gain = gain;
  c.activation.enabled = false;
  return c;
}

namespace {

// Spectral radius of the linear loop discretised exactly at step_s, with the delay as a line
// of delay/step_s samples.
double discrete_loop_radius(const biomech::DoublePendulum& plant,
                            const NeuromuscularController& controller, double step_s) {
  const double steps = controller.delay_s / step_s;
  const auto delay_steps = static_cast<Eigen::Index>(std::lround(steps));
  if (std::abs(steps - static_cast<double>(delay_steps)) > 1e-9 * std::max(1.0, steps)) {
    throw ConfigError("the controller delay " + number(controller.delay_s) +
                      " s is not a multiple of the stability-check step " + number(step_s) +
                      " s. Fix: give the delay in whole milliseconds or pass a step that "
                      "divides it");
  }
  const control::LinearSystem lin = plant.linearise();
  // Continuous part: plant (4) with the passive feedback closed and the activation (a, ȧ per
  // joint); its input is the delayed active command s(t) = −K_a x(t − τ).
  const bool act = controller.activation.enabled;
  const Eigen::Index nc = act ? 8 : 4;
  Eigen::MatrixXd Ac = Eigen::MatrixXd::Zero(nc, nc);
  Eigen::MatrixXd Bc = Eigen::MatrixXd::Zero(nc, 2);
  Ac.topLeftCorner(4, 4) = lin.A - lin.B * controller.passive_gain;
  if (act) {
    const double w0 = controller.activation.natural_frequency_rad_s;
    const double z = controller.activation.damping;
    Ac.block(0, 4, 4, 2) = lin.B;  // T_a = a
    Ac.block(4, 6, 2, 2).setIdentity();
    Ac.block(6, 4, 2, 2) = -w0 * w0 * Eigen::Matrix2d::Identity();
    Ac.block(6, 6, 2, 2) = -2.0 * z * w0 * Eigen::Matrix2d::Identity();
    Bc.block(6, 0, 2, 2) = w0 * w0 * Eigen::Matrix2d::Identity();
  } else {
    Bc.topRows(4) = lin.B;
  }
  const control::DiscreteSystem step = control::zero_order_hold({Ac, Bc}, step_s);
  // Augmented state [continuous; x(k−1); …; x(k−d)]; the command uses x(k−d) (x(k) if d = 0).
  const Eigen::Index n = nc + 4 * delay_steps;
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n, n);
  big.topLeftCorner(nc, nc) = step.F;
  const Eigen::MatrixXd command = -step.G * controller.active_gain;
  if (delay_steps == 0) {
    big.topLeftCorner(nc, 4) += command;
  } else {
    big.block(0, nc + 4 * (delay_steps - 1), nc, 4) = command;
    big.block(nc, 0, 4, 4).setIdentity();
    for (Eigen::Index k = 1; k < delay_steps; ++k) {
      big.block(nc + 4 * k, nc + 4 * (k - 1), 4, 4).setIdentity();
    }
  }
  return control::spectral_radius(big);
}

}  // namespace

LoopStability balance_loop_stability(const biomech::DoublePendulum& plant,
                                     const NeuromuscularController& controller, double step_s) {
  controller.validate();
  if (!(std::isfinite(step_s) && step_s > 0)) {
    throw ConfigError("the stability-check step must be > 0 s (got " + number(step_s) +
                      "). Fix: use 0.005 s");
  }
  // The sampled delay line's decay rate converges to the continuous loop's at first order in
  // the step (docs/balance.md, Stability, gives the rates): Richardson's extrapolation from
  // step and step/2 removes the first-order term.
  const double coarse = discrete_loop_radius(plant, controller, step_s);
  const double fine = discrete_loop_radius(plant, controller, 0.5 * step_s);
  LoopStability out;
  out.spectral_radius = fine;
  out.decay_rate_1_s = 2.0 * (-std::log(fine) / (0.5 * step_s)) - (-std::log(coarse) / step_s);
  return out;
}

}  // namespace mova::balance
