#include "mova/sysid/lava.hpp"

#include <cmath>
#include <string>

#include "../core/option_checks.hpp"

namespace mova::sysid {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

void LavaOptions::validate() const {
  detail::require(sweeps >= 1, "LAVA needs at least one coordinate-descent sweep per sample" +
                                   detail::got(sweeps) + ". Fix: use sweeps >= 1 (default 3)");
  detail::require_positive(initial_covariance, "LAVA's initial covariance P(0)",
                           "use a large value such as 1e5 (the default)");
}

Lava::Lava(Index n_phi, Index n_gamma, Index n_outputs, const LavaOptions& options)
    : options_(options) {
  options_.validate();
  detail::require(n_phi >= 1 && n_gamma >= 0 && n_outputs >= 1,
                  "LAVA needs nphi >= 1, ngamma >= 0 and at least one output (got nphi " +
                      std::to_string(n_phi) + ", ngamma " + std::to_string(n_gamma) + ", outputs " +
                      std::to_string(n_outputs) + "). Fix: check the model orders");
  psi_phi_phi_ = MatrixXd::Zero(n_phi, n_phi);
  psi_phi_gamma_ = MatrixXd::Zero(n_phi, n_gamma);
  psi_phi_y_ = MatrixXd::Zero(n_phi, n_outputs);
  psi_gamma_y_ = MatrixXd::Zero(n_gamma, n_outputs);
  psi_yy_ = VectorXd::Zero(n_outputs);
  psi_gamma_gamma_diag_ = VectorXd::Zero(n_gamma);
  p_ = MatrixXd::Identity(n_phi, n_phi) * options_.initial_covariance;
  h_ = MatrixXd::Zero(n_phi, n_gamma);
  theta_bar_ = MatrixXd::Zero(n_outputs, n_phi);
  z_ = MatrixXd::Zero(n_outputs, n_gamma);
  t_ = MatrixXd::Zero(n_gamma, n_gamma);
  p_phi_.resize(n_phi);
  residual_.resize(n_gamma);
  h_k_.resize(n_gamma);
  rank2_.resize(n_gamma);
  zeta_.resize(n_gamma);
  rho_.resize(n_gamma);
  weight_sq_.resize(n_gamma);
}

void Lava::update(const Eigen::Ref<const VectorXd>& phi, const Eigen::Ref<const VectorXd>& gamma,
                  const Eigen::Ref<const VectorXd>& y) {
  const Index n_gamma = t_.rows();
  // 1. Second moments (only what step 4 reads: Ψγγ enters through T and its diagonal).
  psi_phi_phi_.noalias() += phi * phi.transpose();
  psi_phi_gamma_.noalias() += phi * gamma.transpose();
  psi_phi_y_.noalias() += phi * y.transpose();
  psi_gamma_y_.noalias() += gamma * y.transpose();
  psi_yy_.array() += y.array().square();
  psi_gamma_gamma_diag_.array() += gamma.array().square();

  // 2. Recursive least squares of y and of γ on φ: k = P_new φ = P φ / (1 + φᵀPφ).
  p_phi_.noalias() = p_ * phi;
  const double denominator = 1.0 + phi.dot(p_phi_);
  p_.noalias() -= (p_phi_ / denominator) * p_phi_.transpose();
  const VectorXd k = p_phi_ / denominator;
  residual_.noalias() = gamma - h_.transpose() * phi;  // a-priori error of the γ fit
  h_k_.noalias() = h_.transpose() * k;                 // Hᵀk with the old H
  h_.noalias() += k * residual_.transpose();
  theta_bar_.noalias() += (y - theta_bar_ * phi) * k.transpose();

  // 3. T = Ψγγ − ΨφγᵀH − HᵀΨφγ + HᵀΨφφH. With H = P Ψφγ (recursive least squares from
  // H(0) = 0, P(0) = p0·I) this is V − HᵀH/p0, V = Ψγγ − ΨφγᵀPΨφγ the least-squares residual
  // Gram. V grows by e eᵀ/(1 + φᵀPφ) (e the a-priori error), and HᵀH by g eᵀ + e gᵀ + kᵀk e eᵀ
  // (g = Hᵀk): T += e vᵀ + v eᵀ, v = c₁/2 · e − g/p0.
  ++n_;
  if (n_gamma == 0) return;
  const double p0 = options_.initial_covariance;
  const double c1 = 1.0 / denominator - k.squaredNorm() / p0;
  rank2_ = (0.5 * c1) * residual_ - h_k_ / p0;
  t_.noalias() += residual_ * rank2_.transpose();
  t_.noalias() += rank2_ * residual_.transpose();
  weight_sq_ = psi_gamma_gamma_diag_ / static_cast<double>(n_);

  // 4. Z, output by output.
  for (Index i = 0; i < z_.rows(); ++i) update_z(i);
}

void Lava::update_z(Index i) {
  const Index n_gamma = t_.rows();
  const VectorXd theta_bar = theta_bar_.row(i).transpose();
  const VectorXd psi_phi_theta = psi_phi_phi_ * theta_bar;
  const double kappa =
      psi_yy_(i) + theta_bar.dot(psi_phi_theta) - 2 * theta_bar.dot(psi_phi_y_.col(i));
  // ρ = Ψγy − Ψφγᵀθ̄ᵀ − Hᵀ(Ψφy − Ψφφθ̄ᵀ)
  rho_.noalias() = psi_gamma_y_.col(i) - psi_phi_gamma_.transpose() * theta_bar;
  const VectorXd lin_residual = psi_phi_y_.col(i) - psi_phi_theta;
  rho_.noalias() -= h_.transpose() * lin_residual;

  // ζ = ρ − T z and η = κ − 2ρᵀz + zᵀTz from z's non-zero entries only (z is sparse).
  zeta_ = rho_;
  double eta = kappa;
  for (Index j = 0; j < n_gamma; ++j) {
    const double zj = z_(i, j);
    if (zj == 0.0) continue;
    zeta_.noalias() -= t_.col(j) * zj;
    eta -= 2 * rho_(j) * zj;
  }
  // zᵀTz = zᵀ(ρ − ζ)
  for (Index j = 0; j < n_gamma; ++j) {
    const double zj = z_(i, j);
    if (zj != 0.0) eta += zj * (rho_(j) - zeta_(j));
  }

  for (int sweep = 0; sweep < options_.sweeps; ++sweep) {
    for (Index j = 0; j < n_gamma; ++j) {
      const double beta = t_(j, j);
      const double zj = z_(i, j);
      const double alpha = eta + beta * zj * zj + 2 * zeta_(j) * zj;
      const double g = zeta_(j) + beta * zj;
      const double w2 = weight_sq_(j);
      double z_new = 0.0;
      if (beta > w2 && alpha * beta - g * g > 0 && alpha * w2 < g * g) {
        const double w = std::sqrt(w2);
        z_new = std::copysign(std::abs(g) / beta - w / (beta * std::sqrt(beta - w2)) *
                                                       std::sqrt(alpha * beta - g * g),
                              g);
      }
      const double delta = zj - z_new;
      if (delta == 0.0) continue;
      eta += beta * delta * delta + 2 * delta * zeta_(j);
      zeta_.noalias() += t_.col(j) * delta;
      z_(i, j) = z_new;
    }
  }
}

MatrixXd Lava::theta() const {
  MatrixXd theta = theta_bar_;
  if (z_.cols() > 0) theta.noalias() -= z_ * h_.transpose();
  return theta;
}

}  // namespace mova::sysid
