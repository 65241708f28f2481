#include "mova/core/plausibility.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>

#include "mova/core/error.hpp"
#include "mova/core/statistics.hpp"
#include "option_checks.hpp"

namespace mova {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

std::string fmt(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kDegPerRad;
}

// Centred moving mean of each column, the window truncated at the ends; O(N).
Samples3 moving_mean(const Samples3& x, Eigen::Index half) {
  const Eigen::Index n = x.rows();
  std::vector<Eigen::Vector3d> sum(static_cast<std::size_t>(n) + 1, Eigen::Vector3d::Zero());
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    sum[ku + 1] = sum[ku] + x.row(k).transpose();
  }
  Samples3 out(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto lo = static_cast<std::size_t>(std::max<Eigen::Index>(0, k - half));
    const auto hi = static_cast<std::size_t>(std::min(n, k + half + 1));
    out.row(k) = ((sum[hi] - sum[lo]) / static_cast<double>(hi - lo)).transpose();
  }
  return out;
}

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The accelerometer scaled so that its median norm is |g|: rest detection thresholds are in
// m/s², and an accelerometer in a wrong unit (×9.81 or ÷9.81) must not hide its rests.
Samples3 normalised_acc(const Samples3& acc, double gravity_m_s2) {
  std::vector<double> norms(static_cast<std::size_t>(acc.rows()));
  for (Eigen::Index k = 0; k < acc.rows(); ++k)
    norms[static_cast<std::size_t>(k)] = acc.row(k).norm();
  const double m = median(std::move(norms));
  return m > 0.0 ? Samples3(acc * (gravity_m_s2 / m)) : acc;
}

bool checkable(const ImuSamples& imu) {
  return imu.has_acc() && imu.has_gyr() && imu.acc_unit == AccUnit::kMetersPerSecond2 &&
         imu.gyr_unit == GyrUnit::kRadPerSecond && imu.acc.allFinite() && imu.gyr.allFinite();
}

struct Interval {
  Eigen::Index i = 0, j = 0;  // quiet instants, i < j
  double turn_deg = 0.0;      // the larger turn of the gravity and field directions from i to j
  bool field = false;         // the field direction is usable at i and j
  // Gyroscope rotation vectors [rad] (trapezoidal rates, bias removed) summed over blocks of
  // ~10 ms: within a block the axis hardly moves, so summing them costs no accuracy that
  // matters here and makes each trial scale ~3x cheaper at 300 Hz.
  std::vector<Eigen::Vector3d> steps;
};

constexpr double kBlockS = 0.01;

void integrate_blocks(const Eigen::VectorXd& t, const Samples3& gyr, const Eigen::Vector3d& bias,
                      Interval& iv) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double span = 0.0;
  for (Eigen::Index k = iv.i + 1; k <= iv.j; ++k) {
    const double dt = t(k) - t(k - 1);
    sum += dt * (0.5 * (gyr.row(k - 1) + gyr.row(k)).transpose() - bias);
    span += dt;
    if (span >= kBlockS || k == iv.j) {
      iv.steps.push_back(sum);
      sum.setZero();
      span = 0.0;
    }
  }
}

// Mean misfit angle [deg] between the gravity (and field) directions at the ends of each
// interval and those predicted by the gyroscope scaled by `scale`: per interval the larger of
// the two, as its turn is the larger of the two turns (a turn about the vertical misses the
// field by as much as it turned, and gravity not at all).
double mean_misfit_deg(const Samples3& up, const Samples3& north,
                       const std::vector<Interval>& intervals, double scale) {
  double sum = 0.0;
  for (const Interval& iv : intervals) {
    Eigen::Quaterniond q_ik = Eigen::Quaterniond::Identity();  // frame k → frame i
    for (const Eigen::Vector3d& step : iv.steps) {
      const double angle = scale * step.norm();
      if (angle > 0.0) {
        q_ik = q_ik * Eigen::Quaterniond(Eigen::AngleAxisd(angle, step.normalized()));
      }
    }
    const Eigen::Quaterniond q_ki = q_ik.conjugate();
    double misfit =
        angle_deg(q_ki * Eigen::Vector3d(up.row(iv.i).transpose()), up.row(iv.j).transpose());
    if (iv.field) {
      misfit = std::max(misfit, angle_deg(q_ki * Eigen::Vector3d(north.row(iv.i).transpose()),
                                          north.row(iv.j).transpose()));
    }
    sum += misfit;
  }
  return sum / static_cast<double>(intervals.size());
}

// Unit field directions at the samples (rows of NaN where the field is not usable: no
// magnetometer, one with NaN, or an averaged norm off the median by more than the tolerance).
Samples3 field_directions(const ImuSamples& imu, Eigen::Index half, double norm_tolerance) {
  const Eigen::Index n = imu.acc.rows();
  Samples3 north = Samples3::Constant(n, 3, std::numeric_limits<double>::quiet_NaN());
  if (!imu.has_mag() || imu.mag.rows() != n || !imu.mag.allFinite()) return north;
  const Samples3 mean = moving_mean(imu.mag, half);
  std::vector<double> norms(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) norms[static_cast<std::size_t>(k)] = mean.row(k).norm();
  const double reference = median(norms);
  if (!(reference > 0.0)) return north;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double norm = mean.row(k).norm();
    if (std::abs(norm - reference) <= norm_tolerance * reference) north.row(k) = mean.row(k) / norm;
  }
  return north;
}

// The gyroscope mean over the longest stationary stretch that `still` accepts, or nullopt.
std::optional<Eigen::Vector3d> rest_bias(
    const Recording& rec, const ImuSamples& imu, const StationaryOptions& stationary,
    const std::function<bool(const StationarySegment&)>& still) {
  const StationaryResult rest = detect_stationary(rec.t_s, imu.acc, imu.gyr, stationary);
  const StationarySegment* longest = nullptr;
  for (const StationarySegment& s : rest.segments) {
    if ((longest == nullptr || s.count() > longest->count()) && still(s)) longest = &s;
  }
  if (longest == nullptr) return std::nullopt;
  return Eigen::Vector3d(imu.gyr.middleRows(longest->begin, longest->count()).colwise().mean());
}

std::string imu_label(const Recording& rec, std::size_t i) {
  return rec.imus.size() > 1 ? "IMU " + std::to_string(i + 1) + ": " : std::string();
}

std::optional<Warning> acc_norm_warning(const Recording& rec, std::size_t i,
                                        const PlausibilityOptions& o) {
  const ImuSamples& imu = rec.imus[i];
  if (!imu.has_acc() || imu.acc_unit != AccUnit::kMetersPerSecond2 || !imu.acc.allFinite()) {
    return std::nullopt;
  }
  // The accelerometer alone decides rest here: a gyroscope in a wrong unit must not hide it.
  const StationaryResult rest = detect_stationary(rec.t_s, normalised_acc(imu.acc, o.gravity_m_s2),
                                                  Samples3(0, 3), o.stationary);
  if (rest.segments.empty()) return std::nullopt;
  double sum = 0.0;
  Eigen::Index count = 0;
  for (const StationarySegment& s : rest.segments) {
    sum += imu.acc.middleRows(s.begin, s.count()).rowwise().norm().sum();
    count += s.count();
  }
  const double norm = sum / static_cast<double>(count);
  const double ratio = norm / o.gravity_m_s2;
  if (std::abs(ratio - 1.0) <= o.acc_norm_tolerance) return std::nullopt;
  Warning w{"acc_norm_off",
            imu_label(rec, i) + "the accelerometer reads " + fmt(norm, 3) + " m/s^2 at rest (" +
                std::to_string(rest.segments.size()) + " still stretch(es), " +
                fmt(rest.stationary_duration_s(), 1) + " s), " +
                fmt(100.0 * std::abs(ratio - 1.0), 1) + " % from |g| = " + fmt(o.gravity_m_s2, 3) +
                " m/s^2",
            "", ""};
  if (std::abs(norm - 1.0) < 0.1) {
    w.message += ": the values look like g read as m/s^2. Fix: ReadOptions::acc_unit = g";
    w.option = "ReadOptions::acc_unit";
    w.value = "g";
  } else if (std::abs(ratio / o.gravity_m_s2 - 1.0) < 0.1) {
    w.message += ": the values look like m/s^2 read as g. Fix: ReadOptions::acc_unit = m_s2";
    w.option = "ReadOptions::acc_unit";
    w.value = "m_s2";
  } else {
    w.message +=
        ": check ReadOptions::acc_unit, or calibrate the accelerometer "
        "(calibration::calibrate_accelerometer, Paper I) and apply the calibration";
  }
  return w;
}

// Gyroscope mean over accelerometer-still stretches: a bias when gravity stayed put although
// the mean, were it a rotation, would have turned it visibly.
std::optional<Warning> rest_bias_warning(const Recording& rec, std::size_t i,
                                         const PlausibilityOptions& o) {
  const ImuSamples& imu = rec.imus[i];
  if (!checkable(imu)) return std::nullopt;
  const StationaryResult rest = detect_stationary(rec.t_s, normalised_acc(imu.acc, o.gravity_m_s2),
                                                  Samples3(0, 3), o.stationary);
  const auto longest = rest.longest();
  if (!longest) return std::nullopt;
  const Eigen::Index third = longest->count() / 3;
  if (third < 1) return std::nullopt;
  const Eigen::Vector3d mean =
      imu.gyr.middleRows(longest->begin, longest->count()).colwise().mean().transpose();
  if (mean.norm() <= o.gyr_bias_max_rad_s) return std::nullopt;
  const Eigen::Vector3d up_first =
      imu.acc.middleRows(longest->begin, third).colwise().mean().transpose();
  const Eigen::Vector3d up_last =
      imu.acc.middleRows(longest->end - third, third).colwise().mean().transpose();
  // Were the mean a real rotation, gravity would turn by |ω⊥|·Δt between the thirds' centres.
  const Eigen::Vector3d up = up_first.normalized();
  const double perpendicular = (mean - mean.dot(up) * up).norm();
  const double span_s = rec.t_s(longest->end - 1 - third / 2) - rec.t_s(longest->begin + third / 2);
  const double expected_deg = perpendicular * span_s * kDegPerRad;
  // Below 8° the turn could hide in the accelerometer's drift; a turn of more than a quarter
  // of the expected one means the mean may be a real slow rotation. Either way: no verdict.
  if (expected_deg < 8.0 || angle_deg(up_first, up_last) > 0.25 * expected_deg) {
    return std::nullopt;
  }
  auto w = check_gyroscope_bias(mean,
                                "the gyroscope's mean over the rest at " +
                                    fmt(longest->begin_s, 2) + "–" + fmt(longest->end_s, 2) + " s",
                                o);
  if (w) w->message = imu_label(rec, i) + w->message;
  return w;
}

}  // namespace

nlohmann::json to_json(const Warning& warning) {
  nlohmann::json j = {{"code", warning.code}, {"message", warning.message}};
  if (!warning.option.empty()) j["option"] = warning.option;
  if (!warning.value.empty()) j["value"] = warning.value;
  return j;
}

nlohmann::json to_json(const std::vector<Warning>& warnings) {
  auto out = nlohmann::json::array();
  for (const Warning& w : warnings) out.push_back(to_json(w));
  return out;
}

void PlausibilityOptions::validate() const {
  using detail::require;
  using detail::require_positive;
  stationary.validate();
  const auto in_open_unit = [](double v, const char* name) {
    require(std::isfinite(v) && v > 0.0 && v < 1.0, std::string("PlausibilityOptions::") + name +
                                                        " must lie in (0, 1)" + detail::got(v) +
                                                        ". Fix: give a fraction such as 0.05");
  };
  require_positive(gravity_m_s2, "PlausibilityOptions::gravity_m_s2", "use |g| = 9.81");
  in_open_unit(acc_norm_tolerance, "acc_norm_tolerance");
  require_positive(gyr_bias_max_rad_s, "PlausibilityOptions::gyr_bias_max_rad_s", "use 0.1 rad/s");
  require_positive(quiet_window_s, "PlausibilityOptions::quiet_window_s", "use 0.1 s");
  in_open_unit(quiet_norm_tolerance, "quiet_norm_tolerance");
  in_open_unit(field_norm_tolerance, "field_norm_tolerance");
  require_positive(max_dip_change_deg, "PlausibilityOptions::max_dip_change_deg", "use 5 deg");
  require_positive(quiet_acc_std_max_m_s2, "PlausibilityOptions::quiet_acc_std_max_m_s2",
                   "use 0.5 m/s^2");
  require(std::isfinite(min_interval_rotation_deg) && min_interval_rotation_deg > 0.0 &&
              min_interval_rotation_deg < 180.0,
          "PlausibilityOptions::min_interval_rotation_deg must lie in (0, 180)" +
              detail::got(min_interval_rotation_deg) + ". Fix: use 20");
  require_positive(max_interval_s, "PlausibilityOptions::max_interval_s", "use 4 s");
  require(min_intervals >= 1, "PlausibilityOptions::min_intervals must be >= 1" +
                                  detail::got(min_intervals) + ". Fix: use 4");
  require_positive(min_total_rotation_deg, "PlausibilityOptions::min_total_rotation_deg",
                   "use 90 deg");
  in_open_unit(max_relative_residual, "max_relative_residual");
  require(std::isfinite(scale_tolerance) && scale_tolerance > 1.0,
          "PlausibilityOptions::scale_tolerance must be finite and > 1" +
              detail::got(scale_tolerance) + ". Fix: use 1.5");
  require_positive(allan_min_duration_s, "PlausibilityOptions::allan_min_duration_s", "use 600 s");
  require(std::isfinite(allan_min_rest_fraction) && allan_min_rest_fraction > 0.0 &&
              allan_min_rest_fraction <= 1.0,
          "PlausibilityOptions::allan_min_rest_fraction must lie in (0, 1]" +
              detail::got(allan_min_rest_fraction) + ". Fix: use 0.9");
}

GyrUnitCheck check_gyroscope_unit(const Recording& rec, const PlausibilityOptions& o,
                                  std::size_t imu_index) {
  o.validate();
  const ImuSamples& imu = rec.imu(imu_index);
  GyrUnitCheck r;
  r.scale = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index n = rec.size();
  if (!checkable(imu) || n < 3) {
    r.reason = "needs an accelerometer in m/s^2 and a gyroscope in rad/s, with finite samples";
    return r;
  }
  const double rate_hz = static_cast<double>(n - 1) / rec.duration_s();
  const auto half = static_cast<Eigen::Index>(std::lround(0.5 * o.quiet_window_s * rate_hz));
  const Samples3 acc_mean = moving_mean(imu.acc, std::max<Eigen::Index>(half, 1));
  const Eigen::Index window = 2 * std::max<Eigen::Index>(half, 1) + 1;
  Eigen::VectorXd spread2 = Eigen::VectorXd::Zero(n);
  for (int a = 0; a < 3; ++a)
    spread2 += moving_std(imu.acc.col(a), window).array().square().matrix();

  std::vector<double> norms(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) norms[static_cast<std::size_t>(k)] = imu.acc.row(k).norm();
  const double g_ref = median(norms);
  std::vector<Eigen::Index> quiet;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double norm = acc_mean.row(k).norm();
    if (std::abs(norm - g_ref) <= o.quiet_norm_tolerance * g_ref &&
        std::sqrt(spread2(k)) <= o.quiet_acc_std_max_m_s2) {
      quiet.push_back(k);
    }
  }
  Samples3 up(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) up.row(k) = acc_mean.row(k).normalized();
  const Samples3 north =
      field_directions(imu, std::max<Eigen::Index>(half, 1), o.field_norm_tolerance);
  // The field direction can be used between i and j when it is known at both and the dip (its
  // angle to gravity) stayed put; then the turn of the two directions that is larger counts.
  // The dip of each sample once (NaN where the field is not known): the interval search below
  // compares many pairs, and the arc tangents dominated `mova info`'s time.
  Eigen::VectorXd dip(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    dip(k) = north.row(k).allFinite() ? angle_deg(up.row(k).transpose(), north.row(k).transpose())
                                      : std::numeric_limits<double>::quiet_NaN();
  }
  const auto field_usable = [&](Eigen::Index i, Eigen::Index j) {
    if (std::isnan(dip(i)) || std::isnan(dip(j))) return false;
    return std::abs(dip(i) - dip(j)) <= o.max_dip_change_deg;
  };
  const auto turn = [&](Eigen::Index i, Eigen::Index j) {
    const double gravity = angle_deg(up.row(i).transpose(), up.row(j).transpose());
    if (!field_usable(i, j)) return gravity;
    return std::max(gravity, angle_deg(north.row(i).transpose(), north.row(j).transpose()));
  };

  // A cheap test that skips the arc tangents for the many pairs that have clearly turned less
  // than min_interval_rotation_deg: a · b > |a| |b| cos(θ − 1e-6°) puts the angle below θ by
  // far more than its rounding, so the search finds the same intervals. NaN never passes.
  const double cos_below = o.min_interval_rotation_deg > 1e-3
                               ? std::cos((o.min_interval_rotation_deg - 1e-6) / kDegPerRad)
                               : 2.0;  // (never below)
  const auto surely_below = [&](const auto& a, const auto& b) {
    return a.dot(b) > cos_below * a.norm() * b.norm();
  };
  const auto turn_surely_below = [&](Eigen::Index i, Eigen::Index j) {
    return surely_below(up.row(i), up.row(j)) &&
           (!field_usable(i, j) || surely_below(north.row(i), north.row(j)));
  };

  // Non-overlapping intervals: from each anchor, the first quiet instant within max_interval_s
  // where gravity has turned enough; the next anchor is that instant.
  std::vector<Interval> intervals;
  std::size_t a = 0;
  while (a < quiet.size()) {
    const Eigen::Index i = quiet[a];
    std::size_t b = a + 1;
    for (; b < quiet.size() && rec.t_s(quiet[b]) - rec.t_s(i) <= o.max_interval_s; ++b) {
      if (!turn_surely_below(i, quiet[b]) && turn(i, quiet[b]) >= o.min_interval_rotation_deg) {
        break;
      }
    }
    if (b < quiet.size() && rec.t_s(quiet[b]) - rec.t_s(i) <= o.max_interval_s) {
      const Eigen::Index j = quiet[b];
      intervals.push_back({i, j, turn(i, j), field_usable(i, j), {}});
      a = b;
    } else {
      // No partner: the next anchor is a quiet instant at least a window later.
      std::size_t next = a + 1;
      while (next < quiet.size() && quiet[next] - i < window) ++next;
      a = next;
    }
  }
  // Enough intervals decide; more only cost time on long recordings. Keep an even spread.
  constexpr std::size_t kMaxIntervals = 200;
  if (intervals.size() > kMaxIntervals) {
    std::vector<Interval> kept;
    for (std::size_t m = 0; m < kMaxIntervals; ++m) {
      kept.push_back(intervals[m * intervals.size() / kMaxIntervals]);
    }
    intervals = std::move(kept);
  }
  r.intervals = static_cast<int>(intervals.size());
  for (const Interval& iv : intervals) {
    r.total_rotation_deg += iv.turn_deg;
    r.field_intervals += iv.field ? 1 : 0;
  }
  if (r.intervals < o.min_intervals || r.total_rotation_deg < o.min_total_rotation_deg) {
    r.reason = "too little rotation between quiet instants (" + std::to_string(quiet.size()) +
               " quiet samples, " + std::to_string(r.intervals) + " interval(s), " +
               fmt(r.total_rotation_deg, 0) + " deg in all; needed " +
               std::to_string(o.min_intervals) + " and " + fmt(o.min_total_rotation_deg, 0) +
               " deg)";
    return r;
  }

  // The rest the bias comes from must not have turned the field either: a gyroscope that reads
  // far too little passes the rest detector's rate test while the phone turns about the
  // vertical, which the accelerometer does not see.
  const auto still_field = [&](const StationarySegment& s) {
    if (!north.row(s.begin).allFinite()) return true;  // the field is not known there
    const Eigen::Vector3d first = north.row(s.begin).transpose();
    for (Eigen::Index k = s.begin; k < s.end; ++k) {
      if (north.row(k).allFinite() &&
          angle_deg(first, north.row(k).transpose()) > 0.25 * o.min_interval_rotation_deg) {
        return false;
      }
    }
    return true;
  };
  const Eigen::Vector3d bias =
      rest_bias(rec, imu, o.stationary, still_field).value_or(Eigen::Vector3d::Zero());
  for (Interval& iv : intervals) integrate_blocks(rec.t_s, imu.gyr, bias, iv);
  const auto misfit = [&](double log10_scale) {
    return mean_misfit_deg(up, north, intervals, std::pow(10.0, log10_scale));
  };
  // Coarse grid over six decades, then a finer one around the best point.
  double best_log = 0.0, best = misfit(0.0);
  r.residual_unscaled_deg = best;
  for (double l = -3.0; l <= 3.0 + 1e-9; l += 0.1) {
    const double m = misfit(l);
    if (m < best) best = m, best_log = l;
  }
  const double centre = best_log;
  for (double l = centre - 0.1; l <= centre + 0.1 + 1e-9; l += 0.01) {
    const double m = misfit(l);
    if (m < best) best = m, best_log = l;
  }
  r.scale = std::pow(10.0, best_log);
  r.residual_deg = best;
  const double mean_turn = r.total_rotation_deg / r.intervals;
  if (best > o.max_relative_residual * mean_turn) {
    r.reason =
        "no scale of the gyroscope explains the turns the accelerometer and magnetometer show "
        "(best misfit " +
        fmt(best, 1) + " deg of " + fmt(mean_turn, 1) + " deg on average)";
    return r;
  }
  const auto near = [&](double target) {
    return std::abs(std::log(r.scale / target)) <= std::log(o.scale_tolerance);
  };
  // The stored values stand unless they miss at least half of the average gravity turn (a
  // gain error f misses about |1 − f| of it) and the best scale fits clearly better. Where the
  // accelerometer shows more than gravity (a sensor swung on a link) a scale near 1 can fit a
  // little better for the wrong reason; the stored values then still explain most of the turn.
  if (near(1.0) || r.residual_unscaled_deg < 0.5 * mean_turn ||
      r.residual_unscaled_deg <= 2.0 * best + 2.0) {
    r.verdict = GyrUnitVerdict::kConsistent;
  } else if (near(kDegPerRad)) {
    r.verdict = GyrUnitVerdict::kRadPerSecondAsDeg;
  } else if (near(1.0 / kDegPerRad)) {
    r.verdict = GyrUnitVerdict::kDegPerSecondAsRad;
  } else {
    r.verdict = GyrUnitVerdict::kOtherScale;
  }
  return r;
}

std::optional<Warning> gyroscope_unit_warning(const GyrUnitCheck& check,
                                              const std::string& imu_label) {
  const std::string evidence =
      " over " + std::to_string(check.intervals) + " intervals (" +
      fmt(check.total_rotation_deg, 0) + " deg of turn" +
      (check.field_intervals > 0
           ? ", the magnetometer's in " + std::to_string(check.field_intervals) + " of them"
           : std::string()) +
      "; misfit " + fmt(check.residual_unscaled_deg, 1) + " deg as stored, " +
      fmt(check.residual_deg, 1) + " deg scaled)";
  const std::string ratio = fmt(check.scale, check.scale < 0.1 ? 4 : 2);
  const std::string change =
      " the attitude change the accelerometer" +
      std::string(check.field_intervals > 0 ? " and magnetometer show" : " shows");
  switch (check.verdict) {
    case GyrUnitVerdict::kRadPerSecondAsDeg:
      return Warning{"gyr_unit_mismatch",
                     imu_label + "the gyroscope turns " + ratio + " times too little for" + change +
                         evidence +
                         ": its values look like rad/s read as deg/s. Fix: "
                         "ReadOptions::gyr_unit = rad_s",
                     "ReadOptions::gyr_unit", "rad_s"};
    case GyrUnitVerdict::kDegPerSecondAsRad:
      return Warning{"gyr_unit_mismatch",
                     imu_label + "the gyroscope turns " + fmt(1.0 / check.scale, 1) +
                         " times too much for" + change + evidence +
                         ": its values look like deg/s read as rad/s. Fix: "
                         "ReadOptions::gyr_unit = deg_s",
                     "ReadOptions::gyr_unit", "deg_s"};
    case GyrUnitVerdict::kOtherScale:
      return Warning{"gyr_scale_mismatch",
                     imu_label + "the gyroscope must be scaled by " + ratio + " to match" + change +
                         evidence + ": check its unit (ReadOptions::gyr_unit) and gain",
                     "ReadOptions::gyr_unit", ""};
    case GyrUnitVerdict::kUndecided:
    case GyrUnitVerdict::kConsistent:
      break;
  }
  return std::nullopt;
}

std::optional<Warning> check_gyroscope_bias(const Eigen::Vector3d& bias_rad_s,
                                            const std::string& what, const PlausibilityOptions& o) {
  o.validate();
  const double norm = bias_rad_s.norm();
  if (!(norm > o.gyr_bias_max_rad_s)) return std::nullopt;
  return Warning{"gyr_bias_large",
                 what + " is " + fmt(norm, 3) + " rad/s (" + fmt(norm * kDegPerRad, 1) +
                     " deg/s), beyond the " + fmt(o.gyr_bias_max_rad_s, 2) +
                     " rad/s a MEMS gyroscope shows: check the gyroscope unit "
                     "(ReadOptions::gyr_unit), or remove the bias measured over a rest "
                     "(core::estimate_gyroscope_bias)",
                 "ReadOptions::gyr_unit", ""};
}

std::vector<Warning> check_plausibility(const Recording& rec, const PlausibilityOptions& o) {
  o.validate();
  std::vector<Warning> out;
  if (rec.size() < 3) return out;
  for (std::size_t i = 0; i < rec.imus.size(); ++i) {
    const GyrUnitCheck unit = check_gyroscope_unit(rec, o, i);
    const auto unit_warning = gyroscope_unit_warning(unit, imu_label(rec, i));
    if (unit_warning) out.push_back(*unit_warning);
    if (auto w = acc_norm_warning(rec, i, o)) out.push_back(*w);
    // A gyroscope in a wrong unit explains a large mean already.
    if (!unit_warning) {
      if (auto w = rest_bias_warning(rec, i, o)) out.push_back(*w);
    }
  }
  return out;
}

std::vector<Warning> check_allan_input(const Recording& rec, Eigen::Index begin, Eigen::Index end,
                                       const PlausibilityOptions& o) {
  o.validate();
  MOVA_ENSURE(begin >= 0 && begin < end && end <= rec.size(), "sample range inside the recording");
  std::vector<Warning> out;
  const double duration_s = rec.t_s(end - 1) - rec.t_s(begin);
  if (duration_s < o.allan_min_duration_s) {
    out.push_back({"allan_short",
                   "the Allan deviation covers only " + fmt(duration_s, 1) +
                       " s: its points at τ > " + fmt(duration_s / 10.0, 1) +
                       " s rest on fewer than 10 independent clusters, and bias instability "
                       "(at τ = 10–100 s for MEMS parts) needs at least " +
                       fmt(o.allan_min_duration_s, 0) + " s of rest",
                   "", ""});
  }
  const Eigen::Index count = end - begin;
  for (std::size_t i = 0; i < rec.imus.size(); ++i) {
    const ImuSamples& imu = rec.imus[i];
    const bool acc_si = imu.has_acc() && imu.acc_unit == AccUnit::kMetersPerSecond2;
    const bool gyr_si = imu.has_gyr() && imu.gyr_unit == GyrUnit::kRadPerSecond;
    if (!acc_si && !gyr_si) continue;  // counts: rest cannot be tested
    if ((acc_si && !imu.acc.middleRows(begin, count).allFinite()) ||
        (gyr_si && !imu.gyr.middleRows(begin, count).allFinite()) || count < 3) {
      continue;
    }
    const StationaryResult rest = detect_stationary(
        rec.t_s.segment(begin, count),
        acc_si ? Samples3(imu.acc.middleRows(begin, count)) : Samples3(0, 3),
        gyr_si ? Samples3(imu.gyr.middleRows(begin, count)) : Samples3(0, 3), o.stationary);
    Eigen::Index at_rest = 0;
    for (const StationarySegment& s : rest.segments) at_rest += s.count();
    const double fraction = static_cast<double>(at_rest) / static_cast<double>(count);
    if (fraction < o.allan_min_rest_fraction) {
      out.push_back({"allan_moving",
                     imu_label(rec, i) + "only " + fmt(100.0 * fraction, 1) +
                         " % of the samples are at rest: the Allan deviation of moving data "
                         "measures the movement, not the sensor noise; record with the sensor "
                         "still, or choose a still range",
                     "", ""});
    }
  }
  return out;
}

}  // namespace mova
