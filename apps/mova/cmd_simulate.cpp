// mova simulate SCENARIO -o REC.csv: a recording with known ground truth (docs/simulator.md).

#include <cmath>
#include <iostream>
#include <sstream>
#include <vector>

#include "command.hpp"
#include "mova/core/error.hpp"
#include "mova/sim/balance.hpp"
#include "mova/sim/scenarios.hpp"
#include "mova/sim/servo.hpp"
#include "mova/sim/simulator_json.hpp"
#include "output_files.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

std::string scenario_list() {
  std::string list;
  for (const auto& info : sim::scenario_names()) {
    list += "  " + info.name + std::string(info.name.size() < 16 ? 16 - info.name.size() : 1, ' ') +
            info.description + "\n";
  }
  list +=
      "  balance         standing balance in closed loop (Paper III 7.3): double pendulum, "
      "neuromuscular controller, multisine torques, IMUs on legs and trunk; --nonlinear\n"
      "  servo           position servo in closed loop (Paper III 7.4): DC motor, lead filter, "
      "multisine voltage, IMU on the disk; --nonlinear adds the dead zone and saturation\n";
  return list;
}

// Why a simulation could give non-finite numbers: its settings, not its input.
constexpr const char* kSimulationCause =
    "the settings (--rate, --duration, --amplitude) drive the simulation out of range; use "
    "values nearer the defaults";

// The most samples a closed-loop simulation may have (as the scenarios' own cap).
constexpr double kMaxLoopSamples = 1e9;

double rms(const Eigen::Ref<const Eigen::MatrixXd>& x) {
  return std::sqrt(x.squaredNorm() / static_cast<double>(x.size()));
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
  bool nonlinear = false;
  bool nonlinear_plant = false;
  double amplitude = 0.0;
  std::optional<std::filesystem::path> json_path;

  CLI::Option* rate_option = nullptr;

  // Paper III's loops count their samples in integers: the count is checked in floating point
  // first, so that an absurd --duration or --rate is refused instead of overflowing.
  void require_countable(double rate) const {
    const double samples = duration_s * rate;
    if (!(samples <= kMaxLoopSamples)) {
      throw ConfigError("--duration " + number(duration_s) + " s at " + number(rate) +
                        " Hz gives " + number(samples) + " samples, more than " +
                        number(kMaxLoopSamples) + ". Fix: choose a shorter --duration" +
                        (scenario == "balance" ? " or a lower --rate" : ""));
    }
  }

  // The options of the other scenarios that Paper III's closed loops cannot honour.
  void refuse_unsupported() const {
    if (frame != "enu") {
      throw ConfigError("--frame does not apply to '" + scenario +
                        "': its IMUs are defined in the body's own NWU frame (docs/balance.md). "
                        "Fix: leave out --frame");
    }
    if (no_truth) {
      throw ConfigError("--no-truth does not apply to '" + scenario +
                        "': its true states, torques and disturbances are the point. Fix: leave "
                        "out --no-truth and drop the columns you do not need");
    }
    if (scenario == "servo" && rate_option != nullptr && rate_option->count() > 0) {
      throw ConfigError(
          "--rate does not apply to 'servo': the controller and the recording run "
          "at Paper III's Ts = 0.025 s (40 Hz). Fix: leave out --rate");
    }
    require_countable(scenario == "servo" ? 1.0 / sim::ServoOptions{}.sample_time_s : rate_hz);
  }

  // Paper III's closed loops: the recording holds true states, torques and disturbances.
  void run_balance(OutputFiles& outputs) const {
    sim::BalanceOptions o;
    o.seed = seed;
    o.controller.nonlinear = nonlinear;
    o.linear_plant = !nonlinear_plant;
    if (amplitude > 0) o.disturbance.amplitude = amplitude;
    if (duration_s > 0) o.duration_s = duration_s;
    o.sample_time_s = 1.0 / rate_hz;
    if (ideal) o.acc_noise_variance_m2_s4 = o.gyr_noise_variance_rad2_s2 = 0.0;
    const sim::BalanceSimulation sim = sim::simulate_balance(o);
    outputs.stage_recording(*output, sim::balance_recording(sim, o), kSimulationCause,
                            {"phi1_rad", "phi2_rad", "T1_Nm", "T2_Nm", "d1_Nm", "d2_Nm"});
    outputs.stage_json(json_path,
                       {{"scenario", "balance"},
                        {"seed", seed},
                        {"nonlinear", nonlinear},
                        {"samples", sim.t_s.size()},
                        {"output", output->string()},
                        {"decay_rate_1_s", sim.stability.decay_rate_1_s},
                        {"disturbance_f_hz", std::vector<double>(sim.disturbance.f_hz.data(),
                                                                 sim.disturbance.f_hz.data() +
                                                                     sim.disturbance.f_hz.size())},
                        {"disturbance_period_s", sim.disturbance.period_s},
                        {"sway_rms_rad", {rms(sim.phi_rad.col(0)), rms(sim.phi_rad.col(1))}},
                        {"torque_rms_Nm", {rms(sim.torque_Nm.col(0)), rms(sim.torque_Nm.col(1))}}},
                       kSimulationCause);
    outputs.commit();
    const double deg = 180.0 / 3.14159265358979323846;
    std::cout << "wrote " << output->string() << ": balance, "
              << (nonlinear ? "nonlinear" : "linear") << " controller, seed " << seed << ", "
              << sim.t_s.size() << " samples at " << fixed(rate_hz, 1) << " Hz ("
              << fixed(o.duration_s, 1) << " s)\n"
              << "  linear loop decays at " << fixed(sim.stability.decay_rate_1_s, 2)
              << " 1/s (delay " << fixed(o.controller.delay_s, 3) << " s)\n"
              << "  sway rms: legs " << fixed(rms(sim.phi_rad.col(0)) * deg, 2) << " deg, trunk "
              << fixed(rms(sim.phi_rad.col(1)) * deg, 2) << " deg; torque rms: ankle "
              << fixed(rms(sim.torque_Nm.col(0)), 1) << " Nm, hip "
              << fixed(rms(sim.torque_Nm.col(1)), 1) << " Nm; disturbance rms "
              << fixed(rms(sim.disturbance_Nm.col(0)), 1) << " Nm per channel\n";
  }

  void run_servo(OutputFiles& outputs) const {
    sim::ServoOptions o;
    o.seed = seed;
    o.nonlinear = nonlinear;
    if (amplitude > 0) o.disturbance.amplitude = amplitude;
    if (ideal) o.acc_noise_variance_m2_s4 = o.gyr_noise_variance_rad2_s2 = 0.0;
    if (duration_s > 0) {
      o.samples = static_cast<Eigen::Index>(std::floor(duration_s / o.sample_time_s)) + 1;
    }
    const sim::ServoSimulation sim = sim::simulate_servo(o);
    outputs.stage_recording(*output, sim::servo_recording(sim), kSimulationCause,
                            {"phi_rad", "u_V", "d_V"});
    outputs.stage_json(json_path,
                       {{"scenario", "servo"},
                        {"seed", seed},
                        {"nonlinear", nonlinear},
                        {"samples", sim.t_s.size()},
                        {"output", output->string()},
                        {"loop_spectral_radius", sim.loop_spectral_radius},
                        {"disturbance_f_hz", std::vector<double>(sim.disturbance.f_hz.data(),
                                                                 sim.disturbance.f_hz.data() +
                                                                     sim.disturbance.f_hz.size())},
                        {"disturbance_period_s", sim.disturbance.period_s}},
                       kSimulationCause);
    outputs.commit();
    std::cout << "wrote " << output->string() << ": servo, "
              << (nonlinear ? "dead zone + saturation" : "linear") << " controller, seed " << seed
              << ", " << sim.t_s.size() << " samples at " << fixed(1.0 / o.sample_time_s, 1)
              << " Hz\n  angle rms " << fixed(rms(sim.phi_rad), 3) << " rad, controller output rms "
              << fixed(rms(sim.u_V), 3) << " V, loop spectral radius "
              << fixed(sim.loop_spectral_radius, 4) << "\n";
  }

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
    OutputFiles outputs;
    outputs.add_output(output, "-o");
    outputs.add_output(json_path, "--json");
    outputs.check();
    if (scenario == "balance" || scenario == "servo") {
      refuse_unsupported();
      return scenario == "balance" ? run_balance(outputs) : run_servo(outputs);
    }
    sim::ScenarioOptions options;
    options.seed = seed;
    options.rate_hz = rate_hz;
    options.duration_s = duration_s;
    options.frame = parse_enum<NavFrame>(frame);
    options.ideal_sensor = ideal;
    sim::SimulatedRecording sim = sim::simulate_scenario(scenario, options);
    Recording& rec = sim.recording;
    if (!no_truth) {
      for (auto& column : sim::truth_columns(sim)) rec.extra.push_back(std::move(column));
    }
    outputs.stage_recording(*output, rec, kSimulationCause);
    std::ostringstream report;
    report << "wrote " << output->string() << ": scenario '" << scenario << "', seed " << seed
           << ", " << rec.size() << " samples at " << fixed(rate_hz, 1) << " Hz ("
           << fixed(rec.duration_s(), 2) << " s), frame " << frame
           << (no_truth ? "" : ", with ground-truth columns true_*") << "\n"
           << "  noise std per sample: acc " << fixed(sim.acc_noise_std(0), 5) << " m/s^2, gyr "
           << fixed(sim.gyr_noise_std(0), 5) << " rad/s\n"
           << "  gyroscope bias at t=0: [" << fixed(sim.sensor.gyr.bias(0), 4) << ", "
           << fixed(sim.sensor.gyr.bias(1), 4) << ", " << fixed(sim.sensor.gyr.bias(2), 4)
           << "] rad/s\n";
    nlohmann::json out = sim::to_json(sim);
    out["scenario"] = scenario;
    out["seed"] = seed;
    out["rate_hz"] = rate_hz;
    out["samples"] = rec.size();
    out["duration_s"] = rec.duration_s();
    out["frame"] = frame;
    out["output"] = output->string();
    outputs.stage_json(json_path, out, kSimulationCause);
    outputs.commit();
    std::cout << report.str();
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
  command->rate_option =
      sub->add_option("--rate", command->rate_hz, "[Hz] sample rate")->check(positive_number());
  sub->add_option("--duration", command->duration_s,
                  "[s] length (0: the scenario's own); structured scenarios extend their final "
                  "rest")
      ->check(non_negative_number());
  sub->add_option("--frame", command->frame, "navigation frame: enu, nwu or ned");
  sub->add_flag("--ideal", command->ideal, "an ideal sensor: no noise, bias or gain error");
  sub->add_flag("--no-truth", command->no_truth, "leave out the ground-truth columns true_*");
  sub->add_flag("--list", command->list, "list the scenarios and exit");
  sub->add_flag("--nonlinear", command->nonlinear,
                "balance: the sigmoid input of (7.11); servo: the dead zone + saturation (7.19)");
  sub->add_flag("--nonlinear-plant", command->nonlinear_plant,
                "balance: integrate the nonlinear double pendulum (2.19) instead of the "
                "linearised (2.25) that Paper III used");
  sub->add_option("--amplitude", command->amplitude,
                  "balance: [Nm] amplitude of each of the 27 disturbance components (Paper III: "
                  "10); servo: [V] of each of the 9 (0.3)")
      ->check(positive_number());
  sub->add_option("--json", command->json_path,
                  "write the sensor errors and settings used as JSON to this file");
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
