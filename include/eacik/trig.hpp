// Sine and cosine for the kinematics pass: one libm call per joint was a fifth of a control
// period, and a chain's angles are all known before the walk starts.
#pragma once

#include <cmath>

namespace eacik {
namespace detail {

/// Largest |x| [rad] that sincos() reduces itself; beyond it, and for non-finite x, std::sin and
/// std::cos are used.
constexpr double kSinCosRange = 1e5;

/// sin(x) and cos(x) for |x| <= kSinCosRange: within 2 ulp of the long-double values for
/// |x| <= 100 and 2.5 ulp up to kSinCosRange, as the reduction's rounding grows with k (tests
/// Trig.*). The three-part reduction relies on the evaluation order that IEEE arithmetic keeps:
/// under -ffast-math a compiler may reassociate it (errors of about 1e-14 at |x| = 100). Reduction
/// x = k pi/2 + r with pi/2 split into 33 + 33 + 53 bits, so that k p1 and k p2 are exact for |k| <
/// 2^20; polynomials on |r| <= pi/4. No branches, so that loops over it can be vectorized.
inline void sincos_reduced(double x, double& s, double& c) {
  constexpr double kTwoOverPi = 0.6366197723675814;
  constexpr double kP1 = 1.5707963267341256;     // pi/2 to 33 bits
  constexpr double kP2 = 6.077100506303966e-11;  // the next 33 bits
  constexpr double kP3 = 2.0222662487959506e-21;
  const double t = x * kTwoOverPi;
  // Nearest integer by truncation, which -ffast-math keeps (a magic-number rounding it removes).
  const int k = static_cast<int>(t + (t >= 0 ? 0.5 : -0.5));
  const double kd = double(k);
  const double r = ((x - kd * kP1) - kd * kP2) - kd * kP3;
  const double z = r * r, z2 = z * z, z4 = z2 * z2;
  // sin r = r + r^3 S(z), cos r = 1 - z/2 + z^2 C(z), with S and C Chebyshev fits of degree 5 on
  // z in [0, (pi/4)^2] (errors below 1e-17 and 5e-19), evaluated in Estrin's scheme for latency.
  const double ps = (-0.16666666666666666 + 0.008333333333330948 * z) +
                    z2 * (-0.00019841269836758574 + 2.755731610255244e-06 * z) +
                    z4 * (-2.5051131845003624e-08 + 1.5918129294866608e-10 * z);
  const double pc = (0.041666666666666664 - 0.0013888888888887398 * z) +
                    z2 * (2.480158729876569e-05 - 2.7557317271729793e-07 * z) +
                    z4 * (2.08761462684032e-09 - 1.1382632425521717e-11 * z);
  const double sr = r + r * z * ps;
  const double cr = 1.0 - 0.5 * z + z * z * pc;
  // Quadrant k mod 4 (two's complement keeps it right for negative k), applied with exact
  // multiplications by 0, 1 and -1 rather than selects: SSE2 vectorizes those poorly.
  const double swap = double(k & 1), keep = 1.0 - swap;
  const double sign_s = double(1 - (k & 2)), sign_c = double(1 - ((k + 1) & 2));
  s = sign_s * (keep * sr + swap * cr);
  c = sign_c * (keep * cr + swap * sr);
}

/// sin and cos of n angles x[0..n) [rad] into s and c, in double precision whatever Scalar is.
template <typename Scalar>
void sincos_batch(const Scalar* x, Scalar* s, Scalar* c, int n) {
  bool reducible = true;
  for (int i = 0; i < n; ++i) {
    reducible = reducible && std::abs(double(x[i])) <= kSinCosRange;  // false for NaN
  }
  if (!reducible) {
    using std::cos;
    using std::sin;
    for (int i = 0; i < n; ++i) {
      s[i] = sin(x[i]);
      c[i] = cos(x[i]);
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    double si, ci;
    sincos_reduced(double(x[i]), si, ci);
    s[i] = Scalar(si);
    c[i] = Scalar(ci);
  }
}

/// sin and cos of one angle x [rad] (see sincos_batch()).
template <typename Scalar>
void sincos(Scalar x, Scalar& s, Scalar& c) {
  sincos_batch(&x, &s, &c, 1);
}

}  // namespace detail
}  // namespace eacik
