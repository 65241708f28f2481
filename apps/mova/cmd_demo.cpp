// mova demo: every stage that exists, on simulated recordings (whose truth is known) and on the
// bundled phone recording. Each later capability adds its stage here.

#include <cmath>
#include <filesystem>
#include <iostream>
#include <system_error>
#include <vector>

#include "command.hpp"
#include "mova/balance/torque.hpp"
#include "mova/calibration/accelerometer.hpp"
#include "mova/control/frf.hpp"
#include "mova/core/allan.hpp"
#include "mova/core/error.hpp"
#include "mova/core/stationary.hpp"
#include "mova/core/statistics.hpp"
#include "mova/io/reader.hpp"
#include "mova/io/timing.hpp"
#include "mova/io/writer.hpp"
#include "mova/joint/joint_centre.hpp"
#include "mova/orientation/estimate.hpp"
#include "mova/sim/balance.hpp"
#include "mova/sim/phone_task.hpp"
#include "mova/sim/scenarios.hpp"
#include "mova/sim/trajectory.hpp"
#include "mova/sim/two_link.hpp"
#include "mova/sysid/metrics.hpp"
#include "mova/sysid/model.hpp"
#include "mova/tremor/analysis.hpp"
#include "report.hpp"

namespace mova::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPhoneRecording = "phone_rest_tremor_right_hand.csv";

// The bundled sample data: --data-dir, else the installed share/mova/data beside the binary,
// else the source tree's data/ folder the binary was built from.
fs::path find_sample_data(const std::optional<fs::path>& given) {
  if (given) return *given;
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "mova" / "data";
    if (fs::exists(installed / kPhoneRecording)) return installed;
  }
  return MOVA_SOURCE_SAMPLE_DIR;
}

void heading(const std::string& title) { std::cout << "\n== " << title << "\n"; }

std::string vec3(const Eigen::Vector3d& v, int digits) {
  return "[" + fixed(v(0), digits) + ", " + fixed(v(1), digits) + ", " + fixed(v(2), digits) + "]";
}

// What every stage may use.
struct DemoContext {
  std::uint64_t seed = 0;  // of the simulations
  fs::path output_dir;     // for the files a stage writes
  fs::path data_dir;       // the bundled sample recordings
};

// Stage 1: noise and bias of a resting IMU, against the simulator's truth.
nlohmann::json sensor_noise_stage(const DemoContext& context) {
  sim::ScenarioOptions options;
  options.seed = context.seed;
  options.duration_s = 600.0;
  const sim::SimulatedRecording sim = sim::simulate_scenario("static", options);
  const Recording& rec = sim.recording;
  const AxisStatistics gyr = axis_statistics(rec.imu().gyr);
  const Eigen::Vector3d true_bias = sim.truth.gyr_bias.colwise().mean();
  std::cout << "  gyroscope bias (3.30)  estimated " << vec3(gyr.mean, 5) << " rad/s\n"
            << "                         true mean " << vec3(true_bias, 5) << " rad/s\n"
            << "  gyroscope noise std    estimated " << vec3(gyr.std, 5) << " rad/s, true "
            << vec3(sim.gyr_noise_std, 5) << "\n";
  const auto adev = allan_deviation_per_axis(rec.imu().gyr, rec.nominal_rate_hz);
  const double true_density = sim.sensor.gyr.noise_density(0);
  std::cout << "  Allan deviation, gyr x: " << adev[0].brief_report("rad/s") << "\n"
            << "  true white-noise density " << fixed(true_density * 1e4, 3)
            << "e-4 rad/s/sqrt(Hz)";
  nlohmann::json out = {{"gyr_bias_estimated", to_json(gyr.mean)},
                        {"gyr_bias_true", to_json(true_bias)},
                        {"gyr_noise_std_estimated", to_json(gyr.std)},
                        {"gyr_noise_std_true", to_json(sim.gyr_noise_std)},
                        {"gyr_noise_density_true", true_density}};
  if (adev[0].noise_density) {
    const double ratio = *adev[0].noise_density / true_density;
    std::cout << "; estimated/true = " << fixed(ratio, 3);
    out["gyr_x_noise_density_estimated"] = *adev[0].noise_density;
  }
  std::cout << "\n";
  return out;
}

// Stage 2: a simulated Paper I recording through the CSV writer and reader, then rest detection.
nlohmann::json recording_stage(const DemoContext& context) {
  sim::ScenarioOptions options;
  options.seed = context.seed;
  sim::SimulatedRecording sim = sim::simulate_scenario("rotations", options);
  for (auto& column : sim::truth_columns(sim)) sim.recording.extra.push_back(std::move(column));
  const fs::path path = context.output_dir / "simulated_rotations.csv";
  io::write_recording_csv(path, sim.recording);
  const Recording rec = io::read_recording(path);
  std::cout << "  wrote and read back " << path.string() << ": " << rec.size() << " samples, "
            << fixed(rec.duration_s(), 2) << " s\n";
  const StationaryResult rest = detect_stationary(rec);
  // The truth: samples whose true angular rate is exactly zero.
  Eigen::Index true_rest = 0;
  Eigen::Index agree = 0;
  Eigen::VectorXi detected = Eigen::VectorXi::Zero(rec.size());
  for (const auto& segment : rest.segments)
    detected.segment(segment.begin, segment.count()).setOnes();
  for (Eigen::Index k = 0; k < rec.size(); ++k) {
    const bool at_rest = sim.truth.gyr.row(k).norm() == 0.0;
    true_rest += at_rest ? 1 : 0;
    agree += (at_rest == (detected(k) == 1)) ? 1 : 0;
  }
  const double agreement = static_cast<double>(agree) / static_cast<double>(rec.size());
  std::cout << "  stationary segments found: " << rest.segments.size() << ", "
            << fixed(rest.stationary_duration_s(), 2)
            << " s (truth: " << fixed(static_cast<double>(true_rest) / rec.nominal_rate_hz, 2)
            << " s at rest); samples classified as the truth: " << fixed(100 * agreement, 1)
            << " %\n"
            << indent(rest.brief_report(), "    ");
  auto segments = nlohmann::json::array();
  for (const auto& segment : rest.segments) segments.push_back(to_json(segment));
  return {{"file", path.string()},
          {"samples", rec.size()},
          {"stationary_segments", segments},
          {"classification_agreement", agreement}};
}

// Stage 4: orientation of simulated hand motion with a magnetic disturbance, against the truth:
// gyroscope integration, the thesis' plain EKF, the default online filter and the smoother.
nlohmann::json orientation_stage(const DemoContext& context) {
  const sim::SimulatedRecording sim = sim::disturbed_hand_motion(context.seed);

  struct Variant {
    const char* key;
    const char* label;
    orientation::OrientationOptions options;
  };
  orientation::OrientationOptions gyro_only = orientation::OrientationOptions::thesis();
  gyro_only.magnetometer = orientation::MagnetometerUse::kInitialHeading;
  gyro_only.acc_gate_rel = 1e-9;  // no accelerometer update passes: strapdown integration
  orientation::OrientationOptions smoothed;
  smoothed.smooth = true;
  const Variant variants[] = {
      {"gyroscope_only", "gyroscope integration (bias from the initial rest)", gyro_only},
      {"thesis", "thesis 3.2: raw accelerometer, 5 % gate, magnetometer vector",
       orientation::OrientationOptions::thesis()},
      {"online", "default online: low-passed acc, bias states, heading, rejection", {}},
      {"smoothed", "default + RTS smoother (offline)", smoothed}};
  std::cout << "  RMSE against the simulator's truth, degrees: total / heading / inclination\n";
  nlohmann::json out;
  for (const Variant& v : variants) {
    const orientation::OrientationResult r =
        orientation::estimate_orientation(sim.recording, v.options);
    const orientation::OrientationErrors e =
        orientation::orientation_errors(r.q_ns, sim.truth.q_ns);
    std::cout << "  " << fixed(e.total_rmse_deg, 2) << " / " << fixed(e.heading_rmse_deg, 2)
              << " / " << fixed(e.inclination_rmse_deg, 2) << "  " << v.label << "\n";
    out[v.key] = {{"total_rmse_deg", e.total_rmse_deg},
                  {"heading_rmse_deg", e.heading_rmse_deg},
                  {"inclination_rmse_deg", e.inclination_rmse_deg}};
    if (std::string(v.key) == "online") {
      const double flagged = static_cast<double>(r.count(orientation::kMagDisturbed)) / 100.0;
      std::cout << "        magnetometer rejected for " << fixed(flagged, 1)
                << " s (the disturbance lasts 20 s)\n";
      out["online"]["mag_rejected_s"] = flagged;
    }
  }
  return out;
}

// Stage 3: the bundled phone recording — irregular time stamps, resampling, tremor spectrum.
nlohmann::json phone_stage(const DemoContext& context) {
  const fs::path path = context.data_dir / kPhoneRecording;
  const Recording raw = io::read_recording(path);
  const io::TimingReport timing = io::analyse_timing(raw);
  std::cout << "  " << path.filename().string() << ": " << raw.size() << " samples, "
            << fixed(raw.duration_s(), 2) << " s\n"
            << indent(timing.brief_report(), "    ");
  const tremor::TremorAnalysis a = tremor::analyse_tremor(raw);
  const double rate_hz = a.rate_hz;
  std::cout << "  resampled by linear interpolation onto a regular " << fixed(rate_hz, 0)
            << " Hz grid; Welch PSD (2 s Hamming, 50 % overlap, nfft 256, linear detrend), "
               "band 3-12 Hz:\n";
  nlohmann::json axes;
  for (const tremor::AxisSpectrum& axis : a.spectral.axes) {
    std::cout << "    " << axis.name << ": tremor power " << fixed(axis.power, 4)
              << " (m/s^2)^2, dominant frequency " << fixed(axis.dominant_frequency_hz, 2)
              << " Hz\n";
    axes[axis.name] = {{"power", axis.power},
                       {"dominant_frequency_hz", axis.dominant_frequency_hz}};
  }
  std::cout << "  accelerometer only: no time-domain severity (mova tremor explains why)\n";
  return {{"file", path.string()},
          {"samples", raw.size()},
          {"regular", timing.regular},
          {"resampled_hz", rate_hz},
          {"spectral", axes}};
}

// Stage 5: Paper IV's comparison of therapy settings on a simulated patient: the same task (3
// lifts to the ear per hand) with DBS off and on, analysed and compared per hand against the
// true severity of the simulated tremor.
nlohmann::json tremor_stage(const DemoContext& context) {
  const fs::path& output_dir = context.output_dir;
  const std::vector<sim::TherapySession> sessions = sim::therapy_sessions(context.seed);
  tremor::TremorOptions options;
  options.hands = {tremor::Hand::kRight, tremor::Hand::kLeft};
  std::cout << "  severity per hand, recovered (true), mm; 95 % bootstrap interval of d_mean\n";
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    const sim::PhoneTaskRecording& s = sessions[i].recording;
    const fs::path csv = output_dir / (i == 0 ? "tremor_dbs_off.csv" : "tremor_dbs_on.csv");
    io::write_recording_csv(csv, s.sim.recording);
    const tremor::TremorAnalysis a = tremor::analyse_tremor(s.sim.recording, options);
    nlohmann::json session = {{"label", sessions[i].label}, {"file", csv.string()}};
    for (const tremor::TremorSummary& h : a.hands) {
      const std::vector<Eigen::VectorXd> truth = s.task.held_amplitudes(h.hand);
      // The truth at the estimate's ring width, so that both are on the same grid.
      const tremor::MarkovResult& e = h.markov.estimate;
      const tremor::MarkovResult t = tremor::markov_chain_at_radius(truth, e.state_radius_m);
      const std::string hand(enum_name(h.hand));
      std::cout << "    " << sessions[i].label << ", " << hand << " hand: d_mean "
                << fixed(1e3 * e.d_mean_m, 2) << " (" << fixed(1e3 * t.d_mean_m, 2) << ") ["
                << fixed(1e3 * h.markov.d_mean_m.low, 2) << ", "
                << fixed(1e3 * h.markov.d_mean_m.high, 2) << "], d_std "
                << fixed(1e3 * e.d_std_m, 2) << " (" << fixed(1e3 * t.d_std_m, 2) << "), d_95 "
                << fixed(1e3 * e.d_95_m, 1) << " (" << fixed(1e3 * t.d_95_m, 1) << "), "
                << fixed(h.frequency.mean_hz, 2) << " Hz\n";
      session[hand] = {{"d_mean_mm", 1e3 * e.d_mean_m},      {"d_std_mm", 1e3 * e.d_std_m},
                       {"d_95_mm", 1e3 * e.d_95_m},          {"true_d_mean_mm", 1e3 * t.d_mean_m},
                       {"true_d_std_mm", 1e3 * t.d_std_m},   {"true_d_95_mm", 1e3 * t.d_95_m},
                       {"frequency_hz", h.frequency.mean_hz}};
    }
    out.push_back(session);
  }
  std::cout << "  compare them yourself: mova tremor compare "
            << (output_dir / "tremor_dbs_off.csv").string() << " "
            << (output_dir / "tremor_dbs_on.csv").string()
            << " --labels \"DBS off,DBS on\" --hand right,left\n";
  return out;
}
// Stage 6: Paper I on a simulated phone with a poorly calibrated accelerometer: the
// calibration routine (rest, then twelve poses), then the same phone in hand motion, its
// inclination with the raw and the calibrated accelerometer.
nlohmann::json calibration_stage(const DemoContext& context) {
  const sim::MiscalibratedPhone phone = sim::miscalibrated_phone(context.seed);
  const sim::SimulationOptions& options = phone.options;
  const sim::SimulatedRecording& routine = phone.routine;
  const calibration::AccCalibrationResult r =
      calibration::calibrate_accelerometer(routine.recording);
  if (!r.ok()) throw CommandFailure("demo calibration failed: " + r.message);
  const Eigen::Matrix3d& D = options.sensor.acc.gain;
  std::cout << "  " << r.iterations << " Gauss-Newton iterations from the ellipsoid fit of "
            << r.poses.size() << " still poses\n";
  std::cout << "  b_a   true " << vec3(options.sensor.acc.bias, 4) << "  estimated "
            << vec3(r.calibration.b, 4) << " m/s²\n";
  std::cout << "  gains true " << vec3(D.diagonal(), 4) << "  estimated "
            << vec3(r.calibration.D.diagonal(), 4) << "\n";
  std::cout << "  norm at the still poses: rms error " << fixed(r.raw_static_norm_rms_error_m_s2, 4)
            << " m/s² raw -> " << fixed(r.static_norm_rms_error_m_s2, 4) << " calibrated\n";

  // The same phone, later, in the hand: orientation with the raw and the calibrated accelerometer.
  const sim::SimulatedRecording& use = phone.use;
  orientation::OrientationOptions o;
  o.magnetometer = orientation::MagnetometerUse::kNone;
  const orientation::OrientationErrors raw = orientation::orientation_errors(
      orientation::estimate_orientation(use.recording, o).q_ns, use.truth.q_ns);
  const Recording calibrated =
      calibration::apply_calibration(use.recording, r.calibration, std::nullopt);
  const orientation::OrientationErrors cal = orientation::orientation_errors(
      orientation::estimate_orientation(calibrated, o).q_ns, use.truth.q_ns);
  std::cout << "  60 s of hand motion, 6D filter: inclination RMSE "
            << fixed(raw.inclination_rmse_deg, 2) << "° raw -> "
            << fixed(cal.inclination_rmse_deg, 2) << "° calibrated\n";
  return {{"iterations", r.iterations},
          {"b_true", to_json(options.sensor.acc.bias)},
          {"b", to_json(r.calibration.b)},
          {"D_true", to_json(D)},
          {"D", to_json(r.calibration.D)},
          {"static_norm_rms_error_raw", r.raw_static_norm_rms_error_m_s2},
          {"static_norm_rms_error", r.static_norm_rms_error_m_s2},
          {"inclination_rmse_deg_raw", raw.inclination_rmse_deg},
          {"inclination_rmse_deg_calibrated", cal.inclination_rmse_deg}};
}

// Stage 7: Paper II on the two-link simulator: the joint centre from two IMUs, by each method.
nlohmann::json joint_stage(const DemoContext& context) {
  sim::TwoLinkOptions link;
  link.seed = context.seed;
  sim::SimulationOptions options;
  options.seed = context.seed;
  const sim::TwoLinkRecording two = sim::simulate_two_link(link, options);
  std::cout << "  true r1 " << vec3(1e3 * two.r1_m, 1) << " mm, r2 " << vec3(1e3 * two.r2_m, 1)
            << " mm (joint centre -> sensor, sensor frame)\n";
  nlohmann::json out;
  for (const joint::JointMethod m :
       {joint::JointMethod::kLeastSquares, joint::JointMethod::kSumOfSquares,
        joint::JointMethod::kIrls}) {
    joint::JointDataOptions d;
    d.orientations = m == joint::JointMethod::kLeastSquares;
    joint::JointOptions o;
    o.method = m;
    const joint::JointResult r =
        joint::estimate_joint_centre(joint::joint_data(two.recording, d), o);
    const double e1 = 1e3 * (r.r1 - two.r1_m).norm(), e2 = 1e3 * (r.r2 - two.r2_m).norm();
    std::cout << "  " << joint::to_string(m) << ": r1 " << vec3(1e3 * r.r1, 1) << ", r2 "
              << vec3(1e3 * r.r2, 1) << " mm; errors " << fixed(e1, 1) << " / " << fixed(e2, 1)
              << " mm\n";
    out[joint::to_string(m)] = {
        {"r1", to_json(r.r1)}, {"r2", to_json(r.r2)}, {"error1_mm", e1}, {"error2_mm", e2}};
  }
  return out;
}

// Stage 8: Paper III's balance experiment: the closed loop, the controller's FRF (2.44) from
// the true signals, and the torques estimated from the two IMUs (7.14) against the truth.
nlohmann::json balance_stage(const DemoContext& context) {
  sim::BalanceOptions o;
  o.seed = context.seed;
  const sim::BalanceSimulation s = sim::simulate_balance(o);
  const auto rms = [](const Eigen::VectorXd& x) {
    return std::sqrt(x.squaredNorm() / static_cast<double>(x.size()));
  };
  const double deg = 180.0 / 3.14159265358979323846;
  std::cout << "  linear loop with its 0.1 s delay decays at "
            << fixed(s.stability.decay_rate_1_s, 2) << " 1/s; sway rms legs "
            << fixed(rms(s.phi_rad.col(0)) * deg, 1) << " deg, trunk "
            << fixed(rms(s.phi_rad.col(1)) * deg, 1) << " deg; torque rms ankle "
            << fixed(rms(s.torque_Nm.col(0)), 0) << " Nm, hip " << fixed(rms(s.torque_Nm.col(1)), 0)
            << " Nm\n";
  control::FrfOptions frf_options;
  frf_options.skip_s = 20.0;            // the start-up transient
  frf_options.settle_after_s = {40.0};  // and the one after d2 changes sign (7.3)
  const control::FrequencyResponse frf = control::estimate_frf(
      s.disturbance_Nm, s.torque_Nm, s.phi_rad, 1.0 / o.sample_time_s, s.disturbance.f_hz,
      static_cast<Eigen::Index>(std::lround(s.disturbance.period_s / o.sample_time_s)),
      frf_options);
  double worst = 0;
  for (Eigen::Index k = 0; k < frf.f_hz.size(); ++k) {
    const Eigen::Matrix2cd h = o.controller.frequency_response(2 * M_PI * frf.f_hz(k));
    worst = std::max(
        worst,
        std::abs(std::abs(frf.H[static_cast<std::size_t>(k)](0, 0)) / std::abs(h(0, 0)) - 1.0));
  }
  std::cout << "  ankle FRF |H11| by the joint input-output method vs the controller's own: "
               "largest difference "
            << fixed(100 * worst, 1) << " % over " << frf.f_hz.size() << " frequencies\n";
  const Recording rec = sim::balance_recording(s, o);
  const fs::path path = context.output_dir / "balance.csv";
  io::write_recording_csv(path, rec);
  const balance::BalanceTorqueResult r = balance::estimate_balance_torque(rec);
  const Eigen::Index n = rec.size() - 1;
  const sysid::FitMetrics fit =
      sysid::fit_metrics(s.torque_Nm.topRows(n), r.estimate.torque.topRows(n));
  std::cout << "  torques from the IMUs (EKF states, inverse dynamics): RMSE "
            << fixed(fit.rmse(0), 1) << " / " << fixed(fit.rmse(1), 1) << " Nm, FIT "
            << fixed(fit.fit_pct(0), 1) << " / " << fixed(fit.fit_pct(1), 1) << " %  ("
            << path.string() << ")\n";
  return {{"decay_rate_1_s", s.stability.decay_rate_1_s},
          {"sway_rms_deg", {rms(s.phi_rad.col(0)) * deg, rms(s.phi_rad.col(1)) * deg}},
          {"torque_rms_Nm", {rms(s.torque_Nm.col(0)), rms(s.torque_Nm.col(1))}},
          {"frf_ankle_worst_rel_error", worst},
          {"torque_rmse_Nm", {fit.rmse(0), fit.rmse(1)}},
          {"torque_fit_pct", {fit.fit_pct(0), fit.fit_pct(1)}}};
}

// Stage 9: Paper III's identification of the controller (Table 7.1, linear controller): two
// shorter balance runs with different phases, the states and torques estimated from the IMUs
// as in stage 8, and a model T̂(t) = Θ [ŷ(t) … ŷ(t−5), 1] (+ Z γ(ŷ(t)) for LAVA) fitted on the
// first run and simulated on the second.
nlohmann::json identification_stage(const DemoContext& context) {
  std::vector<sysid::IdentificationData> data;
  std::vector<Eigen::MatrixXd> true_torque;
  for (const sim::BalanceRun& run : sim::balance_identification_runs(context.seed)) {
    const sim::BalanceSimulation& s = run.simulation;
    const sim::BalanceOptions& o = run.options;
    const balance::BalanceTorqueResult r =
        balance::estimate_balance_torque(sim::balance_recording(s, o));
    // The last torque has no successor in (7.14) (it repeats the one before): left out.
    const Eigen::Index n = r.states.rows() - 1;
    data.push_back({.input = r.states.topRows(n), .output = r.estimate.torque.topRows(n)});
    true_torque.push_back(s.torque_Nm.topRows(n));
  }
  nlohmann::json out = nlohmann::json::object();
  for (const sysid::BasisKind basis : {sysid::BasisKind::kNone, sysid::BasisKind::kLaplace}) {
    sysid::IdentificationOptions options;
    options.orders.na = 0;
    options.orders.nb = 6;
    options.basis = basis;
    options.basis_functions = 3;
    const sysid::IdentifiedModel model = sysid::identify({data[0]}, options);
    const sysid::IdentificationData& val = data[1];
    const Eigen::Index init = model.max_lag();
    const sysid::ModelResponse response = sysid::simulate(model, val.input, val.output, init);
    // na = 0: the simulation has no feedback and cannot diverge.
    if (response.diverged_at >= 0) throw InternalError("demo stage 9: the ARX/LAVA run diverged");
    const Eigen::Index n = val.output.rows() - init;
    const Eigen::MatrixXd simulated = response.output.bottomRows(n);
    const sysid::FitMetrics fit = sysid::fit_metrics(val.output.bottomRows(n), simulated);
    const sysid::FitMetrics fit_true = sysid::fit_metrics(true_torque[1].bottomRows(n), simulated);
    const std::string name(basis == sysid::BasisKind::kNone ? "arx" : "lava");
    std::cout << "  " << (basis == sysid::BasisKind::kNone ? "ARX " : "LAVA") << " ("
              << model.theta.cols() << " linear, " << model.nz() << " latent parameters, "
              << model.nonzero() << " non-zero): validation FIT ankle " << fixed(fit.fit_pct(0), 1)
              << " %, hip " << fixed(fit.fit_pct(1), 1) << " % (against the true torques "
              << fixed(fit_true.fit_pct(0), 1) << " / " << fixed(fit_true.fit_pct(1), 1) << " %)\n";
    if (basis == sysid::BasisKind::kNone)
      for (const std::string& warning : model.warnings)
        std::cout << "    note: " << warning << "\n";
    out[name] = {{"na", 0},
                 {"nb", 6},
                 {"nz", model.nz()},
                 {"nonzero", model.nonzero()},
                 {"training_samples", model.training_samples},
                 {"validation_samples", n},
                 {"fit_pct", {fit.fit_pct(0), fit.fit_pct(1)}},
                 {"rmse_Nm", {fit.rmse(0), fit.rmse(1)}},
                 {"fit_true_pct", {fit_true.fit_pct(0), fit_true.fit_pct(1)}}};
  }
  std::cout
      << "  (Paper III reports 94-96 % for this controller, Table 7.1; docs/identification.md "
         "says why ours is lower)\n";
  return out;
}

// One stage of the demo: the key of its results in demo.json, its heading and the experiment.
struct Stage {
  const char* key;
  const char* title;
  nlohmann::json (*run)(const DemoContext&);
};

// In the order they are shown (the numbers are those of the stages' headings).
const Stage kStages[] = {
    {"sensor_noise", "1. Sensor noise and gyroscope bias: simulated IMU at rest, 10 min at 100 Hz",
     sensor_noise_stage},
    {"recording", "2. Recording round trip and stationary segments: Paper I rotations, simulated",
     recording_stage},
    {"phone", "3. Bundled phone recording: rest tremor, right hand (MDS-UPDRS 3.17 score 2)",
     phone_stage},
    {"orientation",
     "4. Orientation (EKF, thesis 3.2): 90 s of simulated hand motion at 100 Hz, a steel "
     "cabinet near the sensor from 40 to 60 s",
     orientation_stage},
    {"tremor",
     "5. Tremor (Paper IV): a simulated patient lifts the phone to the ear 3 times per "
     "hand, DBS off and DBS on",
     tremor_stage},
    {"calibration",
     "6. Accelerometer calibration through the EKF (Paper I): a phone whose accelerometer is off "
     "by 3 % gain, 1° axes and 0.3-0.4 m/s² bias",
     calibration_stage},
    {"joint",
     "7. Joint centre from two IMUs (Paper II): two links on a spherical joint, 60 s of "
     "random motion at 100 Hz",
     joint_stage},
    {"balance",
     "8. Standing balance in closed loop (Paper III): double pendulum, delayed "
     "neuromuscular controller, 27-sine torque disturbance, IMUs on legs and trunk, 80 s",
     balance_stage},
    {"identification",
     "9. Identification of the controller (Paper III 7.3): ARX and LAVA (na 0, nb 6) from the "
     "IMU-derived states to the estimated torques, two 40 s runs (estimation, validation)",
     identification_stage},
};

struct DemoCommand {
  fs::path output_dir = "mova-demo";
  std::optional<fs::path> data_dir;
  std::uint64_t seed = 2026;

  void run() const {
    std::error_code error;
    fs::create_directories(output_dir, error);
    if (error) {
      throw ConfigError("cannot create the output folder '" + output_dir.string() +
                        "': " + error.message() + ". Fix: choose another with --output-dir");
    }
    std::cout << "mova demo: simulated recordings (known truth) and a bundled phone recording\n";
    const DemoContext context{seed, output_dir, find_sample_data(data_dir)};
    nlohmann::json out;
    for (const Stage& stage : kStages) {
      heading(stage.title);
      out[stage.key] = stage.run(context);
    }
    const fs::path summary = output_dir / "demo.json";
    io::write_json(summary, out);
    std::cout << "\nresults: " << summary.string() << "\n";
  }
};

}  // namespace

void add_demo_command(CLI::App& app) {
  auto command = std::make_shared<DemoCommand>();
  CLI::App* sub = app.add_subcommand("demo", "Run every stage on simulated and bundled recordings");
  sub->add_option("--output-dir", command->output_dir,
                  "folder for the demo's files (created if missing)");
  sub->add_option("--data-dir", command->data_dir, "folder of the bundled sample recordings");
  sub->add_option("--seed", command->seed, "random seed of the simulations");
  sub->callback([command] { command->run(); });
}

}  // namespace mova::cli
