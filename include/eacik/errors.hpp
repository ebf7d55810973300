// Exceptions thrown while building models, topologies and solvers (never in the control loop),
// and the format of the numbers in their messages.
#pragma once

#include <cmath>
#include <cstdlib>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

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

/// A stream for a message's rounded figures: `precision` significant digits, and a point
/// whatever the global locale (as round_trip()).
inline std::ostringstream message_stream(int precision) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os.precision(precision);
  return os;
}

/// s read as a T, rounded once (strtof for float: through double it could round twice).
template <typename T>
T read_as(const std::string& s) {
  if constexpr (std::is_same_v<T, float>) {
    return std::strtof(s.c_str(), nullptr);
  } else if constexpr (std::is_same_v<T, double>) {
    return std::strtod(s.c_str(), nullptr);
  } else {
    return T(std::strtold(s.c_str(), nullptr));
  }
}

/// v for a message: the significant digits T always keeps (15 for double, 6 for float), or as
/// many more (up to max_digits10) as it takes to read back as the same T, with a point whatever
/// the locale. Values a rounding apart print apart ("1.0000000000000002" against "1"), and 0.1
/// still prints as 0.1, 150 as 150 (the trailing zeros are dropped).
template <typename T = double>
std::string round_trip(T v) {
  static_assert(std::is_floating_point_v<T>, "round_trip: a floating-point value");
  std::ostringstream os = message_stream(std::numeric_limits<T>::digits10);
  for (int digits = std::numeric_limits<T>::digits10;
       digits <= std::numeric_limits<T>::max_digits10; ++digits) {
    os.str("");
    os.precision(digits);
    os << v;
    // strto* follow the C locale's decimal point: where that is not '.', the loop ends at
    // max_digits10, which always reads back.
    if (!std::isfinite(v) || read_as<T>(os.str()) == v) break;
  }
  return os.str();
}

/// Throws ParameterError "SolverParams::<name> = <value>: <why>".
[[noreturn]] inline void fail_parameter(const std::string& name, double value,
                                        const std::string& why) {
  throw ParameterError("SolverParams::" + name + " = " + round_trip(value) + ": " + why);
}

/// A parameter's value must be finite (and non-zero when it is) in the solver's Scalar.
template <typename Scalar>
void require_representable(const char* name, double v) {
  if constexpr (!std::is_same_v<Scalar, double>) {
    if (!std::isfinite(double(Scalar(v))) || (v != 0.0 && Scalar(v) == Scalar(0))) {
      fail_parameter(name, v, "is out of the range of the solver's scalar type");
    }
  }
}

/// v > 0 and finite, representable in Scalar.
template <typename Scalar>
void require_positive(const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) fail_parameter(name, v, "must be positive and finite");
  require_representable<Scalar>(name, v);
}

/// v >= 0 and finite, representable in Scalar.
template <typename Scalar>
void require_non_negative(const char* name, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) fail_parameter(name, v, "must be non-negative and finite");
  require_representable<Scalar>(name, v);
}

/// A threshold that may be +inf, for "never": v >= 0.
template <typename Scalar>
void require_threshold(const char* name, double v) {
  if (!(v >= 0.0)) fail_parameter(name, v, "must be non-negative (inf: never)");
  if (std::isfinite(v)) require_representable<Scalar>(name, v);
}

/// A positive limit that may be +inf, for "none".
template <typename Scalar>
void require_limit(const char* name, double v) {
  if (!(v > 0.0)) fail_parameter(name, v, "must be positive");
  if (std::isfinite(v)) require_representable<Scalar>(name, v);
}

/// An enum field holds one of its `count` enumerators (0 ... count - 1).
template <typename Enum>
void require_enum(const char* name, Enum e, int count, const char* type) {
  const int v = static_cast<int>(e);
  if (v < 0 || v >= count) fail_parameter(name, double(v), std::string("is not a ") + type);
}

}  // namespace detail
}  // namespace eacik
