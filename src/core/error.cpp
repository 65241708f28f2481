#include "mova/core/error.hpp"

#include <sstream>

namespace mova {

std::string Location::to_string() const {
  std::ostringstream out;
  out << file;
  if (line) out << (file.empty() ? "line " : ":") << *line;
  if (column) out << ":" << *column;
  std::string extra;
  if (!column_name.empty()) extra += "column '" + column_name + "'";
  if (sample)
    extra += (extra.empty() ? "" : ", ") + std::string("sample ") + std::to_string(*sample);
  if (!extra.empty()) out << (out.tellp() > 0 ? " " : "") << "(" << extra << ")";
  return out.str();
}

namespace {
std::string format_input_error(const std::string& what, const Location& where,
                               const std::string& fix) {
  std::string message = where.to_string();
  message += message.empty() ? what : ": " + what;
  if (!fix.empty()) message += ". Fix: " + fix;
  return message;
}
}  // namespace

InputError::InputError(const std::string& what, Location where, std::string fix)
    : Error(format_input_error(what, where, fix)), where_(std::move(where)), fix_(std::move(fix)) {}

namespace detail {
void ensure_failed(const char* condition, const std::string& message, const char* file, int line) {
  // Report the path inside the source tree only, not where it was built.
  std::string path = file;
  for (const char* root : {"/src/", "/include/"}) {
    if (const auto pos = path.rfind(root); pos != std::string::npos) {
      path = path.substr(pos + 1);
      break;
    }
  }
  throw InternalError(std::string("internal error (a bug in mova, please report it): ") + message +
                      " [" + condition + " failed at " + path + ":" + std::to_string(line) + "]");
}
}  // namespace detail

}  // namespace mova
