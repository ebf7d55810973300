// Stage 5b, the way out of a limit trap: a first-order solve cannot leave some configurations
// where a joint is held at a position limit (an arm straight against its elbow limit, where the
// task has no first-order direction that bends it; a non-redundant arm on another IK branch than
// the target's, behind a limit). When the references and the torso hold still, the error stops
// falling and a joint stays held at a position limit for `stall_time`, the arm retreats in joint
// space toward the last configuration that tracked its references (the posture target before
// there is one), then the task resumes from there. One retreat per still target: the next needs
// the references or the torso to move first, so that an unreachable target held still gives one
// retreat, not a cycle of them.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>

#include "eacik/errors.hpp"
#include "eacik/types.hpp"

namespace eacik {

/// When and how the solver leaves a limit trap.
struct RecoveryParams {
  bool enabled = true;        ///< retreat from limit traps (the paper's configuration: false)
  double stall_time = 0.3;    ///< stalled this long with a joint held at a position limit [s]
  double stall_error = 1e-4;  ///< a stall needs max eps above this [w]
  double progress = 0.05;  ///< a fall of the error by this fraction per stall_time is progress [-]
  double retreat_gain = 3.0;  ///< joint-space gain of the retreat [1/s]
  /// The retreat ends when every joint is this close to its target [rad] or [m].
  double retreat_tolerance = 0.05;
  double retreat_time = 3.0;  ///< ... or after this long [s]

  /// Throws ParameterError naming the first bad field.
  template <typename Scalar = double>
  void validate() const {
    detail::require_positive<Scalar>("recovery.stall_time", stall_time);
    detail::require_non_negative<Scalar>("recovery.stall_error", stall_error);
    detail::require_non_negative<Scalar>("recovery.progress", progress);
    if (progress >= 1.0) detail::fail_parameter("recovery.progress", progress, "must be below 1");
    detail::require_positive<Scalar>("recovery.retreat_gain", retreat_gain);
    detail::require_positive<Scalar>("recovery.retreat_tolerance", retreat_tolerance);
    detail::require_positive<Scalar>("recovery.retreat_time", retreat_time);
  }
};

/// The stall detector and the retreat's state (no allocation after construction).
template <typename Scalar>
class StallRecovery {
 public:
  StallRecovery() = default;
  explicit StallRecovery(const RecoveryParams& p) : p_(p) {}

  bool retreating() const { return retreating_; }  ///< the arm is on its way back

  /// Back to the start state (a reset of the solver).
  void reset() {
    retreating_ = false;
    armed_ = true;
    stalled_ = 0;
    elapsed_ = 0;
    start_ = 0;
  }

  /// After a period of dt [s] with the given inputs: `still` when the references and the torso
  /// held still through it, eps_max the largest weighted error at its start [w], `held` when a
  /// joint was held at a position limit. `arrived`: every joint within retreat_tolerance of the
  /// retreat's target. True when a retreat starts with the next period.
  bool update(bool still, Scalar eps_max, bool held, bool arrived, Scalar dt) {
    if (!p_.enabled) return false;
    if (!still) {
      armed_ = true;
      stalled_ = 0;
    }
    if (retreating_) {
      elapsed_ += dt;
      if (arrived || elapsed_ >= Scalar(p_.retreat_time)) {
        retreating_ = false;
        stalled_ = 0;
      }
      return false;
    }
    if (!still || !armed_ || !held || !(eps_max > Scalar(p_.stall_error))) {
      stalled_ = 0;
      return false;
    }
    if (stalled_ == 0) {
      start_ = eps_max;  // the window's first error
      stalled_ = dt;
      return false;
    }
    stalled_ += dt;
    if (stalled_ < Scalar(p_.stall_time)) return false;
    if (eps_max < start_ * (Scalar(1) - Scalar(p_.progress))) {
      start_ = eps_max;  // progress over the window: a new window
      stalled_ = dt;
      return false;
    }
    retreating_ = true;
    armed_ = false;
    elapsed_ = 0;
    return true;
  }

 private:
  RecoveryParams p_;
  bool retreating_ = false;
  bool armed_ = true;
  Scalar stalled_ = 0;  // how long the stall has lasted [s]
  Scalar elapsed_ = 0;  // how long the retreat has lasted [s]
  Scalar start_ = 0;    // the error at the stall window's start [w]
};

}  // namespace eacik
