// Stage 6, the command and the period's outcome, shared by the solvers (DualArmIk, UpperBodyIk):
// the shaper over the period with the command held to the limits, the period's status, the
// retreat out of a limit trap and the stillness of the references it waits for.
#pragma once

#include <Eigen/Core>

#include <array>
#include <limits>

#include "eacik/shaper.hpp"
#include "eacik/stages/limits.hpp"
#include "eacik/stages/recovery.hpp"
#include "eacik/types.hpp"

namespace eacik {

/// The shaper (eq. 36) following the IK's theta (moving linearly over the period from
/// theta_start), its command held to the limits (the shaper's zero can overshoot, and inside a
/// period its speed can pass theta_c' at the period's end); writes out's commands and IK state.
/// dev_c = theta_c - theta and theta_dot_c = theta_c' are the shaper's state, kept relative to
/// theta so that a command at rest on a held theta stays exactly on it. A non-finite value (which
/// finite inputs cannot give) restarts theta at theta_start and sets numerical_failure.
template <int NJ, typename Scalar>
void shape_commands(const CommandShaper<Scalar>& shaper, const JointLimits<NJ, Scalar>& limits,
                    Scalar dt, const Eigen::Matrix<Scalar, NJ, 1>& theta_start,
                    Eigen::Matrix<Scalar, NJ, 1>& theta, Eigen::Matrix<Scalar, NJ, 1>& dev_c,
                    Eigen::Matrix<Scalar, NJ, 1>& theta_dot_c, StepOutput<NJ, Scalar>& out,
                    StepFlags& flags) {
  out.ik_velocity = (theta - theta_start) / dt;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    const Scalar sent = theta_start[i] + dev_c[i];  // the command of the last period
    Scalar dev = dev_c[i], vdev = theta_dot_c[i] - out.ik_velocity[i];
    shaper.advance_deviation(dev, vdev);
    Scalar position = theta[i] + dev, velocity = out.ik_velocity[i] + vdev;
    const bool clamped = limits.clamp_command(int(i), sent, dt, position, velocity, flags);
    dev_c[i] = clamped ? position - theta[i] : dev;
    theta_dot_c[i] = velocity;
    out.command_position[i] = position;
  }
  if (!detail::all_finite(out.command_position) || !detail::all_finite(theta_dot_c) ||
      !detail::all_finite(theta)) {
    // Cannot happen with finite inputs; kept so that no NaN ever leaves the solver.
    if (!detail::all_finite(theta)) theta = theta_start;
    if (!detail::all_finite(dev_c)) dev_c.setZero();
    theta_dot_c.setZero();
    out.ik_velocity.setZero();
    out.command_position = theta + dev_c;
    flags.numerical_failure = true;
  }
  out.ik_position = theta;
  out.command_velocity = theta_dot_c;
}

/// The period's status from its flags: Degraded at an orientation singularity, a numerical
/// failure, a retreat, or a damped solve with max eps above degraded_error [w]; else Limited when
/// a limit shaped it; else Ok.
template <typename Scalar>
StepStatus period_status(const StepFlags& f, Scalar max_eps, Scalar degraded_error) {
  if (f.orientation_singular || f.numerical_failure || f.retreating ||
      (f.damped && max_eps > degraded_error)) {
    return StepStatus::Degraded;
  }
  if (f.velocity_limited || f.position_limited || f.task_scaled) return StepStatus::Limited;
  return StepStatus::Ok;
}

/// Whether both references are still: no twist, and positions and rotations as `last` to `tol`
/// (m, rad, rotation-matrix entries) while `have_last`. Stores them in `last`.
template <typename Scalar>
bool references_still(const std::array<PoseReference<Scalar>, 2>& reference,
                      std::array<PoseReference<Scalar>, 2>& last, bool have_last, Scalar tol) {
  bool held = have_last;
  for (int k = 0; k < 2; ++k) {
    const PoseReference<Scalar>& r = reference[k];
    const PoseReference<Scalar>& l = last[k];
    held = held && !(r.linear_velocity.cwiseAbs().maxCoeff() > tol) &&
           !(r.angular_velocity.cwiseAbs().maxCoeff() > tol) && same_pose(r, l, tol);
  }
  last = reference;
  return held;
}

/// One period of the retreat out of a limit trap: theta toward `target` at recovery.retreat_gain,
/// position limits per joint, then one scaling to the speed limits (the direction kept).
/// offset(theta, target, v) writes v = target - theta (a continuous joint toward the nearest turn
/// of its target); correct(rate) may change that joint rate before the limits (the relative-first
/// law keeps the relative pose with it); `rate` and `scratch` are workspace. Returns the distance
/// left, max over joints [rad] or [m].
template <int NJ, typename Scalar, typename Offset, typename Correct>
Scalar retreat_period(const JointLimits<NJ, Scalar>& limits, const RecoveryParams& recovery,
                      Scalar dt, const Eigen::Matrix<Scalar, NJ, 1>& target, Offset&& offset,
                      Correct&& correct, Eigen::Matrix<Scalar, NJ, 1>& theta,
                      Eigen::Matrix<Scalar, NJ, 1>& rate, Eigen::Matrix<Scalar, NJ, 1>& scratch,
                      StepFlags& flags) {
  offset(theta, target, rate);
  rate *= Scalar(recovery.retreat_gain);
  correct(rate);
  limits.clamp_rate(theta, dt, rate, flags);
  limits.step(theta, dt, rate, scratch);
  offset(theta, target, scratch);
  return theta.size() == 0 ? Scalar(0) : scratch.cwiseAbs().maxCoeff();
}

}  // namespace eacik
