// The tremor analysis as JSON (see mova/tremor/analysis_json.hpp): the one place its keys live.

#include "mova/tremor/analysis_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "../core/json_arrays.hpp"

namespace mova::tremor {
namespace {

using detail::finite_or_null;
using detail::json_array;

nlohmann::json mm(double metres) {
  return std::isfinite(metres) ? nlohmann::json(1e3 * metres) : nlohmann::json(nullptr);
}

nlohmann::json mm_interval(const MarkovBootstrapResult& b, const Interval& i) {
  if (!b.available) return nullptr;
  return nlohmann::json::array({1e3 * i.low, 1e3 * i.high});
}

// The group a summary belongs to: its hand, or "all" for the pooled cycles.
std::string group_name(const TremorSummary& s) {
  return s.hand == Hand::kUnknown ? "all" : std::string(enum_name(s.hand));
}

}  // namespace

nlohmann::json no_severity_json() {
  nlohmann::json j;
  for (const char* key :
       {"state_radius_mm", "d_mean_mm", "d_std_mm", "d_95_mm", "d_mean_mm_ci", "d_std_mm_ci",
        "d_95_mm_ci", "invariant_distribution", "frequency_hz", "amplitude"}) {
    j[key] = nullptr;
  }
  return j;
}

nlohmann::json to_json(const TremorSummary& s) {
  nlohmann::json j;
  const MarkovResult& m = s.markov.estimate;
  // One ring: every amplitude is below r, and d_mean = d_95 = r would measure the ring, not the
  // tremor (the warning says so).
  const bool resolved = m.states > 1;
  j["cycles_analysed"] = s.cycles.size();
  j["state_radius_mm"] = 1e3 * m.state_radius_m;
  j["state_radius_enlarged"] = m.radius_enlarged;
  j["d_mean_mm"] = resolved ? mm(m.d_mean_m) : nullptr;
  j["d_std_mm"] = resolved ? mm(m.d_std_m) : nullptr;
  j["d_95_mm"] = resolved ? mm(m.d_95_m) : nullptr;
  j["d_mean_mm_ci"] = resolved ? mm_interval(s.markov, s.markov.d_mean_m) : nullptr;
  j["d_std_mm_ci"] = resolved ? mm_interval(s.markov, s.markov.d_std_m) : nullptr;
  j["d_95_mm_ci"] = resolved ? mm_interval(s.markov, s.markov.d_95_m) : nullptr;
  j["ci_level"] = s.markov.level;
  j["bootstrap_resamples"] = s.markov.resamples_used;
  j["invariant_distribution"] = json_array(m.invariant_distribution.transpose());
  j["states"] = m.states;
  const FrequencyResult& f = s.frequency;
  j["frequency_hz"] = {{"mean", finite_or_null(f.mean_hz)},
                       {"median", finite_or_null(f.median_hz)},
                       {"estimates", f.frequencies_hz.size()},
                       {"histogram",
                        {{"edges_hz", json_array(f.histogram_edges_hz)},
                         {"counts", json_array(f.histogram_counts)}}}};
  j["amplitude"] = {{"kinetic_rms_mm", mm(s.kinetic_rms_m)},
                    {"postural_rms_mm", mm(s.postural_rms_m)},
                    {"kinetic_samples", s.kinetic_samples},
                    {"postural_samples", s.postural_samples}};
  return j;
}

nlohmann::json to_json(const PosturalResult& p) {
  auto windows = nlohmann::json::array();
  for (const PosturalWindow& w : p.windows) {
    windows.push_back({{"t_start_s", w.t_start_s},
                       {"t_end_s", w.t_end_s},
                       {"amplitude_mm", mm(w.amplitude_m)},
                       {"rms_3d_mm", mm(w.rms_3d_m)},
                       {"frequency_hz", finite_or_null(w.frequency_hz)}});
  }
  return {{"definition",
           "peak amplitude of the dominant sinusoid: sqrt(2) x RMS of the band-passed tremor "
           "displacement along its principal axis (gravity removed by the orientation filter, "
           "integrated twice); not the thesis' d_mean"},
          {"band_hz", {p.band_low_hz, p.band_high_hz}},
          {"window_s", p.window_s},
          {"amplitude_mm", mm(p.amplitude_m)},
          {"rms_3d_mm", mm(p.rms_3d_m)},
          {"frequency_hz", finite_or_null(p.frequency_hz)},
          {"windows", windows}};
}

nlohmann::json to_json(const TremorAnalysis& a) {
  nlohmann::json out;
  out["rate_hz"] = a.rate_hz;
  out["resampled_hz"] = a.resampled_hz ? nlohmann::json(*a.resampled_hz) : nlohmann::json(nullptr);
  out["band_hz"] = {a.spectral.band_low_hz, a.spectral.band_high_hz};
  out["voluntary_filter"] = to_string(a.voluntary_filter);
  nlohmann::json spectral;
  for (const AxisSpectrum& axis : a.spectral.axes) {
    spectral[axis.name] = {{"power", axis.power},
                           {"unit", "(" + axis.unit + ")^2"},
                           {"dominant_frequency_hz", axis.dominant_frequency_hz},
                           {"psd",
                            {{"f_hz", json_array(axis.spectrum.f_hz)},
                             {"density", json_array(axis.spectrum.psd)},
                             {"unit", "(" + axis.unit + ")^2/Hz"},
                             {"segments", axis.spectrum.segments},
                             {"nfft", axis.spectrum.nfft}}}};
  }
  // Tools look for every axis: one without its sensor is null.
  for (const char* axis : {"acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z"}) {
    if (!spectral.contains(axis)) spectral[axis] = nullptr;
  }
  out["spectral"] = spectral;
  out["time_domain"] = a.time_domain;
  auto cycles = nlohmann::json::array();
  for (std::size_t i = 0; i < a.cycles.size(); ++i) {
    const MovementCycle& c = a.cycles[i];
    bool analysed = false;
    for (const auto& s : a.signals) analysed = analysed || s.cycle == i;
    cycles.push_back({{"start_s", c.start_s},
                      {"end_s", c.end_s},
                      {"held_start_s", c.held_start_s},
                      {"held_end_s", c.held_end_s},
                      {"hand", enum_name(c.hand)},
                      {"analysed", analysed},
                      {"pose_change_deg", c.pose_change_deg}});
  }
  out["cycles"] = cycles;
  out.update(a.all ? to_json(*a.all) : no_severity_json());
  nlohmann::json hands = nlohmann::json::object();
  for (const TremorSummary& s : a.hands) hands[group_name(s)] = to_json(s);
  out["hands"] = hands;
  out["postural"] = a.postural ? to_json(*a.postural) : nlohmann::json(nullptr);
  out["parts"] = a.parts;
  auto warnings = nlohmann::json::array();
  for (const TremorWarning& w : a.warnings) {
    warnings.push_back({{"code", w.code}, {"message", w.message}});
  }
  out["warnings"] = warnings;
  return out;
}

}  // namespace mova::tremor
