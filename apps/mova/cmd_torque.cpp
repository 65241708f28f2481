// mova torque REC -o OUT.csv: joint torques of a balance recording by inverse dynamics from its
// two IMUs (Paper III (7.13)–(7.15)).

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <sstream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/balance/torque.hpp"
#include "mova/balance/torque_json.hpp"
#include "mova/core/error.hpp"
#include "mova/sysid/metrics.hpp"
#include "mova/sysid/metrics_json.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

struct TorqueCommand {
  InputOptions input;
  std::optional<std::filesystem::path> output;
  std::optional<std::filesystem::path> json_path;
  double lambda = 1e-4;
  Eigen::Index window = 0;
  Eigen::Index overlap = 50;
  double acc_variance = 4.0;
  double mass_kg = 75.0;
  double height_m = 1.80;

  void run() const {
    if (!output) throw ConfigError("mova torque needs -o OUT.csv. Fix: add -o torques.csv");
    OutputFiles outputs;
    outputs.add_input(input.path);
    outputs.add_output(output, "-o");
    outputs.add_output(json_path, "--json");
    outputs.check();
    balance::BalanceTorqueOptions o;
    o.body = biomech::winter_double_pendulum(mass_kg, height_m);
    o.solver = {lambda, window, overlap};
    o.acc_noise_variance_m2_s4 = acc_variance;
    o.solver.validate();
    Recording rec = input.read(InputOptions::Mag::kLeaveOut);
    const balance::BalanceTorqueResult r = balance::estimate_balance_torque(rec, o);

    // A file that went through mova torque before gets fresh estimates, not a second copy.
    const char* names[] = {"phi1_hat_rad",    "phi2_hat_rad", "dphi1_hat_rad_s",
                           "dphi2_hat_rad_s", "T1_hat_Nm",    "T2_hat_Nm"};
    std::erase_if(rec.extra, [&](const ExtraColumn& c) {
      return std::find(std::begin(names), std::end(names), c.name) != std::end(names);
    });
    for (int c = 0; c < 4; ++c) rec.extra.push_back({names[c], r.states.col(c)});
    rec.extra.push_back({"T1_hat_Nm", r.estimate.torque.col(0)});
    rec.extra.push_back({"T2_hat_Nm", r.estimate.torque.col(1)});
    const std::string cause =
        "the regularisation (--lambda) is too large or too small for the data, or the time "
        "stamps are too far apart (resample first: mova resample REC --rate HZ -o OUT.csv)";
    outputs.stage_recording(*output, rec, cause, {std::begin(names), std::end(names)});

    std::ostringstream report;
    report << "wrote " << output->string() << ": " << rec.size() << " samples, Ts "
           << fixed(r.sample_time_s, 4) << " s, lambda " << lambda << ", "
           << (window == 0
                   ? std::string("one problem over the whole record")
                   : std::to_string(r.estimate.windows) + " windows of " + std::to_string(window) +
                         " (overlap " + std::to_string(overlap) + ")")
           << "\n  model residual rms " << number(r.estimate.model_residual_rms) << "\n";
    nlohmann::json out = balance::to_json(r);
    out["input"] = input.path.string();
    out["output"] = output->string();
    out["samples"] = rec.size();
    out["lambda"] = lambda;
    out["window_samples"] = window;
    out["overlap_samples"] = overlap;
    // Against the truth when the recording has it (mova simulate balance writes it). The last
    // sample has no successor in (7.14) and is left out.
    const ExtraColumn* t1 = rec.find_extra("T1_Nm");
    const ExtraColumn* t2 = rec.find_extra("T2_Nm");
    if (t1 != nullptr && t2 != nullptr) {
      const Eigen::Index n = rec.size() - 1;
      Eigen::MatrixXd truth(n, 2);
      truth << t1->values.head(n), t2->values.head(n);
      const sysid::FitMetrics fit = sysid::fit_metrics(truth, r.estimate.torque.topRows(n));
      report << "  against the true torques: RMSE ankle " << fixed(fit.rmse(0), 2) << " Nm, hip "
             << fixed(fit.rmse(1), 2) << " Nm; FIT " << fixed(fit.fit_pct(0), 1) << " %, "
             << fixed(fit.fit_pct(1), 1) << " %\n";
      const nlohmann::json fit_json = sysid::to_json(fit);
      out["torque_rmse_Nm"] = fit_json["rmse"];
      out["torque_fit_pct"] = fit_json["fit"];
      const char* truth_names[] = {"phi1_rad", "phi2_rad", "dphi1_rad_s", "dphi2_rad_s"};
      // A truth column that is missing has no error: null in the JSON, "-" on the terminal.
      nlohmann::json state_rmse = nlohmann::json::array();
      std::array<std::string, 4> shown;
      for (int c = 0; c < 4; ++c) {
        const ExtraColumn* col = rec.find_extra(truth_names[c]);
        if (col == nullptr) {
          state_rmse.push_back(nullptr);
          shown[static_cast<std::size_t>(c)] = "-";
          continue;
        }
        const double rmse = std::sqrt((col->values - r.states.col(c)).squaredNorm() /
                                      static_cast<double>(rec.size()));
        state_rmse.push_back(rmse);
        shown[static_cast<std::size_t>(c)] = fixed(c < 2 ? rmse * 57.29578 : rmse, c < 2 ? 3 : 4);
      }
      out["state_rmse"] = state_rmse;
      report << "  state RMSE: phi " << shown[0] << ", " << shown[1] << " deg; dphi " << shown[2]
             << ", " << shown[3] << " rad/s\n";
    }
    const std::vector<Warning> warnings = plausibility_warnings(rec);
    add_warnings_json(out, warnings);
    outputs.stage_json(json_path, out, cause);
    outputs.commit();
    std::cout << report.str();
    print_warnings(warnings);
  }
};

}  // namespace

void add_torque_command(CLI::App& app) {
  auto command = std::make_shared<TorqueCommand>();
  CLI::App* sub = app.add_subcommand(
      "torque",
      "Joint torques of a balance recording (two IMUs, known disturbance d1_Nm, d2_Nm) by "
      "regularised inverse dynamics, Paper III (7.13)-(7.15)");
  command->input.add_to(sub);
  sub->add_option("-o,--output", command->output,
                  "the recording plus phi*_hat, dphi*_hat and T*_hat_Nm columns (.csv)");
  sub->add_option("--json", command->json_path, "a summary (model, errors against the truth)");
  sub->add_option("--lambda", command->lambda, "smoothing of (7.14) (Paper III: 1e-4)")
      ->check(non_negative_number());
  sub->add_option("--window", command->window,
                  "samples per window; 0 solves the whole record at once (Paper III: 1000)")
      ->check(non_negative_number());
  sub->add_option("--overlap", command->overlap,
                  "overlap of windows [samples], >= 1 (Paper III: 50)")
      ->check(positive_number());
  sub->add_option("--acc-variance", command->acc_variance,
                  "[m^2/s^4] accelerometer variance the orientation filter assumes: sensor noise "
                  "plus the segment's own acceleration")
      ->check(positive_number());
  sub->add_option("--mass", command->mass_kg, "[kg] body mass for Winter's segment table")
      ->check(positive_number());
  sub->add_option("--height", command->height_m, "[m] body height for Winter's segment table")
      ->check(positive_number());
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
