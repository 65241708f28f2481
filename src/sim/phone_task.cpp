#include "mova/sim/phone_task.hpp"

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
using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

constexpr double kFadeS = 0.3;          // [s] tremor fade-in/out at lift-off and put-down
constexpr double kMinSpeedMS = 1e-3;    // [m/s] the truth keeps the normal below 1 mm/s only
constexpr double kMinCycleS = 2.0;      // PhoneTaskOptions::cycle_min_s lower bound
constexpr double kMaxCycleS = 60.0;     // PhoneTaskOptions::cycle_max_s upper bound
constexpr double kMinRestS = 2.0;       // PhoneTaskOptions::rest_s lower bound
constexpr double kMaxRestS = 600.0;     // PhoneTaskOptions::rest_s upper bound
constexpr int kMaxCyclesPerHand = 100;  // PhoneTaskOptions::cycles_per_hand upper bound
constexpr double kRatioMin = 0.3;       // ellipse axis ratio r(t) range
constexpr double kRatioMax = 0.9;

// ---- second-order forward differentiation: value, first and second time derivative ----------

struct D2 {
  double v = 0.0, d = 0.0, dd = 0.0;
};
D2 operator+(D2 a, D2 b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
D2 operator-(D2 a, D2 b) { return {a.v - b.v, a.d - b.d, a.dd - b.dd}; }
D2 operator+(double c, D2 a) { return {c + a.v, a.d, a.dd}; }
D2 operator*(double c, D2 a) { return {c * a.v, c * a.d, c * a.dd}; }
D2 operator*(D2 a, D2 b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd};
}
D2 sin(D2 a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {s, c * a.d, -s * a.d * a.d + c * a.dd};
}
D2 cos(D2 a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return {c, -s * a.d, -c * a.d * a.d - s * a.dd};
}

/// A 3-vector with its first and second time derivatives.
struct V2 {
  Vector3d v = Vector3d::Zero(), d = Vector3d::Zero(), dd = Vector3d::Zero();
};
V2 operator+(const V2& a, const V2& b) { return {a.v + b.v, a.d + b.d, a.dd + b.dd}; }
V2 operator*(D2 a, const V2& x) {
  return {a.v * x.v, a.d * x.v + a.v * x.d, a.dd * x.v + 2.0 * a.d * x.d + a.v * x.dd};
}
V2 operator*(D2 a, const Vector3d& c) { return {a.v * c, a.d * c, a.dd * c}; }
V2 make_v2(D2 x, D2 y, D2 z) {
  return {Vector3d(x.v, y.v, z.v), Vector3d(x.d, y.d, z.d), Vector3d(x.dd, y.dd, z.dd)};
}
/// Unit vector of azimuth az and elevation el, and the two unit vectors ⟂ it (e_az, e_el).
void spherical(D2 az, D2 el, V2& u, V2& e_az, V2& e_el) {
  const D2 ca = cos(az), sa = sin(az), ce = cos(el), se = sin(el);
  u = make_v2(ce * ca, ce * sa, se);
  e_az = make_v2(-1.0 * sa, ca, D2{});
  e_el = make_v2(-1.0 * (se * ca), -1.0 * (se * sa), ce);
}

/// Minimum-jerk step 10x³ − 15x⁴ + 6x⁵ of x = (t − t0)/duration, clamped to [0, 1].
D2 minimum_jerk(double t, double t0, double duration) {
  const double x = std::clamp((t - t0) / duration, 0.0, 1.0);
  const double x2 = x * x;
  return {x2 * x * (10.0 - 15.0 * x + 6.0 * x2), 30.0 * x2 * (1.0 - 2.0 * x + x2) / duration,
          (60.0 * x - 180.0 * x2 + 120.0 * x2 * x) / (duration * duration)};
}

/// A slow random process g(t) ∈ [−1, 1]: Σ w_j sin(ω_j t + φ_j) with Σ w_j = 1.
struct Slow {
  std::array<double, 3> w{}, om{}, ph{};
  [[nodiscard]] D2 at(double t) const {
    D2 g;
    for (std::size_t j = 0; j < w.size(); ++j) {
      const double a = om[j] * t + ph[j];
      g = g +
          D2{w[j] * std::sin(a), w[j] * om[j] * std::cos(a), -w[j] * om[j] * om[j] * std::sin(a)};
    }
    return g;
  }
  /// ∫₀ᵗ g.
  [[nodiscard]] double integral(double t) const {
    double s = 0.0;
    for (std::size_t j = 0; j < w.size(); ++j) {
      s += w[j] * (std::cos(ph[j]) - std::cos(om[j] * t + ph[j])) / om[j];
    }
    return s;
  }
};

Slow draw_slow(std::mt19937_64& rng, double f_min_hz, double f_max_hz) {
  std::uniform_real_distribution<double> freq(f_min_hz, f_max_hz);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  std::uniform_real_distribution<double> weight(0.5, 1.0);
  Slow s;
  double total = 0.0;
  for (std::size_t j = 0; j < 3; ++j) {
    s.w[j] = weight(rng);
    s.om[j] = 2.0 * kPi * freq(rng);
    s.ph[j] = phase(rng);
    total += s.w[j];
  }
  for (double& w : s.w) w /= total;
  return s;
}

/// One hand's tremor as functions of absolute time.
struct HandTremor {
  TremorProfile profile;
  Slow envelope, frequency, ratio, az, el, psi, axis_az, axis_el;
  double az0 = 0.0, el0 = 0.0, psi0 = 0.0, axis_az0 = 0.0, axis_el0 = 0.0;
  double phase0 = 0.0, rotation_phase = 0.0;

  [[nodiscard]] double frequency_hz(double t) const {
    return profile.frequency_hz + profile.frequency_drift_hz * frequency.at(t).v;
  }
  [[nodiscard]] double envelope_m(double t) const {
    const double g = envelope.at(t).v;
    return 1e-3 * (profile.amplitude_min_mm +
                   (profile.amplitude_max_mm - profile.amplitude_min_mm) * 0.5 * (1.0 + g));
  }
  /// Φ(t) = φ0 + 2π ∫₀ᵗ f.
  [[nodiscard]] D2 phase(double t) const {
    const D2 g = frequency.at(t);
    return {phase0 +
                2.0 * kPi *
                    (profile.frequency_hz * t + profile.frequency_drift_hz * frequency.integral(t)),
            2.0 * kPi * (profile.frequency_hz + profile.frequency_drift_hz * g.v),
            2.0 * kPi * profile.frequency_drift_hz * g.d};
  }
  /// Displacement d = w A [cos Φ u + r sin Φ v] [m], nav frame, for the fade w.
  [[nodiscard]] V2 displacement(double t, D2 fade) const {
    const D2 g = envelope.at(t);
    const double lo = 1e-3 * profile.amplitude_min_mm, hi = 1e-3 * profile.amplitude_max_mm;
    const D2 amp = (lo + 0.5 * (hi - lo)) + (0.5 * (hi - lo)) * g;
    const D2 r = (0.5 * (kRatioMin + kRatioMax)) + (0.5 * (kRatioMax - kRatioMin)) * ratio.at(t);
    V2 u, e_az, e_el;
    spherical(az0 + 0.6 * az.at(t), el0 + 0.5 * el.at(t), u, e_az, e_el);
    const D2 p = psi0 + 1.0 * psi.at(t);
    const V2 v = cos(p) * e_az + sin(p) * e_el;
    const D2 ph = phase(t);
    return (fade * amp) * (cos(ph) * u + (r * sin(ph)) * v);
  }
  /// Rotation vector ρ of the rotational tremor [rad], sensor frame, and its rate.
  void rotation(double t, D2 fade, Vector3d& rho, Vector3d& rho_dot) const {
    const D2 angle = (profile.rotation_deg * kDeg) * (fade * sin(rotation_phase + phase(t)));
    V2 k, e1, e2;
    spherical(axis_az0 + 0.7 * axis_az.at(t), axis_el0 + 0.5 * axis_el.at(t), k, e1, e2);
    rho = angle.v * k.v;
    rho_dot = angle.d * k.v + angle.v * k.d;
  }
};

HandTremor draw_tremor(std::mt19937_64& rng, const TremorProfile& profile) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> elevation(-0.6, 0.6);
  HandTremor h;
  h.profile = profile;
  // Periods of seconds: the envelope 2–10 s, the frequency drift 3–20 s, the directions 3–20 s.
  h.envelope = draw_slow(rng, 0.1, 0.5);
  h.frequency = draw_slow(rng, 0.05, 0.3);
  h.ratio = draw_slow(rng, 0.05, 0.3);
  h.az = draw_slow(rng, 0.05, 0.3);
  h.el = draw_slow(rng, 0.05, 0.3);
  h.psi = draw_slow(rng, 0.05, 0.3);
  h.axis_az = draw_slow(rng, 0.05, 0.3);
  h.axis_el = draw_slow(rng, 0.05, 0.3);
  h.az0 = angle(rng);
  h.el0 = elevation(rng);
  h.psi0 = angle(rng);
  h.axis_az0 = angle(rng);
  h.axis_el0 = elevation(rng);
  h.phase0 = angle(rng);
  h.rotation_phase = angle(rng);
  return h;
}

/// One lift-to-the-ear cycle.
struct Cycle {
  double start = 0.0, duration = 0.0;
  Hand hand = Hand::kRight;
  Vector3d ear = Vector3d::Zero();         // [m] ear position relative to the table position
  Vector3d bulge_out = Vector3d::Zero();   // [m] sideways bow of the path on the way up
  Vector3d bulge_back = Vector3d::Zero();  // [m] ... and on the way back
  Vector3d rotvec_s = Vector3d::Zero();    // [rad] table → ear rotation, sensor frame
};

/// Everything the trajectory and the truth evaluate.
struct Model {
  Quaterniond q_table = Quaterniond::Identity();
  Vector3d p_table = Vector3d::Zero();
  std::vector<Cycle> cycles;
  std::array<HandTremor, 2> tremor;  // right, left
  double duration = 0.0;

  /// The cycle containing t, or nullptr on the table.
  [[nodiscard]] const Cycle* find(double t) const {
    const auto it = std::upper_bound(cycles.begin(), cycles.end(), t,
                                     [](double x, const Cycle& c) { return x < c.start; });
    if (it == cycles.begin()) return nullptr;
    const Cycle& c = *(it - 1);
    return t < c.start + c.duration ? &c : nullptr;
  }

  struct Eval {
    PoseState state;
    Vector3d tremor = Vector3d::Zero();       // [m] d
    Vector3d v_voluntary = Vector3d::Zero();  // [m/s]
    double frequency_hz = 0.0;
    double envelope_m = 0.0;
    const Cycle* cycle = nullptr;
  };

  [[nodiscard]] Eval eval(double t) const {
    Eval e;
    e.state.q_ns = q_table;
    e.state.p_n = p_table;
    const Cycle* c = find(t);
    if (c == nullptr) return e;
    e.cycle = c;
    // Progress σ = sin⁴(πτ), τ = (t − start)/T: 0 on the table, 1 at the ear; σ ≈ (πτ)⁴ near
    // the table, so rate, acceleration and jerk vanish at lift-off and put-down.
    const double T = c->duration, tau = (t - c->start) / T;
    const D2 x{kPi * tau, kPi / T, 0.0};
    const D2 s = sin(x), s2 = s * s, sigma = s2 * s2;
    // Bow of the path: 4σ(1 − σ) B(τ), B blending from the way up to the way back with
    // (1 − cos πτ)/2, so the path back is similar but not the same.
    const D2 blend = 0.5 * (1.0 + (-1.0 * cos(x)));
    const D2 bow = 4.0 * (sigma - sigma * sigma);
    const V2 bulge = (1.0 + (-1.0 * blend)) * c->bulge_out + blend * c->bulge_back;
    const V2 voluntary = sigma * c->ear + bow * bulge;
    e.v_voluntary = voluntary.d;

    const D2 fade = minimum_jerk(t, c->start, kFadeS) *
                    (1.0 + (-1.0 * minimum_jerk(t, c->start + T - kFadeS, kFadeS)));
    const HandTremor& h = tremor[c->hand == Hand::kRight ? 0 : 1];
    const V2 d = h.displacement(t, fade);
    e.tremor = d.v;
    e.frequency_hz = h.frequency_hz(t);
    e.envelope_m = fade.v * h.envelope_m(t);

    e.state.p_n = p_table + voluntary.v + d.v;
    e.state.v_n = voluntary.d + d.d;
    e.state.a_n = voluntary.dd + d.dd;

    // q = q_table ⊙ exp_q(σ φ/2) ⊙ exp_q(ρ/2): ω_s = R(q_tr)ᵀ σ̇ φ + J_r(ρ) ρ̇, with
    // J_r(ρ) ρ̇ = R(q_tr)ᵀ J_l(ρ) ρ̇ (the body rate of exp_q(ρ/2)).
    Vector3d rho, rho_dot;
    h.rotation(t, fade, rho, rho_dot);
    const Quaterniond q_tr = quat_from_rotvec<double>(rho);
    const Quaterniond q_vol =
        quat_mul(q_table, quat_from_rotvec<double>(Vector3d(sigma.v * c->rotvec_s)));
    e.state.q_ns = normalize(quat_mul(q_vol, q_tr));
    const Eigen::Matrix3d r_tr_t = rotation_matrix(q_tr).transpose();
    e.state.omega_s =
        r_tr_t * (sigma.d * c->rotvec_s) + r_tr_t * (so3_left_jacobian<double>(rho) * rho_dot);
    return e;
  }
};

std::shared_ptr<Model> build_model(const PhoneTaskOptions& o, NavFrame frame) {
  o.validate();
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto between = [&](double a, double b) { return a + (b - a) * unit(rng); };

  auto m = std::make_shared<Model>();
  // The person faces `forward`; the phone lies in front of them, screen up, its top pointing
  // roughly forward. right = forward × up in every right-handed frame (ENU, NWU, NED).
  const Vector3d up = up_n(frame);
  const Vector3d north = north_n(frame);
  const Vector3d east = north.cross(up);
  const double heading = between(-kPi, kPi);
  const Vector3d forward = std::cos(heading) * north + std::sin(heading) * east;
  const Vector3d right = forward.cross(up);
  const double phone_yaw = between(-20.0, 20.0) * kDeg;
  const Vector3d top = std::cos(phone_yaw) * forward + std::sin(phone_yaw) * right;
  Eigen::Matrix3d r_table;
  r_table.col(0) = top.cross(up);
  r_table.col(1) = top;
  r_table.col(2) = up;
  m->q_table = normalize(quat_from_matrix<double>(r_table));
  m->p_table = Vector3d::Zero();

  m->tremor[0] = draw_tremor(rng, o.right);
  m->tremor[1] = draw_tremor(rng, o.left);

  double t = o.rest_s;
  for (const Hand hand : o.hand_order) {
    const double side = hand == Hand::kRight ? 1.0 : -1.0;
    for (int i = 0; i < o.cycles_per_hand; ++i) {
      Cycle c;
      c.start = t;
      c.hand = hand;
      c.duration = between(o.cycle_min_s, o.cycle_max_s);
      // The ear: 0.27–0.37 m up, 0.10–0.18 m towards the person, 0.10–0.16 m to the hand's side
      // (|ear| 0.31–0.45 m); the path bows by up to ~6 cm sideways, forward and up.
      c.ear = between(0.27, 0.37) * up - between(0.10, 0.18) * forward +
              side * between(0.10, 0.16) * right;
      c.bulge_out = side * between(0.02, 0.05) * right + between(-0.03, 0.03) * forward +
                    between(0.0, 0.03) * up;
      c.bulge_back = side * between(0.02, 0.05) * right + between(-0.03, 0.03) * forward +
                     between(0.0, 0.03) * up;
      // At the ear: rolled about the phone's long axis so the screen faces the head (−right for
      // the right hand, mirrored for the left), the top tilted up, a little yaw.
      const double roll = -side * between(60.0, 80.0) * kDeg;
      const double pitch = between(25.0, 45.0) * kDeg;
      const double yaw = side * between(-15.0, 15.0) * kDeg;
      const Quaterniond rel =
          quat_mul(quat_mul(quat_from_angle_axis<double>(Vector3d::UnitX(), pitch),
                            quat_from_angle_axis<double>(Vector3d::UnitY(), roll)),
                   quat_from_angle_axis<double>(Vector3d::UnitZ(), yaw));
      c.rotvec_s = rotvec_from_quat(rel);
      m->cycles.push_back(c);
      t += c.duration + o.rest_s;
    }
  }
  m->duration = t;
  if (o.duration_s != 0.0) {
    require(o.duration_s >= t, "PhoneTaskOptions: duration_s " + detail::number(o.duration_s) +
                                   " s is shorter than the task itself (" + detail::number(t) +
                                   " s with this seed). Fix: use 0 for the task's own duration "
                                   "or a longer one (the final rest is extended)");
    m->duration = o.duration_s;
  }
  return m;
}

}  // namespace

void TremorProfile::validate(const char* name) const {
  const std::string n = std::string("TremorProfile (") + name + "): ";
  require(std::isfinite(amplitude_min_mm) && amplitude_min_mm > 0.0,
          n + "amplitude_min_mm must be finite and > 0" + detail::got(amplitude_min_mm) +
              ". Fix: give the smallest tremor amplitude in mm, e.g. 1");
  require(std::isfinite(amplitude_max_mm) && amplitude_max_mm >= amplitude_min_mm &&
              amplitude_max_mm <= 10.0,
          n + "amplitude_max_mm must be in [amplitude_min_mm, 10]" + detail::got(amplitude_max_mm) +
              ". Fix: give the largest amplitude in mm, e.g. 4");
  require(std::isfinite(frequency_hz) && frequency_hz >= 3.0 && frequency_hz <= 12.0,
          n + "frequency_hz must be in [3, 12] (the tremor band)" + detail::got(frequency_hz) +
              ". Fix: use e.g. 5.5");
  require(std::isfinite(frequency_drift_hz) && frequency_drift_hz >= 0.0 &&
              frequency_hz - frequency_drift_hz >= 3.0 && frequency_hz + frequency_drift_hz <= 12.0,
          n + "frequency_drift_hz must be >= 0 with frequency_hz ± drift inside [3, 12]" +
              detail::got(frequency_drift_hz) + ". Fix: use a smaller drift, e.g. 0.5");
  require(std::isfinite(rotation_deg) && rotation_deg >= 0.0 && rotation_deg <= 10.0,
          n + "rotation_deg must be in [0, 10]" + detail::got(rotation_deg) +
              ". Fix: use e.g. 1 (0 for no rotational tremor)");
}

void PhoneTaskOptions::validate() const {
  require(cycles_per_hand >= 1 && cycles_per_hand <= kMaxCyclesPerHand,
          "PhoneTaskOptions: cycles_per_hand must be in [1, " + std::to_string(kMaxCyclesPerHand) +
              "] (got " + std::to_string(cycles_per_hand) + "). Fix: use e.g. 3, as in Paper IV");
  require(!hand_order.empty(),
          "PhoneTaskOptions: hand_order is empty. Fix: list at least one hand, e.g. {kRight, "
          "kLeft}");
  for (const Hand h : hand_order) {
    require(h == Hand::kRight || h == Hand::kLeft,
            "PhoneTaskOptions: hand_order holds a value that is not a Hand. Fix: use "
            "Hand::kRight or Hand::kLeft");
  }
  right.validate("right");
  left.validate("left");
  require(std::isfinite(cycle_min_s) && cycle_min_s >= kMinCycleS,
          "PhoneTaskOptions: cycle_min_s must be >= 2 s (a slower lift keeps the voluntary "
          "movement below ~1 Hz)" +
              detail::got(cycle_min_s) + ". Fix: use e.g. 3");
  require(std::isfinite(cycle_max_s) && cycle_max_s >= cycle_min_s && cycle_max_s <= kMaxCycleS,
          "PhoneTaskOptions: cycle_max_s must be in [cycle_min_s, 60]" + detail::got(cycle_max_s) +
              ". Fix: use e.g. 6");
  require(std::isfinite(rest_s) && rest_s >= kMinRestS && rest_s <= kMaxRestS,
          "PhoneTaskOptions: rest_s must be in [2, 600] s (stationary detection needs >= 2 s)" +
              detail::got(rest_s) + ". Fix: use e.g. 4");
  require(std::isfinite(duration_s) && duration_s >= 0.0,
          "PhoneTaskOptions: duration_s must be finite and >= 0" + detail::got(duration_s) +
              ". Fix: use 0 for the task's own duration");
}

Trajectory phone_task_trajectory(const PhoneTaskOptions& task, NavFrame frame,
                                 std::vector<TimeInterval>* cycles, std::vector<Hand>* hands) {
  std::shared_ptr<const Model> m = build_model(task, frame);
  if (cycles != nullptr) {
    cycles->clear();
    for (const Cycle& c : m->cycles) cycles->push_back({c.start, c.start + c.duration});
  }
  if (hands != nullptr) {
    hands->clear();
    for (const Cycle& c : m->cycles) hands->push_back(c.hand);
  }
  return {[m](double t) { return m->eval(t).state; }, m->duration,
          "Paper IV task: " + std::to_string(m->cycles.size()) +
              " lifts of a phone to the ear with a known tremor"};
}

PhoneTaskRecording simulate_phone_task(const PhoneTaskOptions& task, const SimulationOptions& sim) {
  sim.validate();
  std::shared_ptr<const Model> m = build_model(task, sim.frame);
  const Trajectory traj{[m](double t) { return m->eval(t).state; }, m->duration,
                        "Paper IV task: phone to the ear with a known tremor"};
  PhoneTaskRecording out{simulate(traj, sim), {}};
  PhoneTaskTruth& truth = out.task;
  for (const Cycle& c : m->cycles) {
    truth.cycles.push_back({c.start, c.start + c.duration});
    truth.hands.push_back(c.hand);
  }
  const Eigen::VectorXd& t_s = out.sim.recording.t_s;
  const Eigen::Index n = t_s.size();
  truth.tremor_n.setZero(n, 3);
  truth.voluntary_velocity_n.setZero(n, 3);
  truth.tremor_frequency_hz.setZero(n);
  truth.tremor_envelope_m.setZero(n);
  truth.projected_amplitude_m.setZero(n);
  truth.held.setZero(n);
  truth.cycle.setZero(n);
  truth.hand.setZero(n);
  Vector3d normal = Vector3d::UnitZ();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Model::Eval e = m->eval(t_s(k));
    if (e.cycle == nullptr) continue;
    truth.tremor_n.row(k) = e.tremor.transpose();
    truth.voluntary_velocity_n.row(k) = e.v_voluntary.transpose();
    truth.tremor_frequency_hz(k) = e.frequency_hz;
    truth.tremor_envelope_m(k) = e.envelope_m;
    const double speed = e.v_voluntary.norm();
    if (speed >= kMinSpeedMS) normal = e.v_voluntary / speed;
    truth.projected_amplitude_m(k) = (e.tremor - e.tremor.dot(normal) * normal).norm();
    truth.held(k) = 1.0;
    truth.cycle(k) = static_cast<double>(e.cycle - m->cycles.data() + 1);
    truth.hand(k) = e.cycle->hand == Hand::kRight ? 1.0 : 2.0;
  }
  out.sim.extra_truth = phone_task_columns(truth);
  out.sim.recording.provenance.notes.push_back(
      "Paper IV task: " + std::to_string(m->cycles.size()) + " cycles, task seed " +
      std::to_string(task.seed));
  return out;
}

std::vector<ExtraColumn> phone_task_columns(const PhoneTaskTruth& truth) {
  std::vector<ExtraColumn> cols;
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    cols.push_back({std::string("true_tremor_") + axes[i] + "_m", truth.tremor_n.col(i)});
  }
  for (int i = 0; i < 3; ++i) {
    cols.push_back(
        {std::string("true_voluntary_vel_") + axes[i] + "_m_s", truth.voluntary_velocity_n.col(i)});
  }
  cols.push_back({"true_tremor_amplitude_m", truth.projected_amplitude_m});
  cols.push_back({"true_tremor_envelope_m", truth.tremor_envelope_m});
  cols.push_back({"true_tremor_frequency_hz", truth.tremor_frequency_hz});
  cols.push_back({"held", truth.held});
  cols.push_back({"cycle", truth.cycle});
  cols.push_back({"hand", truth.hand});
  return cols;
}

std::vector<Eigen::VectorXd> PhoneTaskTruth::held_amplitudes(Hand which) const {
  std::vector<Eigen::VectorXd> out;
  for (std::size_t c = 0; c < cycles.size(); ++c) {
    if (hands[c] != which) continue;
    std::vector<double> a;
    for (Eigen::Index k = 0; k < held.size(); ++k) {
      if (cycle(k) == static_cast<double>(c + 1) && held(k) > 0.0) {
        a.push_back(projected_amplitude_m(k));
      }
    }
    out.emplace_back(
        Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size())));
  }
  return out;
}

}  // namespace mova::sim
