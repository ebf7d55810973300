// The real-time dual-arm IK solver: a pipeline of stages, one call of step() per control period.
//   tasks (stages/task.hpp) -> secondary input (stages/secondary.hpp) -> law (stages/law_*.hpp)
//   -> limits (stages/limits.hpp) -> integrator (stages/integrator.hpp) -> shaper (shaper.hpp)
// The law and the integrator are policies (template parameters); step() only orchestrates.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "eacik/kinematics.hpp"
#include "eacik/orientation.hpp"
#include "eacik/params.hpp"
#include "eacik/shaper.hpp"
#include "eacik/stages/command.hpp"
#include "eacik/static_solve.hpp"
#include "eacik/types.hpp"

namespace eacik {

/// What every dual-arm solver of a torso of NB joints and two arms of NA joints offers, whatever
/// its law: the step's types are the same, so a controller can switch methods at run time.
template <int NB, int NA, typename Scalar = double>
class DualArmSolver {
 public:
  using Kinematics = DualArmKinematics<NB, NA, Scalar>;
  static constexpr int kJoints = add_sizes(NA, NA);       ///< both arms' joints, left then right
  using TorsoVector = typename Kinematics::TorsoVector;   ///< [rad] or [m]
  using ArmVector = typename Kinematics::ArmVector;       ///< one arm [rad] or [m]
  using JointVector = Eigen::Matrix<Scalar, kJoints, 1>;  ///< both arms [rad] or [m]
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Reference = PoseReference<Scalar>;
  using Input = StepInput<NB, kJoints, Scalar>;  ///< see StepInput
  using Output = StepOutput<kJoints, Scalar>;    ///< see StepOutput
  using Diagnostics = StepDiagnostics<Scalar>;   ///< see StepDiagnostics

  virtual ~DualArmSolver() = default;

  /// One control period. Never throws, allocates or returns non-finite values.
  virtual StepStatus step(const Input& input, Output& output) noexcept = 0;
  /// Restarts at rest at (q_left, q_right); throws ParameterError when a value is outside the
  /// limits, not finite or of the wrong size. Not for the control loop's hot path.
  virtual void reset(const ArmVector& q_left, const ArmVector& q_right) = 0;
  /// Sets the posture target q* of the posture objective (both arms, left first); throws
  /// ParameterError when it is of the wrong size or outside the limits.
  virtual void set_posture(const JointVector& posture) = 0;

  /// An Input sized for this solver (allocates for Dynamic sizes: call before the loop).
  virtual Input make_input() const = 0;
  /// An Output sized for this solver (allocates for Dynamic sizes: call before the loop).
  virtual Output make_output() const = 0;

  virtual const Kinematics& kinematics() const = 0;    ///< the arms' kinematics
  virtual const SolverParams& params() const = 0;      ///< validated parameters
  virtual const JointVector& position() const = 0;     ///< IK state theta [rad] or [m]
  virtual const JointVector& lower_limit() const = 0;  ///< [rad] or [m]
  virtual const JointVector& upper_limit() const = 0;  ///< [rad] or [m]
  virtual const JointVector& speed_limit() const = 0;  ///< effective [rad/s] or [m/s]
  virtual int num_joints() const = 0;                  ///< both arms' joints
  virtual const char* method() const = 0;              ///< "eac", "znn", "dls", ...

  /// Brings both arms onto the given poses at torso position qb, from (and into) q_left,
  /// q_right: solve_static() over this solver's kinematics and weights. Not real-time.
  StaticSolveResult solve_static(
      const TorsoVector& qb, const Reference& left, const Reference& right, ArmVector& q_left,
      ArmVector& q_right,
      const StaticSolveOptions& options = StaticSolveOptions::defaults<Scalar>()) const {
    return eacik::solve_static(kinematics(), params(), qb, left, right, q_left, q_right, options);
  }
};

/// Dual-arm IK on a torso of NB joints (given, not solved) and two arms of NA joints each, with
/// the law Law (EacLaw, ZnnLaw, DlsLaw, SyncLaw or one of the same shape) and the integrator
/// Integration. One call of step() per control period: it never allocates, never throws and never
/// returns NaN. NB, NA may be Eigen::Dynamic (any robot, arms may differ); Orientation is
/// RotationVector or EulerZYX; Scalar is double or float.
template <int NB, int NA, typename Law = EacLaw, typename Orientation = RotationVector,
          typename Scalar = double,
          template <int, typename> class Integration = ConfiguredIntegrator>
class DualArmIk final : public DualArmSolver<NB, NA, Scalar> {
  using Base = DualArmSolver<NB, NA, Scalar>;

 public:
  using Base::kJoints;
  using typename Base::ArmVector;
  using typename Base::Diagnostics;
  using typename Base::Input;
  using typename Base::JointVector;
  using typename Base::Kinematics;
  using typename Base::Output;
  using typename Base::Reference;
  using typename Base::TorsoVector;
  using typename Base::Vector3;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  /// Builds the kinematics and workspace; throws ModelError / ParameterError. Starts at rest at
  /// the zero configuration clamped into the joint limits: call reset() with the real one.
  DualArmIk(const Model& model, const DualArmTopology& topology,
            const SolverParams& params = SolverParams{});

  void reset(const ArmVector& q_left, const ArmVector& q_right) override;
  void set_posture(const JointVector& posture) override;
  StepStatus step(const Input& input, Output& output) noexcept override;
  Input make_input() const override;
  Output make_output() const override;

  const Kinematics& kinematics() const override { return kin_; }
  const SolverParams& params() const override { return params_; }
  const JointVector& position() const override { return theta_; }
  const JointVector& lower_limit() const override { return limits_.lower(); }
  const JointVector& upper_limit() const override { return limits_.upper(); }
  const JointVector& speed_limit() const override { return limits_.speed(); }
  int num_joints() const override { return n_; }
  const char* method() const override { return Law::kName; }
  const JointVector& posture() const { return secondary_.posture(); }  ///< q* [rad] or [m]

 private:
  using Tip = typename Kinematics::Tip;
  using TaskJacobian = Eigen::Matrix<Scalar, 6, Kinematics::kChain>;
  using ArmJacobian = Eigen::Matrix<Scalar, 6, NA>;
  using Terms = LawTerms<NA, Scalar>;
  using LawImpl = typename Law::template Impl<NA, Scalar>;

  // The evaluation the integrator and the limit-aware solve call: the stages at one state.
  struct Evaluation;

  // Kinematics, task errors and the arms' task Jacobians at IK state theta, tau [s] into the
  // period: the tasks stage.
  void prepare(const JointVector& theta, Scalar tau, const Input& in, StepFlags& flags);
  // The law's terms at the prepared state with law gain k [1/s], every joint free.
  Terms law_terms(Scalar k) const;
  // Secondary input, law and limits at the prepared state for a step of h [s] and law gain k.
  void solve(const JointVector& theta, Scalar h, Scalar k, const Input& in, bool diagnose,
             JointVector& rate, StepFlags& flags);
  // Both: f(theta) at tau.
  void evaluate(const JointVector& theta, Scalar tau, Scalar h, Scalar k, const Input& in,
                JointVector& rate, StepFlags& flags);
  SubstepSignals<Scalar> signals(Scalar eps_max, const JointVector& rate);
  // The period's integration, by the law (sub-steps, limits inside the solve): the step's
  // diagnostics and flags.
  void integrate(const Input& in, Diagnostics& d);
  // The period as a retreat out of a limit trap: theta toward the configuration that tracked these
  // inputs (RetreatTargets), inside the limits; returns the distance left, max over joints [rad]
  // or [m].
  Scalar retreat(const Input& in, Diagnostics& d);
  // The retreat's joint rate corrected by the law's relative task (a law with kKeepsRelative), at
  // the state step() prepared at theta_ for this period.
  void keep_relative(JointVector& rate);
  // Whether the references and the torso held still since the last period (and remember them).
  bool still(const Input& in);
  void shape(Output& out, StepFlags& flags);
  InputFault check_input(const Input& in) const;
  void stop();
  StepStatus reject(Output& out, InputFault fault);
  void require_within_limits(const JointVector& q, const char* caller, const char* what) const;
  const TaskJacobian& task_jacobian(int k) const {
    if constexpr (!Orientation::kGeometricRows) return J_[k];
    return own_jacobian_[k] ? J_[k] : tip_[k].jacobian;
  }

  Kinematics kin_;
  SolverParams params_;
  CommandShaper<Scalar> shaper_;
  int nb_, n_;
  std::array<int, 2> na_;

  // Stages.
  JointLimits<kJoints, Scalar> limits_;
  SaturatedSolve<kJoints, Scalar> saturation_;
  SecondaryStage<NA, Scalar> secondary_;
  LawImpl law_;
  Integration<kJoints, Scalar> integrator_;
  SubstepChoice<Scalar> substeps_;
  StallRecovery<Scalar> recovery_;
  Scalar gain_fixed_ = 0, gain_adaptive_ = 0;  // the law's gain at substeps, max_substeps [1/s]

  // State. The shaper's: theta_c - theta (at the end of the last period, so the command sent is
  // theta_ + dev_c_) and theta_c'. Kept relative to theta, a command at rest on a held theta
  // stays exactly on it in any precision (CommandShaper::advance_deviation).
  JointVector theta_, dev_c_, theta_dot_c_;

  // Workspace (sized at construction).
  std::array<Tip, 2> tip_;
  std::array<TaskJacobian, 2> J_;  // task Jacobians in the orientation convention
  std::array<bool, 2> own_jacobian_{{!Orientation::kGeometricRows, !Orientation::kGeometricRows}};
  std::array<ArmJacobian, 2> J1_, Jw_;  // arm columns J1k, and with held joints' columns zeroed
  std::array<Vector6, 2> a_;            // a_k = Ykr' - J2k thb'
  TaskState<Scalar> task_;
  ArmInverses<Scalar> inverses_;
  // The free joints (1) of each arm's inverse in inverses_, valid since the last prepare().
  JointVector factored_free_;
  std::array<bool, 2> factored_{{false, false}};
  HandPosesFor<Law, NA, Scalar> poses_;  // filled for a law that reads them (else empty)
  LawReport<Scalar> law_report_;
  SaturationReport<Scalar> saturation_report_;
  TorsoVector qb_;
  ArmVector q1_, q2_;
  JointVector u_, rate_, theta_start_, lo_, hi_, correction_;
  // The joints free (1) or held (0) in the retreat's relative correction, for a law that keeps
  // the relative pose (kKeepsRelative); nothing for the others.
  struct NoMask {};
  std::conditional_t<keeps_relative<Law>::value, JointVector, NoMask> retreat_free_;
  // Where a retreat goes: the configurations that tracked (keyed by the references and the torso).
  RetreatTargets<kJoints, NB, Scalar> retreat_targets_;
  // The last period's inputs, for still().
  TorsoVector last_qb_;
  std::array<Reference, 2> last_ref_;
  bool have_last_ = false;
};

/// EAC-IK on a torso of NB joints and two arms of NA.
template <int NB, int NA, typename Orientation = RotationVector, typename Scalar = double>
using EacIk = DualArmIk<NB, NA, EacLaw, Orientation, Scalar>;
/// ZNN baseline.
template <int NB, int NA, typename Orientation = RotationVector, typename Scalar = double>
using ZnnIk = DualArmIk<NB, NA, ZnnLaw, Orientation, Scalar>;
/// Damped-least-squares baseline.
template <int NB, int NA, typename Orientation = RotationVector, typename Scalar = double>
using DlsIk = DualArmIk<NB, NA, DlsLaw, Orientation, Scalar>;
/// The relative pose of the hands first (stages/law_sync.hpp), strict or weighted.
template <int NB, int NA, typename Orientation = RotationVector, typename Scalar = double>
using SyncIk = DualArmIk<NB, NA, SyncLaw, Orientation, Scalar>;
/// EAC-IK for the paper's robot (nb = 3, na = 8).
using PaperEacIk = EacIk<3, 8>;
/// EAC-IK for any robot, sizes at run time.
using DynamicEacIk = EacIk<Eigen::Dynamic, Eigen::Dynamic>;

/// The methods make_solver() builds.
enum class Method {
  EacIk,  ///< error-adaptive competition, 3-row reduced system (eq. 24)
  Znn,    ///< zeroing neural network on each hand's error
  Dls,    ///< damped least squares on each hand's error
  Sync,   ///< the hands' relative pose first, then their absolute poses (SyncParams)
};

/// A solver of the given method behind the common interface (to switch methods at run time);
/// throws as the constructors do.
template <int NB, int NA, typename Orientation = RotationVector, typename Scalar = double>
std::unique_ptr<DualArmSolver<NB, NA, Scalar>> make_solver(Method method, const Model& model,
                                                           const DualArmTopology& topology,
                                                           const SolverParams& params = {}) {
  switch (method) {
    case Method::Znn:
      return std::make_unique<ZnnIk<NB, NA, Orientation, Scalar>>(model, topology, params);
    case Method::Dls:
      return std::make_unique<DlsIk<NB, NA, Orientation, Scalar>>(model, topology, params);
    case Method::Sync:
      return std::make_unique<SyncIk<NB, NA, Orientation, Scalar>>(model, topology, params);
    case Method::EacIk:
      break;
  }
  return std::make_unique<EacIk<NB, NA, Orientation, Scalar>>(model, topology, params);
}

// ---------------------------------------------------------------------------------------------

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
struct DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::Evaluation {
  DualArmIk& ik;
  const JointVector& theta;
  const Input& in;
  Terms terms;

  // The law's rate with the joints where `free` is 0 held at `fixed` (null: none held).
  void solve(const JointVector* free, const JointVector* fixed, JointVector& rate) {
    if (free) {
      for (int k = 0; k < 2; ++k) {
        ik.Jw_[k] = ik.J1_[k] * terms.arm(*free, k).asDiagonal();
        terms.free_jacobian[k] = &ik.Jw_[k];
        if constexpr (reads_poses<Law>::value) {
          ik.poses_.free[k] = ik.poses_.geometric[k] * terms.arm(*free, k).asDiagonal();
        }
      }
    } else {
      terms.free_jacobian = terms.jacobian;
    }
    terms.free = free;
    const JointVector* user = in.use_secondary ? &in.secondary : nullptr;
    if (ik.secondary_.needs_inverses(user != nullptr) || ik.law_.needs_inverses()) {
      const Scalar lambda2 =
          Scalar(ik.params_.secondary.arm_damping * ik.params_.secondary.arm_damping);
      for (int k = 0; k < 2; ++k) {
        // An arm whose free joints are those of its last factorization at this state keeps its
        // inverse: the limit-aware solve holds one joint a pass, in one arm.
        auto last = ik.secondary_.arm(ik.factored_free_, k);
        const bool same = free ? (last.array() == terms.arm(*free, k).array()).all()
                               : (last.array() == Scalar(1)).all();
        if (ik.factored_[k] && same) continue;
        ik.inverses_.factor(k, *terms.free_jacobian[k], lambda2);
        if (free) {
          last = terms.arm(*free, k);
        } else {
          last.setOnes();
        }
        ik.factored_[k] = true;
      }
    }
    ik.secondary_.compute(theta, terms.jacobian, terms.free_jacobian, ik.a_, user, free, fixed,
                          ik.inverses_, ik.u_);
    // The report (damping, smallest eigenvalue: rank loss) is that of the law with every joint
    // free: joints held at their limits are not a rank loss of the arm.
    LawReport<Scalar> held;
    LawReport<Scalar>& report = free ? held : ik.law_report_;
    report = LawReport<Scalar>{};
    ik.law_.solve(terms, ik.u_, rate, report);
  }
  // The part of the last solve's rate that scales with the task rate.
  void task_part(JointVector& task) { ik.law_.task_part(terms, task); }
  // Whether the last solve's held joints left the law's first task short of rank.
  bool short_of_rank() const {
    if constexpr (reports_short_rank<LawImpl>::value) {
      return ik.law_.short_of_rank();
    } else {
      return false;
    }
  }
};

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::DualArmIk(const Model& model,
                                                                    const DualArmTopology& topology,
                                                                    const SolverParams& params)
    : kin_(model, topology),
      params_((params.template validate<Scalar>(), params)),
      shaper_(Scalar(params.shaper.damping), Scalar(params.shaper.frequency), Scalar(params.dt)),
      nb_(kin_.nb()),
      n_(kin_.na(0) + kin_.na(1)),
      na_{kin_.na(0), kin_.na(1)},
      law_(params, kin_.na(0), kin_.na(1)),
      integrator_(params.integration, kin_.na(0) + kin_.na(1)),
      substeps_(params.integration, Scalar(params.task.gain), Scalar(params.dt)),
      recovery_(params.recovery) {
  if (NA != Eigen::Dynamic && na_[0] != na_[1]) throw ModelError("solver: arms differ in length");
  const Scalar k = Scalar(params_.task.gain), dt = Scalar(params_.dt);
  gain_fixed_ = params_.integration.law_gain(k, dt / Scalar(params_.integration.substeps));
  gain_adaptive_ = params_.integration.law_gain(k, dt / Scalar(params_.integration.max_substeps));
  const auto stack = [&](const ArmVector& l, const ArmVector& r) {
    JointVector v(n_);
    v << l, r;
    return v;
  };
  const JointVector lower = stack(kin_.arm_lower(0), kin_.arm_lower(1));
  const JointVector upper = stack(kin_.arm_upper(0), kin_.arm_upper(1));
  const JointVector vmax = stack(kin_.arm_velocity_limit(0), kin_.arm_velocity_limit(1))
                               .cwiseMin(Scalar(params_.limits.max_joint_speed));
  limits_ = JointLimits<kJoints, Scalar>(lower, upper, vmax);
  saturation_ = SaturatedSolve<kJoints, Scalar>(vmax, Law::kGroups, na_[0], Law::kTaskRows,
                                                holds_stuck_first<Law>::value);
  std::vector<int> continuous;
  for (int a = 0; a < 2; ++a) {
    for (int i = 0; i < na_[a]; ++i) {
      if (model.joints()[topology.arms[a][i]].type == JointType::Continuous) {
        continuous.push_back(a == 0 ? i : na_[0] + i);
      }
    }
  }
  SecondaryParams secondary = params_.secondary;
  if constexpr (owns_feedforward<Law>::value) secondary.feedforward = false;
  secondary_ =
      SecondaryStage<NA, Scalar>(secondary, na_[0], na_[1], lower, upper, std::move(continuous));
  for (int a = 0; a < 2; ++a) {
    tip_[a] = kin_.make_tip(a);
    J_[a] = tip_[a].jacobian;
    J1_[a].setZero(6, na_[a]);
    Jw_[a].setZero(6, na_[a]);
    if constexpr (reads_poses<Law>::value) {
      poses_.geometric[a].setZero(6, na_[a]);
      poses_.free[a].setZero(6, na_[a]);
    }
    a_[a].setZero();
  }
  task_.position_weight = Scalar(params_.task.position_weight);
  task_.orientation_weight = Scalar(params_.task.orientation_weight);
  task_.gamma = Scalar(params_.task.gamma);
  qb_.setZero(nb_);
  last_qb_.setZero(nb_);
  retreat_targets_.resize(n_, nb_);
  q1_.setZero(na_[0]);
  q2_.setZero(na_[1]);
  for (JointVector* v : {&u_, &rate_, &theta_start_, &lo_, &hi_, &correction_, &factored_free_}) {
    v->setZero(n_);
  }
  if constexpr (keeps_relative<Law>::value) retreat_free_.setOnes(n_);
  theta_ = JointVector::Zero(n_).cwiseMax(lower).cwiseMin(upper);
  dev_c_.setZero(n_);
  theta_dot_c_.setZero(n_);
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
void DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::reset(const ArmVector& q_left,
                                                                     const ArmVector& q_right) {
  if (q_left.size() != na_[0] || q_right.size() != na_[1]) {
    throw ParameterError("reset: expected " + std::to_string(na_[0]) + " + " +
                         std::to_string(na_[1]) + " joint positions, got " +
                         std::to_string(q_left.size()) + " + " + std::to_string(q_right.size()));
  }
  JointVector q(n_);
  q << q_left, q_right;
  require_within_limits(q, "reset", "position");
  theta_ = q;
  dev_c_.setZero();
  theta_dot_c_.setZero();
  integrator_.restart();
  substeps_.restart();
  recovery_.reset();
  have_last_ = false;
  retreat_targets_.clear();
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
void DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::require_within_limits(
    const JointVector& q, const char* caller, const char* what) const {
  for (int i = 0; i < n_; ++i) {
    const Scalar lo = limits_.lower()[i], hi = limits_.upper()[i];
    if (!std::isfinite(double(q[i])) || q[i] < lo || q[i] > hi) {
      const std::string name = i < na_[0] ? kin_.arm_names(0)[i] : kin_.arm_names(1)[i - na_[0]];
      // Every digit: a measured position a rounding beyond its limit must not read as inside.
      throw ParameterError(std::string(caller) + ": joint '" + name + "' " + what + " " +
                           detail::round_trip<Scalar>(q[i]) + " is not finite or outside [" +
                           detail::round_trip<Scalar>(lo) + ", " + detail::round_trip<Scalar>(hi) +
                           "]");
    }
  }
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
void DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::set_posture(
    const JointVector& posture) {
  if (posture.size() != n_) {
    throw ParameterError("set_posture: expected " + std::to_string(n_) + " joint positions, got " +
                         std::to_string(posture.size()));
  }
  require_within_limits(posture, "set_posture", "target");
  secondary_.set_posture(posture);
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
typename DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::Output
DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::make_output() const {
  Output out;
  out.command_position = theta_ + dev_c_;
  out.command_velocity = theta_dot_c_;
  out.ik_position = theta_;
  out.ik_velocity.setZero(n_);
  return out;
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
typename DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::Input
DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::make_input() const {
  Input in;
  in.torso_position.setZero(nb_);
  in.torso_velocity.setZero(nb_);
  in.secondary.setZero(n_);
  return in;
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
InputFault DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::check_input(
    const Input& in) const {
  if (in.torso_position.size() != nb_ || in.torso_velocity.size() != nb_) {
    return InputFault::TorsoSize;
  }
  const Scalar limit = Scalar(params_.input_limit);
  if (!detail::bounded(in.torso_position, limit)) return InputFault::TorsoPosition;
  if (!detail::bounded(in.torso_velocity, limit)) return InputFault::TorsoVelocity;
  for (int k = 0; k < 2; ++k) {
    if (const InputFault f = detail::check_reference(in.reference[k], k, limit);
        f != InputFault::None) {
      return f;
    }
  }
  if (in.use_secondary && (in.secondary.size() != n_ || !detail::bounded(in.secondary, limit))) {
    return InputFault::Secondary;
  }
  return InputFault::None;
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
void DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::stop() {
  // A held, real stop: the shaper's state says what was sent (theta_c' = 0), and the multistep
  // history restarts, as its slopes were taken one period earlier than it assumes.
  theta_dot_c_.setZero();
  integrator_.restart();
  substeps_.forget_last();
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
StepStatus DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::reject(Output& out,
                                                                            InputFault fault) {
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

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
void DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::prepare(const JointVector& theta,
                                                                       Scalar tau, const Input& in,
                                                                       StepFlags& flags) {
  qb_ = in.torso_position + tau * in.torso_velocity;
  q1_ = theta.head(na_[0]);
  q2_ = theta.tail(na_[1]);
  kin_.compute(qb_, q1_, q2_, tip_[0], tip_[1]);
  factored_ = {false, false};  // new Jacobians: the inverses are factored again
  bool singular = false;
  std::array<Vector6, 2> E;
  for (int k = 0; k < 2; ++k) {
    const Reference& r = in.reference[k];
    // References move on with their own velocity inside the period (first order).
    const Vector3 p_ref = r.position + tau * r.linear_velocity;
    const Matrix3 R_ref =
        tau == Scalar(0) ? r.rotation
                         : Matrix3(so3_exp<Scalar>(Vector3(tau * r.angular_velocity)) * r.rotation);
    E[k] = pose_error<Orientation, Scalar>(p_ref, R_ref, tip_[k].position, tip_[k].rotation);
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
      singular = true;
      if (!own_jacobian_[k]) J_[k] = tip_[k].jacobian;
      own_jacobian_[k] = true;
      J_[k].template bottomRows<3>().setZero();
      E[k].template tail<3>().setZero();
      rate_o.setZero();
    }
    if constexpr (reads_poses<Law>::value) {
      poses_.position[k] = tip_[k].position;
      poses_.rotation[k] = tip_[k].rotation;
      poses_.ref_position[k] = p_ref;
      poses_.ref_rotation[k] = R_ref;
      poses_.ref_linear[k] = r.linear_velocity;
      poses_.ref_angular[k] = r.angular_velocity;
      poses_.torso_twist[k].noalias() = tip_[k].jacobian.leftCols(nb_) * in.torso_velocity;
      poses_.geometric[k] = tip_[k].jacobian.rightCols(na_[k]);
    }
    a_[k].template head<3>() = r.linear_velocity;
    a_[k].template tail<3>() = rate_o;
    a_[k].noalias() -= task_jacobian(k).leftCols(nb_) * in.torso_velocity;
    J1_[k] = task_jacobian(k).rightCols(na_[k]);
  }
  task_.e1 = E[0];
  task_.e2 = E[1];
  task_.evaluate();
  flags.orientation_singular = flags.orientation_singular || singular;
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
typename DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::Terms
DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::law_terms(Scalar k) const {
  Terms t;
  t.task = &task_;
  t.jacobian = {&J1_[0], &J1_[1]};
  t.free_jacobian = t.jacobian;
  t.motion = &a_;
  t.inverses = &inverses_;
  if constexpr (reads_poses<Law>::value) t.poses = &poses_;
  t.gain = k;
  t.na = na_;
  return t;
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
void DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::solve(const JointVector& theta,
                                                                     Scalar h, Scalar k,
                                                                     const Input& in, bool diagnose,
                                                                     JointVector& rate,
                                                                     StepFlags& flags) {
  Evaluation e{*this, theta, in, law_terms(k)};
  e.terms.diagnose = diagnose;
  saturation_report_ = solve_within_limits(params_.limits.saturate_in_solve, limits_, saturation_,
                                           theta, h, e, lo_, hi_, rate, flags);
  flags.damped = flags.damped || law_report_.damped;
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
void DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::evaluate(const JointVector& theta,
                                                                        Scalar tau, Scalar h,
                                                                        Scalar k, const Input& in,
                                                                        JointVector& rate,
                                                                        StepFlags& flags) {
  prepare(theta, tau, in, flags);
  solve(theta, h, k, in, false, rate, flags);
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
SubstepSignals<Scalar> DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::signals(
    Scalar eps_max, const JointVector& rate) {
  SubstepSignals<Scalar> s;
  s.max_error = eps_max;
  s.rank_signals = Law::kRankSignals;
  if constexpr (Law::kRankSignals) {
    const Scalar dt = Scalar(params_.dt);
    const Scalar mp = task_.position_weight, ma = task_.orientation_weight;
    // The reduced system stalls at Euler 1 ms near rank loss of N (docs/solver.md): there the
    // minimum-norm correction grows, and one step of it moves a hand across its error further
    // than the error itself (a second-order term no norm sees).
    if (substeps_.rank_check(eps_max, double(law_report_.min_eigenvalue))) {
      // The correction in a member: a product with an expression would evaluate it into a heap
      // temporary for run-time sizes.
      correction_ = rate - u_;
      for (int k = 0; k < 2; ++k) {
        Vector6 motion;
        motion.noalias() = J1_[k] * correction_.segment(k == 0 ? 0 : na_[0], na_[k]);
        s.near_rank_loss =
            s.near_rank_loss || dt * weighted_norm<Scalar>(motion, mp, ma) >
                                    Scalar(params_.integration.substep_singular_step) * eps_max;
      }
    }
    // References at rest relative to the error: no hand asked to move further in one period
    // than the error is large (a_k = Ykr' - J2k thb').
    s.references_at_rest = true;
    for (int k = 0; k < 2; ++k) {
      s.references_at_rest =
          s.references_at_rest && dt * weighted_norm<Scalar>(a_[k], mp, ma) < eps_max;
    }
  }
  return s;
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
void DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::shape(Output& out,
                                                                     StepFlags& flags) {
  shape_commands(shaper_, limits_, Scalar(params_.dt), theta_start_, theta_, dev_c_, theta_dot_c_,
                 out, flags);
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
void DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::integrate(const Input& in,
                                                                         Diagnostics& d) {
  const Scalar dt = Scalar(params_.dt);
  int m = params_.integration.substeps;
  StepFlags first;
  solve(theta_, dt / Scalar(m), gain_fixed_, in, true, rate_, first);
  if (const int adaptive = substeps_.choose(signals(task_.max_error(), rate_)); adaptive != m) {
    // Large transient or rank loss: more sub-steps, solved again for them (the first solve's
    // flags go with it).
    m = adaptive;
    first = StepFlags{};
    solve(theta_, dt / Scalar(m), gain_adaptive_, in, true, rate_, first);
  }
  const Scalar k = m == params_.integration.substeps ? gain_fixed_ : gain_adaptive_;
  report_first_evaluation(first, law_report_.min_eigenvalue, law_report_.damping,
                          saturation_report_, m, d);
  // Integration over the period's sub-steps; later evaluations add their flags.
  const Scalar h = dt / Scalar(m);
  integrate_substeps(
      integrator_, theta_, rate_, h, m,
      [&](const JointVector& theta, Scalar tau, JointVector& rate) {
        evaluate(theta, tau, h, k, in, rate, d.flags);
      },
      limits_, d.flags);
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
Scalar DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::retreat(const Input& in,
                                                                         Diagnostics& d) {
  d.flags.retreating = true;
  d.substeps = 1;
  // The multistep history does not hold across the retreat.
  integrator_.restart();
  const JointVector& target =
      retreat_targets_.target(in.reference, in.torso_position, secondary_.posture());
  // A law that holds the hands' relative pose (SyncLaw) corrects the joint-space retreat with its
  // relative task, at the state of the period's start.
  const auto correct = [&](JointVector& rate) {
    if constexpr (keeps_relative<Law>::value) {
      if (params_.recovery.keep_relative) keep_relative(rate);
    } else {
      (void)rate;
    }
  };
  return retreat_period(
      limits_, params_.recovery, Scalar(params_.dt), target,
      [&](const JointVector& q, const JointVector& t, JointVector& v) {
        secondary_.offset(q, t, v);
      },
      correct, theta_, rate_, lo_, d.flags);
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
void DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::keep_relative(JointVector& rate) {
  if constexpr (keeps_relative<Law>::value) {
    // v (the joint-space retreat) corrected with every joint free; a joint the correction would
    // carry across a position limit within the period is then held at that bound and the others
    // correct again: the clamp after it would stop that joint alone, and the relative pose with it.
    const Scalar dt = Scalar(params_.dt);
    Terms t = law_terms(gain_fixed_);
    correction_ = rate;
    law_.keep_relative(t, correction_, rate);
    retreat_free_.setOnes();
    for (int pass = 0; pass < n_; ++pass) {
      bool held = false;
      for (int i = 0; i < n_; ++i) {
        if (retreat_free_[i] == Scalar(0)) continue;
        const Scalar hi = (limits_.upper()[i] - theta_[i]) / dt;
        const Scalar lo = (limits_.lower()[i] - theta_[i]) / dt;
        if (rate[i] > hi) {
          correction_[i] = std::max(hi, Scalar(0));
        } else if (rate[i] < lo) {
          correction_[i] = std::min(lo, Scalar(0));
        } else {
          continue;
        }
        retreat_free_[i] = 0;
        held = true;
      }
      if (!held) return;
      for (int k = 0; k < 2; ++k) {
        poses_.free[k] = poses_.geometric[k] * t.arm(retreat_free_, k).asDiagonal();
      }
      t.free = &retreat_free_;
      law_.keep_relative(t, correction_, rate);
    }
  } else {
    (void)rate;
  }
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
bool DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::still(const Input& in) {
  // Still: no torso rate, no reference twist, and positions and rotations as in the last period
  // to 1e-9 (m, rad, rotation-matrix entries).
  const Scalar tol = Scalar(1e-9);
  bool held = have_last_;
  if (nb_ > 0) {
    held = held && !(in.torso_velocity.cwiseAbs().maxCoeff() > tol) &&
           !((in.torso_position - last_qb_).cwiseAbs().maxCoeff() > tol);
  }
  held = references_still(in.reference, last_ref_, held, tol);
  last_qb_ = in.torso_position;
  have_last_ = true;
  return held;
}

template <int NB, int NA, typename Law, typename Orientation, typename Scalar,
          template <int, typename> class Integration>
StepStatus DualArmIk<NB, NA, Law, Orientation, Scalar, Integration>::step(const Input& in,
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
  // 1. The tasks at the period's start: the step's diagnostics, and the sub-steps they ask for.
  prepare(theta_, Scalar(0), in, d.flags);
  if (!detail::all_finite(task_.eps) || !detail::all_finite(task_.lambda)) {
    // Errors too large for their weighted norms (or gamma times them) to be finite: only inputs
    // and parameters far beyond any robot's scale get here. Nothing integrated, as for a NaN.
    return reject(out, InputFault::ErrorOverflow);
  }
  const Scalar eps_start = task_.max_error();
  d.e1 = task_.e1;
  d.e2 = task_.e2;
  d.e12 = task_.e12;
  d.eps = task_.eps;
  d.lambda = task_.lambda;
  d.cost = task_.cost;
  // 2. The period's motion: the law integrated over its sub-steps, or the retreat out of a limit
  // trap while one lasts (gap: the distance it has left).
  Scalar gap = std::numeric_limits<Scalar>::infinity();
  if (recovery_.retreating()) {
    gap = retreat(in, d);
  } else {
    integrate(in, d);
  }
  // 3. The shaper and the command's limits.
  shape(out, d.flags);
  // 4. A stall in a trap, with the inputs still, starts a retreat from the next period on; a
  // configuration that tracked is remembered (speed limits may bind there, as while the posture
  // objective moves a slow joint).
  if (params_.recovery.enabled) {
    const bool at_rest = still(in);
    recovery_.end_period(retreat_targets_, theta_start_, in.reference, in.torso_position, at_rest,
                         eps_start, d.flags, gap, dt);
  }
  out.status = period_status(d.flags, d.eps.maxCoeff(), Scalar(params_.degraded_error));
  return out.status;
}

}  // namespace eacik

#include "eacik/instances.hpp"
