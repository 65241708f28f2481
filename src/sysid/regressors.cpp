#include "mova/sysid/regressors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "../core/option_checks.hpp"

namespace mova::sysid {

using Eigen::Index;

namespace {
// Orders beyond this are typing errors (and would overflow the lag arithmetic).
constexpr int kMaxOrder = 100000;
}  // namespace

void ArxOrders::validate() const {
  const auto fix = ". Fix: give an order from 0 to " + std::to_string(kMaxOrder);
  detail::require(na >= 0 && na <= kMaxOrder,
                  "na must be from 0 to " + std::to_string(kMaxOrder) + detail::got(na) + fix);
  detail::require(nb >= 0 && nb <= kMaxOrder,
                  "nb must be from 0 to " + std::to_string(kMaxOrder) + detail::got(nb) + fix);
  detail::require(
      nk >= 0 && nk <= kMaxOrder,
      "nk (input delay) must be from 0 to " + std::to_string(kMaxOrder) + detail::got(nk) + fix);
  detail::require(na > 0 || nb > 0 || intercept,
                  "the regressor is empty (na = nb = 0 and no intercept). Fix: use na >= 1 or "
                  "nb >= 1");
}

int ArxOrders::max_lag() const { return std::max(na, nb > 0 ? nk + nb - 1 : 0); }

Index ArxOrders::size(Index nx, Index ny) const { return na * ny + nb * nx + (intercept ? 1 : 0); }

void arx_regressor(const ArxOrders& orders, const Eigen::Ref<const Eigen::MatrixXd>& x,
                   const Eigen::Ref<const Eigen::MatrixXd>& y, Index t,
                   Eigen::Ref<Eigen::VectorXd> phi) {
  const Index ny = y.cols();
  const Index nx = x.cols();
  Index k = 0;
  for (int lag = 1; lag <= orders.na; ++lag, k += ny)
    phi.segment(k, ny) = y.row(t - lag).transpose();
  for (int lag = 0; lag < orders.nb; ++lag, k += nx)
    phi.segment(k, nx) = x.row(t - orders.nk - lag).transpose();
  if (orders.intercept) phi(k) = 1.0;
}

Index latent_dimension(const ArxOrders& orders, int lags, Index nx, Index ny) {
  return std::min(lags, orders.na) * ny + std::min(lags, orders.nb) * nx;
}

void latent_variables(const ArxOrders& orders, int lags, const Eigen::Ref<const Eigen::MatrixXd>& x,
                      const Eigen::Ref<const Eigen::MatrixXd>& y, Index t,
                      Eigen::Ref<Eigen::VectorXd> v) {
  const Index ny = y.cols();
  const Index nx = x.cols();
  Index k = 0;
  for (int lag = 1; lag <= std::min(lags, orders.na); ++lag, k += ny)
    v.segment(k, ny) = y.row(t - lag).transpose();
  for (int lag = 0; lag < std::min(lags, orders.nb); ++lag, k += nx)
    v.segment(k, nx) = x.row(t - orders.nk - lag).transpose();
}

namespace {
// T is nγ² doubles: 10⁴ functions take 800 MB.
constexpr Index kMaxBasisSize = 10000;
}  // namespace

LatentBasis::LatentBasis(BasisKind kind, int functions, Eigen::VectorXd centre,
                         Eigen::VectorXd half_width)
    : kind_(kind),
      functions_(functions),
      centre_(std::move(centre)),
      half_width_(std::move(half_width)) {
  if (kind_ == BasisKind::kNone) {
    size_ = 0;
    return;
  }
  detail::require(functions_ >= 1, "the basis needs at least one function per variable (M" +
                                       detail::got(functions_) + "). Fix: use M >= 1");
  detail::require(centre_.size() == half_width_.size() && centre_.size() >= 1,
                  "the basis' centre and half-widths must have one entry per latent variable "
                  "(got " +
                      std::to_string(centre_.size()) + " and " +
                      std::to_string(half_width_.size()) +
                      "). Fix: give a latent part with at least one variable");
  for (Index k = 0; k < half_width_.size(); ++k) {
    detail::require(
        std::isfinite(centre_(k)) && std::isfinite(half_width_(k)) && half_width_(k) > 0,
        "the basis domain of latent variable " + std::to_string(k + 1) +
            " must be a finite centre and a half-width > 0 (got centre " +
            detail::number(centre_(k)) + ", half-width " + detail::number(half_width_(k)) +
            "). Fix: check the model file");
  }
  double size = 1;
  for (Index k = 0; k < centre_.size(); ++k) size *= functions_;
  detail::require(size <= static_cast<double>(kMaxBasisSize),
                  "the latent basis would have M^D = " + std::to_string(functions_) + "^" +
                      std::to_string(centre_.size()) + " = " + detail::number(size) +
                      " functions, and its Gram matrix " + format_number(size * size * 8e-9, 6) +
                      " GB (at most " + std::to_string(kMaxBasisSize) +
                      " functions, 0.8 GB). Fix: reduce M (IdentificationOptions::basis_functions) "
                      "or the latent "
                      "lags (IdentificationOptions::latent_lags)");
  size_ = static_cast<Index>(size);
}

LatentBasis LatentBasis::fit(BasisKind kind, int functions,
                             const Eigen::Ref<const Eigen::MatrixXd>& samples, double scale) {
  const Index d = samples.cols();
  Eigen::VectorXd centre = Eigen::VectorXd::Zero(d);
  Eigen::VectorXd half = Eigen::VectorXd::Ones(d);
  if (samples.rows() > 0) {
    centre = samples.colwise().mean().transpose();
    for (Index k = 0; k < d; ++k) {
      const double spread = (samples.col(k).array() - centre(k)).abs().maxCoeff();
      if (spread > 0) half(k) = scale * spread;
    }
  }
  return {kind, functions, std::move(centre), std::move(half)};
}

bool LatentBasis::evaluate(const Eigen::Ref<const Eigen::VectorXd>& v,
                           Eigen::Ref<Eigen::VectorXd> gamma) const {
  if (size_ == 0) return false;
  const Index d = dimension();
  const int m = functions_;
  bool clamped = false;
  // Tensor product with j_1 fastest: gamma holds the product over the variables done so far,
  // `filled` entries long; variable k multiplies it by each of its m functions in turn.
  Index filled = 1;
  gamma(0) = 1.0;
  double values[64];
  Eigen::VectorXd many;
  double* phi = values;
  if (m > 64) {
    many.resize(m);
    phi = many.data();
  }
  for (Index k = 0; k < d; ++k) {
    const double l = half_width_(k);
    double s = v(k) - centre_(k);
    if (s > l || s < -l || !(s == s)) {
      clamped = true;
      s = std::clamp(s == s ? s : 0.0, -l, l);
    }
    if (kind_ == BasisKind::kLaplace) {
      const double a = std::numbers::pi * (s + l) / (2 * l);
      const double norm = 1 / std::sqrt(l);
      for (int j = 0; j < m; ++j) phi[j] = std::sin((j + 1) * a) * norm;
    } else {
      const double a = std::numbers::pi * s / l;
      const double norm = 1 / std::sqrt(l);
      phi[0] = 1 / std::sqrt(2 * l);
      for (int j = 1; j < m; ++j) {
        const int harmonic = (j + 1) / 2;
        phi[j] = (j % 2 == 1 ? std::cos(harmonic * a) : std::sin(harmonic * a)) * norm;
      }
    }
    // Block j of the new product is phi[j] times the old product; fill from the back so the
    // old product (block 0) is read before it is overwritten.
    for (int j = m - 1; j >= 0; --j)
      gamma.segment(j * filled, filled) = gamma.head(filled) * phi[j];
    filled *= m;
  }
  return clamped;
}

}  // namespace mova::sysid
