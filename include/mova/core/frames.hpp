#pragma once
/// @file
/// @brief Navigation frames (docs/conventions.md) and the reference vectors that live in
///        them: the "up" specific force at rest and the geomagnetic field.

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <string_view>

#include "mova/core/enum_names.hpp"
#include "mova/core/gravity.hpp"

namespace mova {

/// @brief The navigation (earth-fixed) frame in which q_ns expresses orientation.
enum class NavFrame {
  kEnu,  ///< x east, y north, z up
  kNwu,  ///< x north, y west, z up
  kNed,  ///< x north, y east, z down
};

/// @brief Lower-case names: "enu", "nwu", "ned".
inline constexpr EnumNames<NavFrame, 3> kNavFrameNames{
    "navigation frame",
    {{{NavFrame::kEnu, "enu"}, {NavFrame::kNwu, "nwu"}, {NavFrame::kNed, "ned"}}}};
[[nodiscard]] constexpr const auto& enum_names(NavFrame) { return kNavFrameNames; }
[[nodiscard]] inline std::string to_string(NavFrame frame) { return std::string(enum_name(frame)); }

/// @brief Unit vector pointing up (away from the earth's centre), in the navigation frame.
/// @param frame navigation frame
[[nodiscard]] inline Eigen::Vector3d up_n(NavFrame frame) {
  return frame == NavFrame::kNed ? Eigen::Vector3d(0.0, 0.0, -1.0) : Eigen::Vector3d::UnitZ();
}

/// @brief Unit vector pointing to (magnetic) north, in the navigation frame.
/// @param frame navigation frame
[[nodiscard]] inline Eigen::Vector3d north_n(NavFrame frame) {
  return frame == NavFrame::kEnu ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
}

/// @brief g_up: the specific force an accelerometer at rest measures, +|g| along up, in the
///        navigation frame (the thesis' g^G of (3.6)); [0 0 |g|] in ENU/NWU, [0 0 −|g|] in NED.
/// @param frame navigation frame
/// @param g_m_s2 magnitude of gravity [m/s²], > 0
[[nodiscard]] inline Eigen::Vector3d g_up_n(NavFrame frame, double g_m_s2 = kStandardGravity) {
  return g_m_s2 * up_n(frame);
}

/// @brief Geomagnetic field m_n in the navigation frame, with north taken as magnetic north.
///
/// The field points north and, for a positive dip (northern hemisphere), down:
/// m_n = B (cos(dip) north − sin(dip) up).
/// @param frame navigation frame
/// @param strength_uT field strength |m| [µT], typically 25–65
/// @param dip_deg inclination below the horizontal [deg], in [−90, 90]; ~60–70 in Europe
[[nodiscard]] inline Eigen::Vector3d magnetic_field_n(NavFrame frame, double strength_uT,
                                                      double dip_deg) {
  constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
  const double dip = dip_deg * kDegToRad;
  return strength_uT * (std::cos(dip) * north_n(frame) - std::sin(dip) * up_n(frame));
}

}  // namespace mova
