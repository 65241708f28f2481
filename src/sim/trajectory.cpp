#include "mova/sim/trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <utility>

#include "../core/option_checks.hpp"
#include "mova/core/error.hpp"
#include "mova/core/frames.hpp"
#include "mova/core/rotation.hpp"

namespace mova::sim {
namespace {

using detail::require;
using detail::require_non_negative;
using detail::require_positive;
using detail::unit_quaternion;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr int kMaxComponents = 1000;  // RandomMotionOptions::components, as documented

/// Minimum-jerk step on τ ∈ [0, 1]: value, first and second derivative in τ. Zero rate and zero
/// acceleration at both ends make every segment join smoothly.
struct Step {
  double s, ds, dds;
};
Step smooth_step(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  const double t2 = tau * tau;
  return {t2 * tau * (10.0 - 15.0 * tau + 6.0 * t2), 30.0 * t2 * (1.0 - 2.0 * tau + t2),
          60.0 * tau - 180.0 * t2 + 120.0 * t2 * tau};
}

}  // namespace

Trajectory static_pose(const Quaterniond& q_ns, double duration_s, const Vector3d& p_n) {
  require_positive(duration_s, "static_pose: duration_s", "give the length of the recording in s");
  require(p_n.allFinite(), "static_pose: p_n must be finite. Fix: give a position in m");
  PoseState s;
  s.q_ns = unit_quaternion(q_ns, "static_pose: q_ns");
  s.p_n = p_n;
  return {[s](double) { return s; }, duration_s, "static pose"};
}

Trajectory piecewise_rotations(const Quaterniond& q0_ns,
                               const std::vector<RotationSegment>& segments) {
  require(!segments.empty(), "piecewise_rotations: at least one segment is required");
  // Start time and start orientation of each segment, so that evaluation is a binary search.
  auto starts = std::make_shared<std::vector<double>>();
  auto q_starts = std::make_shared<std::vector<Quaterniond>>();
  double t = 0.0;
  Quaterniond q = unit_quaternion(q0_ns, "piecewise_rotations: q0_ns");
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const RotationSegment& seg = segments[i];
    const std::string name = "piecewise_rotations: segment " + std::to_string(i);
    require_positive(seg.duration_s, name + " duration_s", "give each segment a length in s");
    require(seg.rotvec_s.allFinite(),
            name + " rotvec_s must be finite. Fix: give the rotation vector in rad (zero = hold)");
    starts->push_back(t);
    q_starts->push_back(q);
    t += seg.duration_s;
    q = normalize(quat_mul(q, quat_from_rotvec<double>(seg.rotvec_s)));
  }
  require(std::isfinite(t), "piecewise_rotations: the total duration_s overflows" + detail::got(t) +
                                ". Fix: use shorter segments");
  auto segs = std::make_shared<std::vector<RotationSegment>>(segments);
  auto fn = [starts, q_starts, segs](double time) {
    const auto it = std::upper_bound(starts->begin(), starts->end(), time);
    const std::size_t i =
        it == starts->begin() ? 0 : static_cast<std::size_t>(it - starts->begin()) - 1;
    const RotationSegment& seg = (*segs)[i];
    const Step st = smooth_step((time - (*starts)[i]) / seg.duration_s);
    PoseState s;
    s.q_ns = quat_mul((*q_starts)[i], quat_from_rotvec<double>(st.s * seg.rotvec_s));
    // A rotation about a fixed body axis: the sensor-frame rate is parallel to that axis.
    s.omega_s = (st.ds / seg.duration_s) * seg.rotvec_s;
    return s;
  };
  return {fn, t, "piecewise smooth rotations"};
}

void AxisRotationsOptions::validate() const {
  require_positive(initial_rest_s, "AxisRotationsOptions: initial_rest_s",
                   "use a rest of a few seconds, e.g. 10");
  require_positive(rotation_s, "AxisRotationsOptions: rotation_s",
                   "use a few seconds per turn, e.g. 4");
  require_positive(pause_s, "AxisRotationsOptions: pause_s", "use a pause of e.g. 3 s");
}

Trajectory axis_rotations(const Quaterniond& q0_ns, const AxisRotationsOptions& options) {
  options.validate();
  constexpr double kTurn = 2.0 * std::numbers::pi;
  std::vector<RotationSegment> segs{{options.initial_rest_s, Vector3d::Zero()}};
  for (int axis = 0; axis < 3; ++axis) {
    segs.push_back({options.rotation_s, kTurn * Vector3d::Unit(axis)});
    segs.push_back({options.pause_s, Vector3d::Zero()});
  }
  Trajectory traj = piecewise_rotations(q0_ns, segs);
  traj.description = "rest, then one full turn about the sensor x, y and z axes (Paper I)";
  return traj;
}

std::vector<Quaterniond> calibration_poses() {
  // Sensor-frame directions that point up (navigation +z of ENU/NWU) in each pose.
  const std::array<Vector3d, 12> up_s{Vector3d(0, 0, 1),  Vector3d(0, 0, -1), Vector3d(1, 0, 0),
                                      Vector3d(-1, 0, 0), Vector3d(0, 1, 0),  Vector3d(0, -1, 0),
                                      Vector3d(1, 1, 0),  Vector3d(0, 1, 1),  Vector3d(1, 0, 1),
                                      Vector3d(-1, 1, 0), Vector3d(0, -1, 1), Vector3d(1, 0, -1)};
  std::vector<Quaterniond> poses;
  poses.reserve(up_s.size());
  for (const Vector3d& u : up_s) {
    poses.push_back(shortest_arc<double>(u.normalized(), Vector3d::UnitZ()));
  }
  return poses;
}

void PoseSequenceOptions::validate() const {
  require_positive(hold_s, "PoseSequenceOptions: hold_s", "hold each pose e.g. 5 s");
  require_positive(transition_s, "PoseSequenceOptions: transition_s",
                   "use e.g. 2 s per transition");
}

Trajectory pose_sequence(const std::vector<Quaterniond>& poses_ns,
                         const PoseSequenceOptions& options) {
  options.validate();
  require(!poses_ns.empty(), "pose_sequence: at least one pose is required. Fix: pass poses_ns");
  std::vector<Quaterniond> poses;
  poses.reserve(poses_ns.size());
  for (std::size_t i = 0; i < poses_ns.size(); ++i) {
    poses.push_back(
        unit_quaternion(poses_ns[i], "pose_sequence: poses_ns[" + std::to_string(i) + "]"));
  }
  std::vector<RotationSegment> segs{{options.hold_s, Vector3d::Zero()}};
  for (std::size_t i = 1; i < poses.size(); ++i) {
    // Relative rotation in the sensor frame: q_i = q_{i-1} ⊙ exp_q(φ/2).
    const Vector3d phi = rotvec_from_quat(quat_mul(conjugate(poses[i - 1]), poses[i]));
    segs.push_back({options.transition_s, phi});
    segs.push_back({options.hold_s, Vector3d::Zero()});
  }
  Trajectory traj = piecewise_rotations(poses.front(), segs);
  traj.description = std::to_string(poses_ns.size()) + " static poses with smooth rotations";
  return traj;
}

void RandomMotionOptions::validate() const {
  require_non_negative(initial_rest_s, "RandomMotionOptions: initial_rest_s",
                       "use e.g. 5 s of rest (0 for none)");
  require_positive(ramp_s, "RandomMotionOptions: ramp_s", "use a fade-in of e.g. 2 s");
  require(std::isfinite(duration_s) && duration_s > initial_rest_s,
          "RandomMotionOptions: duration_s must be finite and > initial_rest_s" +
              detail::got(duration_s) + ". Fix: make the motion longer than the initial rest");
  require_non_negative(angle_amplitude_rad, "RandomMotionOptions: angle_amplitude_rad",
                       "use e.g. 0.8 rad (0 for no rotation)");
  require_non_negative(position_amplitude_m, "RandomMotionOptions: position_amplitude_m",
                       "use e.g. 0.2 m (0 for no translation)");
  require_positive(min_frequency_hz, "RandomMotionOptions: min_frequency_hz", "use e.g. 0.1 Hz");
  require(std::isfinite(max_frequency_hz) && max_frequency_hz >= min_frequency_hz,
          "RandomMotionOptions: max_frequency_hz must be finite and >= min_frequency_hz" +
              detail::got(max_frequency_hz) + ". Fix: use e.g. 1 Hz");
  require(components >= 1 && components <= kMaxComponents,
          "RandomMotionOptions: components must be in [1, " + std::to_string(kMaxComponents) +
              "] (got " + std::to_string(components) + "). Fix: use a few, e.g. 3");
}

namespace {
/// Six scalar signals (3 rotation-vector, 3 position components), each a sum of sinusoids.
struct SineSum {
  std::vector<double> amp, omega, phase;
  void eval(double t, double& f, double& df, double& ddf) const {
    f = df = ddf = 0.0;
    for (std::size_t j = 0; j < amp.size(); ++j) {
      const double arg = omega[j] * t + phase[j];
      const double s = std::sin(arg), c = std::cos(arg);
      f += amp[j] * s;
      df += amp[j] * omega[j] * c;
      ddf -= amp[j] * omega[j] * omega[j] * s;
    }
  }
};
}  // namespace

Trajectory random_motion(const Quaterniond& q0_ns, const RandomMotionOptions& options,
                         std::uint64_t seed) {
  options.validate();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> freq(options.min_frequency_hz, options.max_frequency_hz);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  std::uniform_real_distribution<double> weight(0.5, 1.0);
  auto sums = std::make_shared<std::array<SineSum, 6>>();
  for (int k = 0; k < 6; ++k) {
    const double total = k < 3 ? options.angle_amplitude_rad : options.position_amplitude_m;
    for (int j = 0; j < options.components; ++j) {
      (*sums)[k].amp.push_back(total * weight(rng) / options.components);
      (*sums)[k].omega.push_back(2.0 * std::numbers::pi * freq(rng));
      (*sums)[k].phase.push_back(phase(rng));
    }
  }
  const Quaterniond q0 = unit_quaternion(q0_ns, "random_motion: q0_ns");
  const double rest = options.initial_rest_s, ramp = options.ramp_s;
  auto fn = [sums, q0, rest, ramp](double t) {
    // Fade-in window w(t) times the sinusoid sums g(t): x = w g, ẋ = ẇ g + w ġ, ẍ = ẅ g + 2ẇ ġ + w
    // g̈.
    const Step w = smooth_step((t - rest) / ramp);
    const double dw = w.ds / ramp, ddw = w.dds / (ramp * ramp);
    Vector3d r, dr, p, dp, ddp;
    for (int k = 0; k < 6; ++k) {
      double g, dg, ddg;
      (*sums)[k].eval(t, g, dg, ddg);
      const double x = w.s * g, dx = dw * g + w.s * dg, ddx = ddw * g + 2.0 * dw * dg + w.s * ddg;
      if (k < 3) {
        r(k) = x;
        dr(k) = dx;
      } else {
        p(k - 3) = x;
        dp(k - 3) = dx;
        ddp(k - 3) = ddx;
      }
    }
    PoseState s;
    s.q_ns = quat_mul(quat_from_rotvec<double>(r), q0);
    const Vector3d omega_n = so3_left_jacobian<double>(r) * dr;
    s.omega_s = rotation_matrix(s.q_ns).transpose() * omega_n;
    s.p_n = p;
    s.v_n = dp;
    s.a_n = ddp;
    return s;
  };
  return {fn, options.duration_s, "smooth random rotation and translation"};
}

Trajectory from_pose_functions(std::function<Quaterniond(double)> q_ns,
                               std::function<Vector3d(double)> p_n, double duration_s,
                               std::string description) {
  require_positive(duration_s, "from_pose_functions: duration_s",
                   "give the length of the trajectory in s");
  require(static_cast<bool>(q_ns) && static_cast<bool>(p_n),
          "from_pose_functions: both the orientation and the position function must be set. Fix: "
          "pass callables for q_ns(t) and p_n(t)");
  auto fn = [q_ns = std::move(q_ns), p_n = std::move(p_n)](double t) {
    constexpr double kHq = 1e-3;  // [s] balances O(h⁴) truncation against eps/h rounding
    constexpr double kHp = 2e-3;  // [s] larger: the second difference divides by h²
    PoseState s;
    s.q_ns = normalize(q_ns(t));
    const Quaterniond qc = conjugate(s.q_ns);
    auto rho = [&](double tau) { return rotvec_from_quat(quat_mul(qc, normalize(q_ns(t + tau)))); };
    // Five-point stencil: f'(0) ≈ (8[f(h) − f(−h)] − [f(2h) − f(−2h)]) / 12h.
    s.omega_s = (8.0 * (rho(kHq) - rho(-kHq)) - (rho(2 * kHq) - rho(-2 * kHq))) / (12.0 * kHq);
    const Vector3d p0 = p_n(t), p1 = p_n(t + kHp), m1 = p_n(t - kHp), p2 = p_n(t + 2 * kHp),
                   m2 = p_n(t - 2 * kHp);
    s.p_n = p0;
    s.v_n = (8.0 * (p1 - m1) - (p2 - m2)) / (12.0 * kHp);
    s.a_n = (-(p2 + m2) + 16.0 * (p1 + m1) - 30.0 * p0) / (12.0 * kHp * kHp);
    return s;
  };
  return {fn, duration_s, std::move(description)};
}

}  // namespace mova::sim
