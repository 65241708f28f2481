// Tremor for Python (Paper IV): the option structs as classes (mova.TremorOptions and its parts,
// keywords = the C++ member names), mova.tremor_spectra, mova.tremor_displacement and
// mova.analyse_tremor, whose result is a mova._results.TremorAnalysis with the names of
// `mova tremor --json` (to_dict() = tremor::to_json). The long calls release the GIL.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "mova/core/error.hpp"
#include "mova/tremor/analysis.hpp"
#include "mova/tremor/analysis_json.hpp"
#include "options_binding.hpp"
#include "result.hpp"

namespace mova::python {
namespace {

namespace py = pybind11;
using tremor::Hand;

py::dict spectra_dict(const tremor::SpectralResult& s) {
  py::dict d;
  for (const tremor::AxisSpectrum& a : s.axes) {
    py::dict axis;
    axis["f_hz"] = a.spectrum.f_hz;
    axis["psd"] = a.spectrum.psd;
    axis["power"] = a.power;
    axis["dominant_frequency_hz"] = a.dominant_frequency_hz;
    axis["unit"] = a.unit;
    d[py::str(a.name)] = axis;
  }
  return d;
}

// An interval of the library's JSON ([low, high] or null) as a tuple or None.
py::object interval(const nlohmann::json& j) {
  if (j.is_null()) return py::none();
  return py::make_tuple(j[0].get<double>(), j[1].get<double>());
}

// The severity of one summary. The distances, their intervals and when they are null (one ring,
// no bootstrap) come from the library's JSON (tremor::to_json), as `mova tremor --json` has them.
py::dict severity_dict(const tremor::TremorSummary& s) {
  const nlohmann::json j = tremor::to_json(s);
  py::dict d;
  d["hand"] = to_string(s.hand);
  d["cycles"] = s.cycles;
  d["state_radius_mm"] = to_python(j["state_radius_mm"]);
  for (const char* key : {"d_mean_mm", "d_std_mm", "d_95_mm"}) d[key] = to_python(j[key]);
  for (const char* key : {"d_mean_mm_ci", "d_std_mm_ci", "d_95_mm_ci"}) d[key] = interval(j[key]);
  d["invariant_distribution"] =
      Eigen::VectorXd(s.markov.estimate.invariant_distribution.transpose());
  d["transition_matrix"] = s.markov.estimate.transition_matrix;
  d["frequency_hz"] = to_python(j["frequency_hz"]["mean"]);
  d["frequency_estimates_hz"] = s.frequency.frequencies_hz;
  d["kinetic_rms_mm"] = to_python(j["amplitude"]["kinetic_rms_mm"]);
  d["postural_rms_mm"] = to_python(j["amplitude"]["postural_rms_mm"]);
  return d;
}

py::object finite_or_none(double v) {
  return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none());
}

py::dict postural_dict(const tremor::PosturalResult& p) {
  const nlohmann::json j = tremor::to_json(p);
  py::dict d;
  for (const char* key : {"amplitude_mm", "rms_3d_mm", "frequency_hz"}) d[key] = to_python(j[key]);
  d["band_hz"] = py::make_tuple(p.band_low_hz, p.band_high_hz);
  d["window_s"] = p.window_s;
  py::list windows;
  for (const tremor::PosturalWindow& w : p.windows) {
    py::dict wd;
    wd["t_start_s"] = w.t_start_s;
    wd["t_end_s"] = w.t_end_s;
    wd["amplitude_mm"] = 1e3 * w.amplitude_m;
    wd["rms_3d_mm"] = 1e3 * w.rms_3d_m;
    wd["frequency_hz"] = finite_or_none(w.frequency_hz);
    wd["axis_n"] = Eigen::Vector3d(w.axis_n);
    windows.append(wd);
  }
  d["windows"] = windows;
  return d;
}

// Pops `name` from kwargs: the keyword if it was given, else None.
py::object pop(py::dict& kwargs, const char* name) {
  if (!kwargs.contains(name)) return py::none();
  return kwargs.attr("pop")(name);
}

// A band keyword (low, high) [Hz].
std::pair<double, double> band_arg(const py::object& band) {
  try {
    return band.cast<std::pair<double, double>>();
  } catch (const py::cast_error&) {
    throw ConfigError("band must be (low_hz, high_hz), got " + py::repr(band).cast<std::string>() +
                      ". Fix: e.g. band=(3, 12), the thesis' tremor band");
  }
}

// The hands keyword or member: 'right', 'right,left', … or a list of hand names.
std::vector<Hand> hands_arg(const py::object& value) {
  if (py::isinstance<py::str>(value)) {
    const auto text = value.cast<std::string>();
    return text.empty() ? std::vector<Hand>{} : tremor::parse_hands(text);
  }
  std::vector<Hand> hands;
  for (const py::handle h : value)
    hands.push_back(parse_enum<Hand>(py::str(h).cast<std::string>()));
  return hands;
}

std::vector<tremor::TimeRange> ranges_arg(const py::object& value) {
  std::vector<tremor::TimeRange> ranges;
  if (py::isinstance<py::str>(value)) {
    const auto text = value.cast<std::string>();
    return text == "auto" || text.empty() ? ranges : tremor::parse_time_ranges(text);
  }
  try {
    for (const auto& [t0, t1] : value.cast<std::vector<std::pair<double, double>>>())
      ranges.push_back({t0, t1});
  } catch (const py::cast_error&) {
    throw ConfigError("cycles must be [(start_s, end_s), …] or 'auto', got " +
                      py::repr(value).cast<std::string>());
  }
  return ranges;
}

// The options of analyse_tremor: `options` with kwargs set on it. Besides the members of
// TremorOptions, the keywords of before (and of `mova tremor`) are accepted: cycles as a list of
// (start_s, end_s), hands as text, state_radius_mm, band, rate_hz, bootstrap as a number of
// resamples and voluntary.
tremor::TremorOptions tremor_options(const py::object& options, py::dict kwargs) {
  const py::object cycles = pop(kwargs, "cycles");
  const py::object hands = pop(kwargs, "hands");
  const py::object state_radius_mm = pop(kwargs, "state_radius_mm");
  const py::object band = pop(kwargs, "band");
  const py::object rate_hz = pop(kwargs, "rate_hz");
  const py::object bootstrap = pop(kwargs, "bootstrap");
  const py::object voluntary = pop(kwargs, "voluntary");
  // The members that share a keyword's name keep their meaning for their own types.
  if (!cycles.is_none() && (py::isinstance<py::dict>(cycles) || py::hasattr(cycles, "_fields")))
    kwargs["cycles"] = cycles;
  if (!bootstrap.is_none() && !py::isinstance<py::int_>(bootstrap)) kwargs["bootstrap"] = bootstrap;
  tremor::TremorOptions o;
  try {
    o = options_from<tremor::TremorOptions>(options, kwargs);
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    if (what.find(" of TremorOptions;") == std::string::npos) throw;
    throw ConfigError(what +
                      "; and, as mova tremor's flags: band, state_radius_mm, rate_hz, voluntary, "
                      "bootstrap as a number of resamples, cycles as [(start_s, end_s), …]");
  }
  if (!cycles.is_none() && !kwargs.contains("cycles")) o.cycle_ranges = ranges_arg(cycles);
  if (!hands.is_none()) o.hands = hands_arg(hands);
  if (!state_radius_mm.is_none())
    o.set_state_radius(1e-3 *
                       keyword_value<double>(state_radius_mm, "state_radius_mm", "a number [mm]"));
  if (!band.is_none()) {
    const auto [low, high] = band_arg(band);
    o.spectral.band_low_hz = low;
    o.spectral.band_high_hz = high;
    // As `mova tremor --band`: the held phone's displacement is band-passed to the same band
    // when its lower edge is above the drift high-pass.
    if (low > o.postural.drift_cutoff_hz) {
      o.postural.band_low_hz = low;
      o.postural.band_high_hz = high;
    }
  }
  if (!rate_hz.is_none())
    o.resample_rate_hz = keyword_value<double>(rate_hz, "rate_hz", "a number [Hz]");
  if (!bootstrap.is_none() && py::isinstance<py::int_>(bootstrap))
    o.bootstrap.resamples = bootstrap.cast<int>();
  if (!voluntary.is_none())
    o.signal.voluntary_filter = parse_enum<tremor::VoluntaryFilter>(
        keyword_value<std::string>(voluntary, "voluntary", "'butterworth' or 'savgol'"));
  o.validate();
  return o;
}

// The library's JSON of the analysis with the warnings in Python's names (what to_dict() gives).
nlohmann::json python_json(const tremor::TremorAnalysis& a) {
  nlohmann::json j = tremor::to_json(a);
  for (nlohmann::json& w : j["warnings"])
    w["message"] = with_python_names(w["message"].get<std::string>());
  return j;
}

py::object analysis_result(const tremor::TremorAnalysis& a) {
  const nlohmann::json j = python_json(a);
  py::dict d;
  d["spectral"] = make_result("TremorSpectra", spectra_dict(a.spectral));
  d["rate_hz"] = a.rate_hz;
  d["voluntary_filter"] = to_string(a.voluntary_filter);
  d["resampled_hz"] = a.resampled_hz ? py::object(py::float_(*a.resampled_hz)) : py::none();
  py::list cycle_list;
  for (const nlohmann::json& c : j["cycles"]) {
    py::dict cd;
    for (const char* key : {"start_s", "end_s", "held_start_s", "held_end_s", "hand"})
      cd[key] = to_python(c[key]);
    cycle_list.append(cd);
  }
  d["cycles"] = cycle_list;
  d["time_domain"] = a.time_domain;
  d["all"] = a.all ? make_result("HandTremor", severity_dict(*a.all), tremor::to_json(*a.all))
                   : py::none();
  py::dict hand_dict;
  for (const auto& s : a.hands)
    hand_dict[py::str(to_string(s.hand))] =
        make_result("HandTremor", severity_dict(s), tremor::to_json(s));
  d["hands"] = hand_dict;
  py::list signals;
  for (const tremor::CycleSignal& s : a.signals) {
    py::dict sd;
    const Eigen::Index b = s.held_offset;
    const Eigen::Index n = s.held_count;
    sd["cycle"] = s.cycle;
    sd["t_s"] = Eigen::VectorXd(s.signal.t_s.segment(b, n));
    sd["p_t2d"] = Eigen::MatrixXd(s.signal.p_t2d.middleRows(b, n));
    sd["amplitude_m"] = Eigen::VectorXd(s.signal.amplitude_m.segment(b, n));
    sd["amplitude_rms_m"] = s.amplitude_rms_m;
    sd["voluntary_velocity"] = Eigen::MatrixXd(s.signal.v_v.middleRows(b, n));
    signals.append(sd);
  }
  d["signals"] = signals;
  py::list warnings;
  for (const nlohmann::json& w : j["warnings"]) {
    py::dict wd;
    wd["code"] = to_python(w["code"]);
    wd["message"] = to_python(w["message"]);
    warnings.append(wd);
  }
  d["warnings"] = warnings;
  d["parts"] = a.parts;
  d["postural"] = a.postural ? make_result("PosturalTremor", postural_dict(*a.postural),
                                           tremor::to_json(*a.postural))
                             : py::none();
  d["report"] = with_python_names(a.brief_report());
  return make_result("TremorAnalysis", d, j);
}

void bind_options(py::module_& m) {
  OptionsClass<tremor::SpectralOptions>(m, "SpectralOptions",
                                        "The tremor band of the spectra (8.1)-(8.3)")
      .field("band_low_hz", &tremor::SpectralOptions::band_low_hz, "[Hz] lower edge, >= 0")
      .field("band_high_hz", &tremor::SpectralOptions::band_high_hz,
             "[Hz] upper edge, > band_low_hz and <= rate/2")
      .finish()
      .def("validate", &tremor::SpectralOptions::validate);
  using tremor::CycleOptions;
  OptionsClass<CycleOptions>(m, "CycleOptions", "How the lift-to-ear cycles are found at the rests")
      .field("stationary", &CycleOptions::stationary, "the rest detection (StationaryOptions)")
      .field("min_cycle_s", &CycleOptions::min_cycle_s, "[s] shortest cycle kept")
      .field("max_cycle_s", &CycleOptions::max_cycle_s, "[s] longest cycle kept")
      .field("max_pose_change_deg", &CycleOptions::max_pose_change_deg,
             "[deg] largest change of the resting pose across a cycle")
      .field("held_threshold_sigma", &CycleOptions::held_threshold_sigma,
             "threshold of the held part, in noise standard deviations")
      .field("rest_margin_s", &CycleOptions::rest_margin_s, "[s] margin kept off the rests")
      .finish()
      .def("validate", &CycleOptions::validate);
  using tremor::TremorSignalOptions;
  OptionsClass<TremorSignalOptions>(m, "TremorSignalOptions",
                                    "The tremor signal of a cycle (8.4)-(8.13)")
      .enum_field("voluntary_filter", &TremorSignalOptions::voluntary_filter,
                  "'butterworth' (zero-phase low-pass) or 'savgol' (the thesis')")
      .field("voluntary_cutoff_hz", &TremorSignalOptions::voluntary_cutoff_hz,
             "[Hz] cut-off of the Butterworth voluntary filter")
      .field("butterworth_order", &TremorSignalOptions::butterworth_order,
             "order of the Butterworth voluntary filter")
      .field("lowest_tremor_frequency_hz", &TremorSignalOptions::lowest_tremor_frequency_hz,
             "[Hz] sets the Savitzky-Golay window")
      .field("window_periods", &TremorSignalOptions::window_periods,
             "Savitzky-Golay window in periods of the lowest tremor frequency")
      .field("gravity_m_s2", &TremorSignalOptions::gravity_m_s2, "[m/s²] |g| removed")
      .field("min_voluntary_speed_m_s", &TremorSignalOptions::min_voluntary_speed_m_s,
             "[m/s] below this the movement direction is held")
      .field("max_step_deviation_rel", &TremorSignalOptions::max_step_deviation_rel,
             "largest relative deviation of a time step from the mean (else resampled)")
      .finish()
      .def("validate", &TremorSignalOptions::validate);
  using tremor::FrequencyOptions;
  OptionsClass<FrequencyOptions>(m, "FrequencyOptions",
                                 "Tremor frequency from curvature extrema (8.15)-(8.17)")
      .field("half_window_samples", &FrequencyOptions::half_window_samples,
             "[samples] half window of the extrema search; 0: from the rate")
      .field("refine_peak_times", &FrequencyOptions::refine_peak_times,
             "refine the extrema times by a parabola")
      .field("histogram_bin_hz", &FrequencyOptions::histogram_bin_hz, "[Hz] histogram bin")
      .field("histogram_max_hz", &FrequencyOptions::histogram_max_hz, "[Hz] histogram range")
      .finish()
      .def("validate", &FrequencyOptions::validate);
  using tremor::MarkovOptions;
  OptionsClass<MarkovOptions>(m, "MarkovOptions", "The amplitude chain (8.18)-(8.30)")
      .field("state_radius_m", &MarkovOptions::state_radius_m, "[m] ring width r (8.20)")
      .field("enlarge_until_irreducible", &MarkovOptions::enlarge_until_irreducible,
             "widen r until the chain is irreducible")
      .field("max_state_radius_m", &MarkovOptions::max_state_radius_m,
             "[m] widest r tried, >= state_radius_m")
      .finish()
      .def("validate", &MarkovOptions::validate);
  using tremor::BootstrapOptions;
  OptionsClass<BootstrapOptions>(m, "BootstrapOptions", "Bootstrap intervals over cycles")
      .field("resamples", &BootstrapOptions::resamples, "number of resamples, >= 10")
      .field("level", &BootstrapOptions::level, "coverage of the percentile intervals, in (0, 1)")
      .field("seed", &BootstrapOptions::seed, "seed of the resampling")
      .finish()
      .def("validate", &BootstrapOptions::validate);
  using tremor::PosturalOptions;
  OptionsClass<PosturalOptions>(m, "PosturalOptions",
                                "Postural tremor of a phone held with no cycle")
      .field("band_low_hz", &PosturalOptions::band_low_hz, "[Hz] band-pass lower edge, > 0")
      .field("band_high_hz", &PosturalOptions::band_high_hz, "[Hz] band-pass upper edge, < rate/2")
      .field("band_order", &PosturalOptions::band_order, "Butterworth order of each band edge")
      .field("drift_cutoff_hz", &PosturalOptions::drift_cutoff_hz,
             "[Hz] drift high-pass after the double integration")
      .field("drift_order", &PosturalOptions::drift_order, "Butterworth order of the drift filter")
      .field("window_s", &PosturalOptions::window_s, "[s] analysis window")
      .field("edge_s", &PosturalOptions::edge_s, "[s] dropped at each end of a part")
      .field("axis_window_s", &PosturalOptions::axis_window_s, "[s] window of the principal axes")
      .field("min_window_s", &PosturalOptions::min_window_s, "[s] shortest window analysed")
      .field("gravity_m_s2", &PosturalOptions::gravity_m_s2, "[m/s²] |g| removed along +z")
      .finish()
      .def("validate", &PosturalOptions::validate);
  using tremor::TremorOptions;
  OptionsClass<TremorOptions>(
      m, "TremorOptions",
      "Everything analyse_tremor can be told (the orientation filter keeps its defaults)")
      .field("spectral", &TremorOptions::spectral, "SpectralOptions: the band (8.1)")
      .field("resample_rate_hz", &TremorOptions::resample_rate_hz,
             "[Hz] resample onto this rate first; 0: only irregular recordings")
      .property(
          "cycle_ranges",
          [](const TremorOptions& o) {
            std::vector<std::pair<double, double>> out;
            for (const tremor::TimeRange& r : o.cycle_ranges) out.emplace_back(r.start_s, r.end_s);
            return out;
          },
          [](TremorOptions& o, const py::object& v) { o.cycle_ranges = ranges_arg(v); },
          "[(start_s, end_s), …] explicit cycles [s]; []: found at the rests")
      .property(
          "hands",
          [](const TremorOptions& o) {
            std::vector<std::string> out;
            for (const Hand h : o.hands) out.push_back(to_string(h));
            return out;
          },
          [](TremorOptions& o, const py::object& v) { o.hands = hands_arg(v); },
          "hand order: ['right', 'left'] (blocks), one per cycle, or [] (unknown)")
      .field("cycles", &TremorOptions::cycles, "CycleOptions: segmentation")
      .field("signal", &TremorOptions::signal, "TremorSignalOptions (8.4)-(8.13)")
      .field("frequency", &TremorOptions::frequency, "FrequencyOptions (8.15)-(8.17)")
      .field("markov", &TremorOptions::markov, "MarkovOptions (8.18)-(8.30)")
      .field("bootstrap", &TremorOptions::bootstrap, "BootstrapOptions: intervals over cycles")
      .field("spectra_only", &TremorOptions::spectra_only,
             "only the spectra (8.1)-(8.3): no cycles, severity or postural tremor")
      .field("amplitude_window_s", &TremorOptions::amplitude_window_s,
             "[s] window of the moving RMS of the amplitude")
      .field("postural", &TremorOptions::postural, "PosturalOptions: a phone held throughout")
      .field("postural_speed_m_s", &TremorOptions::postural_speed_m_s,
             "[m/s] voluntary speed separating kinetic from postural tremor")
      .finish()
      .def("set_state_radius", &TremorOptions::set_state_radius, py::arg("state_radius_m"),
           "Ring width r [m] (8.20), raising max_state_radius_m when needed")
      .def("validate", &TremorOptions::validate);
}

}  // namespace

// An (N, 3) float64 array argument (bindings.hpp), checked here so that a wrong shape is a
// mova.Error naming the argument (pybind11's own conversion would only say "incompatible function
// arguments").
Samples3 samples_arg(const py::object& object, const char* name, const char* unit) {
  const auto a = py::array_t<double, py::array::forcecast>::ensure(object);
  if (!a || a.ndim() != 2 || a.shape(1) != 3 || a.shape(0) < 2) {
    std::string got =
        a ? "shape (" : "a " + py::type::handle_of(object).attr("__name__").cast<std::string>();
    if (a) {
      for (py::ssize_t i = 0; i < a.ndim(); ++i) {
        if (i > 0) got += ", ";  // appended piece by piece: GCC 12's false -Wstringop-overflow
        got += std::to_string(a.shape(i));
      }
      got += a.ndim() == 1 ? ",)" : ")";
    }
    throw ConfigError(std::string(name) + " must be an (N, 3) array of numbers [" + unit +
                      "] with N >= 2; got " + got + ". Fix: one sample per row, x y z columns");
  }
  // Non-finite values are the library's to refuse: it names the axis and the sample.
  return py::cast<Eigen::MatrixXd>(a);
}

void bind_tremor(py::module_& m) {
  using py::arg;
  bind_options(m);
  m.def(
      "tremor_displacement",
      [](const py::object& acc_n, double rate_hz, const py::object& options,
         const py::kwargs& kwargs) {
        py::dict rest(kwargs);
        const py::object band = pop(rest, "band");
        tremor::PosturalOptions o = options_from<tremor::PosturalOptions>(options, rest);
        if (!band.is_none()) std::tie(o.band_low_hz, o.band_high_hz) = band_arg(band);
        const Samples3 acc = samples_arg(acc_n, "acc_n", "m/s²");
        py::gil_scoped_release release;
        return Eigen::MatrixXd(tremor::tremor_displacement(acc, rate_hz, o));
      },
      arg("acc_n"), arg("rate_hz"), arg("options") = py::none(),
      "The held phone's tremor displacement [m] (N×3) from navigation-frame acceleration with\n"
      "gravity removed (acc_n, N×3 m/s², one contiguous regular part): linear detrend,\n"
      "zero-phase Butterworth band-pass (band_order high-pass and low-pass sections), then twice\n"
      "cumulative trapezoid, linear detrend and a zero-phase drift high-pass.\n"
      "options: PosturalOptions; keywords: its members (band_order, drift_cutoff_hz, …) and\n"
      "band=(low_hz, high_hz).");
  m.def(
      "tremor_spectra",
      [](const py::object& acc, double rate_hz, const py::object& gyr, const py::object& options,
         const py::kwargs& kwargs) {
        py::dict rest(kwargs);
        const py::object band = pop(rest, "band");
        tremor::SpectralOptions o = options_from<tremor::SpectralOptions>(options, rest);
        if (!band.is_none()) std::tie(o.band_low_hz, o.band_high_hz) = band_arg(band);
        ImuSamples imu;
        imu.acc = samples_arg(acc, "acc", "m/s²");
        if (!gyr.is_none()) imu.gyr = samples_arg(gyr, "gyr", "rad/s");
        tremor::SpectralResult s;
        {
          py::gil_scoped_release release;
          s = tremor::tremor_spectra(imu, rate_hz, o);
        }
        return make_result("TremorSpectra", spectra_dict(s));
      },
      arg("acc"), arg("rate_hz"), py::kw_only(), arg("gyr") = py::none(),
      arg("options") = py::none(),
      "Welch PSD of each axis with the thesis' settings (symmetric Hamming window of 2 s, 50 %\n"
      "overlap, nfft = max(256, next power of two), whole-signal linear detrend), the tremor\n"
      "power (trapezoid over the band, (8.1)) and the dominant frequency (8.2). acc: N×3 m/s²,\n"
      "gyr: N×3 rad/s, regularly sampled at rate_hz. options: SpectralOptions; keywords:\n"
      "band_low_hz, band_high_hz or band=(low_hz, high_hz). Returns a TremorSpectra {'acc_x':\n"
      "{f_hz, psd, power, dominant_frequency_hz, unit}, …}.");
  m.def(
      "analyse_tremor",
      [](const py::object& recording, const py::object& options, const py::kwargs& kwargs) {
        const tremor::TremorOptions o = tremor_options(options, py::dict(kwargs));
        const Recording rec = from_object(recording);
        std::optional<tremor::TremorAnalysis> a;
        {
          py::gil_scoped_release release;
          a = tremor::analyse_tremor(rec, o);
        }
        return analysis_result(*a);
      },
      arg("recording"), arg("options") = py::none(),
      "The tremor analysis of a phone recording of Paper IV's task, as `mova tremor`.\n\n"
      "options: a TremorOptions (None: the defaults); keywords set its members (e.g.\n"
      "markov={'enlarge_until_irreducible': False}, resample_rate_hz=100) or, as before and as\n"
      "the CLI's flags: cycles=[(start_s, end_s), …] ([] or 'auto': found at the rests);\n"
      "hands='right', 'left', 'right,left' (blocks) or one per cycle; state_radius_mm: ring\n"
      "width r (8.20); band=(low_hz, high_hz): the spectral tremor band; rate_hz: resample onto\n"
      "it (0: only irregular recordings); bootstrap: resamples for the intervals (default 1000);\n"
      "voluntary: 'butterworth' (zero-phase 2 Hz low-pass, the default) or 'savgol' (the\n"
      "thesis'). An unknown keyword is a mova.Error naming the valid ones.\n"
      "Returns a TremorAnalysis (a dict with attribute access; to_dict() is `mova tremor\n"
      "--json` without the file's keys; to_pandas() one row per hand): spectral, rate_hz,\n"
      "resampled_hz, cycles, time_domain, all (pooled severity, a HandTremor: d_mean_mm,\n"
      "d_std_mm, d_95_mm, their *_ci, invariant_distribution, frequency_hz, …), hands\n"
      "{'right': …, 'left': …}, signals (per analysed cycle, held samples: t_s, p_t2d [m],\n"
      "amplitude_m, amplitude_rms_m, voluntary_velocity), warnings ([{code, message}]), parts\n"
      "(contiguous parts between time gaps), postural (a PosturalTremor for a phone held with\n"
      "no cycle: amplitude_mm, rms_3d_mm, frequency_hz over the recording and windows\n"
      "[{t_start_s, t_end_s, amplitude_mm, rms_3d_mm, frequency_hz, axis_n}]; not the thesis'\n"
      "d_mean; None otherwise), report. Without a gyroscope only the spectra are computed\n"
      "(time_domain False, postural None).");
}

}  // namespace mova::python
