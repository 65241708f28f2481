// mova tremor REC --json OUT.json: the tremor analysis of a phone recording of Paper IV's task
// (thesis chapter 8): spectra of every axis, and with a gyroscope the time-domain tremor signal,
// its Markov-chain severity d_mean/d_std/d_95 with bootstrap intervals, and its frequency; a
// phone held with no cycle gets the postural displacement amplitude instead.
// mova tremor compare A B …: the severity of several sessions side by side (thesis Table 8.3).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/error.hpp"
#include "mova/io/recording_stream.hpp"
#include "mova/tremor/analysis.hpp"
#include "mova/tremor/analysis_json.hpp"
#include "mova/tremor/analysis_stream.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

using tremor::Hand;
using tremor::TremorAnalysis;
using tremor::TremorOptions;
using tremor::TremorSummary;

// Options of the analysis shared by `tremor` and `tremor compare`.
struct AnalysisFlags {
  std::string cycles = "auto";
  std::string hand;
  double state_radius_mm = 0.5;
  std::string band = "3:12";
  int bootstrap = 1000;
  std::string voluntary = "butterworth";
  bool spectra_only = false;

  void add_to(CLI::App* sub, bool with_cycles) {
    if (with_cycles) {
      sub->add_flag("--spectra-only", spectra_only,
                    "only the spectra (8.1)-(8.3): no cycles, severity or postural tremor; a "
                    "regular recording without gaps is then read in blocks, in memory that does "
                    "not grow with its length (so is one without a gyroscope)");
      sub->add_option("--cycles", cycles,
                      "movement cycles: auto (between the rests on the table) or START:END,… in "
                      "seconds");
    }
    sub->add_option("--hand", hand,
                    "who performed the cycles: right or left (all cycles), or an order such as "
                    "right,left (equal blocks of cycles, e.g. three with each hand) or one hand "
                    "per cycle");
    sub->add_option("--state-radius-mm", state_radius_mm,
                    "[mm] ring width r of the amplitude states (8.20), 0.05-10; enlarged, and "
                    "reported, when the chain is not irreducible")
        ->check(CLI::Range(0.05, 10.0));
    sub->add_option("--band", band, "[Hz] tremor band LOW:HIGH for the spectral power (8.1)");
    sub->add_option("--voluntary", voluntary,
                    "voluntary-movement filter: butterworth (default: zero-phase 2 Hz low-pass, "
                    "follows quick lifts to the ear) or savgol (the thesis' 1 s cubic "
                    "Savitzky-Golay)")
        ->check(CLI::IsMember(enum_printed_names<tremor::VoluntaryFilter>()));
    sub->add_option("--bootstrap", bootstrap,
                    "bootstrap resamples over cycles for the 95 % intervals (>= 10)")
        ->check(CLI::Range(10, 1000000));
  }

  [[nodiscard]] TremorOptions options(double rate_hz) const {
    TremorOptions o;
    double low = 0.0, high = 0.0;
    char tail = 0;
    if (std::sscanf(band.c_str(), " %lf : %lf %c", &low, &high, &tail) != 2 ||
        !std::isfinite(low) || !std::isfinite(high) || low < 0.0 || high <= low) {
      throw ConfigError("--band '" + band +
                        "' is not a frequency band. Fix: give LOW:HIGH in Hz with 0 <= LOW < "
                        "HIGH, e.g. --band 3:12 (the thesis' tremor band)");
    }
    o.spectral.band_low_hz = low;
    o.spectral.band_high_hz = high;
    // The held phone's displacement is band-passed to the same band; its band-pass needs a
    // lower edge above the drift high-pass (1 Hz).
    if (low > o.postural.drift_cutoff_hz) {
      o.postural.band_low_hz = low;
      o.postural.band_high_hz = high;
    }
    o.resample_rate_hz = rate_hz;
    if (cycles != "auto") o.cycle_ranges = tremor::parse_time_ranges(cycles);
    if (!hand.empty()) o.hands = tremor::parse_hands(hand);
    o.set_state_radius(1e-3 * state_radius_mm);
    o.bootstrap.resamples = bootstrap;
    o.signal.voluntary_filter = parse_enum<tremor::VoluntaryFilter>(voluntary);
    o.spectra_only = spectra_only;
    o.validate();
    return o;
  }
};

// The library's keys (tremor::to_json) and the recording's; the warnings name the CLI's flags.
nlohmann::json analysis_json(const Recording& rec, Eigen::Index samples, const TremorAnalysis& a) {
  nlohmann::json out = tremor::to_json(a);
  out["file"] = rec.provenance.source;
  out["samples"] = samples;
  for (nlohmann::json& w : out["warnings"]) {
    w["message"] = with_cli_flags(w["message"].get<std::string>());
  }
  out["notes"] = rec.provenance.notes;
  return out;
}

// Why a tremor result could hold non-finite numbers.
constexpr const char* kTremorCause =
    "the sample rate (--rate) or the sensor values are far outside a phone's (check the units, "
    "--acc-unit/--gyr-unit)";

// One row per sample of every analysed cycle: the tremor signal for plotting, streamed cycle by
// cycle (no table of every cycle sample is staged beside the signals).
void stream_signal_csv(OutputFiles& outputs, const std::filesystem::path& path,
                       const TremorAnalysis& a) {
  // amplitude_rms_mm is NaN outside the held part of a cycle.
  OutputFiles::StreamedTable& table =
      outputs.stream_table(path,
                           {"t_s", "cycle", "hand", "held", "tremor_x_mm", "tremor_y_mm",
                            "amplitude_mm", "amplitude_rms_mm", "voluntary_speed_m_s"},
                           kTremorCause, {true, true, true, true, true, true, true, false, true});
  for (const auto& s : a.signals) {
    const tremor::TremorSignal& ts = s.signal;
    Eigen::MatrixXd rows(ts.t_s.size(), 9);
    for (Eigen::Index k = 0; k < ts.t_s.size(); ++k) {
      const bool held = k >= s.held_offset && k < s.held_offset + s.held_count;
      rows.row(k) << ts.t_s(k), static_cast<double>(s.cycle + 1),
          static_cast<double>(a.cycles[s.cycle].hand), held ? 1.0 : 0.0, 1e3 * ts.p_t2d(k, 0),
          1e3 * ts.p_t2d(k, 1), 1e3 * ts.amplitude_m(k),
          held ? 1e3 * s.amplitude_rms_m(k - s.held_offset) : std::nan(""), ts.v_v.row(k).norm();
    }
    table.write(rows);
  }
}

// The samples the plausibility checks look at: a recording of up to 65536 samples (11 min at
// 100 Hz) whole, a longer one's first 65536, as the block-read path does (their moving means
// over the whole of a long recording would hold ~145 bytes per sample beside it).
Recording plausibility_sample(const Recording& rec) {
  constexpr Eigen::Index kSamples = Eigen::Index{1} << 16;
  if (rec.size() <= kSamples) return rec;
  Recording head;
  head.t_s = rec.t_s.head(kSamples);
  for (const ImuSamples& imu : rec.imus) {
    ImuSamples& to = head.imus.emplace_back();
    to.acc_unit = imu.acc_unit;
    to.gyr_unit = imu.gyr_unit;
    to.mag_unit = imu.mag_unit;
    for (auto [from, into] : {std::pair{&imu.acc, &to.acc}, std::pair{&imu.gyr, &to.gyr},
                              std::pair{&imu.mag, &to.mag}}) {
      if (from->rows() > 0) *into = from->topRows(kSamples);
    }
  }
  head.nominal_rate_hz = rec.nominal_rate_hz;
  head.resampled = rec.resampled;
  head.provenance = rec.provenance;
  return head;
}

struct TremorCommand {
  InputOptions input;
  AnalysisFlags flags;
  std::optional<std::filesystem::path> json_path;
  std::optional<std::filesystem::path> signal_path;

  void run() const {
    if (input.path.empty()) {
      throw ConfigError(
          "mova tremor needs a recording: mova tremor REC --json OUT.json (or "
          "mova tremor compare A B …)");
    }
    const TremorOptions options = flags.options(input.rate_hz);
    OutputFiles outputs;
    outputs.add_input(input.path);
    outputs.add_output(json_path, "--json");
    outputs.add_output(signal_path, "-o");
    outputs.check();
    auto start = std::chrono::steady_clock::now();
    // Only the spectra (asked for, or no gyroscope): a regular recording is read in blocks, in
    // memory that does not grow with its length; else (or when it needs resampling, has gaps,
    // missing samples …) the whole recording is read and analysed.
    tremor::StreamedRecording seen;
    std::optional<TremorAnalysis> streamed;
    if (!input.resample) {
      streamed = tremor::analyse_tremor_spectra_streamed(
          [this] { return io::RecordingStream(input.path, input.read_options()); }, options, &seen);
    }
    Recording rec;
    Eigen::Index samples = 0;
    std::vector<Warning> warnings;
    TremorAnalysis a;
    if (streamed) {
      // The plausibility checks look at the first block (65536 samples, 11 min at 100 Hz).
      rec = std::move(seen.first_block);
      rec.provenance.notes = seen.notes;
      samples = seen.samples;
      warnings = plausibility_warnings(rec);
      a = std::move(*streamed);
    } else {
      rec = input.read(InputOptions::Mag::kUnlessGapped);
      start = std::chrono::steady_clock::now();  // the analysis, as before the streamed path
      samples = rec.size();
      warnings = plausibility_warnings(plausibility_sample(rec));
      // Given away: the analysis releases the sensor samples once it has used them (a long
      // recording's columns and the postural chain are then not held at once); the report
      // needs only the provenance.
      Recording analysed = std::move(rec);
      rec = Recording{};
      rec.provenance = analysed.provenance;
      TremorOptions lean = options;
      lean.keep_signal_intermediates = false;  // -o and the summaries use none of them
      a = tremor::analyse_tremor(std::move(analysed), lean);
    }
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << rec.provenance.source << "\n" << with_cli_flags(a.brief_report());
    print_notes(rec);
    print_warnings(warnings);
    nlohmann::json out = analysis_json(rec, samples, a);
    add_warnings_json(out, warnings, "tremor");
    out["elapsed_s"] = elapsed_s;
    outputs.stage_json(json_path, out, kTremorCause);
    // Without a cycle the spectra (and, with a gyroscope, the postural amplitude) are the
    // result: exit 0, the warnings say why there is no severity.
    if (signal_path && a.time_domain) stream_signal_csv(outputs, *signal_path, a);
    outputs.commit();
    if (signal_path && a.time_domain) {
      std::cout << "wrote " << signal_path->string() << "\n";
    } else if (signal_path) {
      std::cout << "no tremor signal written to " << signal_path->string()
                << ": no movement cycle was analysed (see the warnings)\n";
    }
    std::cout << "analysed in " << fixed(elapsed_s, 3) << " s\n";
  }
};

// The sessions' severity side by side, per hand (thesis Table 8.3).
struct CompareCommand {
  std::vector<std::filesystem::path> paths;
  std::string labels;
  InputOptions input;  // reading options shared by every file (path unused)
  AnalysisFlags flags;
  std::optional<std::filesystem::path> json_path;

  [[nodiscard]] std::vector<std::string> label_list() const {
    std::vector<std::string> out;
    if (labels.empty()) {
      for (const auto& p : paths) out.push_back(p.stem().string());
      return out;
    }
    out = split_commas(labels);
    if (out.size() != paths.size()) {
      throw ConfigError("--labels names " + std::to_string(out.size()) + " settings for " +
                        std::to_string(paths.size()) +
                        " recordings. Fix: one label per recording, comma-separated, in the "
                        "same order");
    }
    return out;
  }

  void run() const {
    if (paths.size() < 2) {
      throw ConfigError("mova tremor compare needs at least two recordings");
    }
    const std::vector<std::string> names = label_list();
    TremorOptions options = flags.options(input.rate_hz);
    OutputFiles outputs;
    for (const auto& path : paths) outputs.add_input(path);
    outputs.add_output(json_path, "--json");
    outputs.check();
    // A session that cannot be read or analysed becomes a row with its reason; the others are
    // still compared.
    std::vector<std::optional<Recording>> recordings(paths.size());
    std::vector<std::string> errors(paths.size());
    for (std::size_t i = 0; i < paths.size(); ++i) {
      InputOptions in = input;
      in.path = paths[i];
      try {
        recordings[i] = in.read(InputOptions::Mag::kUnlessGapped);
      } catch (const InputError& e) {
        errors[i] = "cannot be read: " + with_cli_flags(e.what());
      }
    }
    // d_mean, d_std and d_95 depend on the ring width (d_95 is a multiple of it): every session
    // is analysed at the widest ring any of them needed to be irreducible.
    std::vector<std::optional<TremorAnalysis>> analyses(paths.size());
    for (;;) {
      double widest = options.markov.state_radius_m;
      for (std::size_t i = 0; i < recordings.size(); ++i) {
        analyses[i].reset();
        if (!errors[i].empty()) continue;
        std::cerr << "[" << i + 1 << "/" << paths.size() << "] " << names[i] << ": "
                  << paths[i].string() << "\n";
        try {
          analyses[i] = tremor::analyse_tremor(*recordings[i], options);
        } catch (const InputError& e) {
          errors[i] = "cannot be analysed: " + with_cli_flags(e.what());
          continue;
        }
        const TremorAnalysis& a = *analyses[i];
        if (!a.time_domain) {
          errors[i] = "no time-domain tremor severity";
          for (const tremor::TremorWarning& w : a.warnings) {
            if (w.code == "no_gyroscope" || w.code == "no_cycles" ||
                w.code == "no_cycle_analysed" || w.code == "no_rest_before_cycle") {
              errors[i] += "; " + with_cli_flags(w.message);
            }
          }
          analyses[i].reset();
          continue;
        }
        widest = std::max(widest, a.all->markov.estimate.state_radius_m);
        for (const TremorSummary& h : a.hands) {
          widest = std::max(widest, h.markov.estimate.state_radius_m);
        }
      }
      if (widest <= options.markov.state_radius_m) break;
      std::cerr << "a session needed rings of " << fixed(1e3 * widest, 2)
                << " mm: analysing every session at that width\n";
      options.set_state_radius(widest);
    }
    std::vector<std::size_t> analysed;
    for (std::size_t i = 0; i < analyses.size(); ++i) {
      if (analyses[i]) analysed.push_back(i);
    }
    // Groups: each hand that every analysed session has; else all cycles pooled.
    std::vector<Hand> groups;
    for (Hand h : {Hand::kRight, Hand::kLeft}) {
      bool everywhere = !analysed.empty();
      for (std::size_t i : analysed) {
        const TremorAnalysis& a = *analyses[i];
        everywhere = everywhere && std::any_of(a.hands.begin(), a.hands.end(),
                                               [h](const TremorSummary& s) { return s.hand == h; });
      }
      if (everywhere) groups.push_back(h);
    }
    if (groups.empty()) groups.push_back(Hand::kUnknown);
    const auto summary = [&analyses](std::size_t i, Hand h) -> const TremorSummary& {
      const TremorAnalysis& a = *analyses[i];
      if (h == Hand::kUnknown) return *a.all;
      return *std::find_if(a.hands.begin(), a.hands.end(),
                           [h](const TremorSummary& s) { return s.hand == h; });
    };

    nlohmann::json out;
    out["sessions"] = nlohmann::json::array();
    for (std::size_t i = 0; i < paths.size(); ++i) {
      out["sessions"].push_back(
          {{"label", names[i]},
           {"file", paths[i].string()},
           {"analysed", analyses[i].has_value()},
           {"error", errors[i].empty() ? nlohmann::json(nullptr) : nlohmann::json(errors[i])}});
    }
    std::cout << "Tremor severity (thesis Table 8.3), 95 % bootstrap intervals over cycles; rings "
              << fixed(1e3 * options.markov.state_radius_m, 2) << " mm, voluntary filter "
              << to_string(options.signal.voluntary_filter) << "\n";
    out["state_radius_mm"] = 1e3 * options.markov.state_radius_m;
    out["voluntary_filter"] = to_string(options.signal.voluntary_filter);
    nlohmann::json hands = nlohmann::json::object();
    for (Hand h : groups) {
      const std::string group = h == Hand::kUnknown ? "all" : std::string(enum_name(h));
      std::cout << "\n" << (h == Hand::kUnknown ? "All cycles" : group + " hand") << "\n";
      std::cout << "  setting         d_mean [mm]          d_std [mm]           d_95 [mm]\n";
      nlohmann::json rows = nlohmann::json::array();
      std::optional<std::size_t> best;
      for (std::size_t i = 0; i < paths.size(); ++i) {
        if (!analyses[i]) {
          std::cout << "  " << names[i] << ": not analysed (" << errors[i] << ")\n";
          rows.push_back({{"label", names[i]}, {"error", errors[i]}});
          continue;
        }
        const TremorSummary& s = summary(i, h);
        const auto& m = s.markov;
        const auto cell = [&m](double v, const tremor::Interval& ci) {
          char buf[64];
          if (m.available) {
            std::snprintf(buf, sizeof buf, "%5.2f [%5.2f,%5.2f]", 1e3 * v, 1e3 * ci.low,
                          1e3 * ci.high);
          } else {
            std::snprintf(buf, sizeof buf, "%5.2f              ", 1e3 * v);
          }
          return std::string(buf);
        };
        char line[256];
        std::snprintf(line, sizeof line, "  %-14s %s  %s  %s\n", names[i].c_str(),
                      cell(m.estimate.d_mean_m, m.d_mean_m).c_str(),
                      cell(m.estimate.d_std_m, m.d_std_m).c_str(),
                      cell(m.estimate.d_95_m, m.d_95_m).c_str());
        std::cout << line;
        nlohmann::json row = tremor::to_json(s);
        row["label"] = names[i];
        row["error"] = nullptr;
        rows.push_back(row);
        if (!best || m.estimate.d_mean_m < summary(*best, h).markov.estimate.d_mean_m) best = i;
      }
      if (!best) {
        hands[group] = {
            {"rows", rows}, {"best", nullptr}, {"best_versus", nlohmann::json::array()}};
        continue;
      }
      // The best setting has the smallest d_mean; it is clearly better than another one when
      // its interval lies wholly below the other's.
      const auto& b = summary(*best, h).markov;
      nlohmann::json versus = nlohmann::json::array();
      std::cout << "  best: " << names[*best] << " (smallest d_mean)\n";
      for (std::size_t i : analysed) {
        if (i == *best) continue;
        const auto& o = summary(i, h).markov;
        const bool known = b.available && o.available;
        const bool separated = known && b.d_mean_m.high < o.d_mean_m.low;
        const double difference = 1e3 * (o.estimate.d_mean_m - b.estimate.d_mean_m);
        std::cout << "    vs " << names[i] << ": d_mean " << fixed(difference, 2) << " mm larger; "
                  << (!known      ? "no intervals (too few cycles)"
                      : separated ? "larger than the intervals (they do not overlap)"
                                  : "within the intervals (they overlap): not a clear difference")
                  << "\n";
        versus.push_back({{"label", names[i]},
                          {"d_mean_difference_mm", difference},
                          {"larger_than_intervals",
                           known ? nlohmann::json(separated) : nlohmann::json(nullptr)}});
      }
      hands[group] = {{"rows", rows}, {"best", names[*best]}, {"best_versus", versus}};
    }
    out["hands"] = hands;
    auto warnings = nlohmann::json::array();
    for (std::size_t i : analysed) {
      for (const auto& w : analyses[i]->warnings) {
        warnings.push_back(
            {{"session", names[i]}, {"code", w.code}, {"message", with_cli_flags(w.message)}});
      }
    }
    out["warnings"] = warnings;
    if (!warnings.empty()) {
      std::cout << "\n" << warnings.size() << " warning(s); see mova tremor FILE for each\n";
    }
    outputs.stage_json(json_path, out, kTremorCause);
    outputs.commit();
    if (analysed.empty()) {
      // Only bad input (exit 2) when no session could even be read.
      const bool none_read = std::all_of(errors.begin(), errors.end(), [](const std::string& e) {
        return e.rfind("cannot be read", 0) == 0;
      });
      if (none_read) {
        throw InputError("no session could be read (each row above says why)", Location{},
                         "give recordings that mova info can read");
      }
      throw CommandFailure(
          "no session could be analysed (each row above says why), so there is nothing to "
          "compare");
    }
  }
};

}  // namespace

void add_tremor_command(CLI::App& app) {
  auto command = std::make_shared<TremorCommand>();
  CLI::App* sub = app.add_subcommand(
      "tremor",
      "Tremor of a phone recording (Paper IV): spectra per axis, and with a gyroscope the "
      "time-domain tremor of the lift-to-ear cycles, its severity d_mean/d_std/d_95 (Markov "
      "chain, with 95 % intervals) and frequency, per hand; a phone held with no cycle gets "
      "the postural displacement amplitude and frequency per 10 s window instead");
  // Gaps reach the analysis, whose resampling refuses them with where they are and what to do.
  command->input.allow_gaps = true;
  command->input.add_to(sub, false, false);
  sub->get_option("REC")->required(false);
  sub->get_option("--rate")->description(
      "[Hz] resample onto this rate (default: only irregular recordings, at their median rate); "
      "the rate of a file without a time column");
  command->flags.add_to(sub, true);
  sub->add_option("--json", command->json_path, "write the results as JSON to this file");
  sub->add_option("-o,--output", command->signal_path,
                  "write the tremor signal of every cycle as CSV to this file");

  auto compare = std::make_shared<CompareCommand>();
  CLI::App* cmp = sub->add_subcommand(
      "compare",
      "Compare sessions (e.g. DBS settings): severity per hand side by side (thesis Table 8.3), "
      "the best setting and whether the differences exceed the 95 % intervals");
  cmp->add_option("RECS", compare->paths, "two or more recordings")->required();
  cmp->add_option("--labels", compare->labels,
                  "one label per recording, comma-separated (default: the file names)");
  cmp->add_option("--rate", compare->input.rate_hz, "[Hz] resample every recording onto this rate")
      ->check(positive_number());
  compare->input.allow_gaps = true;
  compare->flags.add_to(cmp, false);
  cmp->add_option("--json", compare->json_path, "write the comparison as JSON to this file");
  cmp->callback([compare] { compare->run(); });

  sub->callback([command, sub] {
    if (sub->got_subcommand("compare")) return;
    command->run();
  });
}

}  // namespace mova::cli
