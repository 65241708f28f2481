#include "mova/core/format.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace mova {

void append_number(std::string& out, double value) {
  if (std::isnan(value)) {  // to_chars and printf write "-nan" for some NaNs
    out += "nan";
    return;
  }
  std::array<char, 32> text{};
  const auto end = std::to_chars(text.data(), text.data() + text.size(), value).ptr;
  out.append(text.data(), end);
}

std::string format_number(double value) {
  std::string text;
  append_number(text, value);
  return text;
}

std::string format_number(double value, int significant_digits) {
  if (std::isnan(value)) return "nan";
  std::array<char, 40> text{};
  std::snprintf(text.data(), text.size(), "%.*g", std::clamp(significant_digits, 1, 17), value);
  return text.data();
}

}  // namespace mova
