#pragma once
/// @file
/// @brief The joint-centre result as JSON, the keys of `mova joint --json` (docs/joint.md),
///        written and read back in one place for every front-end.

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "mova/joint/joint_centre.hpp"

namespace mova::joint {

/// @brief How r_i is defined, as the JSON's "sign_convention" states it.
inline constexpr const char* kSignConvention =
    "r_i points from the joint centre to sensor i's origin, in sensor i's frame "
    "(a_i = a0_i + w x (w x r_i) + wdot x r_i); the joint centre in sensor i's frame is -r_i";

/// @brief Starts that ended at a clearly higher cost than the best (> 1 % above it): they
///        found other minima (thesis 6.5.5).
[[nodiscard]] int other_minima(const JointResult& result);

/// @brief The result as JSON: "method", "r1", "r2", "joint_in_sensor1", "joint_in_sensor2",
///        "unit" ("m"), "sign_convention", "cost", "samples_used", "excitation",
///        "excitation_sensor1", "excitation_sensor2", "condition", "r1_std", "r2_std",
///        "worst_std", "converged", "iterations", "start_costs", "other_minima". Lengths in m.
///        The recording's name, notes and the sample threshold are the front-end's to add.
[[nodiscard]] nlohmann::json to_json(const JointResult& result);

/// @brief The result in `json` (as to_json() writes it; other keys are ignored); `source`
///        names it in errors. well_conditioned is not in the JSON: it is read back as
///        worst_std ≤ JointOptions{}.max_std_m and condition ≤ JointOptions{}.max_condition.
/// @throws mova::InputError naming `source` for a missing field, a wrong type, a vector that
///         is not 3 numbers, an unknown method or a non-finite r1, r2
[[nodiscard]] JointResult joint_result_from_json(const nlohmann::json& json,
                                                 const std::string& source);

}  // namespace mova::joint
