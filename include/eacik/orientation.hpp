// Orientation conventions for pose errors and task Jacobians (docs/method.md §1).
#pragma once

#include <Eigen/Core>
#ifndef EACIK_DYNAMIC_ONLY  // see eacik/dynamic.hpp
#include <Eigen/Geometry>
#endif

#include <cmath>

#include "eacik/trig.hpp"

namespace eacik {

/// Wrap an angle to (-pi, pi] [rad].
template <typename Scalar>
Scalar wrap_angle(Scalar a) {
  using std::ceil;
  const Scalar two_pi = Scalar(2 * M_PI);
  a -= two_pi * ceil((a - Scalar(M_PI)) / two_pi);
  return a;
}

/// Skew-symmetric matrix [w]x, so that [w]x v = w x v.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> skew(const Eigen::Matrix<Scalar, 3, 1>& w) {
  Eigen::Matrix<Scalar, 3, 3> s;
  s << Scalar(0), -w.z(), w.y(), w.z(), Scalar(0), -w.x(), -w.y(), w.x(), Scalar(0);
  return s;
}

/// SO(3) exponential: rotation by |w| [rad] about w/|w| (Rodrigues' formula).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> so3_exp(const Eigen::Matrix<Scalar, 3, 1>& w) {
  const Scalar angle = w.norm();
  if (angle < Scalar(1e-12)) return Eigen::Matrix<Scalar, 3, 3>::Identity() + skew(w);
  Scalar s, c;
  detail::sincos(angle, s, c);
  const Eigen::Matrix<Scalar, 3, 1> a = w / angle;
  Eigen::Matrix<Scalar, 3, 3> R = ((Scalar(1) - c) * a) * a.transpose() + s * skew(a);
  R.diagonal().array() += c;
  return R;
}

/// SO(3) logarithm: the rotation vector w [rad] with exp(w) = R, |w| in [0, pi]. Accurate near
/// the identity and near pi (where the axis is taken from the symmetric part of R).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> so3_log(const Eigen::Matrix<Scalar, 3, 3>& R) {
  using std::atan2;
  using std::sqrt;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  const Vector3 v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));  // 2 sin(a) axis
  const Scalar s = Scalar(0.5) * v.norm();
  const Scalar c = Scalar(0.5) * (R.trace() - Scalar(1));
  if (c > Scalar(0) && s < Scalar(1e-2) * c) {
    // Small angles, the tracking case: a / (2 s) with a = atan(t), t = s / c, from atan's series
    // (t < 1e-2: truncated below 1e-20), exact at the identity and without a libm call.
    const Scalar t2 = (s / c) * (s / c);
    const Scalar series =
        Scalar(1) +
        t2 * (Scalar(-1) / 3 + t2 * (Scalar(1) / 5 + t2 * (Scalar(-1) / 7 + t2 * (Scalar(1) / 9))));
    return (Scalar(0.5) / c * series) * v;
  }
  const Scalar angle = atan2(s, c);
  if (c > Scalar(-0.9)) return (angle / (Scalar(2) * s)) * v;
  // Near pi: R + R^T = 2 cos(a) I + 2 (1 - cos(a)) n n^T; take the largest diagonal for n and
  // the sign from the antisymmetric part.
  const Eigen::Matrix<Scalar, 3, 3> B =
      (R + R.transpose()) * Scalar(0.5) - c * Eigen::Matrix<Scalar, 3, 3>::Identity();
  int i = 0;
  B.diagonal().maxCoeff(&i);
  Vector3 n = B.col(i) / sqrt(B(i, i));
  n.normalize();
  if (n.dot(v) < Scalar(0)) n = -n;
  return angle * n;
}

/// Rotation from roll-pitch-yaw [rad]: R = Rz(yaw) Ry(pitch) Rx(roll).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> rpy_to_rotation(const Eigen::Matrix<Scalar, 3, 1>& rpy) {
  using Axis = Eigen::AngleAxis<Scalar>;
  using V = Eigen::Matrix<Scalar, 3, 1>;
  return (Axis(rpy[2], V::UnitZ()) * Axis(rpy[1], V::UnitY()) * Axis(rpy[0], V::UnitX()))
      .toRotationMatrix();
}

/// Roll-pitch-yaw [rad] of R = Rz(yaw) Ry(pitch) Rx(roll), pitch in [-pi/2, pi/2]; at pitch =
/// +-pi/2 (gimbal lock) roll is 0 and yaw carries the whole rotation about the vertical.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> rotation_to_rpy(const Eigen::Matrix<Scalar, 3, 3>& R) {
  using std::atan2;
  using std::sqrt;
  const Scalar cp = sqrt(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0));
  const Scalar pitch = atan2(-R(2, 0), cp);
  // With cos(pitch) near rounding, R's first column and last row hold only rounding, and roll
  // and yaw taken from them would not rebuild R; the second column gives yaw - roll (or yaw +
  // roll) at pitch = +-pi/2, accurate to cos(pitch), which is then below sqrt(epsilon).
  if (cp < sqrt(Eigen::NumTraits<Scalar>::epsilon())) {
    return Eigen::Matrix<Scalar, 3, 1>(Scalar(0), pitch, atan2(-R(0, 1), R(1, 1)));
  }
  return Eigen::Matrix<Scalar, 3, 1>(atan2(R(2, 1), R(2, 2)), pitch, atan2(R(1, 0), R(0, 0)));
}

/// T(rpy) with angular velocity w = T(rpy) d(rpy)/dt, w in the base frame [rad/s].
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> rpy_rate_matrix(const Eigen::Matrix<Scalar, 3, 1>& rpy) {
  using std::cos;
  using std::sin;
  const Scalar cp = cos(rpy[1]), sp = sin(rpy[1]), cy = cos(rpy[2]), sy = sin(rpy[2]);
  Eigen::Matrix<Scalar, 3, 3> T;
  T << cy * cp, -sy, Scalar(0), sy * cp, cy, Scalar(0), -sp, Scalar(0), Scalar(1);
  return T;
}

/// Rotation-vector convention (default, robust): orientation error log(R_ref R^T) [rad] in the
/// base frame, geometric angular rows, reference angular velocity w_ref [rad/s].
struct RotationVector {
  static constexpr const char* kName = "rotation_vector";  ///< for logs and CSV files
  static constexpr bool kGeometricRows = true;             ///< task Jacobian = geometric Jacobian

  /// Orientation error e_o = log(R_ref R^T) [rad], base frame.
  template <typename Scalar>
  static Eigen::Matrix<Scalar, 3, 1> orientation_error(const Eigen::Matrix<Scalar, 3, 3>& R_ref,
                                                       const Eigen::Matrix<Scalar, 3, 3>& R) {
    return so3_log<Scalar>(R_ref * R.transpose());
  }
  /// Angular rows of a geometric Jacobian are already this convention's rows: nothing to do.
  template <typename Scalar, typename Derived>
  static bool to_task_jacobian(const Eigen::Matrix<Scalar, 3, 3>&, Eigen::MatrixBase<Derived>&) {
    return true;
  }
  /// Reference orientation rate in this convention: w_ref itself [rad/s] (R_ref, R unused).
  template <typename Scalar>
  static bool reference_rate(const Eigen::Matrix<Scalar, 3, 3>&, const Eigen::Matrix<Scalar, 3, 3>&,
                             const Eigen::Matrix<Scalar, 3, 1>& w_ref,
                             Eigen::Matrix<Scalar, 3, 1>& rate) {
    rate = w_ref;
    return true;
  }
};

/// Paper-literal convention: phi = [roll, pitch, yaw], error phi_ref - phi wrapped to (-pi, pi],
/// analytic Jacobian blkdiag(I3, T(phi)^-1) J_geo. Singular at pitch = +-pi/2.
struct EulerZYX {
  static constexpr const char* kName = "euler_zyx";  ///< for logs and CSV files
  static constexpr bool kGeometricRows = false;      ///< task Jacobian = blkdiag(I, T^-1) J_geo
  static constexpr double kSingularCosPitch = 1e-6;  ///< |cos(pitch)| below this is singular

  /// Orientation error wrap(phi_ref - phi(R)) [rad], phi_ref the angles of R_ref nearer phi(R):
  /// R_ref is both phi(R_ref) and (roll + pi, pi - pitch, yaw + pi), and near pitch = +-pi/2
  /// the second can be the nearer; measured to the first, a small rotation across pitch = pi/2
  /// would read as an error of pi in roll and yaw.
  template <typename Scalar>
  static Eigen::Matrix<Scalar, 3, 1> orientation_error(const Eigen::Matrix<Scalar, 3, 3>& R_ref,
                                                       const Eigen::Matrix<Scalar, 3, 3>& R) {
    bool flipped = false;
    return error_and_branch<Scalar>(rotation_to_rpy(R_ref), rotation_to_rpy(R), flipped);
  }
  /// The error of orientation_error() from both angle triples, and whether R_ref's second triple
  /// (roll + pi, pi - pitch, yaw + pi) gave it.
  template <typename Scalar>
  static Eigen::Matrix<Scalar, 3, 1> error_and_branch(const Eigen::Matrix<Scalar, 3, 1>& rpy_ref,
                                                      const Eigen::Matrix<Scalar, 3, 1>& rpy,
                                                      bool& flipped) {
    using V = Eigen::Matrix<Scalar, 3, 1>;
    const auto wrapped = [](const V& d) {
      return V(wrap_angle(d[0]), wrap_angle(d[1]), wrap_angle(d[2]));
    };
    const V d = wrapped(rpy_ref - rpy);
    const Scalar pi = Scalar(M_PI);
    const V d2 = wrapped(V(rpy_ref[0] + pi, pi - rpy_ref[1], rpy_ref[2] + pi) - rpy);
    flipped = d2.squaredNorm() < d.squaredNorm();
    return flipped ? d2 : d;
  }
  /// T(phi)^-1 in closed form; false when cos(pitch) is too small.
  template <typename Scalar>
  static bool rate_matrix_inverse(const Eigen::Matrix<Scalar, 3, 1>& rpy,
                                  Eigen::Matrix<Scalar, 3, 3>& Tinv) {
    using std::abs;
    using std::cos;
    using std::sin;
    const Scalar cp = cos(rpy[1]), sp = sin(rpy[1]), cy = cos(rpy[2]), sy = sin(rpy[2]);
    if (!(abs(cp) >= Scalar(kSingularCosPitch))) return false;
    Tinv << cy / cp, sy / cp, Scalar(0), -sy, cy, Scalar(0), cy * sp / cp, sy * sp / cp, Scalar(1);
    return true;
  }
  /// Rows 3-5 of a geometric Jacobian of a frame with rotation R become d(phi)/dq.
  template <typename Scalar, typename Derived>
  static bool to_task_jacobian(const Eigen::Matrix<Scalar, 3, 3>& R,
                               Eigen::MatrixBase<Derived>& J) {
    Eigen::Matrix<Scalar, 3, 3> Tinv = Eigen::Matrix<Scalar, 3, 3>::Identity();
    if (!rate_matrix_inverse<Scalar>(rotation_to_rpy(R), Tinv)) return false;
    for (Eigen::Index c = 0; c < J.cols(); ++c) {
      const Eigen::Matrix<Scalar, 3, 1> w = J.template block<3, 1>(3, c);
      J.template block<3, 1>(3, c).noalias() = Tinv * w;
    }
    return true;
  }
  /// Reference rate d(phi_ref)/dt = T(phi_ref)^-1 w_ref [rad/s] of the angle triple that
  /// orientation_error(R_ref, R) measures to (on the second, pitch runs backwards); false at the
  /// singularity.
  template <typename Scalar>
  static bool reference_rate(const Eigen::Matrix<Scalar, 3, 3>& R_ref,
                             const Eigen::Matrix<Scalar, 3, 3>& R,
                             const Eigen::Matrix<Scalar, 3, 1>& w_ref,
                             Eigen::Matrix<Scalar, 3, 1>& rate) {
    const Eigen::Matrix<Scalar, 3, 1> rpy_ref = rotation_to_rpy(R_ref);
    Eigen::Matrix<Scalar, 3, 3> Tinv = Eigen::Matrix<Scalar, 3, 3>::Identity();
    if (!rate_matrix_inverse<Scalar>(rpy_ref, Tinv)) return false;
    rate.noalias() = Tinv * w_ref;
    bool flipped = false;
    (void)error_and_branch<Scalar>(rpy_ref, rotation_to_rpy(R), flipped);
    if (flipped) rate[1] = -rate[1];
    return true;
  }
};

/// Pose error E = [p_ref - p; e_o] of one tool frame in convention `Orientation` (eq. 6).
template <typename Orientation, typename Scalar>
Eigen::Matrix<Scalar, 6, 1> pose_error(const Eigen::Matrix<Scalar, 3, 1>& p_ref,
                                       const Eigen::Matrix<Scalar, 3, 3>& R_ref,
                                       const Eigen::Matrix<Scalar, 3, 1>& p,
                                       const Eigen::Matrix<Scalar, 3, 3>& R) {
  Eigen::Matrix<Scalar, 6, 1> e;
  e.template head<3>() = p_ref - p;
  e.template tail<3>() = Orientation::template orientation_error<Scalar>(R_ref, R);
  return e;
}

}  // namespace eacik
