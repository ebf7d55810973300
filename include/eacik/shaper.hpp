// Virtual second-order command shaper (eq. 31/36), discretized exactly.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace eacik {

/// Exact discretization of theta_c'' + 2 xi w theta_c' + w^2 theta_c = w^2 theta + 2 xi w theta'
/// (eq. 31), state X1 = theta_c, X2 = theta_c' (eq. 36), for an input theta that moves linearly
/// over each period (as the IK's integration makes it). Transfer function (eq. 32):
/// G(s) = (w^2 + 2 xi w s) / (s^2 + 2 xi w s + w^2); unit DC gain, no steady lag on a ramp.
template <typename Scalar = double>
class CommandShaper {
  // The discretization is computed in double whatever Scalar is. These aliases are double, but
  // spelled as depending on Scalar so that the 6x6 arithmetic is compiled only where a shaper is
  // built, not in every file that includes this header.
  using Real = std::conditional_t<sizeof(Scalar) != 0, double, Scalar>;
  using Matrix6d = Eigen::Matrix<Real, 6, 6>;
  using Matrix2d = Eigen::Matrix<Real, 2, 2>;

 public:
  using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;

  /// xi: damping ratio [-] (> 0), omega: natural frequency [rad/s] (> 0), dt: period [s] (> 0).
  CommandShaper(Scalar xi, Scalar omega, Scalar dt) : xi_(xi), omega_(omega), dt_(dt) {
    // exp of the augmented system d/dt [x; u; b] = [[A, B, 0], [0, 0, I], [0, 0, 0]] [x; u; b]
    // over dt, with input u(t) = u0 + b t, gives x(dt) = Phi x0 + G0 u0 + G1 b.
    Matrix6d M = Matrix6d::Zero();
    const double w = double(omega), z = double(xi);
    M(0, 1) = 1.0;
    M(1, 0) = -w * w;
    M(1, 1) = -2.0 * z * w;
    M(1, 2) = w * w;
    M(1, 3) = 2.0 * z * w;
    M(2, 4) = 1.0;
    M(3, 5) = 1.0;
    const Matrix6d E = expm(M * double(dt));
    phi_ = E.template block<2, 2>(0, 0).template cast<Scalar>();
    // The equilibria of eq. 31 say (Phi + G0) [1; 0] = [1; 0] for a held input and
    // Phi [0; 1] + G0 [0; 1] + G1 [1; 0] = [dt; 1] for a ramp tracked; how far the input blocks
    // miss them measures the exponential's accuracy (advance_deviation() assumes them).
    const Matrix2d phi = E.template block<2, 2>(0, 0), g0 = E.template block<2, 2>(0, 2),
                   g1 = E.template block<2, 2>(0, 4);
    const double hold[2] = {phi(0, 0) + g0(0, 0), phi(1, 0) + g0(1, 0)};
    const double d = double(dt);
    const double ramp[2] = {phi(0, 1) + g0(0, 1) + g1(0, 0), phi(1, 1) + g0(1, 1) + g1(1, 0)};
    const double e[4] = {std::abs(hold[0] - 1), std::abs(hold[1]) * d, std::abs(ramp[0] - d) / d,
                         std::abs(ramp[1] - 1)};
    for (double v : e) {
      if (std::isnan(v)) {
        discretization_error_ = v;
        break;
      }
      discretization_error_ = std::max(discretization_error_, v);
    }
  }

  /// One period in deviation form: dev = theta_c - theta [rad] and vdev = theta_c' - theta'
  /// [rad/s] at the period's start, for an input theta moving at a constant theta' over the
  /// period; on return, the same at its end. The equilibria are built in (the input's own terms
  /// cancel: G0 and G1 are not needed), so a command at rest on a held input, or on a ramp,
  /// stays there exactly in any precision; the solver keeps its shaper state this way.
  void advance_deviation(Scalar& dev, Scalar& vdev) const {
    const Scalar d = phi_(0, 0) * dev + phi_(0, 1) * vdev;
    const Scalar v = phi_(1, 0) * dev + phi_(1, 1) * vdev;
    dev = d;
    vdev = v;
  }

  /// One period for one joint: state (x1, x2) [rad, rad/s] moves on while the input goes
  /// linearly from theta0 at rate theta_rate [rad/s] (and theta' = theta_rate). Through
  /// advance_deviation(); x1 itself is rounded to the grid of its own magnitude each period, so in
  /// float a state kept as x1 settles to within about 1e-5 rad of a held input, not onto it.
  void advance(Scalar& x1, Scalar& x2, Scalar theta0, Scalar theta_rate) const {
    Scalar dev = x1 - theta0, vdev = x2 - theta_rate;
    advance_deviation(dev, vdev);
    x1 = (theta0 + theta_rate * dt_) + dev;
    x2 = theta_rate + vdev;
  }

  /// Vector form: every joint at once.
  template <typename D1, typename D2, typename D3, typename D4>
  void advance(Eigen::MatrixBase<D1>& x1, Eigen::MatrixBase<D2>& x2,
               const Eigen::MatrixBase<D3>& theta0, const Eigen::MatrixBase<D4>& theta_rate) const {
    for (Eigen::Index i = 0; i < x1.size(); ++i) advance(x1[i], x2[i], theta0[i], theta_rate[i]);
  }

  /// |G(j w)| of the continuous shaper at angular frequency w [rad/s].
  Scalar gain(Scalar w) const {
    using std::sqrt;
    const Scalar w0 = omega_, z = xi_;
    const Scalar num_re = w0 * w0, num_im = Scalar(2) * z * w0 * w;
    const Scalar den_re = w0 * w0 - w * w, den_im = Scalar(2) * z * w0 * w;
    return sqrt((num_re * num_re + num_im * num_im) / (den_re * den_re + den_im * den_im));
  }

  /// How far the discretization's exponential, computed in double, is from the exact equilibria
  /// of eq. 31, each per unit input: a constant theta held (theta_c = theta, theta_c' = 0) and a
  /// ramp tracked (theta_c = theta, theta_c' = theta'). Rounding gives about 3e-15 at the paper's
  /// settings; the error grows with omega * dt (about 2e-7 at omega * dt = 1e3), NaN where the
  /// matrix exponential overflows (omega^2 * dt or xi * omega * dt beyond about 1e150).
  double discretization_error() const { return discretization_error_; }

  Scalar xi() const { return xi_; }            ///< damping ratio [-]
  Scalar omega() const { return omega_; }      ///< natural frequency [rad/s]
  Scalar dt() const { return dt_; }            ///< period [s]
  const Matrix2& phi() const { return phi_; }  ///< state transition over one period

 private:
  // Matrix exponential by scaling and squaring with a Taylor series (6x6, once at construction).
  static Matrix6d expm(const Matrix6d& A) {
    const double norm = A.cwiseAbs().rowwise().sum().maxCoeff();
    // Beyond this 2^squarings would overflow; a non-finite norm would be converted to int out of
    // range (undefined). Both give a NaN result, which discretization_error() reports.
    if (!(norm <= 1e300)) {
      return Matrix6d::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    int squarings = 0;
    if (norm > 0.25) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.25)));
    const Matrix6d S = A / std::pow(2.0, squarings);
    Matrix6d term = Matrix6d::Identity();
    Matrix6d sum = term;
    for (int k = 1; k <= 20; ++k) {
      term = term * S / double(k);
      sum += term;
    }
    for (int i = 0; i < squarings; ++i) sum = sum * sum;
    return sum;
  }

  Scalar xi_, omega_, dt_;
  Matrix2 phi_;
  double discretization_error_ = 0;
};

}  // namespace eacik
