#pragma once
/// @file
/// @brief The hand that performs a task: the simulator's phone task (sim) and the cycles the
///        tremor analysis assigns (tremor) share this one type.

#include <string>

#include "mova/core/enum_names.hpp"

namespace mova {

/// @brief Which hand held the phone. kUnknown: not assigned (the tremor analysis' pooled
///        summary, cycles without an order); the simulator accepts only kRight and kLeft.
enum class Hand { kUnknown, kRight, kLeft };

/// @brief "right" / "left" / "unknown"; "r" and "l" are accepted when parsing.
inline constexpr EnumNames<Hand, 5> kHandNames{"hand",
                                               {{{Hand::kRight, "right"},
                                                 {Hand::kLeft, "left"},
                                                 {Hand::kUnknown, "unknown"},
                                                 {Hand::kRight, "r"},
                                                 {Hand::kLeft, "l"}}}};
[[nodiscard]] constexpr const auto& enum_names(Hand) { return kHandNames; }
[[nodiscard]] inline std::string to_string(Hand hand) { return std::string(enum_name(hand)); }

}  // namespace mova
