// Exceptions thrown while building models, topologies and solvers (never in the control loop),
// and the format of the numbers in their messages.
#pragma once

#include <cmath>
#include <cstdlib>
#include <locale>
#include <sstream>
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

namespace detail {

/// v for a message: 10 significant digits, or as many more (at most 17) as it takes to read back
/// as v, with a point whatever the locale. Values a rounding apart print apart
/// ("1.0000000000000002" against "1"), and 0.1 still prints as 0.1, 150 as 150.
inline std::string round_trip(double v) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  for (int digits = 10; digits <= 17; ++digits) {
    os.str("");
    os.precision(digits);
    os << v;
    // strtod follows the C locale's decimal point: where that is not '.', the loop ends at 17
    // digits, which always read back.
    if (!std::isfinite(v) || std::strtod(os.str().c_str(), nullptr) == v) break;
  }
  return os.str();
}

}  // namespace detail
}  // namespace eacik
