#include "mova/core/stationary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "option_checks.hpp"

namespace mova {
namespace {

// Re-seeding interval of the sliding Welford update: often enough that rounding cannot build
// up, rarely enough that the exact recomputation (one window) costs < 1 % for windows ≲ 40.
constexpr Eigen::Index kReseedInterval = 4096;

struct MovingMeanStd {
  Eigen::VectorXd mean;
  Eigen::VectorXd std;
};

/// Sliding-window mean and unbiased variance; the window around sample i is
/// [max(0, i - half), min(n, i + half + 1)).
MovingMeanStd moving_mean_std(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index window) {
  MOVA_ENSURE(window >= 3 && window % 2 == 1, "moving window must be odd and >= 3");
  const Eigen::Index n = x.size();
  const Eigen::Index half = window / 2;
  MovingMeanStd out{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  // Welford's update works on x - ref, with ref the window mean at the last re-seed: a large
  // common offset (gravity, 1e4 counts) then never enters the rounding of the running sums.
  double ref = 0.0;
  double mean = 0.0;  // mean of x - ref over the window
  double m2 = 0.0;
  Eigen::Index lo = 0;
  Eigen::Index hi = 0;  // current window is [lo, hi)
  const double inv_window = 1.0 / static_cast<double>(window);
  auto reseed = [&](Eigen::Index new_lo, Eigen::Index new_hi) {
    lo = new_lo;
    hi = new_hi;
    const auto seg = x.segment(lo, hi - lo);
    ref = seg.mean();
    const double residual = (seg.array() - ref).sum() / static_cast<double>(hi - lo);
    mean = residual;
    m2 = (seg.array() - ref - residual).square().sum();
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index want_lo = std::max<Eigen::Index>(0, i - half);
    const Eigen::Index want_hi = std::min(n, i + half + 1);
    if (i % kReseedInterval == 0) {
      reseed(want_lo, want_hi);
    } else if (want_lo == lo + 1 && want_hi == hi + 1) {
      // Interior: one sample in, one out, the count stays; the combined Welford step needs a
      // multiplication instead of two divisions.
      const double v_in = x[hi++] - ref;
      const double v_out = x[lo++] - ref;
      const double old_mean = mean;
      mean += (v_in - v_out) * inv_window;
      m2 += (v_in - v_out) * (v_in - mean + v_out - old_mean);
    } else {
      while (hi < want_hi) {  // Welford add
        const double v = x[hi++] - ref;
        const double d = v - mean;
        mean += d / static_cast<double>(hi - lo);
        m2 += d * (v - mean);
      }
      while (lo < want_lo) {  // Welford remove (the add step run backwards)
        const double v = x[lo++] - ref;
        const double d = v - mean;
        mean -= d / static_cast<double>(hi - lo);
        m2 -= d * (v - mean);
      }
    }
    const auto count = static_cast<double>(hi - lo);
    out.mean[i] = ref + mean;
    out.std[i] = count > 1.0 ? std::sqrt(std::max(m2, 0.0) / (count - 1.0)) : 0.0;
  }
  return out;
}

}  // namespace

void StationaryOptions::validate() const {
  const std::string_view fix = "use the default (StationaryOptions{})";
  detail::require_positive(window_s, "StationaryOptions::window_s", fix);
  // The thresholds may be +inf: that test is then off (the accelerometer calibration's first
  // pass on raw counts does so).
  detail::require_option(gyr_norm_std_max_rad_s > 0.0, "StationaryOptions::gyr_norm_std_max_rad_s",
                         "> 0", gyr_norm_std_max_rad_s, fix);
  detail::require_option(gyr_norm_mean_max_rad_s > 0.0,
                         "StationaryOptions::gyr_norm_mean_max_rad_s", "> 0",
                         gyr_norm_mean_max_rad_s, fix);
  detail::require_option(acc_std_max_m_s2 > 0.0, "StationaryOptions::acc_std_max_m_s2", "> 0",
                         acc_std_max_m_s2, fix);
  detail::require_positive(min_duration_s, "StationaryOptions::min_duration_s", fix);
  detail::require_non_negative(max_gap_s, "StationaryOptions::max_gap_s", fix);
}

Eigen::VectorXd moving_std(const Eigen::Ref<const Eigen::VectorXd>& x,
                           Eigen::Index window_samples) {
  if (window_samples < 3 || window_samples % 2 == 0) {
    throw ConfigError("moving_std: window_samples must be odd and >= 3, got " +
                      std::to_string(window_samples));
  }
  require_finite(x, "the signal", "interpolate or drop the missing samples");
  return moving_mean_std(x, window_samples).std;
}

StationaryResult detect_stationary(const Eigen::VectorXd& t_s,
                                   const Eigen::Ref<const Samples3>& acc,
                                   const Eigen::Ref<const Samples3>& gyr,
                                   const StationaryOptions& options) {
  options.validate();
  const Eigen::Index n = t_s.size();
  StationaryResult r;
  r.used_acc = acc.rows() > 0;
  r.used_gyr = gyr.rows() > 0;
  if (!r.used_acc && !r.used_gyr) {
    throw InputError("neither accelerometer nor gyroscope samples given", Location{},
                     "pass at least one of acc and gyr");
  }
  if (n < 2) {
    throw InputError("fewer than 2 samples", Location{}, "give a longer recording");
  }
  for (const auto* s : {&acc, &gyr}) {
    if (s->rows() > 0 && s->rows() != n) {
      throw InputError("sensor has " + std::to_string(s->rows()) + " samples but there are " +
                           std::to_string(n) + " time stamps",
                       Location{}, "pass acc and gyr with one row per time stamp (or 0 rows)");
    }
  }
  require_increasing(t_s, "the time stamps t_s", "sort the samples and drop duplicated time stamps",
                     Location{{}, {}, {}, "t_s", {}});
  constexpr const char* kFix = "interpolate or drop the missing samples before detecting rest";
  require_finite(acc, "the accelerometer", kFix, "acc_");
  require_finite(gyr, "the gyroscope", kFix, "gyr_");

  r.rate_hz = static_cast<double>(n - 1) / (t_s[n - 1] - t_s[0]);
  // Clamped in floating point first: a window or gap longer than the recording means "all of
  // it", and the conversion to an integer must not overflow.
  const double samples = static_cast<double>(n);
  const double half_window = std::min(options.window_s * r.rate_hz / 2.0, samples);
  r.window_samples = std::max<Eigen::Index>(2 * std::llround(half_window) + 1, 3);

  std::vector<char> rest(static_cast<std::size_t>(n), 1);
  if (r.used_gyr) {
    const MovingMeanStd g = moving_mean_std(gyr.rowwise().norm(), r.window_samples);
    r.gyr_norm_std = g.std;
    for (Eigen::Index i = 0; i < n; ++i) {
      rest[i] = rest[i] && g.std[i] < options.gyr_norm_std_max_rad_s &&
                g.mean[i] < options.gyr_norm_mean_max_rad_s;
    }
  }
  if (r.used_acc) {
    // The spread of the specific-force vector, √(Σ_axes moving variance): unlike the spread of
    // |acc| it also sees a rotation, which turns gravity without changing its norm.
    r.acc_std = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < 3; ++j) {
      r.acc_std += moving_mean_std(acc.col(j), r.window_samples).std.array().square().matrix();
    }
    r.acc_std = r.acc_std.cwiseSqrt();
    for (Eigen::Index i = 0; i < n; ++i) {
      rest[i] = rest[i] && r.acc_std[i] < options.acc_std_max_m_s2;
    }
  }

  // A disturbance of d samples leaves a gap of d + window - 1 samples in the mask.
  const auto max_gap =
      std::llround(std::min(options.max_gap_s * r.rate_hz, samples)) + r.window_samples - 1;
  std::vector<StationarySegment> runs;
  for (Eigen::Index i = 0; i < n;) {
    if (!rest[i]) {
      ++i;
      continue;
    }
    Eigen::Index j = i;
    while (j < n && rest[j]) ++j;
    if (!runs.empty() && i - runs.back().end <= max_gap) {
      runs.back().end = j;
    } else {
      runs.push_back(StationarySegment{i, j});
    }
    i = j;
  }
  for (auto& s : runs) {
    s.begin_s = t_s[s.begin];
    s.end_s = t_s[s.end - 1];
    if (s.duration_s() >= options.min_duration_s) r.segments.push_back(s);
  }
  return r;
}

StationaryResult detect_stationary(const Recording& rec, const StationaryOptions& options,
                                   std::size_t imu_index) {
  const ImuSamples& imu = rec.imu(imu_index);
  if (imu.has_acc() && imu.acc_unit != AccUnit::kMetersPerSecond2) {
    throw InputError("accelerometer is in raw counts; the rest thresholds are in m/s^2",
                     Location{rec.provenance.source, {}, {}, "acc", {}},
                     "calibrate the accelerometer first (Paper I), or pass only the gyroscope "
                     "to the array overload of detect_stationary");
  }
  if (imu.has_gyr() && imu.gyr_unit != GyrUnit::kRadPerSecond) {
    throw InputError("gyroscope is in raw counts; the rest thresholds are in rad/s",
                     Location{rec.provenance.source, {}, {}, "gyr", {}},
                     "convert the gyroscope to rad/s first (gain and offset)");
  }
  return detect_stationary(rec.t_s, imu.acc, imu.gyr, options);
}

double StationaryResult::stationary_duration_s() const {
  double total = 0.0;
  for (const auto& s : segments) total += s.duration_s();
  return total;
}

std::optional<StationarySegment> StationaryResult::longest() const {
  if (segments.empty()) return std::nullopt;
  return *std::max_element(segments.begin(), segments.end(),
                           [](const auto& a, const auto& b) { return a.count() < b.count(); });
}

std::string StationaryResult::brief_report() const {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "%zu stationary segment(s), %.2f s in total (window %lld samples at %.4g Hz)\n",
                segments.size(), stationary_duration_s(), static_cast<long long>(window_samples),
                rate_hz);
  std::string out = buf;
  for (const auto& s : segments) {
    std::snprintf(buf, sizeof buf, "  [%lld, %lld)  %.3f - %.3f s  (%.2f s)\n",
                  static_cast<long long>(s.begin), static_cast<long long>(s.end), s.begin_s,
                  s.end_s, s.duration_s());
    out += buf;
  }
  return out;
}

std::optional<AxisStatistics> estimate_gyroscope_bias(const Recording& rec,
                                                      const StationaryOptions& options,
                                                      std::size_t imu_index) {
  const ImuSamples& imu = rec.imu(imu_index);
  if (!imu.has_gyr()) {
    throw InputError("the recording has no gyroscope",
                     Location{rec.provenance.source, {}, {}, "gyr", {}},
                     "use a recording with gyroscope columns");
  }
  const auto seg = detect_stationary(rec, options, imu_index).longest();
  if (!seg) return std::nullopt;
  return gyroscope_bias(imu.gyr, seg->begin, seg->end);  // thesis (3.30)
}

}  // namespace mova
