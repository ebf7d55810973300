// Virtual second-order command shaper (eq. 31/36), discretized exactly.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <limits>

namespace eacik {

/// Exact discretization of theta_c'' + 2 xi w theta_c' + w^2 theta_c = w^2 theta + 2 xi w theta'
/// (eq. 31), state X1 = theta_c, X2 = theta_c' (eq. 36), for an input theta that moves linearly
/// over each period (as the IK's integration makes it). Transfer function (eq. 32):
/// G(s) = (w^2 + 2 xi w s) / (s^2 + 2 xi w s + w^2); unit DC gain, no steady lag on a ramp.
template <typename Scalar = double>
class CommandShaper {
 public:
  using Matrix2 = Eigen::Matrix<Scalar, 2, 2>;

  /// xi: damping ratio [-] (> 0), omega: natural frequency [rad/s] (> 0), dt: period [s] (> 0).
  CommandShaper(Scalar xi, Scalar omega, Scalar dt) : xi_(xi), omega_(omega), dt_(dt) {
    // exp of the augmented system d/dt [x; u; b] = [[A, B, 0], [0, 0, I], [0, 0, 0]] [x; u; b]
    // over dt, with input u(t) = u0 + b t, gives x(dt) = Phi x0 + G0 u0 + G1 b.
    Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
    const double w = double(omega), z = double(xi);
    M(0, 1) = 1.0;
    M(1, 0) = -w * w;
    M(1, 1) = -2.0 * z * w;
    M(1, 2) = w * w;
    M(1, 3) = 2.0 * z * w;
    M(2, 4) = 1.0;
    M(3, 5) = 1.0;
    const Eigen::Matrix<double, 6, 6> E = expm(M * double(dt));
    phi_ = E.block<2, 2>(0, 0).cast<Scalar>();
    g0_ = E.block<2, 2>(0, 2).cast<Scalar>();
    g1_ = E.block<2, 2>(0, 4).cast<Scalar>();
  }

  /// One period for one joint: state (x1, x2) [rad, rad/s] moves on while the input goes
  /// linearly from theta0 at rate theta_rate [rad/s] (and theta' = theta_rate).
  void advance(Scalar& x1, Scalar& x2, Scalar theta0, Scalar theta_rate) const {
    const Scalar y1 = phi_(0, 0) * x1 + phi_(0, 1) * x2 + g0_(0, 0) * theta0 +
                      (g0_(0, 1) + g1_(0, 0)) * theta_rate;
    const Scalar y2 = phi_(1, 0) * x1 + phi_(1, 1) * x2 + g0_(1, 0) * theta0 +
                      (g0_(1, 1) + g1_(1, 0)) * theta_rate;
    x1 = y1;
    x2 = y2;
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

  /// How far one period of the discretization is from the exact equilibria of eq. 31, each per
  /// unit input: a constant theta held (theta_c = theta, theta_c' = 0) and a ramp tracked
  /// (theta_c = theta, theta_c' = theta'). Rounding gives about 1e-13 at the paper's settings;
  /// the error grows with omega * dt (at dt = 1 ms about 2e-7 at 1e3, 2e-5 at 1e4), NaN where the
  /// matrix exponential overflows (omega^2 * dt or xi * omega * dt beyond about 1e150).
  double discretization_error() const {
    const double dt = double(dt_);
    double a = 1, b = 0, c = 0, d = 1;
    const auto step = [this](double& x1, double& x2, double theta0, double rate) {
      Scalar y1(x1), y2(x2);
      advance(y1, y2, Scalar(theta0), Scalar(rate));
      x1 = double(y1);
      x2 = double(y2);
    };
    step(a, b, 1.0, 0.0);  // unit step, at rest on it
    step(c, d, 0.0, 1.0);  // unit ramp [rad/s], on it
    using std::abs;
    const double e[4] = {abs(a - 1), abs(b) * dt, abs(c - dt) / dt, abs(d - 1)};
    double worst = 0;
    for (double v : e) {
      if (std::isnan(v)) return v;
      if (v > worst) worst = v;
    }
    return worst;
  }

  Scalar xi() const { return xi_; }            ///< damping ratio [-]
  Scalar omega() const { return omega_; }      ///< natural frequency [rad/s]
  Scalar dt() const { return dt_; }            ///< period [s]
  const Matrix2& phi() const { return phi_; }  ///< state transition over one period

 private:
  // Matrix exponential by scaling and squaring with a Taylor series (6x6, once at construction).
  static Eigen::Matrix<double, 6, 6> expm(const Eigen::Matrix<double, 6, 6>& A) {
    const double norm = A.cwiseAbs().rowwise().sum().maxCoeff();
    // Beyond this 2^squarings would overflow; a non-finite norm would be converted to int out of
    // range (undefined). Both give a NaN result, which discretization_error() reports.
    if (!(norm <= 1e300)) {
      return Eigen::Matrix<double, 6, 6>::Constant(std::numeric_limits<double>::quiet_NaN());
    }
    int squarings = 0;
    if (norm > 0.25) squarings = static_cast<int>(std::ceil(std::log2(norm / 0.25)));
    const Eigen::Matrix<double, 6, 6> S = A / std::pow(2.0, squarings);
    Eigen::Matrix<double, 6, 6> term = Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Matrix<double, 6, 6> sum = term;
    for (int k = 1; k <= 20; ++k) {
      term = term * S / double(k);
      sum += term;
    }
    for (int i = 0; i < squarings; ++i) sum = sum * sum;
    return sum;
  }

  Scalar xi_, omega_, dt_;
  Matrix2 phi_, g0_, g1_;
};

}  // namespace eacik
