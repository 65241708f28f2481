#include "mova/balance/segment_imu.hpp"

#include <cmath>

#include "mova/core/rotation.hpp"
#include "mova/orientation/estimate.hpp"

namespace mova::balance {
namespace {

// Unit vectors of a segment at angle φ in NWU: along the segment (sensor z) and forward of it
// (sensor x). q_ns is the rotation by φ about y, R_y(φ).
Eigen::Vector3d along(double phi) { return {std::sin(phi), 0.0, std::cos(phi)}; }
Eigen::Vector3d forward(double phi) { return {std::cos(phi), 0.0, -std::sin(phi)}; }

}  // namespace

Eigen::Vector3d joint_acceleration(double phi, double dphi, double ddphi, double length_m,
                                   const Eigen::Vector3d& lower_joint_acc_n) {
  // d²/dt² of l·along(φ) = l (φ̈ forward(φ) − φ̇² along(φ)).
  return lower_joint_acc_n + length_m * (ddphi * forward(phi) - dphi * dphi * along(phi));
}

Eigen::Matrix<double, 3, 2> segment_imu_signals(double phi, double dphi, double ddphi,
                                                const ImuMount& mount,
                                                const Eigen::Vector3d& joint_acc_n,
                                                double gravity_m_s2) {
  // p = a·along(φ) + n·forward(φ); d(along)/dφ = forward, d(forward)/dφ = −along.
  const Eigen::Vector3d acc_n = joint_acc_n +
                                mount.along_m * (ddphi * forward(phi) - dphi * dphi * along(phi)) +
                                mount.normal_m * (-ddphi * along(phi) - dphi * dphi * forward(phi));
  // Specific force y_a = R(q_ns)ᵀ (a_n + g_up) (thesis (3.6)), R = R_y(φ).
  const Eigen::Vector3d f_n = acc_n + Eigen::Vector3d(0.0, 0.0, gravity_m_s2);
  Eigen::Matrix<double, 3, 2> out;
  out.col(0) << f_n.dot(forward(phi)), f_n(1), f_n.dot(along(phi));
  out.col(1) << 0.0, dphi, 0.0;
  return out;
}

orientation::OrientationOptions segment_orientation_options(double rate_hz, double acc_variance,
                                                            double gyr_variance,
                                                            double gravity_m_s2) {
  orientation::OrientationOptions o;
  o.frame = NavFrame::kNwu;
  o.gravity_m_s2 = gravity_m_s2;
  o.magnetometer = orientation::MagnetometerUse::kNone;
  o.rest_detection = false;
  o.estimate_bias = false;
  o.smooth = true;
  // A per-sample variance σ² at rate fs is a white density σ/√fs.
  o.acc_noise_density_m_s2_sqrt_hz = std::sqrt(acc_variance / rate_hz);
  o.gyr_noise_density_rad_s_sqrt_hz = std::sqrt(gyr_variance / rate_hz);
  return o;
}

SegmentAngles estimate_segment_angles(const Recording& rec, std::size_t imu_index,
                                      const orientation::OrientationOptions& options) {
  const orientation::OrientationResult orientation =
      orientation::estimate_orientation(rec, options, imu_index);
  const Eigen::Index n = rec.size();
  SegmentAngles out{Eigen::VectorXd(n), rec.imu(imu_index).gyr.col(1)};
  for (Eigen::Index k = 0; k < n; ++k) {
    const Eigen::Matrix3d R =
        rotation_matrix(from_wxyz<double>(orientation.q_ns.row(k).transpose()));
    // The segment axis (sensor z) against up, measured in the plane normal to the joint axis
    // (sensor y): the heading of a 6D filter drops out.
    const Eigen::Vector3d axis = R.col(2), joint = R.col(1);
    const Eigen::Vector3d up(0.0, 0.0, 1.0);
    const Eigen::Vector3d ahead = joint.cross(up);
    out.phi_rad(k) = std::atan2(axis.dot(ahead), axis.dot(up));
  }
  return out;
}

}  // namespace mova::balance
