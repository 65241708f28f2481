#include "mova/tremor/tremor_signal.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "../core/option_checks.hpp"
#include "mova/core/checks.hpp"
#include "mova/core/error.hpp"
#include "mova/core/rotation.hpp"
#include "mova/signal/butterworth.hpp"
#include "mova/signal/derivative.hpp"
#include "mova/signal/detrend.hpp"
#include "mova/signal/integrate.hpp"
#include "mova/signal/savgol.hpp"

namespace mova::tremor {
namespace {

constexpr int kSavgolPolyorder = 3;  // cubic, thesis 8.4.4

// Time steps and rates read from the time stamps, to nine significant digits.
std::string number(double x) { return format_number(x, 9); }

void require_option(bool ok, const std::string& what, double value, const std::string& fix) {
  mova::detail::require(
      ok, "TremorSignalOptions: " + what + mova::detail::got(value) + ". Fix: " + fix);
}

void require_rows(Eigen::Index rows, Eigen::Index n, const std::string& what) {
  if (rows != n) {
    throw InputError(what + " has " + std::to_string(rows) + " rows but t_s has " +
                         std::to_string(n) + " samples",
                     Location{}, "pass one row per time stamp of the cycle");
  }
}

// Mean sample period of strictly increasing stamps; throws InputError naming the first step that
// deviates from it by more than max_rel (the method has a single T in (8.5)–(8.6)).
double regular_period(const Eigen::VectorXd& t_s, double max_rel) {
  const Eigen::Index n = t_s.size();
  const double mean_dt = (t_s(n - 1) - t_s(0)) / static_cast<double>(n - 1);
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    const double dt = t_s(k + 1) - t_s(k);
    if (std::abs(dt - mean_dt) > max_rel * mean_dt) {
      Location where;
      where.sample = k + 1;
      throw InputError("irregular time steps: the step " + number(dt) + " s before sample " +
                           std::to_string(k + 1) + " differs from the mean step " +
                           number(mean_dt) + " s by more than " + number(100.0 * max_rel) + " %",
                       where,
                       "resample the cycle onto a regular grid (linear interpolation onto t0 + "
                       "k/fs) before computing the tremor signal");
    }
  }
  return mean_dt;
}

}  // namespace

void TremorSignalOptions::validate() const {
  require_option(std::isfinite(voluntary_cutoff_hz) && voluntary_cutoff_hz > 0.0 &&
                     voluntary_cutoff_hz < lowest_tremor_frequency_hz,
                 "voluntary_cutoff_hz must be finite, > 0 and below lowest_tremor_frequency_hz",
                 voluntary_cutoff_hz,
                 "use a cut-off between the voluntary movement and the tremor band, e.g. 2 Hz");
  require_option(butterworth_order >= 1 && butterworth_order <= 10,
                 "butterworth_order must be in [1, 10]", butterworth_order, "use 4 (the default)");
  require_option(std::isfinite(lowest_tremor_frequency_hz) && lowest_tremor_frequency_hz > 0.0,
                 "lowest_tremor_frequency_hz must be finite and > 0", lowest_tremor_frequency_hz,
                 "use the lower edge of the tremor band, e.g. 3 Hz");
  require_option(std::isfinite(window_periods) && window_periods > 0.0,
                 "window_periods must be finite and > 0", window_periods,
                 "use the thesis' three periods of the lowest tremor frequency");
  require_option(std::isfinite(gravity_m_s2) && gravity_m_s2 > 0.0,
                 "gravity_m_s2 must be finite and > 0", gravity_m_s2,
                 "use the local gravity, e.g. 9.80665 m/s^2");
  require_option(std::isfinite(min_voluntary_speed_m_s) && min_voluntary_speed_m_s > 0.0,
                 "min_voluntary_speed_m_s must be finite and > 0", min_voluntary_speed_m_s,
                 "use a speed well below the voluntary movement's, e.g. 0.15 m/s");
  require_option(std::isfinite(max_step_deviation_rel) && max_step_deviation_rel > 0.0 &&
                     max_step_deviation_rel < 0.5,
                 "max_step_deviation_rel must be in (0, 0.5)", max_step_deviation_rel,
                 "use e.g. 1e-3 and resample irregular recordings");
}

int TremorSignalOptions::savgol_window(double rate_hz) const {
  validate();
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    throw ConfigError("tremor_signal: the sampling rate must be finite and > 0, got " +
                      number(rate_hz) + ". Fix: pass time stamps in seconds");
  }
  // Thesis 8.4.4: three periods of the lowest tremor frequency (3 Hz → 1 s → 100 samples at
  // 100 Hz), made odd (101) so that the window has a centre sample.
  const double samples = std::round(window_periods * rate_hz / lowest_tremor_frequency_hz);
  if (!(samples < 1e8)) {
    throw ConfigError("tremor_signal: the Savitzky-Golay window of " + number(samples) +
                      " samples is too long. Fix: check the rate and lowest_tremor_frequency_hz");
  }
  int window = static_cast<int>(samples);
  if (window % 2 == 0) ++window;
  return std::max(window, kSavgolPolyorder + 2);
}

// thesis (8.4)-(8.13)
TremorSignal tremor_signal(const Eigen::VectorXd& t_s, const Samples3& acc_s,
                           const Quaternions& q_ns, const TremorSignalOptions& options) {
  options.validate();
  const Eigen::Index n = t_s.size();
  if (n < 2) {
    throw InputError("the cycle has " + std::to_string(n) + " sample(s)", Location{},
                     "pass a whole movement cycle, at least one Savitzky-Golay window long");
  }
  require_rows(acc_s.rows(), n, "acc_s");
  require_rows(q_ns.rows(), n, "q_ns");
  require_finite(acc_s, "the accelerometer samples acc_s",
                 "remove or interpolate non-finite samples before computing the tremor signal",
                 "acc_");
  require_finite(q_ns, "the orientation q_ns",
                 "remove or interpolate non-finite samples before computing the tremor signal");
  require_increasing(t_s, "the cycle's time stamps t_s", "pass strictly increasing time stamps");
  const double dt_s = regular_period(t_s, options.max_step_deviation_rel);

  TremorSignal out;
  out.t_s = t_s;
  out.savgol_window = options.savgol_window(1.0 / dt_s);
  if (n < out.savgol_window) {
    // Both voluntary filters need it: the SG window itself, and the Butterworth's settling
    // (its slowest pole decays in about one window) at the cycle's ends.
    throw InputError(
        "recording shorter than the SG window: the cycle lasts " + number(t_s(n - 1) - t_s(0)) +
            " s (" + std::to_string(n) + " samples), the method needs at least " +
            number(static_cast<double>(out.savgol_window) * dt_s) + " s (" +
            std::to_string(out.savgol_window) + " samples: " + number(options.window_periods) +
            " periods of the lowest tremor "
            "frequency, " +
            number(options.lowest_tremor_frequency_hz) + " Hz)",
        Location{},
        "give a cycle that covers the whole lift to the ear and back "
        "(TremorOptions::cycle_ranges), with the phone at rest at both ends");
  }

  // (8.4): R̂ᵀ of the thesis (R^{SG} = navigation → sensor) transposed is R(q_ns) here.
  const Eigen::Vector3d g_up(0.0, 0.0, options.gravity_m_s2);
  Samples3 acc_nav(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector4d wxyz = q_ns.row(k).transpose();
    const double norm = wxyz.norm();
    if (!(norm > 1e-9)) {
      Location where;
      where.sample = k;
      throw InputError("q_ns has a zero quaternion at sample " + std::to_string(k), where,
                       "pass unit quaternions [w x y z]");
    }
    const Eigen::Quaterniond q = from_wxyz<double>(wxyz / norm);
    acc_nav.row(k) =
        (rotate<double>(q, Eigen::Vector3d(acc_s.row(k).transpose())) - g_up).transpose();
  }
  out.acc_n = signal::detrend_columns(acc_nav, signal::DetrendType::kLinear);

  // (8.5)-(8.6), v̂(1) = p̂(1) = 0.
  out.p_hat = signal::double_integrate(out.acc_n, dt_s).position;

  if (options.voluntary_filter == VoluntaryFilter::kSavitzkyGolay) {
    // Thesis 8.4.4: the voluntary movement is the cubic Savitzky-Golay smooth of p̂.
    signal::SavgolOptions sg;
    sg.window_length = out.savgol_window;
    sg.polyorder = kSavgolPolyorder;
    sg.delta_s = dt_s;
    sg.mode = signal::SavgolMode::kInterp;
    out.p_v = signal::SavitzkyGolay(sg).apply_columns(out.p_hat);
  } else {
    // Zero-phase: p_v is not delayed against p̂, as with the symmetric SG window.
    out.p_v = signal::sosfiltfilt(
        signal::butterworth(options.butterworth_order, options.voluntary_cutoff_hz, 1.0 / dt_s),
        out.p_hat);
  }
  out.v_v = signal::central_difference(out.p_v, dt_s);  // numpy.gradient, as in (8.8)

  // (8.7): the thesis' sign, voluntary minus estimated.
  out.p_t3d = out.p_v - out.p_hat;

  // (8.8)-(8.13). R2d(k) = R2d(k−1) Ralign(q(k)) is accumulated as a quaternion r2d with
  // R(r2d) = R2d. q(k) = shortest_arc(n(k−1), n(k)) = normalize([1 + n(k−1)·n(k), n(k−1)×n(k)])
  // (the corrected (8.10)-(8.11)) has R(q(k)) n(k−1) = n(k); (8.13) is the transpose of (3.4), so
  // Ralign(q(k)) = R(q(k))ᵀ = R(q(k)*) takes n(k) to n(k−1). By induction R2d(k) n(k) = n(0) =
  // e_z: each projected plane lands on the horizontal plane.
  out.normals.resize(n, 3);
  out.p_t2d.resize(n, 2);
  out.amplitude_m.resize(n);
  Eigen::Vector3d normal_prev = Eigen::Vector3d::UnitZ();  // n(0), corrected (8.12)
  Eigen::Quaterniond r2d = Eigen::Quaterniond::Identity();
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Vector3d v = out.v_v.row(k).transpose();
    const double speed = v.norm();
    Eigen::Vector3d normal = normal_prev;  // phone momentarily still: keep the previous plane
    if (speed >= options.min_voluntary_speed_m_s) {
      normal = v / speed;  // (8.12)
      // A plane has two unit normals. Where the movement reverses (at the ear) v_v turns by
      // ~180° within a sample; the normal on the side of the previous one keeps the same plane
      // and lets the 2-D frame turn continuously instead of spinning by 180° in one step.
      if (normal.dot(normal_prev) < 0.0) normal = -normal;
    } else {
      ++out.held_normals;
    }
    out.normals.row(k) = normal.transpose();

    // (8.8) with v_v/|v_v|² = n/|v_v|: remove the component along the normal.
    const Eigen::Vector3d p = out.p_t3d.row(k).transpose();
    const Eigen::Vector3d projected = p - p.dot(normal) * normal;

    const Eigen::Quaterniond align = shortest_arc<double>(normal_prev, normal);  // (8.10)-(8.11)
    r2d = normalize(quat_mul(r2d, conjugate(align)));                            // (8.9)
    const Eigen::Vector3d planar = rotate<double>(r2d, projected);
    out.p_t2d.row(k) = planar.head<2>().transpose();
    // planar(2) is rounding (~1e-16 |p|); dropping it changes the norm only at second order,
    // so |p_t2d| equals |projected| to rounding.
    out.amplitude_m(k) = out.p_t2d.row(k).norm();
    normal_prev = normal;
  }
  if (out.held_normals == n) {
    out.warnings.push_back("the voluntary speed never reaches " +
                           number(options.min_voluntary_speed_m_s) +
                           " m/s: the plane perpendicular to the movement (8.8) is undefined, and "
                           "the horizontal plane (n = e_z) was used throughout");
  }
  return out;
}

}  // namespace mova::tremor
