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

}  // namespace detail
}  // namespace eacik
