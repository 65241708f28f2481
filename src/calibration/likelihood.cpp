// Paper I's likelihood (5.8) through the EKF, its derivatives (Jets or central differences)
// and the Gauss–Newton solver of Algorithm 1.

#include "mova/calibration/likelihood.hpp"

#include <ceres/jet.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <limits>

#include "../core/option_checks.hpp"
#include "filter.hpp"
#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"

namespace mova::calibration {

using filter_detail::CalibrationFilter;
using filter_detail::Innovation;

CalibrationParameters pack_calibration(const Eigen::Matrix3d& D, const Eigen::Vector3d& b) {
  CalibrationParameters theta;
  theta.head<9>() = D.reshaped();  // column-major
  theta.tail<3>() = b;
  return theta;
}

Eigen::Matrix3d calibration_gain(const CalibrationParameters& theta) {
  return theta.head<9>().reshaped(3, 3);
}

Eigen::Vector3d calibration_bias(const CalibrationParameters& theta) { return theta.tail<3>(); }

Eigen::Index CalibrationData::update_count() const {
  Eigen::Index n = 0;
  for (Eigen::Index k = begin; k < end; ++k) n += use_acc(k) ? 1 : 0;
  return n;
}

CalibrationData make_calibration_data(const Eigen::VectorXd& t_s, const Samples3& acc,
                                      const Samples3& gyr, Eigen::Index begin, Eigen::Index end,
                                      std::vector<unsigned char> acc_used, bool midpoint) {
  const Eigen::Index n = t_s.size();
  MOVA_ENSURE(acc.rows() == n && gyr.rows() == n && static_cast<Eigen::Index>(acc_used.size()) == n,
              "calibration data: arrays of different lengths");
  MOVA_ENSURE(begin >= 1 && begin <= end && end <= n, "calibration data: bad segment 2");
  CalibrationData d;
  d.acc = acc;
  d.dt_s = Eigen::VectorXd::Zero(n);
  d.gyr_increment.assign(static_cast<std::size_t>(n), Eigen::Quaterniond::Identity());
  for (Eigen::Index k = begin; k < end; ++k) {
    const double dt = k == begin ? 0.0 : t_s(k) - t_s(k - 1);
    const Eigen::Vector3d w = midpoint && k > begin
                                  ? Eigen::Vector3d(0.5 * (gyr.row(k) + gyr.row(k - 1)).transpose())
                                  : Eigen::Vector3d(gyr.row(k).transpose());
    d.dt_s(k) = dt;
    d.gyr_increment[static_cast<std::size_t>(k)] = exp_q<double>(w * (0.5 * dt));
  }
  d.acc_used = std::move(acc_used);
  d.turn_since_update_rad = Eigen::VectorXd::Zero(n);
  Eigen::Quaterniond turn = Eigen::Quaterniond::Identity();
  for (Eigen::Index k = begin; k < end; ++k) {
    turn = quat_mul(turn, d.gyr_increment[static_cast<std::size_t>(k)]);
    if (d.acc_used[static_cast<std::size_t>(k)] == 0) continue;
    d.turn_since_update_rad(k) = 2.0 * log_q(turn).norm();
    turn = Eigen::Quaterniond::Identity();
  }
  d.begin = begin;
  d.end = end;
  return d;
}

namespace {

constexpr int kParams = 12;
using Jet = ceres::Jet<double, kParams>;

bool usable(const CalibrationParameters& theta) {
  if (!theta.allFinite()) return false;
  const double det = calibration_gain(theta).determinant();
  return std::isfinite(det) && std::abs(det) > 1e-12 * std::pow(calibration_gain(theta).norm(), 3);
}

// The per-update terms of V, its gradient and the Fisher matrix from ε, S and their
// derivatives ∂ε (3×12) and ∂S (column i = vec(∂S/∂θ_i), 9×12). Rows of the Fisher factor:
// L⁻¹∂ε (3) and the six distinct entries of M_i = L⁻¹ ∂S_i L⁻ᵀ weighted so that their products
// sum to ½ tr(M_i M_j).
class Accumulator {
 public:
  // False when S is not positive definite (the parameters are unusable).
  bool add(const Eigen::Vector3d& e, const Eigen::Matrix3d& S,
           const Eigen::Matrix<double, 3, kParams>& de,
           const Eigen::Matrix<double, 9, kParams>& dS) {
    const Eigen::LLT<Eigen::Matrix3d> llt(S);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::Matrix3d L = llt.matrixL();
    Eigen::Matrix3d L_inv = Eigen::Matrix3d::Zero();  // lower triangular
    for (int i = 0; i < 3; ++i) {
      L_inv(i, i) = 1.0 / L(i, i);
      for (int j = 0; j < i; ++j) {
        double v = 0.0;
        for (int k = j; k < i; ++k) v -= L(i, k) * L_inv(k, j);
        L_inv(i, j) = v / L(i, i);
      }
    }
    const Eigen::Vector3d r = L_inv * e;
    cost_ += 0.5 * r.squaredNorm() + L.diagonal().array().log().sum();
    squared_ += r.squaredNorm();
    auto rows = buffer_.middleRows<9>(9 * fill_);
    rows.topRows<3>().noalias() = L_inv * de;
    for (int i = 0; i < kParams; ++i) {
      const Eigen::Matrix3d M = L_inv * dS.col(i).reshaped(3, 3) * L_inv.transpose();
      gradient_(i) += r.dot(rows.col(i).head<3>()) - 0.5 * r.dot(M * r) + 0.5 * M.trace();
      constexpr double kHalfSqrt2 = 0.70710678118654752440;
      rows(3, i) = M(0, 0) * kHalfSqrt2;
      rows(4, i) = M(1, 1) * kHalfSqrt2;
      rows(5, i) = M(2, 2) * kHalfSqrt2;
      rows(6, i) = 0.5 * (M(0, 1) + M(1, 0));
      rows(7, i) = 0.5 * (M(0, 2) + M(2, 0));
      rows(8, i) = 0.5 * (M(1, 2) + M(2, 1));
    }
    ++updates_;
    if (++fill_ == kBlock) flush();
    return true;
  }

  LikelihoodEvaluation finish() {
    flush();
    LikelihoodEvaluation out;
    out.cost = cost_;
    out.gradient = gradient_;
    out.fisher = fisher_.selfadjointView<Eigen::Lower>();
    out.updates = updates_;
    out.squared_innovations = squared_;
    return out;
  }

 private:
  static constexpr int kBlock = 64;  // updates per product of the Fisher factor
  void flush() {
    if (fill_ == 0) return;
    fisher_.selfadjointView<Eigen::Lower>().rankUpdate(buffer_.topRows(9 * fill_).transpose());
    fill_ = 0;
  }

  double cost_ = 0.0, squared_ = 0.0;
  CalibrationParameters gradient_ = CalibrationParameters::Zero();
  CalibrationMatrix fisher_ = CalibrationMatrix::Zero();
  Eigen::Matrix<double, Eigen::Dynamic, kParams> buffer_ =
      Eigen::Matrix<double, Eigen::Dynamic, kParams>::Zero(9 * kBlock, kParams);
  int fill_ = 0;
  Eigen::Index updates_ = 0;
};

LikelihoodEvaluation invalid_evaluation() {
  LikelihoodEvaluation out;
  out.cost = std::numeric_limits<double>::infinity();
  return out;
}

LikelihoodEvaluation evaluate_exact(const CalibrationData& data,
                                    const CalibrationParameters& theta) {
  Eigen::Matrix<Jet, kParams, 1> theta_jet;
  for (int i = 0; i < kParams; ++i) theta_jet(i) = Jet(theta(i), i);
  CalibrationFilter<Jet> filter(data, theta_jet);
  Accumulator acc;
  Innovation<Jet> inn;
  Eigen::Vector3d e;
  Eigen::Matrix3d S;
  Eigen::Matrix<double, 3, kParams> de;
  Eigen::Matrix<double, 9, kParams> dS;
  for (Eigen::Index k = data.begin; k < data.end; ++k) {
    if (!filter.step(k, inn)) continue;
    for (int r = 0; r < 3; ++r) {
      e(r) = inn.e(r).a;
      de.row(r) = inn.e(r).v.transpose();
      for (int c = 0; c < 3; ++c) {
        S(r, c) = inn.S(r, c).a;
        dS.row(3 * c + r) = inn.S(r, c).v.transpose();
      }
    }
    if (!acc.add(e, S, de, dS)) return invalid_evaluation();
  }
  return acc.finish();
}

// Central differences with the step cbrt(ε_machine) · max(|θ_i|, typical θ_i): the typical gain
// is the mean |diagonal of D|, the typical bias that gain times |g|.
LikelihoodEvaluation evaluate_finite_difference(const CalibrationData& data,
                                                const CalibrationParameters& theta) {
  const double gain = calibration_gain(theta).diagonal().cwiseAbs().mean();
  CalibrationParameters h;
  for (int i = 0; i < kParams; ++i) {
    const double typical = i < 9 ? gain : gain * data.gravity_m_s2;
    h(i) = 6.0554544523933395e-06 * std::max(std::abs(theta(i)), typical);
  }
  std::vector<CalibrationFilter<double>> filters;
  filters.reserve(2 * kParams + 1);
  filters.emplace_back(data, theta);
  for (int i = 0; i < kParams; ++i) {
    for (const double sign : {1.0, -1.0}) {
      CalibrationParameters t = theta;
      t(i) += sign * h(i);
      filters.emplace_back(data, t);
    }
  }
  Accumulator acc;
  std::vector<Innovation<double>> inn(filters.size());
  Eigen::Matrix<double, 3, kParams> de;
  Eigen::Matrix<double, 9, kParams> dS;
  for (Eigen::Index k = data.begin; k < data.end; ++k) {
    bool updated = false;
    for (std::size_t f = 0; f < filters.size(); ++f) updated = filters[f].step(k, inn[f]);
    if (!updated) continue;
    for (int i = 0; i < kParams; ++i) {
      const auto& plus = inn[static_cast<std::size_t>(2 * i + 1)];
      const auto& minus = inn[static_cast<std::size_t>(2 * i + 2)];
      de.col(i) = (plus.e - minus.e) / (2.0 * h(i));
      dS.col(i) = (plus.S - minus.S).reshaped() / (2.0 * h(i));
    }
    if (!acc.add(inn[0].e, inn[0].S, de, dS)) return invalid_evaluation();
  }
  return acc.finish();
}

// Pseudo-inverse solve of F x = g on the Jacobi-scaled matrix, dropping directions whose
// eigenvalue is below 1e-12 of the largest (unobservable combinations).
CalibrationParameters solve_fisher(const CalibrationMatrix& F, const CalibrationParameters& g) {
  const CalibrationParameters d = F.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const CalibrationMatrix Fs = d.asDiagonal() * F * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<CalibrationMatrix> eig(Fs);
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const double floor = 1e-12 * lambda.maxCoeff();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(kParams);
  for (int i = 0; i < kParams; ++i) inv(i) = lambda(i) > floor ? 1.0 / lambda(i) : 0.0;
  const CalibrationParameters gs = d.asDiagonal() * g;
  return d.asDiagonal() *
         (eig.eigenvectors() * (inv.asDiagonal() * (eig.eigenvectors().transpose() * gs)));
}

}  // namespace

Quaternions filter_orientations(const CalibrationData& data, const CalibrationParameters& theta) {
  Quaternions q =
      Quaternions::Constant(data.acc.rows(), 4, std::numeric_limits<double>::quiet_NaN());
  if (!usable(theta)) return q;
  CalibrationFilter<double> filter(data, theta);
  Innovation<double> inn;
  for (Eigen::Index k = data.begin; k < data.end; ++k) {
    (void)filter.step(k, inn);
    q.row(k) = to_wxyz(filter.q_ns()).transpose();
  }
  return q;
}

double negative_log_likelihood(const CalibrationData& data, const CalibrationParameters& theta) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!usable(theta)) return kInf;
  CalibrationFilter<double> filter(data, theta);
  Innovation<double> inn;
  double cost = 0.0;
  for (Eigen::Index k = data.begin; k < data.end; ++k) {
    if (!filter.step(k, inn)) continue;
    const Eigen::LLT<Eigen::Matrix3d> llt(inn.S);
    if (llt.info() != Eigen::Success) return kInf;
    const Eigen::Matrix3d L = llt.matrixL();
    cost += 0.5 * L.triangularView<Eigen::Lower>().solve(inn.e).squaredNorm() +
            L.diagonal().array().log().sum();
  }
  return std::isfinite(cost) ? cost : kInf;
}

LikelihoodEvaluation evaluate_likelihood(const CalibrationData& data,
                                         const CalibrationParameters& theta,
                                         DerivativeMethod method) {
  if (!usable(theta)) return invalid_evaluation();
  LikelihoodEvaluation out = method == DerivativeMethod::kExact
                                 ? evaluate_exact(data, theta)
                                 : evaluate_finite_difference(data, theta);
  if (!std::isfinite(out.cost) || !out.gradient.allFinite() || !out.fisher.allFinite())
    return invalid_evaluation();
  return out;
}

void GaussNewtonOptions::validate() const {
  using mova::detail::require_option;
  require_option(max_iterations >= 1, "GaussNewtonOptions::max_iterations", ">= 1", max_iterations,
                 "give a positive count, e.g. 50");
  mova::detail::require_positive(newton_decrement_tol, "GaussNewtonOptions::newton_decrement_tol",
                                 "use e.g. 1e-6");
  require_option(min_step > 0.0 && min_step < 1.0, "GaussNewtonOptions::min_step", "in (0, 1)",
                 min_step, "use e.g. 1e-6");
  require_option(armijo_c1 > 0.0 && armijo_c1 < 1.0, "GaussNewtonOptions::armijo_c1", "in (0, 1)",
                 armijo_c1, "use e.g. 1e-4");
}

GaussNewtonResult maximum_likelihood(const CalibrationData& data,
                                     const CalibrationParameters& theta0,
                                     const GaussNewtonOptions& options) {
  options.validate();
  GaussNewtonResult result;
  result.theta = theta0;
  LikelihoodEvaluation ev = evaluate_likelihood(data, theta0, options.derivatives);
  if (!std::isfinite(ev.cost)) {
    throw ConfigError(
        "the likelihood cannot be evaluated at the starting point (a singular gain D or a "
        "non-finite value). Fix: start from a non-singular D (e.g. the identity).");
  }
  if (ev.updates == 0) {
    throw InputError("no accelerometer sample enters the likelihood", Location{},
                     "mark the samples to use in CalibrationData::acc_used");
  }
  while (true) {
    const CalibrationParameters p = -solve_fisher(ev.fisher, ev.gradient);
    const double slope = ev.gradient.dot(p);  // = −gᵀF⁻¹g
    const double decrement = -0.5 * slope;
    GaussNewtonIteration it{ev.cost, decrement, 0.0};
    if (!std::isfinite(decrement)) {  // a Fisher matrix without information
      result.termination = Termination::kLineSearchFailed;
      result.history.push_back(it);
      break;
    }
    if (decrement < options.newton_decrement_tol) {
      result.termination = Termination::kNewtonDecrement;
      result.history.push_back(it);
      break;
    }
    if (result.iterations == options.max_iterations) {
      result.termination = Termination::kMaxIterations;
      result.history.push_back(it);
      break;
    }
    // Backtracking: the full step is evaluated with derivatives (it is usually accepted, and
    // then they are needed next); shorter trial steps need the value only.
    double alpha = 1.0;
    CalibrationParameters trial = result.theta + p;
    LikelihoodEvaluation next = evaluate_likelihood(data, trial, options.derivatives);
    double trial_cost = next.cost;
    while (!(trial_cost <= ev.cost + options.armijo_c1 * alpha * slope)) {
      alpha *= 0.5;
      if (alpha < options.min_step) break;
      trial = result.theta + alpha * p;
      trial_cost = negative_log_likelihood(data, trial);
    }
    if (alpha < options.min_step) {
      result.termination = Termination::kLineSearchFailed;
      result.history.push_back(it);
      break;
    }
    if (alpha != 1.0) next = evaluate_likelihood(data, trial, options.derivatives);
    if (!std::isfinite(next.cost)) {
      result.termination = Termination::kLineSearchFailed;
      result.history.push_back(it);
      break;
    }
    it.step = alpha;
    result.history.push_back(it);
    result.theta = trial;
    ev = next;
    ++result.iterations;
    if (options.progress) options.progress(result.iterations, ev.cost, decrement);
  }
  result.cost = ev.cost;
  result.fisher = ev.fisher;
  result.mean_normalized_innovation =
      ev.squared_innovations / (3.0 * static_cast<double>(std::max<Eigen::Index>(ev.updates, 1)));
  return result;
}

}  // namespace mova::calibration
