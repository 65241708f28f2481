#include "mova/io/timing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "text_table.hpp"

namespace mova::io {

namespace {

// A step longer than this many median periods is a gap that resampling refuses to bridge: the
// same threshold analyse_timing reports by default.
const double kGapPeriods = TimingOptions{}.gap_periods;
// Limits of a resampled grid: never more than this many samples, and never more than this
// factor times the input (beyond a floor of 1e6 samples, ~72 MB for 9 channels).
constexpr double kMaxResampledSamples = 1e9;
constexpr double kMaxUpsampling = 1000.0;

void require_two_samples(const Recording& recording) {
  if (recording.size() < 2) {
    throw InputError("the recording has " + std::to_string(recording.size()) + " sample(s)",
                     Location{recording.provenance.source, {}, {}, {}, {}},
                     "a time analysis needs at least two samples");
  }
}

// Two samples, finite and strictly increasing time stamps.
void require_time_stamps(const Recording& recording) {
  require_two_samples(recording);
  require_increasing(recording.t_s, "the recording's time stamps",
                     "sort the samples by time, drop duplicated samples, or split the recording "
                     "where the clock was reset",
                     Location{recording.provenance.source, {}, {}, "t_s", {}});
}

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

// Length of the longest run of identical consecutive samples in `column` whose value is not
// one of `excluded` (0 when no value repeats).
Eigen::Index longest_hold(const Eigen::Ref<const Eigen::VectorXd>& column, double excluded_a,
                          double excluded_b) {
  Eigen::Index longest = 0;
  for (Eigen::Index k = 0; k < column.size();) {
    Eigen::Index end = k + 1;
    while (end < column.size() && column(end) == column(k)) ++end;
    if (end - k > 1 && column(k) != excluded_a && column(k) != excluded_b) {
      longest = std::max(longest, end - k);
    }
    k = end;
  }
  return longest;
}

void find_saturation(const Samples3& samples, std::size_t imu, std::string_view sensor,
                     std::size_t min_run, std::vector<SaturationRun>& out) {
  if (samples.rows() == 0) return;
  for (Eigen::Index axis = 0; axis < 3; ++axis) {
    const auto column = samples.col(axis);
    // A constant channel (a sensor at rest, an unused axis) says nothing about clipping.
    if (column.maxCoeff() == column.minCoeff()) continue;
    // A sensor updated more slowly than the recording rate (e.g. BROAD's magnetometer) repeats
    // every value; only a run at a rail longer than any such hold elsewhere suggests clipping.
    const auto required =
        std::max<Eigen::Index>(static_cast<Eigen::Index>(min_run),
                               longest_hold(column, column.maxCoeff(), column.minCoeff()) + 1);
    // Both rails: ADCs clip at +max and at −max (or −max − 1 count), not at the same |value|.
    for (const double extreme : {column.maxCoeff(), column.minCoeff()}) {
      if (extreme == 0.0) continue;
      Eigen::Index k = 0;
      while (k < column.size()) {
        if (column(k) != extreme) {
          ++k;
          continue;
        }
        Eigen::Index end = k;
        while (end < column.size() && column(end) == extreme) ++end;
        if (end - k >= required) {
          out.push_back(SaturationRun{
              imu, std::string(sensor) + "_" + static_cast<char>('x' + axis), k, end - k, extreme});
        }
        k = end;
      }
    }
  }
}

}  // namespace

void TimingOptions::validate() const {
  if (!(regular_tolerance > 0.0 && regular_tolerance < 1.0)) {
    throw ConfigError("TimingOptions::regular_tolerance must be in (0, 1), got " +
                      std::to_string(regular_tolerance));
  }
  if (!(gap_periods > 1.0) || !std::isfinite(gap_periods)) {
    throw ConfigError("TimingOptions::gap_periods must be finite and > 1, got " +
                      std::to_string(gap_periods));
  }
  if (saturation_min_run < 2) {
    throw ConfigError("TimingOptions::saturation_min_run must be >= 2, got " +
                      std::to_string(saturation_min_run));
  }
}

TimingReport analyse_timing(const Recording& recording, const TimingOptions& options) {
  options.validate();
  require_time_stamps(recording);
  detail::TimeSteps steps = detail::time_steps(recording.t_s, options.gap_periods);
  const std::vector<double>& dt = steps.dt;
  TimingReport report;
  report.samples = recording.size();
  report.median_dt_s = steps.median_dt;
  report.min_dt_s = *std::min_element(dt.begin(), dt.end());
  report.max_dt_s = *std::max_element(dt.begin(), dt.end());
  report.median_rate_hz = 1.0 / report.median_dt_s;
  report.regular = std::all_of(dt.begin(), dt.end(), [&](double d) {
    return std::abs(d - report.median_dt_s) <= options.regular_tolerance * report.median_dt_s;
  });
  report.gaps = std::move(steps.gaps);
  for (std::size_t i = 0; i < recording.imus.size(); ++i) {
    const ImuSamples& imu = recording.imus[i];
    find_saturation(imu.acc, i, "acc", options.saturation_min_run, report.saturation);
    find_saturation(imu.gyr, i, "gyr", options.saturation_min_run, report.saturation);
    find_saturation(imu.mag, i, "mag", options.saturation_min_run, report.saturation);
  }
  return report;
}

std::string TimingReport::brief_report() const {
  std::ostringstream out;
  out.precision(6);
  out << samples << " samples, median rate " << median_rate_hz << " Hz (dt " << median_dt_s * 1e3
      << " ms, min " << min_dt_s * 1e3 << " ms, max " << max_dt_s * 1e3 << " ms), "
      << (regular ? "regular" : "irregular") << "\n";
  out << gaps.size() << " gap(s)";
  for (const TimeGap& gap : gaps)
    out << "\n  before sample " << gap.sample << ": " << gap.duration_s << " s";
  out << "\n" << saturation.size() << " possible saturation run(s)";
  for (const SaturationRun& run : saturation) {
    out << "\n  IMU " << run.imu + 1 << " " << run.channel << ": " << run.length << " samples at "
        << run.value << " from sample " << run.first_sample;
  }
  out << "\n";
  return out.str();
}

double default_resample_rate_hz(const Recording& recording) {
  require_time_stamps(recording);
  return std::max(1.0, std::round(1.0 / detail::time_steps(recording.t_s, kGapPeriods).median_dt));
}

Recording resample(const Recording& recording, double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw ConfigError("the resampling rate (--rate) must be finite and > 0 Hz, got " +
                      number(rate_hz));
  }
  require_time_stamps(recording);
  // Interpolating across a gap would invent the samples that are missing.
  const detail::TimeSteps steps = detail::time_steps(recording.t_s, kGapPeriods);
  if (!steps.gaps.empty()) {
    const TimeGap& gap = steps.gaps.front();
    throw InputError("cannot resample across a gap of " + number(gap.duration_s) +
                         " s: the interpolated samples would be invented",
                     Location{recording.provenance.source, {}, {}, "t_s", gap.sample},
                     "split the recording at the gap and resample each part");
  }
  const Eigen::Index n_in = recording.size();
  const double t0 = recording.t_s(0);
  const double t_end = recording.t_s(n_in - 1);
  const double span = t_end - t0;
  // The grid stays inside the recording: no extrapolation. The tolerance keeps the last sample
  // of a recording that is already on the grid despite rounding in span · rate. Counted in
  // double first, so that an absurd rate is refused instead of overflowing the integer.
  const double count = std::floor(span * rate_hz * (1.0 + 1e-12)) + 1.0;
  const double limit =
      std::min(kMaxResampledSamples, std::max(1e6, kMaxUpsampling * static_cast<double>(n_in)));
  if (!(count >= 2.0)) {
    throw ConfigError("resampling at " + number(rate_hz) + " Hz over the recording's span of " +
                      number(span) + " s gives " + number(count) +
                      " sample; at least 2 are needed. Fix: choose a rate (--rate) above " +
                      number(1.0 / span) + " Hz");
  }
  if (count > limit) {
    throw ConfigError("resampling at " + number(rate_hz) + " Hz over the recording's span of " +
                      number(span) + " s gives " + number(count) + " samples, more than the " +
                      number(limit) + " allowed (the larger of 1e6 and " + number(kMaxUpsampling) +
                      " × the " + std::to_string(n_in) + " samples read, at most " +
                      number(kMaxResampledSamples) + "). Fix: choose a rate (--rate) of at most " +
                      number(std::floor(limit / span)) + " Hz");
  }
  const auto n = static_cast<Eigen::Index>(count);
  Recording out;
  out.t_s.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    out.t_s(k) = std::min(t0 + static_cast<double>(k) / rate_hz, t_end);
  }
  out.imus.resize(recording.imus.size());
  for (std::size_t i = 0; i < recording.imus.size(); ++i) {
    const ImuSamples& from = recording.imus[i];
    ImuSamples& imu = out.imus[i];
    imu.acc_unit = from.acc_unit;
    imu.gyr_unit = from.gyr_unit;
    imu.mag_unit = from.mag_unit;
    for (const auto& [source, target] :
         {std::pair{&from.acc, &imu.acc}, std::pair{&from.gyr, &imu.gyr},
          std::pair{&from.mag, &imu.mag}}) {
      if (source->rows() > 0) *target = detail::interpolate_rows(recording.t_s, *source, out.t_s);
    }
  }
  for (const ExtraColumn& column : recording.extra) {
    out.extra.push_back(ExtraColumn{
        column.name, detail::interpolate_rows(recording.t_s, column.values, out.t_s).col(0)});
  }
  out.nominal_rate_hz = rate_hz;
  out.resampled = true;
  out.provenance = recording.provenance;
  char note[160];
  std::snprintf(note, sizeof note,
                "resampled by linear interpolation onto t0 + k / %.6g Hz (%ld samples, from %ld)",
                rate_hz, static_cast<long>(n), static_cast<long>(n_in));
  out.provenance.notes.emplace_back(note);
  return out;
}

}  // namespace mova::io
