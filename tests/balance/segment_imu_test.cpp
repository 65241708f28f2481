// The IMU on a pendulum segment against what does not depend on its code: the mounting point's
// position differentiated twice numerically.
#include "mova/balance/segment_imu.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mova::balance {
namespace {

TEST(SegmentImu, SpecificForceIsTheSecondDerivativeOfTheMountPosition) {
  // φ1(t), φ2(t) sinusoids; the trunk IMU's position differentiated twice numerically.
  const double l1 = 0.88, g = 9.81;
  const ImuMount mount{0.3, 0.12};
  const auto phi = [](double t) {
    return Eigen::Vector2d(0.1 * std::sin(2 * t), -0.2 * std::sin(3 * t + 1));
  };
  const auto position = [&](double t) {
    const Eigen::Vector2d q = phi(t);
    return Eigen::Vector3d(
        l1 * std::sin(q(0)) + mount.along_m * std::sin(q(1)) + mount.normal_m * std::cos(q(1)), 0.0,
        l1 * std::cos(q(0)) + mount.along_m * std::cos(q(1)) - mount.normal_m * std::sin(q(1)));
  };
  const double t = 0.7, h = 1e-4;
  const Eigen::Vector3d acc_n = (position(t + h) - 2 * position(t) + position(t - h)) / (h * h);
  const Eigen::Vector2d q = phi(t), dq = (phi(t + h) - phi(t - h)) / (2 * h),
                        ddq = (phi(t + h) - 2 * phi(t) + phi(t - h)) / (h * h);
  const Eigen::Vector3d hip = joint_acceleration(q(0), dq(0), ddq(0), l1, Eigen::Vector3d::Zero());
  const Eigen::Matrix<double, 3, 2> imu = segment_imu_signals(q(1), dq(1), ddq(1), mount, hip, g);
  // Expected: R_y(φ2)ᵀ (a + g up).
  const Eigen::Vector3d f = acc_n + Eigen::Vector3d(0, 0, g);
  const double c = std::cos(q(1)), s = std::sin(q(1));
  const Eigen::Vector3d expected(c * f(0) - s * f(2), f(1), s * f(0) + c * f(2));
  EXPECT_LT((imu.col(0) - expected).norm(), 1e-5);
  EXPECT_NEAR(imu(1, 1), dq(1), 1e-12);
}

}  // namespace
}  // namespace mova::balance
