// Exceptions thrown while building models, topologies and solvers (never in the control loop).
#pragma once

#include <stdexcept>
#include <string>

namespace eacik {

/// A robot description that cannot be used: malformed URDF, missing links, bad joints or limits.
/// The message names the offending element.
class ModelError : public std::invalid_argument {
 public:
  explicit ModelError(const std::string& what) : std::invalid_argument(what) {}
};

/// A parameter outside its valid range; the message names the field and its value.
class ParameterError : public std::invalid_argument {
 public:
  explicit ParameterError(const std::string& what) : std::invalid_argument(what) {}
};

}  // namespace eacik
