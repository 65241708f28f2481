#include "mova/tremor/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/orientation/stream.hpp"
#include "mova/signal/welch.hpp"
#include "parts.hpp"

namespace mova::tremor {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using detail::kGapPeriods;

void warn(TremorAnalysis& out, const char* code, std::string message) {
  out.warnings.push_back(TremorWarning{code, std::move(message)});
}

std::string format(const char* fmt, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

// Largest relative deviation of a time step from the mean step.
double step_irregularity(const Eigen::VectorXd& t) {
  const Eigen::Index n = t.size();
  const double mean_dt = (t(n - 1) - t(0)) / static_cast<double>(n - 1);
  double worst = 0.0;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    worst = std::max(worst, std::abs(t(k + 1) - t(k) - mean_dt) / mean_dt);
  }
  return worst;
}

// The contiguous parts that are analysed: the recording itself when it is one regular part
// (no copy), else resampled copies.
struct Parts {
  std::vector<Recording> resampled;     // the parts' storage when resampled
  std::vector<const Recording*> parts;  // the parts, in time order

  [[nodiscard]] std::size_t size() const { return parts.size(); }
  [[nodiscard]] auto begin() const { return parts.begin(); }
  [[nodiscard]] auto end() const { return parts.end(); }
};

// Resample when asked or when the stamps are irregular; say so in the warnings. nullopt: the
// recording is regular as it is.
std::optional<Recording> regular_recording(const Recording& rec, const TremorOptions& o,
                                           TremorAnalysis& out) {
  const double irregular = step_irregularity(rec.t_s);
  const bool needed = irregular > o.signal.max_step_deviation_rel;
  const double rate_now =
      static_cast<double>(rec.size() - 1) / (rec.t_s(rec.size() - 1) - rec.t_s(0));
  const bool same_rate = std::abs(rate_now - o.resample_rate_hz) <= 1e-6 * rate_now;
  if (!needed && (o.resample_rate_hz == 0.0 || same_rate)) {
    out.rate_hz = rate_now;
    return std::nullopt;
  }
  const io::TimingReport timing = io::analyse_timing(rec);
  const double rate =
      o.resample_rate_hz > 0.0 ? o.resample_rate_hz : io::default_resample_rate_hz(rec);
  Recording regular = io::resample(rec, rate);
  out.resampled_hz = rate;
  out.rate_hz = rate;
  if (needed) {
    warn(out, "resampled",
         format("irregular time stamps (steps %.1f-%.1f ms): resampled onto %.0f Hz by linear "
                "interpolation before the analysis",
                1e3 * timing.min_dt_s, 1e3 * timing.max_dt_s, rate));
  } else {
    warn(out, "resampled", format("resampled onto %.0f Hz as requested", rate));
  }
  return regular;
}

// Moving RMS over a centred window of `window` samples (truncated at the ends).
Eigen::VectorXd moving_rms(const Eigen::VectorXd& x, Eigen::Index window) {
  const Eigen::Index n = x.size();
  const Eigen::Index half = window / 2;
  std::vector<double> prefix(static_cast<std::size_t>(n) + 1, 0.0);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    prefix[i + 1] = prefix[i] + x(k) * x(k);
  }
  Eigen::VectorXd out(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Index b = std::max<Eigen::Index>(0, k - half);
    const Eigen::Index e = std::min(n, k + half + 1);
    out(k) = std::sqrt(
        std::max(0.0, prefix[static_cast<std::size_t>(e)] - prefix[static_cast<std::size_t>(b)]) /
        static_cast<double>(e - b));
  }
  return out;
}

// Samples [begin, end) of a recording (one IMU; extra columns and streams are not needed
// here), copied row range by row range, never the whole recording.
Recording slice_recording(const Recording& rec, detail::IndexRange r) {
  Recording part;
  const Eigen::Index n = r.end - r.begin;
  part.t_s = rec.t_s.segment(r.begin, n);
  const ImuSamples& from = rec.imu();
  ImuSamples& to = part.imus.emplace_back();
  to.acc_unit = from.acc_unit;
  to.gyr_unit = from.gyr_unit;
  to.mag_unit = from.mag_unit;
  for (auto [source, target] : {std::pair{&from.acc, &to.acc}, std::pair{&from.gyr, &to.gyr},
                                std::pair{&from.mag, &to.mag}}) {
    if (source->rows() > 0) *target = source->middleRows(r.begin, n);
  }
  part.nominal_rate_hz = rec.nominal_rate_hz;
  part.resampled = rec.resampled;
  part.provenance = rec.provenance;
  return part;
}

// Rows of the orientation filter's blocks: a few MB, whatever the recording's length.
constexpr Eigen::Index kOrientationBlock = 65536;

// The orientation (the EKF, orientation::OrientationStream: the result of
// estimate_orientation()) of samples [begin, end of rec) of one contiguous part, fed to it in
// blocks; each quaternion goes to use(k, q_row) with k the sample of rec, so that no whole
// OrientationResult (89 bytes per sample, twice while it is assembled) is held. Its warnings
// go to out, after `where`.
template <class Use>
void stream_orientation(const Recording& rec, Eigen::Index begin,
                        const orientation::OrientationOptions& options, const std::string& where,
                        TremorAnalysis& out, Use&& use) {
  const Eigen::Index n = rec.size();
  Eigen::Index cursor = begin;
  orientation::OrientationStream stream(
      options, 0, [&rec, &cursor, n, &use](const orientation::OrientationRows& rows) {
        for (Eigen::Index i = 0; i < rows.size(); ++i) {
          // Rows arrive in time order; a left-out sample has none.
          while (cursor < n && rec.t_s(cursor) < rows.t_s(i)) ++cursor;
          if (cursor < n && rec.t_s(cursor) == rows.t_s(i)) use(cursor++, rows.q_ns.row(i));
        }
      });
  const auto each_block = [&](const auto& feed) {
    for (Eigen::Index b = begin; b < n; b += kOrientationBlock) {
      feed(slice_recording(rec, {b, std::min(n, b + kOrientationBlock)}));
    }
  };
  do {
    each_block([&stream](const Recording& block) { stream.survey(block); });
  } while (!stream.end_survey());
  each_block([&stream](const Recording& block) { stream.filter(block); });
  const orientation::OrientationResult summary = stream.finish();
  for (const std::string& w : summary.warnings) warn(out, "orientation", where + w);
}

// Orientation (the EKF) of every sample from the first rest that precedes the first
// cycle: the navigation frame is set by that pose (thesis 8.4). Samples before that rest belong
// to no cycle; they get the first estimate.
Quaternions orientation_from_first_rest(const Recording& rec,
                                        const orientation::OrientationOptions& options,
                                        const MovementCycle& first_cycle, TremorAnalysis& out) {
  const StationaryResult rests = detect_stationary(rec, options.stationary);
  const StationarySegment* rest = nullptr;
  if (!rests.segments.empty() && rests.segments.front().begin <= first_cycle.begin) {
    rest = &rests.segments.front();
  }
  if (rest == nullptr) {
    throw InputError(
        "no stationary period before the first cycle (" + format("%.2f s", first_cycle.start_s) +
            "): the navigation frame is set by the phone at rest on the table (thesis 8.4), and "
            "the rest detection (at least " +
            format("%.1f s", options.stationary.min_duration_s) + " still) finds none before it",
        Location{rec.provenance.source, {}, {}, {}, {}},
        "start the recording with the phone lying still on the table for about 2 s, or begin "
        "the first of the cycles given (TremorOptions::cycle_ranges) earlier");
  }
  const Eigen::Index b = rest->begin;
  // Only the quaternions are kept (not the whole OrientationResult); the samples before the
  // rest get its first estimate.
  Quaternions all(rec.size(), 4);
  all.setConstant(kNaN);
  stream_orientation(rec, b, options, "", out,
                     [&all](Eigen::Index k, const auto& q) { all.row(k) = q; });
  if (b > 0) all.topRows(b).rowwise() = all.row(b);
  return all;
}

std::string cycle_name(const MovementCycle& c, std::size_t index) {
  return "cycle " + std::to_string(index + 1) + format(" (%.2f-%.2f s)", c.start_s, c.end_s);
}

TremorSummary summarise(Hand hand, const std::vector<const CycleSignal*>& members,
                        const TremorOptions& o) {
  TremorSummary s;
  s.hand = hand;
  std::vector<Eigen::VectorXd> amplitudes;
  std::vector<Eigen::MatrixXd> positions;
  std::vector<Eigen::VectorXd> times;
  double kinetic = 0.0;
  double postural = 0.0;
  for (const CycleSignal* c : members) {
    s.cycles.push_back(c->cycle);
    const TremorSignal& ts = c->signal;
    amplitudes.push_back(ts.amplitude_m.segment(c->held_offset, c->held_count));
    positions.emplace_back(ts.p_t2d.middleRows(c->held_offset, c->held_count));
    times.push_back(ts.t_s.segment(c->held_offset, c->held_count));
    for (Eigen::Index k = c->held_offset; k < c->held_offset + c->held_count; ++k) {
      const double a2 = ts.amplitude_m(k) * ts.amplitude_m(k);
      if (ts.v_v.row(k).norm() >= o.postural_speed_m_s) {
        kinetic += a2;
        ++s.kinetic_samples;
      } else {
        postural += a2;
        ++s.postural_samples;
      }
    }
  }
  s.kinetic_rms_m =
      s.kinetic_samples > 0 ? std::sqrt(kinetic / static_cast<double>(s.kinetic_samples)) : kNaN;
  s.postural_rms_m =
      s.postural_samples > 0 ? std::sqrt(postural / static_cast<double>(s.postural_samples)) : kNaN;
  s.markov = bootstrap_markov_parameters(amplitudes, o.markov, o.bootstrap);
  s.frequency = estimate_tremor_frequency(positions, times, o.frequency);
  return s;
}

// The message of an InputError without its fix: where the fix names the task's cycles (record
// rests, give cycle ranges) it leads nowhere for a phone that is held throughout.
std::string without_fix(const InputError& e) {
  std::string message = e.what();
  if (const auto pos = message.rfind(". Fix: "); pos != std::string::npos) message.resize(pos);
  return message;
}

std::string part_name(const Recording& part) {
  return format("part %.2f-%.2f s", part.t_s(0), part.t_s(part.size() - 1));
}

// The contiguous parts of the recording, each regular: one part is resampled only when needed
// (as the thesis' method assumes one period); several parts are all resampled onto one rate, so
// that their spectra share one frequency grid.
Parts regular_parts(const Recording& rec, const TremorOptions& o, TremorAnalysis& out) {
  const std::vector<detail::IndexRange> ranges = detail::contiguous_parts(rec.t_s, kGapPeriods);
  Parts result;
  if (ranges.size() == 1) {
    if (std::optional<Recording> regular = regular_recording(rec, o, out)) {
      result.resampled.push_back(std::move(*regular));
      result.parts.push_back(&result.resampled.front());
    } else {
      result.parts.push_back(&rec);
    }
    return result;
  }
  const double rate =
      o.resample_rate_hz > 0.0 ? o.resample_rate_hz : io::default_resample_rate_hz(rec);
  double longest = 0.0;
  double at = 0.0;
  for (std::size_t i = 1; i < ranges.size(); ++i) {
    const double gap = rec.t_s(ranges[i].begin) - rec.t_s(ranges[i].begin - 1);
    if (gap > longest) {
      longest = gap;
      at = rec.t_s(ranges[i].begin - 1);
    }
  }
  warn(out, "gaps",
       format("the recording has %.0f time gaps (the longest %.2f s, after t = %.2f s): it is "
              "analysed as ",
              static_cast<double>(ranges.size() - 1), longest, at) +
           std::to_string(ranges.size()) +
           format(" contiguous parts, each resampled onto %.0f Hz; no spectrum, cycle or window "
                  "spans a gap",
                  rate));
  for (const detail::IndexRange& r : ranges) {
    if (r.end - r.begin < 2) continue;  // one sample between two gaps: nothing to analyse
    result.resampled.push_back(io::resample(slice_recording(rec, r), rate));
  }
  for (const Recording& part : result.resampled) result.parts.push_back(&part);
  out.resampled_hz = rate;
  out.rate_hz = rate;
  out.parts = result.parts.size();
  return result;
}

// Welch's segments pooled over the parts: the average of every segment's periodogram, so each
// part weighs by its number of segments, and no segment spans a gap (8.1)–(8.3). A part
// shorter than one segment is left out with a warning.
SpectralResult pooled_spectra(const Parts& parts, double rate_hz, const SpectralOptions& o,
                              TremorAnalysis& out) {
  const Eigen::Index segment =
      o.welch.segment_samples > 0 ? o.welch.segment_samples : std::lround(2.0 * rate_hz);
  std::vector<SpectralResult> spectra;
  for (const Recording* p : parts) {
    const Recording& part = *p;
    if (part.size() < segment) {
      warn(out, "short_part",
           part_name(part) + format(" is shorter than one Welch segment (%.2f s): left out of "
                                    "the spectra",
                                    static_cast<double>(segment) / rate_hz));
      continue;
    }
    spectra.push_back(tremor_spectra(part.imu(), rate_hz, o));
  }
  if (spectra.empty()) {
    throw InputError(format("no contiguous part of the recording lasts one Welch segment (%.2f s)",
                            static_cast<double>(segment) / rate_hz),
                     Location{}, "record at least a few seconds without a gap");
  }
  if (spectra.size() == 1) return spectra.front();
  SpectralResult pooled = spectra.front();
  for (std::size_t axis = 0; axis < pooled.axes.size(); ++axis) {
    AxisSpectrum& a = pooled.axes[axis];
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(a.spectrum.psd.size());
    Eigen::Index segments = 0;
    for (const SpectralResult& s : spectra) {
      const signal::PowerSpectrum& p = s.axes[axis].spectrum;
      sum += static_cast<double>(p.segments) * p.psd;
      segments += p.segments;
    }
    a.spectrum.psd = sum / static_cast<double>(segments);
    a.spectrum.segments = segments;
    a.power = signal::band_power(a.spectrum.f_hz, a.spectrum.psd, o.band_low_hz, o.band_high_hz);
    a.dominant_frequency_hz = a.power > 0.0
                                  ? signal::dominant_frequency(a.spectrum.f_hz, a.spectrum.psd,
                                                               o.band_low_hz, o.band_high_hz)
                                  : kNaN;
  }
  return pooled;
}

// The explicit ranges that belong to this part; a range that starts in it but ends after it
// spans a gap.
std::vector<TimeRange> ranges_in(const Recording& part, const std::vector<TimeRange>& ranges,
                                 bool only_part) {
  if (only_part) return ranges;
  const double t0 = part.t_s(0);
  const double t1 = part.t_s(part.size() - 1);
  std::vector<TimeRange> in;
  for (const TimeRange& r : ranges) {
    if (r.start_s < t0 || r.start_s > t1) continue;
    if (r.end_s > t1) {
      throw InputError(format("the cycle range %.2f:%.2f s spans a time gap (the contiguous part "
                              "ends at %.2f s)",
                              r.start_s, r.end_s, t1),
                       Location{}, "give ranges that lie within a contiguous part");
    }
    in.push_back(r);
  }
  return in;
}

// The postural tremor of the held phone over every part: orientation of each part by the
// EKF, its navigation-frame acceleration, then the postural chain (PosturalAccumulator). With
// `owned` (the analysed recording, given away by the caller) each part's sensor samples are
// released once its acceleration is made: the chain's filters then run without them.
PosturalResult postural_over_parts(Parts& parts, Recording* owned,
                                   const orientation::OrientationOptions& orientation,
                                   const TremorOptions& o, TremorAnalysis& out) {
  if (owned != nullptr && parts.resampled.size() == parts.size()) {
    owned->imus.clear();  // every part is a resampled copy
  }
  PosturalAccumulator chain(out.rate_hz, o.postural);
  for (const Recording* p : parts) {
    const Recording& part = *p;
    const std::string where = parts.size() > 1 ? part_name(part) + ": " : std::string();
    const Samples3& acc = part.imu().acc;
    Eigen::MatrixXd acc_n = Eigen::MatrixXd::Constant(part.size(), 3, kNaN);
    stream_orientation(
        part, 0, orientation, where, out, [&acc_n, &acc, &o](Eigen::Index k, const auto& q) {
          acc_n.row(k) = navigation_acceleration(q.transpose(), acc.row(k).transpose(),
                                                 o.postural.gravity_m_s2)
                             .transpose();
        });
    if (owned == p) owned->imus.clear();
    for (Recording& r : parts.resampled) {
      if (&r == p) r.imus.clear();
    }
    chain.add(part.t_s, acc_n);
  }
  PosturalResult r = chain.finish();
  for (const std::string& w : r.warnings) warn(out, "postural", w);
  if (r.windows.empty()) {
    warn(out, "postural", "no part is long enough for a postural window: no amplitude");
  }
  return r;
}

}  // namespace

void TremorOptions::set_state_radius(double state_radius_m) {
  markov.state_radius_m = state_radius_m;
  markov.max_state_radius_m = std::max(markov.max_state_radius_m, state_radius_m);
}

void TremorOptions::validate() const {
  spectral.validate();
  mova::detail::require_non_negative(resample_rate_hz,
                                     "the resampling rate (TremorOptions::resample_rate_hz)",
                                     "give a rate in Hz, or 0 to resample only when needed");
  for (const TimeRange& r : cycle_ranges) {
    mova::detail::require(
        std::isfinite(r.start_s) && std::isfinite(r.end_s) && r.end_s > r.start_s,
        "a cycle range (TremorOptions::cycle_ranges) must end after it starts, got " +
            mova::detail::number(r.start_s) + " to " + mova::detail::number(r.end_s) +
            " s. Fix: give each range as start, end in seconds with end > start");
  }
  cycles.validate();
  orientation.validate();
  mova::detail::require(
      orientation.frame != NavFrame::kNed,
      "the tremor signal (8.4) removes gravity along +z: use an up = +z navigation "
      "frame (ENU or NWU), not NED. Fix: set TremorOptions::orientation.frame");
  signal.validate();
  frequency.validate();
  markov.validate();
  bootstrap.validate();
  postural.validate();
  mova::detail::require_positive(amplitude_window_s, "TremorOptions::amplitude_window_s",
                                 "use e.g. 1 s");
  mova::detail::require_positive(postural_speed_m_s, "TremorOptions::postural_speed_m_s",
                                 "use e.g. 0.05 m/s");
}

namespace {

// analyse_tremor() of `input`; `owned` is input itself when the caller gave it away (its
// sensor samples may then be released once used), else nullptr.
TremorAnalysis analyse(const Recording& input, Recording* owned, const TremorOptions& options) {
  options.validate();
  if (input.imus.empty() || !input.imu().has_acc()) {
    throw InputError("the recording has no accelerometer",
                     Location{input.provenance.source, {}, {}, {}, {}},
                     "tremor analysis needs at least acc_x, acc_y, acc_z in m/s^2");
  }
  if (input.size() < 2) {
    throw InputError("the recording has fewer than 2 samples",
                     Location{input.provenance.source, {}, {}, {}, {}}, "record the whole task");
  }
  // A finite sample whose square overflows (|x| > 1e150) turns the spectra and norms into inf
  // far from it (a filter spreads it backwards): named here, at its own sample of the file.
  for (const auto& [samples, prefix] :
       {std::pair{&input.imu().acc, "acc_"}, std::pair{&input.imu().gyr, "gyr_"}}) {
    for (Eigen::Index k = 0; k < samples->rows(); ++k) {
      for (Eigen::Index c = 0; c < samples->cols(); ++c) {
        if (!(std::abs((*samples)(k, c)) > detail::kOverflowLimit)) continue;
        throw InputError(
            "the value " + mova::detail::number((*samples)(k, c)) +
                " is too large to analyse (its square overflows a double)",
            Location{input.provenance.source, {}, {}, prefix + std::string(1, "xyz"[c]), k},
            "repair or remove the sample: no phone sensor reads such a value");
      }
    }
  }
  TremorAnalysis out;
  out.voluntary_filter = options.signal.voluntary_filter;
  // IMU 0 with a gyroscope that reads something; a copy only when the input has more (a
  // constant gyroscope, a second IMU), so that a long recording is held once.
  const bool gyr_constant =
      input.imu().has_gyr() &&
      (input.imu().gyr.colwise().maxCoeff() - input.imu().gyr.colwise().minCoeff()).maxCoeff() ==
          0.0;
  Recording adjusted;
  if (input.imus.size() > 1 || gyr_constant) {
    if (owned != nullptr) {
      adjusted = std::move(*owned);  // given away: moved, not copied
      owned = &adjusted;
    } else {
      adjusted = input;
    }
    adjusted.imus.resize(1);
    if (gyr_constant) {
      adjusted.imu().gyr.resize(0, 3);
      warn(out, "gyroscope_constant", detail::kGyroscopeConstantMessage);
    }
  }
  const Recording& checked = adjusted.imus.empty() ? input : adjusted;
  Parts parts = regular_parts(checked, options, out);
  out.spectral = pooled_spectra(parts, out.rate_hz, options.spectral, out);

  if (options.spectra_only) {
    warn(out, "spectra_only", detail::kSpectraOnlyMessage);
    return out;
  }
  if (!checked.imu().has_gyr()) {
    warn(out, "no_gyroscope", detail::kNoGyroscopeMessage);
    return out;
  }

  orientation::OrientationOptions orientation = options.orientation;
  if (!checked.imu().has_mag() && orientation.magnetometer != orientation::MagnetometerUse::kNone) {
    orientation.magnetometer = orientation::MagnetometerUse::kNone;
    warn(out, "no_magnetometer",
         "no magnetometer: the orientation is estimated from the gyroscope and accelerometer "
         "(6D), so its heading drifts with the gyroscope bias. The tremor amplitudes do not "
         "depend on the heading; only the small heading drift within each cycle enters them");
  }

  // Cycles and their tremor signals, part by part; begin/end are then shifted to the analysed
  // samples (the parts one after the other).
  const auto window =
      std::max<Eigen::Index>(1, std::lround(options.amplitude_window_s * out.rate_hz) | 1);
  Eigen::Index offset = 0;
  for (const Recording* p : parts) {
    const Recording& part = *p;
    const Eigen::Index part_offset = offset;
    offset += part.size();
    const std::string where = parts.size() > 1 ? " in " + part_name(part) : std::string();
    CycleSegmentation seg;
    if (options.cycle_ranges.empty()) {
      try {
        seg = find_movement_cycles(part, options.cycles);
      } catch (const InputError& e) {
        warn(out, "no_cycles",
             "no lift-to-ear cycle found" + where + ": " + without_fix(e) +
                 ". The time-domain severity (d_mean, d_std, d_95) needs lifts that start and "
                 "end with the phone at rest on a table; the postural tremor of the held phone "
                 "is given instead (not the thesis' d_mean)");
        continue;
      }
    } else {
      const std::vector<TimeRange> ranges =
          ranges_in(part, options.cycle_ranges, parts.size() == 1);
      if (ranges.empty()) continue;
      seg = cycles_from_ranges(part, ranges, options.cycles);
    }
    for (const std::string& w : seg.warnings) warn(out, "cycles", w + where);
    if (seg.cycles.empty()) continue;
    Quaternions q_ns;
    try {
      q_ns = orientation_from_first_rest(part, orientation, seg.cycles.front(), out);
    } catch (const InputError& e) {
      warn(out, "no_rest_before_cycle",
           std::string("the cycles") + where + " were left out: " + e.what());
      for (MovementCycle& c : seg.cycles) {
        for (Eigen::Index* k : {&c.begin, &c.end, &c.held_begin, &c.held_end}) *k += part_offset;
        out.cycles.push_back(c);
      }
      continue;
    }
    const ImuSamples& imu = part.imu();
    for (MovementCycle c : seg.cycles) {
      const std::size_t i = out.cycles.size();
      const Eigen::Index n = c.end - c.begin;
      CycleSignal cs;
      cs.cycle = i;
      cs.held_offset = c.held_begin - c.begin;
      cs.held_count = c.held_end - c.held_begin;
      bool analysed = true;
      try {
        cs.signal = tremor_signal(part.t_s.segment(c.begin, n), imu.acc.middleRows(c.begin, n),
                                  q_ns.middleRows(c.begin, n), options.signal);
      } catch (const InputError& e) {
        warn(out, "cycle_left_out", cycle_name(c, i) + " was left out: " + e.what());
        analysed = false;
      }
      for (Eigen::Index* k : {&c.begin, &c.end, &c.held_begin, &c.held_end}) *k += part_offset;
      out.cycles.push_back(c);
      if (!analysed) continue;
      cs.amplitude_rms_m =
          moving_rms(cs.signal.amplitude_m.segment(cs.held_offset, cs.held_count), window);
      if (!options.keep_signal_intermediates) {
        for (Samples3* m : {&cs.signal.acc_n, &cs.signal.p_hat, &cs.signal.p_v, &cs.signal.p_t3d,
                            &cs.signal.normals}) {
          m->resize(0, 3);
        }
      }
      for (const std::string& w : cs.signal.warnings) {
        warn(out, "cycles", cycle_name(c, i) + ": " + w);
      }
      out.signals.push_back(std::move(cs));
    }
  }
  if (!out.cycles.empty()) assign_hands(out.cycles, options.hands);
  if (owned != nullptr && !out.signals.empty()) {
    // Given away and no postural chain to come: the summaries need only the cycles' signals.
    owned->imus.clear();
    for (Recording& r : parts.resampled) r.imus.clear();
  }

  if (out.signals.empty()) {
    if (!out.cycles.empty()) {
      warn(out, "no_cycle_analysed",
           "no cycle could be analysed in the time domain (see above); the postural tremor of "
           "the held phone is given instead");
    }
    out.postural = postural_over_parts(parts, owned, orientation, options, out);
    return out;
  }

  std::vector<const CycleSignal*> all;
  for (const CycleSignal& s : out.signals) all.push_back(&s);
  out.all = summarise(Hand::kUnknown, all, options);
  for (Hand hand : {Hand::kRight, Hand::kLeft}) {
    std::vector<const CycleSignal*> members;
    for (const CycleSignal& s : out.signals) {
      if (out.cycles[s.cycle].hand == hand) members.push_back(&s);
    }
    if (!members.empty()) out.hands.push_back(summarise(hand, members, options));
  }
  const auto report = [&out](const TremorSummary& s) {
    const std::string who =
        s.hand == Hand::kUnknown ? "all cycles" : std::string(enum_name(s.hand)) + " hand";
    for (const auto& w : s.markov.estimate.warnings) warn(out, "severity", who + ": " + w);
    for (const auto& w : s.markov.warnings) warn(out, "severity", who + ": " + w);
    for (const auto& w : s.frequency.warnings) warn(out, "severity", who + ": " + w);
  };
  report(*out.all);
  for (const TremorSummary& s : out.hands) report(s);
  out.time_domain = true;
  return out;
}

}  // namespace

TremorAnalysis analyse_tremor(const Recording& rec, const TremorOptions& options) {
  return analyse(rec, nullptr, options);
}

TremorAnalysis analyse_tremor(Recording&& rec, const TremorOptions& options) {
  return analyse(rec, &rec, options);
}

std::string TremorAnalysis::brief_report() const {
  std::string r;
  r += format("Spectra (Welch, %.0f Hz", spectral.rate_hz);
  r += resampled_hz ? ", resampled" : "";
  r += format("), tremor band %.1f-%.1f Hz:\n", spectral.band_low_hz, spectral.band_high_hz);
  for (const AxisSpectrum& a : spectral.axes) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %-6s power %.4g (%s)^2, dominant %.2f Hz\n", a.name.c_str(),
                  a.power, a.unit.c_str(), a.dominant_frequency_hz);
    r += buf;
  }
  if (time_domain) {
    r += format("Cycles: %.0f found, %.0f analysed\n", static_cast<double>(cycles.size()),
                static_cast<double>(signals.size()));
    const auto line = [&r](const TremorSummary& s) {
      const std::string who =
          s.hand == Hand::kUnknown ? "all cycles" : std::string(enum_name(s.hand)) + " hand";
      const MarkovResult& m = s.markov.estimate;
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "  %-10s d_mean %.2f mm, d_std %.2f mm, d_95 %.2f mm (r = %.2g mm); "
                    "frequency %.2f Hz\n",
                    who.c_str(), 1e3 * m.d_mean_m, 1e3 * m.d_std_m, 1e3 * m.d_95_m,
                    1e3 * m.state_radius_m, s.frequency.mean_hz);
      r += buf;
      if (s.markov.available) {
        std::snprintf(buf, sizeof buf,
                      "  %-10s %.0f%% intervals: d_mean [%.2f, %.2f], d_std [%.2f, %.2f], d_95 "
                      "[%.2f, %.2f] mm\n",
                      "", 100.0 * s.markov.level, 1e3 * s.markov.d_mean_m.low,
                      1e3 * s.markov.d_mean_m.high, 1e3 * s.markov.d_std_m.low,
                      1e3 * s.markov.d_std_m.high, 1e3 * s.markov.d_95_m.low,
                      1e3 * s.markov.d_95_m.high);
        r += buf;
      }
    };
    line(*all);
    for (const TremorSummary& s : hands) line(s);
  } else {
    r += "Time domain: not computed (see the warnings)\n";
  }
  if (postural) {
    r += format(
        "Postural tremor of the held phone (%.1f-%.1f Hz displacement, gravity removed by "
        "the orientation filter; not the thesis' d_mean):\n",
        postural->band_low_hz, postural->band_high_hz);
    if (postural->windows.empty()) {
      r += "  no window (see the warnings)\n";
    } else {
      r += format(
          "  over the recording: amplitude %.3f mm (peak, sqrt(2) RMS along the principal "
          "axis), 3-D RMS %.3f mm, frequency %.2f Hz\n",
          1e3 * postural->amplitude_m, 1e3 * postural->rms_3d_m, postural->frequency_hz);
      double low = postural->windows.front().amplitude_m;
      double high = low;
      for (const PosturalWindow& w : postural->windows) {
        low = std::min(low, w.amplitude_m);
        high = std::max(high, w.amplitude_m);
      }
      r += format("  %.0f windows: amplitude %.3f-%.3f mm\n",
                  static_cast<double>(postural->windows.size()), 1e3 * low, 1e3 * high);
    }
  }
  for (const TremorWarning& w : warnings) r += "warning [" + w.code + "]: " + w.message + "\n";
  return r;
}

}  // namespace mova::tremor
