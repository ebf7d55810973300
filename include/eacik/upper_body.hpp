// The torso in the solve: both hands' tasks solved over the torso's joints and both arms' joints
// at once, the torso's joints unknowns shared by the two hands (DualArmIk takes the torso as
// given). The same stages as DualArmIk (tasks, secondary input, law, limits inside the solve,
// integrator, shaper) on one coupled 12-row system: EAC-IK's reduced system N gets the torso's
// columns, ZNN and DLS solve the stacked 12 rows (docs/method.md §12, docs/solver.md).
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "eacik/decompositions.hpp"
#include "eacik/eac.hpp"
#include "eacik/kinematics.hpp"
#include "eacik/orientation.hpp"
#include "eacik/params.hpp"
#include "eacik/shaper.hpp"
#include "eacik/solver.hpp"
#include "eacik/types.hpp"

namespace eacik {

/// Dual-arm IK with the torso in the solve: the state is [torso; left arm; right arm] (NB + 2 NA
/// joints, Dynamic allowed), every joint inside its position and speed limits, the limit-aware
/// solve over all of them. Method::EacIk, Znn or Dls (Sync is not offered here), each with the
/// same secondary input (posture over every joint, projected into the null space of the stacked
/// 12-row task; feedforward), integrator, sub-steps and limits. One call of step() per control
/// period: it never allocates, never throws and never returns NaN. The ZNN and DLS rows are
/// damped by at least secondary.arm_damping (held joints can leave one hand's rows short of rank
/// while the stack keeps 12 free joints), and a stall against a limit starts the same retreat
/// as DualArmIk's (RecoveryParams).
template <int NB, int NA, typename Orientation = RotationVector, typename Scalar = double>
class UpperBodyIk {
 public:
  using Kinematics = DualArmKinematics<NB, NA, Scalar>;
  static constexpr int kJoints = add_sizes(NB, add_sizes(NA, NA));  ///< torso, left, right
  using JointVector = Eigen::Matrix<Scalar, kJoints, 1>;  ///< [torso; left; right] [rad] or [m]
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Reference = PoseReference<Scalar>;
  /// The step's input: the torso's fields are empty (the torso is solved), `secondary` has
  /// num_joints() entries, torso first.
  using Input = StepInput<0, kJoints, Scalar>;
  using Output = StepOutput<kJoints, Scalar>;   ///< commands for every joint, torso first
  using Diagnostics = StepDiagnostics<Scalar>;  ///< see StepDiagnostics

  /// Builds the kinematics and workspace; throws ModelError / ParameterError (Method::Sync is
  /// refused). Starts at rest at the zero configuration clamped into the limits: call reset().
  UpperBodyIk(const Model& model, const DualArmTopology& topology, Method method = Method::EacIk,
              const SolverParams& params = SolverParams{});

  /// Restarts at rest at q = [torso; left; right]; throws ParameterError when a value is outside
  /// the limits, not finite or of the wrong size. Not for the control loop's hot path.
  void reset(const JointVector& q);
  /// Sets the posture target q* of every joint, torso first; throws ParameterError when it is of
  /// the wrong size or outside the limits.
  void set_posture(const JointVector& posture);
  /// One control period. Never throws, allocates or returns non-finite values.
  StepStatus step(const Input& input, Output& output) noexcept;
  /// An Input sized for this solver (allocates for Dynamic sizes: call before the loop).
  Input make_input() const;
  /// An Output sized for this solver (allocates for Dynamic sizes: call before the loop).
  Output make_output() const;

  const Kinematics& kinematics() const { return kin_; }               ///< the arms' kinematics
  const SolverParams& params() const { return params_; }              ///< validated parameters
  const JointVector& position() const { return theta_; }              ///< IK state [rad] or [m]
  const JointVector& lower_limit() const { return limits_.lower(); }  ///< [rad] or [m]
  const JointVector& upper_limit() const { return limits_.upper(); }  ///< [rad] or [m]
  const JointVector& speed_limit() const { return limits_.speed(); }  ///< [rad/s] or [m/s]
  const JointVector& posture() const { return posture_; }             ///< q* [rad] or [m]
  int num_joints() const { return n_; }                               ///< torso and both arms
  int num_torso_joints() const { return nb_; }  ///< the first num_torso_joints()
  Method method() const { return method_; }     ///< the law
  /// Joint i's name (torso first, then left, then right).
  const std::string& joint_name(int i) const;

 private:
  using Tip = typename Kinematics::Tip;
  using TaskJacobian = Eigen::Matrix<Scalar, 6, Kinematics::kChain>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  using Vector12 = Eigen::Matrix<Scalar, 12, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Matrix12 = Eigen::Matrix<Scalar, 12, 12>;
  using Stack = Eigen::Matrix<Scalar, 12, kJoints>;  // [J1 torso, J1 arm, 0; J2 torso, 0, J2 arm]
  using Reduced = Eigen::Matrix<Scalar, 3, kJoints>;

  struct Evaluation {
    UpperBodyIk& ik;
    const JointVector& theta;
    const Input& in;
    void solve(const JointVector* free, const JointVector* fixed, JointVector& rate) {
      ik.law(theta, in, free, fixed, rate);
    }
    void task_part(JointVector& task) { ik.task_part(task); }
  };

  // The tasks at theta, tau [s] into the period: kinematics, errors, the stacked task Jacobian
  // S_ and the asked motion a_ (eq. 23's a_k, with no torso term: the torso is solved).
  void prepare(const JointVector& theta, Scalar tau, const Input& in, StepFlags& flags);
  // Secondary input and law with the joints where `free` is 0 held at `fixed` (null: none).
  void law(const JointVector& theta, const Input& in, const JointVector* free,
           const JointVector* fixed, JointVector& rate);
  void task_part(JointVector& task) const;
  // The limit-aware solve of the law for a step of h [s] with law gain k.
  void solve(const JointVector& theta, Scalar h, Scalar k, const Input& in, bool diagnose,
             JointVector& rate, StepFlags& flags);
  void integrate(const Input& in, Diagnostics& d);
  // The period as a retreat out of a limit trap (as DualArmIk's); returns the distance left.
  Scalar retreat(const Input& in, Diagnostics& d);
  // v = target - theta, a continuous joint toward the nearest turn of its target.
  void offset(const JointVector& theta, const JointVector& target, JointVector& v) const;
  InputFault check_input(const Input& in) const;
  StepStatus reject(Output& out, InputFault fault);
  void require_within_limits(const JointVector& q, const char* caller, const char* what) const;
  // u of the secondary stage: the objectives projected into the null space of Sw, the
  // feedforward Sw+ (a - S fixed), and `fixed` itself.
  void secondary(const JointVector& theta, const Input& in, const JointVector* free,
                 const JointVector* fixed);

  Kinematics kin_;
  SolverParams params_;
  Method method_;
  CommandShaper<Scalar> shaper_;
  int nb_, n_;
  std::array<int, 2> na_, offset_;  // joints per arm, first column of each arm in the state
  std::vector<std::string> names_;
  std::vector<int> continuous_;

  JointLimits<kJoints, Scalar> limits_;
  SaturatedSolve<kJoints, Scalar> saturation_;
  ConfiguredIntegrator<kJoints, Scalar> integrator_;
  SubstepChoice<Scalar> substeps_;
  StallRecovery<Scalar> recovery_;
  Scalar gain_fixed_ = 0, gain_adaptive_ = 0;  // the law's gain at substeps, max_substeps [1/s]

  // State: IK theta, and the shaper's theta_c - theta and theta_c' (as in DualArmIk).
  JointVector theta_, dev_c_, theta_dot_c_;

  // Workspace (sized at construction).
  std::array<Tip, 2> tip_;
  std::array<TaskJacobian, 2> J_;
  TaskState<Scalar> task_;
  Stack S_, Sw_;
  const Stack* free_stack_ = nullptr;  // S_ or Sw_
  Vector12 a_ = Vector12::Zero(), rhs_ = Vector12::Zero();
  Eigen::LDLT<Matrix12> inverse_, solve_;  // (Sw Sw^T + l^2 I) of u; the law's 12-row matrix
  const Eigen::LDLT<Matrix12>* law_solve_ = &solve_;  // solve_, or inverse_ where they agree
  bool factored_ = false;                             // inverse_ holds this evaluation's Sw
  Eigen::SelfAdjointEigenSolver<Matrix12> eig_;
  Reduced N_, Nw_;
  Eigen::Matrix<Scalar, kJoints, 3> B_;
  Eigen::Matrix<Scalar, 12, 3> T_;
  Vector3 W_ = Vector3::Zero(), task_rate_ = Vector3::Zero();
  Matrix3 A_ = Matrix3::Identity();
  bool diagnose_ = false;
  Scalar gain_ = 0;
  Scalar certify_ = 0;  // the certified bound on sigma_min(N) of the reported evaluation [-]
  LawReport<Scalar> report_;
  SaturationReport<Scalar> saturation_report_;
  typename Kinematics::TorsoVector qb_;
  typename Kinematics::ArmVector q1_, q2_;
  JointVector u_, z_, rate_, theta_start_, lo_, hi_, correction_, posture_, posture_weight_;
  // Where a retreat goes (keyed by the references alone: the torso is solved), and the last
  // references.
  RetreatTargets<kJoints, 0, Scalar> retreat_targets_;
  typename RetreatTargets<kJoints, 0, Scalar>::Key no_key_;  // the empty key
  std::array<Reference, 2> last_ref_;
  bool have_last_ = false;
};

// ---------------------------------------------------------------------------------------------

template <int NB, int NA, typename Orientation, typename Scalar>
UpperBodyIk<NB, NA, Orientation, Scalar>::UpperBodyIk(const Model& model,
                                                      const DualArmTopology& topology,
                                                      Method method, const SolverParams& params)
    : kin_(model, topology),
      params_((params.template validate<Scalar>(), params)),
      method_(method),
      shaper_(Scalar(params.shaper.damping), Scalar(params.shaper.frequency), Scalar(params.dt)),
      nb_(kin_.nb()),
      n_(kin_.nb() + kin_.na(0) + kin_.na(1)),
      na_{kin_.na(0), kin_.na(1)},
      offset_{kin_.nb(), kin_.nb() + kin_.na(0)},
      integrator_(params.integration, kin_.nb() + kin_.na(0) + kin_.na(1)),
      substeps_(params.integration, Scalar(params.task.gain), Scalar(params.dt)),
      recovery_(params.recovery) {
  switch (method_) {
    case Method::EacIk:
      params_.eac.template validate<Scalar>();
      break;
    case Method::Znn:
      params_.znn.template validate<Scalar>();
      break;
    case Method::Dls:
      params_.dls.template validate<Scalar>();
      break;
    default:
      throw ParameterError(
          "UpperBodyIk: the method must be Method::EacIk, Znn or Dls (the relative-first law "
          "solves with the torso given: use SyncIk)");
  }
  if (NA != Eigen::Dynamic && na_[0] != na_[1]) throw ModelError("solver: arms differ in length");
  const Scalar k = Scalar(params_.task.gain), dt = Scalar(params_.dt);
  gain_fixed_ = params_.integration.law_gain(k, dt / Scalar(params_.integration.substeps));
  gain_adaptive_ = params_.integration.law_gain(k, dt / Scalar(params_.integration.max_substeps));
  JointVector lower(n_), upper(n_), vmax(n_);
  lower << kin_.torso_lower(), kin_.arm_lower(0), kin_.arm_lower(1);
  upper << kin_.torso_upper(), kin_.arm_upper(0), kin_.arm_upper(1);
  vmax << kin_.torso_velocity_limit(), kin_.arm_velocity_limit(0), kin_.arm_velocity_limit(1);
  vmax = vmax.cwiseMin(Scalar(params_.limits.max_joint_speed));
  limits_ = JointLimits<kJoints, Scalar>(lower, upper, vmax);
  const bool reduced = method_ == Method::EacIk;
  saturation_ = SaturatedSolve<kJoints, Scalar>(vmax, 1, n_, reduced ? 3 : 12);
  names_ = kin_.torso_names();
  for (int a = 0; a < 2; ++a) {
    names_.insert(names_.end(), kin_.arm_names(a).begin(), kin_.arm_names(a).end());
  }
  std::vector<int> joints(topology.torso.begin(), topology.torso.end());
  for (int a = 0; a < 2; ++a)
    joints.insert(joints.end(), topology.arms[a].begin(), topology.arms[a].end());
  for (int i = 0; i < n_; ++i) {
    if (model.joints()[joints[i]].type == JointType::Continuous) continuous_.push_back(i);
  }
  // The posture target and weights as for DualArmIk's arms (stages/secondary.hpp).
  default_posture(lower, upper, posture_, posture_weight_);
  // The reported evaluation's smallest eigenvalue is certified as in EacLaw.
  certify_ = Scalar(params_.eac.singular_threshold);
  const double singular = params_.integration.substep_singular;
  if (params_.integration.max_substeps > params_.integration.substeps &&
      Scalar(singular) > certify_) {
    certify_ = Scalar(singular);
    while (std::sqrt(double(certify_ * certify_)) < singular) {
      certify_ = std::nextafter(certify_, std::numeric_limits<Scalar>::infinity());
    }
  }
  for (int a = 0; a < 2; ++a) {
    tip_[a] = kin_.make_tip(a);
    J_[a] = tip_[a].jacobian;
  }
  S_.setZero(12, n_);
  Sw_.setZero(12, n_);
  N_.setZero(3, n_);
  Nw_.setZero(3, n_);
  B_.setZero(n_, 3);
  T_.setZero();
  ldlt_factor<Scalar, 12>(Matrix12::Identity(), inverse_);
  ldlt_factor<Scalar, 12>(Matrix12::Identity(), solve_);
  symmetric_eigen<Scalar, 12>(Matrix12::Identity(), Eigen::EigenvaluesOnly, eig_);
  task_.position_weight = Scalar(params_.task.position_weight);
  task_.orientation_weight = Scalar(params_.task.orientation_weight);
  task_.gamma = Scalar(params_.task.gamma);
  qb_.setZero(nb_);
  q1_.setZero(na_[0]);
  q2_.setZero(na_[1]);
  for (JointVector* v : {&u_, &z_, &rate_, &theta_start_, &lo_, &hi_, &correction_}) {
    v->setZero(n_);
  }
  retreat_targets_.resize(n_, 0);
  theta_ = JointVector::Zero(n_).cwiseMax(lower).cwiseMin(upper);
  dev_c_.setZero(n_);
  theta_dot_c_.setZero(n_);
}

template <int NB, int NA, typename Orientation, typename Scalar>
const std::string& UpperBodyIk<NB, NA, Orientation, Scalar>::joint_name(int i) const {
  return names_.at(std::size_t(i));
}

template <int NB, int NA, typename Orientation, typename Scalar>
void UpperBodyIk<NB, NA, Orientation, Scalar>::require_within_limits(const JointVector& q,
                                                                     const char* caller,
                                                                     const char* what) const {
  if (q.size() != n_) {
    throw ParameterError(std::string(caller) + ": expected " + std::to_string(n_) +
                         " joint positions (torso first), got " + std::to_string(q.size()));
  }
  for (int i = 0; i < n_; ++i) {
    const Scalar lo = limits_.lower()[i], hi = limits_.upper()[i];
    if (!std::isfinite(double(q[i])) || q[i] < lo || q[i] > hi) {
      throw ParameterError(std::string(caller) + ": joint '" + names_[std::size_t(i)] + "' " +
                           what + " " + detail::round_trip<Scalar>(q[i]) +
                           " is not finite or outside [" + detail::round_trip<Scalar>(lo) + ", " +
                           detail::round_trip<Scalar>(hi) + "]");
    }
  }
}

template <int NB, int NA, typename Orientation, typename Scalar>
void UpperBodyIk<NB, NA, Orientation, Scalar>::reset(const JointVector& q) {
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

template <int NB, int NA, typename Orientation, typename Scalar>
void UpperBodyIk<NB, NA, Orientation, Scalar>::set_posture(const JointVector& posture) {
  require_within_limits(posture, "set_posture", "target");
  posture_ = posture;
}

template <int NB, int NA, typename Orientation, typename Scalar>
typename UpperBodyIk<NB, NA, Orientation, Scalar>::Input
UpperBodyIk<NB, NA, Orientation, Scalar>::make_input() const {
  Input in;
  in.secondary.setZero(n_);
  return in;
}

template <int NB, int NA, typename Orientation, typename Scalar>
typename UpperBodyIk<NB, NA, Orientation, Scalar>::Output
UpperBodyIk<NB, NA, Orientation, Scalar>::make_output() const {
  Output out;
  out.command_position = theta_ + dev_c_;
  out.command_velocity = theta_dot_c_;
  out.ik_position = theta_;
  out.ik_velocity.setZero(n_);
  return out;
}

template <int NB, int NA, typename Orientation, typename Scalar>
InputFault UpperBodyIk<NB, NA, Orientation, Scalar>::check_input(const Input& in) const {
  const Scalar limit = Scalar(params_.input_limit);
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

template <int NB, int NA, typename Orientation, typename Scalar>
StepStatus UpperBodyIk<NB, NA, Orientation, Scalar>::reject(Output& out, InputFault fault) {
  out.diagnostics = Diagnostics{};
  out.diagnostics.flags.bad_input = true;
  out.diagnostics.input_fault = fault;
  theta_dot_c_.setZero();
  integrator_.restart();
  substeps_.forget_last();
  out.command_position = theta_ + dev_c_;
  out.command_velocity.setZero(n_);
  out.ik_position = theta_;
  out.ik_velocity.setZero(n_);
  out.status = StepStatus::RejectedInput;
  return out.status;
}

template <int NB, int NA, typename Orientation, typename Scalar>
void UpperBodyIk<NB, NA, Orientation, Scalar>::prepare(const JointVector& theta, Scalar tau,
                                                       const Input& in, StepFlags& flags) {
  qb_ = theta.head(nb_);
  q1_ = theta.segment(offset_[0], na_[0]);
  q2_ = theta.segment(offset_[1], na_[1]);
  kin_.compute(qb_, q1_, q2_, tip_[0], tip_[1]);
  bool singular = false;
  std::array<Vector6, 2> E;
  for (int k = 0; k < 2; ++k) {
    const Reference& r = in.reference[k];
    const Vector3 p_ref = r.position + tau * r.linear_velocity;
    const Matrix3 R_ref =
        tau == Scalar(0) ? r.rotation
                         : Matrix3(so3_exp<Scalar>(Vector3(tau * r.angular_velocity)) * r.rotation);
    E[k] = pose_error<Orientation, Scalar>(p_ref, R_ref, tip_[k].position, tip_[k].rotation);
    Vector3 rate_o = Vector3::Zero();
    // The geometric Jacobian is the task Jacobian of a convention with geometric rows: no copy.
    const TaskJacobian* J = &tip_[k].jacobian;
    bool ok = true;
    if constexpr (!Orientation::kGeometricRows) {
      J_[k] = tip_[k].jacobian;
      ok = Orientation::to_task_jacobian(tip_[k].rotation, J_[k]);
      J = &J_[k];
    }
    ok = ok && Orientation::template reference_rate<Scalar>(R_ref, tip_[k].rotation,
                                                            r.angular_velocity, rate_o);
    if (!ok) {
      // Orientation rows unusable at the Euler singularity: track position only, say so.
      singular = true;
      J_[k] = tip_[k].jacobian;
      J_[k].template bottomRows<3>().setZero();
      J = &J_[k];
      E[k].template tail<3>().setZero();
      rate_o.setZero();
    }
    a_.template segment<3>(6 * k) = r.linear_velocity;
    a_.template segment<3>(6 * k + 3) = rate_o;
    // Hand k's rows of the stack: the torso's columns, then its own arm's.
    S_.block(6 * k, 0, 6, nb_) = J->leftCols(nb_);
    S_.block(6 * k, offset_[k], 6, na_[k]) = J->rightCols(na_[k]);
  }
  task_.e1 = E[0];
  task_.e2 = E[1];
  task_.evaluate();
  flags.orientation_singular = flags.orientation_singular || singular;
}

template <int NB, int NA, typename Orientation, typename Scalar>
void UpperBodyIk<NB, NA, Orientation, Scalar>::secondary(const JointVector& theta, const Input& in,
                                                         const JointVector* free,
                                                         const JointVector* fixed) {
  const Stack& Sw = *free_stack_;
  if (fixed) {
    u_ = *fixed;
  } else {
    u_.setZero();
  }
  const SecondaryParams& p = params_.secondary;
  const bool user = in.use_secondary;
  if (p.objective() || user) {
    z_.setZero();
    if (p.posture_gain > 0) {
      offset(theta, posture_, z_);
      z_ = Scalar(p.posture_gain) * posture_weight_.cwiseProduct(z_);
    }
    if (p.limit_avoidance_gain > 0) {
      for (int i = 0; i < n_; ++i) {
        const Scalar lo = limits_.lower()[i], hi = limits_.upper()[i], range = hi - lo;
        if (std::isfinite(double(range)) && range > Scalar(0)) {
          z_[i] -= Scalar(p.limit_avoidance_gain) * Scalar(2) *
                   (theta[i] - Scalar(0.5) * (hi + lo)) / (range * range);
        }
      }
    }
    if (user) z_ += in.secondary;
    if (free) z_ = z_.cwiseProduct(*free);
    // Into the null space of the stacked task: z - Sw^T (Sw Sw^T + l^2 I)^-1 Sw z.
    Vector12 r;
    r.noalias() = Sw * z_;
    ldlt_solve<Scalar, 12, 1>(inverse_, r, r);
    z_.noalias() -= Sw.transpose() * r;
    u_ += z_;
  }
  if (p.feedforward) {
    // Sw+ (a - S fixed): the reference motion, less what the held joints make.
    Vector12 r = a_;
    if (fixed) r.noalias() -= S_ * *fixed;
    ldlt_solve<Scalar, 12, 1>(inverse_, r, r);
    u_.noalias() += Sw.transpose() * r;
  }
}

template <int NB, int NA, typename Orientation, typename Scalar>
void UpperBodyIk<NB, NA, Orientation, Scalar>::law(const JointVector& theta, const Input& in,
                                                   const JointVector* free,
                                                   const JointVector* fixed, JointVector& rate) {
  // The report (damping, smallest eigenvalue) is that of the law with every joint free: joints
  // held at their limits are not a rank loss.
  LawReport<Scalar> held;
  LawReport<Scalar>& report = free ? held : report_;
  report = LawReport<Scalar>{};
  if (free) {
    Sw_ = S_ * free->asDiagonal();
    free_stack_ = &Sw_;
  } else {
    free_stack_ = &S_;
  }
  const Stack& Sw = *free_stack_;
  const bool weighted =
      method_ == Method::EacIk && params_.eac.inverse == ReducedInverse::TaskWeighted;
  if (params_.secondary.feedforward || params_.secondary.objective() || in.use_secondary ||
      weighted) {
    const Scalar l = Scalar(params_.secondary.arm_damping);
    Matrix12 G;
    G.noalias() = Sw.lazyProduct(Sw.transpose());
    G.diagonal().array() += l * l;
    ldlt_factor<Scalar, 12>(G, inverse_);
    factored_ = true;
  } else {
    factored_ = false;
  }
  secondary(theta, in, free, fixed);
  const Scalar k = gain_;
  if (method_ == Method::EacIk) {
    const TaskState<Scalar>& s = task_;
    const Scalar mp = s.position_weight, ma = s.orientation_weight;
    const Matrix3 C = cost_gradient<Scalar>(s.lambda, s.eps, s.gamma);       // eq. (17)
    const Vector6 n1 = normalized_gradient<Scalar>(s.e1, s.eps[0], mp, ma);  // eq. (18)
    const Vector6 n2 = normalized_gradient<Scalar>(s.e2, s.eps[1], mp, ma);
    const Vector6 n12 = normalized_gradient<Scalar>(s.e12, s.eps[2], mp, ma);
    // Eq. (23) over every joint: N = C N_E S, W = C N_E a (the torso's columns in both hands'
    // rows; no torso term in W, the torso's rate is solved).
    const Eigen::Matrix<Scalar, 3, 12> CNE = C * error_map<Scalar>(n1, n2, n12);
    N_.noalias() = CNE.lazyProduct(S_);
    W_.noalias() = CNE * a_;
    const Reduced* Nw = &N_;
    if (free) {
      Nw_ = N_ * free->asDiagonal();
      Nw = &Nw_;
    }
    const Scalar sigma_0 = Scalar(params_.eac.singular_threshold);
    const Scalar mu_max = Scalar(params_.eac.max_damping);
    const bool exact = diagnose_ && params_.eac.exact_min_eigenvalue;
    const Scalar certify = diagnose_ ? certify_ : sigma_0;
    task_rate_ = k * s.cost + W_;
    Vector3 rhs = task_rate_;
    rhs.noalias() -= N_ * u_;
    ReducedSolve<Scalar> reduced;
    if (weighted) {
      // B = P N^T, P = Sw+ M^-1 Sw+^T with Sw+ = Sw^T (Sw Sw^T + l^2 I)^-1: the hands move along
      // M^-1 N_E^T C^T x, as with the torso given (per-arm P there).
      T_.noalias() = Sw.lazyProduct(Nw->transpose());
      ldlt_solve<Scalar, 12, 3>(inverse_, T_, T_);
      for (int h = 0; h < 2; ++h) {
        T_.template middleRows<3>(6 * h) /= mp;
        T_.template middleRows<3>(6 * h + 3) /= ma;
      }
      ldlt_solve<Scalar, 12, 3>(inverse_, T_, T_);
      B_.noalias() = Sw.transpose().lazyProduct(T_);
      A_.noalias() = N_.lazyProduct(B_);
      A_ = (Scalar(0.5) * (A_ + A_.transpose())).eval();
    } else {
      A_ = gram3(*Nw);
      B_ = Nw->transpose();
    }
    reduced = reduced_damping<Scalar>(A_, sigma_0, mu_max, exact, certify);
    A_.diagonal().array() += reduced.damping;
    const Vector3 x = solve_symmetric3<Scalar>(A_, rhs);
    rate = u_;
    rate.noalias() += B_ * x;
    report.min_eigenvalue = reduced.min_singular;
    report.damping = reduced.damping;
    report.damped = reduced.damping > Scalar(0);
    return;
  }
  // ZNN and DLS: the stacked 12 rows S thd = a + k Phi(E), thd = u + Sw^T (Sw Sw^T + mu^2 I)^-1
  // (rhs - S u).
  for (int i = 0; i < 6; ++i) {
    const bool znn = method_ == Method::Znn;
    rhs_[i] = a_[i] + k * (znn ? params_.znn.activate(task_.e1[i]) : task_.e1[i]);
    rhs_[6 + i] = a_[6 + i] + k * (znn ? params_.znn.activate(task_.e2[i]) : task_.e2[i]);
  }
  const Scalar l = Scalar(params_.secondary.arm_damping);
  Matrix12 A;
  A.noalias() = Sw.lazyProduct(Sw.transpose());
  Scalar mu2 = 0;
  if (method_ == Method::Dls) {
    const DlsParams& d = params_.dls;
    if (d.mode == DampingMode::Constant) {
      mu2 = Scalar(d.damping * d.damping);
    } else {
      symmetric_eigen<Scalar, 12>(A, Eigen::EigenvaluesOnly, eig_);
      const Scalar smin = std::max(eig_.eigenvalues()[0], Scalar(0));
      report.min_eigenvalue = smin;
      mu2 = adaptive_damping<Scalar>(std::sqrt(smin), Scalar(d.singular_threshold),
                                     Scalar(d.damping));
      report.damped = mu2 > Scalar(0);
    }
  }
  // The floor l^2: one hand's rows can lose rank to held joints while 12 joints stay free.
  mu2 = std::max(mu2, l * l);
  report.damping = mu2;
  if (factored_ && mu2 == l * l) {
    law_solve_ = &inverse_;  // the same matrix as the secondary stage's: factored once
  } else {
    A.diagonal().array() += mu2;
    ldlt_factor<Scalar, 12>(A, solve_);
    law_solve_ = &solve_;
  }
  Vector12 r = rhs_;
  r.noalias() -= S_ * u_;
  ldlt_solve<Scalar, 12, 1>(*law_solve_, r, r);
  rate = u_;
  rate.noalias() += Sw.transpose() * r;
}

template <int NB, int NA, typename Orientation, typename Scalar>
void UpperBodyIk<NB, NA, Orientation, Scalar>::task_part(JointVector& task) const {
  if (method_ == Method::EacIk) {
    const Vector3 x = solve_symmetric3<Scalar>(A_, task_rate_);
    task.noalias() = B_ * x;
  } else {
    const Vector12 r = ldlt_solved<Scalar, 12, 1>(*law_solve_, rhs_);
    task.noalias() = free_stack_->transpose() * r;
  }
}

template <int NB, int NA, typename Orientation, typename Scalar>
void UpperBodyIk<NB, NA, Orientation, Scalar>::solve(const JointVector& theta, Scalar h, Scalar k,
                                                     const Input& in, bool diagnose,
                                                     JointVector& rate, StepFlags& flags) {
  gain_ = k;
  diagnose_ = diagnose;
  Evaluation e{*this, theta, in};
  saturation_report_ = solve_within_limits(params_.limits.saturate_in_solve, limits_, saturation_,
                                           theta, h, e, lo_, hi_, rate, flags);
  flags.damped = flags.damped || report_.damped;
}

template <int NB, int NA, typename Orientation, typename Scalar>
void UpperBodyIk<NB, NA, Orientation, Scalar>::integrate(const Input& in, Diagnostics& d) {
  const Scalar dt = Scalar(params_.dt);
  int m = params_.integration.substeps;
  StepFlags first;
  solve(theta_, dt / Scalar(m), gain_fixed_, in, true, rate_, first);
  // The sub-steps as DualArmIk chooses them (its signals(); rank signals for EAC-IK only).
  SubstepSignals<Scalar> s;
  const Scalar eps_max = task_.max_error();
  s.max_error = eps_max;
  s.rank_signals = method_ == Method::EacIk;
  if (s.rank_signals) {
    const Scalar mp = task_.position_weight, ma = task_.orientation_weight;
    if (substeps_.rank_check(eps_max, double(report_.min_eigenvalue))) {
      correction_ = rate_ - u_;
      Vector12 motion;
      motion.noalias() = S_ * correction_;
      for (int h = 0; h < 2; ++h) {
        s.near_rank_loss =
            s.near_rank_loss ||
            dt * weighted_norm<Scalar>(Vector6(motion.template segment<6>(6 * h)), mp, ma) >
                Scalar(params_.integration.substep_singular_step) * eps_max;
      }
    }
    s.references_at_rest = true;
    for (int h = 0; h < 2; ++h) {
      s.references_at_rest =
          s.references_at_rest &&
          dt * weighted_norm<Scalar>(Vector6(a_.template segment<6>(6 * h)), mp, ma) < eps_max;
    }
  }
  if (const int adaptive = substeps_.choose(s); adaptive != m) {
    m = adaptive;
    first = StepFlags{};
    solve(theta_, dt / Scalar(m), gain_adaptive_, in, true, rate_, first);
  }
  const Scalar k = m == params_.integration.substeps ? gain_fixed_ : gain_adaptive_;
  report_first_evaluation(first, report_.min_eigenvalue, report_.damping, saturation_report_, m, d);
  const Scalar h = dt / Scalar(m);
  integrate_substeps(
      integrator_, theta_, rate_, h, m,
      [&](const JointVector& theta, Scalar tau, JointVector& rate) {
        prepare(theta, tau, in, d.flags);
        solve(theta, h, k, in, false, rate, d.flags);
      },
      limits_, d.flags);
}

template <int NB, int NA, typename Orientation, typename Scalar>
void UpperBodyIk<NB, NA, Orientation, Scalar>::offset(const JointVector& theta,
                                                      const JointVector& target,
                                                      JointVector& v) const {
  v = target - theta;
  for (int i : continuous_) v[i] = wrap_angle(v[i]);
}

template <int NB, int NA, typename Orientation, typename Scalar>
Scalar UpperBodyIk<NB, NA, Orientation, Scalar>::retreat(const Input& in, Diagnostics& d) {
  d.flags.retreating = true;
  d.substeps = 1;
  integrator_.restart();
  const JointVector& target = retreat_targets_.target(in.reference, no_key_, posture_);
  return retreat_period(
      limits_, params_.recovery, Scalar(params_.dt), target,
      [&](const JointVector& q, const JointVector& t, JointVector& v) { offset(q, t, v); },
      [](JointVector&) {}, theta_, rate_, lo_, d.flags);
}

template <int NB, int NA, typename Orientation, typename Scalar>
StepStatus UpperBodyIk<NB, NA, Orientation, Scalar>::step(const Input& in, Output& out) noexcept {
  Diagnostics& d = out.diagnostics;
  d = Diagnostics{};
  if (out.command_position.size() != n_ || out.command_velocity.size() != n_ ||
      out.ik_position.size() != n_ || out.ik_velocity.size() != n_) {
    theta_dot_c_.setZero();
    integrator_.restart();
    substeps_.forget_last();
    d.flags.bad_input = true;
    d.input_fault = InputFault::OutputSize;
    out.status = StepStatus::RejectedInput;
    return out.status;
  }
  if (const InputFault fault = check_input(in); fault != InputFault::None) {
    return reject(out, fault);
  }
  theta_start_ = theta_;
  prepare(theta_, Scalar(0), in, d.flags);
  if (!detail::all_finite(task_.eps) || !detail::all_finite(task_.lambda)) {
    return reject(out, InputFault::ErrorOverflow);
  }
  d.e1 = task_.e1;
  d.e2 = task_.e2;
  d.e12 = task_.e12;
  d.eps = task_.eps;
  d.lambda = task_.lambda;
  d.cost = task_.cost;
  const Scalar eps_start = task_.max_error();
  Scalar gap = std::numeric_limits<Scalar>::infinity();
  if (recovery_.retreating()) {
    gap = retreat(in, d);
  } else {
    integrate(in, d);
  }
  shape_commands(shaper_, limits_, Scalar(params_.dt), theta_start_, theta_, dev_c_, theta_dot_c_,
                 out, d.flags);
  if (params_.recovery.enabled) {
    const bool at_rest = references_still(in.reference, last_ref_, have_last_, Scalar(1e-9));
    have_last_ = true;
    recovery_.end_period(retreat_targets_, theta_start_, in.reference, no_key_, at_rest, eps_start,
                         d.flags, gap, Scalar(params_.dt));
  }
  out.status = period_status(d.flags, d.eps.maxCoeff(), Scalar(params_.degraded_error));
  return out.status;
}

/// The torso in the solve for any robot, sizes at run time.
using DynamicUpperBodyIk = UpperBodyIk<Eigen::Dynamic, Eigen::Dynamic>;

// Precompiled in the eacik library (src/instances/upper_body_dynamic.cpp).
extern template class UpperBodyIk<Eigen::Dynamic, Eigen::Dynamic, RotationVector, double>;

}  // namespace eacik
