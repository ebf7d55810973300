// Stage 4, the joint limits, in one place: the rate box a (sub-)step may use, the limit-aware
// solve that keeps the law inside it (saturation in the null space), the step and the command
// held to the limits after rounding.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "eacik/errors.hpp"
#include "eacik/types.hpp"

namespace eacik {

namespace detail {
// Whether the last eval.solve() left the first task short of rank where every joint free does
// not (eval.short_of_rank(); false for an evaluation without it).
template <typename Eval>
auto short_of_rank(const Eval& e, int) -> decltype(bool(e.short_of_rank())) {
  return e.short_of_rank();
}
template <typename Eval>
bool short_of_rank(const Eval&, long) {
  return false;
}
}  // namespace detail

/// Limits beyond the URDF's.
struct LimitParams {
  /// Cap on every joint's speed [rad/s] or [m/s], on top of the URDF's velocity limits (a
  /// continuous joint without a URDF <limit> has none else).
  double max_joint_speed = std::numeric_limits<double>::infinity();
  /// Inside the solve, a saturated joint leaves it and the rest re-solve (Flacco, De Luca and
  /// Khatib, IEEE T-RO 31(3), 2015); false: the law's rate is only clamped afterwards, as the
  /// paper does (uniform speed scaling, per-joint position clamps).
  bool saturate_in_solve = true;

  /// Throws ParameterError naming the first bad field.
  template <typename Scalar = double>
  void validate() const {
    detail::require_limit<Scalar>("limits.max_joint_speed", max_joint_speed);
  }
};

/// What the limit-aware solve did at one evaluation.
template <typename Scalar>
struct SaturationReport {
  int saturated = 0;  ///< joints held at a bound
  Scalar scale = 1;   ///< smallest task scaling applied (1: the full task rate) [-]
  /// A joint was held at a position bound, or the task's scale was set by a joint's position
  /// bound (a joint at its limit that the task pushes outward, with no joint to spare).
  bool position = false;
  bool speed = false;  ///< a joint was held at its speed limit
};

/// Position and speed limits of NJ joints (Dynamic allowed) and the operations that keep a rate,
/// a step and a command inside them.
template <int NJ, typename Scalar>
class JointLimits {
 public:
  using JointVector = Eigen::Matrix<Scalar, NJ, 1>;

  JointLimits() = default;
  /// lower <= upper [rad] or [m] (infinite for continuous joints), vmax > 0 [rad/s] or [m/s].
  JointLimits(const JointVector& lower, const JointVector& upper, const JointVector& vmax)
      : lower_(lower), upper_(upper), vmax_(vmax) {}

  const JointVector& lower() const { return lower_; }  ///< [rad] or [m]
  const JointVector& upper() const { return upper_; }  ///< [rad] or [m]
  const JointVector& speed() const { return vmax_; }   ///< [rad/s] or [m/s]
  int size() const { return int(lower_.size()); }      ///< joints

  /// 1 + sqrt(eps): the rounding a step to the speed limit may carry (1 + 1.5e-8 in double).
  static Scalar speed_slack() { return Scalar(1) + std::sqrt(Eigen::NumTraits<Scalar>::epsilon()); }

  /// The rates a step of h [s] from theta may take: within the speed limits, and none that would
  /// cross a position limit within the step (a joint at or past one: 0 outward).
  void rate_box(const JointVector& theta, Scalar h, JointVector& lo, JointVector& hi) const {
    hi = ((upper_ - theta) / h).cwiseMin(vmax_).cwiseMax(Scalar(0));
    lo = ((lower_ - theta) / h).cwiseMax(-vmax_).cwiseMin(Scalar(0));
  }

  /// The paper's limits, after the solve: per joint, no rate that would cross a position limit
  /// within the step of h; then a uniform scaling to the speed limits, which keeps the direction
  /// of the joint motion. Also the last guard of the limit-aware solve (a no-op on its result).
  void clamp_rate(const JointVector& theta, Scalar h, JointVector& rate, StepFlags& f) const {
    const int n = size();
    // Vectorized tests first (no limit is near in most periods), then the joints concerned. For
    // finite a and b, a > b exactly when a - b > 0; an infinite limit gives -inf there.
    const Scalar crossing =
        n == 0 ? Scalar(0)
               : (h * rate - (upper_ - theta)).cwiseMax((lower_ - theta) - h * rate).maxCoeff();
    if (crossing > Scalar(0)) {
      for (int i = 0; i < n; ++i) {
        const Scalar hi = (upper_[i] - theta[i]) / h, lo = (lower_[i] - theta[i]) / h;
        if (rate[i] > hi) {
          rate[i] = std::max(hi, Scalar(0));
          f.position_limited = true;
        } else if (rate[i] < lo) {
          rate[i] = std::min(lo, Scalar(0));
          f.position_limited = true;
        }
      }
    }
    if (n == 0 || !((rate.cwiseAbs() - vmax_).maxCoeff() > Scalar(0))) return;
    Scalar scale = 1;
    for (int i = 0; i < n; ++i) {
      const Scalar r = std::abs(rate[i]);
      if (r > vmax_[i]) scale = std::min(scale, vmax_[i] / r);
    }
    if (scale < Scalar(1)) {
      rate *= scale;
      f.velocity_limited = true;
    }
  }

  /// theta += h rate for |rate| <= v_max, each joint's step held to v_max h speed_slack() after
  /// rounding, then theta held inside the position limits. `start` is scratch.
  void step(JointVector& theta, Scalar h, const JointVector& rate, JointVector& start) const {
    start = theta;
    theta += h * rate;
    // Where ulp(theta) is not small against v_max h (a continuous joint after many turns, above
    // all in float), the rounded sum can move a joint up to half an ulp further than h rate: the
    // next value back toward the start is then within v_max h (or the start itself). Excesses
    // within speed_slack() are left alone, so that ordinary periods keep their bits in double.
    const Scalar slack = speed_slack();
    if (size() > 0 && ((theta - start).cwiseAbs() - (h * slack) * vmax_).maxCoeff() > Scalar(0)) {
      for (int i = 0; i < size(); ++i) {
        if (std::abs(theta[i] - start[i]) > (h * slack) * vmax_[i]) {
          theta[i] = std::nextafter(theta[i], start[i]);
        }
      }
    }
    clamp_position(theta);
  }

  /// theta held inside the position limits.
  void clamp_position(JointVector& theta) const { theta = theta.cwiseMax(lower_).cwiseMin(upper_); }

  /// Joint i's command for the next period, from the last one sent: its move held to v_max dt
  /// (a drive following positions sees (theta_c - sent) / dt), its position inside the limits
  /// (velocity 0 there), its velocity within v_max. True when it was held.
  bool clamp_command(int i, Scalar sent, Scalar dt, Scalar& position, Scalar& velocity,
                     StepFlags& f) const {
    bool clamped = false;
    const Scalar move = position - sent, max_move = vmax_[i] * dt;
    if (std::abs(move) > max_move) {
      position = sent + (move > 0 ? max_move : -max_move);
      // As in step(): far from 0, the rounded sum can land half an ulp further.
      if (std::abs(position - sent) > max_move * speed_slack()) {
        position = std::nextafter(position, sent);
      }
      clamped = true;
      f.velocity_limited = true;
    }
    if (position > upper_[i] || position < lower_[i]) {
      position = std::min(std::max(position, lower_[i]), upper_[i]);
      velocity = 0;
      clamped = true;
      f.position_limited = true;
    }
    if (std::abs(velocity) > vmax_[i]) {
      velocity = velocity > 0 ? vmax_[i] : -vmax_[i];
      f.velocity_limited = true;
    }
    return clamped;
  }

 private:
  JointVector lower_, upper_, vmax_;
};

/// The limit-aware solve (saturation in the null space, Flacco, De Luca and Khatib 2015): a joint
/// whose rate leaves its box leaves the solve, held at the bound it crossed, and the task is
/// solved again with the others; where no set of free joints reaches the task rate, the task is
/// scaled (its direction kept) by the largest factor that fits. Joints are grouped by task: one
/// group for a law that couples the arms (EAC-IK's reduced system), one per arm for laws that
/// solve the arms apart (ZNN, DLS with the torso given), each with its own scaling. At most one
/// pass per joint (and one more solve where a hold leaves the law's first task short of rank),
/// no allocation, deterministic. Released joints come back at the next evaluation, which starts
/// with every joint free. With `stuck_first` (the relative-first law, whose relative task must
/// hold), three rules more: a joint outside its box at every task scale is held first; only a
/// set that fits at some scale can be the best one, and where none does, the joints held at a
/// position bound stay held and those at a speed bound come back; and a hold after which the
/// evaluation reports its first task short of rank (eval.short_of_rank()) ends the search as
/// too few free joints do.
template <int NJ, typename Scalar>
class SaturatedSolve {
 public:
  using JointVector = Eigen::Matrix<Scalar, NJ, 1>;

  SaturatedSolve() = default;
  /// Joints of speed limits vmax in `groups` groups: group 0 is [0, split), group 1 [split, n)
  /// (groups = 2); `rows` is the task rows of one group (fewer free joints than that: the task
  /// cannot be reached).
  /// With `stuck_first`, a joint outside its box at every task scale is held before the joint
  /// that sets the scale (below).
  SaturatedSolve(const JointVector& vmax, int groups, int split, int rows, bool stuck_first = false)
      : groups_(groups), rows_(rows), stuck_first_(stuck_first), speed_(vmax) {
    const int n = int(vmax.size());
    begin_ = {0, groups == 2 ? split : n};
    end_ = {groups == 2 ? split : n, n};
    for (JointVector* v : {&free_, &fixed_, &best_free_, &best_fixed_, &task_}) v->setZero(n);
  }

  const JointVector& free() const { return free_; }    ///< 1: in the solve, 0: held
  const JointVector& fixed() const { return fixed_; }  ///< held joints' rates (0 elsewhere)

  /// Solves with `eval` inside the box [lo, hi]: eval.solve(free, fixed, rate) gives the law's
  /// rate with the held joints at `fixed` (null pointers when none is held: the plain law), and
  /// eval.task_part(task) the part of that rate that scales with the task rate. On return, rate
  /// lies in the box unless a rate was not finite (left to the caller).
  template <typename Eval>
  SaturationReport<Scalar> solve(const JointVector& lo, const JointVector& hi, Eval& eval,
                                 JointVector& rate) {
    SaturationReport<Scalar> report;
    eval.solve(nullptr, nullptr, rate);
    if (inside(rate, lo, hi) || !detail::all_finite(rate)) return report;
    const int n = int(rate.size());
    free_.setOnes();
    fixed_.setZero();
    std::array<Scalar, 2> scale{{1, 1}}, best{{-1, -1}};
    std::array<bool, 2> done{{false, false}};
    std::array<bool, 2> have_feasible{{false, false}};
    // Whether the best scale of a group was set by a position bound of its critical joint.
    std::array<bool, 2> best_at_position{{false, false}};
    // No free set of group g reaches the task: the best one found, with its scale. With
    // stuck_first_, where no set fits at any scale, the joints held at a position bound stay held
    // (a clamp after the solve would move them apart from the rest) and those held at a speed
    // bound come back, to the uniform speed scaling after the solve (it keeps the direction).
    const auto give_up = [&](int g) {
      const int b = begin_[g], m = end_[g] - begin_[g];
      if (stuck_first_ && !have_feasible[g]) {
        for (int i = b; i < end_[g]; ++i) {
          if (free_[i] == Scalar(0) && std::abs(fixed_[i]) >= speed_[i]) {
            free_[i] = 1;
            fixed_[i] = 0;
          }
        }
        scale[g] = 0;
      } else {
        free_.segment(b, m) = best_free_.segment(b, m);
        fixed_.segment(b, m) = best_fixed_.segment(b, m);
        scale[g] = best[g];
      }
      done[g] = true;
    };
    for (int pass = 0; pass < n; ++pass) {
      bool again = false;
      std::array<bool, 2> held_now{{false, false}};  // a joint of the group held in this pass
      bool have_task = false;
      for (int g = 0; g < groups_; ++g) {
        if (done[g]) continue;
        if (inside_group(g, rate, lo, hi)) {
          done[g] = true;
          continue;
        }
        if (!have_task) {
          eval.task_part(task_);
          have_task = true;
        }
        // rate = b + s a on the group's free joints: the largest s in [0, 1] that fits, and the
        // joint that limits it (getTaskScalingFactor of the reference).
        Scalar s_max = std::numeric_limits<Scalar>::infinity();
        Scalar s_min = -std::numeric_limits<Scalar>::infinity();
        int critical = -1;
        // With stuck_first_, a joint outside its box at every scale in [0, 1] (its excess comes
        // from the part of the rate that does not scale, such as the secondary input) is held
        // first, the one furthest out: the smallest upper scale may belong to a joint inside its
        // box, and holding that one at a bound moves it for nothing. The relative-first law asks
        // for it (its first solve at rest held five joints of a 6- and a 7-joint arm otherwise);
        // the other laws keep the reference algorithm's choice where a joint bounds the scale
        // inside [0, 1), and hold the stuck joint first elsewhere (below).
        int stuck = -1;
        Scalar stuck_excess = 0;
        for (int i = begin_[g]; i < end_[g]; ++i) {
          if (free_[i] == Scalar(0)) continue;
          const Scalar a = task_[i], b = rate[i] - scale[g] * a;
          const Scalar below = lo[i] - b, above = hi[i] - b;
          Scalar low = -std::numeric_limits<Scalar>::infinity();
          Scalar high = std::numeric_limits<Scalar>::infinity();
          if (a > Scalar(0)) {
            low = below / a;
            high = above / a;
          } else if (a < Scalar(0)) {
            low = above / a;
            high = below / a;
          } else if (below > Scalar(0) || above < Scalar(0)) {
            high = -std::numeric_limits<Scalar>::infinity();  // out of the box at any scale
          }
          if (high < s_max) {
            s_max = high;
            critical = i;
          }
          s_min = std::max(s_min, low);
          if (high < Scalar(0) || low > Scalar(1)) {
            const Scalar excess = std::max(rate[i] - hi[i], lo[i] - rate[i]);
            if (excess > stuck_excess) {
              stuck_excess = excess;
              stuck = i;
            }
          }
        }
        const Scalar fit = (s_min > s_max || !(s_max >= Scalar(0)) || s_min > Scalar(1))
                               ? Scalar(0)
                               : std::min(s_max, Scalar(1));
        // The reference algorithm's choice means something where the joint of the smallest upper
        // scale bounds the scale inside [0, 1): held at its bound, it lets the task scale further.
        // Elsewhere the part of the rate that does not scale is outside the box, and that joint
        // either is inside its box at every scale (held at a bound, it would move for nothing,
        // and the joints that make up for it carry the hands off their target) or is out at
        // every scale like others. The joint furthest out is held then, whatever the law: a
        // joint over its speed limit in the posture's null-space motion had two others held at
        // opposite bounds, the other way round every period (a two-period cycle of the IK state),
        // and a second joint pushed out by the compensation of the first could leave fewer free
        // joints than task rows, and the solve fell back to the task scaled to zero.
        if ((stuck_first_ || !(s_max >= Scalar(0) && s_max < Scalar(1))) && stuck >= 0) {
          critical = stuck;
        }
        // The bound the critical joint crosses (or the nearer one, when neither is crossed at
        // this scale): where it is held, and what sets the scale.
        const bool up =
            critical >= 0 && (rate[critical] > hi[critical] ||
                              (rate[critical] >= lo[critical] && task_[critical] > Scalar(0)));
        // With stuck_first_, only a set that fits at some scale in [0, 1] may be the best: the
        // rate of one outside its box at every scale would be clamped joint by joint after the
        // solve, and the law's first task with it.
        const bool feasible = !(s_min > s_max || !(s_max >= Scalar(0)) || s_min > Scalar(1));
        const bool record =
            stuck_first_ ? feasible && (fit > best[g] || !have_feasible[g]) : fit > best[g];
        if (feasible) have_feasible[g] = true;
        if (record) {
          best[g] = fit;
          // A position bound where the box edge is inside the speed limit, (limit - theta)/h.
          best_at_position[g] =
              critical >= 0 && std::abs(up ? hi[critical] : lo[critical]) < speed_[critical];
          best_free_.segment(begin_[g], end_[g] - begin_[g]) =
              free_.segment(begin_[g], end_[g] - begin_[g]);
          best_fixed_.segment(begin_[g], end_[g] - begin_[g]) =
              fixed_.segment(begin_[g], end_[g] - begin_[g]);
        }
        if (critical < 0) {
          done[g] = true;  // nothing free is left to hold
          continue;
        }
        // Hold the critical joint at that bound.
        free_[critical] = 0;
        fixed_[critical] = up ? hi[critical] : lo[critical];
        int left = 0;
        for (int i = begin_[g]; i < end_[g]; ++i) left += free_[i] != Scalar(0) ? 1 : 0;
        if (left < rows_) give_up(g);
        held_now[g] = true;
        again = true;
      }
      if (!again) break;
      eval.solve(&free_, &fixed_, rate);
      if (!detail::all_finite(rate)) return report;
      if (stuck_first_ && detail::short_of_rank(eval, 0)) {
        // The joint held last left the first task short of rank (a law with a task that must
        // hold, SyncLaw's relative one): as when too few joints are free.
        for (int g = 0; g < groups_; ++g) {
          if (held_now[g] && !done[g]) give_up(g);
        }
        eval.solve(&free_, &fixed_, rate);
        if (!detail::all_finite(rate)) return report;
      }
      if (scale[0] < Scalar(1) || (groups_ == 2 && scale[1] < Scalar(1))) {
        eval.task_part(task_);
        for (int g = 0; g < groups_; ++g) {
          if (scale[g] < Scalar(1)) {
            rate.segment(begin_[g], end_[g] - begin_[g]) -=
                (Scalar(1) - scale[g]) * task_.segment(begin_[g], end_[g] - begin_[g]);
          }
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      if (free_[i] != Scalar(0)) continue;
      ++report.saturated;
      (std::abs(fixed_[i]) >= speed_[i] ? report.speed : report.position) = true;
    }
    report.scale = std::min(scale[0], scale[1]);
    for (int g = 0; g < groups_; ++g) {
      if (scale[g] < Scalar(1) && best_at_position[g]) report.position = true;
    }
    return report;
  }

 private:
  static bool inside(const JointVector& rate, const JointVector& lo, const JointVector& hi) {
    return rate.size() == 0 || !((rate - hi).cwiseMax(lo - rate).maxCoeff() > Scalar(0));
  }
  bool inside_group(int g, const JointVector& rate, const JointVector& lo,
                    const JointVector& hi) const {
    for (int i = begin_[g]; i < end_[g]; ++i) {
      if (rate[i] > hi[i] || rate[i] < lo[i]) return false;
    }
    return true;
  }

  int groups_ = 1, rows_ = 3;
  bool stuck_first_ = false;
  std::array<int, 2> begin_{{0, 0}}, end_{{0, 0}};
  JointVector free_, fixed_, best_free_, best_fixed_, task_, speed_;
};

/// Stage 4 for one evaluation at theta and a step of h [s]: the limit-aware solve of `eval`
/// inside the rate box of `limits` (the law alone, eval.solve(nullptr, nullptr, rate), where
/// `in_solve` is false: the paper's configuration), a non-finite rate replaced by zero
/// (numerical_failure), the limits' flags, and the rate clamped to the limits (the paper's
/// limits after the solve; after the limit-aware solve, only a guard). lo, hi: workspace.
template <int NJ, typename Scalar, typename Eval>
SaturationReport<Scalar> solve_within_limits(bool in_solve, const JointLimits<NJ, Scalar>& limits,
                                             SaturatedSolve<NJ, Scalar>& saturation,
                                             const Eigen::Matrix<Scalar, NJ, 1>& theta, Scalar h,
                                             Eval& eval, Eigen::Matrix<Scalar, NJ, 1>& lo,
                                             Eigen::Matrix<Scalar, NJ, 1>& hi,
                                             Eigen::Matrix<Scalar, NJ, 1>& rate, StepFlags& flags) {
  SaturationReport<Scalar> report;
  if (in_solve) {
    limits.rate_box(theta, h, lo, hi);
    report = saturation.solve(lo, hi, eval, rate);
  } else {
    eval.solve(nullptr, nullptr, rate);
  }
  if (!detail::all_finite(rate)) {
    rate.setZero();
    flags.numerical_failure = true;
  }
  flags.position_limited = flags.position_limited || report.position;
  flags.velocity_limited = flags.velocity_limited || report.speed;
  flags.task_scaled = flags.task_scaled || report.scale < Scalar(1);
  limits.clamp_rate(theta, h, rate, flags);
  return report;
}

}  // namespace eacik
