// Message helpers for the compiled parts (internal, not installed).
#pragma once

#include <sstream>
#include <string>

namespace eacik {
namespace detail {

/// 'name', for messages that name the culprit.
inline std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

/// A number with enough digits to tell values apart in a message.
inline std::string number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

}  // namespace detail
}  // namespace eacik
