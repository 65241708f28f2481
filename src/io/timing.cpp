#include "mova/io/timing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <utility>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "mova/core/format.hpp"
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

// Nine significant digits: a rate or a span read from time stamps, without their rounding noise.
std::string number(double value) { return format_number(value, 9); }

std::string span_text(const TimeGap& gap) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3f–%.3f s", gap.begin_s, gap.end_s);
  return text;
}

// The sensor matrices of a recording with their names ("acc", "gyr2", ...).
struct NamedSamples {
  std::string name;
  const Samples3* samples;
};
std::vector<NamedSamples> sensor_matrices(const Recording& recording) {
  std::vector<NamedSamples> out;
  const bool numbered = recording.imus.size() > 1;
  for (std::size_t i = 0; i < recording.imus.size(); ++i) {
    const ImuSamples& imu = recording.imus[i];
    const std::string n = numbered ? std::to_string(i + 1) : "";
    for (const auto& [word, m] :
         {std::pair{"acc", &imu.acc}, std::pair{"gyr", &imu.gyr}, std::pair{"mag", &imu.mag}}) {
      if (m->rows() > 0) out.push_back({std::string(word) + n, m});
    }
  }
  return out;
}

// The first sample at which a sensor is NaN (in a gap of its own stream), described.
struct Missing {
  std::string what;
  std::string column;
  Eigen::Index sample = 0;
};
std::optional<Missing> first_missing(const Recording& recording) {
  for (const NamedSamples& s : sensor_matrices(recording)) {
    for (Eigen::Index k = 0; k < s.samples->rows(); ++k) {
      if (s.samples->row(k).allFinite()) continue;
      Eigen::Index end = k;
      while (end < s.samples->rows() && !s.samples->row(end).allFinite()) ++end;
      char what[160];
      std::snprintf(what, sizeof what, "%s has no samples from %.3f s to %.3f s (a gap of its own)",
                    s.name.c_str(), recording.t_s(k), recording.t_s(end - 1));
      return Missing{what, s.name, k};
    }
  }
  return std::nullopt;
}

}  // namespace

void TimingOptions::validate() const {
  using mova::detail::require_option;
  require_option(regular_tolerance > 0.0 && regular_tolerance < 1.0,
                 "TimingOptions::regular_tolerance", "in (0, 1)", regular_tolerance,
                 "use e.g. 0.05 (a step within 5 % of the median period is regular)");
  require_option(std::isfinite(gap_periods) && gap_periods > 1.0, "TimingOptions::gap_periods",
                 "finite and > 1", gap_periods, "use e.g. 5 median periods");
  require_option(saturation_min_run >= 2, "TimingOptions::saturation_min_run", ">= 2",
                 static_cast<double>(saturation_min_run), "use e.g. 3 samples");
}

namespace {

constexpr std::size_t kMaxDistinctSteps = std::size_t{1} << 18;

// The same messages as require_increasing, with the sample's index in the whole stream.
void check_next_stamp(double t, double previous, bool first, Eigen::Index sample) {
  auto fail = [&](const std::string& message) {
    throw InputError(message, Location{{}, {}, {}, "t_s", sample},
                     "sort the samples by time, drop duplicated samples, or split the recording "
                     "where the clock was reset");
  };
  if (!std::isfinite(t)) fail("non-finite time stamp (" + number(t) + ") in the time stamps");
  if (!first && !(t > previous)) {
    fail(std::string(t == previous ? "repeated" : "decreasing") + " time stamp (" + number(t) +
         " s after " + number(previous) +
         " s) in the time stamps: time stamps must increase "
         "strictly");
  }
}

}  // namespace

StreamTimingAccumulator::StreamTimingAccumulator(const TimingOptions& options) : options_(options) {
  options_.validate();
}

void StreamTimingAccumulator::add(const Eigen::Ref<const Eigen::VectorXd>& t_s, bool skip_seen) {
  for (Eigen::Index k = 0; k < t_s.size(); ++k) {
    const double t = t_s(k);
    if (skip_seen && samples_ > 0 && t <= last_s_) continue;
    check_next_stamp(t, last_s_, samples_ == 0, samples_);
    if (samples_ == 0) {
      first_s_ = t;
    } else {
      add_step(t - last_s_, samples_, last_s_, t);
    }
    last_s_ = t;
    ++samples_;
  }
}

void StreamTimingAccumulator::add_step(double dt, Eigen::Index sample, double begin_s,
                                       double end_s) {
  const Eigen::Index steps = sample;  // steps so far, this one included
  min_dt_ = steps == 1 ? dt : std::min(min_dt_, dt);
  max_dt_ = steps == 1 ? dt : std::max(max_dt_, dt);
  const double key = quantum_ == 0.0 ? dt : std::round(dt / quantum_) * quantum_;
  if (last_count_ != nullptr && key == last_key_) {
    ++*last_count_;
  } else {
    last_count_ = &++counts_[key];
    last_key_ = key;
  }
  if (dt > candidate_threshold_) candidates_.push_back(Candidate{sample, dt, begin_s, end_s});
  if (counts_.size() > kMaxDistinctSteps) coarsen();
  if (steps >= next_refresh_) refresh_threshold();
}

// Every gap is longer than gap_periods final median periods; kept are the steps longer than
// half that many periods of the median so far, which the final median is unlikely to undercut
// by half (the median of the first steps is only checked later, once 1024 are in).
void StreamTimingAccumulator::refresh_threshold() {
  candidate_threshold_ = 0.5 * options_.gap_periods * median_step();
  std::erase_if(candidates_, [this](const Candidate& c) { return !(c.dt > candidate_threshold_); });
  next_refresh_ *= 2;
}

void StreamTimingAccumulator::coarsen() {
  if (quantum_ == 0.0) quantum_ = std::ldexp(1.0, std::ilogb(median_step()) - 30);
  while (counts_.size() > kMaxDistinctSteps / 2) {
    quantum_ *= 2.0;
    std::unordered_map<double, Eigen::Index> merged;
    for (const auto& [dt, count] : counts_) merged[std::round(dt / quantum_) * quantum_] += count;
    counts_ = std::move(merged);
  }
  last_count_ = nullptr;
}

// The median of the steps counted: the middle one, or the mean of the two middle ones, as
// detail::median gives for the list of steps.
double StreamTimingAccumulator::median_step() const {
  std::vector<std::pair<double, Eigen::Index>> sorted(counts_.begin(), counts_.end());
  std::sort(sorted.begin(), sorted.end());
  Eigen::Index total = 0;
  for (const auto& entry : sorted) total += entry.second;
  MOVA_ENSURE(total > 0, "median of no steps");
  const Eigen::Index mid = total / 2;  // 0-based rank of the upper middle step
  auto at_rank = [&](Eigen::Index rank) {
    Eigen::Index seen = 0;
    for (const auto& [dt, count] : sorted) {
      seen += count;
      if (rank < seen) return dt;
    }
    return sorted.back().first;
  };
  const double upper = at_rank(mid);
  if (total % 2 == 1) return upper;
  return 0.5 * (at_rank(mid - 1) + upper);
}

StreamTiming StreamTimingAccumulator::finish(std::string sensor, std::string source) const {
  MOVA_ENSURE(samples_ >= 2, "StreamTimingAccumulator::finish needs two time stamps");
  StreamTiming timing;
  timing.sensor = std::move(sensor);
  timing.source = std::move(source);
  timing.samples = samples_;
  timing.first_s = first_s_;
  timing.last_s = last_s_;
  timing.median_dt_s = median_step();
  timing.min_dt_s = min_dt_;
  timing.max_dt_s = max_dt_;
  timing.median_rate_hz = 1.0 / timing.median_dt_s;
  const double gap_dt = options_.gap_periods * timing.median_dt_s;
  // Regularity of the steps between gaps: a gap is reported as one, not as irregularity.
  timing.regular = true;
  for (const auto& entry : counts_) {
    const double d = entry.first;
    if (!(std::abs(d - timing.median_dt_s) <= options_.regular_tolerance * timing.median_dt_s ||
          d > gap_dt)) {
      timing.regular = false;
    }
  }
  if (quantum_ != 0.0) {
    // Counted on a grid: the extremes are exact, and decide for the steps they are.
    for (const double d : {min_dt_, max_dt_}) {
      if (!(std::abs(d - timing.median_dt_s) <= options_.regular_tolerance * timing.median_dt_s ||
            d > gap_dt)) {
        timing.regular = false;
      }
    }
  }
  for (const Candidate& c : candidates_) {
    if (c.dt > gap_dt) timing.gaps.push_back(TimeGap{c.sample, c.dt, c.begin_s, c.end_s});
  }
  return timing;
}

Eigen::Index StreamTimingAccumulator::gaps_not_located() const {
  if (samples_ < 2 || quantum_ != 0.0) return 0;
  const double gap_dt = options_.gap_periods * median_step();
  Eigen::Index longer = 0;
  for (const auto& [dt, count] : counts_) longer += dt > gap_dt ? count : 0;
  Eigen::Index kept = 0;
  for (const Candidate& c : candidates_) kept += c.dt > gap_dt ? 1 : 0;
  return longer - kept;
}

StreamTiming analyse_stream(const Eigen::VectorXd& t_s, std::string sensor, std::string source,
                            const TimingOptions& options) {
  options.validate();
  MOVA_ENSURE(t_s.size() >= 2, "analyse_stream needs two time stamps");
  StreamTimingAccumulator accumulator(options);
  accumulator.add(t_s);
  return accumulator.finish(std::move(sensor), std::move(source));
}

double StreamTiming::longest_gap_s() const {
  double longest = 0.0;
  for (const TimeGap& gap : gaps) longest = std::max(longest, gap.duration_s);
  return longest;
}

double StreamTiming::total_gap_s() const {
  double total = 0.0;
  for (const TimeGap& gap : gaps) total += gap.duration_s;
  return total;
}

std::string StreamTiming::summary_line() const {
  std::ostringstream out;
  out.precision(6);
  out << (sensor == "all" ? std::string("all sensors") : sensor);
  if (!source.empty() && sensor != "all") out << " (" << source << ")";
  out << ": " << samples << " samples, " << median_rate_hz << " Hz, "
      << (regular ? "regular" : "irregular") << ", ";
  if (gaps.empty()) {
    out << "no gaps";
    return out.str();
  }
  out << gaps.size() << " gap(s), longest " << longest_gap_s() << " s, " << total_gap_s()
      << " s in all:";
  constexpr std::size_t kShown = 3;
  char span[80];
  for (std::size_t i = 0; i < std::min(kShown, gaps.size()); ++i) {
    std::snprintf(span, sizeof span, "%s %.3f–%.3f s", i == 0 ? "" : ",", gaps[i].begin_s,
                  gaps[i].end_s);
    out << span;
  }
  if (gaps.size() > kShown) out << " and " << gaps.size() - kShown << " more";
  return out.str();
}

ClippingAccumulator::ClippingAccumulator(double min_range, std::size_t min_run)
    : min_range_(min_range), min_run_(min_run) {
  MOVA_ENSURE(min_run >= 2, "ClippingAccumulator: min_run >= 2");
}

void ClippingAccumulator::close(Axis& axis, const Run& run, std::size_t min_run) {
  if (run.length == 0) return;
  if (run.value == axis.hi) {
    axis.hi_longest = std::max(axis.hi_longest, run.length);
    if (run.length >= static_cast<Eigen::Index>(min_run)) axis.hi_runs.push_back(run);
  }
  if (run.value == axis.lo) {
    axis.lo_longest = std::max(axis.lo_longest, run.length);
    if (run.length >= static_cast<Eigen::Index>(min_run)) axis.lo_runs.push_back(run);
  }
  if (run.length < 2) return;
  // The three values held longest, one entry each: the longest hold of any value but the two
  // final extremes is among them. A value dropped here was held for no longer than the three
  // kept, whose shortest only grows, so a later, longer run of it re-enters with its longest.
  for (Run& hold : axis.holds) {
    if (hold.value == run.value) {
      hold.length = std::max(hold.length, run.length);
      return;
    }
  }
  if (axis.holds.size() < 3) {
    axis.holds.push_back(run);
    return;
  }
  auto shortest = std::min_element(axis.holds.begin(), axis.holds.end(),
                                   [](const Run& a, const Run& b) { return a.length < b.length; });
  if (run.length > shortest->length) *shortest = run;
}

void ClippingAccumulator::add(const Eigen::Ref<const Samples3>& samples) {
  for (Eigen::Index a = 0; a < 3; ++a) {
    Axis& axis = axes_[static_cast<std::size_t>(a)];
    for (Eigen::Index k = 0; k < samples.rows(); ++k) {
      const double x = samples(k, a);
      if (axis.open.length > 0 && x == axis.open.value) {
        ++axis.open.length;
        continue;
      }
      close(axis, axis.open, min_run_);
      // A new extreme: the runs at the old one are not at the channel's extreme.
      if (x > axis.hi) {
        axis.hi = x;
        axis.hi_longest = 0;
        axis.hi_runs.clear();
      }
      if (x < axis.lo) {
        axis.lo = x;
        axis.lo_longest = 0;
        axis.lo_runs.clear();
      }
      axis.open = Run{x, samples_ + k, 1};
    }
  }
  samples_ += samples.rows();
}

std::vector<ClippingAccumulator::Axis> ClippingAccumulator::closed() const {
  std::vector<Axis> axes = axes_;
  for (Axis& axis : axes) {
    close(axis, axis.open, min_run_);
    axis.open.length = 0;
  }
  return axes;
}

ClippingLevels ClippingAccumulator::levels() const {
  ClippingLevels levels;
  if (samples_ == 0) return levels;
  const std::vector<Axis> axes = closed();
  for (Eigen::Index a = 0; a < 3; ++a) {
    const Axis& axis = axes[static_cast<std::size_t>(a)];
    // A constant channel (a sensor at rest, an unused axis) says nothing about clipping.
    if (axis.hi == axis.lo) continue;
    Eigen::Index hold = 0;
    for (const Run& run : axis.holds) {
      if (run.value != axis.hi && run.value != axis.lo) hold = std::max(hold, run.length);
    }
    const Eigen::Index required =
        std::max<Eigen::Index>(static_cast<Eigen::Index>(min_run_), hold + 1);
    if (axis.hi != 0.0 && std::abs(axis.hi) >= min_range_ && axis.hi_longest >= required) {
      levels.upper(a) = axis.hi;
    }
    if (axis.lo != 0.0 && std::abs(axis.lo) >= min_range_ && axis.lo_longest >= required) {
      levels.lower(a) = axis.lo;
    }
  }
  return levels;
}

std::vector<SaturationRun> ClippingAccumulator::runs(std::size_t imu,
                                                     std::string_view sensor) const {
  std::vector<SaturationRun> out;
  if (samples_ == 0) return out;
  const ClippingLevels clip = levels();
  const std::vector<Axis> axes = closed();
  for (Eigen::Index a = 0; a < 3; ++a) {
    const Axis& axis = axes[static_cast<std::size_t>(a)];
    const std::string channel = std::string(sensor) + "_" + static_cast<char>('x' + a);
    if (std::isfinite(clip.upper(a))) {
      for (const Run& run : axis.hi_runs) {
        out.push_back(SaturationRun{imu, channel, run.first, run.length, run.value});
      }
    }
    if (std::isfinite(clip.lower(a))) {
      for (const Run& run : axis.lo_runs) {
        out.push_back(SaturationRun{imu, channel, run.first, run.length, run.value});
      }
    }
  }
  return out;
}

TimingAccumulator::TimingAccumulator(const TimingOptions& options)
    : options_(options), merged_(options) {}

void TimingAccumulator::add(const Recording& block) {
  if (!started_) {
    started_ = true;
    source_ = block.provenance.source;
    for (const SensorStream& stream : block.streams) {
      stream_names_.emplace_back(stream.sensor, stream.source);
      streams_.emplace_back(options_);
    }
    for (std::size_t i = 0; i < block.imus.size(); ++i) {
      const ImuSamples& imu = block.imus[i];
      // Raw counts have no known range: no floor then.
      const double acc_floor = imu.acc_unit == AccUnit::kCounts ? 0.0 : kMinAccRange_m_s2;
      const double gyr_floor = imu.gyr_unit == GyrUnit::kCounts ? 0.0 : kMinGyrRange_rad_s;
      const std::size_t run = options_.saturation_min_run;
      if (imu.has_acc()) channels_.push_back({i, "acc", ClippingAccumulator(acc_floor, run)});
      if (imu.has_gyr()) channels_.push_back({i, "gyr", ClippingAccumulator(gyr_floor, run)});
      if (imu.has_mag()) channels_.push_back({i, "mag", ClippingAccumulator(0.0, run)});
    }
  }
  MOVA_ENSURE(block.streams.size() == streams_.size(),
              "TimingAccumulator: every block has the streams of the first");
  merged_.add(block.t_s);
  for (std::size_t s = 0; s < streams_.size(); ++s) {
    streams_[s].add(block.streams[s].t_s, /*skip_seen=*/true);
  }
  for (Channel& channel : channels_) {
    const ImuSamples& imu = block.imus.at(channel.imu);
    const Samples3& samples = channel.sensor == "acc"   ? imu.acc
                              : channel.sensor == "gyr" ? imu.gyr
                                                        : imu.mag;
    channel.clipping.add(samples);
  }
}

TimingReport TimingAccumulator::finish() const {
  if (merged_.samples() < 2) {
    throw InputError("the recording has " + std::to_string(merged_.samples()) + " sample(s)",
                     Location{source_, {}, {}, {}, {}},
                     "a time analysis needs at least two samples");
  }
  StreamTiming merged = merged_.finish("all", source_);
  TimingReport report;
  report.samples = merged.samples;
  report.median_dt_s = merged.median_dt_s;
  report.min_dt_s = merged.min_dt_s;
  report.max_dt_s = merged.max_dt_s;
  report.median_rate_hz = merged.median_rate_hz;
  report.regular = merged.regular;
  report.gaps = merged.gaps;
  if (streams_.empty()) {
    report.streams.push_back(std::move(merged));
  } else {
    for (std::size_t s = 0; s < streams_.size(); ++s) {
      if (streams_[s].samples() < 2) continue;  // cropped to one sample: nothing to time
      report.streams.push_back(streams_[s].finish(stream_names_[s].first, stream_names_[s].second));
    }
  }
  for (const Channel& channel : channels_) {
    for (SaturationRun& run : channel.clipping.runs(channel.imu, channel.sensor)) {
      report.saturation.push_back(std::move(run));
    }
  }
  return report;
}

Eigen::Index TimingAccumulator::gaps_not_located() const {
  Eigen::Index missed = merged_.gaps_not_located();
  for (const StreamTimingAccumulator& stream : streams_) missed += stream.gaps_not_located();
  return missed;
}

TimingReport analyse_timing(const Recording& recording, const TimingOptions& options) {
  options.validate();
  require_time_stamps(recording);
  TimingAccumulator accumulator(options);
  accumulator.add(recording);
  return accumulator.finish();
}

std::string TimingReport::brief_report() const {
  std::ostringstream out;
  out.precision(6);
  const bool one_time_base = streams.size() == 1 && streams.front().sensor == "all";
  if (one_time_base) {
    out << streams.front().summary_line() << "\n";
  } else {
    for (const StreamTiming& stream : streams) out << stream.summary_line() << "\n";
  }
  out << (one_time_base ? "  " : "merged onto one time base: ") << samples
      << " samples, median rate " << median_rate_hz << " Hz (dt " << median_dt_s * 1e3
      << " ms, min " << min_dt_s * 1e3 << " ms, max " << max_dt_s * 1e3 << " ms)";
  if (!one_time_base) out << ", " << gaps.size() << " gap(s)";
  out << "\n";
  out << saturation.size() << " possible saturation run(s)";
  for (const SaturationRun& run : saturation) {
    out << "\n  IMU " << run.imu + 1 << " " << run.channel << ": " << run.length << " samples at "
        << run.value << " from sample " << run.first_sample;
  }
  out << "\n";
  return out.str();
}

bool ClippingLevels::any() const {
  return upper.array().isFinite().any() || lower.array().isFinite().any();
}

double ClippingLevels::largest_magnitude() const {
  double largest = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (std::isfinite(upper(a))) largest = std::max(largest, std::abs(upper(a)));
    if (std::isfinite(lower(a))) largest = std::max(largest, std::abs(lower(a)));
  }
  return largest;
}

ClippingLevels clipping_levels(const Samples3& samples, double min_range, std::size_t min_run) {
  MOVA_ENSURE(min_run >= 2, "clipping_levels: min_run >= 2");
  ClippingAccumulator accumulator(min_range, min_run);
  accumulator.add(samples);
  return accumulator.levels();
}

std::vector<bool> clipped_samples(const Samples3& samples, const ClippingLevels& levels) {
  std::vector<bool> hit(static_cast<std::size_t>(samples.rows()), false);
  for (Eigen::Index k = 0; k < samples.rows(); ++k) {
    hit[static_cast<std::size_t>(k)] =
        (samples.row(k).transpose().array() >= levels.upper.array()).any() ||
        (samples.row(k).transpose().array() <= levels.lower.array()).any();
  }
  return hit;
}

double default_resample_rate_hz(const Recording& recording) {
  require_time_stamps(recording);
  return std::max(1.0, std::round(1.0 / detail::time_steps(recording.t_s, kGapPeriods).median_dt));
}

Recording resample(const Recording& recording, double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw ConfigError("the resampling rate (ReadOptions::rate_hz) must be finite and > 0 Hz, got " +
                      number(rate_hz));
  }
  require_time_stamps(recording);
  // Interpolating across a gap would invent the samples that are missing.
  const detail::TimeSteps steps = detail::time_steps(recording.t_s, kGapPeriods);
  if (!steps.gaps.empty()) {
    const TimeGap& gap = steps.gaps.front();
    throw InputError("cannot resample across a gap of " + number(gap.duration_s) + " s (" +
                         span_text(gap) + "): the interpolated samples would be invented",
                     Location{recording.provenance.source, {}, {}, "t_s", gap.sample},
                     "split the recording at its gaps (io::split) and resample each part");
  }
  if (const auto missing = first_missing(recording)) {
    throw InputError(
        "cannot resample: " + missing->what +
            ": the interpolated samples would be "
            "invented",
        Location{recording.provenance.source, {}, {}, missing->column, missing->sample},
        "split the recording at its gaps (io::split) and resample each part");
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
    throw ConfigError(
        "resampling at " + number(rate_hz) + " Hz over the recording's span of " + number(span) +
        " s gives " + number(count) +
        " sample; at least 2 are needed. Fix: choose a rate (ReadOptions::rate_hz) above " +
        number(1.0 / span) + " Hz");
  }
  if (count > limit) {
    throw ConfigError("resampling at " + number(rate_hz) + " Hz over the recording's span of " +
                      number(span) + " s gives " + number(count) + " samples, more than the " +
                      number(limit) + " allowed (the larger of 1e6 and " + number(kMaxUpsampling) +
                      " × the " + std::to_string(n_in) + " samples read, at most " +
                      number(kMaxResampledSamples) +
                      "). Fix: choose a rate (ReadOptions::rate_hz) of at most " +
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

void require_no_gaps(const Recording& recording, double gap_periods, std::string_view fix) {
  require_time_stamps(recording);
  TimingOptions options;
  options.gap_periods = gap_periods;
  const TimingReport report = analyse_timing(recording, options);
  std::vector<const StreamTiming*> gapped;
  for (const StreamTiming& stream : report.streams) {
    if (!stream.gaps.empty()) gapped.push_back(&stream);
  }
  // The common time base has the gaps of the first stream and of the trimming; a gap there
  // that no stream explains (one CSV file) is reported as the recording's.
  if (gapped.empty() && report.gaps.empty()) return;
  std::string what;
  Location where{recording.provenance.source, {}, {}, "t_s", {}};
  if (!gapped.empty()) {
    const StreamTiming& s = *gapped.front();
    const TimeGap& gap = s.gaps.front();
    what = (s.sensor == "all" ? std::string("the recording") : s.sensor + " (" + s.source + ")") +
           " has a gap of " + number(gap.duration_s) + " s, " + span_text(gap) + " (" +
           std::to_string(s.gaps.size()) + " gap(s), " + number(s.total_gap_s()) + " s in all)";
    for (std::size_t i = 1; i < gapped.size(); ++i) {
      what += "; " + gapped[i]->sensor + " (" + gapped[i]->source + ") has " +
              std::to_string(gapped[i]->gaps.size()) + " gap(s), the first " +
              span_text(gapped[i]->gaps.front());
    }
    // A sensor's own stream is named by its file (an export's) and the message; its sample
    // index is not one of the recording's: left out then.
    if (s.sensor == "all") {
      where.sample = gap.sample;
    } else {
      where.column_name.clear();
      const std::filesystem::path source(recording.provenance.source);
      if (source.filename() != s.source) where.file = (source / s.source).string();
    }
  } else {
    const TimeGap& gap = report.gaps.front();
    what = "the recording has a gap of " + number(gap.duration_s) + " s, " + span_text(gap);
    where.sample = gap.sample;
  }
  throw InputError(what, where, std::string(fix.empty() ? detail::kGapFix : fix));
}

Recording merge_streams(const std::vector<Recording>& parts, double gap_periods) {
  MOVA_ENSURE(!parts.empty(), "merge_streams needs at least one part");
  struct Part {
    const Recording* recording;
    std::string sensor;
    const Samples3* samples;
  };
  std::vector<Part> named;
  for (const Recording& part : parts) {
    MOVA_ENSURE(part.imus.size() == 1, "merge_streams: each part has one IMU");
    require_time_stamps(part);
    const ImuSamples& imu = part.imus[0];
    MOVA_ENSURE(imu.has_acc() + imu.has_gyr() + imu.has_mag() == 1,
                "merge_streams: each part has one sensor");
    named.push_back(imu.has_acc()   ? Part{&part, "acc", &imu.acc}
                    : imu.has_gyr() ? Part{&part, "gyr", &imu.gyr}
                                    : Part{&part, "mag", &imu.mag});
  }
  const Recording& base = parts.front();
  double lo = base.t_s(0);
  double hi = base.t_s(base.size() - 1);
  for (const Recording& part : parts) {
    lo = std::max(lo, part.t_s(0));
    hi = std::min(hi, part.t_s(part.size() - 1));
  }
  Eigen::Index first = 0;
  while (first < base.size() && base.t_s(first) < lo) ++first;
  Eigen::Index last = base.size() - 1;
  while (last >= 0 && base.t_s(last) > hi) --last;
  // The streams of one multi-rate file are named by their sensor, the files of an export by
  // their names.
  const bool one_file = std::all_of(parts.begin(), parts.end(), [&](const Recording& part) {
    return part.provenance.source == base.provenance.source;
  });
  const std::string source =
      one_file ? base.provenance.source
               : std::filesystem::path(base.provenance.source).parent_path().string();
  if (last - first + 1 < 2) {
    throw InputError(one_file ? "the sensors of the file do not overlap in time"
                              : "the sensor files do not overlap in time",
                     Location{source, {}, {}, {}, {}}, "record all sensors in the same session");
  }
  auto file_name = [](const Recording& r) {
    return std::filesystem::path(r.provenance.source).filename().string();
  };
  auto label = [&](const Part& part) {
    return one_file ? part.sensor : file_name(*part.recording);
  };
  Recording out;
  out.provenance.source = source;
  out.t_s = base.t_s.segment(first, last - first + 1);
  out.imus.resize(1);
  ImuSamples& imu = out.imus[0];
  for (const Part& part : named) {
    const Recording& from = *part.recording;
    Samples3 merged;
    if (&part == &named.front()) {
      merged = part.samples->middleRows(first, out.size());
    } else {
      merged = detail::interpolate_rows(from.t_s, *part.samples, out.t_s);
      // No sensor is interpolated across a gap of its own: NaN strictly inside each one.
      const detail::TimeSteps steps = detail::time_steps(from.t_s, gap_periods);
      Eigen::Index k = 0;
      for (const TimeGap& gap : steps.gaps) {
        while (k < out.size() && out.t_s(k) <= gap.begin_s) ++k;
        for (; k < out.size() && out.t_s(k) < gap.end_s; ++k) merged.row(k).setConstant(NAN);
      }
    }
    const ImuSamples& units = from.imus[0];
    if (part.sensor == "acc") {
      imu.acc = std::move(merged);
      imu.acc_unit = units.acc_unit;
    } else if (part.sensor == "gyr") {
      imu.gyr = std::move(merged);
      imu.gyr_unit = units.gyr_unit;
    } else {
      imu.mag = std::move(merged);
      imu.mag_unit = units.mag_unit;
    }
    for (const std::string& note : from.provenance.notes) {
      out.provenance.notes.push_back(label(part) + ": " + note);
    }
    if (&part != &named.front()) {
      out.provenance.notes.push_back(label(part) +
                                     " interpolated linearly onto the time stamps of " +
                                     label(named.front()) + " (never across a gap of its own)");
    }
    out.streams.push_back(SensorStream{part.sensor, file_name(from), from.t_s});
  }
  if (first > 0 || last < base.size() - 1) {
    char note[200];
    std::snprintf(note, sizeof note,
                  "trimmed to the time span all sensors cover, %.3f–%.3f s: %ld samples dropped "
                  "at the start, %ld at the end",
                  lo, hi, static_cast<long>(first), static_cast<long>(base.size() - 1 - last));
    out.provenance.notes.emplace_back(note);
  }
  out.nominal_rate_hz = base.nominal_rate_hz;
  return out;
}

Recording slice_samples(const Recording& recording, Eigen::Index begin, Eigen::Index end) {
  MOVA_ENSURE(0 <= begin && begin <= end && end <= recording.size(),
              "slice_samples: the range must lie inside the recording");
  const Eigen::Index n = end - begin;
  Recording out;
  out.t_s = recording.t_s.segment(begin, n);
  out.imus.resize(recording.imus.size());
  for (std::size_t i = 0; i < recording.imus.size(); ++i) {
    const ImuSamples& from = recording.imus[i];
    ImuSamples& imu = out.imus[i];
    imu =
        ImuSamples{Samples3(), Samples3(), Samples3(), from.acc_unit, from.gyr_unit, from.mag_unit};
    if (from.has_acc()) imu.acc = from.acc.middleRows(begin, n);
    if (from.has_gyr()) imu.gyr = from.gyr.middleRows(begin, n);
    if (from.has_mag()) imu.mag = from.mag.middleRows(begin, n);
  }
  for (const ExtraColumn& column : recording.extra) {
    out.extra.push_back(ExtraColumn{column.name, column.values.segment(begin, n)});
  }
  if (n > 0) {
    const double lo = out.t_s(0);
    const double hi = out.t_s(n - 1);
    for (const SensorStream& stream : recording.streams) {
      // With the stream's samples just outside the range, so that a gap across an end of the
      // range stays visible in the stream's own timing.
      const double* t = stream.t_s.data();
      const double* t_end = t + stream.t_s.size();
      const auto b = std::max<std::ptrdiff_t>(std::upper_bound(t, t_end, lo) - t - 1, 0);
      const auto e =
          std::min<std::ptrdiff_t>(std::lower_bound(t, t_end, hi) - t + 1, stream.t_s.size());
      out.streams.push_back(
          SensorStream{stream.sensor, stream.source, stream.t_s.segment(b, e - b)});
    }
  }
  out.nominal_rate_hz = recording.nominal_rate_hz;
  out.resampled = recording.resampled;
  out.provenance = recording.provenance;
  return out;
}

Recording crop(const Recording& recording, double from_s, double to_s) {
  if (std::isnan(from_s) || std::isnan(to_s) || !(from_s <= to_s)) {
    throw ConfigError(
        "the time range from_s .. to_s must be two numbers with from_s <= to_s, got " +
        number(from_s) + " .. " + number(to_s));
  }
  // An end of the range inside a gap of one sensor's stream moves to the gap's edge, as a
  // recording is trimmed at its start and end to the span every sensor covers.
  std::vector<std::string> moved;
  for (const SensorStream& stream : recording.streams) {
    if (stream.t_s.size() < 2) continue;
    for (const TimeGap& gap : detail::time_steps(stream.t_s, kGapPeriods).gaps) {
      const std::string where =
          stream.sensor + " (" + stream.source + ") has a gap " + span_text(gap);
      if (gap.begin_s < from_s && from_s < gap.end_s) {
        from_s = gap.end_s;
        moved.push_back("the range starts inside a gap: " + where + "; it starts at " +
                        number(from_s) + " s");
      }
      if (gap.begin_s < to_s && to_s < gap.end_s) {
        to_s = gap.begin_s;
        moved.push_back("the range ends inside a gap: " + where + "; it ends at " + number(to_s) +
                        " s");
      }
    }
  }
  const double* t = recording.t_s.data();
  const double* t_end = t + recording.size();
  const auto begin = std::lower_bound(t, t_end, from_s) - t;
  const auto end = std::upper_bound(t, t_end, to_s) - t;
  if (end - begin < 2) {
    throw InputError("the time range " + number(from_s) + " .. " + number(to_s) + " s holds " +
                         std::to_string(std::max<std::ptrdiff_t>(end - begin, 0)) +
                         " sample(s); the recording spans " +
                         (recording.size() > 0 ? number(recording.t_s(0)) + " .. " +
                                                     number(recording.t_s(recording.size() - 1))
                                               : std::string("nothing")) +
                         " s",
                     Location{recording.provenance.source, {}, {}, "t_s", {}},
                     "choose a range (ReadOptions::from_s and ReadOptions::to_s) inside the "
                     "recording, with at least two samples");
  }
  Recording out = slice_samples(recording, begin, end);
  if (begin > 0 || end < recording.size()) {
    char note[160];
    std::snprintf(note, sizeof note, "cropped to %.6g .. %.6g s: samples %ld to %ld of %ld kept",
                  from_s, to_s, static_cast<long>(begin), static_cast<long>(end - 1),
                  static_cast<long>(recording.size()));
    out.provenance.notes.emplace_back(note);
  }
  out.provenance.notes.insert(out.provenance.notes.end(), moved.begin(), moved.end());
  return out;
}

Recording drop_incomplete_samples(const Recording& recording) {
  const std::vector<NamedSamples> sensors = sensor_matrices(recording);
  std::vector<Eigen::Index> kept;
  kept.reserve(static_cast<std::size_t>(recording.size()));
  for (Eigen::Index k = 0; k < recording.size(); ++k) {
    if (std::all_of(sensors.begin(), sensors.end(),
                    [k](const NamedSamples& s) { return s.samples->row(k).allFinite(); })) {
      kept.push_back(k);
    }
  }
  if (static_cast<Eigen::Index>(kept.size()) == recording.size()) return recording;
  // Say which sensor was missing where, span by span.
  Recording out = recording;
  for (const NamedSamples& s : sensors) {
    std::string spans;
    Eigen::Index count = 0;
    std::size_t listed = 0;
    for (Eigen::Index k = 0; k < s.samples->rows();) {
      if (s.samples->row(k).allFinite()) {
        ++k;
        continue;
      }
      Eigen::Index end = k;
      while (end < s.samples->rows() && !s.samples->row(end).allFinite()) ++end;
      count += end - k;
      if (++listed <= 3) {
        char span[64];
        std::snprintf(span, sizeof span, "%s%.3f–%.3f s", spans.empty() ? "" : ", ",
                      recording.t_s(k), recording.t_s(end - 1));
        spans += span;
      }
      k = end;
    }
    if (count == 0) continue;
    if (listed > 3) spans += " and " + std::to_string(listed - 3) + " more";
    out.provenance.notes.push_back(std::to_string(count) + " samples left out where " + s.name +
                                   " has a gap of its own: " + spans);
  }
  const auto n = static_cast<Eigen::Index>(kept.size());
  out.t_s.resize(n);
  for (Eigen::Index j = 0; j < n; ++j)
    out.t_s(j) = recording.t_s(kept[static_cast<std::size_t>(j)]);
  auto take = [&](const auto& from, auto& to) {
    if (from.rows() == 0) return;
    to.resize(n, from.cols());
    for (Eigen::Index j = 0; j < n; ++j) to.row(j) = from.row(kept[static_cast<std::size_t>(j)]);
  };
  for (std::size_t i = 0; i < recording.imus.size(); ++i) {
    take(recording.imus[i].acc, out.imus[i].acc);
    take(recording.imus[i].gyr, out.imus[i].gyr);
    take(recording.imus[i].mag, out.imus[i].mag);
  }
  for (std::size_t c = 0; c < recording.extra.size(); ++c) {
    Eigen::MatrixXd column;
    take(Eigen::MatrixXd(recording.extra[c].values), column);
    out.extra[c].values = column.col(0);
  }
  return out;
}

std::vector<SampleSpan> contiguous_segments(const Recording& recording, double gap_periods) {
  std::vector<SampleSpan> segments;
  if (recording.size() < 2) {
    if (recording.size() == 1) segments.push_back({0, 1});
    return segments;
  }
  require_time_stamps(recording);
  Eigen::Index begin = 0;
  for (const TimeGap& gap : detail::time_steps(recording.t_s, gap_periods).gaps) {
    segments.push_back({begin, gap.sample});
    begin = gap.sample;
  }
  segments.push_back({begin, recording.size()});
  return segments;
}

void require_contiguous(const Recording& recording, std::string_view method) {
  const std::vector<SampleSpan> segments = contiguous_segments(recording);
  if (segments.size() <= 1) return;
  const Eigen::Index after = segments[1].begin;
  const TimeGap gap{after, recording.t_s(after) - recording.t_s(after - 1),
                    recording.t_s(after - 1), recording.t_s(after)};
  throw InputError(std::string(method) + " needs a contiguous recording; this one has a gap of " +
                       number(gap.duration_s) + " s, " + span_text(gap) + " (" +
                       std::to_string(segments.size()) + " contiguous segments)",
                   Location{recording.provenance.source, {}, {}, "t_s", after},
                   "keep a stretch without gaps (ReadOptions::from_s and ReadOptions::to_s), or "
                   "split the recording (io::split) and analyse each piece");
}

void SplitOptions::validate() const {
  mova::detail::require_non_negative(every_s, "SplitOptions::every_s",
                                     "give the piece length in s (0 = no cut by duration)");
  mova::detail::require_option(min_samples >= 2, "SplitOptions::min_samples", ">= 2",
                               static_cast<double>(min_samples), "use 2 samples or more");
}

std::vector<Recording> split(const Recording& recording, const SplitOptions& options) {
  options.validate();
  require_time_stamps(recording);
  Recording complete;
  if (options.at_gaps) {
    complete = drop_incomplete_samples(recording);
  } else {
    require_no_gaps(recording, TimingOptions{}.gap_periods,
                    "cut at the gaps as well (SplitOptions::at_gaps), or keep a stretch without "
                    "gaps (ReadOptions::from_s and ReadOptions::to_s)");
    complete = recording;
  }
  std::vector<SampleSpan> spans;
  for (const SampleSpan& segment : contiguous_segments(complete)) {
    if (options.every_s <= 0.0) {
      spans.push_back(segment);
      continue;
    }
    // Pieces of every_s from the start of each segment: [t0 + j·T, t0 + (j+1)·T).
    Eigen::Index begin = segment.begin;
    const double t0 = complete.t_s(segment.begin);
    while (begin < segment.end) {
      const auto piece = std::floor((complete.t_s(begin) - t0) / options.every_s);
      const double piece_end = t0 + (piece + 1.0) * options.every_s;
      Eigen::Index end = begin;
      while (end < segment.end && complete.t_s(end) < piece_end) ++end;
      spans.push_back({begin, end});
      begin = end;
    }
  }
  std::vector<Recording> pieces;
  Eigen::Index skipped = 0;
  for (const SampleSpan& span : spans) {
    if (span.size() < options.min_samples) {
      skipped += span.size();
      continue;
    }
    Recording piece = slice_samples(complete, span.begin, span.end);
    char note[160];
    std::snprintf(note, sizeof note, "piece %zu of a split: %.3f–%.3f s (%ld samples)",
                  pieces.size() + 1, piece.t_s(0), piece.t_s(piece.size() - 1),
                  static_cast<long>(piece.size()));
    piece.provenance.notes.emplace_back(note);
    pieces.push_back(std::move(piece));
  }
  if (pieces.empty()) {
    throw InputError(
        "no piece of the split has " + std::to_string(options.min_samples) + " samples or more",
        Location{recording.provenance.source, {}, {}, {}, {}},
        "cut into longer pieces (SplitOptions::every_s)");
  }
  if (skipped > 0) {
    pieces.front().provenance.notes.push_back(
        std::to_string(skipped) + " samples in pieces shorter than " +
        std::to_string(options.min_samples) + " samples were left out");
  }
  return pieces;
}

}  // namespace mova::io
