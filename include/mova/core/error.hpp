#pragma once
/// @file
/// @brief The three error channels of mova (docs/conventions.md, Three error channels).
///
/// - Bad configuration or bad input: an exception derived from mova::Error whose message says
///   what is wrong, where (file, line, column, sample index) and how to fix it.
/// - Programmer errors (a broken invariant inside mova): MOVA_ENSURE, which throws
///   mova::InternalError (a std::logic_error, deliberately not a mova::Error).
/// - Algorithm outcomes (did not converge, too little excitation): fields of the result struct.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace mova {

/// @brief Base of every error caused by the caller's input or configuration.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// @brief Where in an input a problem was found. Every field is optional.
struct Location {
  std::string file;                    ///< path of the file as given by the user
  std::optional<std::int64_t> line;    ///< 1-based line number in the file
  std::optional<std::int64_t> column;  ///< 1-based column number (field index)
  std::string column_name;             ///< header name of the column, if known
  std::optional<std::int64_t> sample;  ///< 0-based sample index in the recording

  /// @brief "file:line:column (column 'name', sample k)", leaving out what is unknown.
  [[nodiscard]] std::string to_string() const;
};

/// @brief Bad input data: malformed file, missing column, non-finite value, bad time stamps...
class InputError : public Error {
 public:
  /// @param what what is wrong, e.g. "non-numeric value 'abc'"
  /// @param where where it was found
  /// @param fix what the user can do about it
  InputError(const std::string& what, Location where, std::string fix);
  [[nodiscard]] const Location& where() const noexcept { return where_; }
  [[nodiscard]] const std::string& fix() const noexcept { return fix_; }

 private:
  Location where_;
  std::string fix_;
};

/// @brief Bad options: a parameter outside its valid range, contradictory settings.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// @brief A broken internal invariant: a bug in mova, never the user's fault.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] void ensure_failed(const char* condition, const std::string& message, const char* file,
                                int line);
}  // namespace detail

}  // namespace mova

/// @brief Check an internal invariant; throws mova::InternalError naming the condition.
#define MOVA_ENSURE(condition, message)                                         \
  do {                                                                          \
    if (!(condition)) {                                                         \
      ::mova::detail::ensure_failed(#condition, (message), __FILE__, __LINE__); \
    }                                                                           \
  } while (false)
