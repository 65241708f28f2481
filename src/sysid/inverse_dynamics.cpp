#include "mova/sysid/inverse_dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"

namespace mova::sysid {
namespace {

using mova::detail::number;

void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& x, const char* name) {
  mova::require_finite(x, name, "fill or cut the gap before estimating torques");
}

// (7.14) on one window of y: the normal equations
//   Gᵀ(G u_t − r_t) + λ² (c_t u_t − u_{t−1} − u_{t+1}) = 0,  r_t = ŷ(t+1) − F ŷ(t),
// (c_t the number of neighbours) are block tridiagonal with off-diagonal blocks −λ²I. Block
// elimination: D_t = A_t − λ⁴ D_{t−1}⁻¹, b̃_t = b_t + λ² D_{t−1}⁻¹ b̃_{t−1}, then
// u_t = D_t⁻¹ (b̃_t + λ² u_{t+1}); each D_t is factorised once (Cholesky).
Eigen::MatrixXd solve_window(const control::DiscreteSystem& model,
                             const Eigen::Ref<const Eigen::MatrixXd>& y, double lambda) {
  const Eigen::Index n = y.rows(), m = model.G.cols();
  const Eigen::MatrixXd GtG = model.G.transpose() * model.G;
  if (lambda == 0.0) {  // no coupling: each sample on its own; û(N) repeats û(N−1)
    const Eigen::LLT<Eigen::MatrixXd> normal(GtG);
    Eigen::MatrixXd u(n, m);
    for (Eigen::Index t = 0; t + 1 < n; ++t) {
      const Eigen::VectorXd y_now = y.row(t).transpose();
      Eigen::VectorXd r = y.row(t + 1).transpose();
      r.noalias() -= model.F * y_now;
      u.row(t) = normal.solve(model.G.transpose() * r).transpose();
    }
    u.row(n - 1) = u.row(n - 2);
    return u;
  }
  const double l2 = lambda * lambda;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
  std::vector<Eigen::LLT<Eigen::MatrixXd>> chol(static_cast<std::size_t>(n));
  std::vector<Eigen::VectorXd> rhs(static_cast<std::size_t>(n));
  Eigen::MatrixXd prev_inv = Eigen::MatrixXd::Zero(m, m);
  for (Eigen::Index t = 0; t < n; ++t) {
    const bool has_data = t < n - 1;
    const double neighbours = (t > 0 ? 1.0 : 0.0) + (t < n - 1 ? 1.0 : 0.0);
    Eigen::MatrixXd block = l2 * neighbours * I;
    if (has_data) block += GtG;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
    if (has_data) {
      const Eigen::VectorXd y_now = y.row(t).transpose();
      Eigen::VectorXd r = y.row(t + 1).transpose();
      r.noalias() -= model.F * y_now;
      b.noalias() = model.G.transpose() * r;
    }
    if (t > 0) {
      block -= l2 * l2 * prev_inv;
      b += l2 * chol[static_cast<std::size_t>(t - 1)].solve(rhs[static_cast<std::size_t>(t - 1)]);
    }
    auto& c = chol[static_cast<std::size_t>(t)];
    c.compute(block);
    if (c.info() != Eigen::Success) {
      throw ConfigError(
          "the torque normal equations are singular: G has no full column rank "
          "or lambda is 0 with too few samples. Fix: use smoothing > 0");
    }
    rhs[static_cast<std::size_t>(t)] = b;
    prev_inv = c.solve(I);
  }
  Eigen::MatrixXd u(n, m);
  Eigen::VectorXd next =
      chol[static_cast<std::size_t>(n - 1)].solve(rhs[static_cast<std::size_t>(n - 1)]);
  u.row(n - 1) = next.transpose();
  for (Eigen::Index t = n - 2; t >= 0; --t) {
    const auto& c = chol[static_cast<std::size_t>(t)];
    next = c.solve(rhs[static_cast<std::size_t>(t)] + l2 * next);
    u.row(t) = next.transpose();
  }
  return u;
}

}  // namespace

void TorqueEstimationOptions::validate() const {
  detail::require_option(std::isfinite(smoothing) && smoothing >= 0, "torque smoothing lambda",
                         ">= 0", smoothing, "use 1e-4 (Paper III)");
  detail::require_option(window_samples == 0 || window_samples >= 3, "torque window_samples",
                         "0 (whole record) or >= 3", static_cast<double>(window_samples),
                         "use 0 or 1000 (Paper III)");
  // A window's last sample has no data term of its own (its ŷ(t+1) lies in the next window),
  // so consecutive windows must overlap by at least one sample.
  if (window_samples != 0) {
    detail::require_option(overlap_samples >= 1 && overlap_samples < window_samples,
                           "torque overlap_samples", "in [1, window_samples)",
                           static_cast<double>(overlap_samples), "use 50 (Paper III)");
  }
}

TorqueEstimate estimate_torque(const control::DiscreteSystem& model,
                               const Eigen::Ref<const Eigen::MatrixXd>& y,
                               const Eigen::Ref<const Eigen::MatrixXd>& d,
                               const TorqueEstimationOptions& options) {
  options.validate();
  const Eigen::Index n = y.rows(), m = model.G.cols();
  if (model.F.rows() != y.cols() || model.F.cols() != y.cols() || model.G.rows() != y.cols()) {
    throw ConfigError("the discrete model has " + std::to_string(model.F.rows()) +
                      " states but the data " + std::to_string(y.cols()) +
                      " columns. Fix: give states in the model's order");
  }
  if (d.rows() != n || d.cols() != m) {
    throw InputError("the disturbance has " + std::to_string(d.rows()) + "x" +
                         std::to_string(d.cols()) + " samples, the states " + std::to_string(n) +
                         " rows and the model " + std::to_string(m) + " inputs",
                     {}, "give one disturbance row per state row (zeros if there is none)");
  }
  if (n < 3)
    throw InputError("too few samples for torque estimation (" + std::to_string(n) + ")", {},
                     "give at least 3 samples");
  require_finite(y, "the IMU-derived state");
  require_finite(d, "the disturbance");
  if (options.smoothing == 0.0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(model.G);
    const auto& s = svd.singularValues();
    if (s(s.size() - 1) <= 1e-12 * s(0)) {
      throw ConfigError(
          "G has no full column rank: the inputs cannot be told apart. Fix: "
          "use smoothing > 0");
    }
  }

  TorqueEstimate out;
  if (options.window_samples == 0 || options.window_samples >= n) {
    out.input = solve_window(model, y, options.smoothing);
    out.windows = 1;
  } else {
    // Windows of L overlapping by V: each window's estimate is kept up to the middle of its
    // overlaps, where its edge effects (the free ends of the smoothness term) are smallest.
    const Eigen::Index L = options.window_samples, V = options.overlap_samples;
    out.input.resize(n, m);
    Eigen::Index begin = 0, kept_to = 0;
    while (kept_to < n) {
      // A short remainder joins the last window, which then runs to the end.
      const Eigen::Index len = n - begin <= L + L / 2 ? n - begin : L;
      const Eigen::MatrixXd u = solve_window(model, y.middleRows(begin, len), options.smoothing);
      const bool last = begin + len >= n;
      const Eigen::Index end = last ? n : begin + len - V / 2 - (V % 2);
      out.input.middleRows(kept_to, end - kept_to) = u.middleRows(kept_to - begin, end - kept_to);
      kept_to = end;
      begin += L - V;
      ++out.windows;
    }
  }
  out.torque = out.input - d;
  double sum = 0;
  for (Eigen::Index t = 0; t + 1 < n; ++t) {
    sum += (model.G * out.input.row(t).transpose() + model.F * y.row(t).transpose() -
            y.row(t + 1).transpose())
               .squaredNorm();
  }
  out.model_residual_rms = std::sqrt(sum / static_cast<double>((n - 1) * y.cols()));
  return out;
}

}  // namespace mova::sysid
