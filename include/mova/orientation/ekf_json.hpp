#pragma once
/// @file
/// @brief The streaming EKF's state between samples (OrientationEkf<double>::State) as JSON, to
///        checkpoint a filter and continue it elsewhere (the Python module pickles it this way).
///
/// Every member is written, numbers as doubles, so that ekf_state_from_json(to_json(s)) == s
/// exactly and a filter continued from it runs bit for bit as one that never stopped.

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "mova/orientation/ekf.hpp"

namespace mova::orientation {

/// @brief {"version": 1, "q_ns": [w, x, y, z], "gyr_bias": [3] [rad/s], "covariance": 6 rows of 6,
///        "mag_reference": {"field_n", "norm_uT", "dip_rad"}, and the filters' memories under
///        State's member names ("q_is", "acc_lp_z1", …, "mag_candidate_s").
[[nodiscard]] nlohmann::json to_json(const OrientationEkf<double>::State& state);

/// @brief The state that to_json wrote.
/// @param source where the JSON came from (a file name), for the error's location; may be empty
/// @throws mova::InputError naming the member that is missing, of the wrong type or size, or
///         of an unknown version. Whether the values are a state a filter can be in is
///         OrientationEkf::set_state's to check.
[[nodiscard]] OrientationEkf<double>::State ekf_state_from_json(const nlohmann::json& json,
                                                                const std::string& source = "");

}  // namespace mova::orientation
