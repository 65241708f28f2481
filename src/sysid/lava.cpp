#include "mova/sysid/lava.hpp"

#include <cmath>
#include <memory>
#include <string>

#include "../core/option_checks.hpp"

namespace mova::sysid {

using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// The loops that take the time, plain loops that the compiler vectorises or GCC vector types,
// cloned for AVX2 + FMA where the processor has them (chosen at load time); bench/README.md
// gives the gain over the x86-64 baseline's SSE2.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define MOVA_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define MOVA_SIMD_CLONES
#endif

// y += a x
MOVA_SIMD_CLONES void add_scaled(double* y, const double* x, double a, Index n) {
  for (Index i = 0; i < n; ++i) y[i] += a * x[i];
}

// W += E Eᵀ on the lower triangle of the column-major n × n matrix w; e is n × k, column-major.
// Sixteen rows of two columns at a time are summed over the k samples in registers, so that each
// entry of W is read and written once per k samples instead of once per sample and each load
// of e serves two columns: the update is bound by the processor's arithmetic, not the memory's
// speed. (GCC does not vectorise such sums by itself, hence its vector types.)
typedef double Lanes __attribute__((vector_size(32), aligned(8), may_alias));
MOVA_SIMD_CLONES void add_gram_lower(double* w, const double* e, Index n, Index k) {
  const auto dot = [&](Index i, Index j) {
    double sum = 0.0;
    for (Index s = 0; s < k; ++s) sum += e[s * n + i] * e[s * n + j];
    return sum;
  };
  Index j = 0;
  for (; j + 1 < n; j += 2) {
    double* w0 = w + j * n;
    double* w1 = w0 + n;
    w0[j] += dot(j, j);
    Index i = j + 1;
    for (; i + 16 <= n; i += 16) {
      Lanes a0{}, a1{}, a2{}, a3{}, b0{}, b1{}, b2{}, b3{};
      for (Index s = 0; s < k; ++s) {
        const double* es = e + s * n;
        const double c0 = es[j], c1 = es[j + 1];
        const Lanes* x = reinterpret_cast<const Lanes*>(es + i);
        const Lanes x0 = x[0], x1 = x[1], x2 = x[2], x3 = x[3];
        a0 += x0 * c0, a1 += x1 * c0, a2 += x2 * c0, a3 += x3 * c0;
        b0 += x0 * c1, b1 += x1 * c1, b2 += x2 * c1, b3 += x3 * c1;
      }
      Lanes* y0 = reinterpret_cast<Lanes*>(w0 + i);
      Lanes* y1 = reinterpret_cast<Lanes*>(w1 + i);
      y0[0] += a0, y0[1] += a1, y0[2] += a2, y0[3] += a3;
      y1[0] += b0, y1[1] += b1, y1[2] += b2, y1[3] += b3;
    }
    for (; i < n; ++i) w0[i] += dot(i, j), w1[i] += dot(i, j + 1);
  }
  if (j < n) w[j * n + j] += dot(j, j);  // the last column of an odd n: its diagonal only
}

// x += E c (the k samples of e, n × k column-major, that x has not had yet, with weights c);
// then, if y is given, y += a x. One pass over x for the descent's first use of a column in a
// sample (see Lava::update_z).
MOVA_SIMD_CLONES void catch_up(double* x, const double* e, const double* c, Index n, Index k,
                               double* y, double a) {
  Index i = 0;
  for (; i + 8 <= n; i += 8) {
    Lanes* xi = reinterpret_cast<Lanes*>(x + i);
    Lanes x0 = xi[0], x1 = xi[1];
    for (Index s = 0; s < k; ++s) {
      const Lanes* es = reinterpret_cast<const Lanes*>(e + s * n + i);
      x0 += es[0] * c[s], x1 += es[1] * c[s];
    }
    xi[0] = x0, xi[1] = x1;
    if (y != nullptr) {
      Lanes* yi = reinterpret_cast<Lanes*>(y + i);
      yi[0] += x0 * a, yi[1] += x1 * a;
    }
  }
  for (; i < n; ++i) {
    for (Index s = 0; s < k; ++s) x[i] += e[s * n + i] * c[s];
    if (y != nullptr) y[i] += a * x[i];
  }
}

// V's lower triangle takes the samples' rank-one terms this many at a time.
constexpr Index kPendingSamples = 32;
// A column of V is let go once Z has not used it for more than this many samples, so that a
// function that is zero now and then is not completed again and again.
constexpr Index kIdleSamples = 64;
// V z is recomputed from V's columns once in this many samples (and carried in between); a
// multiple of kPendingSamples, so that the columns are current then.
constexpr Index kVzRefreshSamples = 32 * kPendingSamples;

}  // namespace

// How the descent's Gram is kept (docs/identification.md, Cost). The latent residual Gram
// T = Ψγγ − ΨφγᵀH − HᵀΨφγ + HᵀΨφφH, whose definition costs O(nφ nγ²) per sample, is never
// formed: with H the recursive least-squares fit of γ on φ from H(0) = 0, P(0) = p0·I, it
// equals V − HᵀH/p0 with V = Ψγγ − ΨφγᵀPΨφγ, the fit's regularised cost (its residual Gram
// plus HᵀH/p0), which has an exact rank-one recursion. The descent reads T's diagonal, T z and
// the columns of the functions Z uses. V's diagonal and V z are kept current every sample; V's
// lower triangle, and the columns kept whole for Z, take the samples kPendingSamples at a time
// (a column earlier when the descent reads it), so that the O(nγ²) part runs at the processor's
// speed rather than the memory's. Per sample: nγ²/2 multiply-adds for the triangle, about
// nγ·|kept| to keep the columns, and sweeps · nγ · |changed| for the descent. Memory: nγ²
// doubles for the triangle, kPendingSamples·nγ for the waiting samples and nγ per kept column.

// Per-sample work vectors, sized once so that update() does not allocate.
struct Lava::Scratch {
  VectorXd p_phi, k, theta_row, psi_phi_theta, lin_residual, hz, hu;  // nφ
  VectorXd residual, zeta, rho, weight_sq, t_diagonal, h_norm;        // nγ
  VectorXd y_error;                                                   // ny

  void resize(Index n_phi, Index n_gamma, Index n_outputs) {
    y_error.resize(n_outputs);
    for (VectorXd* v : {&p_phi, &k, &theta_row, &psi_phi_theta, &lin_residual, &hz, &hu})
      v->resize(n_phi);
    for (VectorXd* v : {&residual, &zeta, &rho, &weight_sq, &t_diagonal, &h_norm})
      v->resize(n_gamma);
  }
};

Lava::ScratchBuffers::ScratchBuffers() : buffers_(std::make_unique<Scratch>()) {}
Lava::ScratchBuffers::ScratchBuffers(const ScratchBuffers& other)
    : buffers_(std::make_unique<Scratch>(*other.buffers_)) {}
Lava::ScratchBuffers& Lava::ScratchBuffers::operator=(const ScratchBuffers& other) {
  if (this != &other) buffers_ = std::make_unique<Scratch>(*other.buffers_);
  return *this;
}
Lava::ScratchBuffers::ScratchBuffers(ScratchBuffers&& other) noexcept = default;
Lava::ScratchBuffers& Lava::ScratchBuffers::operator=(ScratchBuffers&& other) noexcept = default;
Lava::ScratchBuffers::~ScratchBuffers() = default;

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
  v_lower_ = MatrixXd::Zero(n_gamma, n_gamma);
  v_diagonal_ = VectorXd::Zero(n_gamma);
  pending_ = MatrixXd::Zero(n_gamma, n_gamma == 0 ? 0 : kPendingSamples);
  v_columns_.resize(static_cast<std::size_t>(n_gamma));
  last_used_.assign(static_cast<std::size_t>(n_gamma), -1);
  applied_.assign(static_cast<std::size_t>(n_gamma), 0);
  vz_ = MatrixXd::Zero(n_gamma, n_outputs);
  scratch_.get().resize(n_phi, n_gamma, n_outputs);
}

void Lava::update(const Eigen::Ref<const VectorXd>& phi, const Eigen::Ref<const VectorXd>& gamma,
                  const Eigen::Ref<const VectorXd>& y) {
  const Index n_gamma = v_lower_.rows();
  Scratch& scratch = scratch_.get();
  // 1. Second moments (only what step 4 reads: Ψγγ enters through V and its diagonal).
  psi_phi_phi_.noalias() += phi * phi.transpose();
  psi_phi_gamma_.noalias() += phi * gamma.transpose();
  psi_phi_y_.noalias() += phi * y.transpose();
  psi_gamma_y_.noalias() += gamma * y.transpose();
  psi_yy_.array() += y.array().square();
  psi_gamma_gamma_diag_.array() += gamma.array().square();

  // 2. Recursive least squares of y and of γ on φ: k = P_new φ = P φ / (1 + φᵀPφ).
  scratch.p_phi.noalias() = p_ * phi;
  const double denominator = 1.0 + phi.dot(scratch.p_phi);
  scratch.k = scratch.p_phi / denominator;
  p_.noalias() -= scratch.k * scratch.p_phi.transpose();
  scratch.residual = gamma;
  scratch.residual.noalias() -= h_.transpose() * phi;  // a-priori error of the γ fit
  h_.noalias() += scratch.k * scratch.residual.transpose();
  scratch.y_error = y;
  scratch.y_error.noalias() -= theta_bar_ * phi;
  theta_bar_.noalias() += scratch.y_error * scratch.k.transpose();

  // 3. T = V − HᵀH/p0 (the comment above Lava::Scratch), V growing by ẽẽᵀ, ẽ = e/√(1 + φᵀPφ)
  // with e the a-priori error: V's diagonal and V z now, its lower triangle and the kept
  // columns once kPendingSamples samples wait in pending_ (a column earlier when read).
  ++n_;
  if (n_gamma == 0) return;
  const double p0 = options_.initial_covariance;
  scratch.residual /= std::sqrt(denominator);  // ẽ
  v_diagonal_.array() += scratch.residual.array().square();
  pending_.col(pending_count_++) = scratch.residual;
  // V z follows V: O(nγ) instead of a column of V per non-zero entry of z.
  for (Index i = 0; i < z_.rows(); ++i)
    vz_.col(i) += z_.row(i).dot(scratch.residual) * scratch.residual;
  if (pending_count_ == pending_.cols()) flush_pending();
  scratch.h_norm = h_.colwise().norm().transpose();
  scratch.t_diagonal = v_diagonal_ - scratch.h_norm.cwiseAbs2() / p0;
  scratch.weight_sq = psi_gamma_gamma_diag_ / static_cast<double>(n_);

  // 4. Z, output by output; then the columns no output has used for a while are let go.
  for (Index i = 0; i < z_.rows(); ++i) update_z(i);
  std::erase_if(active_, [&](Index j) {
    const auto u = static_cast<std::size_t>(j);
    if (!(z_.col(j).array() == 0.0).all()) last_used_[u] = n_;
    if (n_ - last_used_[u] <= kIdleSamples) return false;
    v_columns_[u] = VectorXd();
    last_used_[u] = -1;
    return true;
  });
}

// The pending samples go into V's lower triangle and the kept columns; and now and then V z is
// recomputed from those columns, so that rounding cannot pile up in its recursion.
void Lava::flush_pending() {
  const Index n_gamma = v_lower_.rows();
  for (const Index j : active_) bring_up_to_date(j, nullptr, 0.0);
  add_gram_lower(v_lower_.data(), pending_.data(), n_gamma, pending_count_);
  pending_count_ = 0;
  for (const Index j : active_) applied_[static_cast<std::size_t>(j)] = 0;
  if (n_ % kVzRefreshSamples != 0) return;
  vz_.setZero();
  for (Index i = 0; i < z_.rows(); ++i)
    for (const Index j : active_)
      if (z_(i, j) != 0.0)
        add_scaled(vz_.col(i).data(), v_columns_[static_cast<std::size_t>(j)].data(), z_(i, j),
                   n_gamma);
}

// Kept column j takes the pending samples it has not had; then y += a·V[:, j] if y is given.
void Lava::bring_up_to_date(Index j, double* y, double a) {
  const auto u = static_cast<std::size_t>(j);
  const Index from = applied_[u], lag = pending_count_ - from;
  double* column = v_columns_[u].data();
  if (lag == 0) {
    if (y != nullptr) add_scaled(y, column, a, v_lower_.rows());
    return;
  }
  double weights[kPendingSamples];
  for (Index s = 0; s < lag; ++s) weights[s] = pending_(j, from + s);
  catch_up(column, pending_.col(from).data(), weights, v_lower_.rows(), lag, y, a);
  applied_[u] = pending_count_;
}

// Column j of V made whole and current: its part on and below the diagonal from column j of
// the lower triangle, the part above from row j, and the pending samples.
void Lava::activate(Index j) {
  const Index n_gamma = v_lower_.rows();
  VectorXd& column = v_columns_[static_cast<std::size_t>(j)];
  column.resize(n_gamma);
  for (Index i = 0; i < j; ++i) column(i) = v_lower_(j, i);
  column.tail(n_gamma - j) = v_lower_.col(j).tail(n_gamma - j);
  if (pending_count_ > 0)
    column.noalias() +=
        pending_.leftCols(pending_count_) * pending_.row(j).head(pending_count_).transpose();
  last_used_[static_cast<std::size_t>(j)] = n_;
  applied_[static_cast<std::size_t>(j)] = pending_count_;
  active_.push_back(j);
}

void Lava::update_z(Index i) {
  const Index n_gamma = v_lower_.rows();
  Scratch& scratch = scratch_.get();
  const double p0 = options_.initial_covariance;
  scratch.theta_row = theta_bar_.row(i).transpose();
  scratch.psi_phi_theta.noalias() = psi_phi_phi_ * scratch.theta_row;
  const double kappa = psi_yy_(i) + scratch.theta_row.dot(scratch.psi_phi_theta) -
                       2 * scratch.theta_row.dot(psi_phi_y_.col(i));
  // ρ = Ψγy − Ψφγᵀθ̄ᵀ − Hᵀ(Ψφy − Ψφφθ̄ᵀ)
  scratch.rho = psi_gamma_y_.col(i);
  scratch.rho.noalias() -= psi_phi_gamma_.transpose() * scratch.theta_row;
  scratch.lin_residual = psi_phi_y_.col(i) - scratch.psi_phi_theta;
  scratch.rho.noalias() -= h_.transpose() * scratch.lin_residual;

  // T z = V z − Hᵀ(H z)/p0; ζ = ρ − T z and η = κ − 2ρᵀz + zᵀTz. The descent changes ζ by
  // T[:,j]δ = V[:,j]δ − Hᵀ(H[:,j]δ)/p0: ζ (scratch.zeta) takes the first term, and the second
  // is summed in scratch.hu = Σ H[:,j]δ/p0 and applied to ζ_j when it is read.
  scratch.hz.noalias() = h_ * z_.row(i).transpose();
  scratch.rho.noalias() += h_.transpose() * scratch.hz / p0;  // ρ + HᵀHz/p0, so that ζ = ρ − V z
  scratch.zeta = scratch.rho - vz_.col(i);
  double eta = kappa - 2 * z_.row(i).dot(scratch.rho) + z_.row(i).dot(vz_.col(i)) +
               scratch.hz.squaredNorm() / p0;
  scratch.hu.setZero();
  double hu_norm = 0.0;  // ‖hu‖ from above; 0 while hu = 0

  const Index n_phi = h_.rows();
  double* const zeta = scratch.zeta.data();
  double* const hu = scratch.hu.data();
  for (int sweep = 0; sweep < options_.sweeps; ++sweep) {
    for (Index j = 0; j < n_gamma; ++j) {
      const double beta = scratch.t_diagonal(j);
      const double w2 = scratch.weight_sq(j);
      const double zj = z_(i, j);
      double zeta_j = zeta[j];
      if (zj == 0.0) {
        // It stays zero unless β > w² and ζ_j² > η w² (α = η, g = ζ_j); the correction
        // Hᵀhu is at most ‖H[:,j]‖ ‖hu‖, so most functions are settled without it.
        if (!(beta > w2)) continue;
        const double bound = std::abs(zeta_j) + scratch.h_norm(j) * hu_norm;
        if (bound * bound <= eta * w2) continue;
      }
      const double* const hj = h_.data() + j * n_phi;
      if (hu_norm > 0)
        for (Index r = 0; r < n_phi; ++r) zeta_j -= hj[r] * hu[r];
      const double alpha = eta + beta * zj * zj + 2 * zeta_j * zj;
      const double g = zeta_j + beta * zj;
      double z_new = 0.0;
      if (beta > w2 && alpha * beta - g * g > 0 && alpha * w2 < g * g) {
        const double w = std::sqrt(w2);
        z_new = std::copysign(std::abs(g) / beta - w / (beta * std::sqrt(beta - w2)) *
                                                       std::sqrt(alpha * beta - g * g),
                              g);
      }
      const double delta = zj - z_new;
      if (delta == 0.0) continue;
      if (last_used_[static_cast<std::size_t>(j)] < 0) activate(j);
      eta += beta * delta * delta + 2 * delta * zeta_j;
      bring_up_to_date(j, zeta, delta);
      for (Index r = 0; r < n_phi; ++r) hu[r] += hj[r] * (delta / p0);
      // (1 + 1e-12): room for the rounding of hu's own sum, so the bound stays a bound.
      hu_norm += std::abs(delta / p0) * scratch.h_norm(j) * (1 + 1e-12);
      z_(i, j) = z_new;
    }
  }
  vz_.col(i) = scratch.rho - scratch.zeta;  // V z for the new z
}

MatrixXd Lava::theta() const {
  MatrixXd theta = theta_bar_;
  if (z_.cols() > 0) theta.noalias() -= z_ * h_.transpose();
  return theta;
}

MatrixXd Lava::latent_gram() const {
  MatrixXd v = v_lower_.selfadjointView<Eigen::Lower>();
  v.noalias() += pending_.leftCols(pending_count_) * pending_.leftCols(pending_count_).transpose();
  v.noalias() -= h_.transpose() * h_ / options_.initial_covariance;
  return v;
}

}  // namespace mova::sysid
