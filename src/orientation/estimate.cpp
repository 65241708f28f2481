// Batch orientation estimation: initialisation, the forward EKF and the RTS smoother.

#include "mova/orientation/estimate.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "mova/core/frames.hpp"
#include "mova/core/plausibility.hpp"
#include "mova/core/rotation.hpp"
#include "mova/io/timing.hpp"

namespace mova::orientation {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Packed6 = Eigen::Matrix<double, 21, 1>;  // upper triangle of a symmetric 6×6

Packed6 pack(const Mat6& m) {
  Packed6 p;
  int k = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) p(k++) = m(i, j);
  }
  return p;
}

Mat6 unpack(const Packed6& p) {
  Mat6 m;
  int k = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) m(i, j) = m(j, i) = p(k++);
  }
  return m;
}

std::string fixed(double value, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << value;
  return s.str();
}

// R_ns from the sensor-frame directions of up and (optionally) the magnetic field: the TRIAD
// method (vertical from acc, north from the horizontal part of mag). Without a field, the
// smallest rotation that levels the sensor.
Eigen::Quaterniond triad(const Eigen::Vector3d& acc_s, const Eigen::Vector3d* mag_s,
                         NavFrame frame) {
  const Eigen::Vector3d up_s = acc_s.normalized();
  const Eigen::Vector3d up = up_n(frame);
  if (mag_s == nullptr) return shortest_arc<double>(up_s, up);
  const Eigen::Vector3d north_s = (*mag_s - mag_s->dot(up_s) * up_s).normalized();
  const Eigen::Vector3d north = north_n(frame);
  Eigen::Matrix3d a_s, a_n;
  a_s << up_s, north_s, north_s.cross(up_s);
  a_n << up, north, north.cross(up);
  return quat_from_matrix<double>(a_n * a_s.transpose());
}

bool usable_magnetometer(const Samples3& mag, std::string& why) {
  if (mag.rows() == 0) {
    why = "the recording has no magnetometer";
    return false;
  }
  const Eigen::RowVector3d mean = mag.colwise().mean();
  const double spread = (mag.rowwise() - mean).cwiseAbs().maxCoeff();
  if (mean.norm() == 0.0 && spread == 0.0) {
    why = "the magnetometer reads zero throughout";
    return false;
  }
  if (spread <= 1e-9 * std::max(1.0, mean.norm())) {
    why = "the magnetometer column is constant (a placeholder, not a measurement)";
    return false;
  }
  return true;
}

Location in_file(const Recording& rec) { return Location{rec.provenance.source, {}, {}, {}, {}}; }

struct Prepared {
  OrientationOptions options;
  std::vector<bool> acc_clipped, gyr_clipped;
  std::vector<std::string> warnings;
};

void check_input(const Recording& rec, const ImuSamples& imu, MagnetometerUse magnetometer) {
  const Eigen::Index n = rec.size();
  if (n < 2) {
    throw InputError("orientation needs at least 2 samples, the recording has " + std::to_string(n),
                     in_file(rec), "record for longer");
  }
  if (!imu.has_gyr() || !imu.has_acc()) {
    throw InputError(
        std::string("orientation needs a gyroscope and an accelerometer; the "
                    "recording has no ") +
            (imu.has_gyr() ? "accelerometer" : "gyroscope"),
        in_file(rec),
        "name the columns (ReadOptions::rename, e.g. GyroX=gyr_x_rad_s) or record both");
  }
  if (imu.acc_unit == AccUnit::kCounts || imu.gyr_unit == GyrUnit::kCounts) {
    throw InputError("orientation needs acc in m/s^2 and gyr in rad/s, not raw counts",
                     in_file(rec),
                     "calibrate first (calibration::calibrate_accelerometer, Paper I) or state the "
                     "unit (ReadOptions::acc_unit, ReadOptions::gyr_unit)");
  }
  require_finite(imu.gyr, "the gyroscope", "remove or repair the sample", "gyr_");
  require_finite(imu.acc, "the accelerometer", "remove or repair the sample", "acc_");
  if (imu.has_mag() && magnetometer != MagnetometerUse::kNone) {
    require_finite(imu.mag, "the magnetometer",
                   "remove or repair the sample, or leave the magnetometer out "
                   "(OrientationOptions::magnetometer = none)",
                   "mag_");
  }
  require_increasing(rec.t_s, "the sample times", "sort the file by time, or drop duplicates",
                     in_file(rec));
}

Prepared prepare(const Recording& rec, const ImuSamples& imu, const OrientationOptions& in) {
  Prepared p;
  p.options = in;
  if (in.magnetometer != MagnetometerUse::kNone) {
    std::string why;
    if (!usable_magnetometer(imu.mag, why)) {
      p.warnings.push_back(why +
                           ": running 6D (gyroscope + accelerometer); the heading is "
                           "relative to the start and drifts");
      p.options.magnetometer = MagnetometerUse::kNone;
    }
  }
  // The one saturation rule of io/timing.hpp (also what `mova info` reports).
  const io::ClippingLevels acc_level = io::clipping_levels(imu.acc, io::kMinAccRange_m_s2);
  const io::ClippingLevels gyr_level = io::clipping_levels(imu.gyr, io::kMinGyrRange_rad_s);
  p.acc_clipped = io::clipped_samples(imu.acc, acc_level);
  p.gyr_clipped = io::clipped_samples(imu.gyr, gyr_level);
  const auto n_acc = std::count(p.acc_clipped.begin(), p.acc_clipped.end(), true);
  const auto n_gyr = std::count(p.gyr_clipped.begin(), p.gyr_clipped.end(), true);
  if (n_acc > 0) {
    p.warnings.push_back("the accelerometer clips at " + fixed(acc_level.largest_magnitude(), 3) +
                         " m/s^2 on " + std::to_string(n_acc) +
                         " samples; they are left out of the accelerometer update");
  }
  if (n_gyr > 0) {
    const auto first =
        std::find(p.gyr_clipped.begin(), p.gyr_clipped.end(), true) - p.gyr_clipped.begin();
    p.warnings.push_back("the gyroscope clips at " + fixed(gyr_level.largest_magnitude(), 3) +
                         " rad/s on " + std::to_string(n_gyr) + " samples (first: sample " +
                         std::to_string(first) + ", t = " + fixed(rec.t_s(first), 3) +
                         " s): the orientation after it is unreliable; record with a larger "
                         "gyroscope range");
  }
  return p;
}

}  // namespace

Mat6 initial_covariance(const OrientationOptions& o, bool after_rest) {
  const bool heading_observed = o.magnetometer != MagnetometerUse::kNone;
  const double tilt_std = (after_rest ? 1.0 : 10.0) * kDeg;
  const double heading_std = (heading_observed ? (after_rest ? 5.0 : 20.0) : 0.1) * kDeg;
  const Eigen::Vector3d up = up_n(o.frame);
  const Eigen::Matrix3d vertical = up * up.transpose();
  Mat6 P = Mat6::Zero();
  P.topLeftCorner<3, 3>() = tilt_std * tilt_std * (Eigen::Matrix3d::Identity() - vertical) +
                            heading_std * heading_std * vertical;
  if (o.estimate_bias) {
    P.bottomRightCorner<3, 3>().diagonal().setConstant(o.bias_initial_std_rad_s *
                                                       o.bias_initial_std_rad_s);
  }
  return P;
}

namespace {

// Initial state: TRIAD on the initial rest, or on the first samples with a wide prior.
void initialise(const Recording& rec, const ImuSamples& imu, Prepared& p, OrientationInit& init,
                Mat6& P0) {
  const OrientationOptions& o = p.options;
  const Eigen::Index n = rec.size();
  const bool use_mag = o.magnetometer != MagnetometerUse::kNone;
  Eigen::Index begin = 0, end = 0;
  const StationaryResult rest = detect_stationary(rec.t_s, imu.acc, imu.gyr, o.stationary);
  if (!rest.segments.empty() &&
      rest.segments.front().begin_s - rec.t_s(0) <= o.init_rest_max_start_s) {
    init.rest = rest.segments.front();
    begin = init.rest->begin;
    end = init.rest->end;
  } else {
    end = 1;
    while (end < n && rec.t_s(end) - rec.t_s(0) < o.init_fallback_window_s) ++end;
    p.warnings.push_back(
        "no rest within " + fixed(o.init_rest_max_start_s, 1) +
        " s of the start: the initial orientation comes from the first " + std::to_string(end) +
        " samples and may be off by several degrees until the filter converges; for an exact "
        "start keep the sensor still for 1-2 s before moving");
  }
  const Eigen::Index count = end - begin;
  const Eigen::Vector3d acc_mean = imu.acc.middleRows(begin, count).colwise().mean().transpose();
  if (acc_mean.norm() < 0.5 * o.gravity_m_s2) {
    throw InputError(
        "the accelerometer reads " + fixed(acc_mean.norm(), 3) +
            " m/s^2 at the start, far from |g| = " + fixed(o.gravity_m_s2, 3) +
            ": the vertical cannot be found",
        {rec.provenance.source, std::nullopt, std::nullopt, "acc", begin},
        "check the accelerometer unit (ReadOptions::acc_unit) and that the sensor is not in "
        "free fall at the start");
  }
  // The field: the mean of the non-zero samples (a magnetometer that starts late reads 0).
  Eigen::Vector3d mag_mean = Eigen::Vector3d::Zero();
  if (use_mag) {
    Eigen::Index used = 0;
    for (Eigen::Index k = begin; k < end; ++k) {
      if (imu.mag.row(k).squaredNorm() == 0.0) continue;
      mag_mean += imu.mag.row(k).transpose();
      ++used;
    }
    if (used > 0) mag_mean /= static_cast<double>(used);
    const Eigen::Vector3d up_s = acc_mean.normalized();
    const double horizontal = (mag_mean - mag_mean.dot(up_s) * up_s).norm();
    if (used == 0 || horizontal < 0.05 * mag_mean.norm()) {
      p.warnings.push_back(std::string(used == 0 ? "the magnetometer reads zero"
                                                 : "the magnetic field is vertical") +
                           " during the initial samples: no north to start from; running 6D "
                           "(the heading is relative to the start)");
      p.options.magnetometer = MagnetometerUse::kNone;
    }
  }
  const bool triad_mag = p.options.magnetometer != MagnetometerUse::kNone;
  const Eigen::Quaterniond q0 = triad(acc_mean, triad_mag ? &mag_mean : nullptr, o.frame);
  init.q_ns = to_wxyz(q0);

  P0 = initial_covariance(p.options, init.rest.has_value());
  if (init.rest) {
    // The gyroscope bias (3.30): the rest mean, whether or not the filter refines it.
    const Samples3 g = imu.gyr.middleRows(begin, count);
    init.gyr_bias = g.colwise().mean().transpose();
    if (o.estimate_bias) {
      const Eigen::RowVector3d var =
          (g.rowwise() - init.gyr_bias.transpose()).array().square().colwise().sum() /
          static_cast<double>(std::max<Eigen::Index>(count - 1, 1));
      for (int a = 0; a < 3; ++a) {
        P0(3 + a, 3 + a) = var(a) / static_cast<double>(count) + 1e-3 * 1e-3;
      }
    }
  }

  if (triad_mag) {
    MagneticReference& ref = init.mag_ref;
    ref.field_n = rotate<double>(q0, mag_mean);
    ref.norm_uT = ref.field_n.norm();
    ref.dip_rad = std::asin(std::clamp(-ref.field_n.dot(up_n(o.frame)) / ref.norm_uT, -1.0, 1.0));
    if (std::abs(ref.dip_rad) > 85.0 * kDeg) {
      p.warnings.push_back("the magnetic field is nearly vertical (dip " +
                           fixed(ref.dip_rad / kDeg, 1) +
                           " deg): heading from the magnetometer is unreliable");
    }
  }
}

// RTS smoother over the error state (docs/orientation.md): x_k|N = x_k|k ⊕ C_k (x_k+1|N ⊖ x_k+1|k).
void smooth(const OrientationOptions& o, const Samples3& gyr, const Eigen::VectorXd& dt,
            const std::vector<Packed6>& P_f, OrientationResult& r) {
  const Eigen::Index n = r.q_ns.rows();
  Mat6 P_s = unpack(P_f.back());
  Eigen::Quaterniond q_next = from_wxyz<double>(r.q_ns.row(n - 1).transpose());
  Eigen::Vector3d b_next = r.gyr_bias.row(n - 1).transpose();
  for (Eigen::Index k = n - 2; k >= 0; --k) {
    const Mat6 P_k = unpack(P_f[static_cast<std::size_t>(k)]);
    const Eigen::Vector3d b_k = r.gyr_bias.row(k).transpose();
    Eigen::Quaterniond q_pred = from_wxyz<double>(r.q_ns.row(k).transpose());
    const Eigen::Quaterniond q_k = q_pred;
    Mat6 P_pred = P_k;
    const Eigen::Vector3d rate =
        o.gyr_midpoint ? Eigen::Vector3d(0.5 * (gyr.row(k) + gyr.row(k + 1)).transpose())
                       : Eigen::Vector3d(gyr.row(k + 1).transpose());
    OrientationEkf<double>::predict(o, rate, dt(k + 1), q_pred, b_k, P_pred);
    Mat6 F = Mat6::Identity();
    F.topRightCorner<3, 3>() = -dt(k + 1) * rotation_matrix(q_pred);
    Eigen::Matrix<double, 6, 1> delta;
    delta.head<3>() = 2.0 * log_q<double>(quat_mul(q_next, conjugate(q_pred)));
    delta.tail<3>() = b_next - b_k;
    // C = P_k Fᵀ P_pred⁻¹, from the solve P_pred Cᵀ = F P_k (both symmetric). Without bias
    // states the bias blocks are zero and only the orientation block is solved.
    Mat6 C = Mat6::Zero();
    if (o.estimate_bias) {
      C = P_pred.ldlt().solve(F * P_k).transpose();
    } else {
      C.topLeftCorner<3, 3>() =
          P_pred.topLeftCorner<3, 3>().ldlt().solve(P_k.topLeftCorner<3, 3>()).transpose();
    }
    const Eigen::Matrix<double, 6, 1> dx = C * delta;
    const Eigen::Quaterniond q_s = normalize(quat_mul(exp_q<double>(dx.head<3>() / 2.0), q_k));
    const Eigen::Vector3d b_s = b_k + dx.tail<3>();
    P_s = P_k + C * (P_s - P_pred) * C.transpose();
    r.q_ns.row(k) = to_wxyz(q_s).transpose();
    r.gyr_bias.row(k) = b_s.transpose();
    for (int a = 0; a < 3; ++a) r.orientation_std_rad(k, a) = std::sqrt(std::max(P_s(a, a), 0.0));
    q_next = q_s;
    b_next = b_s;
  }
  r.smoothed = true;
}

}  // namespace

std::size_t OrientationResult::count(OrientationFlag flag) const {
  return static_cast<std::size_t>(std::count_if(
      flags.begin(), flags.end(), [flag](std::uint8_t f) { return (f & flag) != 0; }));
}

std::string OrientationResult::brief_report() const {
  std::ostringstream s;
  const std::size_t n = flags.size();
  auto percent = [n](std::size_t c) {
    return fixed(100.0 * static_cast<double>(c) / static_cast<double>(std::max<std::size_t>(n, 1)),
                 1) +
           " %";
  };
  s << "orientation: " << n << " samples, frame " << to_string(options.frame) << ", magnetometer "
    << to_string(options.magnetometer) << (smoothed ? ", RTS-smoothed" : ", online") << "\n";
  if (init.rest) {
    s << "initialised on the rest " << fixed(init.rest->begin_s, 2) << "-"
      << fixed(init.rest->end_s, 2) << " s\n";
  } else {
    s << "initialised on the first samples (no initial rest)\n";
  }
  s << "accelerometer updates " << percent(count(kAccUsed)) << ", rest " << percent(count(kAtRest));
  if (options.magnetometer == MagnetometerUse::kHeading ||
      options.magnetometer == MagnetometerUse::kVector) {
    s << ", magnetometer updates " << percent(count(kMagUsed)) << " (disturbed "
      << percent(count(kMagDisturbed)) << ")";
  }
  s << "\n";
  if (gyr_bias.rows() > 0) {
    const Eigen::Vector3d b = gyr_bias.row(gyr_bias.rows() - 1).transpose();
    s << "gyroscope bias at the end [rad/s]: " << fixed(b(0), 5) << " " << fixed(b(1), 5) << " "
      << fixed(b(2), 5) << "\n";
  }
  for (const std::string& w : warnings) s << "warning: " << w << "\n";
  return s.str();
}

namespace {

// The filter over one contiguous stretch of samples (no time gap).
OrientationResult estimate_contiguous(const Recording& rec, const OrientationOptions& options,
                                      std::size_t imu_index) {
  const ImuSamples& imu = rec.imu(imu_index);
  check_input(rec, imu, options.magnetometer);
  Prepared p = prepare(rec, imu, options);
  const OrientationOptions& o = p.options;
  const Eigen::Index n = rec.size();

  OrientationResult r;
  r.t_s = rec.t_s;
  r.q_ns.resize(n, 4);
  r.gyr_bias.resize(n, 3);
  r.orientation_std_rad.resize(n, 3);
  r.flags.assign(static_cast<std::size_t>(n), 0);
  Mat6 P0;
  initialise(rec, imu, p, r.init, P0);

  OrientationEkf<double> ekf(o);
  ekf.initialize(from_wxyz<double>(r.init.q_ns), r.init.gyr_bias, P0, r.init.mag_ref);
  ekf.reset_filters(imu.acc.row(0).transpose());
  const bool with_mag = imu.has_mag() && (o.magnetometer == MagnetometerUse::kHeading ||
                                          o.magnetometer == MagnetometerUse::kVector);
  std::vector<Packed6> P_f;
  if (o.smooth) P_f.resize(static_cast<std::size_t>(n));
  Eigen::VectorXd dt = Eigen::VectorXd::Zero(n);
  const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(std::nan(""));
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (k > 0) dt(k) = rec.t_s(k) - rec.t_s(k - 1);
    const Eigen::Vector3d gyr = imu.gyr.row(k).transpose();
    const Eigen::Vector3d acc =
        p.acc_clipped[ku] ? nan3 : Eigen::Vector3d(imu.acc.row(k).transpose());
    if (with_mag) {
      ekf.update(gyr, acc, imu.mag.row(k).transpose(), dt(k));
    } else {
      ekf.update(gyr, acc, dt(k));
    }
    const EkfUpdateInfo& info = ekf.last();
    std::uint8_t f = 0;
    if (info.acc_used) f |= kAccUsed;
    if (info.mag_used) f |= kMagUsed;
    if (info.mag_disturbed) f |= kMagDisturbed;
    if (info.at_rest) f |= kAtRest;
    if (p.acc_clipped[ku]) f |= kAccSaturated;
    if (p.gyr_clipped[ku]) f |= kGyrSaturated;
    r.flags[ku] = f;
    r.q_ns.row(k) = to_wxyz(ekf.q_ns()).transpose();
    r.gyr_bias.row(k) = ekf.gyr_bias().transpose();
    r.orientation_std_rad.row(k) =
        ekf.covariance().diagonal().head<3>().cwiseMax(0.0).cwiseSqrt().transpose();
    if (o.smooth) P_f[ku] = pack(ekf.covariance());
  }
  if (o.smooth) smooth(o, imu.gyr, dt, P_f, r);

  if (o.initial_pose == InitialPose::kIdentity) {
    // R(1) = I (Paper IV): express every orientation relative to the first one.
    const Eigen::Quaterniond q0_inv = conjugate(from_wxyz<double>(r.q_ns.row(0).transpose()));
    for (Eigen::Index k = 0; k < n; ++k) {
      r.q_ns.row(k) =
          to_wxyz(quat_mul(q0_inv, from_wxyz<double>(r.q_ns.row(k).transpose()))).transpose();
    }
  }
  const double acc_share = static_cast<double>(r.count(kAccUsed)) / static_cast<double>(n);
  if (acc_share < 0.2) {
    // A gyroscope in a wrong unit turns the prediction away from gravity, so the gate rejects
    // a sound accelerometer: blame the gyroscope when its unit check says so.
    const auto gyr_unit = gyroscope_unit_warning(check_gyroscope_unit(rec, {}, imu_index));
    p.warnings.push_back("the accelerometer passed the gate on only " + fixed(100 * acc_share, 1) +
                         " % of the samples: the inclination rests on the gyroscope; " +
                         (gyr_unit ? "the likely cause: " + gyr_unit->message
                                   : std::string("check ReadOptions::acc_unit and "
                                                 "OrientationOptions::gravity_m_s2")));
  }
  if (with_mag) {
    const double disturbed = static_cast<double>(r.count(kMagDisturbed)) / static_cast<double>(n);
    if (disturbed > 0.5) {
      p.warnings.push_back("the magnetic field disagreed with the initial reference on " +
                           fixed(100 * disturbed, 1) +
                           " % of the samples: the heading rests on the gyroscope there");
    }
  }
  r.options = o;
  r.warnings = std::move(p.warnings);
  r.segments = {io::SampleSpan{0, n}};
  return r;
}

}  // namespace

OrientationResult estimate_orientation(const Recording& rec, const OrientationOptions& options,
                                       std::size_t imu_index) {
  options.validate();
  check_input(rec, rec.imu(imu_index), options.magnetometer);
  std::vector<io::SampleSpan> segments;
  for (const io::SampleSpan& span : io::contiguous_segments(rec)) {
    // A gap short enough to integrate across joins the segment before it.
    if (!segments.empty() &&
        rec.t_s(span.begin) - rec.t_s(span.begin - 1) <= options.restart_after_gap_s) {
      segments.back().end = span.end;
    } else {
      segments.push_back(span);
    }
  }
  if (segments.size() == 1) return estimate_contiguous(rec, options, imu_index);
  // A gap: the filter restarts after it as it does at the start (initial rest or fallback
  // window); nothing is predicted across the gap.
  OrientationResult r;
  const Eigen::Index n = rec.size();
  r.t_s = rec.t_s;
  r.q_ns.resize(n, 4);
  r.gyr_bias.resize(n, 3);
  r.orientation_std_rad.resize(n, 3);
  r.flags.assign(static_cast<std::size_t>(n), 0);
  Eigen::Index kept = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const io::SampleSpan span = segments[i];
    const std::string where = "segment " + std::to_string(i + 1) + " (" +
                              fixed(rec.t_s(span.begin), 3) + "–" +
                              fixed(rec.t_s(span.end - 1), 3) + " s)";
    if (span.size() < 2) {
      r.warnings.push_back(where + ": a single sample between two gaps, left out");
      continue;
    }
    OrientationResult part =
        estimate_contiguous(io::slice_samples(rec, span.begin, span.end), options, imu_index);
    if (i > 0) {
      r.warnings.push_back("the filter restarted after a gap of " +
                           fixed(rec.t_s(span.begin) - rec.t_s(span.begin - 1), 3) +
                           " s, at t = " + fixed(rec.t_s(span.begin), 3) + " s");
    }
    for (const std::string& w : part.warnings) r.warnings.push_back(where + ": " + w);
    if (r.segments.empty()) {
      r.init = part.init;
      r.options = part.options;
      r.smoothed = part.smoothed;
    }
    const Eigen::Index m = span.size();
    r.t_s.segment(kept, m) = part.t_s;
    r.q_ns.middleRows(kept, m) = part.q_ns;
    r.gyr_bias.middleRows(kept, m) = part.gyr_bias;
    r.orientation_std_rad.middleRows(kept, m) = part.orientation_std_rad;
    std::copy(part.flags.begin(), part.flags.end(), r.flags.begin() + kept);
    r.segments.push_back(io::SampleSpan{kept, kept + m});
    kept += m;
  }
  r.t_s.conservativeResize(kept);
  r.q_ns.conservativeResize(kept, 4);
  r.gyr_bias.conservativeResize(kept, 3);
  r.orientation_std_rad.conservativeResize(kept, 3);
  r.flags.resize(static_cast<std::size_t>(kept));
  return r;
}

OrientationErrors orientation_errors(const Quaternions& q_est, const Quaternions& q_ref,
                                     const std::vector<bool>& mask) {
  if (q_est.rows() != q_ref.rows() ||
      (!mask.empty() && mask.size() != static_cast<std::size_t>(q_est.rows()))) {
    throw InputError(
        "the estimate has " + std::to_string(q_est.rows()) + " rows, the reference " +
            std::to_string(q_ref.rows()) +
            (mask.empty() ? std::string() : " and the mask " + std::to_string(mask.size())),
        Location{}, "compare orientations of the same samples");
  }
  double total = 0.0, heading = 0.0, inclination = 0.0;
  std::size_t count = 0;
  for (Eigen::Index i = 0; i < q_est.rows(); ++i) {
    if (!mask.empty() && !mask[static_cast<std::size_t>(i)]) continue;
    if (!q_ref.row(i).allFinite()) continue;
    const Eigen::Quaterniond e = quat_mul(from_wxyz<double>(q_est.row(i).transpose()),
                                          conjugate(from_wxyz<double>(q_ref.row(i).transpose())));
    const double w = std::abs(e.w()), z = std::abs(e.z());
    // atan2 forms of BROAD's acos expressions: equal for unit q, accurate near zero error.
    const double t = 2.0 * std::atan2(e.vec().norm(), w);
    const double h = 2.0 * std::atan2(z, w);
    const double c = 2.0 * std::atan2(std::hypot(e.x(), e.y()), std::hypot(w, z));
    total += t * t;
    heading += h * h;
    inclination += c * c;
    ++count;
  }
  if (count == 0) {
    throw InputError("no sample to compare: the reference is NaN or masked everywhere", Location{},
                     "check the reference and the movement mask");
  }
  const auto rmse = [count](double s) { return std::sqrt(s / static_cast<double>(count)) / kDeg; };
  return {rmse(total), rmse(heading), rmse(inclination), count};
}

}  // namespace mova::orientation
