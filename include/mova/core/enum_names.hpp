#pragma once
/// @file
/// @brief One name table per public enum, giving both its printed name and its parser
///        (docs/conventions.md, Names of enum values).
///
/// An enum `E` declares, in its own namespace, its table and the function that returns it
/// (found by argument-dependent lookup), then its `to_string`:
///
///     inline constexpr EnumNames<NavFrame, 3> kNavFrameNames{
///         "navigation frame", {{{NavFrame::kEnu, "enu"}, {NavFrame::kNwu, "nwu"}, ...}}};
///     constexpr const auto& enum_names(NavFrame) { return kNavFrameNames; }
///     inline std::string to_string(NavFrame v) { return std::string(enum_name(v)); }
///
/// The first entry of a value is its printed name; further entries with the same value are
/// accepted spellings (aliases) that are never printed. The CLI, the Python binding, the JSON
/// files and the library's own messages all use these tables, so the names cannot drift apart.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "mova/core/error.hpp"

namespace mova {

/// @brief One (value, name) pair of an enum's name table.
template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

/// @brief The name table of enum E: what its values are called in messages (`noun`, e.g.
///        "navigation frame") and every accepted name, printed names first per value.
template <typename E, std::size_t N>
struct EnumNames {
  std::string_view noun;
  std::array<EnumName<E>, N> entries;
};

/// @brief An enum with a name table: `enum_names(E{})` is found by argument-dependent lookup.
template <typename E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  enum_names(e).noun;
  enum_names(e).entries;
};

/// @brief The printed name of `value` (its first entry in the table); "unknown" for a value
///        outside the enum (a cast integer).
template <NamedEnum E>
[[nodiscard]] constexpr std::string_view enum_name(E value) {
  for (const auto& entry : enum_names(value).entries) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

/// @brief The value named `name` (printed name or alias, exact spelling), or nothing.
template <NamedEnum E>
[[nodiscard]] constexpr std::optional<E> find_enum(std::string_view name) {
  for (const auto& entry : enum_names(E{}).entries) {
    if (entry.name == name) return entry.value;
  }
  return std::nullopt;
}

/// @brief The printed names of E's values in table order, without aliases (e.g. for a CLI
///        option's list of choices).
template <NamedEnum E>
[[nodiscard]] std::vector<std::string> enum_printed_names() {
  std::vector<std::string> names;
  const auto& entries = enum_names(E{}).entries;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    bool first_of_value = true;
    for (std::size_t j = 0; j < i; ++j) first_of_value &= entries[j].value != entries[i].value;
    if (first_of_value) names.emplace_back(entries[i].name);
  }
  return names;
}

/// @brief The printed names as a phrase for messages: "enu, nwu or ned".
template <NamedEnum E>
[[nodiscard]] std::string enum_name_choices() {
  const std::vector<std::string> names = enum_printed_names<E>();
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

/// @brief The value named `name` (printed name or alias).
/// @throws ConfigError "unknown <noun> '<name>'. Fix: use <the printed names>" for any other
///         name.
template <NamedEnum E>
[[nodiscard]] E parse_enum(std::string_view name) {
  if (const std::optional<E> value = find_enum<E>(name)) return *value;
  throw ConfigError("unknown " + std::string(enum_names(E{}).noun) + " '" + std::string(name) +
                    "'. Fix: use " + enum_name_choices<E>());
}

}  // namespace mova
