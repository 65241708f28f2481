// Paper II's joint-centre estimators: LS (6.14), SS by Gauss–Newton (6.15)–(6.19), SA by
// sub-gradient descent (6.20)–(6.23) and by IRLS.

#include "mova/joint/joint_centre.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "mova/core/format.hpp"
#include "mova/core/rotation.hpp"
#include "mova/core/stationary.hpp"
#include "mova/io/timing.hpp"
#include "mova/orientation/estimate.hpp"

namespace mova::joint {

Eigen::Matrix3d kinematic_matrix(const Eigen::Vector3d& w, const Eigen::Vector3d& d) {
  Eigen::Matrix3d K;
  K << -w.y() * w.y() - w.z() * w.z(), w.x() * w.y() - d.z(), w.x() * w.z() + d.y(),
      w.x() * w.y() + d.z(), -w.x() * w.x() - w.z() * w.z(), w.y() * w.z() - d.x(),
      w.x() * w.z() - d.y(), w.y() * w.z() + d.x(), -w.x() * w.x() - w.y() * w.y();
  return K;
}

Samples3 angular_acceleration(const Eigen::VectorXd& t_s, const Samples3& gyr) {
  const Eigen::Index n = t_s.size();
  if (n < 2 || gyr.rows() != n)
    throw InputError(
        "angular_acceleration needs at least 2 samples and one rate per time stamp "
        "(got " +
            std::to_string(n) + " time stamps, " + std::to_string(gyr.rows()) + " rates)",
        Location{}, "pass the time stamps and the rates of the same samples");
  Samples3 out(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index a = std::max<Eigen::Index>(k - 1, 0),
                       b = std::min<Eigen::Index>(k + 1, n - 1);
    out.row(k) = (gyr.row(b) - gyr.row(a)) / (t_s(b) - t_s(a));
  }
  return out;
}

void JointData::validate() const {
  const Eigen::Index n = acc1.rows();
  for (const Samples3* s : {&gyr1, &gyr_dot1, &acc2, &gyr2, &gyr_dot2}) {
    if (s->rows() != n)
      throw InputError("JointData: every array needs one row per sample (acc1 has " +
                           std::to_string(n) + ", another " + std::to_string(s->rows()) + ")",
                       Location{}, "select the same samples from both sensors");
  }
  if ((q1.rows() != 0 && q1.rows() != n) || q1.rows() != q2.rows())
    throw InputError("JointData: q1 and q2 need one row per sample, or none (acc1 has " +
                         std::to_string(n) + " rows, q1 " + std::to_string(q1.rows()) + ", q2 " +
                         std::to_string(q2.rows()) + ")",
                     Location{}, "estimate both orientations over the selected samples");
  const std::pair<const Samples3*, const char*> arrays[] = {
      {&acc1, "JointData::acc1"}, {&gyr1, "JointData::gyr1"}, {&gyr_dot1, "JointData::gyr_dot1"},
      {&acc2, "JointData::acc2"}, {&gyr2, "JointData::gyr2"}, {&gyr_dot2, "JointData::gyr_dot2"}};
  for (const auto& [samples, name] : arrays) {
    require_finite(*samples, name, "remove NaN samples first");
  }
}

void JointOptions::validate() const {
  detail::require_option(starts >= 1, "JointOptions::starts", ">= 1", starts, "use e.g. 5");
  detail::require_option(start_std_m > 0.0, "JointOptions::start_std_m", "> 0", start_std_m,
                         "use e.g. 1 m");
  detail::require_option(initial_guess.size() == 0 || initial_guess.size() == 6,
                         "JointOptions::initial_guess", "6 values [r1; r2] in metres, or none",
                         static_cast<double>(initial_guess.size()), "give 6 values or none");
  detail::require_option(max_iterations >= 1, "JointOptions::max_iterations", ">= 1",
                         max_iterations, "use e.g. 100");
  detail::require_option(subgradient_iterations >= 1, "JointOptions::subgradient_iterations",
                         ">= 1", subgradient_iterations, "use e.g. 5000");
  detail::require_option(step_tol_m > 0.0, "JointOptions::step_tol_m", "> 0", step_tol_m,
                         "use e.g. 1e-10 m");
  detail::require_option(irls_delta > 0.0, "JointOptions::irls_delta", "> 0", irls_delta,
                         "use e.g. 1e-6");
  detail::require_option(max_condition > 1.0, "JointOptions::max_condition", "> 1", max_condition,
                         "use e.g. 1e6");
  detail::require_option(max_std_m > 0.0, "JointOptions::max_std_m", "> 0", max_std_m,
                         "use e.g. 0.005 m");
}

namespace {

// Residuals (6.16) and their Jacobian rows (6.17)–(6.18).
void residuals_and_jacobian(const JointData& d, const JointVector& r, Eigen::VectorXd& e,
                            Eigen::Matrix<double, Eigen::Dynamic, 6>* J) {
  const Eigen::Index n = d.size();
  e.resize(n);
  if (J) J->resize(n, 6);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Matrix3d K1 = kinematic_matrix(d.gyr1.row(k), d.gyr_dot1.row(k));
    const Eigen::Matrix3d K2 = kinematic_matrix(d.gyr2.row(k), d.gyr_dot2.row(k));
    const Eigen::Vector3d e1 = d.acc1.row(k).transpose() - K1 * r.head<3>();
    const Eigen::Vector3d e2 = d.acc2.row(k).transpose() - K2 * r.tail<3>();
    const double n1 = e1.norm(), n2 = e2.norm();
    e(k) = n1 - n2;
    if (J) {
      J->block<1, 3>(k, 0) = n1 > 0 ? Eigen::RowVector3d(-(K1.transpose() * e1 / n1).transpose())
                                    : Eigen::RowVector3d::Zero();
      J->block<1, 3>(k, 3) = n2 > 0 ? Eigen::RowVector3d((K2.transpose() * e2 / n2).transpose())
                                    : Eigen::RowVector3d::Zero();
    }
  }
}

double cost_of(JointMethod m, const Eigen::VectorXd& e) {
  return m == JointMethod::kSumOfSquares ? e.squaredNorm() : e.cwiseAbs().sum();
}

// IRLS minimises the smoothed absolute value Σ (√(δ² + e²) − δ), whose weights
// 1/√(δ² + e²) make each step a weighted Gauss–Newton step. With δ a hundredth of the median
// residual the minimiser is that of Σ|e| to far below the noise, and, unlike δ → 0, the cost
// stays smooth, so the iteration converges in tens of steps instead of creeping.
double smoothed_abs(const Eigen::VectorXd& e, double delta) {
  return ((e.array().square() + delta * delta).sqrt() - delta).sum();
}

struct Run {
  JointVector r = JointVector::Zero();
  double cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
  bool converged = false;
};

double median_abs(const Eigen::VectorXd& e) {
  Eigen::VectorXd a = e.cwiseAbs();
  std::nth_element(a.data(), a.data() + a.size() / 2, a.data() + a.size());
  return a(a.size() / 2);
}

// Gauss–Newton (SS) or IRLS (SA): weighted normal equations with a backtracking line search on
// the cost being minimised (Σe², or the smoothed Σ|e| with a fixed δ).
Run gauss_newton(const JointData& d, JointVector r, const JointOptions& o, double delta) {
  const bool irls = o.method == JointMethod::kIrls;
  Eigen::VectorXd e, e_trial;
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  residuals_and_jacobian(d, r, e, &J);
  auto objective = [&](const Eigen::VectorXd& res) {
    return irls ? smoothed_abs(res, delta) : res.squaredNorm();
  };
  Run run;
  double cost = objective(e);
  for (int it = 0; it < o.max_iterations; ++it) {
    Eigen::VectorXd w = Eigen::VectorXd::Ones(e.size());
    if (irls) w = (e.array().square() + delta * delta).rsqrt().matrix();
    const Eigen::Matrix<double, 6, 6> H = J.transpose() * w.asDiagonal() * J;
    const JointVector g = J.transpose() * (w.asDiagonal() * e);
    const JointVector step = -H.ldlt().solve(g);
    if (!step.allFinite()) break;
    double alpha = 1.0;
    JointVector trial;
    double trial_cost = std::numeric_limits<double>::infinity();
    for (int ls = 0; ls < 30; ++ls, alpha *= 0.5) {
      trial = r + alpha * step;
      residuals_and_jacobian(d, trial, e_trial, nullptr);
      trial_cost = objective(e_trial);
      if (trial_cost <= cost) break;
    }
    run.iterations = it + 1;
    if (!(trial_cost <= cost)) {  // no decrease along the step: at the minimum
      run.converged = (alpha * step).norm() < 1e-6;
      break;
    }
    const double moved = (trial - r).norm();
    const double decrease = cost - trial_cost;
    r = trial;
    cost = trial_cost;
    residuals_and_jacobian(d, r, e, &J);
    if (moved < o.step_tol_m || decrease <= 1e-10 * cost) {
      run.converged = true;
      break;
    }
  }
  run.r = r;
  run.cost = cost_of(irls ? JointMethod::kSumOfAbsolute : JointMethod::kSumOfSquares, e);
  return run;
}

// IRLS in two stages: δ from the start's residuals, then from those of the first result, so that
// the smoothing ends a hundredth of the final residuals (a random start's residuals are ~100×
// larger, and a δ fitted to them would make the cost closer to Huber's than to Σ|e|).
Run irls(const JointData& d, const JointVector& r0, const JointOptions& o) {
  const Run first =
      gauss_newton(d, r0, o, std::max(o.irls_delta, 1e-2 * median_abs(joint_residuals(d, r0))));
  Run second = gauss_newton(d, first.r, o,
                            std::max(o.irls_delta, 1e-2 * median_abs(joint_residuals(d, first.r))));
  second.iterations += first.iterations;
  return second;
}

// The thesis' sub-gradient descent on Σ|e| (6.21)–(6.23): steps of length α along the
// normalised sub-gradient, the best point kept; α starts at a tenth of the start's spread and
// halves whenever 20 steps in a row found no better point, until it is below the step tolerance.
Run subgradient(const JointData& d, JointVector r, const JointOptions& o) {
  Eigen::VectorXd e;
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  Run best;
  double alpha = 0.1 * o.start_std_m;
  int since_better = 0;
  for (int it = 0; it < o.subgradient_iterations; ++it) {
    residuals_and_jacobian(d, r, e, &J);
    const double cost = e.cwiseAbs().sum();
    best.iterations = it + 1;
    if (cost < best.cost) {
      best.cost = cost;
      best.r = r;
      since_better = 0;
    } else if (++since_better == 20) {
      alpha *= 0.5;
      since_better = 0;
      r = best.r;
      if (alpha < o.step_tol_m) {
        best.converged = true;
        break;
      }
      continue;
    }
    const JointVector g = J.transpose() * e.unaryExpr([](double x) {
      return static_cast<double>((x > 0) - (x < 0));
    });
    const double gn = g.norm();
    if (!(gn > 0.0)) {
      best.converged = true;
      break;
    }
    r -= alpha * g / gn;
  }
  return best;
}

// Smallest singular value / √N and condition of a design matrix, for all six columns and for
// each sensor's three.
void excitation_of(const Eigen::MatrixXd& A, double residual_ss, JointResult& out,
                   const JointOptions& o) {
  const double root_n = std::sqrt(static_cast<double>(std::max<Eigen::Index>(out.samples_used, 1)));
  auto smallest = [&](const Eigen::MatrixXd& M, double* condition) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
    const auto& s = svd.singularValues();
    const double lo = s(s.size() - 1);
    if (condition) *condition = lo > 0 ? s(0) / lo : std::numeric_limits<double>::infinity();
    return lo / root_n;
  };
  out.excitation = smallest(A, &out.condition);
  out.excitation1 = smallest(A.leftCols(3), nullptr);
  out.excitation2 = smallest(A.rightCols(3), nullptr);
  const double dof = std::max<double>(1.0, static_cast<double>(A.rows()) - 6.0);
  const Eigen::Matrix<double, 6, 6> AtA = A.transpose() * A;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(AtA);
  const double lo = eig.eigenvalues().minCoeff();
  if (lo > 0.0) {
    const Eigen::Matrix<double, 6, 6> cov = (residual_ss / dof) * AtA.inverse();
    out.r_std_m = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
    out.worst_std_m = std::sqrt(residual_ss / dof / lo);
  } else {
    out.r_std_m.setConstant(std::numeric_limits<double>::infinity());
    out.worst_std_m = std::numeric_limits<double>::infinity();
  }
  out.well_conditioned = out.condition <= o.max_condition && out.worst_std_m <= o.max_std_m;
}

}  // namespace

Eigen::VectorXd joint_residuals(const JointData& data, const JointVector& r) {
  Eigen::VectorXd e;
  residuals_and_jacobian(data, r, e, nullptr);
  return e;
}

JointResult estimate_joint_centre(const JointData& data, const JointOptions& options) {
  options.validate();
  data.validate();
  if (data.size() < 2)
    throw InputError("joint-centre estimation needs at least 2 samples (got " +
                         std::to_string(data.size()) + ")",
                     Location{}, "use more of the recording, or a lower rate threshold");
  JointResult out;
  out.method = options.method;
  out.samples_used = data.size();

  if (options.method == JointMethod::kLeastSquares) {
    if (data.q1.rows() != data.size())
      throw InputError("LS needs the orientations of both sensors (q1, q2)", Location{},
                       "estimate them with the orientation EKF, or use SS, SA or IRLS");
    const Eigen::Index n = data.size();
    Eigen::MatrixXd A(3 * n, 6);
    Eigen::VectorXd b(3 * n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Matrix3d R1 = rotation_matrix(from_wxyz<double>(data.q1.row(k).transpose()));
      const Eigen::Matrix3d R2 = rotation_matrix(from_wxyz<double>(data.q2.row(k).transpose()));
      A.block<3, 3>(3 * k, 0) = R1 * kinematic_matrix(data.gyr1.row(k), data.gyr_dot1.row(k));
      A.block<3, 3>(3 * k, 3) = -R2 * kinematic_matrix(data.gyr2.row(k), data.gyr_dot2.row(k));
      b.segment<3>(3 * k) = R1 * data.acc1.row(k).transpose() - R2 * data.acc2.row(k).transpose();
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const JointVector r = svd.solve(b);  // the pseudo-inverse solution (6.14)
    out.r1 = r.head<3>();
    out.r2 = r.tail<3>();
    out.cost = (A * r - b).squaredNorm();
    out.converged = true;
    excitation_of(A, out.cost, out, options);
    return out;
  }

  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, options.start_std_m);
  Run best;
  for (int s = 0; s < options.starts; ++s) {
    JointVector r0;
    if (s == 0 && options.initial_guess.size() == 6) {
      r0 = options.initial_guess;
    } else {
      for (int i = 0; i < 6; ++i) r0(i) = normal(rng);
    }
    const Run run = options.method == JointMethod::kSumOfAbsolute ? subgradient(data, r0, options)
                    : options.method == JointMethod::kIrls        ? irls(data, r0, options)
                                                           : gauss_newton(data, r0, options, 0.0);
    out.start_costs.push_back(run.cost);
    if (run.cost < best.cost) best = run;
  }
  out.r1 = best.r.head<3>();
  out.r2 = best.r.tail<3>();
  out.cost = best.cost;
  out.iterations = best.iterations;
  out.converged = best.converged;
  Eigen::VectorXd e;
  Eigen::Matrix<double, Eigen::Dynamic, 6> J;
  residuals_and_jacobian(data, best.r, e, &J);
  excitation_of(J, e.squaredNorm(), out, options);
  return out;
}

CostSurface cost_surface(const JointData& data, const JointVector& centre, double half_width_m,
                         int steps) {
  data.validate();
  detail::require_option(half_width_m > 0.0, "cost_surface: half_width_m", "> 0", half_width_m,
                         "use e.g. 0.05 m");
  detail::require_option(steps >= 3 && steps % 2 == 1, "cost_surface: steps", "odd and >= 3", steps,
                         "use e.g. 41");
  CostSurface out;
  out.x1_m = Eigen::VectorXd::LinSpaced(steps, centre(0) - half_width_m, centre(0) + half_width_m);
  out.x2_m = Eigen::VectorXd::LinSpaced(steps, centre(3) - half_width_m, centre(3) + half_width_m);
  out.ss.resize(steps, steps);
  out.sa.resize(steps, steps);
  for (int i = 0; i < steps; ++i)
    for (int j = 0; j < steps; ++j) {
      JointVector r = centre;
      r(0) = out.x1_m(i);
      r(3) = out.x2_m(j);
      const Eigen::VectorXd e = joint_residuals(data, r);
      out.ss(i, j) = e.squaredNorm();
      out.sa(i, j) = e.cwiseAbs().sum();
    }
  auto minima = [steps](const Eigen::MatrixXd& c) {
    int count = 0;
    for (int i = 1; i + 1 < steps; ++i)
      for (int j = 1; j + 1 < steps; ++j) {
        bool lowest = true;
        for (int di = -1; di <= 1 && lowest; ++di)
          for (int dj = -1; dj <= 1; ++dj)
            if ((di != 0 || dj != 0) && c(i + di, j + dj) <= c(i, j)) lowest = false;
        count += lowest ? 1 : 0;
      }
    return count;
  };
  auto curvature_ratio = [steps](const Eigen::MatrixXd& c) {
    const int m = steps / 2;
    const double d1 = c(m - 1, m) - 2 * c(m, m) + c(m + 1, m);
    const double d2 = c(m, m - 1) - 2 * c(m, m) + c(m, m + 1);
    return d2 != 0.0 ? d1 / d2 : std::numeric_limits<double>::infinity();
  };
  out.ss_minima = minima(out.ss);
  out.sa_minima = minima(out.sa);
  out.ss_curvature_ratio = curvature_ratio(out.ss);
  out.sa_curvature_ratio = curvature_ratio(out.sa);
  return out;
}

Recording merge_sensors(const Recording& first, const Recording& second) {
  for (const Recording* r : {&first, &second}) {
    if (r->imus.size() != 1 || !r->imu().has_acc() || !r->imu().has_gyr())
      throw InputError("each file must hold one sensor with an accelerometer and a gyroscope",
                       Location{r->provenance.source, std::nullopt, std::nullopt, {}, std::nullopt},
                       "give one file per sensor, or one file with acc1_…, gyr1_…, acc2_…, gyr2_…");
  }
  const Eigen::VectorXd& t1 = first.t_s;
  const Eigen::VectorXd& t2 = second.t_s;
  const double lo = std::max(t1(0), t2(0)), hi = std::min(t1(t1.size() - 1), t2(t2.size() - 1));
  if (!(hi - lo >= 1.0)) {
    throw InputError(
        "the two sensors' recordings overlap by " + format_number(std::max(0.0, hi - lo), 6) + " s",
        Location{second.provenance.source, std::nullopt, std::nullopt, {}, std::nullopt},
        "give recordings of the same session with time stamps on the same clock");
  }
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < t1.size(); ++k)
    if (t1(k) >= lo && t1(k) <= hi) keep.push_back(k);
  const auto n = static_cast<Eigen::Index>(keep.size());
  Recording out;
  out.t_s.resize(n);
  out.imus.resize(2);
  out.imus[0].acc.resize(n, 3);
  out.imus[0].gyr.resize(n, 3);
  out.imus[1].acc.resize(n, 3);
  out.imus[1].gyr.resize(n, 3);
  const bool mag = first.imu().has_mag() && second.imu().has_mag();
  if (mag) {
    out.imus[0].mag.resize(n, 3);
    out.imus[1].mag.resize(n, 3);
  }
  Eigen::Index j = 0;  // t2(j) ≤ t < t2(j + 1)
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index k = keep[static_cast<std::size_t>(i)];
    const double t = t1(k);
    out.t_s(i) = t;
    out.imus[0].acc.row(i) = first.imu().acc.row(k);
    out.imus[0].gyr.row(i) = first.imu().gyr.row(k);
    if (mag) out.imus[0].mag.row(i) = first.imu().mag.row(k);
    while (j + 2 < t2.size() && t2(j + 1) <= t) ++j;
    const double w = std::clamp((t - t2(j)) / (t2(j + 1) - t2(j)), 0.0, 1.0);
    auto lerp = [&](const Samples3& s) { return ((1.0 - w) * s.row(j) + w * s.row(j + 1)).eval(); };
    out.imus[1].acc.row(i) = lerp(second.imu().acc);
    out.imus[1].gyr.row(i) = lerp(second.imu().gyr);
    if (mag) out.imus[1].mag.row(i) = lerp(second.imu().mag);
  }
  for (std::size_t s = 0; s < 2; ++s) {
    const ImuSamples& src = s == 0 ? first.imu() : second.imu();
    out.imus[s].acc_unit = src.acc_unit;
    out.imus[s].gyr_unit = src.gyr_unit;
    out.imus[s].mag_unit = src.mag_unit;
  }
  out.nominal_rate_hz = first.nominal_rate_hz;
  out.provenance.source = first.provenance.source + " + " + second.provenance.source;
  out.provenance.format = first.provenance.format;
  out.provenance.notes = first.provenance.notes;
  out.provenance.notes.push_back("sensor 2 (" + second.provenance.source +
                                 ") interpolated linearly onto sensor 1's time stamps, " +
                                 std::to_string(lo) + "-" + std::to_string(hi) + " s");
  return out;
}

void JointDataOptions::validate() const {
  detail::require_non_negative(threshold_rad_s, "JointDataOptions::threshold_rad_s",
                               "use e.g. 1.2 rad/s");
}

JointData joint_data(const Recording& rec, const JointDataOptions& options,
                     std::vector<Eigen::Index>* selected) {
  options.validate();
  const Location where{rec.provenance.source, std::nullopt, std::nullopt, {}, std::nullopt};
  if (rec.imus.size() != 2) {
    throw InputError("joint-centre estimation needs two IMUs, the recording has " +
                         std::to_string(rec.imus.size()),
                     where,
                     "give a recording with acc1_…, gyr1_…, acc2_…, gyr2_… columns (see "
                     "docs/file-formats.md)");
  }
  // The angular accelerations are differences of neighbouring samples: not across a gap.
  io::require_contiguous(rec, "the joint-centre estimate");
  std::array<Samples3, 2> gyr, gyr_dot;
  for (std::size_t i = 0; i < 2; ++i) {
    const ImuSamples& imu = rec.imus[i];
    const std::string n = std::to_string(i + 1);
    if (!imu.has_acc() || !imu.has_gyr())
      throw InputError("sensor " + n + " lacks an accelerometer or a gyroscope", where,
                       "both sensors need acc and gyr columns");
    if (imu.acc_unit != AccUnit::kMetersPerSecond2 || imu.gyr_unit != GyrUnit::kRadPerSecond)
      throw InputError(
          "sensor " + n + " is in raw counts", where,
          "calibrate it first (calibration::calibrate_accelerometer) and give m/s² and rad/s");
    require_finite(imu.acc, "the accelerometer of sensor " + n, "remove or repair the sample",
                   "acc" + n + "_");
    require_finite(imu.gyr, "the gyroscope of sensor " + n, "remove or repair the sample",
                   "gyr" + n + "_");
    gyr[i] = imu.gyr;
    if (options.remove_gyr_bias) {
      if (const auto bias = estimate_gyroscope_bias(rec, {}, i))
        gyr[i] = gyr[i].rowwise() - bias->mean.transpose();
    }
    gyr_dot[i] = angular_acceleration(rec.t_s, gyr[i]);
  }
  Quaternions q[2];
  if (options.orientations) {
    const bool mag = rec.imus[0].has_mag() && rec.imus[1].has_mag();
    if (!mag)
      throw InputError(
          "LS needs both orientations in one frame, and without magnetometers the "
          "two headings are unrelated",
          where,
          "give mag1_… and mag2_… columns, or use SS, SA or IRLS (no "
          "orientation needed)");
    for (std::size_t i = 0; i < 2; ++i) q[i] = orientation::estimate_orientation(rec, {}, i).q_ns;
  }
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < rec.size(); ++k) {
    if (std::max(gyr[0].row(k).norm(), gyr[1].row(k).norm()) > options.threshold_rad_s)
      keep.push_back(k);
  }
  constexpr Eigen::Index kMinSamples = 20;
  if (static_cast<Eigen::Index>(keep.size()) < kMinSamples) {
    throw InputError(
        "only " + std::to_string(keep.size()) + " samples turn faster than " +
            format_number(options.threshold_rad_s) + " rad/s (at least " +
            std::to_string(kMinSamples) + " are needed)",
        where, "move the links more, or lower the threshold (JointDataOptions::threshold_rad_s)");
  }
  JointData d;
  const auto n = static_cast<Eigen::Index>(keep.size());
  for (Samples3* s : {&d.acc1, &d.gyr1, &d.gyr_dot1, &d.acc2, &d.gyr2, &d.gyr_dot2})
    s->resize(n, 3);
  if (options.orientations) {
    d.q1.resize(n, 4);
    d.q2.resize(n, 4);
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index k = keep[static_cast<std::size_t>(j)];
    d.acc1.row(j) = rec.imus[0].acc.row(k);
    d.acc2.row(j) = rec.imus[1].acc.row(k);
    d.gyr1.row(j) = gyr[0].row(k);
    d.gyr2.row(j) = gyr[1].row(k);
    d.gyr_dot1.row(j) = gyr_dot[0].row(k);
    d.gyr_dot2.row(j) = gyr_dot[1].row(k);
    if (options.orientations) {
      d.q1.row(j) = q[0].row(k);
      d.q2.row(j) = q[1].row(k);
    }
  }
  if (selected) *selected = std::move(keep);
  return d;
}

}  // namespace mova::joint
