#include "mova/core/stationary.hpp"
#include "mova/core/stationary_detector.hpp"
#include "mova/core/statistics_accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <string>

#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "option_checks.hpp"

namespace mova {
namespace {

// Re-seeding interval of the sliding Welford update: often enough that rounding cannot build
// up, rarely enough that the exact recomputation (one window) costs < 1 % for windows ≲ 40.
constexpr Eigen::Index kReseedInterval = 4096;

/// Sliding-window mean and unbiased variance of a signal fed sample by sample; the window
/// around sample i is [max(0, i - half), min(n, i + half + 1)), so sample i's statistics are
/// known once sample i + half is in (or the signal has ended). Memory: the window.
class SlidingMeanStd {
 public:
  explicit SlidingMeanStd(Eigen::Index window) : half_(window / 2), window_(window) {
    MOVA_ENSURE(window >= 3 && window % 2 == 1, "moving window must be odd and >= 3");
  }

  void push(double x) {
    buffer_.push_back(x);
    ++received_;
  }

  /// The statistics of the next samples that are known (all of them once `ended`): out(mean,
  /// std) for each, in order.
  template <class Out>
  void drain(bool ended, Out&& out) {
    const Eigen::Index n = received_;
    while (next_ < n && (ended || next_ + half_ + 1 <= n)) {
      step(next_, std::min(n, next_ + half_ + 1));
      const auto count = static_cast<double>(hi_ - lo_);
      out(ref_ + mean_, count > 1.0 ? std::sqrt(std::max(m2_, 0.0) / (count - 1.0)) : 0.0);
      ++next_;
    }
    // Drop the samples before the window (in chunks, so that it costs nothing per sample).
    if (lo_ - base_ > 8192) {
      buffer_.erase(buffer_.begin(), buffer_.begin() + (lo_ - base_));
      base_ = lo_;
    }
  }

 private:
  double x(Eigen::Index k) const { return buffer_[static_cast<std::size_t>(k - base_)]; }

  // Welford's update works on x - ref, with ref the window mean at the last re-seed: a large
  // common offset (gravity, 1e4 counts) then never enters the rounding of the running sums.
  void reseed(Eigen::Index new_lo, Eigen::Index new_hi) {
    lo_ = new_lo;
    hi_ = new_hi;
    const auto count = static_cast<double>(hi_ - lo_);
    double sum = 0.0;
    for (Eigen::Index k = lo_; k < hi_; ++k) sum += x(k);
    ref_ = sum / count;
    double residual = 0.0;
    for (Eigen::Index k = lo_; k < hi_; ++k) residual += x(k) - ref_;
    residual /= count;
    mean_ = residual;
    m2_ = 0.0;
    for (Eigen::Index k = lo_; k < hi_; ++k) {
      const double d = x(k) - ref_ - residual;
      m2_ += d * d;
    }
  }

  void step(Eigen::Index i, Eigen::Index want_hi) {
    const Eigen::Index want_lo = std::max<Eigen::Index>(0, i - half_);
    if (i % kReseedInterval == 0) {
      reseed(want_lo, want_hi);
    } else if (want_lo == lo_ + 1 && want_hi == hi_ + 1) {
      // Interior: one sample in, one out, the count stays; the combined Welford step needs a
      // multiplication instead of two divisions.
      const double v_in = x(hi_++) - ref_;
      const double v_out = x(lo_++) - ref_;
      const double old_mean = mean_;
      mean_ += (v_in - v_out) * inv_window();
      m2_ += (v_in - v_out) * (v_in - mean_ + v_out - old_mean);
    } else {
      while (hi_ < want_hi) {  // Welford add
        const double v = x(hi_++) - ref_;
        const double d = v - mean_;
        mean_ += d / static_cast<double>(hi_ - lo_);
        m2_ += d * (v - mean_);
      }
      while (lo_ < want_lo) {  // Welford remove (the add step run backwards)
        const double v = x(lo_++) - ref_;
        const double d = v - mean_;
        mean_ -= d / static_cast<double>(hi_ - lo_);
        m2_ -= d * (v - mean_);
      }
    }
  }

  double inv_window() const { return 1.0 / static_cast<double>(window_); }

  Eigen::Index half_;
  Eigen::Index window_;
  std::vector<double> buffer_;  // buffer_[k - base_] = sample k
  Eigen::Index base_ = 0;
  Eigen::Index received_ = 0;
  Eigen::Index next_ = 0;  // the next sample whose statistics are due
  Eigen::Index lo_ = 0;
  Eigen::Index hi_ = 0;  // current window is [lo_, hi_)
  double ref_ = 0.0;
  double mean_ = 0.0;  // mean of x - ref_ over the window
  double m2_ = 0.0;
};

// |gyr| of one sample, written out so that a block and the whole recording give the same bits.
double norm3(const Eigen::Ref<const Samples3>& m, Eigen::Index k) {
  return std::sqrt(m(k, 0) * m(k, 0) + m(k, 1) * m(k, 1) + m(k, 2) * m(k, 2));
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
  SlidingMeanStd sliding(window_samples);
  Eigen::VectorXd out(x.size());
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) sliding.push(x[i]);
  sliding.drain(true, [&](double, double std) { out[k++] = std; });
  return out;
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

  const double rate_hz = static_cast<double>(n - 1) / (t_s[n - 1] - t_s[0]);
  StationaryDetector detector(options, rate_hz, r.used_acc, r.used_gyr, n,
                              /*keep_per_sample=*/true);
  detector.add(t_s, acc, gyr);
  return detector.finish();
}

struct StationaryDetector::Impl {
  StationaryOptions options;
  StationaryResult result;
  bool keep_per_sample = false;
  bool track_gyr = false;
  Eigen::Index max_gap = 0;
  std::optional<SlidingMeanStd> gyr_norm;
  std::vector<SlidingMeanStd> acc_axes;
  // Samples received whose rest decision is not made yet (the window's second half).
  std::deque<double> t_pending;
  std::deque<Eigen::Vector3d> gyr_pending;
  Eigen::Index received = 0;
  Eigen::Index decided = 0;  // samples with a rest decision
  double last_t = 0.0;
  std::vector<double> gyr_mean_out, gyr_std_out, acc_var_out;
  std::vector<double> per_sample_gyr_std, per_sample_acc_std;
  // The run of rest in progress, and the last run (merged runs), not yet final.
  bool in_run = false;
  Eigen::Index run_begin = 0;
  double run_begin_s = 0.0;
  bool have_last = false;
  StationarySegment last;
  double previous_t = 0.0;  // time stamp of the sample decided last
  // Gyroscope statistics: of the last run, of the samples since its end, of the longest.
  AxisStatisticsAccumulator last_gyr, since_gyr;
  std::optional<AxisStatistics> longest_gyr;
  Eigen::Index longest_count = -1;
  bool finished = false;

  void emit(const StationarySegment& s, const AxisStatisticsAccumulator& gyr) {
    if (!(s.duration_s() >= options.min_duration_s)) return;
    result.segments.push_back(s);
    if (track_gyr && s.count() > longest_count) {
      longest_count = s.count();
      longest_gyr = gyr.result();  // thesis (3.30)
    }
  }

  // Rest decision for the next sample (`decided`), at time t with gyroscope row g.
  void decide(bool rest, double t, const Eigen::Vector3d& g) {
    const Eigen::Index i = decided;
    if (rest && !in_run) {
      in_run = true;
      run_begin = i;
      run_begin_s = t;
      // A run that starts farther than the merge gap from the last one leaves it final.
      if (!(have_last && i - last.end <= max_gap)) {
        if (have_last) emit(last, last_gyr);
        have_last = false;
        since_gyr = AxisStatisticsAccumulator(i);
      }
    } else if (!rest && in_run) {
      close_run(i);
    }
    if (track_gyr) since_gyr.add_one(g);
    previous_t = t;
    ++decided;
  }

  // The run [run_begin, end) ends: merged into the last run or the new last run.
  void close_run(Eigen::Index end) {
    in_run = false;
    if (have_last && run_begin - last.end <= max_gap) {
      last.end = end;
      last.end_s = previous_t;
      if (track_gyr) last_gyr.merge(since_gyr);
    } else {
      last = StationarySegment{run_begin, end, run_begin_s, previous_t};
      have_last = true;
      if (track_gyr) last_gyr = since_gyr;
    }
    since_gyr = AxisStatisticsAccumulator(end);
  }

  void drain(bool ended) {
    gyr_mean_out.clear();
    gyr_std_out.clear();
    acc_var_out.clear();
    if (gyr_norm) {
      gyr_norm->drain(ended, [&](double mean, double std) {
        gyr_mean_out.push_back(mean);
        gyr_std_out.push_back(std);
      });
    }
    for (std::size_t a = 0; a < acc_axes.size(); ++a) {
      std::size_t k = 0;
      acc_axes[a].drain(ended, [&](double, double std) {
        // The spread of the specific-force vector, √(Σ_axes moving variance): unlike the
        // spread of |acc| it also sees a rotation, which turns gravity without changing its
        // norm.
        if (a == 0) acc_var_out.push_back(0.0);
        acc_var_out[k++] += std * std;
      });
    }
    const std::size_t count = gyr_norm ? gyr_std_out.size() : acc_var_out.size();
    for (std::size_t k = 0; k < count; ++k) {
      bool rest = true;
      if (gyr_norm) {
        rest = gyr_std_out[k] < options.gyr_norm_std_max_rad_s &&
               gyr_mean_out[k] < options.gyr_norm_mean_max_rad_s;
        if (keep_per_sample) per_sample_gyr_std.push_back(gyr_std_out[k]);
      }
      if (!acc_axes.empty()) {
        const double spread = std::sqrt(acc_var_out[k]);
        rest = rest && spread < options.acc_std_max_m_s2;
        if (keep_per_sample) per_sample_acc_std.push_back(spread);
      }
      const double t = t_pending.front();
      t_pending.pop_front();
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      if (!gyr_pending.empty()) {
        g = gyr_pending.front();
        gyr_pending.pop_front();
      }
      decide(rest, t, g);
    }
  }
};

StationaryDetector::StationaryDetector(const StationaryOptions& options, double rate_hz,
                                       bool use_acc, bool use_gyr, Eigen::Index expected_samples,
                                       bool keep_per_sample, bool track_gyr_statistics)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  if (!use_acc && !use_gyr) {
    throw InputError("neither accelerometer nor gyroscope samples given", Location{},
                     "pass at least one of acc and gyr");
  }
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw InputError("the sample rate for rest detection must be finite and > 0 Hz, got " +
                         std::to_string(rate_hz),
                     Location{}, "give strictly increasing, finite time stamps");
  }
  Impl& d = *impl_;
  d.options = options;
  d.keep_per_sample = keep_per_sample;
  d.track_gyr = track_gyr_statistics && use_gyr;
  StationaryResult& r = d.result;
  r.used_acc = use_acc;
  r.used_gyr = use_gyr;
  r.rate_hz = rate_hz;
  // Clamped in floating point first: a window or gap longer than the recording means "all of
  // it", and the conversion to an integer must not overflow.
  const double samples = expected_samples > 0 ? static_cast<double>(expected_samples) : 1e15;
  const double half_window = std::min(options.window_s * rate_hz / 2.0, samples);
  r.window_samples = std::max<Eigen::Index>(2 * std::llround(half_window) + 1, 3);
  // A disturbance of d samples leaves a gap of d + window - 1 samples in the mask.
  d.max_gap = std::llround(std::min(options.max_gap_s * rate_hz, samples)) + r.window_samples - 1;
  if (use_gyr) d.gyr_norm.emplace(r.window_samples);
  if (use_acc) d.acc_axes.assign(3, SlidingMeanStd(r.window_samples));
}

StationaryDetector::~StationaryDetector() = default;
StationaryDetector::StationaryDetector(StationaryDetector&&) noexcept = default;
StationaryDetector& StationaryDetector::operator=(StationaryDetector&&) noexcept = default;

void StationaryDetector::add(const Eigen::Ref<const Eigen::VectorXd>& t_s,
                             const Eigen::Ref<const Samples3>& acc,
                             const Eigen::Ref<const Samples3>& gyr) {
  Impl& d = *impl_;
  MOVA_ENSURE(!d.finished, "StationaryDetector::add after finish");
  const Eigen::Index m = t_s.size();
  const bool use_acc = !d.acc_axes.empty();
  const bool use_gyr = d.gyr_norm.has_value();
  for (const auto& [samples, used] : {std::pair{&acc, use_acc}, std::pair{&gyr, use_gyr}}) {
    if ((used && samples->rows() != m) || (!used && samples->rows() != 0)) {
      throw InputError("sensor has " + std::to_string(samples->rows()) + " samples but there are " +
                           std::to_string(m) + " time stamps",
                       Location{}, "pass acc and gyr with one row per time stamp (or 0 rows)");
    }
  }
  for (Eigen::Index k = 0; k < m; ++k) {
    const double t = t_s[k];
    const double before = k > 0 ? t_s[k - 1] : d.last_t;
    if (!std::isfinite(t) || (d.received + k > 0 && !(t > before))) {
      throw InputError("time stamp " + std::to_string(t) +
                           " s is not finite or not after the one "
                           "before it (" +
                           std::to_string(before) + " s)",
                       Location{{}, {}, {}, "t_s", d.received + k},
                       "sort the samples and drop duplicated time stamps");
    }
  }
  constexpr const char* kFix = "interpolate or drop the missing samples before detecting rest";
  if (use_acc) require_finite(acc, "the accelerometer", kFix, "acc_", d.received);
  if (use_gyr) require_finite(gyr, "the gyroscope", kFix, "gyr_", d.received);
  for (Eigen::Index k = 0; k < m; ++k) {
    d.t_pending.push_back(t_s[k]);
    if (use_gyr) {
      d.gyr_norm->push(norm3(gyr, k));
      if (d.track_gyr) d.gyr_pending.emplace_back(gyr.row(k).transpose());
    }
    if (use_acc) {
      for (int a = 0; a < 3; ++a) d.acc_axes[static_cast<std::size_t>(a)].push(acc(k, a));
    }
  }
  if (m > 0) d.last_t = t_s[m - 1];
  d.received += m;
  d.drain(false);
}

StationaryResult StationaryDetector::finish() {
  Impl& d = *impl_;
  MOVA_ENSURE(!d.finished, "StationaryDetector::finish twice");
  if (d.received < 2) {
    throw InputError("fewer than 2 samples", Location{}, "give a longer recording");
  }
  d.drain(true);
  if (d.in_run) d.close_run(d.received);
  if (d.have_last) d.emit(d.last, d.last_gyr);
  d.finished = true;
  StationaryResult r = std::move(d.result);
  if (d.keep_per_sample) {
    if (r.used_gyr) {
      r.gyr_norm_std = Eigen::Map<const Eigen::VectorXd>(
          d.per_sample_gyr_std.data(), static_cast<Eigen::Index>(d.per_sample_gyr_std.size()));
    }
    if (r.used_acc) {
      r.acc_std = Eigen::Map<const Eigen::VectorXd>(
          d.per_sample_acc_std.data(), static_cast<Eigen::Index>(d.per_sample_acc_std.size()));
    }
  }
  return r;
}

const std::optional<AxisStatistics>& StationaryDetector::longest_gyr_statistics() const {
  return impl_->longest_gyr;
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
