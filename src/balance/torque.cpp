#include "mova/sysid/balance_torque.hpp"

#include <cmath>
#include <string>

#include "mova/biomech/segment_imu.hpp"
#include "mova/core/error.hpp"
#include "mova/io/timing.hpp"
#include "mova/orientation/estimate.hpp"

namespace mova::sysid {

BalanceTorqueResult estimate_balance_torque(const Recording& rec,
                                            const BalanceTorqueOptions& options) {
  const std::string& file = rec.provenance.source;
  if (rec.imus.size() < 2 || !rec.imus[0].has_gyr() || !rec.imus[1].has_gyr() ||
      !rec.imus[0].has_acc() || !rec.imus[1].has_acc()) {
    Location where;
    where.file = file;
    throw InputError(
        "torque estimation needs two IMUs (acc1_*, gyr1_* on the legs and acc2_*, "
        "gyr2_* on the trunk); the recording has " +
            std::to_string(rec.imus.size()),
        where, "record one IMU per segment (as sim::simulate_balance does)");
  }
  const ExtraColumn* d1 = rec.find_extra("d1_Nm");
  const ExtraColumn* d2 = rec.find_extra("d2_Nm");
  if (d1 == nullptr || d2 == nullptr) {
    Location where;
    where.file = file;
    where.column_name = d1 == nullptr ? "d1_Nm" : "d2_Nm";
    throw InputError("the recording has no column " + where.column_name +
                         ": T = u - d (7.15) needs the known external disturbance",
                     where, "add the applied disturbance torques as d1_Nm, d2_Nm (zeros if none)");
  }
  const io::TimingReport timing = io::analyse_timing(rec);
  if (!timing.regular || !timing.gaps.empty()) {
    Location where;
    where.file = file;
    throw InputError("the time stamps are not regular (steps " + std::to_string(timing.min_dt_s) +
                         " to " + std::to_string(timing.max_dt_s) +
                         " s): the discrete model (7.13) needs one sample period",
                     where, "resample first (io::resample)");
  }
  const double Ts = timing.median_dt_s;
  const double rate = 1.0 / Ts;

  BalanceTorqueResult out;
  out.sample_time_s = Ts;
  const OrientationOptions ekf = biomech::segment_orientation_options(
      rate, options.acc_noise_variance_m2_s4, options.gyr_noise_variance_rad2_s2,
      options.body.gravity_m_s2);
  const biomech::SegmentAngles legs = biomech::estimate_segment_angles(rec, 0, ekf);
  const biomech::SegmentAngles trunk = biomech::estimate_segment_angles(rec, 1, ekf);
  out.states.resize(rec.size(), 4);
  out.states << legs.phi_rad, trunk.phi_rad, legs.dphi_rad_s, trunk.dphi_rad_s;

  const biomech::DoublePendulum plant(options.body);
  out.model = control::zero_order_hold(plant.linearise(), Ts);
  Eigen::MatrixXd d(rec.size(), 2);
  d << d1->values, d2->values;
  out.estimate = estimate_torque(out.model, out.states, d, options.solver);
  return out;
}

Eigen::MatrixXd estimate_servo_states(const Recording& rec, double initial_angle_rad) {
  const double rate_hz = rec.nominal_rate_hz;
  const OrientationResult q =
      estimate_orientation(rec, biomech::segment_orientation_options(rate_hz));
  const Eigen::Index n = rec.size();
  Eigen::MatrixXd states(n, 2);
  double previous = 0.0, turns = 0.0;
  for (Eigen::Index t = 0; t < n; ++t) {
    const double w = q.q_ns(t, 0), x = q.q_ns(t, 1), y = q.q_ns(t, 2), z = q.q_ns(t, 3);
    const double heading = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
    if (t > 0 && heading - previous > M_PI) turns -= 2 * M_PI;
    if (t > 0 && heading - previous < -M_PI) turns += 2 * M_PI;
    previous = heading;
    states(t, 0) = heading + turns;
    states(t, 1) = rec.imus[0].gyr(t, 2);
  }
  states.col(0).array() += initial_angle_rad - states(0, 0);
  return states;
}

}  // namespace mova::sysid
