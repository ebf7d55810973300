// Stage 3, the law that turns the tasks' errors into joint rates: what every law sees at one
// evaluation, and what it reports. The laws are policies (law_eac.hpp, law_znn.hpp,
// law_dls.hpp); a new one is a new header with a class of the same shape (docs/solver.md).
#pragma once

#include <Eigen/Core>

#include <array>
#include <type_traits>
#include <utility>

#include "eacik/stages/secondary.hpp"
#include "eacik/stages/task.hpp"

namespace eacik {

/// Both hands' poses, their references and their geometric arm Jacobians at one evaluation, for
/// a law that reads them (one with `static constexpr bool kPoses = true`). Base frame.
template <int NA, typename Scalar>
struct HandPoses {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  using ArmJacobian = Eigen::Matrix<Scalar, 6, NA>;
  std::array<Vector3, 2> position;       ///< tool positions [m]
  std::array<Matrix3, 2> rotation;       ///< tool rotations
  std::array<Vector3, 2> ref_position;   ///< references at this time [m]
  std::array<Matrix3, 2> ref_rotation;   ///< references at this time
  std::array<Vector3, 2> ref_linear;     ///< reference linear velocities [m/s]
  std::array<Vector3, 2> ref_angular;    ///< reference angular velocities [rad/s]
  std::array<Vector6, 2> torso_twist;    ///< tool twists from the torso's rate ([m/s], [rad/s])
  std::array<ArmJacobian, 2> geometric;  ///< arm columns of the geometric Jacobians
  /// The same with held joints' columns zeroed (set only while joints are held: LawTerms::free)
  std::array<ArmJacobian, 2> free;
};

/// Whether law L reads HandPoses (L::kPoses).
template <typename L, typename = void>
struct reads_poses : std::false_type {};
template <typename L>
struct reads_poses<L, std::void_t<decltype(L::kPoses)>> : std::bool_constant<L::kPoses> {};

/// What a solver keeps for law L's HandPoses: the poses where L reads them, nothing otherwise.
struct NoHandPoses {};
template <typename L, int NA, typename Scalar>
using HandPosesFor = std::conditional_t<reads_poses<L>::value, HandPoses<NA, Scalar>, NoHandPoses>;

/// Whether law L's workspace can correct a joint rate so that the hands' relative pose is held
/// (L::kKeepsRelative; then L::Impl::keep_relative(terms, v, rate), as SyncLaw), for the retreat
/// out of a limit trap.
template <typename L, typename = void>
struct keeps_relative : std::false_type {};
template <typename L>
struct keeps_relative<L, std::void_t<decltype(L::kKeepsRelative)>>
    : std::bool_constant<L::kKeepsRelative> {};

/// Whether a law's workspace I says when held joints left its first task short of rank
/// (I::short_of_rank(); SyncLaw), so that the limit-aware solve holds fewer.
template <typename I, typename = void>
struct reports_short_rank : std::false_type {};
template <typename I>
struct reports_short_rank<I, std::void_t<decltype(std::declval<const I&>().short_of_rank())>>
    : std::true_type {};

/// Whether the limit-aware solve holds a joint outside its box at every task scale first, for law
/// L (L::kHoldStuckFirst; SaturatedSolve).
template <typename L, typename = void>
struct holds_stuck_first : std::false_type {};
template <typename L>
struct holds_stuck_first<L, std::void_t<decltype(L::kHoldStuckFirst)>>
    : std::bool_constant<L::kHoldStuckFirst> {};

/// Whether law L's tasks carry the reference motion themselves (L::kOwnFeedforward; SyncLaw), so
/// that the secondary input's per-arm feedforward is left out for it: added to u, it would lie in
/// the part of the rate that does not scale with the task, which the limit-aware solve cannot
/// make give way.
template <typename L, typename = void>
struct owns_feedforward : std::false_type {};
template <typename L>
struct owns_feedforward<L, std::void_t<decltype(L::kOwnFeedforward)>>
    : std::bool_constant<L::kOwnFeedforward> {};

/// The terms of one evaluation, for arms of NA joints each (Dynamic allowed).
template <int NA, typename Scalar>
struct LawTerms {
  static constexpr int kJoints = (NA == Eigen::Dynamic) ? Eigen::Dynamic : 2 * NA;
  using ArmJacobian = Eigen::Matrix<Scalar, 6, NA>;
  using JointVector = Eigen::Matrix<Scalar, kJoints, 1>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;

  const TaskState<Scalar>* task = nullptr;  ///< errors, norms and competition
  /// J1k, the arms' task Jacobians (task rows per unit joint rate; base frame).
  std::array<const ArmJacobian*, 2> jacobian{{nullptr, nullptr}};
  /// J1k with the columns of the joints held by the limit-aware solve zeroed (== jacobian when
  /// none is held): what the law inverts.
  std::array<const ArmJacobian*, 2> free_jacobian{{nullptr, nullptr}};
  const std::array<Vector6, 2>* motion = nullptr;  ///< a_k = Ykr' - J2k thb' ([m/s], [rad/s])
  const ArmInverses<Scalar>* inverses = nullptr;   ///< (Jw Jw^T + l^2 I)^-1, if the law asked
  const HandPoses<NA, Scalar>* poses = nullptr;    ///< poses, if the law reads them (kPoses)
  const JointVector* free = nullptr;  ///< 1 for joints in the solve, 0 held; null: all in it
  Scalar gain = 0;                    ///< k of the step [1/s]
  bool diagnose = false;              ///< exact smallest eigenvalue wanted
  std::array<int, 2> na{{0, 0}};      ///< joints per arm

  /// Arm k's part of a joint vector (compile-time sized when NA is).
  template <typename Vec>
  auto arm(Vec& v, int k) const {
    if constexpr (NA == Eigen::Dynamic) {
      return v.segment(k == 0 ? 0 : na[0], na[k]);
    } else {
      return v.template segment<NA>(k == 0 ? 0 : NA);
    }
  }
};

/// What a law reports of its solve.
template <typename Scalar>
struct LawReport {
  Scalar min_eigenvalue = 0;  ///< smallest eigenvalue of the matrix inverted [-] (0: not computed)
  Scalar damping = 0;         ///< mu^2 added in the solve [-]
  bool damped = false;        ///< damped near rank loss (not a constant damping of the law)
};

}  // namespace eacik
