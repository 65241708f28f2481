#include "mova/sysid/lava.hpp"

#include <cmath>
#include <string>

#include "../core/option_checks.hpp"

namespace mova::sysid {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// The two loops that take the time (nγ = 625: ~95 % of it), written plainly so that the
// compiler vectorises them, and cloned for AVX2 + FMA where the processor has them (chosen at
// load time), which doubles their speed over the x86-64 baseline's SSE2.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define MOVA_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define MOVA_SIMD_CLONES
#endif

// T += e vᵀ + v eᵀ on the lower triangle of the column-major n × n matrix t, and on the whole
// of the columns marked active.
MOVA_SIMD_CLONES void symmetric_rank2_update(double* t, Index n, const double* e, const double* v,
                                             const char* active) {
  for (Index j = 0; j < n; ++j) {
    double* column = t + j * n;
    const double ej = e[j];
    const double vj = v[j];
    for (Index i = active[j] ? 0 : j; i < n; ++i) column[i] += e[i] * vj + v[i] * ej;
  }
}

// T z is recomputed from T once in this many samples (and kept up to date in between).
constexpr Index kTzRefreshSamples = 1000;

// y += a x
MOVA_SIMD_CLONES void add_scaled(double* y, const double* x, double a, Index n) {
  for (Index i = 0; i < n; ++i) y[i] += a * x[i];
}

}  // namespace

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
  active_.assign(static_cast<std::size_t>(n_gamma), 0);
  tz_ = MatrixXd::Zero(n_gamma, n_outputs);
  for (VectorXd* v : {&p_phi_, &k_, &theta_row_, &psi_phi_theta_, &lin_residual_}) v->resize(n_phi);
  for (VectorXd* v : {&residual_, &h_k_, &rank2_, &zeta_, &rho_, &weight_sq_}) v->resize(n_gamma);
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
  k_ = p_phi_ / denominator;
  p_.noalias() -= k_ * p_phi_.transpose();
  residual_ = gamma;
  residual_.noalias() -= h_.transpose() * phi;  // a-priori error of the γ fit
  h_k_.noalias() = h_.transpose() * k_;         // Hᵀk with the old H
  h_.noalias() += k_ * residual_.transpose();
  theta_row_ = y;
  theta_row_.noalias() -= theta_bar_ * phi;
  theta_bar_.noalias() += theta_row_ * k_.transpose();

  // 3. T = Ψγγ − ΨφγᵀH − HᵀΨφγ + HᵀΨφφH. With H = P Ψφγ (recursive least squares from
  // H(0) = 0, P(0) = p0·I) this is V − HᵀH/p0, V = Ψγγ − ΨφγᵀPΨφγ the least-squares residual
  // Gram. V grows by e eᵀ/(1 + φᵀPφ) (e the a-priori error), and HᵀH by g eᵀ + e gᵀ + kᵀk e eᵀ
  // (g = Hᵀk): T += e vᵀ + v eᵀ, v = c₁/2 · e − g/p0.
  ++n_;
  if (n_gamma == 0) return;
  const double p0 = options_.initial_covariance;
  const double c1 = 1.0 / denominator - k_.squaredNorm() / p0;
  rank2_ = (0.5 * c1) * residual_ - h_k_ / p0;
  symmetric_rank2_update(t_.data(), n_gamma, residual_.data(), rank2_.data(), active_.data());
  weight_sq_ = psi_gamma_gamma_diag_ / static_cast<double>(n_);
  // T z follows T: (T + e vᵀ + v eᵀ) z = T z + e (vᵀz) + v (eᵀz), O(nγ) instead of a column of
  // T per non-zero entry of z. Recomputed from T now and then, so that rounding cannot pile up.
  for (Index i = 0; i < z_.rows(); ++i) {
    if (n_ % kTzRefreshSamples == 0) {
      tz_.col(i).setZero();
      for (Index j = 0; j < n_gamma; ++j)
        if (z_(i, j) != 0.0) add_scaled(tz_.col(i).data(), t_.col(j).data(), z_(i, j), n_gamma);
    } else {
      const double vz = z_.row(i).dot(rank2_), ez = z_.row(i).dot(residual_);
      tz_.col(i) += vz * residual_ + ez * rank2_;
    }
  }

  // 4. Z, output by output; then the columns no output uses any more stop being kept whole.
  for (Index i = 0; i < z_.rows(); ++i) update_z(i);
  for (Index j = 0; j < n_gamma; ++j)
    if (active_[static_cast<std::size_t>(j)] && (z_.col(j).array() == 0.0).all())
      active_[static_cast<std::size_t>(j)] = 0;
}

// Column j of T made whole: its part above the diagonal from row j of the lower triangle.
void Lava::activate(Index j) {
  for (Index i = 0; i < j; ++i) t_(i, j) = t_(j, i);
  active_[static_cast<std::size_t>(j)] = 1;
}

void Lava::update_z(Index i) {
  const Index n_gamma = t_.rows();
  theta_row_ = theta_bar_.row(i).transpose();
  psi_phi_theta_.noalias() = psi_phi_phi_ * theta_row_;
  const double kappa =
      psi_yy_(i) + theta_row_.dot(psi_phi_theta_) - 2 * theta_row_.dot(psi_phi_y_.col(i));
  // ρ = Ψγy − Ψφγᵀθ̄ᵀ − Hᵀ(Ψφy − Ψφφθ̄ᵀ)
  rho_ = psi_gamma_y_.col(i);
  rho_.noalias() -= psi_phi_gamma_.transpose() * theta_row_;
  lin_residual_ = psi_phi_y_.col(i) - psi_phi_theta_;
  rho_.noalias() -= h_.transpose() * lin_residual_;

  // ζ = ρ − T z and η = κ − 2ρᵀz + zᵀTz.
  zeta_ = rho_ - tz_.col(i);
  double eta = kappa - 2 * z_.row(i).dot(rho_) + z_.row(i).dot(tz_.col(i));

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
      if (!active_[static_cast<std::size_t>(j)]) activate(j);
      eta += beta * delta * delta + 2 * delta * zeta_(j);
      add_scaled(zeta_.data(), t_.col(j).data(), delta, n_gamma);
      z_(i, j) = z_new;
    }
  }
  tz_.col(i) = rho_ - zeta_;  // T z for the new z
}

MatrixXd Lava::theta() const {
  MatrixXd theta = theta_bar_;
  if (z_.cols() > 0) theta.noalias() -= z_ * h_.transpose();
  return theta;
}

MatrixXd Lava::latent_gram() const { return t_.selfadjointView<Eigen::Lower>(); }

}  // namespace mova::sysid
