// mova torque REC -o OUT.csv: joint torques of a balance recording by inverse dynamics from its
// two IMUs (Paper III (7.13)–(7.15)).

#include <algorithm>
#include <cmath>
#include <iostream>

#include "command.hpp"
#include "input_options.hpp"
#include "mova/core/error.hpp"
#include "mova/io/writer.hpp"
#include "mova/sysid/balance_torque.hpp"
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
    require_writable({&output, &json_path});
    sysid::BalanceTorqueOptions o;
    o.body = biomech::winter_double_pendulum(mass_kg, height_m);
    o.solver = {lambda, window, overlap};
    o.acc_noise_variance_m2_s4 = acc_variance;
    o.solver.validate();
    Recording rec = input.read();
    const sysid::BalanceTorqueResult r = sysid::estimate_balance_torque(rec, o);

    // A file that went through mova torque before gets fresh estimates, not a second copy.
    const char* names[] = {"phi1_hat_rad",    "phi2_hat_rad", "dphi1_hat_rad_s",
                           "dphi2_hat_rad_s", "T1_hat_Nm",    "T2_hat_Nm"};
    std::erase_if(rec.extra, [&](const ExtraColumn& c) {
      return std::find(std::begin(names), std::end(names), c.name) != std::end(names);
    });
    for (int c = 0; c < 4; ++c) rec.extra.push_back({names[c], r.states.col(c)});
    rec.extra.push_back({"T1_hat_Nm", r.estimate.torque.col(0)});
    rec.extra.push_back({"T2_hat_Nm", r.estimate.torque.col(1)});
    io::write_recording_csv(*output, rec);

    std::cout << "wrote " << output->string() << ": " << rec.size() << " samples, Ts "
              << fixed(r.sample_time_s, 4) << " s, lambda " << lambda << ", "
              << (window == 0
                      ? std::string("one problem over the whole record")
                      : std::to_string(r.estimate.windows) + " windows of " +
                            std::to_string(window) + " (overlap " + std::to_string(overlap) + ")")
              << "\n  model residual rms " << r.estimate.model_residual_rms << "\n";
    nlohmann::json out = {{"input", input.path.string()},
                          {"output", output->string()},
                          {"samples", rec.size()},
                          {"sample_time_s", r.sample_time_s},
                          {"lambda", lambda},
                          {"window_samples", window},
                          {"overlap_samples", overlap},
                          {"windows", r.estimate.windows},
                          {"model_residual_rms", r.estimate.model_residual_rms},
                          {"F", to_json(r.model.F)},
                          {"G", to_json(r.model.G)}};
    // Against the truth when the recording has it (mova simulate balance writes it). The last
    // sample has no successor in (7.14) and is left out.
    const ExtraColumn* t1 = rec.find_extra("T1_Nm");
    const ExtraColumn* t2 = rec.find_extra("T2_Nm");
    if (t1 != nullptr && t2 != nullptr) {
      const Eigen::Index n = rec.size() - 1;
      Eigen::MatrixXd truth(n, 2);
      truth << t1->values.head(n), t2->values.head(n);
      const sysid::FitMetrics fit = sysid::fit_metrics(truth, r.estimate.torque.topRows(n));
      std::cout << "  against the true torques: RMSE ankle " << fixed(fit.rmse(0), 2) << " Nm, hip "
                << fixed(fit.rmse(1), 2) << " Nm; FIT " << fixed(fit.fit_pct(0), 1) << " %, "
                << fixed(fit.fit_pct(1), 1) << " %\n";
      out["torque_rmse_Nm"] = {fit.rmse(0), fit.rmse(1)};
      out["torque_fit_pct"] = {fit.fit_pct(0), fit.fit_pct(1)};
      const char* truth_names[] = {"phi1_rad", "phi2_rad", "dphi1_rad_s", "dphi2_rad_s"};
      nlohmann::json state_rmse = nlohmann::json::array();
      for (int c = 0; c < 4; ++c) {
        const ExtraColumn* col = rec.find_extra(truth_names[c]);
        state_rmse.push_back(col ? std::sqrt((col->values - r.states.col(c)).squaredNorm() /
                                             static_cast<double>(rec.size()))
                                 : std::nan(""));
      }
      out["state_rmse"] = state_rmse;
      std::cout << "  state RMSE: phi " << fixed(state_rmse[0].get<double>() * 57.29578, 3) << ", "
                << fixed(state_rmse[1].get<double>() * 57.29578, 3) << " deg; dphi "
                << fixed(state_rmse[2].get<double>(), 4) << ", "
                << fixed(state_rmse[3].get<double>(), 4) << " rad/s\n";
    }
    const std::vector<Warning> warnings = plausibility_warnings(rec);
    print_warnings(warnings);
    add_warnings_json(out, warnings);
    write_json_if_requested(json_path, out);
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
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--window", command->window,
                  "samples per window; 0 solves the whole record at once (Paper III: 1000)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--overlap", command->overlap,
                  "overlap of windows [samples], >= 1 (Paper III: 50)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--acc-variance", command->acc_variance,
                  "[m^2/s^4] accelerometer variance the orientation filter assumes: sensor noise "
                  "plus the segment's own acceleration")
      ->check(CLI::PositiveNumber);
  sub->add_option("--mass", command->mass_kg, "[kg] body mass for Winter's segment table")
      ->check(CLI::PositiveNumber);
  sub->add_option("--height", command->height_m, "[m] body height for Winter's segment table")
      ->check(CLI::PositiveNumber);
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
