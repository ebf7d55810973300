// The reference trajectories of the paper's simulation (Section 4) and experiments (Section 5),
// as method.md §6-7 restores them, for reproductions, tests and benchmarks.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <random>

#include "eacik/orientation.hpp"
#include "eacik/solver.hpp"

namespace eacik {
namespace paper {

/// A comfortable working posture of the shipped 22-DOF model's arms [rad], left arm joints
/// base-to-tip then right arm joints (models/README.md): the posture target and the initial guess
/// of the static solve in the examples and tests.
inline Eigen::Matrix<double, 16, 1> comfort_posture() {
  Eigen::Matrix<double, 16, 1> q;
  q << 0.279253, 1.047198, 0.244346, 0.087266, 1.466077, -0.418879, 0.034907, 0.0,        // left
      -0.157080, 1.134464, 0.383972, 0.174533, 1.082104, -0.069813, -0.069813, 0.139626;  // right
  return q;
}

/// Torso motion of Section 4 [rad], (waist yaw, pitch, roll), and its exact rate [rad/s].
inline void torso(double t, Eigen::Vector3d& q, Eigen::Vector3d& qd) {
  const double a = M_PI / 36, c = M_PI / 60;
  q = Eigen::Vector3d(a + a * std::sin(0.2 * t), a * std::sin(0.2 * t), c * std::sin(0.1 * t));
  qd = Eigen::Vector3d(0.2 * a * std::cos(0.2 * t), 0.2 * a * std::cos(0.2 * t),
                       0.1 * c * std::cos(0.1 * t));
}

/// A pose reference as the paper writes it: position [m] and roll-pitch-yaw [rad] with rates.
struct RpyReference {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< base frame [m]
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();       ///< R = Rz(y) Ry(p) Rx(r) [rad]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Vector3d rpy_rate = Eigen::Vector3d::Zero();  ///< [rad/s]
};

/// Converts to the solver's reference (rotation matrix, angular velocity w = T(rpy) rpy').
inline PoseReference<double> to_pose_reference(const RpyReference& r) {
  PoseReference<double> p;
  p.position = r.position;
  p.rotation = rpy_to_rotation<double>(r.rpy);
  p.linear_velocity = r.velocity;
  p.angular_velocity = rpy_rate_matrix<double>(r.rpy) * r.rpy_rate;
  return p;
}

/// Orientation profile of Section 4 (both hands alike) [rad] and its rate.
inline void section4_orientation(double t, Eigen::Vector3d& rpy, Eigen::Vector3d& rate) {
  const double s = std::sin(0.3 * t), c = 0.3 * std::cos(0.3 * t);
  rpy = Eigen::Vector3d(M_PI / 6 + M_PI / 45 * s, 2 * M_PI / 45 * s, M_PI / 45 * s);
  rate = Eigen::Vector3d(M_PI / 45 * c, 2 * M_PI / 45 * c, M_PI / 45 * c);
}

/// Section 4 reference of arm `arm` (kLeft, kRight) at time t [s].
inline RpyReference section4(int arm, double t) {
  RpyReference r;
  const double y0 = arm == kLeft ? 0.57 : -0.57;
  r.position = Eigen::Vector3d(0.55 + 0.15 * std::sin(0.5 * t), y0 + 0.02 * std::sin(0.5 * t),
                               0.45 + 0.10 * std::sin(t));
  r.velocity =
      Eigen::Vector3d(0.075 * std::cos(0.5 * t), 0.01 * std::cos(0.5 * t), 0.10 * std::cos(t));
  section4_orientation(t, r.rpy, r.rpy_rate);
  return r;
}

/// Section 5 circle: radius 0.1 m in the plane of normal (0, sqrt(3)/2, 1/2), centres
/// (0.4, +-0.75, 0.42), period `period` [s], Section 4 orientation profile.
inline RpyReference circle(int arm, double t, double period = 10.0) {
  RpyReference r;
  const Eigen::Vector3d centre(arm == kLeft ? 0.4 : 0.3, arm == kLeft ? 0.75 : -0.75, 0.42);
  const Eigen::Vector3d normal(0.0, std::sqrt(3.0) / 2, 0.5);
  const Eigen::Vector3d e1 = Eigen::Vector3d::UnitX();  // in the plane (normal has no x)
  const Eigen::Vector3d e2 = normal.cross(e1);
  const double w = 2 * M_PI / period, radius = 0.1;
  r.position = centre + radius * (std::cos(w * t) * e1 + std::sin(w * t) * e2);
  r.velocity = radius * w * (-std::sin(w * t) * e1 + std::cos(w * t) * e2);
  section4_orientation(t, r.rpy, r.rpy_rate);
  return r;
}

/// Section 5 transport: both hands go round one 0.12 m square in the y-z plane from the grasp
/// points (0.35, +-0.65, 0.4), `side_time` [s] per side with quintic timing, orientation fixed
/// at roll pi/6.
inline RpyReference square(int arm, double t, double side_time = 2.5) {
  RpyReference r;
  const Eigen::Vector3d start(0.35, arm == kLeft ? 0.65 : -0.65, 0.4);
  const double side = 0.12;
  const std::array<Eigen::Vector3d, 5> corners{
      Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, side), Eigen::Vector3d(0, side, side),
      Eigen::Vector3d(0, side, 0), Eigen::Vector3d(0, 0, 0)};  // +z, +y, -z, -y
  const double tt = std::min(std::max(t, 0.0), 4 * side_time);
  const int seg = std::min(static_cast<int>(tt / side_time), 3);
  const double s = (tt - seg * side_time) / side_time;  // 0..1
  const double blend = s * s * s * (10 - 15 * s + 6 * s * s);
  const double blend_rate = 30 * s * s * (1 - s) * (1 - s) / side_time;
  const Eigen::Vector3d d = corners[seg + 1] - corners[seg];
  r.position = start + corners[seg] + blend * d;
  r.velocity =
      (t >= 0 && t <= 4 * side_time) ? Eigen::Vector3d(blend_rate * d) : Eigen::Vector3d::Zero();
  r.rpy = Eigen::Vector3d(M_PI / 6, 0, 0);
  return r;
}

/// Additive white Gaussian noise at a given SNR per channel, as MATLAB's
/// awgn(x, snr, 'measured'): sigma_c^2 = mean_t(x_c(t)^2) / 10^(snr/10) over the whole run.
class ReferenceNoise {
 public:
  /// `reference(arm, t)` is sampled every dt over [0, duration] to measure each channel's power.
  template <typename RefFn>
  ReferenceNoise(RefFn reference, double duration, double dt, double snr_db, unsigned seed)
      : rng_(seed) {
    std::array<Eigen::Matrix<double, 6, 1>, 2> power{};
    power[0].setZero();
    power[1].setZero();
    const long n = static_cast<long>(std::llround(duration / dt)) + 1;
    for (long i = 0; i < n; ++i) {
      for (int k = 0; k < 2; ++k) {
        const RpyReference r = reference(k, i * dt);
        Eigen::Matrix<double, 6, 1> y;
        y << r.position, r.rpy;
        power[k] += y.cwiseProduct(y);
      }
    }
    for (int k = 0; k < 2; ++k) {
      sigma_[k] = (power[k] / double(n) / std::pow(10.0, snr_db / 10.0)).cwiseSqrt();
    }
  }
  /// Adds noise to the pose (not the rates) of r.
  void apply(int arm, RpyReference& r) {
    for (int i = 0; i < 3; ++i) r.position[i] += sigma_[arm][i] * normal_(rng_);
    for (int i = 0; i < 3; ++i) r.rpy[i] += sigma_[arm][3 + i] * normal_(rng_);
  }
  /// Noise standard deviation per channel (x, y, z [m], roll, pitch, yaw [rad]).
  const Eigen::Matrix<double, 6, 1>& sigma(int arm) const { return sigma_[arm]; }

 private:
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
  std::array<Eigen::Matrix<double, 6, 1>, 2> sigma_;
};

}  // namespace paper
}  // namespace eacik
