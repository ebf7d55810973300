// Message helpers for the compiled parts (internal, not installed).
#pragma once

#include <string>

#include "eacik/errors.hpp"

namespace eacik {
namespace detail {

/// 'name', for messages that name the culprit.
inline std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

/// A number with every digit it needs to tell it apart from its neighbours (detail::round_trip).
inline std::string number(double v) {
  return round_trip(v);
}

}  // namespace detail
}  // namespace eacik
