// The real-time dual-arm IK solvers: EAC-IK and the stacked ZNN / DLS baselines, behind one step.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "eacik/eac.hpp"
#include "eacik/kinematics.hpp"
#include "eacik/orientation.hpp"
#include "eacik/params.hpp"
#include "eacik/shaper.hpp"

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

/// Which law turns errors into joint rates.
enum class Method {
  EacIk,  ///< error-adaptive competition, 3-row reduced system (eq. 24)
  Znn,    ///< zeroing neural network on the 12-row stacked system (method.md §8)
  Dls,    ///< damped least squares on the 12-row stacked system
};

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
  bool velocity_limited = false;  ///< joint rates scaled down uniformly to the speed limits
  bool position_limited = false;  ///< a joint rate or command was held at a position limit
  bool damped = false;  ///< the solve was damped near rank loss (not DLS's constant damping)
  bool orientation_singular = false;  ///< Euler ZYX at pitch = +-pi/2 (orientation rows dropped)
  bool numerical_failure = false;     ///< a non-finite rate was replaced by zero
  bool bad_input = false;             ///< the input was rejected (see StepStatus::RejectedInput)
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

/// Outcome of DualArmIk::solve_static().
struct StaticSolveResult {
  bool converged = false;    ///< both arms within tolerance
  int iterations = 0;        ///< iterations used
  double error[2] = {0, 0};  ///< final weighted error norm per arm [w]
  std::string message;       ///< why it failed (empty when converged)
};

/// Options of DualArmIk::solve_static().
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

/// Dual-arm IK on a torso of NB joints (given, not solved) and two arms of NA joints each.
/// One call of step() per control period: it never allocates, never throws and never returns NaN.
/// NB, NA may be Eigen::Dynamic (any robot, arms may differ); Orientation is RotationVector or
/// EulerZYX; Scalar is double or float.
template <int NB, int NA, Method kMethod = Method::EacIk, typename Orientation = RotationVector,
          typename Scalar = double>
class DualArmIk {
 public:
  using Kinematics = DualArmKinematics<NB, NA, Scalar>;
  static constexpr int kJoints = add_sizes(NA, NA);  ///< both arms' joints, left then right
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using TorsoVector = typename Kinematics::TorsoVector;   ///< [rad] or [m]
  using ArmVector = typename Kinematics::ArmVector;       ///< one arm [rad] or [m]
  using JointVector = Eigen::Matrix<Scalar, kJoints, 1>;  ///< both arms [rad] or [m]
  using Reference = PoseReference<Scalar>;

  /// Everything the step needs for one period.
  struct Input {
    TorsoVector torso_position;          ///< measured or planned theta_b [rad] or [m]
    TorsoVector torso_velocity;          ///< its rate [rad/s] or [m/s]
    std::array<Reference, 2> reference;  ///< left and right tool references (base frame)
    const JointVector* secondary =
        nullptr;  ///< optional caller's secondary rates, projected [rad/s]
  };

  /// Diagnostics of the period, evaluated at the IK state at its start (flags: over the period).
  struct Diagnostics {
    Vector6 e1 = Vector6::Zero();      ///< left pose error E1 = Y1r - Y1 ([m], [rad])
    Vector6 e2 = Vector6::Zero();      ///< right pose error E2
    Vector6 e12 = Vector6::Zero();     ///< synchronization error E12 = E1 - E2
    Vector3 eps = Vector3::Zero();     ///< weighted norms eps1, eps2, eps3 (eq. 7) [w]
    Vector3 lambda = Vector3::Zero();  ///< competition weights (eq. 10) [-]
    Vector3 cost = Vector3::Zero();    ///< V (eq. 9) [w]
    Scalar min_singular = 0;  ///< smallest eigenvalue of N N^T (EAC; N P N^T if TaskWeighted) or
                              ///< J J^T (DLS) [-]
    Scalar damping = 0;       ///< mu^2 added in the solve [-]
    int substeps = 0;         ///< integration sub-steps used this period
    StepFlags flags;          ///< what shaped the period, in any of its evaluations
    InputFault input_fault = InputFault::None;  ///< what was refused, with RejectedInput
  };

  /// The command for the next period and what produced it.
  struct Output {
    JointVector command_position;        ///< shaped theta_c, left then right [rad] or [m]
    JointVector command_velocity;        ///< shaped theta_c' [rad/s] or [m/s]
    JointVector ik_position;             ///< unshaped IK theta at the end of the period
    JointVector ik_velocity;             ///< mean IK rate over the period
    Diagnostics diagnostics;             ///< see Diagnostics
    StepStatus status = StepStatus::Ok;  ///< see StepStatus
  };

  /// Builds the kinematics and workspace; throws ModelError / ParameterError. Starts at rest at
  /// the zero configuration clamped into the joint limits: call reset() with the real one.
  DualArmIk(const Model& model, const DualArmTopology& topology,
            const SolverParams& params = SolverParams{});

  /// Restarts at rest at (q_left, q_right); throws ParameterError when a value is outside the
  /// limits, not finite or of the wrong size. Not for the control loop's hot path.
  void reset(const ArmVector& q_left, const ArmVector& q_right);
  /// Sets the posture target q* of the posture secondary objective (both arms, left first).
  void set_posture(const JointVector& posture);

  /// One control period. Never throws, allocates or returns non-finite values.
  StepStatus step(const Input& input, Output& output) noexcept;

  /// Brings both arms onto the given poses at torso position qb, from (and into) q_left, q_right.
  /// Respects position limits. Not real-time (a Newton iteration); never changes the solver state.
  StaticSolveResult solve_static(
      const TorsoVector& qb, const Reference& left, const Reference& right, ArmVector& q_left,
      ArmVector& q_right,
      const StaticSolveOptions& options = StaticSolveOptions::defaults<Scalar>()) const;

  /// An Output sized for this solver (allocates for Dynamic sizes: call before the loop).
  Output make_output() const;
  /// An Input sized for this solver (allocates for Dynamic sizes: call before the loop).
  Input make_input() const;

  const Kinematics& kinematics() const { return kin_; }      ///< the arms' kinematics
  const SolverParams& params() const { return params_; }     ///< validated parameters
  const JointVector& position() const { return theta_; }     ///< IK state theta [rad] or [m]
  const JointVector& lower_limit() const { return lower_; }  ///< [rad] or [m]
  const JointVector& upper_limit() const { return upper_; }  ///< [rad] or [m]
  const JointVector& speed_limit() const { return vmax_; }   ///< effective [rad/s] or [m/s]
  int num_joints() const { return n_; }                      ///< both arms' joints

 private:
  using Tip = typename Kinematics::Tip;
  using TaskJacobian = Eigen::Matrix<Scalar, 6, Kinematics::kChain>;
  using ReducedMatrix = Eigen::Matrix<Scalar, 3, kJoints>;
  using Stacked = Eigen::Matrix<Scalar, 12, kJoints>;
  using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
  using Matrix12 = Eigen::Matrix<Scalar, 12, 12>;
  static constexpr int kHistory = 5;

  // Evaluates the joint rates at IK state `theta`, time offset tau [s] into the period, for an
  // integration step h [s]; limits applied. Fills `d` (errors, eps, ...) and sets in `flags` what
  // shaped the evaluation (the period's flags, whichever evaluation it is); only with `diagnose`
  // is d.min_singular exact where no damping applies (it costs an eigen-decomposition).
  void rates(const JointVector& theta, Scalar tau, Scalar h, const Input& in, JointVector& rate,
             Diagnostics& d, StepFlags& flags, bool diagnose) noexcept;
  void secondary(const JointVector& theta, const Input& in, JointVector& u) noexcept;
  void law(const JointVector& u, JointVector& rate, Diagnostics& d, StepFlags& flags,
           bool diagnose) noexcept;
  void apply_limits(const JointVector& theta, Scalar h, JointVector& rate, StepFlags& f) const;
  // theta_ += h rate for |rate| <= v_max, each joint's step held to v_max h speed_slack() after
  // rounding.
  void integrate(Scalar h, const JointVector& rate);
  // 1 + sqrt(eps): the rounding a step to the speed limit may carry (1 + 1.5e-8 in double).
  static Scalar speed_slack() { return Scalar(1) + std::sqrt(Eigen::NumTraits<Scalar>::epsilon()); }
  InputFault check_input(const Input& in) const;
  // Largest |R^T R - I| coefficient accepted in a reference rotation: 1e-6, or a thousand
  // rounding units of a Scalar coarser than double (a float rotation integrated period by
  // period drifts past 1e-6 within 15 periods).
  static Scalar rotation_tolerance() {
    return std::max(Scalar(1e-6), Scalar(1000) * Eigen::NumTraits<Scalar>::epsilon());
  }
  void stop();
  StepStatus reject(Output& out, InputFault fault);
  // Throws ParameterError naming the first joint of q (both arms) that is not finite or outside
  // its limits: "<caller>: joint '<name>' <what> <value> ...".
  void require_within_limits(const JointVector& q, const char* caller, const char* what) const;
  Scalar activation(Scalar e) const;
  // Arm k's columns J1k of its task Jacobian, and arm k's part of a joint vector: compile-time
  // sized when NA is, so that the small products stay out of Eigen's general GEMM.
  auto arm_jacobian(int k) const {
    if constexpr (NA == Eigen::Dynamic) {
      return task_jacobian(k).rightCols(k == 0 ? na1_ : na2_);
    } else {
      return task_jacobian(k).template rightCols<NA>();
    }
  }
  // Arm k's task Jacobian: the kinematics' own when the convention uses the geometric rows as
  // they are (no copy), else J_[k].
  const TaskJacobian& task_jacobian(int k) const {
    if constexpr (!Orientation::kGeometricRows) return J_[k];
    return own_jacobian_[k] ? J_[k] : tip_[k].jacobian;
  }
  template <typename Vec>
  static auto arm_part(Vec& v, int k, int na1, int na2) {
    if constexpr (NA == Eigen::Dynamic) {
      return v.segment(k == 0 ? 0 : na1, k == 0 ? na1 : na2);
    } else {
      return v.template segment<NA>(k == 0 ? 0 : na1);
    }
  }

  // Arm k's rows of a matrix with a row per joint (compile-time sized when NA is).
  template <typename Mat>
  static auto arm_rows(Mat&& m, int k, int na1, int na2) {
    if constexpr (NA == Eigen::Dynamic) {
      return m.middleRows(k == 0 ? 0 : na1, k == 0 ? na1 : na2);
    } else {
      return m.template middleRows<NA>(k == 0 ? 0 : na1);
    }
  }

  // x <- (J1k J1k^T + lambda^2 I)^-1 x, with the inverse secondary() computed this evaluation:
  // up to 16 solves an evaluation share it, and a product has no chain of dependent operations,
  // as a substitution has.
  template <typename Rhs>
  void arm_solve(int k, Eigen::MatrixBase<Rhs>& x) const {
    const typename Rhs::PlainObject y = arm_inverse_[k].lazyProduct(x.derived());
    x.derived() = y;
  }

  Kinematics kin_;
  SolverParams params_;
  CommandShaper<Scalar> shaper_;
  int nb_, na1_, na2_, n_;
  JointVector lower_, upper_, vmax_, posture_, posture_weight_;
  std::vector<int> continuous_;  // indices of the continuous joints in a joint vector

  // State.
  // The shaper's state: theta_c - theta (at the end of the last period, so the command sent is
  // theta_ + dev_c_) and theta_c'. Kept relative to theta, a command at rest on a held theta
  // stays exactly on it in any precision (CommandShaper::advance_deviation).
  JointVector theta_, dev_c_, theta_dot_c_;
  std::array<JointVector, kHistory> history_;  // f_n, f_{n-1}, ... for Adams-Bashforth-Moulton
  int history_size_ = 0;

  // Workspace (sized at construction).
  std::array<Tip, 2> tip_;
  std::array<TaskJacobian, 2> J_;  // task Jacobians in the orientation convention
  std::array<bool, 2> own_jacobian_{{!Orientation::kGeometricRows, !Orientation::kGeometricRows}};
  std::array<Vector6, 2> E_, a_;  // errors and a_k = Ykr' - J2k thb'
  // (J1k J1k^T + lambda^2 I)^-1, from a Cholesky factor (SPD for lambda > 0), or from an LDLT
  // when lambda = 0 and J1k loses rank.
  std::array<Matrix6, 2> arm_inverse_;
  std::array<Vector6, 2> arm_rhs_;
  TorsoVector qb_, qb_rate_;
  ArmVector q1_, q2_;
  JointVector u_, z_, rate_, rate2_, theta_pred_, f_star_, theta_start_, theta_sub_, correction_;
  ReducedMatrix N_;
  Eigen::Matrix<Scalar, kJoints, 3> B_;  // P N^T of the task-weighted right inverse
  // The 12-row stacked system, only in the baselines (it is costly to compile and to hold).
  struct StackedWork {
    Stacked S;
    Eigen::LDLT<Matrix12> ldlt;
    Eigen::SelfAdjointEigenSolver<Matrix12> eig;
  };
  struct NoStackedWork {};
  std::conditional_t<kMethod == Method::EacIk, NoStackedWork, StackedWork> stacked_;
  bool singular_ = false;
  // The law's gain in a step of dt / substeps and of dt / max_substeps (matched_decay), the one
  // of the current period, and the fraction of max eps a stalled period keeps (from params_).
  Scalar gain_fixed_ = 0, gain_adaptive_ = 0, gain_ = 0;  // [1/s]
  Scalar stall_ratio_ = 1;                                // [-]
  bool stalled_ = false;  // in a stall (substep_stall_error) since an earlier period
  Scalar eps_prev_ = 0;   // max eps at the start of the previous period (0: none) [w]
};

/// EAC-IK on a torso of NB joints and two arms of NA.
template <int NB, int NA, typename Orientation = RotationVector, typename Scalar = double>
using EacIk = DualArmIk<NB, NA, Method::EacIk, Orientation, Scalar>;
/// ZNN baseline.
template <int NB, int NA, typename Orientation = RotationVector, typename Scalar = double>
using ZnnIk = DualArmIk<NB, NA, Method::Znn, Orientation, Scalar>;
/// Damped-least-squares baseline.
template <int NB, int NA, typename Orientation = RotationVector, typename Scalar = double>
using DlsIk = DualArmIk<NB, NA, Method::Dls, Orientation, Scalar>;
/// EAC-IK for the paper's robot (nb = 3, na = 8).
using PaperEacIk = EacIk<3, 8>;
/// EAC-IK for any robot, sizes at run time.
using DynamicEacIk = EacIk<Eigen::Dynamic, Eigen::Dynamic>;

// ---------------------------------------------------------------------------------------------

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
DualArmIk<NB, NA, kMethod, Orientation, Scalar>::DualArmIk(const Model& model,
                                                           const DualArmTopology& topology,
                                                           const SolverParams& params)
    : kin_(model, topology),
      params_((params.template validate<Scalar>(), params)),
      shaper_(Scalar(params.shaper_damping), Scalar(params.shaper_frequency), Scalar(params.dt)) {
  nb_ = kin_.nb();
  na1_ = kin_.na(0);
  na2_ = kin_.na(1);
  n_ = na1_ + na2_;
  if (NA != Eigen::Dynamic && na1_ != na2_) throw ModelError("solver: arms differ in length");
  {
    // With matched_decay, one Euler step of h decays an error by e^(-k h), as V' = -kV does.
    using std::exp;
    const Scalar k = Scalar(params_.gain), dt = Scalar(params_.dt);
    const auto law_gain = [&](int m) {
      const Scalar h = dt / Scalar(m);
      return params_.matched_decay && params_.integrator == Integrator::Euler
                 ? (Scalar(1) - exp(-k * h)) / h
                 : k;
    };
    gain_fixed_ = law_gain(params_.substeps);
    gain_adaptive_ = law_gain(params_.max_substeps);
    stall_ratio_ = Scalar(1) - Scalar(0.5) * (Scalar(1) - exp(-k * dt));
  }
  const auto stack = [&](const ArmVector& l, const ArmVector& r) {
    JointVector v(n_);
    v << l, r;
    return v;
  };
  lower_ = stack(kin_.arm_lower(0), kin_.arm_lower(1));
  upper_ = stack(kin_.arm_upper(0), kin_.arm_upper(1));
  vmax_ = stack(kin_.arm_velocity_limit(0), kin_.arm_velocity_limit(1));
  vmax_ = vmax_.cwiseMin(Scalar(params_.max_joint_speed));
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < kin_.na(k); ++i) {
      if (model.joints()[topology.arms[k][i]].type == JointType::Continuous) {
        continuous_.push_back(k == 0 ? i : na1_ + i);
      }
    }
  }
  posture_.resize(n_);
  posture_weight_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    const bool bounded = std::isfinite(double(lower_[i])) && std::isfinite(double(upper_[i]));
    posture_[i] = bounded ? Scalar(0.5) * (lower_[i] + upper_[i]) : Scalar(0);
    // Range weighting (pi / range)^2: a short-range joint must not take up the null-space
    // motion and run into its limits; a continuous joint counts as a range of 2 pi.
    const Scalar range = bounded ? upper_[i] - lower_[i] : Scalar(2 * M_PI);
    posture_weight_[i] = range > Scalar(0) ? Scalar(M_PI * M_PI) / (range * range) : Scalar(0);
  }
  for (int k = 0; k < 2; ++k) {
    tip_[k] = kin_.make_tip(k);
    J_[k] = tip_[k].jacobian;
    E_[k].setZero();
    a_[k].setZero();
    arm_rhs_[k].setZero();
    arm_inverse_[k].setIdentity();
  }
  qb_.setZero(nb_);
  qb_rate_.setZero(nb_);
  q1_.setZero(na1_);
  q2_.setZero(na2_);
  for (JointVector* v : {&u_, &z_, &rate_, &rate2_, &theta_pred_, &f_star_, &theta_start_,
                         &theta_sub_, &correction_}) {
    v->setZero(n_);
  }
  for (auto& h : history_) h.setZero(n_);
  N_.setZero(3, n_);
  B_.setZero(n_, 3);
  if constexpr (kMethod != Method::EacIk) {
    stacked_.S.setZero(12, n_);
    stacked_.ldlt.compute(Matrix12::Identity());
    stacked_.eig.compute(Matrix12::Identity(), Eigen::EigenvaluesOnly);
  }
  theta_ = JointVector::Zero(n_).cwiseMax(lower_).cwiseMin(upper_);
  dev_c_.setZero(n_);
  theta_dot_c_.setZero(n_);
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
void DualArmIk<NB, NA, kMethod, Orientation, Scalar>::reset(const ArmVector& q_left,
                                                            const ArmVector& q_right) {
  if (q_left.size() != na1_ || q_right.size() != na2_) {
    throw ParameterError("reset: expected " + std::to_string(na1_) + " + " + std::to_string(na2_) +
                         " joint positions, got " + std::to_string(q_left.size()) + " + " +
                         std::to_string(q_right.size()));
  }
  JointVector q(n_);
  q << q_left, q_right;
  require_within_limits(q, "reset", "position");
  theta_ = q;
  dev_c_.setZero();
  theta_dot_c_.setZero();
  history_size_ = 0;
  eps_prev_ = 0;
  stalled_ = false;
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
void DualArmIk<NB, NA, kMethod, Orientation, Scalar>::require_within_limits(
    const JointVector& q, const char* caller, const char* what) const {
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(double(q[i])) || q[i] < lower_[i] || q[i] > upper_[i]) {
      const std::string name = i < na1_ ? kin_.arm_names(0)[i] : kin_.arm_names(1)[i - na1_];
      // Every digit: a measured position a rounding beyond its limit must not read as inside.
      throw ParameterError(std::string(caller) + ": joint '" + name + "' " + what + " " +
                           detail::round_trip<Scalar>(q[i]) + " is not finite or outside [" +
                           detail::round_trip<Scalar>(lower_[i]) + ", " +
                           detail::round_trip<Scalar>(upper_[i]) + "]");
    }
  }
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
void DualArmIk<NB, NA, kMethod, Orientation, Scalar>::set_posture(const JointVector& posture) {
  if (posture.size() != n_) {
    throw ParameterError("set_posture: expected " + std::to_string(n_) + " joint positions, got " +
                         std::to_string(posture.size()));
  }
  require_within_limits(posture, "set_posture", "target");
  posture_ = posture;
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
typename DualArmIk<NB, NA, kMethod, Orientation, Scalar>::Output
DualArmIk<NB, NA, kMethod, Orientation, Scalar>::make_output() const {
  Output out;
  out.command_position = theta_ + dev_c_;
  out.command_velocity = theta_dot_c_;
  out.ik_position = theta_;
  out.ik_velocity.setZero(n_);
  return out;
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
typename DualArmIk<NB, NA, kMethod, Orientation, Scalar>::Input
DualArmIk<NB, NA, kMethod, Orientation, Scalar>::make_input() const {
  Input in;
  in.torso_position.setZero(nb_);
  in.torso_velocity.setZero(nb_);
  return in;
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
InputFault DualArmIk<NB, NA, kMethod, Orientation, Scalar>::check_input(const Input& in) const {
  if (in.torso_position.size() != nb_ || in.torso_velocity.size() != nb_) {
    return InputFault::TorsoSize;
  }
  const Scalar limit = Scalar(params_.input_limit);
  const auto bounded = [limit](const auto& x) {
    return detail::all_finite(x) && (x.array().abs() <= limit).all();  // all(): true if empty
  };
  if (!bounded(in.torso_position)) return InputFault::TorsoPosition;
  if (!bounded(in.torso_velocity)) return InputFault::TorsoVelocity;
  constexpr int kFaults = 4;  // per reference: position, rotation, linear, angular velocity
  static_assert(int(InputFault::RightPosition) == int(InputFault::LeftPosition) + kFaults);
  for (int k = 0; k < 2; ++k) {
    const Reference& r = in.reference[k];
    const auto fault = [k](InputFault left) { return InputFault(int(left) + k * kFaults); };
    if (!bounded(r.position)) return fault(InputFault::LeftPosition);
    if (!detail::all_finite(r.rotation)) return fault(InputFault::LeftRotation);
    const Matrix3 RtR = r.rotation.transpose() * r.rotation;
    if ((RtR - Matrix3::Identity()).cwiseAbs().maxCoeff() > rotation_tolerance() ||
        r.rotation.determinant() < Scalar(0)) {
      return fault(InputFault::LeftRotation);
    }
    if (!bounded(r.linear_velocity)) return fault(InputFault::LeftLinearVelocity);
    if (!bounded(r.angular_velocity)) return fault(InputFault::LeftAngularVelocity);
  }
  if (in.secondary && (in.secondary->size() != n_ || !bounded(*in.secondary))) {
    return InputFault::Secondary;
  }
  return InputFault::None;
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
void DualArmIk<NB, NA, kMethod, Orientation, Scalar>::stop() {
  // A held, real stop: the shaper's state says what was sent (theta_c' = 0), and the multistep
  // history restarts, as its slopes were taken one period earlier than it assumes.
  theta_dot_c_.setZero();
  history_size_ = 0;
  eps_prev_ = 0;
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
StepStatus DualArmIk<NB, NA, kMethod, Orientation, Scalar>::reject(Output& out, InputFault fault) {
  out.diagnostics = Diagnostics{};
  out.diagnostics.flags.bad_input = true;
  out.diagnostics.input_fault = fault;
  stop();
  out.command_position = theta_ + dev_c_;
  out.command_velocity.setZero(n_);
  out.ik_position = theta_;
  out.ik_velocity.setZero(n_);
  out.status = StepStatus::RejectedInput;
  return out.status;
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
Scalar DualArmIk<NB, NA, kMethod, Orientation, Scalar>::activation(Scalar e) const {
  if (params_.activation == Activation::Linear) return e;
  using std::abs;
  using std::pow;
  const Scalar p = Scalar(params_.power_sigmoid_exponent);
  if (abs(e) >= Scalar(1)) return (e < 0 ? Scalar(-1) : Scalar(1)) * pow(abs(e), p);
  // (1 + e^-x) / (1 - e^-x) (1 - e^-xe) / (1 + e^-xe), as tanh(x e / 2) / tanh(x / 2): the
  // exponential form is 0 / 0 for a small slope x and inf / inf for a large one.
  using std::tanh;
  const Scalar x = Scalar(params_.power_sigmoid_slope);
  return tanh(Scalar(0.5) * x * e) / tanh(Scalar(0.5) * x);
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
void DualArmIk<NB, NA, kMethod, Orientation, Scalar>::secondary(const JointVector& theta,
                                                                const Input& in,
                                                                JointVector& u) noexcept {
  u.setZero();
  const bool objective =
      params_.posture_gain > 0 || params_.limit_avoidance_gain > 0 || in.secondary != nullptr;
  const bool task_weighted =
      kMethod == Method::EacIk && params_.reduced_inverse == ReducedInverse::TaskWeighted;
  if (!params_.feedforward && !objective && !task_weighted) return;
  const Scalar lambda2 = Scalar(params_.arm_damping * params_.arm_damping);
  for (int k = 0; k < 2; ++k) {
    const auto J1 = arm_jacobian(k);
    Matrix6 A;
    A.noalias() = J1.lazyProduct(J1.transpose());  // coefficient-based: Eigen's GEMM costs more
    A.diagonal().array() += lambda2;
    Matrix6 L;
    Vector6 inv_diag;
    if (cholesky_factor<6, Scalar>(A, L, inv_diag)) {
      arm_inverse_[k].setIdentity();
      cholesky_solve_in_place<6, Scalar>(L, inv_diag, arm_inverse_[k]);
    } else {
      arm_inverse_[k] = Eigen::LDLT<Matrix6>(A).solve(Matrix6::Identity());
    }
  }
  if (objective) {
    // Secondary objectives, then projected through each arm's task null space (I - J1k+ J1k):
    // N's own null space holds hand motions (method.md §9), so unprojected they move the hands.
    z_.setZero();
    if (params_.posture_gain > 0) {
      z_ = posture_ - theta;
      // A continuous joint goes to the nearest turn of its target, not back through every turn.
      for (int i : continuous_) z_[i] = wrap_angle(z_[i]);
      z_ = Scalar(params_.posture_gain) * posture_weight_.cwiseProduct(z_);
    }
    if (params_.limit_avoidance_gain > 0) {
      for (int i = 0; i < n_; ++i) {
        const Scalar range = upper_[i] - lower_[i];
        if (std::isfinite(double(range)) && range > Scalar(0)) {
          const Scalar mid = Scalar(0.5) * (upper_[i] + lower_[i]);
          // -grad of H = sum ((q - mid) / range)^2
          z_[i] -=
              Scalar(params_.limit_avoidance_gain) * Scalar(2) * (theta[i] - mid) / (range * range);
        }
      }
    }
    if (in.secondary) z_ += *in.secondary;
    for (int k = 0; k < 2; ++k) {
      const auto J1 = arm_jacobian(k);
      auto zk = arm_part(z_, k, na1_, na2_);
      arm_rhs_[k].noalias() = J1 * zk;
      arm_solve(k, arm_rhs_[k]);
      zk.noalias() -= J1.transpose() * arm_rhs_[k];
    }
    u += z_;
  }
  if (params_.feedforward) {
    // Per-arm reference feedforward blkdiag(J11+, J12+)(Yr' - J2 thb') (damped).
    for (int k = 0; k < 2; ++k) {
      const auto J1 = arm_jacobian(k);
      arm_rhs_[k] = a_[k];
      arm_solve(k, arm_rhs_[k]);
      arm_part(u, k, na1_, na2_).noalias() += J1.transpose() * arm_rhs_[k];
    }
  }
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
void DualArmIk<NB, NA, kMethod, Orientation, Scalar>::law(const JointVector& u, JointVector& rate,
                                                          Diagnostics& d, StepFlags& flags,
                                                          bool diagnose) noexcept {
  const Scalar k = gain_;
  const auto J11 = arm_jacobian(0);
  const auto J12 = arm_jacobian(1);
  if constexpr (kMethod == Method::EacIk) {
    const Scalar mp = Scalar(params_.position_weight), ma = Scalar(params_.orientation_weight);
    const Scalar gamma = Scalar(params_.gamma);
    const Matrix3 C = cost_gradient<Scalar>(d.lambda, d.eps, gamma);         // eq. (17)
    const Vector6 n1 = normalized_gradient<Scalar>(d.e1, d.eps[0], mp, ma);  // eq. (18)
    const Vector6 n2 = normalized_gradient<Scalar>(d.e2, d.eps[1], mp, ma);
    const Vector6 n12 = normalized_gradient<Scalar>(d.e12, d.eps[2], mp, ma);
    Vector3 W;
    reduced_system<Scalar>(C, n1, n2, n12, J11, J12, a_[0], a_[1], N_, W);  // eq. (23)
    const Scalar sigma_0 = Scalar(params_.reduced_singular_threshold);
    const Scalar mu_max = Scalar(params_.reduced_max_damping);
    ReducedSolve<Scalar> solve;
    if (params_.reduced_inverse == ReducedInverse::TaskWeighted) {
      // B = P N^T, P = blkdiag(J1k+ M^-1 J1k+^T), J1k+ = J1k^T (J1k J1k^T + l^2 I)^-1 (factored
      // in secondary()): the hands move along M^-1 N_E^T C^T x, in the span of [E1; 0], [0; E2]
      // and [E12; -E12].
      for (int kk = 0; kk < 2; ++kk) {
        const auto J1 = arm_jacobian(kk);
        Eigen::Matrix<Scalar, 6, 3> T;
        T.noalias() = J1 * arm_rows(N_.transpose(), kk, na1_, na2_);
        arm_solve(kk, T);
        T.template topRows<3>() /= mp;
        T.template bottomRows<3>() /= ma;
        arm_solve(kk, T);
        arm_rows(B_, kk, na1_, na2_).noalias() = J1.transpose() * T;
      }
      solve = weighted_reduced_control_law<Scalar>(N_, B_, d.cost, W, u, k, sigma_0, mu_max, rate,
                                                   diagnose);
    } else {
      solve = reduced_control_law<Scalar>(N_, d.cost, W, u, k, sigma_0, mu_max, rate,
                                          diagnose);  // eq. (24)
    }
    d.min_singular = solve.min_singular;
    d.damping = solve.damping;
    flags.damped = flags.damped || solve.damping > Scalar(0);
  } else {
    // Stacked 12-row system blkdiag(J11, J12) thd = [a1 + k Phi(E1); a2 + k Phi(E2)].
    Eigen::Matrix<Scalar, 12, 1> rhs;
    for (int i = 0; i < 6; ++i) {
      rhs[i] = a_[0][i] + k * activation(E_[0][i]);
      rhs[6 + i] = a_[1][i] + k * activation(E_[1][i]);
    }
    Scalar mu2 = 0;
    if (params_.block_diagonal) {
      // The torso is given, so the stacked matrix is block diagonal: two 6 x na solves.
      rate = u;
      for (int kk = 0; kk < 2; ++kk) {
        const auto J1 = arm_jacobian(kk);
        Matrix6 A;
        A.noalias() = J1 * J1.transpose();
        if constexpr (kMethod == Method::Dls) {
          Scalar m2 = Scalar(params_.dls_damping * params_.dls_damping);
          if (params_.dls_mode == DampingMode::Adaptive) {
            Eigen::SelfAdjointEigenSolver<Matrix6> es(A, Eigen::EigenvaluesOnly);
            using std::max;
            using std::sqrt;
            const Scalar smin = max(es.eigenvalues()[0], Scalar(0));
            d.min_singular = kk == 0 ? smin : std::min(d.min_singular, smin);
            m2 = adaptive_damping<Scalar>(sqrt(smin), Scalar(params_.dls_singular_threshold),
                                          Scalar(params_.dls_damping));
          }
          A.diagonal().array() += m2;
          mu2 = std::max(mu2, m2);
        }
        Vector6 rk = rhs.template segment<6>(6 * kk);
        rk.noalias() -= J1 * arm_part(u, kk, na1_, na2_);
        arm_part(rate, kk, na1_, na2_).noalias() += J1.transpose() * A.ldlt().solve(rk);
      }
    } else {
      Stacked& S = stacked_.S;
      S.setZero();
      S.block(0, 0, 6, na1_) = J11;
      S.block(6, na1_, 6, na2_) = J12;
      Matrix12 A;
      A.noalias() = S * S.transpose();
      if constexpr (kMethod == Method::Dls) {
        mu2 = Scalar(params_.dls_damping * params_.dls_damping);
        if (params_.dls_mode == DampingMode::Adaptive) {
          stacked_.eig.compute(A, Eigen::EigenvaluesOnly);
          using std::max;
          using std::sqrt;
          const Scalar smin = max(stacked_.eig.eigenvalues()[0], Scalar(0));
          d.min_singular = smin;
          mu2 = adaptive_damping<Scalar>(sqrt(smin), Scalar(params_.dls_singular_threshold),
                                         Scalar(params_.dls_damping));
        }
        A.diagonal().array() += mu2;
      }
      rhs.noalias() -= S * u;
      stacked_.ldlt.compute(A);
      rate = u;
      rate.noalias() += S.transpose() * stacked_.ldlt.solve(rhs);
    }
    d.damping = mu2;
    // The flag says the solve neared rank loss: a constant damping is part of the law itself.
    flags.damped = flags.damped || (mu2 > Scalar(0) && params_.dls_mode == DampingMode::Adaptive);
  }
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
void DualArmIk<NB, NA, kMethod, Orientation, Scalar>::apply_limits(const JointVector& theta,
                                                                   Scalar h, JointVector& rate,
                                                                   StepFlags& f) const {
  // Per joint: no rate that would cross a position limit within this step. Vectorized tests
  // first (no limit is near in most periods), then the joints concerned. For finite a and b,
  // a > b exactly when a - b > 0; an infinite limit gives -inf there. (A build that fuses
  // h * rate - x into one FMA can decide a near tie differently; the clamp after each step
  // keeps theta inside the limits either way.)
  const Scalar crossing =
      n_ == 0 ? Scalar(0)
              : (h * rate - (upper_ - theta)).cwiseMax((lower_ - theta) - h * rate).maxCoeff();
  if (crossing > Scalar(0)) {
    for (int i = 0; i < n_; ++i) {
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
  // Uniform scaling to the speed limits keeps the direction of the joint motion.
  if (n_ == 0 || !((rate.cwiseAbs() - vmax_).maxCoeff() > Scalar(0))) return;
  Scalar scale = 1;
  for (int i = 0; i < n_; ++i) {
    const Scalar r = std::abs(rate[i]);
    if (r > vmax_[i]) scale = std::min(scale, vmax_[i] / r);
  }
  if (scale < Scalar(1)) {
    rate *= scale;
    f.velocity_limited = true;
  }
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
void DualArmIk<NB, NA, kMethod, Orientation, Scalar>::integrate(Scalar h, const JointVector& rate) {
  theta_sub_ = theta_;
  theta_ += h * rate;
  // Where ulp(theta) is not small against v_max h (a continuous joint after many turns, above
  // all in float), the rounded sum can move a joint up to half an ulp further than h rate: the
  // next value back toward the start is then within v_max h (or the start itself: no motion).
  // Excesses within speed_slack() are left alone, so that ordinary periods keep their bits in
  // double (in float, a joint at 2-4 rad running at its limit in sub-steps can be shortened).
  const Scalar slack = speed_slack();
  if (n_ > 0 && ((theta_ - theta_sub_).cwiseAbs() - (h * slack) * vmax_).maxCoeff() > Scalar(0)) {
    for (int i = 0; i < n_; ++i) {
      if (std::abs(theta_[i] - theta_sub_[i]) > (h * slack) * vmax_[i]) {
        theta_[i] = std::nextafter(theta_[i], theta_sub_[i]);
      }
    }
  }
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
void DualArmIk<NB, NA, kMethod, Orientation, Scalar>::rates(const JointVector& theta, Scalar tau,
                                                            Scalar h, const Input& in,
                                                            JointVector& rate, Diagnostics& d,
                                                            StepFlags& flags,
                                                            bool diagnose) noexcept {
  qb_ = in.torso_position + tau * in.torso_velocity;
  q1_ = theta.head(na1_);
  q2_ = theta.tail(na2_);
  kin_.compute(qb_, q1_, q2_, tip_[0], tip_[1]);
  singular_ = false;
  const Scalar mp = Scalar(params_.position_weight), ma = Scalar(params_.orientation_weight);
  for (int k = 0; k < 2; ++k) {
    const Reference& r = in.reference[k];
    // References move on with their own velocity inside the period (first order).
    const Vector3 p_ref = r.position + tau * r.linear_velocity;
    const Matrix3 R_ref =
        tau == Scalar(0) ? r.rotation
                         : Matrix3(so3_exp<Scalar>(Vector3(tau * r.angular_velocity)) * r.rotation);
    E_[k] = pose_error<Orientation, Scalar>(p_ref, R_ref, tip_[k].position, tip_[k].rotation);
    Vector3 rate_o = Vector3::Zero();
    bool ok = true;
    own_jacobian_[k] = !Orientation::kGeometricRows;
    if constexpr (!Orientation::kGeometricRows) {
      J_[k] = tip_[k].jacobian;
      ok = Orientation::to_task_jacobian(tip_[k].rotation, J_[k]);
    }
    ok = ok && Orientation::template reference_rate<Scalar>(R_ref, tip_[k].rotation,
                                                            r.angular_velocity, rate_o);
    if (!ok) {
      // Orientation rows unusable at the Euler singularity: track position only, say so.
      singular_ = true;
      if (!own_jacobian_[k]) J_[k] = tip_[k].jacobian;
      own_jacobian_[k] = true;
      J_[k].template bottomRows<3>().setZero();
      E_[k].template tail<3>().setZero();
      rate_o.setZero();
    }
    a_[k].template head<3>() = r.linear_velocity;
    a_[k].template tail<3>() = rate_o;
    a_[k].noalias() -= task_jacobian(k).leftCols(nb_) * in.torso_velocity;
  }
  d.e1 = E_[0];
  d.e2 = E_[1];
  d.e12 = E_[0] - E_[1];
  d.eps = Vector3(weighted_norm<Scalar>(d.e1, mp, ma), weighted_norm<Scalar>(d.e2, mp, ma),
                  weighted_norm<Scalar>(d.e12, mp, ma));
  d.lambda = softmax_weights<Scalar>(d.eps, Scalar(params_.gamma));  // eq. (10)
  d.cost = cost_vector<Scalar>(d.lambda, d.eps);                     // eq. (9)
  flags.orientation_singular = flags.orientation_singular || singular_;
  secondary(theta, in, u_);
  law(u_, rate, d, flags, diagnose);
  if (!detail::all_finite(rate)) {
    rate.setZero();
    flags.numerical_failure = true;
  }
  apply_limits(theta, h, rate, flags);
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
StepStatus DualArmIk<NB, NA, kMethod, Orientation, Scalar>::step(const Input& in,
                                                                 Output& out) noexcept {
  Diagnostics& d = out.diagnostics;
  d = Diagnostics{};
  if (out.command_position.size() != n_ || out.command_velocity.size() != n_ ||
      out.ik_position.size() != n_ || out.ik_velocity.size() != n_) {
    // An Output of the wrong size cannot be written without allocating; the solver stops all
    // the same, as for any rejected input.
    stop();
    d.flags.bad_input = true;
    d.input_fault = InputFault::OutputSize;
    out.status = StepStatus::RejectedInput;
    return out.status;
  }
  if (const InputFault fault = check_input(in); fault != InputFault::None) {
    return reject(out, fault);
  }
  const Scalar dt = Scalar(params_.dt);
  theta_start_ = theta_;
  // First evaluation at the start of the period: the diagnostics of the step.
  int m = params_.substeps;
  Scalar h = dt / Scalar(m);
  gain_ = gain_fixed_;
  rates(theta_, Scalar(0), h, in, rate_, d, d.flags, true);
  if (!detail::all_finite(d.eps) || !detail::all_finite(d.lambda)) {
    // Errors too large for their weighted norms (or gamma times them) to be finite: only inputs
    // and parameters far beyond any robot's scale get here. Nothing integrated, as for a NaN.
    return reject(out, InputFault::ErrorOverflow);
  }
  // The reduced system stalls at Euler 1 ms near rank loss of N (docs/solver.md): there the
  // minimum-norm correction grows, and one step of it moves a hand across its error further
  // than the error itself (a second-order term no norm sees). Sub-steps then, and in large
  // transients; not in steady tracking.
  const Scalar eps_max = d.eps.maxCoeff();
  bool near_rank_loss = false;
  if (kMethod == Method::EacIk && params_.max_substeps > m &&
      eps_max > Scalar(params_.substep_singular_floor) &&
      std::sqrt(double(d.min_singular)) < params_.substep_singular) {
    const Scalar mp = Scalar(params_.position_weight), ma = Scalar(params_.orientation_weight);
    correction_ = rate_ - u_;
    for (int k = 0; k < 2; ++k) {
      Vector6 motion;
      motion.noalias() = arm_jacobian(k) * arm_part(correction_, k, na1_, na2_);
      near_rank_loss = near_rank_loss || dt * weighted_norm<Scalar>(motion, mp, ma) >
                                             Scalar(params_.substep_singular_step) * eps_max;
    }
  }
  // A stall: near convergence a single Euler step can balance the law's decrease with its own
  // second-order error (docs/solver.md), so small errors that the last period did not reduce by
  // half the law's decay are sub-stepped, and kept so until they leave the band: one step back
  // would undo what the sub-steps gained.
  // Only with the references at rest relative to the error, though: where they move further in
  // one period than the error is large (a_k = Ykr' - J2k thb', the motion asked of hand k), a small
  // error that does not fall is steady tracking, which sub-steps hardly lower.
  bool in_band = kMethod == Method::EacIk && params_.max_substeps > m &&
                 eps_max > Scalar(params_.substep_singular_floor) &&
                 eps_max < Scalar(params_.substep_stall_error);
  if (in_band) {
    const Scalar mp = Scalar(params_.position_weight), ma = Scalar(params_.orientation_weight);
    for (int k = 0; k < 2; ++k) {
      in_band = in_band && dt * weighted_norm<Scalar>(a_[k], mp, ma) < eps_max;
    }
  }
  stalled_ = in_band && (stalled_ || (eps_prev_ > Scalar(0) && eps_max > stall_ratio_ * eps_prev_));
  eps_prev_ = eps_max;
  if (params_.max_substeps > m &&
      (eps_max > Scalar(params_.substep_error) || near_rank_loss || stalled_)) {
    // Large transient or rank loss: more sub-steps (capped), with the rate re-limited for them.
    m = params_.max_substeps;
    h = dt / Scalar(m);
    if (gain_adaptive_ != gain_fixed_) {
      gain_ = gain_adaptive_;  // matched_decay: the gain depends on h
      rates(theta_, Scalar(0), h, in, rate_, d, d.flags, true);
    } else {
      apply_limits(theta_, h, rate_, d.flags);
    }
  }
  d.substeps = m;
  // Later evaluations keep the period's diagnostics (those of its start) but add their flags.
  Diagnostics scratch;
  for (int s = 0; s < m; ++s) {
    const Scalar tau = Scalar(s) * h;
    if (s > 0) rates(theta_, tau, h, in, rate_, scratch, d.flags, false);
    if (params_.integrator == Integrator::Euler) {
      integrate(h, rate_);
    } else {
      // PECE: Adams-Bashforth predictor, fresh evaluation, Adams-Moulton corrector (orders up
      // to 5, lower while the history fills).
      static constexpr Scalar kAb[5][5] = {
          {1, 0, 0, 0, 0},
          {Scalar(3) / 2, Scalar(-1) / 2, 0, 0, 0},
          {Scalar(23) / 12, Scalar(-16) / 12, Scalar(5) / 12, 0, 0},
          {Scalar(55) / 24, Scalar(-59) / 24, Scalar(37) / 24, Scalar(-9) / 24, 0},
          {Scalar(1901) / 720, Scalar(-2774) / 720, Scalar(2616) / 720, Scalar(-1274) / 720,
           Scalar(251) / 720}};
      static constexpr Scalar kAm[5][5] = {
          {1, 0, 0, 0, 0},
          {Scalar(1) / 2, Scalar(1) / 2, 0, 0, 0},
          {Scalar(5) / 12, Scalar(8) / 12, Scalar(-1) / 12, 0, 0},
          {Scalar(9) / 24, Scalar(19) / 24, Scalar(-5) / 24, Scalar(1) / 24, 0},
          {Scalar(251) / 720, Scalar(646) / 720, Scalar(-264) / 720, Scalar(106) / 720,
           Scalar(-19) / 720}};
      // Shift the history and put f_n in front.
      for (int i = kHistory - 1; i > 0; --i) history_[i].swap(history_[i - 1]);
      history_[0] = rate_;
      history_size_ = std::min(history_size_ + 1, kHistory);
      const int p = history_size_;
      f_star_ = theta_;  // predicted theta, reusing the buffer
      for (int j = 0; j < p; ++j) f_star_.noalias() += (h * kAb[p - 1][j]) * history_[j];
      f_star_ = f_star_.cwiseMax(lower_).cwiseMin(upper_);
      rates(f_star_, tau + h, h, in, rate2_, scratch, d.flags, false);
      const int q = std::min(p + 1, kHistory);
      theta_pred_ = theta_;
      theta_pred_.noalias() += (h * kAm[q - 1][0]) * rate2_;
      for (int j = 1; j < q; ++j) theta_pred_.noalias() += (h * kAm[q - 1][j]) * history_[j - 1];
      // The corrector combines limited rates with weights of both signs: keep the step itself
      // inside the speed limits (uniformly) and the result inside the position limits.
      rate_ = (theta_pred_ - theta_) / h;
      apply_limits(theta_, h, rate_, d.flags);
      integrate(h, rate_);
    }
    theta_ = theta_.cwiseMax(lower_).cwiseMin(upper_);
  }
  // The shaper (eq. 36) follows the IK's theta, moving linearly over the period.
  out.ik_velocity = (theta_ - theta_start_) / dt;
  for (int i = 0; i < n_; ++i) {
    const Scalar sent = theta_start_[i] + dev_c_[i];  // the command of the last period
    Scalar dev = dev_c_[i], vdev = theta_dot_c_[i] - out.ik_velocity[i];
    shaper_.advance_deviation(dev, vdev);
    Scalar position = theta_[i] + dev, velocity = out.ik_velocity[i] + vdev;
    bool clamped = false;
    // Commands obey the limits too: the shaper's zero can overshoot, and inside a period its
    // speed can pass theta_c' at the period's end, so the position stream is held to the speed
    // limit as well (a drive following positions sees (theta_c - sent) / dt).
    const Scalar move = position - sent, max_move = vmax_[i] * dt;
    if (std::abs(move) > max_move) {
      position = sent + (move > 0 ? max_move : -max_move);
      // As in integrate(): far from 0, the rounded sum can land half an ulp further.
      if (std::abs(position - sent) > max_move * speed_slack()) {
        position = std::nextafter(position, sent);
      }
      clamped = true;
      d.flags.velocity_limited = true;
    }
    if (position > upper_[i] || position < lower_[i]) {
      position = std::min(std::max(position, lower_[i]), upper_[i]);
      velocity = 0;
      clamped = true;
      d.flags.position_limited = true;
    }
    if (std::abs(velocity) > vmax_[i]) {
      velocity = velocity > 0 ? vmax_[i] : -vmax_[i];
      d.flags.velocity_limited = true;
    }
    dev_c_[i] = clamped ? position - theta_[i] : dev;
    theta_dot_c_[i] = velocity;
    out.command_position[i] = position;
  }
  if (!detail::all_finite(out.command_position) || !detail::all_finite(theta_dot_c_) ||
      !detail::all_finite(theta_)) {
    // Cannot happen with finite inputs; kept so that no NaN ever leaves the solver.
    if (!detail::all_finite(theta_)) theta_ = theta_start_;
    if (!detail::all_finite(dev_c_)) dev_c_.setZero();
    theta_dot_c_.setZero();
    out.ik_velocity.setZero();
    out.command_position = theta_ + dev_c_;
    d.flags.numerical_failure = true;
  }
  out.ik_position = theta_;
  out.command_velocity = theta_dot_c_;
  const bool degraded = d.flags.orientation_singular || d.flags.numerical_failure ||
                        (d.flags.damped && d.eps.maxCoeff() > Scalar(params_.degraded_error));
  if (degraded) {
    out.status = StepStatus::Degraded;
  } else if (d.flags.velocity_limited || d.flags.position_limited) {
    out.status = StepStatus::Limited;
  } else {
    out.status = StepStatus::Ok;
  }
  return out.status;
}

template <int NB, int NA, Method kMethod, typename Orientation, typename Scalar>
StaticSolveResult DualArmIk<NB, NA, kMethod, Orientation, Scalar>::solve_static(
    const TorsoVector& qb, const Reference& left, const Reference& right, ArmVector& q_left,
    ArmVector& q_right, const StaticSolveOptions& options) const {
  StaticSolveResult result;
  const auto count = [](const char* what, Eigen::Index got, int want, const char* of) {
    return "solve_static: " + std::string(what) + " has " + std::to_string(got) + " values, " + of +
           " has " + std::to_string(want) + " joints";
  };
  // The first fault found, as check_input() reports it.
  if (qb.size() != nb_) {
    result.message = count("the torso position", qb.size(), nb_, "the torso");
  } else if (q_left.size() != na1_) {
    result.message = count("q_left", q_left.size(), na1_, "the left arm");
  } else if (q_right.size() != na2_) {
    result.message = count("q_right", q_right.size(), na2_, "the right arm");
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
  Input in = make_input();
  in.torso_position = qb;
  in.reference = {left, right};
  if (const InputFault fault = check_input(in); fault != InputFault::None) {
    result.message = std::string("solve_static: ") + to_string(fault);
    return result;
  }
  Tip tl = kin_.make_tip(0), tr = kin_.make_tip(1);
  const Scalar mp = Scalar(params_.position_weight), ma = Scalar(params_.orientation_weight);
  std::array<ArmVector*, 2> q{&q_left, &q_right};
  const std::array<int, 2> offset{0, na1_};
  for (int k = 0; k < 2; ++k) {
    *q[k] = q[k]->cwiseMax(lower_.segment(offset[k], q[k]->size()))
                .cwiseMin(upper_.segment(offset[k], q[k]->size()));
  }
  for (int it = 0; it <= options.max_iterations; ++it) {
    kin_.compute(qb, q_left, q_right, tl, tr);
    bool done = true;
    for (int k = 0; k < 2; ++k) {
      Tip& t = k == 0 ? tl : tr;
      const Reference& r = in.reference[k];
      // Rotation-vector error for the Newton step, whatever the solver's convention.
      const Vector6 E =
          pose_error<RotationVector, Scalar>(r.position, r.rotation, t.position, t.rotation);
      result.error[k] = double(weighted_norm<Scalar>(E, mp, ma));
      if (result.error[k] > options.tolerance) done = false;
      if (it == options.max_iterations) continue;
      const auto J1 = t.jacobian.rightCols(q[k]->size());
      Matrix6 A = J1 * J1.transpose();
      A.diagonal().array() += Scalar(options.damping * options.damping);
      ArmVector dq = J1.transpose() * A.ldlt().solve(E);
      const Scalar biggest = dq.cwiseAbs().maxCoeff();
      if (biggest > Scalar(options.max_step)) dq *= Scalar(options.max_step) / biggest;
      *q[k] = (*q[k] + dq)
                  .cwiseMax(lower_.segment(offset[k], q[k]->size()))
                  .cwiseMin(upper_.segment(offset[k], q[k]->size()));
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
  for (int i = 0; i < nb_; ++i) {
    if (qb[i] < kin_.torso_lower()[i] || qb[i] > kin_.torso_upper()[i]) {
      why += "; note: torso joint '" + kin_.torso_names()[static_cast<std::size_t>(i)] +
             "' is at " + detail::round_trip(qb[i]) + ", outside its limits [" +
             detail::round_trip(kin_.torso_lower()[i]) + ", " +
             detail::round_trip(kin_.torso_upper()[i]) + "]";
      break;
    }
  }
  result.message = why;
  return result;
}

}  // namespace eacik

#ifdef EACIK_EXTERN_TEMPLATES
// The project's own targets link these instantiations precompiled (src/instances/), which
// keeps their build time down; users' code instantiates what it uses, with its own flags.
namespace eacik {
extern template class DualArmIk<3, 8, Method::EacIk, RotationVector, double>;
extern template class DualArmIk<3, 8, Method::EacIk, EulerZYX, double>;
extern template class DualArmIk<3, 8, Method::Znn, RotationVector, double>;
extern template class DualArmIk<3, 8, Method::Dls, RotationVector, double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, Method::EacIk, RotationVector,
                                double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, Method::EacIk, EulerZYX, double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, Method::Znn, RotationVector,
                                double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, Method::Dls, RotationVector,
                                double>;
}  // namespace eacik
#endif
