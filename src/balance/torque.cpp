#include "mova/balance/torque.hpp"

#include <cmath>
#include <string>

#include "mova/balance/segment_imu.hpp"
#include "mova/core/error.hpp"
#include "mova/core/format.hpp"
#include "mova/io/timing.hpp"
#include "mova/orientation/estimate.hpp"

namespace mova::balance {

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
    throw InputError("the time stamps are not regular (steps " + format_number(timing.min_dt_s, 9) +
                         " to " + format_number(timing.max_dt_s, 9) +
                         " s): the discrete model (7.13) needs one sample period",
                     where, "resample first (io::resample)");
  }
  const double Ts = timing.median_dt_s;
  const double rate = 1.0 / Ts;

  BalanceTorqueResult out;
  out.sample_time_s = Ts;
  const orientation::OrientationOptions ekf =
      segment_orientation_options(rate, options.acc_noise_variance_m2_s4,
                                  options.gyr_noise_variance_rad2_s2, options.body.gravity_m_s2);
  const SegmentAngles legs = estimate_segment_angles(rec, 0, ekf);
  const SegmentAngles trunk = estimate_segment_angles(rec, 1, ekf);
  out.states.resize(rec.size(), 4);
  out.states << legs.phi_rad, trunk.phi_rad, legs.dphi_rad_s, trunk.dphi_rad_s;

  const biomech::DoublePendulum plant(options.body);
  out.model = control::zero_order_hold(plant.linearise(), Ts);
  Eigen::MatrixXd d(rec.size(), 2);
  d << d1->values, d2->values;
  out.estimate = sysid::estimate_torque(out.model, out.states, d, options.solver);
  return out;
}

}  // namespace mova::balance
