// mova frf REC -o FRF.csv: the controller's frequency response in closed loop by the joint
// input-output method, thesis (2.44).

#include <cmath>
#include <iostream>
#include <sstream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/control/frf.hpp"
#include "mova/control/frf_json.hpp"
#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"
#include "mova/signal/welch.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

Eigen::MatrixXd columns(const Recording& rec, const std::string& list, const char* role) {
  const std::vector<std::string> names = split_commas(list);
  Eigen::MatrixXd out(rec.size(), static_cast<Eigen::Index>(names.size()));
  for (std::size_t c = 0; c < names.size(); ++c) {
    const ExtraColumn* col = rec.find_extra(names[c]);
    if (col == nullptr) {
      Location where;
      where.file = rec.provenance.source;
      where.column_name = names[c];
      throw InputError(std::string("no column '") + names[c] + "' for the " + role, where,
                       std::string("name the ") + role + " columns with --" + role +
                           " (a balance recording has d1_Nm,d2_Nm / T1_Nm,T2_Nm / "
                           "phi1_rad,phi2_rad; a servo one d_V / u_V / phi_rad)");
    }
    // Checked here, where the file and the column are known: the library sees only a matrix.
    for (Eigen::Index k = 0; k < col->values.size(); ++k) {
      if (std::isfinite(col->values(k))) continue;
      Location where;
      where.file = rec.provenance.source;
      where.column_name = names[c];
      where.sample = k;
      throw InputError("non-finite value (" + number(col->values(k)) + ") at t = " +
                           number(rec.t_s(k)) + " s in the " + role + " column '" + names[c] + "'",
                       where,
                       "the FRF needs every sample of d, T and phi: repair the value, or cut the "
                       "recording before or after it");
    }
    out.col(static_cast<Eigen::Index>(c)) = col->values;
  }
  return out;
}

struct FrfCommand {
  InputOptions input;
  std::optional<std::filesystem::path> output;
  std::optional<std::filesystem::path> json_path;
  std::string disturbance = "d1_Nm,d2_Nm";
  std::string controller_output = "T1_Nm,T2_Nm";
  std::string controller_input = "phi1_rad,phi2_rad";
  double period_s = 20.0;
  double skip_s = 0.0;
  std::vector<double> settle_after_s;

  void run() const {
    if (!output) throw ConfigError("mova frf needs -o FRF.csv. Fix: add -o frf.csv");
    OutputFiles outputs;
    outputs.add_input(input.path);
    outputs.add_output(output, "-o");
    outputs.add_output(json_path, "--json");
    outputs.check();
    const Recording rec = input.read(InputOptions::Mag::kLeaveOut);
    // Welch's segments are periods of the multisine: a gap would shift every later one.
    io::require_contiguous(rec, "the frequency response");
    const Eigen::MatrixXd d = columns(rec, disturbance, "disturbance");
    const Eigen::MatrixXd T = columns(rec, controller_output, "output");
    const Eigen::MatrixXd phi = columns(rec, controller_input, "input");
    const double fs = rec.nominal_rate_hz;
    const auto segment = static_cast<Eigen::Index>(std::lround(period_s * fs));

    // The excited frequencies: the lines of d's spectrum over one period (a multisine puts its
    // power on a few harmonics and none between them).
    control::FrfOptions options;
    options.skip_s = skip_s;
    options.settle_after_s = settle_after_s;
    signal::WelchOptions w = options.welch;
    w.segment_samples = segment;
    w.nfft = segment;
    const auto skip = static_cast<Eigen::Index>(std::lround(skip_s * fs));
    if (skip + segment > rec.size()) {
      throw InputError("the recording (" + std::to_string(rec.size()) +
                           " samples) is shorter than the skip plus one period (" +
                           std::to_string(skip + segment) + ")",
                       {rec.provenance.source, {}, {}, {}, {}},
                       "give --period the multisine's period and record at least one");
    }
    Eigen::VectorXd power = Eigen::VectorXd::Zero(segment / 2 + 1);
    Eigen::VectorXd f_all;
    for (Eigen::Index c = 0; c < d.cols(); ++c) {
      const signal::PowerSpectrum p = signal::welch(d.col(c).tail(rec.size() - skip), fs, w);
      power += p.psd;
      f_all = p.f_hz;
    }
    std::vector<double> lines;
    for (Eigen::Index k = 1; k < power.size(); ++k) {
      if (power(k) > 1e-6 * power.maxCoeff()) lines.push_back(f_all(k));
    }
    if (lines.empty()) {
      throw InputError("the disturbance excites no frequency",
                       {rec.provenance.source, {}, {}, {}, {}}, "check the disturbance columns");
    }
    const Eigen::VectorXd f =
        Eigen::Map<const Eigen::VectorXd>(lines.data(), static_cast<Eigen::Index>(lines.size()));
    const control::FrequencyResponse frf =
        control::estimate_frf(d, T, phi, fs, f, segment, options);

    std::vector<std::string> names{"f_hz"};
    const Eigen::Index n_out = T.cols(), n_in = phi.cols();
    for (Eigen::Index i = 0; i < n_out; ++i) {
      for (Eigen::Index j = 0; j < n_in; ++j) {
        const std::string h = "H" + std::to_string(i + 1) + std::to_string(j + 1);
        names.push_back(h + "_mag");
        names.push_back(h + "_phase_deg");
      }
    }
    names.emplace_back("condition");
    Eigen::MatrixXd table(frf.f_hz.size(), static_cast<Eigen::Index>(names.size()));
    for (Eigen::Index k = 0; k < frf.f_hz.size(); ++k) {
      Eigen::Index c = 0;
      table(k, c++) = frf.f_hz(k);
      for (Eigen::Index i = 0; i < n_out; ++i) {
        for (Eigen::Index j = 0; j < n_in; ++j) {
          const std::complex<double> h = frf.H[static_cast<std::size_t>(k)](i, j);
          table(k, c++) = std::abs(h);
          table(k, c++) = std::arg(h) * 180.0 / 3.14159265358979323846;
        }
      }
      table(k, c) = frf.condition(k);
    }
    // A singular S_dphi gives an infinite condition number: that column may say so.
    std::vector<bool> finite(names.size(), true);
    finite.back() = false;
    const std::string cause =
        "the disturbance does not excite every channel in the periods used (--skip, "
        "--settle-after, --period), or the columns hold values that are too large";
    outputs.stage_table(*output, names, table, cause, finite);
    nlohmann::json out = control::to_json(frf);
    out["input"] = input.path.string();
    out["output"] = output->string();
    const std::vector<Warning> warnings = plausibility_warnings(rec);
    add_warnings_json(out, warnings);
    outputs.stage_json(json_path, out, cause);
    outputs.commit();
    std::cout << "wrote " << output->string() << ": FRF (T = -H phi) at " << frf.f_hz.size()
              << " excited frequencies " << fixed(frf.f_hz(0), 3) << "-"
              << fixed(frf.f_hz(frf.f_hz.size() - 1), 3) << " Hz from " << frf.segments
              << " periods of " << fixed(period_s, 2) << " s; |H11| at " << fixed(frf.f_hz(0), 3)
              << " Hz = " << fixed(std::abs(frf.H[0](0, 0)), 1) << "\n";
    if (frf.condition.maxCoeff() > 1e8) {
      std::cout << "  warning: S_dphi is singular at some frequencies (condition "
                << frf.condition.maxCoeff()
                << "): the disturbance channels do not excite independently in the periods "
                   "used; keep periods from both experiments (--skip, --settle-after)\n";
    }
    print_warnings(warnings);
  }
};

}  // namespace

void add_frf_command(CLI::App& app) {
  auto command = std::make_shared<FrfCommand>();
  CLI::App* sub = app.add_subcommand(
      "frf",
      "Frequency response of a controller in closed loop, joint input-output method (2.44), "
      "at the excited frequencies of a periodic disturbance");
  command->input.add_to(sub);
  sub->add_option("-o,--output", command->output, "the FRF table (.csv): f_hz, |H_ij|, phase");
  sub->add_option("--json", command->json_path, "a summary");
  sub->add_option("--disturbance", command->disturbance, "columns of d, comma separated");
  sub->add_option("--controller-output", command->controller_output,
                  "columns of the controller output T, comma separated");
  sub->add_option("--controller-input", command->controller_input,
                  "columns of the controller input phi, comma separated");
  sub->add_option("--period", command->period_s,
                  "[s] period of the multisine; Welch segments are one period (balance: 20, "
                  "servo: 5)")
      ->check(positive_number());
  sub->add_option("--skip", command->skip_s, "[s] leading transient to leave out")
      ->check(non_negative_number());
  sub->add_option("--settle-after", command->settle_after_s,
                  "[s] times at which the excitation changes (a balance recording: 40, where d2 "
                  "changes sign); the period after each is left out")
      ->delimiter(',');
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
