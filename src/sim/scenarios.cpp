#include "mova/sim/scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"
#include "mova/sim/held_phone.hpp"
#include "mova/sim/phone_task.hpp"
#include "mova/sim/trajectory.hpp"
#include "mova/sim/two_link.hpp"

namespace mova::sim {
namespace {

struct Entry {
  std::string description;
  ScenarioFunction fn;
};

/// Duration to use: the default when none was asked for, else at least the scenario's minimum.
double pick_duration(const ScenarioOptions& o, std::string_view name, double default_s,
                     double minimum_s) {
  if (o.duration_s == 0.0) return default_s;
  if (o.duration_s < minimum_s) {
    throw ConfigError("scenario '" + std::string(name) +
                      "': duration_s must be >= " + format_number(minimum_s) +
                      " s (or 0 for the default " + format_number(default_s) +
                      " s). Fix: ask for a longer duration or for the default");
  }
  return o.duration_s;
}

/// A structured trajectory followed by rest in its final pose until the requested duration.
Trajectory pad_with_rest(Trajectory traj, double duration_s) {
  if (duration_s <= traj.duration_s) return traj;
  const double end = traj.duration_s;
  auto inner = traj.state;
  traj.state = [inner, end](double t) {
    PoseState s = inner(std::min(t, end));
    if (t > end) {
      s.omega_s.setZero();
      s.v_n.setZero();
      s.a_n.setZero();
    }
    return s;
  };
  traj.duration_s = duration_s;
  return traj;
}

// A tilted, turned starting pose, so that no test passes only because q0 = identity.
Eigen::Quaterniond default_pose() {
  return quat_from_euler<double>(Eigen::Vector3d(0.2, -0.15, 0.6));
}

SimulatedRecording run_static(const ScenarioOptions& o) {
  const double d = pick_duration(o, "static", 60.0, 1.0 / o.rate_hz);
  return simulate(static_pose(default_pose(), d), base_simulation_options(o));
}

SimulatedRecording run_rotations(const ScenarioOptions& o) {
  Trajectory traj = axis_rotations(default_pose());
  const double d = pick_duration(o, "rotations", traj.duration_s, traj.duration_s);
  return simulate(pad_with_rest(std::move(traj), d), base_simulation_options(o));
}

SimulatedRecording run_poses(const ScenarioOptions& o) {
  PoseSequenceOptions po;
  const std::vector<Eigen::Quaterniond> cal = calibration_poses();
  // The first pose twice: a long first hold for the noise and gyro-bias estimates of Paper I's
  // stationary segment 1.
  std::vector<Eigen::Quaterniond> poses{cal.front()};
  poses.insert(poses.end(), cal.begin(), cal.end());
  Trajectory traj = pose_sequence(poses, po);
  const double d = pick_duration(o, "poses", traj.duration_s, traj.duration_s);
  return simulate(pad_with_rest(std::move(traj), d), base_simulation_options(o));
}

SimulatedRecording run_random_motion(const ScenarioOptions& o) {
  RandomMotionOptions ro;
  ro.duration_s = pick_duration(o, "random-motion", 60.0, ro.initial_rest_s + ro.ramp_s);
  // A different stream from the noise: the trajectory seed is derived, not shared.
  return simulate(random_motion(default_pose(), ro, o.seed ^ 0x9e3779b97f4a7c15ULL),
                  base_simulation_options(o));
}

// Paper IV's task with the default PhoneTaskOptions. The task sets its own duration; a longer
// ScenarioOptions::duration_s extends the final rest, a shorter one is a ConfigError.
SimulatedRecording run_phone_to_ear(const ScenarioOptions& o) {
  PhoneTaskOptions task;
  task.seed = o.seed ^ 0x9e3779b97f4a7c15ULL;  // a stream of its own, as random-motion's
  task.duration_s = o.duration_s;
  return simulate_phone_task(task, base_simulation_options(o)).sim;
}

// A phone held in the hand with no rest (postural tremor): 1 mm at 5 Hz on slow sway.
SimulatedRecording run_held_phone(const ScenarioOptions& o) {
  HeldPhoneOptions held;
  held.seed = o.seed ^ 0x9e3779b97f4a7c15ULL;  // a stream of its own, as random-motion's
  held.duration_s = pick_duration(o, "held-phone", 60.0, 2.0);
  return simulate_held_phone(held, base_simulation_options(o));
}

// Paper II: two IMUs on two links with the default TwoLinkOptions (random motion, the thesis'
// r1, r2, no soft-tissue artefact). truth is sensor 1's; extra_truth has sensor 2's orientation
// and the true r1, r2 (two_link_columns()).
SimulatedRecording run_two_link(const ScenarioOptions& o, TwoLinkMotion motion, const char* name) {
  TwoLinkOptions link;
  link.motion = motion;
  link.seed = o.seed ^ 0x9e3779b97f4a7c15ULL;  // a stream of its own, as random-motion's
  link.duration_s = pick_duration(o, name, 60.0, link.initial_rest_s + 2.0);
  const SimulationOptions sim = base_simulation_options(o);
  TwoLinkRecording two = simulate_two_link(link, sim);
  SimulatedRecording out = describe_simulation(sim);
  out.extra_truth = two_link_columns(two);
  out.recording = std::move(two.recording);
  out.truth = std::move(two.truth1);
  return out;
}

std::map<std::string, Entry, std::less<>>& registry() {
  static std::map<std::string, Entry, std::less<>> r{
      {"static", {"sensor at rest in one tilted pose (default 60 s)", run_static}},
      {"rotations",
       {"Paper I: 10 s rest, then one smooth full turn about each sensor axis (31 s)",
        run_rotations}},
      {"poses",
       {"calibration: 12 well-spread static poses held 5 s (the first 12 s), 2 s smooth rotations "
        "between (89 s)",
        run_poses}},
      {"random-motion",
       {"5 s rest, then smooth random rotation (~0.8 rad) and translation (~0.2 m) (default 60 s)",
        run_random_motion}},
      {"held-phone",
       {"a phone held in the hand, never at rest: 1 mm tremor at 5 Hz on slow sway (default "
        "60 s; truth columns true_tremor_*)",
        run_held_phone}},
      {"phone-to-ear",
       {"Paper IV task: phone lifted to the ear and back, 3 cycles per hand, with a known tremor "
        "(46-64 s; truth columns true_tremor_*, held, cycle, hand)",
        run_phone_to_ear}},
      {"two-link",
       {"Paper II: two IMUs on two links joined by a spherical joint, 5 s rest then random "
        "rotation of both (default 60 s; truth columns true2_q*, true_r1_*_m, true_r2_*_m)",
        [](const ScenarioOptions& o) {
          return run_two_link(o, TwoLinkMotion::kRandom, "two-link");
        }}},
      {"two-link-swing",
       {"Paper II: as two-link, but both links swing about their y axes only (one plane: the "
        "joint centre is not determined along y)",
        [](const ScenarioOptions& o) {
          return run_two_link(o, TwoLinkMotion::kSwingPlane, "two-link-swing");
        }}},
      {"two-link-circles",
       {"Paper II: as two-link, but link 2 moves on a cone about link 1's axis (the thesis' "
        "circles, S6-S7)",
        [](const ScenarioOptions& o) {
          return run_two_link(o, TwoLinkMotion::kCircles, "two-link-circles");
        }}},
  };
  return r;
}

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

void ScenarioOptions::validate() const {
  detail::require(std::isfinite(rate_hz) && rate_hz > 0.0,
                  "ScenarioOptions: rate_hz must be > 0 and finite" + detail::got(rate_hz) +
                      ". Fix: use the sensor's sampling rate, e.g. 100");
  detail::require(std::isfinite(duration_s) && duration_s >= 0.0,
                  "ScenarioOptions: duration_s must be finite and >= 0 (0 = scenario default)" +
                      detail::got(duration_s) + ". Fix: give the length in s, or 0");
}

SimulationOptions base_simulation_options(const ScenarioOptions& options) {
  options.validate();
  SimulationOptions s;
  s.rate_hz = options.rate_hz;
  s.frame = options.frame;
  s.seed = options.seed;
  s.sensor = options.ideal_sensor ? SensorModel::ideal() : SensorModel::mems();
  return s;
}

std::vector<ScenarioInfo> scenario_names() {
  const std::lock_guard lock(registry_mutex());
  std::vector<ScenarioInfo> out;
  for (const auto& [name, e] : registry()) out.push_back({name, e.description});
  return out;
}

SimulatedRecording simulate_scenario(std::string_view name, const ScenarioOptions& options) {
  ScenarioFunction fn;
  {
    const std::lock_guard lock(registry_mutex());
    const auto it = registry().find(name);
    if (it == registry().end()) {
      std::string valid;
      for (const auto& [n, e] : registry()) valid += (valid.empty() ? "" : ", ") + n;
      throw ConfigError("unknown scenario '" + std::string(name) + "'. Fix: use one of: " + valid);
    }
    fn = it->second.fn;
  }
  options.validate();
  return fn(options);
}

void register_scenario(std::string name, std::string description, ScenarioFunction fn) {
  const std::lock_guard lock(registry_mutex());
  if (name.empty() || !fn) throw ConfigError("register_scenario: name and function must be set");
  if (registry().contains(name)) {
    throw ConfigError("register_scenario: a scenario named '" + name + "' already exists");
  }
  registry().emplace(std::move(name), Entry{std::move(description), std::move(fn)});
}

SimulatedRecording disturbed_hand_motion(std::uint64_t seed) {
  ScenarioOptions scenario;
  scenario.seed = seed;
  SimulationOptions options = base_simulation_options(scenario);
  // A calibrated IMU (Paper I's job): hard iron alone would turn the heading by tens of degrees.
  options.sensor.acc.bias.setZero();
  options.sensor.acc.gain.setIdentity();
  options.sensor.mag.bias.setZero();
  options.sensor.mag.gain.setIdentity();
  options.disturbances.push_back({{40.0, 60.0}, Eigen::Vector3d(15.0, 10.0, -20.0)});
  RandomMotionOptions motion;
  motion.duration_s = 90.0;
  const Eigen::Quaterniond pose =
      quat_from_angle_axis<double>(Eigen::Vector3d(0.3, -0.5, 1.0), 0.7);
  return simulate(random_motion(pose, motion, seed), options);
}

MiscalibratedPhone miscalibrated_phone(std::uint64_t seed) {
  MiscalibratedPhone out;
  SimulationOptions& options = out.options;
  options.seed = seed;
  options.with_mag = false;
  options.sensor.acc.gain << 1.03, 0.012, -0.008, -0.015, 0.97, 0.018, 0.01, -0.02, 1.02;
  options.sensor.acc.bias << 0.25, -0.30, 0.40;
  const std::vector<Eigen::Quaterniond> cal_poses = calibration_poses();
  std::vector<Eigen::Quaterniond> poses{cal_poses.front()};  // a long first rest
  poses.insert(poses.end(), cal_poses.begin(), cal_poses.end());
  out.routine = simulate(pose_sequence(poses), options);

  // The same phone, later, in the hand.
  RandomMotionOptions motion;
  motion.duration_s = 60.0;
  SimulationOptions use = options;
  use.seed = seed + 1;
  out.use = simulate(
      random_motion(quat_from_euler<double>(Eigen::Vector3d(0.2, -0.3, 0.5)), motion, seed), use);
  return out;
}

std::vector<TherapySession> therapy_sessions(std::uint64_t seed) {
  struct Setting {
    const char* label;
    TremorProfile right, left;
  };
  const Setting settings[] = {{"DBS off", {1.5, 4.0, 5.5, 0.5, 1.5}, {2.5, 6.0, 5.0, 0.4, 2.0}},
                              {"DBS on", {0.8, 2.0, 5.8, 0.5, 0.8}, {1.0, 2.5, 5.5, 0.5, 1.0}}};
  std::vector<TherapySession> out;
  for (std::uint64_t i = 0; i < 2; ++i) {
    PhoneTaskOptions task;
    task.seed = seed + i;
    task.right = settings[i].right;
    task.left = settings[i].left;
    SimulationOptions so;
    so.seed = seed + 10 + i;
    out.push_back({settings[i].label, simulate_phone_task(task, so)});
  }
  return out;
}

std::vector<BalanceRun> balance_identification_runs(std::uint64_t seed) {
  std::vector<BalanceRun> out;
  for (std::uint64_t run = 0; run < 2; ++run) {
    BalanceOptions o;
    o.seed = seed + 100 + run;
    o.duration_s = 40.0;
    out.push_back({o, simulate_balance(o)});
  }
  return out;
}

}  // namespace mova::sim
