#include "mova/tremor/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"
#include "mova/orientation/estimate.hpp"

namespace mova::tremor {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

// Resample when asked or when the stamps are irregular; say so in the warnings.
Recording regular_recording(const Recording& rec, const TremorOptions& o, TremorAnalysis& out) {
  const double irregular = step_irregularity(rec.t_s);
  const bool needed = irregular > o.signal.max_step_deviation_rel;
  const double rate_now =
      static_cast<double>(rec.size() - 1) / (rec.t_s(rec.size() - 1) - rec.t_s(0));
  const bool same_rate = std::abs(rate_now - o.resample_rate_hz) <= 1e-6 * rate_now;
  if (!needed && (o.resample_rate_hz == 0.0 || same_rate)) {
    out.rate_hz = rate_now;
    return rec;
  }
  const io::TimingReport timing = io::analyse_timing(rec);
  const double rate =
      o.resample_rate_hz > 0.0 ? o.resample_rate_hz : io::default_resample_rate_hz(rec);
  Recording regular = io::resample(rec, rate);
  out.resampled_hz = rate;
  out.rate_hz = rate;
  if (needed) {
    out.warnings.push_back(
        format("irregular time stamps (steps %.1f-%.1f ms): resampled onto %.0f Hz by linear "
               "interpolation before the analysis",
               1e3 * timing.min_dt_s, 1e3 * timing.max_dt_s, rate));
  } else {
    out.warnings.push_back(format("resampled onto %.0f Hz as requested", rate));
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

// Orientation (methods.md §2) of every sample from the first rest that precedes the first
// cycle: the navigation frame is set by that pose (thesis 8.4). Samples before that rest belong
// to no cycle; they get the first estimate.
Quaternions orientation_from_first_rest(const Recording& rec, const OrientationOptions& options,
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
        "the first --cycles range earlier");
  }
  Recording cropped = rec;
  const Eigen::Index b = rest->begin;
  const Eigen::Index n = rec.size() - b;
  cropped.t_s = rec.t_s.tail(n).eval();
  for (Samples3* m : {&cropped.imu().acc, &cropped.imu().gyr, &cropped.imu().mag}) {
    if (m->rows() > 0) *m = m->bottomRows(n).eval();
  }
  cropped.extra.clear();
  const OrientationResult q = estimate_orientation(cropped, options);
  for (const std::string& w : q.warnings) out.warnings.push_back(w);
  Quaternions all(rec.size(), 4);
  all.topRows(b).rowwise() = q.q_ns.row(0);
  all.bottomRows(n) = q.q_ns;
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

}  // namespace

void TremorOptions::set_state_radius(double state_radius_m) {
  markov.state_radius_m = state_radius_m;
  markov.max_state_radius_m = std::max(markov.max_state_radius_m, state_radius_m);
}

void TremorOptions::validate() const {
  spectral.validate();
  if (!(std::isfinite(resample_rate_hz) && resample_rate_hz >= 0.0)) {
    throw ConfigError("the resampling rate must be finite and >= 0 Hz (0: only when needed)");
  }
  cycles.validate();
  orientation.validate();
  if (orientation.frame == NavFrame::kNed) {
    throw ConfigError(
        "the tremor signal (8.4) removes gravity along +z: use an up = +z navigation frame "
        "(ENU or NWU), not NED");
  }
  signal.validate();
  frequency.validate();
  markov.validate();
  bootstrap.validate();
  if (!(std::isfinite(amplitude_window_s) && amplitude_window_s > 0.0)) {
    throw ConfigError("amplitude_window_s must be finite and > 0");
  }
  if (!(std::isfinite(postural_speed_m_s) && postural_speed_m_s > 0.0)) {
    throw ConfigError("postural_speed_m_s must be finite and > 0");
  }
}

TremorAnalysis analyse_tremor(const Recording& input, const TremorOptions& options) {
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
        if (!(std::abs((*samples)(k, c)) > 1e150)) continue;
        throw InputError(
            "the value " + detail::number((*samples)(k, c)) +
                " is too large to analyse (its square overflows a double)",
            Location{input.provenance.source, {}, {}, prefix + std::string(1, "xyz"[c]), k},
            "repair or remove the sample: no phone sensor reads such a value");
      }
    }
  }
  TremorAnalysis out;
  out.voluntary_filter = options.signal.voluntary_filter;
  Recording rec = regular_recording(input, options, out);
  if (rec.imu().has_gyr() &&
      (rec.imu().gyr.colwise().maxCoeff() - rec.imu().gyr.colwise().minCoeff()).maxCoeff() == 0.0) {
    rec.imu().gyr.resize(0, 3);
    out.warnings.push_back(
        "the gyroscope reads the same value at every sample (disconnected or not recorded): it "
        "is treated as absent");
  }
  const ImuSamples& imu = rec.imu();
  out.spectral = tremor_spectra(imu, out.rate_hz, options.spectral);

  if (!imu.has_gyr()) {
    out.warnings.push_back(
        "no gyroscope: only the spectral analysis is possible; d_mean, d_std, d_95 and the "
        "tremor frequency are not computed. The time-domain tremor signal (8.4) needs the "
        "phone's orientation at every sample to remove gravity from the acceleration: on its "
        "way to the ear the phone turns by tens of degrees, and from the accelerometer alone "
        "that turn of gravity (up to 9.8 m/s^2) cannot be told apart from the movement");
    return out;
  }

  CycleSegmentation seg = options.cycle_ranges.empty()
                              ? find_movement_cycles(rec, options.cycles)
                              : cycles_from_ranges(rec, options.cycle_ranges, options.cycles);
  assign_hands(seg.cycles, options.hands);
  out.cycles = seg.cycles;
  out.warnings.insert(out.warnings.end(), seg.warnings.begin(), seg.warnings.end());

  OrientationOptions orientation = options.orientation;
  if (!imu.has_mag() && orientation.magnetometer != MagnetometerUse::kNone) {
    orientation.magnetometer = MagnetometerUse::kNone;
    out.warnings.push_back(
        "no magnetometer: the orientation is estimated from the gyroscope and accelerometer "
        "(6D), so its heading drifts with the gyroscope bias. The tremor amplitudes do not "
        "depend on the heading; only the small heading drift within each cycle enters them");
  }
  const Quaternions q_ns = orientation_from_first_rest(rec, orientation, out.cycles.front(), out);
  const auto window =
      std::max<Eigen::Index>(1, std::lround(options.amplitude_window_s * out.rate_hz) | 1);
  for (std::size_t i = 0; i < out.cycles.size(); ++i) {
    const MovementCycle& c = out.cycles[i];
    const Eigen::Index n = c.end - c.begin;
    CycleSignal cs;
    cs.cycle = i;
    try {
      cs.signal = tremor_signal(rec.t_s.segment(c.begin, n), imu.acc.middleRows(c.begin, n),
                                q_ns.middleRows(c.begin, n), options.signal);
    } catch (const InputError& e) {
      out.warnings.push_back(cycle_name(c, i) + " was left out: " + e.what());
      continue;
    }
    cs.held_offset = c.held_begin - c.begin;
    cs.held_count = c.held_end - c.held_begin;
    cs.amplitude_rms_m =
        moving_rms(cs.signal.amplitude_m.segment(cs.held_offset, cs.held_count), window);
    for (const std::string& w : cs.signal.warnings)
      out.warnings.push_back(cycle_name(c, i) + ": " + w);
    out.signals.push_back(std::move(cs));
  }
  if (out.signals.empty()) {
    out.warnings.push_back("no cycle could be analysed in the time domain (see above)");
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
        s.hand == Hand::kUnknown ? "all cycles" : std::string(hand_name(s.hand)) + " hand";
    for (const auto& w : s.markov.estimate.warnings) out.warnings.push_back(who + ": " + w);
    for (const auto& w : s.markov.warnings) out.warnings.push_back(who + ": " + w);
    for (const auto& w : s.frequency.warnings) out.warnings.push_back(who + ": " + w);
  };
  report(*out.all);
  for (const TremorSummary& s : out.hands) report(s);
  out.time_domain = true;
  return out;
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
          s.hand == Hand::kUnknown ? "all cycles" : std::string(hand_name(s.hand)) + " hand";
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
                      "  %-10s 95%% intervals: d_mean [%.2f, %.2f], d_std [%.2f, %.2f], d_95 "
                      "[%.2f, %.2f] mm\n",
                      "", 1e3 * s.markov.d_mean_m.low, 1e3 * s.markov.d_mean_m.high,
                      1e3 * s.markov.d_std_m.low, 1e3 * s.markov.d_std_m.high,
                      1e3 * s.markov.d_95_m.low, 1e3 * s.markov.d_95_m.high);
        r += buf;
      }
    };
    line(*all);
    for (const TremorSummary& s : hands) line(s);
  } else {
    r += "Time domain: not computed (see the warnings)\n";
  }
  for (const std::string& w : warnings) r += "warning: " + w + "\n";
  return r;
}

}  // namespace mova::tremor
