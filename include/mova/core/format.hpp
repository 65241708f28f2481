#pragma once
/// @file
/// @brief The one number-to-text conversion for messages, notes and reports.

#include <string>

namespace mova {

/// @brief The shortest text that reads back as the same double: "0.1", "1e-07", "300",
///        "8000.000000000001", "inf", "-inf", "nan". For values the user gave (an option, a
///        file's cell), so that the message shows exactly what was passed, and no noise digits
///        (0.1 is not "0.10000000000000001", 1e-7 is not "0.000000").
[[nodiscard]] std::string format_number(double value);

/// @brief Appends format_number(value) to `out` without a temporary string (the CSV writer's
///        cells).
void append_number(std::string& out, double value);

/// @brief `significant_digits` (1 to 17) significant digits, printf %g style: "8000", "0.1",
///        "1e-07", "0.0100000015", "nan". For computed values whose last digits are rounding
///        noise (8000.000000000001 GB is "8000" with 6), and where a message deliberately
///        shows N digits (9 tell apart two time stamps 1 ns apart at 10 s).
[[nodiscard]] std::string format_number(double value, int significant_digits);

}  // namespace mova
