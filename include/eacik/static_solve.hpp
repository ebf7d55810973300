// The static solve: both arms brought onto given poses by a damped Newton iteration inside the
// position limits, for a start configuration (not real-time).
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>

#include "eacik/decompositions.hpp"
#include "eacik/eac.hpp"
#include "eacik/errors.hpp"
#include "eacik/kinematics.hpp"
#include "eacik/orientation.hpp"
#include "eacik/params.hpp"
#include "eacik/types.hpp"

namespace eacik {

/// Outcome of solve_static().
struct StaticSolveResult {
  bool converged = false;               ///< both arms within tolerance
  int iterations = 0;                   ///< iterations used
  std::array<double, 2> error{{0, 0}};  ///< final weighted error norm per arm [w]
  std::string message;                  ///< why it failed (empty when converged)
};

/// Options of solve_static().
struct StaticSolveOptions {
  double tolerance = 1e-10;  ///< weighted error norm to reach per arm [w] (see defaults())
  int max_iterations = 500;  ///< Newton iterations at most
  double damping = 1e-4;     ///< damping of the per-arm least-squares step [-]
  double max_step = 0.2;     ///< largest joint change per iteration [rad] or [m]

  /// Rounding units of Scalar below which solve_static() does not ask its errors to go [-].
  static constexpr double kRoundingUnits = 16;

  /// The options a solver in Scalar uses by default: a tolerance of 1e-10, or kRoundingUnits
  /// rounding units of a coarser Scalar (1.9e-6 in float, whose rounding leaves Newton's error
  /// near 1e-7 on a robot of a metre's reach, so that 1e-10 is never reached).
  template <typename Scalar>
  static StaticSolveOptions defaults() {
    StaticSolveOptions o;
    o.tolerance = std::max(1e-10, kRoundingUnits * double(Eigen::NumTraits<Scalar>::epsilon()));
    return o;
  }
};

namespace detail {
// One arm's Newton step dq inside [lo, hi] (lo <= 0 <= hi): a joint whose step leaves the box
// leaves the least-squares solve, held at the bound it crosses, and the others solve again (at
// most one pass per joint); then the whole step is scaled to max_step.
template <typename J, typename Vec>
void limited_newton_step(const Eigen::MatrixBase<J>& J1,
                         const Eigen::Matrix<typename Vec::Scalar, 6, 1>& E, const Vec& lo,
                         const Vec& hi, typename Vec::Scalar damping2,
                         typename Vec::Scalar max_step, Vec& dq) {
  using Scalar = typename Vec::Scalar;
  using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
  const Eigen::Index n = J1.cols();
  Vec held = Vec::Zero(n), free = Vec::Ones(n);
  typename J::PlainObject Jw = J1;
  for (Eigen::Index pass = 0; pass <= n; ++pass) {
    Matrix6 A = Jw * Jw.transpose();
    A.diagonal().array() += damping2;
    const Eigen::Matrix<Scalar, 6, 1> r = E - J1 * held;
    Eigen::LDLT<Matrix6> f;
    ldlt_factor<Scalar, 6>(A, f);
    dq = held + Jw.transpose() * ldlt_solved<Scalar, 6, 1>(f, r);
    Eigen::Index worst = -1;
    Scalar excess = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (free[i] == Scalar(0)) continue;
      const Scalar e = std::max(dq[i] - hi[i], lo[i] - dq[i]);
      if (e > excess) {
        excess = e;
        worst = i;
      }
    }
    if (worst < 0) break;
    free[worst] = 0;
    held[worst] = dq[worst] > hi[worst] ? hi[worst] : lo[worst];
    Jw.col(worst).setZero();
  }
  dq = dq.cwiseMax(lo).cwiseMin(hi);
  const Scalar biggest = n == 0 ? Scalar(0) : dq.cwiseAbs().maxCoeff();
  if (biggest > max_step) dq *= max_step / biggest;
}
}  // namespace detail

/// Brings both arms onto the poses `left`, `right` (base frame) at torso position qb, from (and
/// into) q_left, q_right, inside the arms' position limits: a damped Newton iteration whose steps
/// hold the joints that would leave their limits (as the limit-aware solve does) and solve again
/// with the rest. Errors weighted by params.task's mp and ma; references checked against
/// params.input_limit. Not real-time: it allocates. A failure is a message, never an exception.
template <int NB, int NA, typename Scalar>
StaticSolveResult solve_static(
    const DualArmKinematics<NB, NA, Scalar>& kin, const SolverParams& params,
    const Eigen::Matrix<Scalar, NB, 1>& qb, const PoseReference<Scalar>& left,
    const PoseReference<Scalar>& right, Eigen::Matrix<Scalar, NA, 1>& q_left,
    Eigen::Matrix<Scalar, NA, 1>& q_right,
    const StaticSolveOptions& options = StaticSolveOptions::defaults<Scalar>()) {
  using ArmVector = Eigen::Matrix<Scalar, NA, 1>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  StaticSolveResult result;
  const int nb = kin.nb();
  const std::array<int, 2> na{{kin.na(0), kin.na(1)}};
  const auto count = [](const char* what, Eigen::Index got, int want, const char* of) {
    return "solve_static: " + std::string(what) + " has " + std::to_string(got) + " values, " + of +
           " has " + std::to_string(want) + " joints";
  };
  // The first fault found, as the step's input check reports it.
  if (qb.size() != nb) {
    result.message = count("the torso position", qb.size(), nb, "the torso");
  } else if (q_left.size() != na[0]) {
    result.message = count("q_left", q_left.size(), na[0], "the left arm");
  } else if (q_right.size() != na[1]) {
    result.message = count("q_right", q_right.size(), na[1], "the right arm");
  } else if (!qb.allFinite()) {
    result.message = "solve_static: the torso position is not finite";
  } else if (!q_left.allFinite()) {
    result.message = "solve_static: q_left is not finite";
  } else if (!q_right.allFinite()) {
    result.message = "solve_static: q_right is not finite";
  }
  if (!result.message.empty()) return result;
  // Options a NaN or a negative count would turn into a false success or a misleading message.
  const auto bad_option = [&](const char* name, double value) {
    result.message = "solve_static: options." + std::string(name) + " = " +
                     detail::round_trip(value) +
                     " is invalid (tolerance and damping: finite, >= 0; max_step: finite, > 0; "
                     "max_iterations: >= 0)";
    return result;
  };
  if (!(options.tolerance >= 0) || !std::isfinite(options.tolerance)) {
    return bad_option("tolerance", options.tolerance);
  }
  if (options.max_iterations < 0) return bad_option("max_iterations", options.max_iterations);
  if (!(options.damping >= 0) || !std::isfinite(options.damping)) {
    return bad_option("damping", options.damping);
  }
  if (!(options.max_step > 0) || !std::isfinite(options.max_step)) {
    return bad_option("max_step", options.max_step);
  }
  const Scalar limit = Scalar(params.input_limit);
  if (!detail::bounded(qb, limit)) {
    result.message = std::string("solve_static: ") + to_string(InputFault::TorsoPosition);
    return result;
  }
  const std::array<const PoseReference<Scalar>*, 2> ref{{&left, &right}};
  for (int k = 0; k < 2; ++k) {
    if (const InputFault f = detail::check_reference(*ref[k], k, limit); f != InputFault::None) {
      result.message = std::string("solve_static: ") + to_string(f);
      return result;
    }
  }
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  const Scalar mp = Scalar(params.task.position_weight),
               ma = Scalar(params.task.orientation_weight);
  const std::array<ArmVector*, 2> q{{&q_left, &q_right}};
  for (int k = 0; k < 2; ++k) *q[k] = q[k]->cwiseMax(kin.arm_lower(k)).cwiseMin(kin.arm_upper(k));
  ArmVector dq, lo, hi;
  for (int it = 0; it <= options.max_iterations; ++it) {
    kin.compute(qb, q_left, q_right, tl, tr);
    bool done = true;
    for (int k = 0; k < 2; ++k) {
      auto& t = k == 0 ? tl : tr;
      // Rotation-vector error for the Newton step, whatever the solver's convention.
      const Vector6 E = pose_error<RotationVector, Scalar>(ref[k]->position, ref[k]->rotation,
                                                           t.position, t.rotation);
      result.error[k] = double(weighted_norm<Scalar>(E, mp, ma));
      if (result.error[k] > options.tolerance) done = false;
      if (it == options.max_iterations) continue;
      lo = kin.arm_lower(k) - *q[k];
      hi = kin.arm_upper(k) - *q[k];
      detail::limited_newton_step(t.jacobian.rightCols(na[k]), E, lo, hi,
                                  Scalar(options.damping * options.damping),
                                  Scalar(options.max_step), dq);
      *q[k] = (*q[k] + dq).cwiseMax(kin.arm_lower(k)).cwiseMin(kin.arm_upper(k));
    }
    result.iterations = it;
    if (done) {
      result.converged = true;
      return result;
    }
  }
  // Every digit: an error a rounding above the tolerance must not read as equal to it.
  std::string why = "solve_static: did not converge in " + std::to_string(options.max_iterations) +
                    " iterations (left error " + detail::round_trip(result.error[0]) +
                    ", right error " + detail::round_trip(result.error[1]) + ", tolerance " +
                    detail::round_trip(options.tolerance) + "): ";
  // Errors left at the Scalar's rounding, against a tolerance below it, are not a reach problem:
  // say what is. (Errors above that floor are, or too few iterations, whatever the tolerance.)
  const double rounding_floor =
      StaticSolveOptions::kRoundingUnits * double(Eigen::NumTraits<Scalar>::epsilon());
  if (options.tolerance < rounding_floor &&
      std::max(result.error[0], result.error[1]) <= rounding_floor) {
    const char* scalar = std::is_same_v<Scalar, float>    ? "float"
                         : std::is_same_v<Scalar, double> ? "double"
                                                          : "Scalar";
    why += "both errors are within " + detail::round_trip(StaticSolveOptions::kRoundingUnits) +
           " rounding units of " + scalar + " (" + detail::round_trip(rounding_floor) +
           "), where rounding, not reach, stops them; ask for at least that "
           "(StaticSolveOptions::defaults<" +
           scalar + ">() has " +
           detail::round_trip(StaticSolveOptions::defaults<Scalar>().tolerance) + ")";
  } else {
    why += "pose out of reach, blocked by joint limits, or max_iterations too small";
  }
  // The torso is given, not solved: one outside its limits (degrees for radians, say) moves the
  // shoulders where the poses may not be reachable.
  for (int i = 0; i < nb; ++i) {
    if (qb[i] < kin.torso_lower()[i] || qb[i] > kin.torso_upper()[i]) {
      why += "; note: torso joint '" + kin.torso_names()[static_cast<std::size_t>(i)] + "' is at " +
             detail::round_trip(qb[i]) + ", outside its limits [" +
             detail::round_trip(kin.torso_lower()[i]) + ", " +
             detail::round_trip(kin.torso_upper()[i]) + "]";
      break;
    }
  }
  result.message = why;
  return result;
}

}  // namespace eacik
