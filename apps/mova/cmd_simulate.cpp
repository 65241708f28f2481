// mova simulate SCENARIO -o REC.csv: a recording with known ground truth (methods.md §11).

#include <iostream>

#include "command.hpp"
#include "mova/core/error.hpp"
#include "mova/io/writer.hpp"
#include "mova/sim/scenarios.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

std::string scenario_list() {
  std::string list;
  for (const auto& info : sim::scenario_names()) {
    list += "  " + info.name + std::string(info.name.size() < 16 ? 16 - info.name.size() : 1, ' ') +
            info.description + "\n";
  }
  return list;
}

struct SimulateCommand {
  std::string scenario;
  std::optional<std::filesystem::path> output;
  std::uint64_t seed = 1;
  double rate_hz = 100.0;
  double duration_s = 0.0;
  std::string frame = "enu";
  bool ideal = false;
  bool list = false;
  bool no_truth = false;
  std::optional<std::filesystem::path> json_path;

  void run() const {
    if (list) {
      std::cout << "scenarios:\n" << scenario_list();
      return;
    }
    if (scenario.empty() || !output) {
      throw ConfigError(
          "mova simulate needs a SCENARIO and -o REC.csv. Fix: e.g. mova simulate "
          "rotations -o rotations.csv; mova simulate --list names the scenarios");
    }
    sim::ScenarioOptions options;
    options.seed = seed;
    options.rate_hz = rate_hz;
    options.duration_s = duration_s;
    options.frame = parse_nav_frame(frame);
    options.ideal_sensor = ideal;
    sim::SimulatedRecording sim = sim::simulate_scenario(scenario, options);
    Recording& rec = sim.recording;
    if (!no_truth) {
      for (auto& column : sim::truth_columns(sim)) rec.extra.push_back(std::move(column));
    }
    io::write_recording_csv(*output, rec);

    std::cout << "wrote " << output->string() << ": scenario '" << scenario << "', seed " << seed
              << ", " << rec.size() << " samples at " << fixed(rate_hz, 1) << " Hz ("
              << fixed(rec.duration_s(), 2) << " s), frame " << frame
              << (no_truth ? "" : ", with ground-truth columns true_*") << "\n"
              << "  noise std per sample: acc " << fixed(sim.acc_noise_std(0), 5) << " m/s^2, gyr "
              << fixed(sim.gyr_noise_std(0), 5) << " rad/s\n"
              << "  gyroscope bias at t=0: [" << fixed(sim.sensor.gyr.bias(0), 4) << ", "
              << fixed(sim.sensor.gyr.bias(1), 4) << ", " << fixed(sim.sensor.gyr.bias(2), 4)
              << "] rad/s\n";
    nlohmann::json out = {
        {"scenario", scenario},
        {"seed", seed},
        {"rate_hz", rate_hz},
        {"samples", rec.size()},
        {"duration_s", rec.duration_s()},
        {"frame", frame},
        {"output", output->string()},
        {"g_up_n", to_json(sim.g_up_n)},
        {"m_n_uT", to_json(sim.m_n)},
        {"noise_std",
         {{"acc", to_json(sim.acc_noise_std)},
          {"gyr", to_json(sim.gyr_noise_std)},
          {"mag", to_json(sim.mag_noise_std)}}},
        {"sensor",
         {{"acc", {{"gain", to_json(sim.sensor.acc.gain)}, {"bias", to_json(sim.sensor.acc.bias)}}},
          {"gyr", {{"gain", to_json(sim.sensor.gyr.gain)}, {"bias", to_json(sim.sensor.gyr.bias)}}},
          {"mag",
           {{"gain", to_json(sim.sensor.mag.gain)}, {"bias", to_json(sim.sensor.mag.bias)}}}}}};
    write_json_if_requested(json_path, out);
  }
};

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto command = std::make_shared<SimulateCommand>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Write a simulated recording with its ground truth (see --list)");
  sub->footer("Scenarios:\n" + scenario_list());
  sub->add_option("SCENARIO", command->scenario, "scenario name (see --list)");
  sub->add_option("-o,--output", command->output, "the recording to write (.csv)");
  sub->add_option("--seed", command->seed, "random seed: the same seed gives the same recording");
  sub->add_option("--rate", command->rate_hz, "[Hz] sample rate")->check(CLI::PositiveNumber);
  sub->add_option("--duration", command->duration_s,
                  "[s] length (0: the scenario's own); structured scenarios extend their final "
                  "rest")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--frame", command->frame, "navigation frame: enu, nwu or ned");
  sub->add_flag("--ideal", command->ideal, "an ideal sensor: no noise, bias or gain error");
  sub->add_flag("--no-truth", command->no_truth, "leave out the ground-truth columns true_*");
  sub->add_flag("--list", command->list, "list the scenarios and exit");
  sub->add_option("--json", command->json_path,
                  "write the sensor errors and settings used as JSON to this file");
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
