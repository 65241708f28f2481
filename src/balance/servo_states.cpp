#include "mova/balance/servo_states.hpp"

#include <cmath>

#include "mova/balance/segment_imu.hpp"
#include "mova/orientation/estimate.hpp"

namespace mova::balance {

Eigen::MatrixXd estimate_servo_states(const Recording& rec, double initial_angle_rad) {
  const double rate_hz = rec.nominal_rate_hz;
  const orientation::OrientationResult q =
      orientation::estimate_orientation(rec, segment_orientation_options(rate_hz));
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

}  // namespace mova::balance
