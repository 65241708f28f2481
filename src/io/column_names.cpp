#include "column_names.hpp"

#include <algorithm>
#include <filesystem>
#include <utility>

namespace mova::io::detail {

namespace {

enum class Quantity { kNone, kAcc, kLinearAcc, kGyr, kMag };

// Sensor words as written by apps and loggers, with separators removed ("w_RS_S" → "wrss").
// mova's own prefixes (acc, gyr, gyro, mag) are here too, for names such as "AccX" that
// classify_column does not take (no '_' before the axis).
Quantity quantity_of_word(std::string_view word) {
  static const std::array<std::pair<std::string_view, Quantity>, 20> words{{
      {"acc", Quantity::kAcc},
      {"accel", Quantity::kAcc},
      {"accelerometer", Quantity::kAcc},
      {"acceleration", Quantity::kAcc},
      {"arss", Quantity::kAcc},  // EuRoC/ASL a_RS_S: specific force of S relative to R, in S
      {"linearacceleration", Quantity::kLinearAcc},
      {"linearacc", Quantity::kLinearAcc},
      {"linearaccel", Quantity::kLinearAcc},
      {"gyr", Quantity::kGyr},
      {"gyro", Quantity::kGyr},
      {"gyroscope", Quantity::kGyr},
      {"wrss", Quantity::kGyr},  // EuRoC/ASL w_RS_S: angular rate of S relative to R, in S
      {"rotationrate", Quantity::kGyr},
      {"angularvelocity", Quantity::kGyr},
      {"mag", Quantity::kMag},
      {"magn", Quantity::kMag},
      {"magnetometer", Quantity::kMag},
      {"magneticfield", Quantity::kMag},
      {"magnet", Quantity::kMag},
      {"magfield", Quantity::kMag},
  }};
  for (const auto& [text, quantity] : words) {
    if (text == word) return quantity;
  }
  return Quantity::kNone;
}

bool is_separator(char c) { return c == ' ' || c == '_' || c == '-' || c == '.'; }

std::string without_separators(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (!is_separator(c)) out += c;
  }
  return out;
}

std::string_view trim_spaces(std::string_view text) {
  while (!text.empty() && is_separator(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_separator(text.back())) text.remove_suffix(1);
  return text;
}

// "<base> (<unit>)" or "<base> [<unit>]": the unit text and the base before it.
bool split_unit(std::string_view name, std::string_view& base, std::string_view& unit) {
  if (name.empty() || (name.back() != ')' && name.back() != ']')) return false;
  const char open = name.back() == ')' ? '(' : '[';
  const std::size_t at = name.rfind(open);
  if (at == std::string_view::npos) return false;
  unit = trim_spaces(name.substr(at + 1, name.size() - at - 2));
  base = trim_spaces(name.substr(0, at));
  return true;
}

// mova's unit suffix for a unit as apps write it; the text itself (so that the reader names it
// in its "unknown unit" error) when it is none of these.
std::string suffix_of_unit(std::string_view unit, Quantity quantity) {
  std::string compact;  // "rad s^-1" → "rads^-1", "m*s^-2" → "ms^-2"
  for (const char c : unit) {
    if (c != ' ' && c != '*') compact += c;
  }
  auto any_of = [&](std::initializer_list<std::string_view> list) {
    return std::find(list.begin(), list.end(), compact) != list.end();
  };
  if (quantity == Quantity::kAcc || quantity == Quantity::kLinearAcc) {
    if (any_of({"m/s^2", "m/s²", "m/s2", "ms^-2", "ms^2", "m*s^-2", "ms2", "mps2"})) return "m_s2";
    if (any_of({"g"})) return "g";
    if (any_of({"counts", "lsb", "raw"})) return "counts";
  } else if (quantity == Quantity::kGyr) {
    if (any_of({"rad/s", "rads^-1", "rad*s^-1", "rads", "radps", "radians/s", "radian/s"})) {
      return "rad_s";
    }
    if (any_of({"deg/s", "°/s", "dps", "degs^-1", "degs", "degrees/s", "degree/s"})) {
      return "deg_s";
    }
    if (any_of({"counts", "lsb", "raw"})) return "counts";
  } else if (quantity == Quantity::kMag) {
    if (any_of({"µt", "μt", "ut", "microtesla", "microteslas"})) return "uT";
    if (any_of({"nt", "nanotesla", "nanoteslas"})) return "nT";
    if (any_of({"gauss"})) return "gauss";
    if (any_of({"au", "counts", "lsb", "raw"})) return "au";
  }
  return std::string(unit);
}

// mova's suffixes as loggers append them after the axis ("accel_x_mps2").
constexpr std::array<std::string_view, 12> kTrailingSuffixes{
    "_m_s2",  "_mps2", "_g",  "_counts", "_rad_s", "_radps",
    "_deg_s", "_dps",  "_ut", "_nt",     "_gauss", "_au"};

// "<sensor word><separator?><axis>" → the quantity and axis.
bool split_axis(std::string_view base, Quantity& quantity, char& axis) {
  base = trim_spaces(base);
  if (base.size() < 2) return false;
  axis = base.back();
  if (axis != 'x' && axis != 'y' && axis != 'z') return false;
  quantity = quantity_of_word(without_separators(base.substr(0, base.size() - 1)));
  return quantity != Quantity::kNone;
}

std::string mova_name(Quantity quantity, char axis, const std::string& suffix) {
  const std::string stem = quantity == Quantity::kAcc         ? "acc_"
                           : quantity == Quantity::kLinearAcc ? "linear_acc_"
                           : quantity == Quantity::kGyr       ? "gyr_"
                                                              : "mag_";
  return stem + axis + (suffix.empty() ? "" : "_" + suffix);
}

}  // namespace

std::optional<VendorName> vendor_column_name(std::string_view lower) {
  std::string_view base;
  std::string_view unit;
  const bool has_unit = split_unit(lower, base, unit);
  if (!has_unit) base = trim_spaces(lower);
  auto starts = [&](std::string_view word) { return base.rfind(word, 0) == 0; };
  const std::string layout =
      starts("w_rs_s") || starts("a_rs_s") || base == "#timestamp" ? "EuRoC/ASL"
      : has_unit && lower.back() == ')' &&
              (starts("time") || starts("acceleration ") || starts("linear acceleration ") ||
               starts("gyroscope ") || starts("magnetic field "))
          ? "phyphox"
          : "logger-style";

  // Time: "Time (s)" (phyphox), "#timestamp [ns]" (EuRoC/ASL), "timestamp (ms)".
  if (has_unit) {
    const std::string word = without_separators(base);
    if (word == "time" || word == "#timestamp" || word == "timestamp" || word == "t") {
      if (unit == "s") return VendorName{"t_s", layout, false, false};
      if (unit == "ms") return VendorName{"timestamp_ms", layout, false, false};
      if (unit == "ns") return VendorName{"timestamp_ns", layout, false, false};
      return std::nullopt;
    }
  }

  Quantity quantity = Quantity::kNone;
  char axis = 'x';
  std::string suffix;
  if (has_unit) {
    if (!split_axis(base, quantity, axis)) return std::nullopt;
    suffix = suffix_of_unit(unit, quantity);
  } else if (!split_axis(base, quantity, axis)) {
    // "accel_x_mps2": a mova suffix after the axis.
    bool found = false;
    for (const std::string_view tail : kTrailingSuffixes) {
      if (base.size() > tail.size() && base.substr(base.size() - tail.size()) == tail &&
          split_axis(base.substr(0, base.size() - tail.size()), quantity, axis)) {
        suffix = std::string(tail.substr(1));
        found = true;
        break;
      }
    }
    if (!found) return std::nullopt;
    if (suffix == "ut") suffix = "uT";
    if (suffix == "nt") suffix = "nT";
  }
  VendorName vendor;
  vendor.layout = layout;
  vendor.unit_unknown = suffix.empty();
  vendor.gravity_removed = quantity == Quantity::kLinearAcc;
  // Linear acceleration without a unit is taken in m/s², as phyphox and Android write it.
  if (vendor.gravity_removed && suffix.empty()) suffix = "m_s2";
  vendor.name = mova_name(quantity, axis, suffix);
  return vendor;
}

FileQuantity quantity_of_file(const std::string& source, bool sensor_logger) {
  std::string name = std::filesystem::path(source).filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) {
    return static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  });
  for (const std::string_view ending : {".gz", ".csv", ".txt"}) {
    if (name.size() > ending.size() && name.substr(name.size() - ending.size()) == ending) {
      name.erase(name.size() - ending.size());
    }
  }
  if (sensor_logger) {
    if (name == "totalacceleration") return FileQuantity::kSpecificForce;
    if (name == "accelerometer") return FileQuantity::kLinearAcceleration;
    if (name == "accelerometeruncalibrated") return FileQuantity::kUncalibratedAcceleration;
    if (name == "gravity") return FileQuantity::kGravity;
    if (name == "gyroscope" || name == "gyroscopeuncalibrated") return FileQuantity::kAngularRate;
    if (name == "magnetometer" || name == "magnetometeruncalibrated") {
      return FileQuantity::kMagneticField;
    }
    return FileQuantity::kNone;
  }
  auto has = [&](std::string_view word) { return name.find(word) != std::string::npos; };
  if (has("linear")) return FileQuantity::kLinearAcceleration;
  if (has("gravity")) return FileQuantity::kGravity;
  if (has("gyr")) return FileQuantity::kAngularRate;
  if (has("mag")) return FileQuantity::kMagneticField;
  if (has("acc")) return FileQuantity::kSpecificForce;
  return FileQuantity::kNone;
}

std::string flatten_name(std::string_view lower) {
  std::string out;
  for (const char c : lower) {
    if (c == ')' || c == ']') continue;
    const char mapped = (c == '.' || c == ' ' || c == '(' || c == '[') ? '_' : c;
    if (mapped == '_' && (out.empty() || out.back() == '_')) continue;
    out += mapped;
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

std::optional<DeviceMotionColumns> find_device_motion(const std::vector<std::string>& lower) {
  static constexpr std::array<std::string_view, 4> kUserPrefixes{"user_acc_", "user_acceleration_",
                                                                 "useracceleration_", "useracc_"};
  static constexpr std::array<std::string_view, 1> kGravityPrefixes{"gravity_"};
  DeviceMotionColumns found;
  std::array<std::optional<std::size_t>, 3> user{};
  std::array<std::optional<std::size_t>, 3> gravity{};
  std::array<std::string, 6> units;
  auto match = [](const std::string& name, std::string_view prefix, std::size_t& axis,
                  std::string& unit) {
    if (name.rfind(prefix, 0) != 0 || name.size() <= prefix.size()) return false;
    const char a = name[prefix.size()];
    if (a != 'x' && a != 'y' && a != 'z') return false;
    const std::string rest = name.substr(prefix.size() + 1);
    if (!rest.empty() && rest != "_g" && rest != "_m_s2" && rest != "_mps2") return false;
    axis = static_cast<std::size_t>(a - 'x');
    unit = rest.empty() ? "" : rest.substr(1);
    return true;
  };
  for (std::size_t c = 0; c < lower.size(); ++c) {
    const std::string name = flatten_name(lower[c]);
    std::size_t axis = 0;
    std::string unit;
    for (const std::string_view prefix : kUserPrefixes) {
      if (match(name, prefix, axis, unit) && !user[axis]) {
        user[axis] = c;
        units[axis] = unit;
      }
    }
    for (const std::string_view prefix : kGravityPrefixes) {
      if (match(name, prefix, axis, unit) && !gravity[axis]) {
        gravity[axis] = c;
        units[3 + axis] = unit;
      }
    }
  }
  for (std::size_t a = 0; a < 3; ++a) {
    if (!user[a] || !gravity[a]) return std::nullopt;
    found.user[a] = *user[a];
    found.gravity[a] = *gravity[a];
  }
  if (std::adjacent_find(units.begin(), units.end(), std::not_equal_to<>()) != units.end()) {
    return std::nullopt;  // mixed units: the reader keeps the columns as they are
  }
  found.unit_stated = !units[0].empty();
  found.in_g = units[0].empty() || units[0] == "g";
  return found;
}

}  // namespace mova::io::detail
