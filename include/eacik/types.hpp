// The step's input, output, diagnostics and status: one set of types shared by every method of
// the same sizes, so that a controller can switch methods at run time.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace eacik {

namespace detail {
/// True when every coefficient of x is finite: x * 0 is 0 for a finite x and NaN otherwise, so
/// one vectorized sum decides (Eigen's allFinite() tests coefficient by coefficient, branching).
template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& x) {
  using Scalar = typename Derived::Scalar;
  return (x.derived().array() * Scalar(0)).sum() == Scalar(0);
}
}  // namespace detail

/// Overall outcome of one control period.
enum class StepStatus : std::uint8_t {
  Ok,             ///< tracked, no limit active
  Limited,        ///< a velocity or position limit shaped the command
  Degraded,       ///< near rank loss with a large error, an orientation singularity, or a
                  ///< numerical failure: the command is safe but tracking is compromised
  RejectedInput,  ///< a NaN/inf/invalid input: the previous command is held, nothing integrated
};

/// Human-readable name of a status ("ok", ...).
inline const char* to_string(StepStatus s) {
  switch (s) {
    case StepStatus::Ok:
      return "ok";
    case StepStatus::Limited:
      return "limited";
    case StepStatus::Degraded:
      return "degraded";
    case StepStatus::RejectedInput:
      return "rejected_input";
  }
  return "unknown";
}

/// Why a step got its status (several may hold).
struct StepFlags {
  bool velocity_limited = false;  ///< a joint rate or command was held at its speed limit
  bool position_limited = false;  ///< a joint rate or command was held at a position limit
  bool task_scaled = false;       ///< no joint set reached the task rate: the task was scaled down
  bool damped = false;  ///< the solve was damped near rank loss (not DLS's constant damping)
  bool orientation_singular = false;  ///< Euler ZYX at pitch = +-pi/2 (orientation rows dropped)
  bool numerical_failure = false;     ///< a non-finite rate was replaced by zero
  bool bad_input = false;             ///< the input was rejected (see StepStatus::RejectedInput)
  /// The arm retreats toward the posture target out of a limit trap (RecoveryParams); the task
  /// waits meanwhile (StepStatus::Degraded).
  bool retreating = false;
};

/// What step() refused (StepStatus::RejectedInput), or what solve_static() found wrong in its
/// references and torso position: the first fault found, in this order.
enum class InputFault : std::uint8_t {
  None,                  ///< nothing refused
  OutputSize,            ///< an Output vector is not of num_joints() entries (step() only)
  TorsoSize,             ///< torso_position or torso_velocity is not of the torso's joint count
  TorsoPosition,         ///< torso_position: non-finite, or above input_limit in magnitude
  TorsoVelocity,         ///< torso_velocity: non-finite, or above input_limit in magnitude
  LeftPosition,          ///< reference[kLeft].position: non-finite, or above input_limit
  LeftRotation,          ///< reference[kLeft].rotation: non-finite, not orthonormal or det < 0
  LeftLinearVelocity,    ///< reference[kLeft].linear_velocity: non-finite, or above input_limit
  LeftAngularVelocity,   ///< reference[kLeft].angular_velocity: non-finite, or above input_limit
  RightPosition,         ///< reference[kRight].position, as for the left
  RightRotation,         ///< reference[kRight].rotation
  RightLinearVelocity,   ///< reference[kRight].linear_velocity
  RightAngularVelocity,  ///< reference[kRight].angular_velocity
  Secondary,             ///< secondary: not of num_joints() entries, non-finite, or above the limit
  ErrorOverflow,         ///< errors whose weighted norms (or gamma times them) are not finite
};

/// What a fault says, naming the field ("left reference rotation: non-finite, not orthonormal,
/// or det < 0", ...).
inline const char* to_string(InputFault f) {
  switch (f) {
    case InputFault::None:
      return "none";
    case InputFault::OutputSize:
      return "output: a vector not of num_joints() entries";
    case InputFault::TorsoSize:
      return "torso_position or torso_velocity: not of the torso's joint count";
    case InputFault::TorsoPosition:
      return "torso_position: non-finite or above input_limit";
    case InputFault::TorsoVelocity:
      return "torso_velocity: non-finite or above input_limit";
    case InputFault::LeftPosition:
      return "left reference position: non-finite or above input_limit";
    case InputFault::LeftRotation:
      return "left reference rotation: non-finite, not orthonormal, or det < 0";
    case InputFault::LeftLinearVelocity:
      return "left reference linear_velocity: non-finite or above input_limit";
    case InputFault::LeftAngularVelocity:
      return "left reference angular_velocity: non-finite or above input_limit";
    case InputFault::RightPosition:
      return "right reference position: non-finite or above input_limit";
    case InputFault::RightRotation:
      return "right reference rotation: non-finite, not orthonormal, or det < 0";
    case InputFault::RightLinearVelocity:
      return "right reference linear_velocity: non-finite or above input_limit";
    case InputFault::RightAngularVelocity:
      return "right reference angular_velocity: non-finite or above input_limit";
    case InputFault::Secondary:
      return "secondary: not of num_joints() entries, non-finite, or above input_limit";
    case InputFault::ErrorOverflow:
      return "pose errors too large for their weighted norms (or gamma times them) to be finite";
  }
  return "unknown";
}

/// Reference for one tool frame at the current period, everything in the base frame.
template <typename Scalar = double>
struct PoseReference {
  Eigen::Matrix<Scalar, 3, 1> position = Eigen::Matrix<Scalar, 3, 1>::Zero();      ///< [m]
  Eigen::Matrix<Scalar, 3, 3> rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();  ///< base_R_ref
  Eigen::Matrix<Scalar, 3, 1> linear_velocity = Eigen::Matrix<Scalar, 3, 1>::Zero();   ///< [m/s]
  Eigen::Matrix<Scalar, 3, 1> angular_velocity = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< [rad/s]

  /// The same reference in another Scalar (a double reference for a float solver, say).
  template <typename T>
  PoseReference<T> cast() const {
    PoseReference<T> r;
    r.position = position.template cast<T>();
    r.rotation = rotation.template cast<T>();
    r.linear_velocity = linear_velocity.template cast<T>();
    r.angular_velocity = angular_velocity.template cast<T>();
    return r;
  }
};

/// Whether a and b hold the same pose: positions [m] and rotation-matrix entries [-] within tol
/// (any velocities not compared). A and B: PoseReference or anything with `position` and
/// `rotation` of the same scalar.
template <typename A, typename B, typename Scalar>
bool same_pose(const A& a, const B& b, Scalar tol) {
  return !((a.position - b.position).cwiseAbs().maxCoeff() > tol) &&
         !((a.rotation - b.rotation).cwiseAbs().maxCoeff() > tol);
}

/// The InputFault of reference k's field, in the order position, rotation, linear velocity,
/// angular velocity.
inline InputFault reference_fault(int k, int field) {
  static constexpr InputFault kFaults[2][4] = {
      {InputFault::LeftPosition, InputFault::LeftRotation, InputFault::LeftLinearVelocity,
       InputFault::LeftAngularVelocity},
      {InputFault::RightPosition, InputFault::RightRotation, InputFault::RightLinearVelocity,
       InputFault::RightAngularVelocity}};
  return kFaults[k][field];
}

namespace detail {
/// Every coefficient finite and at most `limit` in magnitude (true for an empty x).
template <typename Derived>
bool bounded(const Eigen::MatrixBase<Derived>& x, typename Derived::Scalar limit) {
  return all_finite(x) && (x.array().abs() <= limit).all();
}

/// Largest |R^T R - I| coefficient accepted in a reference rotation: 1e-6, or a thousand
/// rounding units of a Scalar coarser than double (a float rotation integrated period by period
/// drifts past 1e-6 within 15 periods).
template <typename Scalar>
Scalar rotation_tolerance() {
  return std::max(Scalar(1e-6), Scalar(1000) * Eigen::NumTraits<Scalar>::epsilon());
}

/// The first fault of reference k (kLeft, kRight): a field non-finite or above `limit`, or a
/// rotation that is not orthonormal with det > 0.
template <typename Scalar>
InputFault check_reference(const PoseReference<Scalar>& r, int k, Scalar limit) {
  if (!bounded(r.position, limit)) return reference_fault(k, 0);
  if (!all_finite(r.rotation)) return reference_fault(k, 1);
  // R^T R = I entry by entry (its six distinct entries, the columns' dot products), and a right-
  // handed frame. Written out: as a matrix product, whether it was inlined depended on the rest
  // of the translation unit (some 160 instructions a reference when it was not).
  const Scalar tol = rotation_tolerance<Scalar>();
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      const Scalar d = r.rotation.col(i).dot(r.rotation.col(j)) - Scalar(i == j ? 1 : 0);
      if (std::abs(d) > tol) return reference_fault(k, 1);
    }
  }
  const auto& R = r.rotation;
  const Scalar det = R(0, 0) * (R(1, 1) * R(2, 2) - R(2, 1) * R(1, 2)) -
                     R(0, 1) * (R(1, 0) * R(2, 2) - R(2, 0) * R(1, 2)) +
                     R(0, 2) * (R(1, 0) * R(2, 1) - R(2, 0) * R(1, 1));
  if (det < Scalar(0)) return reference_fault(k, 1);
  if (!bounded(r.linear_velocity, limit)) return reference_fault(k, 2);
  if (!bounded(r.angular_velocity, limit)) return reference_fault(k, 3);
  return InputFault::None;
}
}  // namespace detail

/// Everything the step needs for one period: a torso of NB joints and NJ arm joints (both arms,
/// left then right); Eigen::Dynamic for sizes known at run time.
template <int NB, int NJ, typename Scalar = double>
struct StepInput {
  using TorsoVector = Eigen::Matrix<Scalar, NB, 1>;
  using JointVector = Eigen::Matrix<Scalar, NJ, 1>;
  TorsoVector torso_position;  ///< measured or planned theta_b [rad] or [m]; given, not solved
  TorsoVector torso_velocity;  ///< its rate [rad/s] or [m/s]
  std::array<PoseReference<Scalar>, 2> reference;  ///< left and right tool references (base frame)
  /// The caller's secondary joint rates, projected into the tasks' null space [rad/s] or [m/s]
  /// (both arms, left first); read only when use_secondary is set.
  JointVector secondary;
  bool use_secondary = false;  ///< add `secondary` to the secondary objectives this period
};

/// Diagnostics of a period, evaluated at the IK state at its start (flags: over the period).
template <typename Scalar = double>
struct StepDiagnostics {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  Vector6 e1 = Vector6::Zero();      ///< left pose error E1 = Y1r - Y1 ([m], [rad]; base frame)
  Vector6 e2 = Vector6::Zero();      ///< right pose error E2
  Vector6 e12 = Vector6::Zero();     ///< synchronization error E12 = E1 - E2
  Vector3 eps = Vector3::Zero();     ///< weighted norms eps1, eps2, eps3 (eq. 7) [w]
  Vector3 lambda = Vector3::Zero();  ///< competition weights (eq. 10) [-]
  Vector3 cost = Vector3::Zero();    ///< V (eq. 9) [w]
  /// Smallest eigenvalue of the matrix the law inverts (sigma_min^2): N N^T (EAC-IK; N P N^T with
  /// the task-weighted inverse), J1k J1k^T (DLS, the smaller arm's) or S S^T (stacked DLS) [-].
  /// EAC-IK reports sigma_c^2 when certified above it, sigma_c = max(eac.singular_threshold,
  /// integration.substep_singular), unless eac.exact_min_eigenvalue.
  Scalar min_eigenvalue = 0;
  Scalar damping = 0;     ///< mu^2 added in the solve [-]
  int substeps = 0;       ///< integration sub-steps used this period
  int saturated = 0;      ///< joints the limit-aware solve held at a bound (first sub-step)
  Scalar task_scale = 1;  ///< task scaling of the limit-aware solve (1: full task rate) [-]
  StepFlags flags;        ///< what shaped the period, in any of its evaluations
  InputFault input_fault = InputFault::None;  ///< what was refused, with RejectedInput
};

/// The command for the next period and what produced it (NJ arm joints, left then right).
template <int NJ, typename Scalar = double>
struct StepOutput {
  using JointVector = Eigen::Matrix<Scalar, NJ, 1>;
  JointVector command_position;         ///< shaped theta_c [rad] or [m]
  JointVector command_velocity;         ///< shaped theta_c' [rad/s] or [m/s]
  JointVector ik_position;              ///< unshaped IK theta at the end of the period
  JointVector ik_velocity;              ///< mean IK rate over the period
  StepDiagnostics<Scalar> diagnostics;  ///< see StepDiagnostics
  StepStatus status = StepStatus::Ok;   ///< see StepStatus
};

}  // namespace eacik
