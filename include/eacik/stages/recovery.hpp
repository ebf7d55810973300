// Stage 5b, the way out of a limit trap: a first-order solve cannot leave some configurations
// where a joint is held at a position limit (an arm straight against its elbow limit, where the
// task has no first-order direction that bends it; a non-redundant arm on another IK branch than
// the target's, behind a limit), nor some singular ones off a reachable target (an arm left
// straight by a target past its reach). When the references and the torso hold still, the error
// stops falling and, for `stall_time`, a joint stays held at a position limit or the references
// are ones a remembered configuration tracked (so reachable), the arm retreats in joint
// space toward the configuration that tracked the references now commanded, when they were held
// still before (RetreatTargets; else the last configuration that tracked any, else the posture
// target), then the task resumes from there. With the relative-first law the joint-space motion
// is corrected by the relative task, so that the hands' relative pose is held on the way
// (`keep_relative`). One retreat per still target: the next needs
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
  /// With the relative-first law (SyncIk): the retreat keeps the hands' relative pose, its joint
  /// motion corrected by the relative task (the strict solve without the mean task); other laws
  /// ignore it.
  bool keep_relative = true;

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
  /// joint was held at a position limit or the references are known reachable
  /// (RetreatTargets::tracked). `arrived`: every joint within retreat_tolerance of the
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

  /// The stage after a period that started at q with these inputs (the references, the torso as
  /// `key` of `targets`): remembers q in `targets` where the period tracked (max eps at its start
  /// within stall_error, no joint held at a position limit, no retreat), and counts the period
  /// toward a stall where a joint was held at a position limit or a remembered configuration
  /// tracked these references (they are reachable: an error that stays is a trap even with no
  /// joint held, as for a singular arm). `gap`: the retreat's distance left, max over joints
  /// [rad] or [m] (inf when none). True when a retreat starts with the next period.
  template <typename Targets>
  bool end_period(Targets& targets, const typename Targets::Joints& q,
                  const typename Targets::References& refs, const typename Targets::Key& key,
                  bool still, Scalar eps_max, const StepFlags& flags, Scalar gap, Scalar dt) {
    const bool small = !(eps_max > Scalar(p_.stall_error));
    const bool trapped = flags.position_limited || (still && !small && targets.tracked(refs, key));
    targets.record(q, refs, key, small && !flags.retreating && !flags.position_limited, still);
    return update(still, eps_max, trapped, gap <= Scalar(p_.retreat_tolerance), dt);
  }

 private:
  RecoveryParams p_;
  bool retreating_ = false;
  bool armed_ = true;
  Scalar stalled_ = 0;  // how long the stall has lasted [s]
  Scalar elapsed_ = 0;  // how long the retreat has lasted [s]
  Scalar start_ = 0;    // the error at the stall window's start [w]
};

/// Where a retreat goes. A target reachable on another IK branch is tracked there, so the last
/// configuration that tracked any references can lie on the far side of the trap met on the way
/// back; the configuration that tracked the references now commanded does not. Kept: for each of
/// the last kHolds holds (references and torso key still), the last configuration that tracked
/// it; and the last configuration that tracked anything. NJ joints, a key of NK entries (the
/// given torso; none where the torso is solved). No allocation after resize().
template <int NJ, int NK, typename Scalar>
class RetreatTargets {
 public:
  static constexpr int kHolds = 8;  ///< holds remembered (the oldest is forgotten first)
  using Joints = Eigen::Matrix<Scalar, NJ, 1>;
  using Key = Eigen::Matrix<Scalar, NK, 1>;
  using References = std::array<PoseReference<Scalar>, 2>;

  /// n joints, a key of nk entries (allocates).
  void resize(int n, int nk) {
    last_.setZero(n);
    for (Hold& h : holds_) {
      h.q.setZero(n);
      h.key.setZero(nk);
    }
    clear();
  }
  /// Forget everything (a reset of the solver).
  void clear() {
    have_last_ = false;
    count_ = 0;
    head_ = 0;
  }

  /// After a period that started at q with these inputs. `tracked`: the period tracked them (max
  /// eps within recovery.stall_error, no joint held at a position limit); `still`: they held
  /// still through it.
  void record(const Joints& q, const References& refs, const Key& key, bool tracked, bool still) {
    if (!tracked) return;
    last_ = q;
    have_last_ = true;
    if (!still) return;
    int slot = find(refs, key);
    if (slot < 0) {
      head_ = count_ == 0 ? 0 : (head_ + 1) % kHolds;
      count_ = std::min(count_ + 1, kHolds);
      slot = head_;
      for (std::size_t k = 0; k < 2; ++k) {
        holds_[std::size_t(slot)].refs[k] = Pose{refs[k].position, refs[k].rotation};
      }
      holds_[std::size_t(slot)].key = key;
    }
    holds_[std::size_t(slot)].q = q;
  }

  /// Whether a configuration that tracked these inputs while they held still is remembered: the
  /// references are reachable, so an error that stays above stall_error there is a trap even
  /// with no joint held at a limit (a singular arm).
  bool tracked(const References& refs, const Key& key) const { return find(refs, key) >= 0; }

  /// The retreat's target for these inputs: the configuration that tracked them while they held
  /// still, else the last one that tracked any, else `fallback` (the posture target).
  const Joints& target(const References& refs, const Key& key, const Joints& fallback) const {
    const int slot = find(refs, key);
    if (slot >= 0) return holds_[std::size_t(slot)].q;
    return have_last_ ? last_ : fallback;
  }

 private:
  // A reference's pose without its velocities, which a hold does not compare.
  struct Pose {
    Eigen::Matrix<Scalar, 3, 1> position;  // [m]
    Eigen::Matrix<Scalar, 3, 3> rotation;
  };
  struct Hold {
    Joints q;
    std::array<Pose, 2> refs;  // the poses held still
    Key key;
  };
  // The hold with these inputs to kSame (m, rotation-matrix entries, the key's units), or -1.
  int find(const References& refs, const Key& key) const {
    const Scalar tol = kSame;
    for (int i = 0; i < count_; ++i) {
      const Hold& h = holds_[std::size_t(i)];
      bool same = true;
      for (Eigen::Index j = 0; j < key.size(); ++j)
        same = same && !(std::abs(key[j] - h.key[j]) > tol);
      for (std::size_t k = 0; k < 2; ++k) same = same && same_pose(refs[k], h.refs[k], tol);
      if (same) return i;
    }
    return -1;
  }
  // The same hold: inputs equal to 1e-6 (m, rotation-matrix entries, rad or m of the torso), far
  // above the rounding of a held reference and far below any motion between holds.
  static constexpr double kSame = 1e-6;

  std::array<Hold, kHolds> holds_;
  Joints last_;
  bool have_last_ = false;
  int count_ = 0, head_ = 0;
};

}  // namespace eacik
