// Orientation estimation: the survey of the recording, initialisation, the forward EKF and the
// RTS smoother, fed block by block (OrientationStream); estimate_orientation feeds it one block.

#include "mova/orientation/estimate.hpp"

#include "mova/orientation/stream.hpp"

#include <sys/types.h>
#include <unistd.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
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

std::size_t OrientationResult::count(OrientationFlag flag) const {
  return flag_counts[static_cast<std::size_t>(std::countr_zero(static_cast<unsigned>(flag)))];
}

std::string OrientationResult::brief_report() const {
  std::ostringstream s;
  const auto n = static_cast<std::size_t>(row_count);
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
  if (row_count > 0) {
    const Eigen::Vector3d& b = final_gyr_bias;
    s << "gyroscope bias at the end [rad/s]: " << fixed(b(0), 5) << " " << fixed(b(1), 5) << " "
      << fixed(b(2), 5) << "\n";
  }
  for (const std::string& w : warnings) s << "warning: " << w << "\n";
  return s.str();
}

namespace {

Location in_source(const std::string& source) { return Location{source, {}, {}, {}, {}}; }

// The samples kept from the start of a segment to find its initial rest: at most this many,
// and at most this long (a longer rest is taken over its first part).
constexpr Eigen::Index kStartMaxSamples = Eigen::Index{1} << 18;
constexpr double kStartMaxSeconds = 600.0;
// The samples kept from the start of a segment for the gyroscope's unit check, when the
// accelerometer passed the gate too rarely (about 11 min at 100 Hz).
constexpr Eigen::Index kUnitCheckSamples = Eigen::Index{1} << 16;
// Eigen sums a column in an order that depends on the column's alignment: the accelerometer
// mean at the start is computed for each alignment a column of the segment can have, and the
// one of the segment's real layout is taken once its length is known (so that a block-fed
// result is the bit-for-bit result of the whole recording).
constexpr Eigen::Index kAlignDoubles = std::max<Eigen::Index>(2, EIGEN_MAX_ALIGN_BYTES / 8);

void require_known_sensors(const Recording& rec, const ImuSamples& imu) {
  if (!imu.has_gyr() || !imu.has_acc()) {
    throw InputError(
        std::string("orientation needs a gyroscope and an accelerometer; the "
                    "recording has no ") +
            (imu.has_gyr() ? "accelerometer" : "gyroscope"),
        in_source(rec.provenance.source),
        "name the columns (ReadOptions::rename, e.g. GyroX=gyr_x_rad_s) or record both");
  }
  if (imu.acc_unit == AccUnit::kCounts || imu.gyr_unit == GyrUnit::kCounts) {
    throw InputError("orientation needs acc in m/s^2 and gyr in rad/s, not raw counts",
                     in_source(rec.provenance.source),
                     "calibrate first (calibration::calibrate_accelerometer, Paper I) or state the "
                     "unit (ReadOptions::acc_unit, ReadOptions::gyr_unit)");
  }
}

// io::clipping_levels of one axis, from the samples one at a time: the extremes, the longest
// run of each, and the longest hold (run of two or more) of any other value.
struct AxisClipping {
  bool any = false;
  double hi = 0.0, lo = 0.0;
  double run_value = 0.0;
  Eigen::Index run = 0;
  Eigen::Index hi_run = 0, lo_run = 0, other_hold = 0;

  void close_run() {
    if (run_value == hi) hi_run = std::max(hi_run, run);
    if (run_value == lo) lo_run = std::max(lo_run, run);
    if (run_value != hi && run_value != lo && run > 1) other_hold = std::max(other_hold, run);
  }
  void add(double x) {
    if (!any) {
      any = true;
      hi = lo = run_value = x;
      run = 1;
      return;
    }
    if (x == run_value) {
      ++run;
      return;
    }
    close_run();
    // A value that stops being an extreme becomes "any other value".
    if (x > hi) {
      if (hi != lo && hi_run > 1) other_hold = std::max(other_hold, hi_run);
      hi_run = 0;
      hi = x;
    } else if (x < lo) {
      if (lo != hi && lo_run > 1) other_hold = std::max(other_hold, lo_run);
      lo_run = 0;
      lo = x;
    }
    run_value = x;
    run = 1;
  }
};

struct SensorClipping {
  std::array<AxisClipping, 3> axes;
  void add(const Eigen::Ref<const Eigen::RowVector3d>& row) {
    for (int a = 0; a < 3; ++a) axes[static_cast<std::size_t>(a)].add(row(a));
  }
  // The levels of io::clipping_levels(samples, min_range) with its default min_run.
  [[nodiscard]] io::ClippingLevels levels(double min_range) const {
    constexpr Eigen::Index kMinRun = 3;
    io::ClippingLevels levels;
    for (int a = 0; a < 3; ++a) {
      AxisClipping axis = axes[static_cast<std::size_t>(a)];
      if (!axis.any) continue;
      axis.close_run();
      if (axis.hi == axis.lo) continue;
      const Eigen::Index required = std::max(kMinRun, axis.other_hold + 1);
      if (axis.hi != 0.0 && std::abs(axis.hi) >= min_range && axis.hi_run >= required) {
        levels.upper(a) = axis.hi;
      }
      if (axis.lo != 0.0 && std::abs(axis.lo) >= min_range && axis.lo_run >= required) {
        levels.lower(a) = axis.lo;
      }
    }
    return levels;
  }
};

bool clipped(const Eigen::Ref<const Eigen::RowVector3d>& row, const io::ClippingLevels& levels) {
  return (row.transpose().array() >= levels.upper.array()).any() ||
         (row.transpose().array() <= levels.lower.array()).any();
}

// What the initialisation takes from the start of a segment (see initialise in the docs of
// estimate_orientation): the rest or the fallback window, and the means over it.
struct StartFacts {
  std::optional<StationarySegment> rest;
  Eigen::Index begin = 0, end = 0;  // rows of the segment used
  // Per layout, see kAlignDoubles.
  std::array<Eigen::Vector3d, kAlignDoubles> acc_mean = [] {
    std::array<Eigen::Vector3d, kAlignDoubles> zero;
    zero.fill(Eigen::Vector3d::Zero());
    return zero;
  }();
  Eigen::Vector3d mag_mean = Eigen::Vector3d::Zero();
  Eigen::Index mag_used = 0;
  Eigen::Vector3d gyr_mean = Eigen::Vector3d::Zero();
  Eigen::RowVector3d gyr_var = Eigen::RowVector3d::Zero();
};

// The survey of one contiguous segment.
struct SegmentSurvey {
  Eigen::Index begin = 0;  // first sample, in the recording
  Eigen::Index count = 0;
  double t_first = 0.0, t_last = 0.0, gap_before_s = 0.0;
  bool has_mag = false;
  Eigen::Vector3d mag_sum = Eigen::Vector3d::Zero();
  Eigen::Vector3d mag_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d mag_max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  SensorClipping acc_clip, gyr_clip;
  // The samples from the start until the initial rest is known (row-major, 3 per sample).
  std::vector<double> start_t, start_acc, start_gyr, start_mag;
  bool start_known = false;
  std::size_t next_check = 64;
  StartFacts start;
};

Samples3 rows_of(const std::vector<double>& v, std::size_t first, std::size_t count) {
  Samples3 m(static_cast<Eigen::Index>(count), 3);
  for (std::size_t k = 0; k < count; ++k) {
    for (int a = 0; a < 3; ++a) m(static_cast<Eigen::Index>(k), a) = v[3 * (first + k) + a];
  }
  return m;
}

// Finds the initial rest on the samples kept so far. Unless `forced` (the segment ended, or the
// most samples are kept), returns false while a later sample could still change it: while the
// first rest (within init_rest_max_start_s of the start) reaches the last kept samples, or too
// little is kept to see one. Rest detection is local (a centred window, runs merged across short
// gaps), so a rest that ends more than a window and a merge gap before the last kept sample is
// the rest of the whole segment.
bool decide_start(SegmentSurvey& s, const OrientationOptions& o, bool forced) {
  const auto n = static_cast<Eigen::Index>(s.start_t.size());
  if (n == 0) return true;
  const double span = s.start_t.back() - s.start_t.front();
  const double margin = o.stationary.window_s + o.stationary.max_gap_s + 0.1;
  if (!forced && (span < o.init_rest_max_start_s + o.stationary.min_duration_s + margin ||
                  span < o.init_fallback_window_s + margin)) {
    return false;
  }
  const Eigen::VectorXd t = Eigen::Map<const Eigen::VectorXd>(s.start_t.data(), n);
  StartFacts& f = s.start;
  f = StartFacts{};
  if (n >= 2) {
    const StationaryResult rest =
        detect_stationary(t, rows_of(s.start_acc, 0, s.start_t.size()),
                          rows_of(s.start_gyr, 0, s.start_t.size()), o.stationary);
    if (!rest.segments.empty() && rest.segments.front().begin_s - t(0) <= o.init_rest_max_start_s) {
      if (!forced && !(rest.segments.front().end_s < t(n - 1) - margin)) return false;
      f.rest = rest.segments.front();
    }
  }
  if (f.rest) {
    f.begin = f.rest->begin;
    f.end = f.rest->end;
  } else {
    f.end = 1;
    while (f.end < n && t(f.end) - t(0) < o.init_fallback_window_s) ++f.end;
  }
  const Eigen::Index count = f.end - f.begin;
  const auto first = static_cast<std::size_t>(f.begin);
  const auto used = static_cast<std::size_t>(count);
  // The mean of acc.middleRows(begin, count) of the segment, for each alignment of its columns.
  for (Eigen::Index layout = 0; layout < kAlignDoubles; ++layout) {
    const Eigen::Index offset = f.begin % kAlignDoubles;
    Eigen::Index rows = offset + count;
    while (rows % kAlignDoubles != layout) ++rows;
    Samples3 acc = Samples3::Zero(rows, 3);
    acc.middleRows(offset, count) = rows_of(s.start_acc, first, used);
    f.acc_mean[static_cast<std::size_t>(layout)] =
        acc.middleRows(offset, count).colwise().mean().transpose();
  }
  if (s.has_mag) {
    for (std::size_t k = first; k < first + used; ++k) {
      const Eigen::Vector3d m(s.start_mag[3 * k], s.start_mag[3 * k + 1], s.start_mag[3 * k + 2]);
      if (m.squaredNorm() == 0.0) continue;
      f.mag_mean += m;
      ++f.mag_used;
    }
    if (f.mag_used > 0) f.mag_mean /= static_cast<double>(f.mag_used);
  }
  if (f.rest) {
    // The gyroscope bias (3.30): the rest mean, and its spread for the prior.
    const Samples3 g = rows_of(s.start_gyr, first, used);
    f.gyr_mean = g.colwise().mean().transpose();
    f.gyr_var = (g.rowwise() - f.gyr_mean.transpose()).array().square().colwise().sum() /
                static_cast<double>(std::max<Eigen::Index>(count - 1, 1));
  }
  s.start_known = true;
  std::vector<double>().swap(s.start_t);
  std::vector<double>().swap(s.start_acc);
  std::vector<double>().swap(s.start_gyr);
  std::vector<double>().swap(s.start_mag);
  return true;
}

// How the filter runs over one segment, from its survey.
struct SegmentPlan {
  Eigen::Index begin = 0, end = 0;  // samples of the recording
  double t_first = 0.0, t_last = 0.0, gap_before_s = 0.0;
  bool left_out = false;  // a single sample between two gaps
  OrientationOptions options;
  OrientationInit init;
  Mat6 P0 = Mat6::Zero();
  io::ClippingLevels acc_level, gyr_level;
  std::vector<std::string> mag_warnings, init_warnings;
};

// initialise() of the in-memory filter, on the surveyed facts.
SegmentPlan plan_segment(const SegmentSurvey& s, const OrientationOptions& in,
                         const std::string& source) {
  SegmentPlan p;
  p.begin = s.begin;
  p.end = s.begin + s.count;
  p.t_first = s.t_first;
  p.t_last = s.t_last;
  p.gap_before_s = s.gap_before_s;
  p.left_out = s.count < 2;
  if (p.left_out) return p;
  p.options = in;
  if (in.magnetometer != MagnetometerUse::kNone) {
    std::string why;
    if (!s.has_mag) {
      why = "the recording has no magnetometer";
    } else {
      const Eigen::Vector3d mean = s.mag_sum / static_cast<double>(s.count);
      const double spread = std::max((s.mag_max - mean).maxCoeff(), (mean - s.mag_min).maxCoeff());
      if (mean.norm() == 0.0 && spread == 0.0) {
        why = "the magnetometer reads zero throughout";
      } else if (spread <= 1e-9 * std::max(1.0, mean.norm())) {
        why = "the magnetometer column is constant (a placeholder, not a measurement)";
      }
    }
    if (!why.empty()) {
      p.mag_warnings.push_back(why +
                               ": running 6D (gyroscope + accelerometer); the heading is "
                               "relative to the start and drifts");
      p.options.magnetometer = MagnetometerUse::kNone;
    }
  }
  // The one saturation rule of io/timing.hpp (also what `mova info` reports).
  p.acc_level = s.acc_clip.levels(io::kMinAccRange_m_s2);
  p.gyr_level = s.gyr_clip.levels(io::kMinGyrRange_rad_s);

  const OrientationOptions& o = p.options;
  const StartFacts& f = s.start;
  OrientationInit& init = p.init;
  init.rest = f.rest;
  if (!f.rest) {
    p.init_warnings.push_back(
        "no rest within " + fixed(o.init_rest_max_start_s, 1) +
        " s of the start: the initial orientation comes from the first " + std::to_string(f.end) +
        " samples and may be off by several degrees until the filter converges; for an exact "
        "start keep the sensor still for 1-2 s before moving");
  }
  const Eigen::Index count = f.end - f.begin;
  const Eigen::Vector3d acc_mean = f.acc_mean[static_cast<std::size_t>(s.count % kAlignDoubles)];
  if (acc_mean.norm() < 0.5 * o.gravity_m_s2) {
    throw InputError(
        "the accelerometer reads " + fixed(acc_mean.norm(), 3) +
            " m/s^2 at the start, far from |g| = " + fixed(o.gravity_m_s2, 3) +
            ": the vertical cannot be found",
        {source, std::nullopt, std::nullopt, "acc", f.begin},
        "check the accelerometer unit (ReadOptions::acc_unit) and that the sensor is not in "
        "free fall at the start");
  }
  // The field: the mean of the non-zero samples (a magnetometer that starts late reads 0).
  const Eigen::Vector3d& mag_mean = f.mag_mean;
  if (o.magnetometer != MagnetometerUse::kNone) {
    const Eigen::Vector3d up_s = acc_mean.normalized();
    const double horizontal = (mag_mean - mag_mean.dot(up_s) * up_s).norm();
    if (f.mag_used == 0 || horizontal < 0.05 * mag_mean.norm()) {
      p.init_warnings.push_back(std::string(f.mag_used == 0 ? "the magnetometer reads zero"
                                                            : "the magnetic field is vertical") +
                                " during the initial samples: no north to start from; running "
                                "6D (the heading is relative to the start)");
      p.options.magnetometer = MagnetometerUse::kNone;
    }
  }
  const bool triad_mag = p.options.magnetometer != MagnetometerUse::kNone;
  const Eigen::Quaterniond q0 = triad(acc_mean, triad_mag ? &mag_mean : nullptr, o.frame);
  init.q_ns = to_wxyz(q0);

  p.P0 = initial_covariance(p.options, init.rest.has_value());
  if (init.rest) {
    init.gyr_bias = f.gyr_mean;
    if (o.estimate_bias) {
      for (int a = 0; a < 3; ++a) {
        p.P0(3 + a, 3 + a) = f.gyr_var(a) / static_cast<double>(count) + 1e-3 * 1e-3;
      }
    }
  }
  if (triad_mag) {
    MagneticReference& ref = init.mag_ref;
    ref.field_n = rotate<double>(q0, mag_mean);
    ref.norm_uT = ref.field_n.norm();
    ref.dip_rad = std::asin(std::clamp(-ref.field_n.dot(up_n(o.frame)) / ref.norm_uT, -1.0, 1.0));
    if (std::abs(ref.dip_rad) > 85.0 * kDeg) {
      p.init_warnings.push_back("the magnetic field is nearly vertical (dip " +
                                fixed(ref.dip_rad / kDeg, 1) +
                                " deg): heading from the magnetometer is unreliable");
    }
  }
  return p;
}

// An unnamed temporary file of fixed-size records of doubles: appended in order, read back
// from any record (the smoother reads it from the end).
class RecordFile {
 public:
  RecordFile(const std::filesystem::path& folder, std::size_t doubles_per_record)
      : width_(doubles_per_record) {
    std::string name = (folder / "mova-orient-XXXXXX").string();
    fd_ = ::mkstemp(name.data());
    if (fd_ < 0) fail("cannot create a temporary file in " + folder.string());
    ::unlink(name.c_str());  // nameless: gone when closed, also when the process is killed
  }
  ~RecordFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  RecordFile(const RecordFile&) = delete;
  RecordFile& operator=(const RecordFile&) = delete;

  void append(const double* record) {
    pending_.insert(pending_.end(), record, record + width_);
    if (pending_.size() >= kPendingDoubles) flush();
  }
  void flush() {
    const char* bytes = reinterpret_cast<const char*>(pending_.data());
    std::size_t left = pending_.size() * sizeof(double);
    while (left > 0) {
      const ssize_t n = ::write(fd_, bytes, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail("cannot write the smoother's temporary file");
      bytes += n;
      left -= static_cast<std::size_t>(n);
    }
    records_ += pending_.size() / width_;
    pending_.clear();
  }
  [[nodiscard]] std::size_t records() const { return records_ + pending_.size() / width_; }
  // Records [first, first + count) into `out` (flushed before).
  void read(std::size_t first, std::size_t count, std::vector<double>& out) const {
    out.resize(count * width_);
    char* bytes = reinterpret_cast<char*>(out.data());
    std::size_t left = count * width_ * sizeof(double);
    auto offset = static_cast<off_t>(first * width_ * sizeof(double));
    while (left > 0) {
      const ssize_t n = ::pread(fd_, bytes, left, offset);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail("cannot read the smoother's temporary file");
      bytes += n;
      left -= static_cast<std::size_t>(n);
      offset += n;
    }
  }

 private:
  static constexpr std::size_t kPendingDoubles = std::size_t{1} << 17;
  [[noreturn]] static void fail(const std::string& what) {
    throw InputError(what + " (" + std::strerror(errno) + ")", Location{},
                     "free disk space where the smoother's temporary files go (OrientationStream's "
                     "scratch_folder: about 370 bytes per sample)");
  }
  int fd_ = -1;
  std::size_t width_;
  std::size_t records_ = 0;
  std::vector<double> pending_;
};

// Reads a RecordFile from its end, a chunk at a time.
class BackwardReader {
 public:
  BackwardReader(const RecordFile& file, std::size_t width, std::size_t end)
      : file_(file), width_(width), next_end_(end) {}
  // The record before the last one returned (from the end).
  const double* previous() {
    if (index_ == 0) {
      const std::size_t count = std::min(kChunk, next_end_);
      MOVA_ENSURE(count > 0, "BackwardReader read before the first record");
      file_.read(next_end_ - count, count, chunk_);
      next_end_ -= count;
      index_ = count;
    }
    --index_;
    return chunk_.data() + index_ * width_;
  }

 private:
  static constexpr std::size_t kChunk = 4096;
  const RecordFile& file_;
  std::size_t width_;
  std::size_t next_end_;
  std::size_t index_ = 0;
  std::vector<double> chunk_;
};

// Layout of a forward record and of a smoothed one.
constexpr std::size_t kForwardWidth = 34;  // t, q (4), bias (3), P packed (21), gyr (3), dt, flags
constexpr std::size_t kRowWidth = 12;      // t, q (4), bias (3), std (3), flags

struct SegmentCounts {
  Eigen::Index rows = 0;
  std::array<std::size_t, 8> flags{};
  Eigen::Index acc_clipped = 0, gyr_clipped = 0;
  Eigen::Index first_gyr_clipped = -1;
  double first_gyr_clipped_t = 0.0;
};

void count_flags(std::array<std::size_t, 8>& counts, std::uint8_t f) {
  for (std::size_t b = 0; b < 8; ++b) {
    if ((f >> b) & 1U) ++counts[b];
  }
}

std::size_t count_of(const std::array<std::size_t, 8>& counts, OrientationFlag flag) {
  return counts[static_cast<std::size_t>(std::countr_zero(static_cast<unsigned>(flag)))];
}

}  // namespace

struct OrientationStream::Impl {
  OrientationOptions options;
  std::size_t imu_index = 0;
  RowSink sink;
  std::filesystem::path scratch_folder;
  std::string source;

  // Survey.
  int pass = 0;              // survey passes ended
  bool surveying = false;    // inside a pass
  Eigen::Index samples = 0;  // of the recording (pass 1), seen in this pass
  double t_previous = 0.0;
  std::map<double, Eigen::Index> steps;                     // each distinct step, how often
  std::vector<std::pair<Eigen::Index, double>> candidates;  // steps > restart_after_gap_s
  std::optional<std::vector<Eigen::Index>> cuts;            // the segments' starts, once known
  std::size_t next_cut = 0;
  std::vector<SegmentSurvey> surveys;
  std::vector<SegmentPlan> plans;
  bool planned = false;

  // Filter.
  Eigen::Index filtered = 0;
  std::size_t segment = 0;  // plan of the sample being filtered
  std::optional<OrientationEkf<double>> ekf;
  bool with_mag = false;
  double t_filter_previous = 0.0;
  SegmentCounts counts;
  std::vector<SegmentCounts> segment_counts;  // one per plan, filled as each ends
  std::vector<std::vector<std::string>> post_warnings;
  Recording unit_check_layout;
  Eigen::Quaterniond q0_inv = Eigen::Quaterniond::Identity();
  // Rows waiting to go to the sink (row-major).
  std::vector<double> row_t, row_q, row_b, row_sd;
  std::vector<std::uint8_t> row_flags;
  // The first samples of the segment being filtered (row-major), for the gyroscope unit check.
  std::vector<double> check_t, check_acc, check_gyr, check_mag;
  Eigen::Vector3d last_bias = Eigen::Vector3d::Zero();
  std::unique_ptr<RecordFile> forward;

  void start_segment_survey(Eigen::Index begin, double t, double gap_before_s, bool has_mag) {
    if (!surveys.empty()) finish_segment_survey();
    SegmentSurvey s;
    s.begin = begin;
    s.t_first = t;
    s.gap_before_s = gap_before_s;
    s.has_mag = has_mag;
    surveys.push_back(std::move(s));
  }
  void finish_segment_survey() {
    SegmentSurvey& s = surveys.back();
    if (!s.start_known) decide_start(s, options, /*forced=*/true);
  }
  void survey(const Recording& block);
  bool end_survey();
  void filter(const Recording& block);
  void begin_segment(const SegmentPlan& plan, const Recording& block, Eigen::Index k);
  void end_segment();
  void emit_row(double t, const Eigen::Vector4d& q, const Eigen::Vector3d& b,
                const Eigen::Vector3d& sd, std::uint8_t f, bool segment_start);
  void flush_rows();
  void smooth_all();
  OrientationResult finish();
};

void OrientationStream::Impl::survey(const Recording& block) {
  if (planned) throw InternalError("OrientationStream::survey after the survey ended");
  if (!surveying) {
    surveying = true;
    samples = 0;
    surveys.clear();
    next_cut = 0;
  }
  if (block.size() == 0) return;
  const ImuSamples& imu = block.imu(imu_index);
  const bool first_pass = pass == 0;
  if (first_pass) {
    if (samples == 0) source = block.provenance.source;
    require_known_sensors(block, imu);
    require_finite(imu.gyr, "the gyroscope", "remove or repair the sample", "gyr_", samples);
    require_finite(imu.acc, "the accelerometer", "remove or repair the sample", "acc_", samples);
    if (imu.has_mag() && options.magnetometer != MagnetometerUse::kNone) {
      require_finite(imu.mag, "the magnetometer",
                     "remove or repair the sample, or leave the magnetometer out "
                     "(OrientationOptions::magnetometer = none)",
                     "mag_", samples);
    }
    require_increasing(block.t_s, "the sample times", "sort the file by time, or drop duplicates",
                       in_source(source));
    if (samples > 0 && !(block.t_s(0) > t_previous)) {
      throw InputError("the sample times do not increase from one block to the next (" +
                           fixed(block.t_s(0), 6) + " s after " + fixed(t_previous, 6) + " s)",
                       {source, std::nullopt, std::nullopt, "t_s", samples},
                       "sort the file by time, or drop duplicates");
    }
  }
  const bool has_mag = imu.has_mag();
  for (Eigen::Index k = 0; k < block.size(); ++k, ++samples) {
    const double t = block.t_s(k);
    if (samples == 0) {
      start_segment_survey(0, t, 0.0, has_mag);
    } else {
      const double dt = t - t_previous;
      bool cut = false;
      if (first_pass) {
        ++steps[dt];
        if (dt > options.restart_after_gap_s) {
          candidates.emplace_back(samples, dt);
          cut = true;
        }
      } else if (next_cut < cuts->size() && (*cuts)[next_cut] == samples) {
        ++next_cut;
        cut = true;
      }
      if (cut) start_segment_survey(samples, t, dt, has_mag);
    }
    t_previous = t;
    SegmentSurvey& s = surveys.back();
    ++s.count;
    s.t_last = t;
    if (has_mag) {
      const Eigen::Vector3d m = imu.mag.row(k).transpose();
      s.mag_sum += m;
      s.mag_min = s.mag_min.cwiseMin(m);
      s.mag_max = s.mag_max.cwiseMax(m);
    }
    s.acc_clip.add(imu.acc.row(k));
    s.gyr_clip.add(imu.gyr.row(k));
    if (!s.start_known) {
      s.start_t.push_back(t);
      for (int a = 0; a < 3; ++a) {
        s.start_acc.push_back(imu.acc(k, a));
        s.start_gyr.push_back(imu.gyr(k, a));
        s.start_mag.push_back(has_mag ? imu.mag(k, a) : 0.0);
      }
      const bool full = static_cast<Eigen::Index>(s.start_t.size()) >= kStartMaxSamples ||
                        t - s.t_first >= kStartMaxSeconds;
      if (full) {
        decide_start(s, options, /*forced=*/true);
      } else if (s.start_t.size() >= s.next_check) {
        if (!decide_start(s, options, /*forced=*/false)) s.next_check = 2 * s.start_t.size();
      }
    }
  }
}

bool OrientationStream::Impl::end_survey() {
  if (planned) throw InternalError("OrientationStream::end_survey after the survey ended");
  surveying = false;
  if (samples < 2) {
    throw InputError(
        "orientation needs at least 2 samples, the recording has " + std::to_string(samples),
        in_source(source), "record for longer");
  }
  finish_segment_survey();
  if (pass++ == 0) {
    // The median step (as io::contiguous_segments takes it), from the count of each step.
    const auto m = static_cast<std::size_t>(samples - 1);
    double lower = 0.0, upper = 0.0;
    std::size_t seen = 0;
    for (const auto& [dt, number] : steps) {
      const std::size_t next = seen + static_cast<std::size_t>(number);
      if (m % 2 == 0 && seen <= m / 2 - 1 && m / 2 - 1 < next) lower = dt;
      if (seen <= m / 2 && m / 2 < next) {
        upper = dt;
        break;
      }
      seen = next;
    }
    const double median = m % 2 == 1 ? upper : 0.5 * (lower + upper);
    std::map<double, Eigen::Index>().swap(steps);
    // A restart needs a gap (longer than gap_periods median steps) longer than
    // restart_after_gap_s: the first pass cut at every step longer than the latter.
    const double gap = io::TimingOptions{}.gap_periods * median;
    std::vector<Eigen::Index> real;
    for (const auto& [sample, dt] : candidates) {
      if (dt > gap) real.push_back(sample);
    }
    if (real.size() != candidates.size()) {
      cuts = std::move(real);
      return false;
    }
  }
  for (const SegmentSurvey& s : surveys) plans.push_back(plan_segment(s, options, source));
  std::vector<SegmentSurvey>().swap(surveys);
  planned = true;
  segment_counts.resize(plans.size());
  post_warnings.resize(plans.size());
  if (options.smooth) {
    forward = std::make_unique<RecordFile>(scratch_folder, kForwardWidth);
  }
  return true;
}

void OrientationStream::Impl::begin_segment(const SegmentPlan& plan, const Recording& block,
                                            Eigen::Index k) {
  const OrientationOptions& o = plan.options;
  const ImuSamples& imu = block.imu(imu_index);
  ekf.emplace(o);
  ekf->initialize(from_wxyz<double>(plan.init.q_ns), plan.init.gyr_bias, plan.P0,
                  plan.init.mag_ref);
  ekf->reset_filters(imu.acc.row(k).transpose());
  with_mag = imu.has_mag() && (o.magnetometer == MagnetometerUse::kHeading ||
                               o.magnetometer == MagnetometerUse::kVector);
  counts = SegmentCounts{};
  check_t.clear();
  check_acc.clear();
  check_gyr.clear();
  check_mag.clear();
  // The layout of the recording (units, provenance) for the unit check, without samples.
  unit_check_layout = io::slice_samples(block, 0, 0);
}

void OrientationStream::Impl::end_segment() {
  const auto n = static_cast<double>(counts.rows);
  std::vector<std::string>& w = post_warnings[segment];
  const double acc_share = static_cast<double>(count_of(counts.flags, kAccUsed)) / n;
  if (acc_share < 0.2) {
    // A gyroscope in a wrong unit turns the prediction away from gravity, so the gate rejects
    // a sound accelerometer: blame the gyroscope when its unit check (on the segment's first
    // samples) says so.
    Recording check = unit_check_layout;
    check.t_s = Eigen::Map<const Eigen::VectorXd>(check_t.data(),
                                                  static_cast<Eigen::Index>(check_t.size()));
    ImuSamples& imu = check.imu(imu_index);
    imu.acc = rows_of(check_acc, 0, check_t.size());
    imu.gyr = rows_of(check_gyr, 0, check_t.size());
    imu.mag = check_mag.empty() ? Samples3(0, 3) : rows_of(check_mag, 0, check_t.size());
    for (std::size_t i = 0; i < check.imus.size(); ++i) {
      if (i == imu_index) continue;
      check.imus[i].acc.resize(0, 3);
      check.imus[i].gyr.resize(0, 3);
      check.imus[i].mag.resize(0, 3);
    }
    check.extra.clear();
    const auto gyr_unit = gyroscope_unit_warning(check_gyroscope_unit(check, {}, imu_index));
    w.push_back("the accelerometer passed the gate on only " + fixed(100 * acc_share, 1) +
                " % of the samples: the inclination rests on the gyroscope; " +
                (gyr_unit ? "the likely cause: " + gyr_unit->message
                          : std::string("check ReadOptions::acc_unit and "
                                        "OrientationOptions::gravity_m_s2")));
  }
  if (with_mag) {
    const double disturbed = static_cast<double>(count_of(counts.flags, kMagDisturbed)) / n;
    if (disturbed > 0.5) {
      w.push_back("the magnetic field disagreed with the initial reference on " +
                  fixed(100 * disturbed, 1) +
                  " % of the samples: the heading rests on the gyroscope there");
    }
  }
  segment_counts[segment] = counts;
  ekf.reset();
}

void OrientationStream::Impl::emit_row(double t, const Eigen::Vector4d& q, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& sd, std::uint8_t f,
                                       bool segment_start) {
  Eigen::Vector4d q_out = q;
  if (options.initial_pose == InitialPose::kIdentity) {
    // R(1) = I (Paper IV): every orientation relative to the first one of its segment.
    if (segment_start) q0_inv = conjugate(from_wxyz<double>(q));
    q_out = to_wxyz(quat_mul(q0_inv, from_wxyz<double>(q)));
  }
  row_t.push_back(t);
  row_q.insert(row_q.end(), q_out.data(), q_out.data() + 4);
  row_b.insert(row_b.end(), b.data(), b.data() + 3);
  row_sd.insert(row_sd.end(), sd.data(), sd.data() + 3);
  row_flags.push_back(f);
  last_bias = b;
}

void OrientationStream::Impl::flush_rows() {
  const auto n = static_cast<Eigen::Index>(row_t.size());
  if (n == 0) return;
  using RowMajor4 = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;
  using RowMajor3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  OrientationRows rows;
  rows.t_s = Eigen::Map<const Eigen::VectorXd>(row_t.data(), n);
  rows.q_ns = Eigen::Map<const RowMajor4>(row_q.data(), n, 4);
  rows.gyr_bias = Eigen::Map<const RowMajor3>(row_b.data(), n, 3);
  rows.orientation_std_rad = Eigen::Map<const RowMajor3>(row_sd.data(), n, 3);
  rows.flags = row_flags;
  row_t.clear();
  row_q.clear();
  row_b.clear();
  row_sd.clear();
  row_flags.clear();
  sink(rows);
}

void OrientationStream::Impl::filter(const Recording& block) {
  if (!planned) throw InternalError("OrientationStream::filter before the survey ended");
  const ImuSamples& imu = block.imu(imu_index);
  const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(std::nan(""));
  for (Eigen::Index k = 0; k < block.size(); ++k, ++filtered) {
    while (segment < plans.size() && filtered >= plans[segment].end) ++segment;
    if (segment >= plans.size()) {
      throw InputError("the filter was given more samples than the survey saw", in_source(source),
                       "give OrientationStream::filter the blocks given to survey()");
    }
    const SegmentPlan& plan = plans[segment];
    if (plan.left_out) continue;
    const bool first = filtered == plan.begin;
    if (first) begin_segment(plan, block, k);
    const double t = block.t_s(k);
    const double dt = first ? 0.0 : t - t_filter_previous;
    t_filter_previous = t;
    if (static_cast<Eigen::Index>(check_t.size()) < kUnitCheckSamples) {
      check_t.push_back(t);
      for (int a = 0; a < 3; ++a) {
        check_acc.push_back(imu.acc(k, a));
        check_gyr.push_back(imu.gyr(k, a));
        if (imu.has_mag()) check_mag.push_back(imu.mag(k, a));
      }
    }
    const Eigen::Vector3d gyr = imu.gyr.row(k).transpose();
    const bool acc_clipped = clipped(imu.acc.row(k), plan.acc_level);
    const bool gyr_clipped = clipped(imu.gyr.row(k), plan.gyr_level);
    const Eigen::Vector3d acc = acc_clipped ? nan3 : Eigen::Vector3d(imu.acc.row(k).transpose());
    if (with_mag) {
      ekf->update(gyr, acc, imu.mag.row(k).transpose(), dt);
    } else {
      ekf->update(gyr, acc, dt);
    }
    const EkfUpdateInfo& info = ekf->last();
    std::uint8_t f = 0;
    if (info.acc_used) f |= kAccUsed;
    if (info.mag_used) f |= kMagUsed;
    if (info.mag_disturbed) f |= kMagDisturbed;
    if (info.at_rest) f |= kAtRest;
    if (acc_clipped) f |= kAccSaturated;
    if (gyr_clipped) f |= kGyrSaturated;
    count_flags(counts.flags, f);
    if (acc_clipped) ++counts.acc_clipped;
    if (gyr_clipped && counts.gyr_clipped++ == 0) {
      counts.first_gyr_clipped = counts.rows;
      counts.first_gyr_clipped_t = t;
    }
    ++counts.rows;
    const Eigen::Vector4d q = to_wxyz(ekf->q_ns());
    const Eigen::Vector3d b = ekf->gyr_bias();
    if (options.smooth) {
      std::array<double, kForwardWidth> record{};
      record[0] = t;
      for (int i = 0; i < 4; ++i) record[1 + static_cast<std::size_t>(i)] = q(i);
      for (int i = 0; i < 3; ++i) record[5 + static_cast<std::size_t>(i)] = b(i);
      const Packed6 P = pack(ekf->covariance());
      for (int i = 0; i < 21; ++i) record[8 + static_cast<std::size_t>(i)] = P(i);
      for (int i = 0; i < 3; ++i) record[29 + static_cast<std::size_t>(i)] = gyr(i);
      record[32] = dt;
      record[33] = f;
      forward->append(record.data());
    } else {
      const Eigen::Vector3d sd = ekf->covariance().diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
      emit_row(t, q, b, sd, f, first);
    }
    if (filtered == plan.end - 1) end_segment();
  }
  flush_rows();
}

// The RTS smoother over the error state (docs/orientation.md), x_k|N = x_k|k ⊕ C_k (x_k+1|N ⊖
// x_k+1|k), segment by segment from the last sample back; the smoothed rows go to `backward`
// in reverse order.
void OrientationStream::Impl::smooth_all() {
  forward->flush();
  RecordFile backward(scratch_folder, kRowWidth);
  BackwardReader in(*forward, kForwardWidth, forward->records());
  std::array<double, kRowWidth> out{};
  for (std::size_t s = plans.size(); s-- > 0;) {
    if (plans[s].left_out) continue;
    const OrientationOptions& o = plans[s].options;
    const Eigen::Index n = segment_counts[s].rows;
    const double* last = in.previous();
    auto packed = [](const double* r) { return Eigen::Map<const Packed6>(r + 8); };
    Mat6 P_s = unpack(packed(last));
    Eigen::Quaterniond q_next = from_wxyz<double>(Eigen::Map<const Eigen::Vector4d>(last + 1));
    Eigen::Vector3d b_next = Eigen::Map<const Eigen::Vector3d>(last + 5);
    // The record after k (gyr and dt of sample k + 1).
    std::array<double, kForwardWidth> after{};
    std::copy(last, last + kForwardWidth, after.begin());
    auto write = [&](const double* r, const Eigen::Vector4d& q, const Eigen::Vector3d& b,
                     const Eigen::Vector3d& sd) {
      out[0] = r[0];
      for (int i = 0; i < 4; ++i) out[1 + static_cast<std::size_t>(i)] = q(i);
      for (int i = 0; i < 3; ++i) out[5 + static_cast<std::size_t>(i)] = b(i);
      for (int i = 0; i < 3; ++i) out[8 + static_cast<std::size_t>(i)] = sd(i);
      out[11] = r[33];
      backward.append(out.data());
    };
    {
      const Mat6 P_last = unpack(packed(last));
      write(last, Eigen::Map<const Eigen::Vector4d>(last + 1), b_next,
            P_last.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt());
    }
    for (Eigen::Index k = n - 2; k >= 0; --k) {
      const double* r = in.previous();
      const Mat6 P_k = unpack(packed(r));
      const Eigen::Vector3d b_k = Eigen::Map<const Eigen::Vector3d>(r + 5);
      Eigen::Quaterniond q_pred = from_wxyz<double>(Eigen::Map<const Eigen::Vector4d>(r + 1));
      const Eigen::Quaterniond q_k = q_pred;
      Mat6 P_pred = P_k;
      const Eigen::Vector3d gyr_k = Eigen::Map<const Eigen::Vector3d>(r + 29);
      const Eigen::Vector3d gyr_next = Eigen::Map<const Eigen::Vector3d>(after.data() + 29);
      const double dt_next = after[32];
      const Eigen::Vector3d rate =
          o.gyr_midpoint
              ? Eigen::Vector3d(0.5 * (gyr_k.transpose() + gyr_next.transpose()).transpose())
              : gyr_next;
      OrientationEkf<double>::predict(o, rate, dt_next, q_pred, b_k, P_pred);
      Mat6 F = Mat6::Identity();
      F.topRightCorner<3, 3>() = -dt_next * rotation_matrix(q_pred);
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
      Eigen::Vector3d sd;
      for (int a = 0; a < 3; ++a) sd(a) = std::sqrt(std::max(P_s(a, a), 0.0));
      write(r, to_wxyz(q_s), b_s, sd);
      q_next = q_s;
      b_next = b_s;
      std::copy(r, r + kForwardWidth, after.begin());
    }
  }
  forward.reset();
  backward.flush();
  // The smoothed rows in time order: the backward file read from its end.
  BackwardReader rows_in(backward, kRowWidth, backward.records());
  constexpr Eigen::Index kRowsPerBlock = Eigen::Index{1} << 16;
  for (std::size_t s = 0; s < plans.size(); ++s) {
    if (plans[s].left_out) continue;
    for (Eigen::Index k = 0; k < segment_counts[s].rows; ++k) {
      const double* r = rows_in.previous();
      emit_row(r[0], Eigen::Map<const Eigen::Vector4d>(r + 1),
               Eigen::Map<const Eigen::Vector3d>(r + 5), Eigen::Map<const Eigen::Vector3d>(r + 8),
               static_cast<std::uint8_t>(r[11]), k == 0);
      if (static_cast<Eigen::Index>(row_t.size()) == kRowsPerBlock) flush_rows();
    }
  }
  flush_rows();
}

OrientationResult OrientationStream::Impl::finish() {
  if (!planned) throw InternalError("OrientationStream::finish before the survey ended");
  if (filtered != plans.back().end) {
    throw InputError("the filter was given " + std::to_string(filtered) + " samples, the survey " +
                         std::to_string(plans.back().end),
                     in_source(source),
                     "give OrientationStream::filter the blocks given to survey()");
  }
  if (options.smooth) smooth_all();
  OrientationResult r;
  const bool several = plans.size() > 1;
  Eigen::Index kept = 0;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const SegmentPlan& plan = plans[i];
    const std::string where = "segment " + std::to_string(i + 1) + " (" + fixed(plan.t_first, 3) +
                              "–" + fixed(plan.t_last, 3) + " s)";
    const std::string prefix = several ? where + ": " : std::string();
    if (plan.left_out) {
      r.warnings.push_back(where + ": a single sample between two gaps, left out");
      continue;
    }
    if (i > 0) {
      r.warnings.push_back("the filter restarted after a gap of " + fixed(plan.gap_before_s, 3) +
                           " s, at t = " + fixed(plan.t_first, 3) + " s");
    }
    const SegmentCounts& c = segment_counts[i];
    std::vector<std::string> w = plan.mag_warnings;
    if (c.acc_clipped > 0) {
      w.push_back("the accelerometer clips at " + fixed(plan.acc_level.largest_magnitude(), 3) +
                  " m/s^2 on " + std::to_string(c.acc_clipped) +
                  " samples; they are left out of the accelerometer update");
    }
    if (c.gyr_clipped > 0) {
      w.push_back("the gyroscope clips at " + fixed(plan.gyr_level.largest_magnitude(), 3) +
                  " rad/s on " + std::to_string(c.gyr_clipped) + " samples (first: sample " +
                  std::to_string(c.first_gyr_clipped) + ", t = " + fixed(c.first_gyr_clipped_t, 3) +
                  " s): the orientation after it is unreliable; record with a larger "
                  "gyroscope range");
    }
    w.insert(w.end(), plan.init_warnings.begin(), plan.init_warnings.end());
    w.insert(w.end(), post_warnings[i].begin(), post_warnings[i].end());
    for (const std::string& text : w) r.warnings.push_back(prefix + text);
    if (r.segments.empty()) {
      r.init = plan.init;
      r.options = plan.options;
      r.smoothed = plan.options.smooth;
    }
    r.segments.push_back(io::SampleSpan{kept, kept + c.rows});
    r.segment_times_s.push_back({plan.t_first, plan.t_last});
    for (std::size_t b = 0; b < 8; ++b) r.flag_counts[b] += c.flags[b];
    kept += c.rows;
  }
  r.row_count = kept;
  r.final_gyr_bias = last_bias;
  return r;
}

OrientationStream::OrientationStream(const OrientationOptions& options, std::size_t imu_index,
                                     RowSink sink, std::filesystem::path scratch_folder)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = options;
  impl_->imu_index = imu_index;
  impl_->sink = std::move(sink);
  impl_->scratch_folder =
      scratch_folder.empty() ? std::filesystem::temp_directory_path() : std::move(scratch_folder);
}

OrientationStream::~OrientationStream() = default;

void OrientationStream::survey(const Recording& block) { impl_->survey(block); }
bool OrientationStream::end_survey() { return impl_->end_survey(); }
void OrientationStream::filter(const Recording& block) { impl_->filter(block); }
OrientationResult OrientationStream::finish() { return impl_->finish(); }

OrientationResult estimate_orientation(const Recording& rec, const OrientationOptions& options,
                                       std::size_t imu_index) {
  std::vector<OrientationRows> parts;
  OrientationStream stream(options, imu_index,
                           [&parts](const OrientationRows& rows) { parts.push_back(rows); });
  (void)rec.imu(imu_index);
  do {
    stream.survey(rec);
  } while (!stream.end_survey());
  stream.filter(rec);
  OrientationResult r = stream.finish();
  const Eigen::Index n = r.row_count;
  r.t_s.resize(n);
  r.q_ns.resize(n, 4);
  r.gyr_bias.resize(n, 3);
  r.orientation_std_rad.resize(n, 3);
  r.flags.reserve(static_cast<std::size_t>(n));
  Eigen::Index at = 0;
  for (const OrientationRows& part : parts) {
    const Eigen::Index m = part.size();
    r.t_s.segment(at, m) = part.t_s;
    r.q_ns.middleRows(at, m) = part.q_ns;
    r.gyr_bias.middleRows(at, m) = part.gyr_bias;
    r.orientation_std_rad.middleRows(at, m) = part.orientation_std_rad;
    r.flags.insert(r.flags.end(), part.flags.begin(), part.flags.end());
    at += m;
  }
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
