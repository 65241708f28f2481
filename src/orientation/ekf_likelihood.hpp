#pragma once
// The innovations of OrientationEkf's last update and their covariances: what the likelihood of
// Paper I's maximum-likelihood calibration sums, ½ Σ (eᵀS⁻¹e + log det S) (thesis (5.8)). The
// calibration's internals, not the orientation API: this header is not installed.

#include "mova/orientation/ekf.hpp"

namespace mova::orientation {

namespace ekf_detail {

struct LikelihoodAccess {
  template <typename T>
  static const auto& innovations(const OrientationEkf<T>& ekf) {
    return ekf.innovations_;
  }
};

}  // namespace ekf_detail

/// The last update's innovations (valid when last().acc_used, last().mag_used):
/// - acc: accelerometer innovation y − ŷ [m/s²] in the navigation frame, R(q̃) y − g_up (an
///   orthogonal change of coordinates: eᵀS⁻¹e and log det S are those of the sensor frame);
///   acc_cov: its covariance S = H P Hᵀ + Σ_a in the same coordinates [m²/s⁴].
/// - mag: magnetometer innovation, [µT] 3 components (kVector) or the heading [rad] in element
///   0 (kHeading); mag_cov: its covariance (3×3, or 1×1 in the top-left corner).
template <typename T>
const auto& last_innovations(const OrientationEkf<T>& ekf) {
  return ekf_detail::LikelihoodAccess::innovations(ekf);
}

}  // namespace mova::orientation
