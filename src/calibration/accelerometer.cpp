// Algorithm 1 of Paper I around the likelihood: rest statistics, a starting point from the
// still poses, the Gauss–Newton solve and the checks that make its answer trustworthy.

#include "mova/calibration/accelerometer.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"
#include "mova/core/statistics.hpp"
#include "mova/io/timing.hpp"

namespace mova::calibration {

Samples3 AccCalibration::apply(const Samples3& raw) const {
  const Eigen::Matrix3d D_inv_t = D.inverse().transpose();
  return (raw.rowwise() - b.transpose()) * D_inv_t;
}

void AccCalibrationOptions::validate() const {
  using mova::detail::require_option;
  mova::detail::require_positive(gravity_m_s2, "gravity (AccCalibrationOptions::gravity_m_s2)",
                                 "use the local |g| in m/s², e.g. 9.81");
  if (initial_rest) {
    mova::detail::require(
        initial_rest->end_s > initial_rest->begin_s,
        "the initial rest (AccCalibrationOptions::initial_rest) must end after it begins (got " +
            mova::detail::number(initial_rest->begin_s) + " .. " +
            mova::detail::number(initial_rest->end_s) + " s). Fix: an end after the start");
  }
  mova::detail::require_non_negative(
      gyr_scale_uncertainty, "AccCalibrationOptions::gyr_scale_uncertainty", "use e.g. 0.01");
  require_option(max_condition > 1.0, "AccCalibrationOptions::max_condition", "> 1", max_condition,
                 "use e.g. 1e10");
  stationary.validate();
  solver.validate();
}

Eigen::Matrix3d AccCalibrationResult::D_std() const {
  return covariance.diagonal().head<9>().cwiseMax(0.0).cwiseSqrt().reshaped(3, 3);
}

Eigen::Vector3d AccCalibrationResult::b_std() const {
  return covariance.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt();
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
// Gravity directions closer than this count as one (for "well-spread" orientations).
constexpr double kDirectionSeparationRad = 30.0 * kPi / 180.0;
// Orientations needed, as well-spread directions of gravity: six about 90° apart, as in the
// thesis' first data set (5.4.1).
constexpr int kMinDirections = 6;

// Plausible gyroscope in rad/s: MEMS rest noise is 0.001–0.05 rad/s per sample (the thesis'
// Monte Carlo goes to 0.1), biases below a few rad/s, and no consumer gyroscope measures more
// than 2000 °/s = 34.9 rad/s.
constexpr double kMaxRestGyrStd = 0.2;   // [rad/s]
constexpr double kMaxRestGyrMean = 5.0;  // [rad/s]
constexpr double kMaxGyrRate = 35.0;     // [rad/s]

// A calibration that makes the norms at the still poses clearly worse than the raw ones (twice
// as large and 0.005 m/s² more) does not fit either. The mean normalised innovation of a model
// that fits is 1; gyroscope scale errors and small
// motions in the poses raise it to 1–3 (imu_tk: 1.9; simulated MEMS phone: 1.0).
constexpr double kMaxMeanNormalizedInnovation = 10.0;

struct Start {
  AccCalibration calibration;
  CalibrationStart kind = CalibrationStart::kIdentity;
};

// Fits pᵀAp + 2vᵀp + d = 0 to the pose means (normalised for conditioning) with `terms`
// monomials, and returns D₀ = (Q⁻¹/g²)^½, b₀ for the ellipsoid (y − b)ᵀQ(y − b) = 1, or
// nothing when the design is rank-deficient or the quadric is not an ellipsoid.
std::optional<Start> fit_quadric(const std::vector<Eigen::Vector3d>& points, CalibrationStart kind,
                                 double g) {
  const int terms = kind == CalibrationStart::kEllipsoid              ? 10
                    : kind == CalibrationStart::kAxisAlignedEllipsoid ? 7
                                                                      : 5;
  const auto n = static_cast<Eigen::Index>(points.size());
  if (n < terms - 1) return std::nullopt;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(n);
  double s = 0.0;
  for (const auto& p : points) s += (p - c).squaredNorm();
  s = std::sqrt(s / static_cast<double>(n));
  if (!(s > 0.0)) return std::nullopt;
  Eigen::MatrixXd X(n, terms);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d p = (points[static_cast<std::size_t>(i)] - c) / s;
    if (kind == CalibrationStart::kEllipsoid) {
      X.row(i) << p(0) * p(0), p(1) * p(1), p(2) * p(2), 2 * p(0) * p(1), 2 * p(0) * p(2),
          2 * p(1) * p(2), 2 * p(0), 2 * p(1), 2 * p(2), 1.0;
    } else if (kind == CalibrationStart::kAxisAlignedEllipsoid) {
      X.row(i) << p(0) * p(0), p(1) * p(1), p(2) * p(2), 2 * p(0), 2 * p(1), 2 * p(2), 1.0;
    } else {
      X.row(i) << p.squaredNorm(), 2 * p(0), 2 * p(1), 2 * p(2), 1.0;
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  // The null vector must be unique: the second smallest singular value well above zero.
  if (sv.size() < terms || sv(terms - 2) < 1e-6 * sv(0)) return std::nullopt;
  const Eigen::VectorXd coef = svd.matrixV().col(terms - 1);
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d v;
  double d = 0.0;
  if (kind == CalibrationStart::kEllipsoid) {
    A << coef(0), coef(3), coef(4), coef(3), coef(1), coef(5), coef(4), coef(5), coef(2);
    v << coef(6), coef(7), coef(8);
    d = coef(9);
  } else if (kind == CalibrationStart::kAxisAlignedEllipsoid) {
    A.diagonal() << coef(0), coef(1), coef(2);
    v << coef(3), coef(4), coef(5);
    d = coef(6);
  } else {
    A.diagonal().setConstant(coef(0));
    v << coef(1), coef(2), coef(3);
    d = coef(4);
  }
  const Eigen::Vector3d centre = -A.ldlt().solve(v);
  const double k = centre.dot(A * centre) - d;
  const Eigen::Matrix3d Q = A / (k * s * s);  // in the original units
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Q);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0) || !centre.allFinite())
    return std::nullopt;
  Start start;
  start.kind = kind;
  // D₀ D₀ᵀ = Q⁻¹/g², D₀ its symmetric square root.
  start.calibration.D = eig.eigenvectors() *
                        eig.eigenvalues().cwiseInverse().cwiseSqrt().asDiagonal() *
                        eig.eigenvectors().transpose() / g;
  start.calibration.b = c + s * centre;
  return start;
}

Start initial_guess(const std::vector<Eigen::Vector3d>& pose_means, double g) {
  for (const CalibrationStart kind :
       {CalibrationStart::kEllipsoid, CalibrationStart::kAxisAlignedEllipsoid,
        CalibrationStart::kSphere}) {
    if (auto fit = fit_quadric(pose_means, kind, g)) return *fit;
  }
  return Start{};
}

// Greedy count of directions at least kDirectionSeparationRad apart.
int count_directions(const std::vector<Eigen::Vector3d>& vectors) {
  std::vector<Eigen::Vector3d> centres;
  const double cos_sep = std::cos(kDirectionSeparationRad);
  for (const auto& v : vectors) {
    const double n = v.norm();
    if (!(n > 0.0)) continue;
    const Eigen::Vector3d u = v / n;
    if (std::none_of(centres.begin(), centres.end(),
                     [&](const Eigen::Vector3d& c) { return c.dot(u) > cos_sep; }))
      centres.push_back(u);
  }
  return static_cast<int>(centres.size());
}

// Directions of gravity in the sensor frame at every 10th accelerometer update, as the
// gyroscope alone turns the initial rest's (calibrated with the starting point): a count that
// does not depend on how good the starting point is elsewhere.
int gravity_directions(const CalibrationData& data, const AccCalibration& start) {
  const Eigen::Vector3d up0 =
      start.D.inverse() * (data.rest_mean_acc - start.b);  // sensor frame, end of the rest
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();   // sensor now → sensor at the rest
  std::vector<Eigen::Vector3d> seen;
  for (Eigen::Index k = data.begin, i = 0; k < data.end; ++k) {
    q = quat_mul(q, data.gyr_increment[static_cast<std::size_t>(k)]);
    if (data.use_acc(k) && i++ % 10 == 0) seen.push_back(rotation_matrix(q).transpose() * up0);
  }
  return count_directions(seen);
}

// Condition number of the Jacobi-scaled (unit-free) Fisher matrix; infinity when singular.
double scaled_condition(const CalibrationMatrix& F) {
  const CalibrationParameters d = F.diagonal();
  if (!(d.minCoeff() > 0.0)) return std::numeric_limits<double>::infinity();
  const CalibrationParameters s = d.cwiseSqrt().cwiseInverse();
  const Eigen::SelfAdjointEigenSolver<CalibrationMatrix> eig(s.asDiagonal() * F * s.asDiagonal());
  const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
  return lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
}

CalibrationMatrix pseudo_inverse(const CalibrationMatrix& F) {
  const Eigen::SelfAdjointEigenSolver<CalibrationMatrix> eig(F);
  const auto& lambda = eig.eigenvalues();
  Eigen::Matrix<double, 12, 1> inv;
  for (int i = 0; i < 12; ++i)
    inv(i) = lambda(i) > 1e-14 * lambda.maxCoeff() ? 1.0 / lambda(i) : 0.0;
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

Location where_in(const Recording& rec, std::string column = {},
                  std::optional<std::int64_t> sample = std::nullopt) {
  return Location{rec.provenance.source, std::nullopt, std::nullopt, std::move(column), sample};
}

// A gyroscope whose rest noise, rest mean or largest rate no rad/s MEMS gyroscope shows was
// probably given in deg/s, mrad/s or counts under a rad/s header.
constexpr const char* kGyroscopeUnitFix =
    "check the gyroscope's unit (a header suffix _deg_s converts degrees; ReadOptions::gyr_unit "
    "overrides the header)";

void check_gyroscope_unit(const Recording& rec, const AxisStatistics& rest, bool given) {
  const std::string fix = kGyroscopeUnitFix;
  if (rest.std.maxCoeff() > kMaxRestGyrStd) {
    std::ostringstream msg;
    if (given) {
      msg << "the sensor was not at rest in the interval given for the initial rest: the "
             "gyroscope's spread there is "
          << rest.std.maxCoeff() << " rad/s";
      throw InputError(
          msg.str(), where_in(rec, "gyr", rest.begin),
          "give an interval when the sensor lay still (core::detect_stationary lists the "
          "still segments), or leave AccCalibrationOptions::initial_rest empty");
    }
    msg << "the gyroscope's noise at rest is " << rest.std.maxCoeff()
        << " rad/s, where a MEMS gyroscope shows 0.001-0.05 rad/s: it is probably not in rad/s";
    throw InputError(msg.str(), where_in(rec, "gyr", rest.begin), fix);
  }
  if (rest.mean.norm() > kMaxRestGyrMean) {
    std::ostringstream msg;
    msg << "the gyroscope reads " << rest.mean.norm()
        << " rad/s at rest, where a MEMS gyroscope's bias is below a few rad/s: it is probably "
           "not in rad/s";
    throw InputError(msg.str(), where_in(rec, "gyr", rest.begin), fix);
  }
}

// The largest rate, checked before the rest is looked for (a gyroscope in deg/s shows no rest).
void check_gyroscope_range(const Recording& rec, const Samples3& gyr) {
  Eigen::Index k = 0;
  const double max_rate = gyr.rowwise().norm().maxCoeff(&k);
  if (max_rate > kMaxGyrRate) {
    std::ostringstream msg;
    msg << "the gyroscope reads " << max_rate
        << " rad/s, more than any consumer gyroscope measures (2000 deg/s = 34.9 rad/s): it is "
           "probably not in rad/s";
    throw InputError(msg.str(), where_in(rec, "gyr", k), kGyroscopeUnitFix);
  }
}

std::vector<StationarySegment> detect(const Recording& rec, const Samples3& acc,
                                      const Samples3& gyr, const StationaryOptions& options) {
  return detect_stationary(rec.t_s, acc, gyr, options).segments;
}

StationarySegment segment_of(const Recording& rec, const TimeSpan& span) {
  const auto& t = rec.t_s;
  StationarySegment s;
  s.begin = std::lower_bound(t.data(), t.data() + t.size(), span.begin_s) - t.data();
  s.end = std::upper_bound(t.data(), t.data() + t.size(), span.end_s) - t.data();
  if (s.end - s.begin < 10) {
    std::ostringstream msg;
    msg << "the initial rest " << span.begin_s << ":" << span.end_s << " s holds "
        << std::max<Eigen::Index>(0, s.end - s.begin) << " samples";
    throw InputError(
        msg.str(), where_in(rec),
        "give an interval of at least 10 samples inside the recording, when the sensor lay "
        "still (core::detect_stationary lists the still segments)");
  }
  s.begin_s = t(s.begin);
  s.end_s = t(s.end - 1);
  return s;
}

// Per axis, the variance of rounding to the resolution the recording shows (the smallest step
// between two distinct readings, Δ²/12): a floor for Σ_a when the sensor at rest reads one value
// or two (counts with ±1 of flicker).
Eigen::Vector3d quantisation_variance(const Samples3& acc) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> v(acc.col(axis).data(), acc.col(axis).data() + acc.rows());
    std::sort(v.begin(), v.end());
    double step = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < v.size(); ++i)
      if (v[i] > v[i - 1]) step = std::min(step, v[i] - v[i - 1]);
    if (std::isfinite(step)) out(axis) = step * step / 12.0;
  }
  return out;
}

std::vector<Eigen::Vector3d> pose_means(const Samples3& acc,
                                        const std::vector<StationarySegment>& segments) {
  std::vector<Eigen::Vector3d> means;
  for (const auto& s : segments)
    means.emplace_back(acc.middleRows(s.begin, s.count()).colwise().mean().transpose());
  return means;
}

}  // namespace

CalibrationData calibration_data(const Recording& rec, const AccCalibrationResult& result,
                                 const AccCalibrationOptions& options, std::size_t imu_index) {
  const ImuSamples& imu = rec.imu(imu_index);
  const Eigen::Index n = rec.size();
  const StationarySegment& rest = result.initial_rest;
  std::vector<unsigned char> used(static_cast<std::size_t>(n), 0);
  if (result.samples_used == AccSampleSelection::kAll) {
    std::fill(used.begin() + rest.end, used.end(), 1);
  } else {
    for (std::size_t p = 1; p < result.poses.size(); ++p)
      std::fill(used.begin() + result.poses[p].segment.begin,
                used.begin() + result.poses[p].segment.end, 1);
  }
  const Samples3 gyr = imu.gyr.rowwise() - result.gyr_bias.transpose();
  CalibrationData data = make_calibration_data(rec.t_s, imu.acc, gyr, rest.end, n, std::move(used),
                                               options.gyr_midpoint);
  data.acc_variance = result.acc_variance;
  data.gyr_variance = result.gyr_variance;
  data.rest_mean_acc = imu.acc.middleRows(rest.begin, rest.count()).colwise().mean().transpose();
  data.rest_count = rest.count();
  data.gravity_m_s2 = options.gravity_m_s2;
  data.gyr_scale_uncertainty = options.gyr_scale_uncertainty;
  return data;
}

namespace {

// The recording's checks before any statistic: both sensors, the gyroscope in rad/s, finite
// samples and no gap the gyroscope would have to be integrated across.
struct CheckedInput {
  io::TimingReport timing;  ///< its saturation runs are checked once the samples used are known
};

CheckedInput check_input(const Recording& rec, const ImuSamples& imu) {
  if (!imu.has_acc() || !imu.has_gyr()) {
    throw InputError(
        std::string("the recording has no ") + (imu.has_acc() ? "gyroscope" : "accelerometer"),
        where_in(rec), "the calibration needs an accelerometer and a gyroscope sampled together");
  }
  if (imu.gyr_unit == GyrUnit::kCounts) {
    throw InputError("the gyroscope is in raw counts", where_in(rec, "gyr"),
                     "the accelerometer calibration needs the gyroscope in rad/s: convert it with "
                     "its own calibration first");
  }
  require_finite(imu.acc, "the accelerometer", "remove or repair the sample", "acc_");
  require_finite(imu.gyr, "the gyroscope", "remove or repair the sample", "gyr_");
  check_gyroscope_range(rec, imu.gyr);
  CheckedInput out{io::analyse_timing(rec)};
  const io::TimingReport& timing = out.timing;
  if (!timing.gaps.empty()) {
    const io::TimeGap& gap = timing.gaps.front();
    std::ostringstream msg;
    msg << "a gap of " << gap.duration_s << " s in the time stamps: the gyroscope cannot be "
        << "integrated across it";
    throw InputError(msg.str(), where_in(rec, {}, gap.sample),
                     "calibrate with a recording without interruptions (or the part before or "
                     "after the gap)");
  }
  return out;
}

// Phase 1: the initial rest (segment 1) and the sensor statistics measured in it.
struct InitialRest {
  StationarySegment initial_rest;
  std::vector<StationarySegment> first_pass;  ///< still segments found with the bias unknown
  Eigen::Vector3d gyr_bias, gyr_variance, acc_variance;
};

InitialRest find_initial_rest(const Recording& rec, const ImuSamples& imu,
                              const AccCalibrationOptions& options) {
  const Eigen::Index n = rec.size();
  InitialRest result;
  // Bias unknown yet: without the mean-rate limit unless the scale of a counts accelerometer
  // is unknown too (then the gyroscope must tell rest from a steady turn on its own).
  StationaryOptions first_pass = options.stationary;
  const bool counts = imu.acc_unit == AccUnit::kCounts;
  if (!counts) first_pass.gyr_norm_mean_max_rad_s = std::numeric_limits<double>::infinity();
  result.first_pass = detect(rec, counts ? Samples3(0, 3) : imu.acc, imu.gyr, first_pass);
  const std::vector<StationarySegment>& segments = result.first_pass;
  if (options.initial_rest) {
    result.initial_rest = segment_of(rec, *options.initial_rest);
  } else if (!segments.empty()) {
    result.initial_rest = segments.front();
  } else {
    throw InputError(
        "no stationary segment: the sensor never lay still for 1 s", where_in(rec),
        "record the sensor at rest on a table for a few seconds first, then turn it "
        "into different orientations (or give the rest: AccCalibrationOptions::initial_rest)");
  }
  if (result.initial_rest.end >= n - 10) {
    throw InputError("nothing follows the initial rest: the sensor was never turned",
                     where_in(rec, {}, result.initial_rest.end),
                     "after the rest, turn the sensor into different orientations (six poses, or a "
                     "full turn about each axis)");
  }
  const AxisStatistics gyr_rest =
      gyroscope_bias(imu.gyr, result.initial_rest.begin, result.initial_rest.end);
  const AxisStatistics acc_rest =
      axis_statistics(imu.acc, result.initial_rest.begin, result.initial_rest.end);
  check_gyroscope_unit(rec, gyr_rest, options.initial_rest.has_value());
  result.gyr_bias = gyr_rest.mean;
  result.gyr_variance = gyr_rest.variance;
  result.acc_variance = acc_rest.variance.cwiseMax(
      quantisation_variance(imu.acc).cwiseMax(1e-12 * acc_rest.mean.squaredNorm()));
  return result;
}

// The initial rest first, then the segments that begin after it.
std::vector<StationarySegment> poses_after_rest(const StationarySegment& rest,
                                                const std::vector<StationarySegment>& segments) {
  std::vector<StationarySegment> out{rest};
  for (const auto& s : segments)
    if (s.begin >= rest.end) out.push_back(s);
  return out;
}

// Phase 2: the starting point (ellipsoid fit of the pose means, else D = I, b = 0) and the still
// poses, found again with the starting calibration.
struct StartAndPoses {
  Start start;
  std::vector<StationarySegment> poses;  ///< the initial rest first
};

StartAndPoses start_and_poses(const Recording& rec, const ImuSamples& imu,
                              const AccCalibrationOptions& options, const InitialRest& rest,
                              const Samples3& gyr) {
  const double g = options.gravity_m_s2;
  const bool counts = imu.acc_unit == AccUnit::kCounts;
  StartAndPoses out;
  Start& start = out.start;
  if (options.initialise_from_poses)
    start =
        initial_guess(pose_means(imu.acc, poses_after_rest(rest.initial_rest, rest.first_pass)), g);
  if (!options.initialise_from_poses && counts) {
    throw ConfigError(
        "the start from D = I, b = 0 (Algorithm 1) needs an accelerometer in m/s²; this one "
        "reports counts. Fix: start from the ellipsoid fit of the poses "
        "(AccCalibrationOptions::initialise_from_poses = true)");
  }
  if (start.kind == CalibrationStart::kIdentity && counts) {
    throw InputError(
        "the accelerometer is in raw counts and the recording has too few still poses (fewer "
        "than 4 well-spread ones) to find its scale",
        where_in(rec, "acc"),
        "hold the sensor still for ~3 s in at least six orientations (each axis up and down) "
        "after the initial rest");
  }
  start.calibration.unit = imu.acc_unit;
  // The still poses again, now with the accelerometer in m/s² and the gyroscope without bias,
  // so that the mean-rate limit applies; the fit is repeated on them.
  const std::vector<StationarySegment> segments =
      detect(rec, start.calibration.apply(imu.acc), gyr, options.stationary);
  out.poses = poses_after_rest(rest.initial_rest, segments);
  if (options.initialise_from_poses) {
    Start refit = initial_guess(pose_means(imu.acc, out.poses), g);
    if (refit.kind != CalibrationStart::kIdentity || !counts) start = refit;
    start.calibration.unit = imu.acc_unit;
  }
  return out;
}

// Which samples the likelihood uses: the still poses when they face enough directions of
// gravity, else every sample after the initial rest (unless the options choose).
struct SampleChoice {
  int pose_directions = 0;  ///< well-spread directions of gravity among the still poses
  AccSampleSelection samples_used = AccSampleSelection::kStill;
};

SampleChoice choose_samples(const Samples3& acc, const std::vector<StationarySegment>& poses,
                            const AccCalibration& start, const AccCalibrationOptions& options) {
  SampleChoice out;
  std::vector<Eigen::Vector3d> pose_gravity;
  for (const auto& m : pose_means(acc, poses))
    pose_gravity.push_back(start.D.inverse() * (m - start.b));
  out.pose_directions = count_directions(pose_gravity);
  const bool still_available = out.pose_directions >= kMinDirections;
  out.samples_used = options.samples == AccSampleSelection::kAuto
                         ? (still_available ? AccSampleSelection::kStill : AccSampleSelection::kAll)
                         : options.samples;
  return out;
}

// A clipped reading is not the model's: not in a sample the likelihood uses (accelerometer),
// nowhere the filter integrates (gyroscope).
void check_saturation(const Recording& rec, const io::TimingReport& timing,
                      const CalibrationData& data, std::size_t imu_index) {
  for (const io::SaturationRun& run : timing.saturation) {
    if (run.imu != imu_index || run.first_sample + run.length <= data.begin) continue;
    const bool gyr_run = run.channel.rfind("gyr", 0) == 0;
    bool used = gyr_run;
    for (Eigen::Index k = run.first_sample; !used && k < run.first_sample + run.length; ++k)
      used = data.use_acc(k);
    if (!used) continue;
    std::ostringstream msg;
    msg << "the " << (gyr_run ? "gyroscope" : "accelerometer") << " saturates (" << run.length
        << " samples at " << run.value << ")";
    throw InputError(msg.str(), where_in(rec, run.channel, run.first_sample),
                     "turn the sensor more slowly, or use a larger measurement range");
  }
}

// Without enough poses but with every sample trusted to be gravity alone (a turn on a fixed
// axis), those samples lie on the same ellipsoid: fit it to their means over ~0.05 s, so that
// a large gain or misalignment does not lead Gauss–Newton from D = I into a wrong minimum.
// Only when gravity swept enough directions: otherwise the points do not define an ellipsoid.
std::optional<Start> start_from_all_samples(const Recording& rec, const ImuSamples& imu,
                                            const CalibrationData& data, double g) {
  const Eigen::Index n = rec.size();
  const Eigen::Index block =
      std::max<Eigen::Index>(1, std::llround(0.05 * static_cast<double>(n) / rec.duration_s()));
  std::vector<Eigen::Vector3d> means;
  for (Eigen::Index k = data.begin; k + block <= n; k += block)
    means.emplace_back(imu.acc.middleRows(k, block).colwise().mean().transpose());
  std::optional<Start> fit = fit_quadric(means, CalibrationStart::kEllipsoid, g);
  if (fit) fit->calibration.unit = imu.acc_unit;
  return fit;
}

// Why the likelihood does not determine the calibration, with the fix.
std::string ill_conditioned_message(const AccCalibrationResult& result, double condition,
                                    double max_condition) {
  std::ostringstream msg;
  msg << "the calibration is not determined by this recording: ";
  if (result.directions < kMinDirections && result.pose_directions >= kMinDirections) {
    msg << "the accelerometer's still poses face " << result.pose_directions
        << " directions, but the gyroscope's turns explain only " << result.directions
        << " (condition number " << condition
        << "). Fix: check the gyroscope (is it recording, in rad/s, the same sensor's?).";
  } else if (result.directions < kMinDirections) {
    msg << "gravity was seen in " << result.directions << " well-spread direction(s) (at least "
        << kMinDirections << " are needed) and the condition number of the problem is " << condition
        << " (limit " << max_condition
        << "). Fix: record again and turn the sensor so that each axis points up and down at "
           "least once (six still poses, or a full turn about each axis).";
  } else {
    msg << "gravity was seen in " << result.directions
        << " directions, but they do not excite every axis (condition number " << condition
        << ", limit " << max_condition
        << "). Fix: record again and turn the sensor about each of its three axes, so that "
           "each axis points up and down at least once.";
  }
  return msg.str();
}

// The maximum of the likelihood into the result: D, b_a, their covariance and the solver's
// summary.
void store_solution(const GaussNewtonResult& gn, AccUnit unit, AccCalibrationResult& result) {
  result.calibration.D = calibration_gain(gn.theta);
  result.calibration.b = calibration_bias(gn.theta);
  result.calibration.unit = unit;
  result.cost = gn.cost;
  result.iterations = gn.iterations;
  result.termination = gn.termination;
  result.history = gn.history;
  result.covariance = pseudo_inverse(gn.fisher);
  result.mean_normalized_innovation = gn.mean_normalized_innovation;
  result.condition = scaled_condition(gn.fisher);
}

// Phase 4: the calibrated norms at the still poses.
struct PoseNorms {
  std::vector<Eigen::Vector3d> means;    ///< [unit] mean raw accelerometer per pose
  std::vector<double> calibrated_norms;  ///< [m/s²] |D⁻¹(mean − b_a)|
  double rms_error_m_s2 = 0.0;           ///< rms of |D⁻¹(mean − b_a)| − g
  double raw_rms_error_m_s2 = 0.0;       ///< rms of |mean| − g (NaN for counts)
};

PoseNorms pose_norms(const Samples3& acc, const std::vector<StationarySegment>& poses,
                     const AccCalibration& calibration, double g, bool counts) {
  PoseNorms out;
  out.means = pose_means(acc, poses);
  double sum2 = 0.0, raw2 = 0.0;
  for (std::size_t p = 0; p < poses.size(); ++p) {
    const double norm = (calibration.D.inverse() * (out.means[p] - calibration.b)).norm();
    out.calibrated_norms.push_back(norm);
    sum2 += std::pow(norm - g, 2);
    raw2 += std::pow(out.means[p].norm() - g, 2);
  }
  const double np = static_cast<double>(poses.size());
  out.rms_error_m_s2 = std::sqrt(sum2 / np);
  out.raw_rms_error_m_s2 = counts ? kNaN : std::sqrt(raw2 / np);
  return out;
}

// Phase 5: whether the maximum is trustworthy: determined, converged, consistent with the data.
struct Verdict {
  CalibrationStatus status = CalibrationStatus::kOk;
  std::string message;  ///< why, when status ≠ kOk (with a fix)
};

Verdict judge(const AccCalibrationResult& result, const GaussNewtonResult& gn,
              const AccCalibrationOptions& options, bool counts) {
  if (!(result.condition <= options.max_condition)) {
    return {CalibrationStatus::kIllConditioned,
            ill_conditioned_message(result, result.condition, options.max_condition)};
  }
  if (!gn.converged()) {
    std::ostringstream msg;
    msg << "the solver did not converge (" << to_string(gn.termination) << " after "
        << gn.iterations << " iterations; the last predicted decrease was "
        << (gn.history.empty() ? kNaN : gn.history.back().decrement)
        << ", the mean normalised innovation " << result.mean_normalized_innovation
        << " where 1 is expected). Fix: check that the gyroscope is in rad/s and that the sensor "
           "lay still in the poses; more iterations (GaussNewtonOptions::max_iterations) help only "
           "when the cost was still falling steadily.";
    return {CalibrationStatus::kNotConverged, msg.str()};
  }
  if (result.mean_normalized_innovation > kMaxMeanNormalizedInnovation ||
      (!counts && result.static_norm_rms_error_m_s2 >
                      std::max(2.0 * result.raw_static_norm_rms_error_m_s2,
                               result.raw_static_norm_rms_error_m_s2 + 0.005))) {
    std::ostringstream msg;
    msg << "the calibration does not fit the recording: the mean normalised innovation is "
        << result.mean_normalized_innovation << " (1 expected, at most "
        << kMaxMeanNormalizedInnovation << ") and the norm error at the still poses "
        << result.static_norm_rms_error_m_s2 << " m/s²";
    if (!counts) msg << " (raw " << result.raw_static_norm_rms_error_m_s2 << ")";
    msg << ". Fix: check that the gyroscope is in rad/s and belongs to this accelerometer, and "
           "that the sensor lay still in the poses.";
    return {CalibrationStatus::kInconsistent, msg.str()};
  }
  return {};
}

}  // namespace

AccCalibrationResult calibrate_accelerometer(const Recording& rec,
                                             const AccCalibrationOptions& options,
                                             std::size_t imu_index) {
  options.validate();
  const ImuSamples& imu = rec.imu(imu_index);
  const CheckedInput input = check_input(rec, imu);
  const double g = options.gravity_m_s2;
  const bool counts = imu.acc_unit == AccUnit::kCounts;

  AccCalibrationResult result;
  // --- 1. the initial rest (segment 1) -------------------------------------------------------
  const InitialRest rest = find_initial_rest(rec, imu, options);
  result.initial_rest = rest.initial_rest;
  result.gyr_bias = rest.gyr_bias;
  result.gyr_variance = rest.gyr_variance;
  result.acc_variance = rest.acc_variance;
  const Samples3 gyr = imu.gyr.rowwise() - result.gyr_bias.transpose();

  // --- 2. starting point and still poses --------------------------------------------------------
  StartAndPoses phase2 = start_and_poses(rec, imu, options, rest, gyr);
  Start& start = phase2.start;
  const std::vector<StationarySegment>& poses = phase2.poses;
  result.start = start.kind;
  result.initial = start.calibration;

  const SampleChoice choice = choose_samples(imu.acc, poses, start.calibration, options);
  result.pose_directions = choice.pose_directions;
  result.samples_used = choice.samples_used;
  for (const auto& pose : poses) {
    StillPose still;
    still.segment = pose;
    result.poses.push_back(still);
  }
  const CalibrationData data = calibration_data(rec, result, options, imu_index);
  result.updates = data.update_count();
  check_saturation(rec, input.timing, data, imu_index);
  result.directions = gravity_directions(data, start.calibration);

  if (options.initialise_from_poses && result.samples_used == AccSampleSelection::kAll &&
      start.kind != CalibrationStart::kEllipsoid && result.directions >= kMinDirections) {
    if (auto fit = start_from_all_samples(rec, imu, data, g)) {
      start = *fit;
      result.start = start.kind;
      result.initial = start.calibration;
    }
  }

  // --- 3. the likelihood and its maximum --------------------------------------------------------
  const CalibrationParameters theta0 = pack_calibration(start.calibration.D, start.calibration.b);
  const LikelihoodEvaluation at_start =
      evaluate_likelihood(data, theta0, options.solver.derivatives);
  result.initial_cost = at_start.cost;
  result.condition = scaled_condition(at_start.fisher);
  if (!std::isfinite(at_start.cost) || result.updates < 12 ||
      !(result.condition <= options.max_condition)) {
    result.status = CalibrationStatus::kIllConditioned;
    result.message = ill_conditioned_message(result, result.condition, options.max_condition);
    result.calibration = start.calibration;
    return result;
  }

  const GaussNewtonResult gn = maximum_likelihood(data, theta0, options.solver);
  store_solution(gn, imu.acc_unit, result);

  // --- 4. the calibrated norms at the still poses ------------------------------------------------
  const PoseNorms norms = pose_norms(imu.acc, poses, result.calibration, g, counts);
  for (std::size_t p = 0; p < poses.size(); ++p) {
    result.poses[p].mean_acc = norms.means[p];
    result.poses[p].calibrated_norm_m_s2 = norms.calibrated_norms[p];
  }
  result.static_norm_rms_error_m_s2 = norms.rms_error_m_s2;
  result.raw_static_norm_rms_error_m_s2 = norms.raw_rms_error_m_s2;

  // --- 5. the verdict ------------------------------------------------------------------------
  const Verdict verdict = judge(result, gn, options, counts);
  result.status = verdict.status;
  result.message = verdict.message;
  return result;
}

std::string AccCalibrationResult::brief_report() const {
  std::ostringstream out;
  const std::string unit = calibration.unit == AccUnit::kCounts ? "counts" : "m/s²";
  out.precision(6);
  out << "D [" << unit << " per m/s²]:\n";
  for (int r = 0; r < 3; ++r)
    out << "  " << calibration.D(r, 0) << "  " << calibration.D(r, 1) << "  " << calibration.D(r, 2)
        << "\n";
  out << "b_a [" << unit << "]: " << calibration.b.transpose() << "  (± " << b_std().transpose()
      << ")\n";
  out << "gyroscope bias [rad/s]: " << gyr_bias.transpose() << "\n";
  out << "start: " << to_string(start) << "; samples: " << to_string(samples_used) << " ("
      << updates << " accelerometer updates, " << directions << " directions, " << poses.size()
      << " still poses)\n";
  out << "cost " << initial_cost << " -> " << cost << " in " << iterations << " iterations ("
      << to_string(termination) << "), condition " << condition << ", mean normalised innovation "
      << mean_normalized_innovation << "\n";
  out << "calibrated norm at the still poses: rms error " << static_norm_rms_error_m_s2 << " m/s²";
  if (std::isfinite(raw_static_norm_rms_error_m_s2))
    out << " (raw " << raw_static_norm_rms_error_m_s2 << ")";
  return out.str();
}

Recording apply_calibration(const Recording& rec, const AccCalibration& calibration,
                            const std::optional<Eigen::Vector3d>& gyr_bias, std::size_t imu_index) {
  Recording out = rec;
  ImuSamples& imu = out.imu(imu_index);
  if (!imu.has_acc())
    throw InputError("the recording has no accelerometer", where_in(rec),
                     "apply the calibration to a recording of the same sensor");
  if (imu.acc_unit != calibration.unit) {
    throw InputError(
        std::string("the accelerometer is in ") + std::string(enum_name(imu.acc_unit)) +
            " but the calibration was made for " + std::string(enum_name(calibration.unit)),
        where_in(rec, "acc"),
        "apply the calibration to the raw recording of the same sensor, in the same "
        "unit");
  }
  require_finite(imu.acc, "the accelerometer", "remove or repair the sample", "acc_");
  imu.acc = calibration.apply(imu.acc);
  imu.acc_unit = AccUnit::kMetersPerSecond2;
  out.provenance.notes.push_back("accelerometer calibrated: D^-1 (y - b_a) (Paper I)");
  if (gyr_bias && imu.has_gyr()) {
    if (imu.gyr_unit == GyrUnit::kRadPerSecond) {
      imu.gyr = imu.gyr.rowwise() - gyr_bias->transpose();
      out.provenance.notes.push_back("gyroscope bias of the calibration removed");
    } else {
      out.provenance.notes.push_back(
          "gyroscope left as it is: it is in counts, the calibration's bias in rad/s");
    }
  }
  return out;
}

}  // namespace mova::calibration
