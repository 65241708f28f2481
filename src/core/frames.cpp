#include "mova/core/frames.hpp"

#include <string>

#include "mova/core/error.hpp"

namespace mova {

NavFrame parse_nav_frame(std::string_view name) {
  for (const NavFrame frame : {NavFrame::kEnu, NavFrame::kNwu, NavFrame::kNed}) {
    if (name == to_string(frame)) return frame;
  }
  throw ConfigError("unknown navigation frame '" + std::string(name) +
                    "'. Fix: use enu, nwu or ned");
}

}  // namespace mova
