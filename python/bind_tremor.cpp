// Tremor for Python (Paper IV): mova.tremor_spectra(acc, rate_hz, gyr=None) and
// mova.analyse_tremor(recording, ...), with the names of `mova tremor --json`.

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "mova/tremor/analysis.hpp"
#include "mova/tremor/analysis_json.hpp"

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

}  // namespace

void bind_tremor(py::module_& m) {
  using py::arg;
  m.def(
      "tremor_displacement",
      [](const Eigen::MatrixXd& acc_n, double rate_hz, std::pair<double, double> band,
         int band_order, double drift_cutoff_hz, int drift_order) {
        tremor::PosturalOptions o;
        o.band_low_hz = band.first;
        o.band_high_hz = band.second;
        o.band_order = band_order;
        o.drift_cutoff_hz = drift_cutoff_hz;
        o.drift_order = drift_order;
        return tremor::tremor_displacement(acc_n, rate_hz, o);
      },
      arg("acc_n"), arg("rate_hz"), py::kw_only(), arg("band") = std::make_pair(3.0, 12.0),
      arg("band_order") = 8, arg("drift_cutoff_hz") = 1.0, arg("drift_order") = 4,
      "The held phone's tremor displacement [m] (N×3) from navigation-frame acceleration with\n"
      "gravity removed (acc_n, N×3 m/s², one contiguous regular part): linear detrend,\n"
      "zero-phase Butterworth band-pass (band_order high-pass and low-pass sections), then twice\n"
      "cumulative trapezoid, linear detrend and a zero-phase drift high-pass.");
  m.def(
      "tremor_spectra",
      [](const Samples3& acc, double rate_hz, const std::optional<Samples3>& gyr,
         std::pair<double, double> band) {
        ImuSamples imu;
        imu.acc = acc;
        if (gyr) imu.gyr = *gyr;
        tremor::SpectralOptions o;
        o.band_low_hz = band.first;
        o.band_high_hz = band.second;
        return spectra_dict(tremor::tremor_spectra(imu, rate_hz, o));
      },
      arg("acc"), arg("rate_hz"), py::kw_only(), arg("gyr") = py::none(),
      arg("band") = std::make_pair(3.0, 12.0),
      "Welch PSD of each axis with the thesis' settings (symmetric Hamming window of 2 s, 50 %\n"
      "overlap, nfft = max(256, next power of two), whole-signal linear detrend), the tremor\n"
      "power (trapezoid over the band, (8.1)) and the dominant frequency (8.2). acc: N×3 m/s²,\n"
      "gyr: N×3 rad/s, regularly sampled at rate_hz. Returns {'acc_x': {f_hz, psd, power,\n"
      "dominant_frequency_hz, unit}, …}.");
  m.def(
      "analyse_tremor",
      [](const py::object& recording, const std::vector<std::pair<double, double>>& cycles,
         const std::string& hands, double state_radius_mm, std::pair<double, double> band,
         double rate_hz, int bootstrap, const std::string& voluntary) {
        tremor::TremorOptions o;
        for (const auto& [t0, t1] : cycles) o.cycle_ranges.push_back({t0, t1});
        if (!hands.empty()) o.hands = tremor::parse_hands(hands);
        o.set_state_radius(1e-3 * state_radius_mm);
        o.spectral.band_low_hz = band.first;
        o.spectral.band_high_hz = band.second;
        o.resample_rate_hz = rate_hz;
        o.bootstrap.resamples = bootstrap;
        o.signal.voluntary_filter = parse_enum<tremor::VoluntaryFilter>(voluntary);
        const tremor::TremorAnalysis a = tremor::analyse_tremor(from_object(recording), o);
        const nlohmann::json j = tremor::to_json(a);  // the keys of `mova tremor --json`
        py::dict d;
        d["spectral"] = spectra_dict(a.spectral);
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
        d["all"] = a.all ? py::object(severity_dict(*a.all)) : py::none();
        py::dict hand_dict;
        for (const auto& s : a.hands) hand_dict[py::str(to_string(s.hand))] = severity_dict(s);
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
          wd["message"] = with_python_names(w["message"].get<std::string>());
          warnings.append(wd);
        }
        d["warnings"] = warnings;
        d["parts"] = a.parts;
        d["postural"] = a.postural ? py::object(postural_dict(*a.postural)) : py::none();
        d["report"] = with_python_names(a.brief_report());
        return d;
      },
      arg("recording"), py::kw_only(), arg("cycles") = std::vector<std::pair<double, double>>{},
      arg("hands") = "", arg("state_radius_mm") = 0.5, arg("band") = std::make_pair(3.0, 12.0),
      arg("rate_hz") = 0.0, arg("bootstrap") = 1000, arg("voluntary") = "butterworth",
      "The tremor analysis of a phone recording of Paper IV's task, as `mova tremor`.\n\n"
      "cycles: [(start_s, end_s), …] or [] to find them at the rests; hands: 'right', 'left',\n"
      "'right,left' (blocks) or one per cycle; state_radius_mm: ring width r (8.20); band: the\n"
      "spectral tremor band [Hz]; rate_hz: resample onto it (0: only irregular recordings);\n"
      "voluntary: 'butterworth' (zero-phase 2 Hz low-pass, the default) or 'savgol' (the "
      "thesis').\n"
      "Returns a dict: spectral, rate_hz, resampled_hz, cycles, time_domain, all (pooled\n"
      "severity: d_mean_mm, d_std_mm, d_95_mm, their *_ci, invariant_distribution,\n"
      "frequency_hz, …), hands {'right': …, 'left': …}, signals (per analysed cycle, held\n"
      "samples: t_s, p_t2d [m], amplitude_m, amplitude_rms_m, voluntary_velocity), warnings\n"
      "([{code, message}]), parts (contiguous parts between time gaps), postural (a phone held\n"
      "with no cycle: amplitude_mm, rms_3d_mm, frequency_hz over the recording and windows\n"
      "[{t_start_s, t_end_s, amplitude_mm, rms_3d_mm, frequency_hz, axis_n}]; not the thesis'\n"
      "d_mean; None otherwise), report. Without a gyroscope only the spectra are computed\n"
      "(time_domain False, postural None).");
}

}  // namespace mova::python
