// The eacik Python extension (_eacik): the model, the topology, the kinematics and every solver
// with run-time sizes (the instances precompiled in libeacik), on NumPy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <eacik/eacik.hpp>
#include <eacik/paper.hpp>

#include <sys/mman.h>
#include <unistd.h>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "arrays.hpp"

namespace py = pybind11;
using namespace py::literals;

namespace eacik_python {

constexpr int Dyn = Eigen::Dynamic;
using Kinematics = eacik::DualArmKinematics<Dyn, Dyn>;
using Tip = Kinematics::Tip;
using Solver = eacik::DualArmSolver<Dyn, Dyn>;
using Input = Solver::Input;
using Output = Solver::Output;
using Diagnostics = Solver::Diagnostics;
using Reference = eacik::PoseReference<double>;

/// An arm index from Python: 0 (LEFT) or 1 (RIGHT), else IndexError.
int arm_index(int arm) {
  if (arm != 0 && arm != 1)
    throw py::index_error("arm must be 0 (LEFT) or 1 (RIGHT), got " + std::to_string(arm));
  return arm;
}

/// The rotation-error conventions of EacIk (both precompiled).
enum class Orientation { RotationVector, EulerZYX };

/// A bound class's Python type and pybind11 record, looked up once: py::isinstance and cast look
/// both up in a hash map on every call, about 0.1 us a pair in step()'s arguments.
struct BoundType {
  PyTypeObject* type = nullptr;
  const py::detail::type_info* info = nullptr;
  template <typename T>
  void set() {
    info = py::detail::get_type_info(typeid(T));
    type = info ? info->type : nullptr;
  }
};
BoundType input_type, output_type, reference_type;

/// A new reference to the Python StepStatus of `st`. pybind11 casts an enum by making a new
/// Python object each time; these four are made once (bind_solvers) and shared.
std::array<py::handle, 4> status_objects;

PyObject* status_object(eacik::StepStatus st) {
  return status_objects[static_cast<std::size_t>(st)].inc_ref().ptr();
}

/// The T held by h when h is an initialised instance of `bt` (or a Python subclass), else null.
template <typename T>
T* bound(py::handle h, const BoundType& bt) {
  if (!bt.type || !PyObject_TypeCheck(h.ptr(), bt.type)) return nullptr;
  auto* inst = reinterpret_cast<py::detail::instance*>(h.ptr());
  const py::detail::value_and_holder v = inst->get_value_and_holder(bt.info, false);
  return v && v.holder_constructed() ? static_cast<T*>(v.value_ptr()) : nullptr;
}

void read_twist(py::handle twist, Reference& ref, const char* what) {
  if (PyTuple_Check(twist.ptr()) || PyList_Check(twist.ptr())) {
    const Py_ssize_t size = PySequence_Fast_GET_SIZE(twist.ptr());
    if (size != 2) {
      throw py::value_error(
          name(what, "twist") +
          ": expected a (6,) array or a (linear (3,), angular (3,)) pair, got a sequence of " +
          std::to_string(size));
    }
    PyObject** item = PySequence_Fast_ITEMS(twist.ptr());
    read_vector(item[0], ref.linear_velocity, what, "twist linear velocity");
    read_vector(item[1], ref.angular_velocity, what, "twist angular velocity");
    return;
  }
  Eigen::Matrix<double, 6, 1> v;
  read_vector(twist, v, what, "twist");
  ref.linear_velocity = v.head<3>();
  ref.angular_velocity = v.tail<3>();
}

void read_pose(py::handle pose, py::handle twist, Reference& ref, const char* what) {
  if (const Reference* given = bound<Reference>(pose, reference_type)) {
    if (!twist.is_none()) {
      throw py::value_error(std::string(what) +
                            ": a PoseReference carries its own twist; give no separate twist");
    }
    ref = *given;
    return;
  }
  const auto set_twist = [&] {
    if (twist.is_none()) {
      ref.linear_velocity.setZero();
      ref.angular_velocity.setZero();
    } else {
      read_twist(twist, ref, what);
    }
  };
  if ((PyTuple_Check(pose.ptr()) || PyList_Check(pose.ptr())) &&
      PySequence_Fast_GET_SIZE(pose.ptr()) == 2) {
    PyObject** item = PySequence_Fast_ITEMS(pose.ptr());
    read_vector(item[0], ref.position, what, "position");
    read_rotation(item[1], ref.rotation, what, "rotation");
    set_twist();
    return;
  }
  const auto* fast = float64_array(pose, 2);
  Array converted;
  if (!fast) converted = as_real(pose, what);
  const ssize_t* shape = fast ? fast->dimensions : converted.shape();
  const int ndim = fast ? fast->nd : static_cast<int>(converted.ndim());
  if (!(ndim == 2 && shape[0] == 4 && shape[1] == 4)) {
    throw py::value_error(
        std::string(what) +
        ": expected a 4x4 matrix (shape (4, 4)), a (position (3,), rotation (3, 3)) "
        "pair or a PoseReference, got shape " +
        shape_text(shape, ndim));
  }
  double T[4][4];
  for (ssize_t i = 0; i < 4; ++i) {
    for (ssize_t j = 0; j < 4; ++j) T[i][j] = fast ? element(fast, i, j) : converted.at(i, j);
  }
  if (!(T[3][0] == 0.0 && T[3][1] == 0.0 && T[3][2] == 0.0 && T[3][3] == 1.0)) {
    throw py::value_error(std::string(what) + ": a 4x4 pose must have the bottom row 0 0 0 1");
  }
  ref.position = Eigen::Vector3d(T[0][3], T[1][3], T[2][3]);
  ref.rotation << T[0][0], T[0][1], T[0][2], T[1][0], T[1][1], T[1][2], T[2][0], T[2][1], T[2][2];
  set_twist();
}

/// A solver behind the common interface, with an Input of its sizes for the array forms of step().
class PySolver {
 public:
  explicit PySolver(std::unique_ptr<Solver> s)
      : solver_(std::move(s)), in_(solver_->make_input()) {}
  virtual ~PySolver() = default;

  Solver& solver() { return *solver_; }
  const Solver& solver() const { return *solver_; }
  Input& scratch() { return in_; }

  /// An Output for step() to return: one it returned before that nobody holds any more (its
  /// reference count back to 1, no view of it alive), else a new one. A loop that drops each
  /// result allocates nothing, and one that keeps the last result alternates between two.
  py::handle output_to_return() {
    for (py::object& o : returned_) {
      if (o && Py_REFCNT(o.ptr()) == 1) return o;
    }
    py::object& slot = returned_[next_];
    next_ = 1 - next_;
    slot = py::cast(solver_->make_output());
    return slot;
  }

 private:
  std::unique_ptr<Solver> solver_;
  Input in_;
  std::array<py::object, 2> returned_;
  int next_ = 0;
};

struct PyEacIk : PySolver {
  using PySolver::PySolver;
};
struct PyZnnIk : PySolver {
  using PySolver::PySolver;
};
struct PyDlsIk : PySolver {
  using PySolver::PySolver;
};
struct PySyncIk : PySolver {
  using PySolver::PySolver;
};

// Every law with either convention is precompiled in libeacik at run-time sizes
// (eacik/instances.hpp).
template <typename O>
std::unique_ptr<PySolver> make_with(eacik::Method method, const eacik::Model& model,
                                    const eacik::DualArmTopology& topo,
                                    const eacik::SolverParams& p) {
  switch (method) {
    case eacik::Method::Znn:
      return std::make_unique<PyZnnIk>(std::make_unique<eacik::ZnnIk<Dyn, Dyn, O>>(model, topo, p));
    case eacik::Method::Dls:
      return std::make_unique<PyDlsIk>(std::make_unique<eacik::DlsIk<Dyn, Dyn, O>>(model, topo, p));
    case eacik::Method::Sync:
      return std::make_unique<PySyncIk>(
          std::make_unique<eacik::SyncIk<Dyn, Dyn, O>>(model, topo, p));
    case eacik::Method::EacIk:
      break;
  }
  return std::make_unique<PyEacIk>(std::make_unique<eacik::EacIk<Dyn, Dyn, O>>(model, topo, p));
}

std::unique_ptr<PySolver> make(eacik::Method method, const eacik::Model& model,
                               const eacik::DualArmTopology& topo, const eacik::SolverParams& p,
                               Orientation orientation) {
  if (orientation == Orientation::EulerZYX)
    return make_with<eacik::EulerZYX>(method, model, topo, p);
  return make_with<eacik::RotationVector>(method, model, topo, p);
}

eacik::Method method_from(py::handle m) {
  if (py::isinstance<py::str>(m)) {
    const std::string s = m.cast<std::string>();
    if (s == "eac" || s == "eacik" || s == "EacIk") return eacik::Method::EacIk;
    if (s == "znn" || s == "Znn") return eacik::Method::Znn;
    if (s == "dls" || s == "Dls") return eacik::Method::Dls;
    if (s == "sync" || s == "Sync") return eacik::Method::Sync;
    throw py::value_error("method '" + s +
                          "': expected 'eac', 'znn', 'dls' or 'sync' (or an eacik.Method)");
  }
  return m.cast<eacik::Method>();
}

/// The outcome of a whole path stepped by Solver.run().
struct RunResult {
  py::array command_position, command_velocity, ik_position, ik_velocity;  // (T, n)
  py::array e1, e2, e12;                                                   // (T, 6)
  py::array eps, lambda, cost;                                             // (T, 3)
  py::array min_eigenvalue, damping, task_scale;                           // (T,)
  py::array substeps, saturated;                                           // (T,) int32
  py::array status, input_fault;                                           // (T,) uint8
};

/// solve_static()'s outcome with the solved arm positions.
struct StaticResult {
  bool converged = false;
  int iterations = 0;
  std::array<double, 2> error{{0, 0}};
  std::string message;
  py::array q_left, q_right;
};

StaticResult static_solve(const Kinematics& kin, const eacik::SolverParams& params, py::handle qb,
                          py::handle left, py::handle right, py::handle q_left, py::handle q_right,
                          const eacik::StaticSolveOptions* options) {
  Eigen::VectorXd b(kin.nb()), ql(kin.na(0)), qr(kin.na(1));
  read_vector(qb, b, "torso_position");
  Reference l, r;
  read_pose(left, py::none(), l, "left");
  read_pose(right, py::none(), r, "right");
  read_vector(q_left, ql, "q_left");
  read_vector(q_right, qr, "q_right");
  const eacik::StaticSolveResult res =
      eacik::solve_static(kin, params, b, l, r, ql, qr,
                          options ? *options : eacik::StaticSolveOptions::defaults<double>());
  StaticResult out;
  out.converged = res.converged;
  out.iterations = res.iterations;
  out.error = res.error;
  out.message = res.message;
  out.q_left = copy(ql);
  out.q_right = copy(qr);
  return out;
}

std::pair<Tip, Tip> kinematics_pass(const Kinematics& kin, py::handle qb, py::handle q_left,
                                    py::handle q_right, bool jacobian) {
  Eigen::VectorXd b(kin.nb()), ql(kin.na(0)), qr(kin.na(1));
  read_vector(qb, b, "torso_position");
  read_vector(q_left, ql, "q_left");
  read_vector(q_right, qr, "q_right");
  std::pair<Tip, Tip> tips{kin.make_tip(0), kin.make_tip(1)};
  const bool ok = jacobian ? kin.compute(b, ql, qr, tips.first, tips.second)
                           : kin.forward(b, ql, qr, tips.first, tips.second);
  if (!ok) throw py::value_error("kinematics: sizes do not match the topology");
  return tips;
}

// A read-only view property of an Eigen member of T (writable ones: raw_vector_property).
template <typename T, typename M>
void view_property(py::class_<T>& c, const char* name, M T::*member, const char* doc) {
  c.def_property_readonly(
      name, [member](py::object self) { return view(self.cast<T&>().*member, self, false); }, doc);
}

void bind_params(py::module_& m) {
  py::enum_<eacik::Integrator>(m, "Integrator",
                               "The integration scheme (IntegrationParams.scheme).")
      .value("Euler", eacik::Integrator::Euler,
             "explicit Euler: one kinematics pass per (sub-)step")
      .value("AdamsBashforthMoulton", eacik::Integrator::AdamsBashforthMoulton,
             "PECE, AB5 predictor and AM5 corrector (the paper's)");
  py::enum_<eacik::ReducedInverse>(m, "ReducedInverse",
                                   "Right inverse of N in EAC-IK (EacParams.inverse).")
      .value("MinimumNorm", eacik::ReducedInverse::MinimumNorm, "N+ (the paper's)")
      .value("TaskWeighted", eacik::ReducedInverse::TaskWeighted,
             "P N^T (N P N^T)^-1: each hand moves along its error");
  py::enum_<eacik::Activation>(m, "Activation", "ZNN activation (ZnnParams.activation).")
      .value("Linear", eacik::Activation::Linear)
      .value("PowerSigmoid", eacik::Activation::PowerSigmoid);
  py::enum_<eacik::DampingMode>(m, "DampingMode", "DLS damping (DlsParams.mode).")
      .value("Constant", eacik::DampingMode::Constant)
      .value("Adaptive", eacik::DampingMode::Adaptive);
  py::enum_<eacik::SyncMode>(m, "SyncMode", "Priority of the relative pose (SyncParams.mode).")
      .value("Strict", eacik::SyncMode::Strict, "relative task first, the mean in its null space")
      .value("Weighted", eacik::SyncMode::Weighted, "one solve, the relative task weighted");

  const auto repr = [](const char* type, std::vector<const char*> fields) {
    return [type, fields](py::object self) {
      std::string s = std::string(type) + "(";
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (i) s += ", ";
        s += std::string(fields[i]) + "=" + std::string(py::repr(self.attr(fields[i])));
      }
      return s + ")";
    };
  };
#define EACIK_FIELD(Type, field, doc) def_readwrite(#field, &Type::field, doc)
  py::class_<eacik::TaskParams>(m, "TaskParams",
                                "Task errors, weights, competition and gain (SolverParams.task).")
      .def(py::init<>())
      .EACIK_FIELD(eacik::TaskParams, position_weight, "mp of M (eq. 8) [-]")
      .EACIK_FIELD(eacik::TaskParams, orientation_weight, "ma of M (eq. 8) [-]")
      .EACIK_FIELD(eacik::TaskParams, gamma, "competition intensity of the softmax (eq. 10) [1/w]")
      .EACIK_FIELD(eacik::TaskParams, gain, "k of V' = -k V, the ZNN and DLS gain too [1/s]")
      .def("__repr__",
           repr("TaskParams", {"position_weight", "orientation_weight", "gamma", "gain"}));
  py::class_<eacik::SecondaryParams>(m, "SecondaryParams",
                                     "The secondary input u (SolverParams.secondary).")
      .def(py::init<>())
      .EACIK_FIELD(eacik::SecondaryParams, feedforward, "per-arm reference feedforward through u")
      .EACIK_FIELD(eacik::SecondaryParams, arm_damping,
                   "damping of the per-arm J1k+ of u and its projector [-]")
      .EACIK_FIELD(eacik::SecondaryParams, posture_gain,
                   "posture regulation gain, projected [1/s]; 0 = off")
      .EACIK_FIELD(eacik::SecondaryParams, limit_avoidance_gain,
                   "joint-limit avoidance gain, projected [rad/s]; 0 = off")
      .def("__repr__", repr("SecondaryParams", {"feedforward", "arm_damping", "posture_gain",
                                                "limit_avoidance_gain"}));
  py::class_<eacik::EacParams>(m, "EacParams", "The EAC-IK law (SolverParams.eac).")
      .def(py::init<>())
      .EACIK_FIELD(eacik::EacParams, inverse, "right inverse of N (ReducedInverse)")
      .EACIK_FIELD(eacik::EacParams, singular_threshold, "sigma_0 on sigma_min(N) for damping [-]")
      .EACIK_FIELD(eacik::EacParams, max_damping, "mu_max of the 3x3 solve [-]")
      .EACIK_FIELD(eacik::EacParams, exact_min_eigenvalue,
                   "report the exact smallest eigenvalue (else certified above the thresholds)")
      .def("__repr__", repr("EacParams", {"inverse", "singular_threshold", "max_damping",
                                          "exact_min_eigenvalue"}));
  py::class_<eacik::ZnnParams>(m, "ZnnParams", "The ZNN law (SolverParams.znn).")
      .def(py::init<>())
      .EACIK_FIELD(eacik::ZnnParams, activation, "Phi (Activation)")
      .EACIK_FIELD(eacik::ZnnParams, power_sigmoid_exponent,
                   "p of the power-sigmoid, in [1, 15] [-]")
      .EACIK_FIELD(eacik::ZnnParams, power_sigmoid_slope, "xi of the power-sigmoid (> 0) [-]")
      .EACIK_FIELD(eacik::ZnnParams, block_diagonal,
                   "two 6 x na solves instead of the stacked 12 rows")
      .def("__repr__", repr("ZnnParams", {"activation", "power_sigmoid_exponent",
                                          "power_sigmoid_slope", "block_diagonal"}));
  py::class_<eacik::DlsParams>(m, "DlsParams", "The DLS law (SolverParams.dls).")
      .def(py::init<>())
      .EACIK_FIELD(eacik::DlsParams, mode, "constant or adaptive damping (DampingMode)")
      .EACIK_FIELD(eacik::DlsParams, damping, "mu (constant) or mu_max (adaptive) [-]")
      .EACIK_FIELD(eacik::DlsParams, singular_threshold, "sigma_0 of the adaptive damping")
      .EACIK_FIELD(eacik::DlsParams, block_diagonal,
                   "two 6 x na solves instead of the stacked 12 rows")
      .def("__repr__",
           repr("DlsParams", {"mode", "damping", "singular_threshold", "block_diagonal"}));
  py::class_<eacik::SyncParams>(m, "SyncParams", "The relative-pose-first law (SolverParams.sync).")
      .def(py::init<>())
      .EACIK_FIELD(eacik::SyncParams, mode, "strict or weighted priority (SyncMode)")
      .EACIK_FIELD(eacik::SyncParams, relative_weight, "w of the weighted mode [-]")
      .EACIK_FIELD(eacik::SyncParams, singular_threshold,
                   "sigma_0 below which a task direction is damped [-]")
      .EACIK_FIELD(eacik::SyncParams, max_damping, "mu_max of that damping [-]")
      .def("__repr__",
           repr("SyncParams", {"mode", "relative_weight", "singular_threshold", "max_damping"}));
  py::class_<eacik::LimitParams>(m, "LimitParams", "Limits and how they act (SolverParams.limits).")
      .def(py::init<>())
      .EACIK_FIELD(eacik::LimitParams, max_joint_speed,
                   "cap on every joint's speed [rad/s] or [m/s] (inf: none)")
      .EACIK_FIELD(eacik::LimitParams, saturate_in_solve,
                   "limits inside the solve; False: clamped afterwards, as in the paper")
      .def("__repr__", repr("LimitParams", {"max_joint_speed", "saturate_in_solve"}));
  py::class_<eacik::RecoveryParams>(m, "RecoveryParams",
                                    "The retreat out of limit traps (SolverParams.recovery).")
      .def(py::init<>())
      .EACIK_FIELD(eacik::RecoveryParams, enabled, "retreat from limit traps")
      .EACIK_FIELD(eacik::RecoveryParams, stall_time,
                   "stalled this long with a joint held at a position limit [s]")
      .EACIK_FIELD(eacik::RecoveryParams, stall_error, "a stall needs max eps above this [w]")
      .EACIK_FIELD(eacik::RecoveryParams, progress,
                   "a fall of the error by this fraction is progress")
      .EACIK_FIELD(eacik::RecoveryParams, retreat_gain,
                   "joint-space gain of the retreat toward a configuration that tracked [1/s]")
      .EACIK_FIELD(eacik::RecoveryParams, retreat_tolerance,
                   "the retreat ends with every joint this close to its target [rad] or [m]")
      .EACIK_FIELD(eacik::RecoveryParams, retreat_time, "... or after this long [s]")
      .EACIK_FIELD(eacik::RecoveryParams, keep_relative,
                   "SyncIk: the retreat keeps the hands' relative pose")
      .def("__repr__", repr("RecoveryParams",
                            {"enabled", "stall_time", "stall_error", "progress", "retreat_gain",
                             "retreat_tolerance", "retreat_time", "keep_relative"}));
  py::class_<eacik::IntegrationParams>(m, "IntegrationParams",
                                       "Integrator and sub-steps (SolverParams.integration).")
      .def(py::init<>())
      .EACIK_FIELD(eacik::IntegrationParams, scheme, "the integrator (Integrator)")
      .EACIK_FIELD(eacik::IntegrationParams, substeps, "sub-steps of every period [-]")
      .EACIK_FIELD(eacik::IntegrationParams, max_substeps,
                   "above substeps: adaptive sub-steps (Euler only) [-]")
      .EACIK_FIELD(eacik::IntegrationParams, substep_error,
                   "sub-step when max eps exceeds this [w] (inf: never)")
      .EACIK_FIELD(eacik::IntegrationParams, substep_singular,
                   "... or when sigma_min(N) is below this (EAC-IK) [-]")
      .EACIK_FIELD(eacik::IntegrationParams, substep_singular_step,
                   "... and the correction moves a hand by more than this fraction of max eps [-]")
      .EACIK_FIELD(eacik::IntegrationParams, substep_singular_floor,
                   "... and max eps is above this [w]")
      .EACIK_FIELD(eacik::IntegrationParams, substep_stall_error,
                   "sub-step small errors that stopped falling, below this [w] (0: off)")
      .EACIK_FIELD(eacik::IntegrationParams, matched_decay, "Euler's gain (1 - exp(-k h))/h")
      .def("__repr__", repr("IntegrationParams",
                            {"scheme", "substeps", "max_substeps", "substep_error",
                             "substep_singular", "substep_singular_step", "substep_singular_floor",
                             "substep_stall_error", "matched_decay"}));
  py::class_<eacik::ShaperParams>(m, "ShaperParams", "The command shaper (SolverParams.shaper).")
      .def(py::init<>())
      .EACIK_FIELD(eacik::ShaperParams, damping, "xi [-]")
      .EACIK_FIELD(eacik::ShaperParams, frequency, "omega [rad/s]")
      .def("__repr__", repr("ShaperParams", {"damping", "frequency"}));
  py::class_<eacik::SolverParams>(
      m, "SolverParams",
      "Every tunable of the solvers, by stage, as in C++. A new SolverParams() is "
      "the recommended configuration; SolverParams.paper() the paper's Section 4.")
      .def(py::init<>())
      .def(py::init<const eacik::SolverParams&>(), "other"_a, "A copy of other.")
      .def_static("recommended", &eacik::SolverParams::recommended,
                  "The configuration this project recommends (the defaults).")
      .def_static("paper", &eacik::SolverParams::paper, "The paper's Section 4 settings.")
      .def(
          "copy", [](const eacik::SolverParams& p) { return p; }, "A copy.")
      .def("__copy__", [](const eacik::SolverParams& p) { return p; })
      .def(
          "__deepcopy__", [](const eacik::SolverParams& p, py::dict) { return p; }, "memo"_a)
      .def("validate", &eacik::SolverParams::validate<double>,
           "Raises ParameterError naming the first bad field of the stages every method has.")
      .def("validate_all", &eacik::SolverParams::validate_all<double>,
           "validate(), and every law's parameters too.")
      .EACIK_FIELD(eacik::SolverParams, dt, "control period [s]")
      .EACIK_FIELD(eacik::SolverParams, degraded_error,
                   "a damped solve with max eps above this is Degraded [w]")
      .EACIK_FIELD(eacik::SolverParams, input_limit, "larger input values are rejected")
      .EACIK_FIELD(eacik::SolverParams, task, "TaskParams")
      .EACIK_FIELD(eacik::SolverParams, secondary, "SecondaryParams")
      .EACIK_FIELD(eacik::SolverParams, eac, "EacParams")
      .EACIK_FIELD(eacik::SolverParams, znn, "ZnnParams")
      .EACIK_FIELD(eacik::SolverParams, dls, "DlsParams")
      .EACIK_FIELD(eacik::SolverParams, sync, "SyncParams")
      .EACIK_FIELD(eacik::SolverParams, limits, "LimitParams")
      .EACIK_FIELD(eacik::SolverParams, recovery, "RecoveryParams")
      .EACIK_FIELD(eacik::SolverParams, integration, "IntegrationParams")
      .EACIK_FIELD(eacik::SolverParams, shaper, "ShaperParams")
      .def("__repr__", repr("SolverParams",
                            {"dt", "degraded_error", "input_limit", "task", "secondary", "eac",
                             "znn", "dls", "sync", "limits", "recovery", "integration", "shaper"}));
#undef EACIK_FIELD
}

void bind_model(py::module_& m) {
  py::enum_<eacik::JointType>(m, "JointType", "Joint motion type.")
      .value("Revolute", eacik::JointType::Revolute)
      .value("Continuous", eacik::JointType::Continuous)
      .value("Prismatic", eacik::JointType::Prismatic)
      .value("Floating", eacik::JointType::Floating)
      .value("Planar", eacik::JointType::Planar);
  py::class_<eacik::Mimic>(m, "Mimic", "A URDF mimic relation q = multiplier * q[joint] + offset.")
      .def_readonly("joint", &eacik::Mimic::joint, "name of the source joint")
      .def_readonly("multiplier", &eacik::Mimic::multiplier, "[-]")
      .def_readonly("offset", &eacik::Mimic::offset, "[rad] or [m]")
      .def("__repr__", [](const eacik::Mimic& x) {
        return "Mimic(joint='" + x.joint +
               "', multiplier=" + std::string(py::repr(py::float_(x.multiplier))) +
               ", offset=" + std::string(py::repr(py::float_(x.offset))) + ")";
      });
  py::class_<eacik::Joint>(m, "Joint", "One movable joint of a Model.")
      .def_readonly("name", &eacik::Joint::name, "URDF joint name")
      .def_readonly("type", &eacik::Joint::type, "JointType")
      .def_readonly("parent", &eacik::Joint::parent,
                    "index of the nearest movable ancestor joint, -1 = root link")
      .def_readonly("parent_link", &eacik::Joint::parent_link, "URDF parent link")
      .def_readonly("child_link", &eacik::Joint::child_link, "URDF child link")
      .def_property_readonly(
          "axis", [](const eacik::Joint& j) { return copy(j.axis); },
          "unit axis in the joint's frame, (3,)")
      .def_readonly("lower", &eacik::Joint::lower,
                    "position limit [rad] or [m]; -inf for continuous")
      .def_readonly("upper", &eacik::Joint::upper,
                    "position limit [rad] or [m]; +inf for continuous")
      .def_readonly("velocity_limit", &eacik::Joint::velocity_limit,
                    "[rad/s] or [m/s] (inf when the URDF gives none)")
      .def_readonly("mimic", &eacik::Joint::mimic, "Mimic, or None")
      .def("__repr__", [](const eacik::Joint& j) {
        return "Joint('" + j.name + "', " + eacik::to_string(j.type) +
               ", lower=" + std::string(py::repr(py::float_(j.lower))) +
               ", upper=" + std::string(py::repr(py::float_(j.upper))) + ")";
      });
  py::class_<eacik::Model>(m, "Model", "An immutable robot tree (load_urdf, load_urdf_string).")
      .def_property_readonly("name", &eacik::Model::name, "URDF robot name")
      .def_property_readonly("root_link", &eacik::Model::root_link, "URDF root link")
      .def_property_readonly("joints", &eacik::Model::joints,
                             "the movable joints, depth-first (list of Joint)")
      .def_property_readonly("num_joints", &eacik::Model::num_joints, "number of movable joints")
      .def_property_readonly(
          "joint_names",
          [](const eacik::Model& md) {
            std::vector<std::string> n;
            for (const eacik::Joint& j : md.joints()) n.push_back(j.name);
            return n;
          },
          "names of the movable joints, depth-first")
      .def_property_readonly(
          "link_names",
          [](const eacik::Model& md) {
            std::vector<std::string> n;
            for (const eacik::Link& l : md.links()) n.push_back(l.name);
            return n;
          },
          "names of the links, depth-first")
      .def("find_joint", &eacik::Model::find_joint, "name"_a, "Index of a movable joint, or -1.")
      .def("find_link", &eacik::Model::find_link, "name"_a, "Index of a link, or -1.")
      .def("is_fixed_joint", &eacik::Model::is_fixed_joint, "name"_a,
           "True for a fixed joint of the URDF.")
      .def(
          "joint",
          [](const eacik::Model& md, const std::string& name) {
            const int i = md.find_joint(name);
            if (i < 0) throw py::key_error("no movable joint '" + name + "'");
            return md.joints()[i];
          },
          "name"_a, "The movable joint of that name (KeyError if none).")
      .def(
          "link_pose",
          [](const eacik::Model& md, const std::string& link, py::handle q) {
            if (md.find_link(link) < 0) throw py::key_error("no link '" + link + "'");
            Eigen::VectorXd v(md.num_joints());
            read_vector(q, v, "q");
            const eacik::FrameTransform<double> T = md.link_pose(link, v);
            return py::make_tuple(copy(T.translation), copy(T.rotation));
          },
          "link"_a, "q"_a,
          "(position (3,), rotation (3, 3)) of a link in the root link's frame at q (every movable "
          "joint, model order).")
      .def("__repr__", [](const eacik::Model& md) {
        return "Model('" + md.name() + "', " + std::to_string(md.num_joints()) + " joints)";
      });
  m.def(
      "load_urdf",
      [](py::object path) {
        return eacik::load_urdf_file(py::str(py::module_::import("os").attr("fspath")(path)));
      },
      "path"_a,
      "Parse a URDF file into a Model; raises ModelError naming the file and the culprit.");
  m.def("load_urdf_string", &eacik::load_urdf_string, "text"_a,
        "Parse a URDF document held in a string; raises ModelError naming the culprit.");

  py::class_<eacik::ChainMimic>(m, "ChainMimic",
                                "A mimic joint on a chain, following a free joint.")
      .def_readonly("joint", &eacik::ChainMimic::joint, "the mimic joint, index into Model.joints")
      .def_readonly("source", &eacik::ChainMimic::source,
                    "the joint it follows, index into Model.joints")
      .def_readonly("multiplier", &eacik::ChainMimic::multiplier, "[-]")
      .def_readonly("offset", &eacik::ChainMimic::offset, "[rad] or [m]");
  py::class_<eacik::JointBounds>(m, "JointBounds", "Limits of a free joint of a topology.")
      .def_readonly("lower", &eacik::JointBounds::lower, "[rad] or [m]")
      .def_readonly("upper", &eacik::JointBounds::upper, "[rad] or [m]")
      .def_readonly("velocity", &eacik::JointBounds::velocity, "[rad/s] or [m/s]");
  py::class_<eacik::DualArmTopology>(
      m, "DualArmTopology",
      "Which joints of a Model form the torso and each arm (make_dual_arm_topology).")
      .def_readonly("base_link", &eacik::DualArmTopology::base_link,
                    "frame of every pose and Jacobian")
      .def_readonly("tip_links", &eacik::DualArmTopology::tip_links, "tool links (left, right)")
      .def_readonly("split_link", &eacik::DualArmTopology::split_link, "last link the chains share")
      .def_readonly("torso", &eacik::DualArmTopology::torso,
                    "torso joints, indices into Model.joints")
      .def_readonly("arms", &eacik::DualArmTopology::arms,
                    "each arm's joints, indices into Model.joints")
      .def_readonly("locked", &eacik::DualArmTopology::locked, "locked joint index -> position")
      .def_readonly("mimics", &eacik::DualArmTopology::mimics, "free mimic joints on the chains")
      .def_property_readonly("nb", &eacik::DualArmTopology::nb, "torso joints")
      .def("na", &eacik::DualArmTopology::na, "arm"_a, "joints of arm LEFT (0) or RIGHT (1)")
      .def("torso_names", &eacik::DualArmTopology::torso_names, "model"_a,
           "torso joint names, in order")
      .def("arm_names", &eacik::DualArmTopology::arm_names, "model"_a, "arm"_a,
           "an arm's joint names, in order")
      .def("bounds", &eacik::DualArmTopology::bounds, "model"_a, "joint"_a,
           "Limits of a free joint (Model index), narrowed by its mimics.");
  m.def(
      "make_dual_arm_topology",
      [](const eacik::Model& md, const std::string& base, const std::string& left,
         const std::string& right, std::optional<std::vector<std::string>> torso_joints,
         std::optional<std::map<std::string, double>> locked) {
        eacik::DualArmOptions o;
        if (torso_joints) o.torso_joints = *torso_joints;
        if (locked) o.locked_joints = *locked;
        return eacik::make_dual_arm_topology(md, base, left, right, o);
      },
      "model"_a, "base_link"_a, "left_tip"_a, "right_tip"_a, "torso_joints"_a = py::none(),
      "locked_joints"_a = py::none(),
      "The dual-arm topology for tool links left_tip and right_tip below base_link. torso_joints: "
      "names in "
      "base-to-split order (None: every movable joint from the base to the split); locked_joints: "
      "{name: "
      "position} held fixed. Raises ModelError naming the culprit.");
}

void bind_kinematics(py::module_& m) {
  py::class_<Tip>(m, "Tip", "Pose and Jacobian of one tool frame, in the base frame.")
      .def_property_readonly(
          "position", [](py::object s) { return view(s.cast<Tip&>().position, s, false); },
          "tip point (3,) [m]")
      .def_property_readonly(
          "rotation", [](py::object s) { return view(s.cast<Tip&>().rotation, s, false); },
          "base_R_tip (3, 3)")
      .def_property_readonly(
          "jacobian", [](py::object s) { return view(s.cast<Tip&>().jacobian, s, false); },
          "geometric Jacobian (6, nb + na), torso columns first: rows 0-2 linear [m/s], 3-5 "
          "angular [rad/s] per unit rate")
      .def(
          "matrix",
          [](const Tip& t) {
            Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
            T.topLeftCorner<3, 3>() = t.rotation;
            T.topRightCorner<3, 1>() = t.position;
            return copy(T);
          },
          "The pose as a 4x4 homogeneous matrix.");
  py::class_<Kinematics>(
      m, "Kinematics", "Both tips' poses and Jacobians of a dual-arm topology (sizes at run time).")
      .def(py::init<const eacik::Model&, const eacik::DualArmTopology&>(), "model"_a, "topology"_a)
      .def_property_readonly("nb", &Kinematics::nb, "torso joints")
      .def(
          "na", [](const Kinematics& k, int arm) { return k.na(arm_index(arm)); }, "arm"_a,
          "joints of arm LEFT (0) or RIGHT (1)")
      .def_property_readonly("topology", &Kinematics::topology, "the DualArmTopology used")
      .def(
          "compute",
          [](const Kinematics& k, py::handle qb, py::handle ql, py::handle qr) {
            return kinematics_pass(k, qb, ql, qr, true);
          },
          "qb"_a, "q_left"_a, "q_right"_a,
          "(left, right) Tip: poses and Jacobians at torso position qb (nb,) and arm positions "
          "(na_k,).")
      .def(
          "forward",
          [](const Kinematics& k, py::handle qb, py::handle ql, py::handle qr) {
            return kinematics_pass(k, qb, ql, qr, false);
          },
          "qb"_a, "q_left"_a, "q_right"_a,
          "(left, right) Tip with poses only (the Jacobians are zeros).")
      .def_property_readonly(
          "torso_lower", [](const Kinematics& k) { return copy(k.torso_lower()); }, "[rad] or [m]")
      .def_property_readonly(
          "torso_upper", [](const Kinematics& k) { return copy(k.torso_upper()); }, "[rad] or [m]")
      .def_property_readonly(
          "torso_velocity_limit",
          [](const Kinematics& k) { return copy(k.torso_velocity_limit()); }, "[rad/s] or [m/s]")
      .def(
          "arm_lower", [](const Kinematics& k, int a) { return copy(k.arm_lower(arm_index(a))); },
          "arm"_a, "[rad] or [m]")
      .def(
          "arm_upper", [](const Kinematics& k, int a) { return copy(k.arm_upper(arm_index(a))); },
          "arm"_a, "[rad] or [m]")
      .def(
          "arm_velocity_limit",
          [](const Kinematics& k, int a) { return copy(k.arm_velocity_limit(arm_index(a))); },
          "arm"_a, "[rad/s] or [m/s]")
      .def_property_readonly("torso_names", &Kinematics::torso_names,
                             "torso joint names, base to split")
      .def(
          "arm_names", [](const Kinematics& k, int a) { return k.arm_names(arm_index(a)); },
          "arm"_a, "an arm's joint names, split to tip");
}

/// Sets the Python error for the exception being handled, as pybind11's own dispatcher does:
/// module-local translators first, then the global ones. Call it inside a catch block.
void translate_exception() {
  if (py::detail::apply_exception_translators(
          py::detail::get_local_internals().registered_exception_translators) ||
      py::detail::apply_exception_translators(
          py::detail::get_internals().registered_exception_translators)) {
    return;
  }
  PyErr_SetString(PyExc_SystemError, "an exception escaped translation");
}

/// A property read and written by plain CPython getset functions: pybind11's property dispatch
/// costs about 0.15 us an access, and a loop sets Input's fields every period.
struct RawProperty {
  std::function<py::object(py::handle)> get;
  std::function<void(py::handle, py::handle)> set;
};

PyObject* raw_get(PyObject* self, void* closure) noexcept {
  try {
    return static_cast<RawProperty*>(closure)->get(self).release().ptr();
  } catch (...) {
    translate_exception();
    return nullptr;
  }
}

int raw_set(PyObject* self, PyObject* value, void* closure) noexcept {
  if (!value) {
    PyErr_SetString(PyExc_AttributeError, "this attribute cannot be deleted");
    return -1;
  }
  try {
    static_cast<RawProperty*>(closure)->set(self, value);
    return 0;
  } catch (...) {
    translate_exception();
    return -1;
  }
}

template <typename T>
void raw_property(py::class_<T>& cls, const char* name, RawProperty p, const char* doc) {
  // Both live as long as the module: CPython keeps pointers to them.
  static std::deque<RawProperty> properties;
  static std::deque<PyGetSetDef> defs;
  properties.push_back(std::move(p));
  defs.push_back(PyGetSetDef{name, raw_get, raw_set, doc, &properties.back()});
  PyObject* d = PyDescr_NewGetSet(reinterpret_cast<PyTypeObject*>(cls.ptr()), &defs.back());
  if (!d) throw py::error_already_set();
  cls.attr(name) = py::reinterpret_steal<py::object>(d);
}

/// A writable view property of an Eigen vector member of T, set from any (n,) real array.
template <typename T, typename M>
void raw_vector_property(py::class_<T>& cls, const char* name, M T::*member, const char* doc) {
  raw_property(cls, name,
               {[member](py::handle self) -> py::object {
                  return view(self.cast<T&>().*member, self, true);
                },
                [member, name](py::handle self, py::handle value) {
                  read_vector(value, self.cast<T&>().*member, name);
                }},
               doc);
}

void bind_step_types(py::module_& m) {
  py::enum_<eacik::StepStatus>(m, "StepStatus", "Overall outcome of one control period.")
      .value("Ok", eacik::StepStatus::Ok, "tracked, no limit active")
      .value("Limited", eacik::StepStatus::Limited,
             "a velocity or position limit shaped the command")
      .value("Degraded", eacik::StepStatus::Degraded,
             "tracking compromised (rank loss with a large error, ...)")
      .value("RejectedInput", eacik::StepStatus::RejectedInput,
             "a NaN/inf/invalid input: the previous command is held");
  py::enum_<eacik::InputFault> fault(m, "InputFault",
                                     "What step() refused (with StepStatus.RejectedInput).");
  fault.value("None_", eacik::InputFault::None, "nothing refused")
      .value("OutputSize", eacik::InputFault::OutputSize)
      .value("TorsoSize", eacik::InputFault::TorsoSize)
      .value("TorsoPosition", eacik::InputFault::TorsoPosition)
      .value("TorsoVelocity", eacik::InputFault::TorsoVelocity)
      .value("LeftPosition", eacik::InputFault::LeftPosition)
      .value("LeftRotation", eacik::InputFault::LeftRotation)
      .value("LeftLinearVelocity", eacik::InputFault::LeftLinearVelocity)
      .value("LeftAngularVelocity", eacik::InputFault::LeftAngularVelocity)
      .value("RightPosition", eacik::InputFault::RightPosition)
      .value("RightRotation", eacik::InputFault::RightRotation)
      .value("RightLinearVelocity", eacik::InputFault::RightLinearVelocity)
      .value("RightAngularVelocity", eacik::InputFault::RightAngularVelocity)
      .value("Secondary", eacik::InputFault::Secondary)
      .value("ErrorOverflow", eacik::InputFault::ErrorOverflow);
  for (eacik::StepStatus st : {eacik::StepStatus::Ok, eacik::StepStatus::Limited,
                               eacik::StepStatus::Degraded, eacik::StepStatus::RejectedInput}) {
    // Kept for the module's lifetime (released: the interpreter owns them at exit).
    status_objects[static_cast<std::size_t>(st)] = py::cast(st).release();
  }
  // "None" is a keyword; InputFault.None_ is its name, and getattr(InputFault, "None") works too.
  fault.attr("None") = py::cast(eacik::InputFault::None);
  m.def(
      "to_string", [](eacik::StepStatus s) { return eacik::to_string(s); }, "status"_a,
      "The status's name ('ok', ...).");
  m.def(
      "to_string", [](eacik::InputFault f) { return eacik::to_string(f); }, "fault"_a,
      "What the fault says, naming the field.");
  m.def(
      "to_string", [](eacik::JointType t) { return eacik::to_string(t); }, "type"_a,
      "The joint type's name ('revolute', ...).");

  py::class_<eacik::StepFlags>(m, "StepFlags", "Why a step got its status (several may hold).")
      .def_readonly("velocity_limited", &eacik::StepFlags::velocity_limited)
      .def_readonly("position_limited", &eacik::StepFlags::position_limited)
      .def_readonly("task_scaled", &eacik::StepFlags::task_scaled)
      .def_readonly("damped", &eacik::StepFlags::damped)
      .def_readonly("orientation_singular", &eacik::StepFlags::orientation_singular)
      .def_readonly("numerical_failure", &eacik::StepFlags::numerical_failure)
      .def_readonly("bad_input", &eacik::StepFlags::bad_input)
      .def_readonly("retreating", &eacik::StepFlags::retreating)
      .def("__repr__", [](const eacik::StepFlags& f) {
        std::string s = "StepFlags(";
        const std::pair<const char*, bool> v[] = {{"velocity_limited", f.velocity_limited},
                                                  {"position_limited", f.position_limited},
                                                  {"task_scaled", f.task_scaled},
                                                  {"damped", f.damped},
                                                  {"orientation_singular", f.orientation_singular},
                                                  {"numerical_failure", f.numerical_failure},
                                                  {"bad_input", f.bad_input},
                                                  {"retreating", f.retreating}};
        bool first = true;
        for (const auto& [name, on] : v) {
          if (!on) continue;
          s += std::string(first ? "" : ", ") + name;
          first = false;
        }
        return s + ")";
      });

  py::class_<Diagnostics> diag(m, "Diagnostics",
                               "Diagnostics of a period, at the IK state at its start.");
  view_property(diag, "e1", &Diagnostics::e1, "left pose error E1 (6,) ([m], [rad]; base frame)");
  view_property(diag, "e2", &Diagnostics::e2, "right pose error E2 (6,)");
  view_property(diag, "e12", &Diagnostics::e12, "synchronization error E12 = E1 - E2 (6,)");
  view_property(diag, "eps", &Diagnostics::eps, "weighted norms eps1, eps2, eps3 (3,) [w]");
  view_property(diag, "lambda_", &Diagnostics::lambda,
                "competition weights (3,) [-] (also getattr(d, 'lambda'))");
  view_property(diag, "cost", &Diagnostics::cost, "V (3,) [w]");
  diag.attr("lambda") = diag.attr("lambda_");
  diag.def_readonly("min_eigenvalue", &Diagnostics::min_eigenvalue,
                    "smallest eigenvalue of the matrix the law inverts [-]")
      .def_readonly("damping", &Diagnostics::damping, "mu^2 added in the solve [-]")
      .def_readonly("substeps", &Diagnostics::substeps, "integration sub-steps of the period")
      .def_readonly("saturated", &Diagnostics::saturated,
                    "joints the limit-aware solve held at a bound")
      .def_readonly("task_scale", &Diagnostics::task_scale,
                    "task scaling of the limit-aware solve (1: full)")
      .def_readonly("flags", &Diagnostics::flags, "StepFlags")
      .def_readonly("input_fault", &Diagnostics::input_fault, "InputFault");

  py::class_<Reference> ref(
      m, "PoseReference",
      "Reference of one tool frame: position (3,) [m], rotation (3, 3), linear_velocity (3,) "
      "[m/s], angular_velocity (3,) [rad/s], all in the base frame. Its arrays are views: "
      "write into them, or assign arrays of the same shape.");
  ref.def(py::init([](py::handle p, py::handle R, py::handle v, py::handle w) {
            Reference r;
            if (!p.is_none()) read_vector(p, r.position, "position");
            if (!R.is_none()) read_rotation(read(R, {3, 3}, "rotation").data(), r.rotation);
            if (!v.is_none()) read_vector(v, r.linear_velocity, "linear_velocity");
            if (!w.is_none()) read_vector(w, r.angular_velocity, "angular_velocity");
            return r;
          }),
          "position"_a = py::none(), "rotation"_a = py::none(), "linear_velocity"_a = py::none(),
          "angular_velocity"_a = py::none(),
          "Zero position and twist, identity rotation, unless given.")
      .def_static(
          "from_matrix",
          [](py::handle T, py::handle twist) {
            Reference r;
            read_pose(T, twist, r, "pose");
            return r;
          },
          "pose"_a, "twist"_a = py::none(),
          "From a 4x4 pose and a (6,) twist [linear; angular] (None: zero).")
      .def(
          "matrix",
          [](const Reference& r) {
            Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
            T.topLeftCorner<3, 3>() = r.rotation;
            T.topRightCorner<3, 1>() = r.position;
            return copy(T);
          },
          "The pose as a 4x4 homogeneous matrix.");
  raw_vector_property(ref, "position", &Reference::position, "(3,) [m]");
  raw_vector_property(ref, "linear_velocity", &Reference::linear_velocity, "(3,) [m/s]");
  raw_vector_property(ref, "angular_velocity", &Reference::angular_velocity, "(3,) [rad/s]");
  ref.def_property(
      "rotation", [](py::object s) { return view(s.cast<Reference&>().rotation, s, true); },
      [](Reference& r, py::handle R) {
        read_rotation(read(R, {3, 3}, "rotation").data(), r.rotation);
      },
      "base_R_ref (3, 3)");

  py::class_<Input> in(
      m, "Input",
      "Everything step() needs for one period (Solver.make_input()); its arrays are views "
      "to write into in a loop, with Solver.step(input, output).");
  raw_vector_property(in, "torso_position", &Input::torso_position,
                      "(nb,) [rad] or [m]: given, not solved");
  raw_vector_property(in, "torso_velocity", &Input::torso_velocity, "(nb,) [rad/s] or [m/s]");
  raw_vector_property(in, "secondary", &Input::secondary,
                      "(n,) the caller's secondary joint rates, read when use_secondary");
  for (int k = 0; k < 2; ++k) {
    const char* side = k == 0 ? "left" : "right";
    raw_property(in, side,
                 {[k](py::handle self) -> py::object {
                    return py::cast(&self.cast<Input&>().reference[k],
                                    py::return_value_policy::reference_internal, self);
                  },
                  [k, side](py::handle self, py::handle value) {
                    const Reference* r = bound<Reference>(value, reference_type);
                    if (!r) {
                      throw py::type_error(
                          std::string(side) + ": expected a PoseReference, got " +
                          std::string(py::str(py::type::handle_of(value).attr("__name__"))));
                    }
                    self.cast<Input&>().reference[k] = *r;
                  }},
                 k == 0 ? "the left PoseReference (a view into this Input)"
                        : "the right PoseReference (a view into this Input)");
  }
  in.def_readwrite("use_secondary", &Input::use_secondary,
                   "add secondary to the secondary objectives");

  py::class_<Output> out(
      m, "Output",
      "The command for the next period and what produced it; arrays are read-only views "
      "(copy them to keep values across steps that reuse this Output).");
  view_property(out, "command_position", &Output::command_position,
                "shaped theta_c (n,) [rad] or [m]");
  view_property(out, "command_velocity", &Output::command_velocity,
                "shaped theta_c' (n,) [rad/s] or [m/s]");
  view_property(out, "ik_position", &Output::ik_position,
                "unshaped IK theta at the end of the period (n,)");
  view_property(out, "ik_velocity", &Output::ik_velocity, "mean IK rate over the period (n,)");
  out.def_property_readonly(
         "status",
         [](const Output& o) { return py::reinterpret_steal<py::object>(status_object(o.status)); },
         "StepStatus")
      .def_property_readonly(
          "diagnostics", [](Output& o) { return &o.diagnostics; },
          py::return_value_policy::reference_internal, "Diagnostics (a view into this Output)")
      .def_property_readonly(
          "input_fault", [](const Output& o) { return o.diagnostics.input_fault; },
          "diagnostics.input_fault");

  py::class_<RunResult>(m, "RunResult", "A whole path stepped by Solver.run(): one row per period.")
      .def_readonly("command_position", &RunResult::command_position, "(T, n)")
      .def_readonly("command_velocity", &RunResult::command_velocity, "(T, n)")
      .def_readonly("ik_position", &RunResult::ik_position, "(T, n)")
      .def_readonly("ik_velocity", &RunResult::ik_velocity, "(T, n)")
      .def_readonly("e1", &RunResult::e1, "(T, 6)")
      .def_readonly("e2", &RunResult::e2, "(T, 6)")
      .def_readonly("e12", &RunResult::e12, "(T, 6)")
      .def_readonly("eps", &RunResult::eps, "(T, 3) [w]")
      .def_readonly("lambda_", &RunResult::lambda, "(T, 3)")
      .def_readonly("cost", &RunResult::cost, "(T, 3) [w]")
      .def_readonly("min_eigenvalue", &RunResult::min_eigenvalue, "(T,)")
      .def_readonly("damping", &RunResult::damping, "(T,)")
      .def_readonly("task_scale", &RunResult::task_scale, "(T,)")
      .def_readonly("substeps", &RunResult::substeps, "(T,) int32")
      .def_readonly("saturated", &RunResult::saturated, "(T,) int32")
      .def_readonly("status", &RunResult::status, "(T,) uint8, values of StepStatus")
      .def_readonly("input_fault", &RunResult::input_fault, "(T,) uint8, values of InputFault");

  py::class_<eacik::StaticSolveOptions>(m, "StaticSolveOptions", "Options of solve_static().")
      .def(py::init([](double tol, int it, double damping, double step) {
             eacik::StaticSolveOptions o;
             o.tolerance = tol;
             o.max_iterations = it;
             o.damping = damping;
             o.max_step = step;
             return o;
           }),
           "tolerance"_a = 1e-10, "max_iterations"_a = 500, "damping"_a = 1e-4, "max_step"_a = 0.2)
      .def_readwrite("tolerance", &eacik::StaticSolveOptions::tolerance,
                     "weighted error norm to reach per arm [w]")
      .def_readwrite("max_iterations", &eacik::StaticSolveOptions::max_iterations,
                     "Newton iterations at most")
      .def_readwrite("damping", &eacik::StaticSolveOptions::damping,
                     "damping of the per-arm least-squares step [-]")
      .def_readwrite("max_step", &eacik::StaticSolveOptions::max_step,
                     "largest joint change per iteration [rad] or [m]");
  py::class_<StaticResult>(m, "StaticSolveResult",
                           "Outcome of solve_static(), with the solved arm positions.")
      .def_readonly("converged", &StaticResult::converged, "both arms within tolerance")
      .def_readonly("iterations", &StaticResult::iterations, "iterations used")
      .def_readonly("error", &StaticResult::error,
                    "final weighted error norm per arm (left, right) [w]")
      .def_readonly("message", &StaticResult::message, "why it failed (empty when converged)")
      .def_readonly("q_left", &StaticResult::q_left, "the left arm's positions (na0,)")
      .def_readonly("q_right", &StaticResult::q_right, "the right arm's positions (na1,)")
      .def("__bool__", [](const StaticResult& r) { return r.converged; });
  m.def(
      "solve_static",
      [](const Kinematics& k, const eacik::SolverParams& p, py::handle qb, py::handle l,
         py::handle r, py::handle ql, py::handle qr,
         const eacik::StaticSolveOptions* o) { return static_solve(k, p, qb, l, r, ql, qr, o); },
      "kinematics"_a, "params"_a, "torso_position"_a, "left"_a, "right"_a, "q_left"_a, "q_right"_a,
      "options"_a = nullptr,
      "Brings both arms onto the poses left and right (4x4, (position, rotation) or PoseReference) "
      "at torso "
      "position qb from q_left, q_right, by damped Newton steps inside the limits. Not real-time.");
}

/// Faults in the pages of a new array in one call (Linux 5.14+). Writing a path's outputs into
/// fresh memory page by page costs about 1 us per period on a virtual machine, a fifth of a step;
/// where the call is not supported the pages are faulted as they are written, as without it.
void prefault(py::array& a) {
#ifdef MADV_POPULATE_WRITE
  if (a.nbytes() < (ssize_t{1} << 16)) return;
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto begin = reinterpret_cast<std::uintptr_t>(a.mutable_data());
  const std::uintptr_t first = begin & ~(page - 1);
  madvise(reinterpret_cast<void*>(first), begin + static_cast<std::uintptr_t>(a.nbytes()) - first,
          MADV_POPULATE_WRITE);
#else
  (void)a;
#endif
}

/// The arrays of a RunResult: new ones of T rows (prefaulted), or those of `out`, checked to
/// have T rows and n joint columns.
RunResult run_arrays(py::handle out, ssize_t T, ssize_t n) {
  if (!out.is_none()) {
    if (!py::isinstance<RunResult>(out)) {
      throw py::type_error("out: expected a RunResult (from an earlier run()), got " +
                           std::string(py::str(py::type::handle_of(out).attr("__name__"))));
    }
    const RunResult& r = out.cast<const RunResult&>();
    if (r.command_position.shape(0) != T || r.command_position.shape(1) != n) {
      throw py::value_error("out: a RunResult of shape (" + std::to_string(T) + ", " +
                            std::to_string(n) + ") expected, got " +
                            shape_text(r.command_position.shape(), 2));
    }
    return r;
  }
  RunResult r;
  const auto rows = [T](ssize_t c) { return py::array_t<double>({T, c}); };
  r.command_position = rows(n);
  r.command_velocity = rows(n);
  r.ik_position = rows(n);
  r.ik_velocity = rows(n);
  r.e1 = rows(6);
  r.e2 = rows(6);
  r.e12 = rows(6);
  r.eps = rows(3);
  r.lambda = rows(3);
  r.cost = rows(3);
  r.min_eigenvalue = py::array_t<double>(T);
  r.damping = py::array_t<double>(T);
  r.task_scale = py::array_t<double>(T);
  r.substeps = py::array_t<std::int32_t>(T);
  r.saturated = py::array_t<std::int32_t>(T);
  r.status = py::array_t<std::uint8_t>(T);
  r.input_fault = py::array_t<std::uint8_t>(T);
  for (py::array* a : {&r.command_position, &r.command_velocity, &r.ik_position, &r.ik_velocity,
                       &r.e1, &r.e2, &r.e12}) {
    prefault(*a);
  }
  return r;
}

py::object run_path(PySolver& ps, py::handle tp, py::handle tv, py::handle lp, py::handle lr,
                    py::handle rp, py::handle rr, py::handle lv, py::handle lw, py::handle rv,
                    py::handle rw, py::handle out_arg) {
  Solver& s = ps.solver();
  const ssize_t nb = s.kinematics().nb(), n = s.num_joints();
  const Array torso_p = as_real(tp, "torso_position");
  if (torso_p.ndim() != 2) {
    throw py::value_error("torso_position: expected shape (T, " + std::to_string(nb) + "), got " +
                          shape_text(torso_p.shape(), torso_p.ndim()));
  }
  const ssize_t T = torso_p.shape(0);
  require_shape(torso_p, {T, nb}, "torso_position");
  const Array torso_v = read(tv, {T, nb}, "torso_velocity");
  const Array l_p = read(lp, {T, 3}, "left_position"), l_r = read(lr, {T, 3, 3}, "left_rotation");
  const Array r_p = read(rp, {T, 3}, "right_position"), r_r = read(rr, {T, 3, 3}, "right_rotation");
  // The velocities: None for zero.
  const py::handle vel[4] = {lv, lw, rv, rw};
  const char* vel_name[4] = {"left_linear_velocity", "left_angular_velocity",
                             "right_linear_velocity", "right_angular_velocity"};
  Array vel_array[4];
  const double* pv[4] = {nullptr, nullptr, nullptr, nullptr};
  for (int j = 0; j < 4; ++j) {
    if (vel[j].is_none()) continue;
    vel_array[j] = read(vel[j], {T, 3}, vel_name[j]);
    pv[j] = vel_array[j].data();
  }

  RunResult res = run_arrays(out_arg, T, n);
  {
    // Pointers taken with the GIL held; the loop touches no Python object.
    const double *ptp = torso_p.data(), *ptv = torso_v.data(), *plp = l_p.data(), *plr = l_r.data(),
                 *prp = r_p.data(), *prr = r_r.data();
    const auto f64 = [](py::array& a) { return static_cast<double*>(a.mutable_data()); };
    double *o_cp = f64(res.command_position), *o_cv = f64(res.command_velocity),
           *o_ip = f64(res.ik_position), *o_iv = f64(res.ik_velocity), *o_e1 = f64(res.e1),
           *o_e2 = f64(res.e2), *o_e12 = f64(res.e12), *o_eps = f64(res.eps),
           *o_lam = f64(res.lambda), *o_cost = f64(res.cost), *o_min = f64(res.min_eigenvalue),
           *o_damp = f64(res.damping), *o_scale = f64(res.task_scale);
    auto* o_sub = static_cast<std::int32_t*>(res.substeps.mutable_data());
    auto* o_sat = static_cast<std::int32_t*>(res.saturated.mutable_data());
    auto* o_st = static_cast<std::uint8_t*>(res.status.mutable_data());
    auto* o_f = static_cast<std::uint8_t*>(res.input_fault.mutable_data());
    Input& in = ps.scratch();
    Output out = s.make_output();
    in.use_secondary = false;
    py::gil_scoped_release release;
    using Map = Eigen::Map<const Eigen::VectorXd>;
    using MapOut = Eigen::Map<Eigen::VectorXd>;
    for (ssize_t t = 0; t < T; ++t) {
      in.torso_position = Map(ptp + t * nb, nb);
      in.torso_velocity = Map(ptv + t * nb, nb);
      Reference& L = in.reference[0];
      Reference& R = in.reference[1];
      L.position = Eigen::Map<const Eigen::Vector3d>(plp + 3 * t);
      R.position = Eigen::Map<const Eigen::Vector3d>(prp + 3 * t);
      read_rotation(plr + 9 * t, L.rotation);
      read_rotation(prr + 9 * t, R.rotation);
      Eigen::Vector3d* twist[4] = {&L.linear_velocity, &L.angular_velocity, &R.linear_velocity,
                                   &R.angular_velocity};
      for (int j = 0; j < 4; ++j) {
        if (pv[j]) {
          *twist[j] = Eigen::Map<const Eigen::Vector3d>(pv[j] + 3 * t);
        } else {
          twist[j]->setZero();
        }
      }
      const eacik::StepStatus st = s.step(in, out);
      MapOut(o_cp + t * n, n) = out.command_position;
      MapOut(o_cv + t * n, n) = out.command_velocity;
      MapOut(o_ip + t * n, n) = out.ik_position;
      MapOut(o_iv + t * n, n) = out.ik_velocity;
      const Diagnostics& d = out.diagnostics;
      Eigen::Map<Eigen::Matrix<double, 6, 1>>(o_e1 + 6 * t) = d.e1;
      Eigen::Map<Eigen::Matrix<double, 6, 1>>(o_e2 + 6 * t) = d.e2;
      Eigen::Map<Eigen::Matrix<double, 6, 1>>(o_e12 + 6 * t) = d.e12;
      Eigen::Map<Eigen::Vector3d>(o_eps + 3 * t) = d.eps;
      Eigen::Map<Eigen::Vector3d>(o_lam + 3 * t) = d.lambda;
      Eigen::Map<Eigen::Vector3d>(o_cost + 3 * t) = d.cost;
      o_min[t] = d.min_eigenvalue;
      o_damp[t] = d.damping;
      o_scale[t] = d.task_scale;
      o_sub[t] = d.substeps;
      o_sat[t] = d.saturated;
      o_st[t] = static_cast<std::uint8_t>(st);
      o_f[t] = static_cast<std::uint8_t>(d.input_fault);
    }
  }
  if (!out_arg.is_none()) return py::reinterpret_borrow<py::object>(out_arg);
  return py::cast(std::move(res));
}

/// The keyword or positional arguments of a call matched to `names`: arg[i] is the handle given
/// for names[i] (null when not given). False when a keyword is not among the names (the call is
/// meant for another form); TypeError for too many arguments or one given twice.
template <std::size_t N>
bool match_arguments(const char* const (&names)[N], PyObject* const* args, Py_ssize_t nargs,
                     PyObject* kwnames, py::handle (&arg)[N]) {
  if (nargs > static_cast<Py_ssize_t>(N)) {
    throw py::type_error("step() takes at most " + std::to_string(N) +
                         " positional arguments besides self, got " + std::to_string(nargs));
  }
  for (Py_ssize_t i = 0; i < nargs; ++i) arg[i] = args[i];
  const Py_ssize_t nk = kwnames ? PyTuple_GET_SIZE(kwnames) : 0;
  for (Py_ssize_t k = 0; k < nk; ++k) {
    PyObject* key = PyTuple_GET_ITEM(kwnames, k);
    std::size_t i = 0;
    while (i < N && PyUnicode_CompareWithASCIIString(key, names[i]) != 0) ++i;
    if (i == N) return false;
    if (arg[i]) {
      throw py::type_error(std::string("step() got multiple values for argument '") + names[i] +
                           "'");
    }
    arg[i] = args[nargs + k];
  }
  return true;
}

/// `h` as an Output, else TypeError naming `what`.
Output& output_of(py::handle h, const char* what) {
  Output* o = bound<Output>(h, output_type);
  if (!o) {
    throw py::type_error(std::string(what) + ": expected an Output (Solver.make_output()), got " +
                         std::string(py::str(py::type::handle_of(h).attr("__name__"))));
  }
  return *o;
}

/// Solver.step(): step(input, output) or step(torso_position, torso_velocity, left, right,
/// left_twist=None, right_twist=None, secondary=None, out=None). A METH_FASTCALL method rather
/// than two pybind11 overloads: their dispatch and keyword matching cost about 1 us a call, as
/// much as reading the arrays.
PyObject* solver_step(PyObject* self, PyObject* const* args, Py_ssize_t nargs,
                      PyObject* kwnames) noexcept {
  try {
    PySolver& ps = py::handle(self).cast<PySolver&>();
    Solver& sv = ps.solver();
    static const char* const io_names[] = {"input", "output"};
    py::handle io[2] = {};
    const bool io_form = (nargs == 0 || (nargs <= 2 && bound<Input>(args[0], input_type))) &&
                         match_arguments(io_names, args, nargs, kwnames, io);
    const Input* given = io_form && io[0] ? bound<Input>(io[0], input_type) : nullptr;
    if (io_form && io[0]) {
      if (!given) throw py::type_error("step(input, output): 'input' is not an Input");
      if (!io[1]) throw py::type_error("step(input, output): 'output' missing");
      const eacik::StepStatus st = sv.step(*given, output_of(io[1], "output"));
      return status_object(st);
    }
    static const char* const names[] = {"torso_position", "torso_velocity", "left",      "right",
                                        "left_twist",     "right_twist",    "secondary", "out"};
    py::handle a[8] = {};
    if (!match_arguments(names, args, nargs, kwnames, a)) {
      throw py::type_error(
          "step(): unexpected keyword argument; the forms are step(input, output) and "
          "step(torso_position, torso_velocity, left, right, left_twist=None, right_twist=None, "
          "secondary=None, out=None)");
    }
    for (int i = 0; i < 4; ++i) {
      if (!a[i]) throw py::type_error(std::string("step(): missing argument '") + names[i] + "'");
    }
    for (auto& h : a) {
      if (!h) h = Py_None;  // borrowed, as the arguments are
    }
    Input& in = ps.scratch();
    read_vector(a[0], in.torso_position, "torso_position");
    read_vector(a[1], in.torso_velocity, "torso_velocity");
    read_pose(a[2], a[4], in.reference[0], "left");
    read_pose(a[3], a[5], in.reference[1], "right");
    in.use_secondary = !a[6].is_none();
    if (in.use_secondary) read_vector(a[6], in.secondary, "secondary");
    if (!a[7].is_none()) {
      sv.step(in, output_of(a[7], "out"));
      return a[7].inc_ref().ptr();
    }
    const py::handle o = ps.output_to_return();
    sv.step(in, *bound<Output>(o, output_type));
    return o.inc_ref().ptr();
  } catch (...) {
    translate_exception();
    return nullptr;
  }
}

constexpr const char* kStepDoc =
    "step(self, *args, **kwargs)\n"
    "Overloaded function.\n\n"
    "1. step(self, input: Input, output: Output) -> StepStatus\n\n"
    "One control period from a reused Input into a reused Output (make_input(), make_output()); "
    "returns the StepStatus. Allocates nothing.\n\n"
    "2. step(self, torso_position, torso_velocity, left, right, left_twist=None, "
    "right_twist=None, secondary=None, out=None) -> Output\n\n"
    "One control period. torso_position, torso_velocity: (nb,); left, right: each hand's pose, a "
    "4x4 matrix, a (position (3,), rotation (3, 3)) pair or a PoseReference; left_twist, "
    "right_twist: (6,) [linear; angular] or a (linear, angular) pair (None: zero); secondary: "
    "(n,) joint rates (None: none). Returns an Output (out, when given, is written and "
    "returned). Float32 and integer arrays are converted to float64; wrong shapes raise"
    " ValueError; non-finite values give StepStatus.RejectedInput.";

/// Puts solver_step on the Solver class as its method `step`.
void add_step(py::class_<PySolver>& cls) {
  static PyMethodDef def = {
      "step", reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(solver_step)),
      METH_FASTCALL | METH_KEYWORDS, kStepDoc};
  PyObject* descr = PyDescr_NewMethod(reinterpret_cast<PyTypeObject*>(cls.ptr()), &def);
  if (!descr) throw py::error_already_set();
  cls.attr("step") = py::reinterpret_steal<py::object>(descr);
}

void bind_solvers(py::module_& m) {
  py::enum_<eacik::Method>(m, "Method", "The methods make_solver() builds.")
      .value("EacIk", eacik::Method::EacIk, "error-adaptive competition, 3-row reduced system")
      .value("Znn", eacik::Method::Znn, "zeroing neural network on each hand's error")
      .value("Dls", eacik::Method::Dls, "damped least squares on each hand's error")
      .value("Sync", eacik::Method::Sync, "the hands' relative pose first (SyncParams)");
  py::enum_<Orientation>(m, "Orientation", "Rotation-error convention of EacIk.")
      .value("RotationVector", Orientation::RotationVector, "e_o = log(R_ref R^T)")
      .value("EulerZYX", Orientation::EulerZYX, "e_o = wrap(rpy_ref - rpy)");

  py::class_<PySolver> s(
      m, "Solver",
      "The interface every dual-arm solver offers (EacIk, ZnnIk, DlsIk; sizes at run time). "
      "Not thread-safe: one solver per thread.");
  input_type.set<Input>();
  output_type.set<Output>();
  reference_type.set<Reference>();
  add_step(s);
  s.def("run", &run_path, "torso_position"_a, "torso_velocity"_a, "left_position"_a,
        "left_rotation"_a, "right_position"_a, "right_rotation"_a,
        "left_linear_velocity"_a = py::none(), "left_angular_velocity"_a = py::none(),
        "right_linear_velocity"_a = py::none(), "right_angular_velocity"_a = py::none(),
        "out"_a = py::none(),
        "Steps a whole path of T periods in C++ (the GIL released): torso (T, nb) and its "
        "rates, per hand "
        "positions (T, 3), rotations (T, 3, 3), velocities (T, 3) (None: zero). Continues from "
        "the "
        "solver's state. Returns a RunResult; out, a RunResult of an earlier run of as many "
        "periods, is written in place and returned.")
      .def(
          "reset",
          [](PySolver& ps, py::handle ql, py::handle qr) {
            Solver& sv = ps.solver();
            Eigen::VectorXd l(sv.kinematics().na(0)), r(sv.kinematics().na(1));
            read_vector(ql, l, "q_left");
            read_vector(qr, r, "q_right");
            sv.reset(l, r);
          },
          "q_left"_a, "q_right"_a,
          "Restarts at rest at (q_left, q_right); raises ParameterError outside the limits.")
      .def(
          "set_posture",
          [](PySolver& ps, py::handle q) {
            Eigen::VectorXd v(ps.solver().num_joints());
            read_vector(q, v, "posture");
            ps.solver().set_posture(v);
          },
          "posture"_a,
          "Sets the posture target q* (n,), left arm first; raises ParameterError outside the "
          "limits.")
      .def(
          "solve_static",
          [](PySolver& ps, py::handle qb, py::handle l, py::handle r, py::handle ql, py::handle qr,
             const eacik::StaticSolveOptions* o) {
            return static_solve(ps.solver().kinematics(), ps.solver().params(), qb, l, r, ql, qr,
                                o);
          },
          "torso_position"_a, "left"_a, "right"_a, "q_left"_a, "q_right"_a, "options"_a = nullptr,
          "solve_static() over this solver's kinematics and weights: both arms onto the poses from "
          "q_left, "
          "q_right. Returns a StaticSolveResult with q_left, q_right. Not real-time.")
      .def(
          "make_input", [](PySolver& ps) { return ps.solver().make_input(); },
          "An Input of this solver's sizes.")
      .def(
          "make_output", [](PySolver& ps) { return ps.solver().make_output(); },
          "An Output of this solver's sizes.")
      .def_property_readonly(
          "kinematics", [](PySolver& ps) { return &ps.solver().kinematics(); },
          py::return_value_policy::reference_internal, "the arms' Kinematics")
      .def_property_readonly(
          "params", [](PySolver& ps) { return ps.solver().params(); },
          "a copy of the validated SolverParams")
      .def_property_readonly(
          "position", [](PySolver& ps) { return copy(ps.solver().position()); },
          "IK state theta (n,) [rad] or [m]")
      .def_property_readonly(
          "lower_limit", [](PySolver& ps) { return copy(ps.solver().lower_limit()); }, "(n,)")
      .def_property_readonly(
          "upper_limit", [](PySolver& ps) { return copy(ps.solver().upper_limit()); }, "(n,)")
      .def_property_readonly(
          "speed_limit", [](PySolver& ps) { return copy(ps.solver().speed_limit()); },
          "effective speed limits (n,)")
      .def_property_readonly(
          "num_joints", [](PySolver& ps) { return ps.solver().num_joints(); }, "both arms' joints")
      .def_property_readonly(
          "nb", [](PySolver& ps) { return ps.solver().kinematics().nb(); }, "torso joints")
      .def_property_readonly(
          "method", [](PySolver& ps) { return std::string(ps.solver().method()); },
          "'eac', 'znn', 'dls' or 'sync'")
      .def_property_readonly(
          "joint_names",
          [](PySolver& ps) {
            std::vector<std::string> n = ps.solver().kinematics().arm_names(0);
            const auto& r = ps.solver().kinematics().arm_names(1);
            n.insert(n.end(), r.begin(), r.end());
            return n;
          },
          "both arms' joint names, left first")
      .def_property_readonly(
          "torso_names", [](PySolver& ps) { return ps.solver().kinematics().torso_names(); },
          "torso joint names");

  const char* ctor_doc =
      "(model, topology, params=None, orientation=Orientation.RotationVector): raises ModelError / "
      "ParameterError.";
  py::class_<PyEacIk, PySolver>(m, "EacIk", "EAC-IK, sizes at run time.")
      .def(py::init([](const eacik::Model& md, const eacik::DualArmTopology& t,
                       const eacik::SolverParams* p, Orientation o) {
             return std::unique_ptr<PyEacIk>(static_cast<PyEacIk*>(
                 make(eacik::Method::EacIk, md, t, p ? *p : eacik::SolverParams{}, o).release()));
           }),
           "model"_a, "topology"_a, "params"_a = nullptr,
           "orientation"_a = Orientation::RotationVector, ctor_doc);
  py::class_<PyZnnIk, PySolver>(m, "ZnnIk", "The ZNN baseline, sizes at run time.")
      .def(py::init([](const eacik::Model& md, const eacik::DualArmTopology& t,
                       const eacik::SolverParams* p, Orientation o) {
             return std::unique_ptr<PyZnnIk>(static_cast<PyZnnIk*>(
                 make(eacik::Method::Znn, md, t, p ? *p : eacik::SolverParams{}, o).release()));
           }),
           "model"_a, "topology"_a, "params"_a = nullptr,
           "orientation"_a = Orientation::RotationVector, ctor_doc);
  py::class_<PyDlsIk, PySolver>(m, "DlsIk", "The damped-least-squares baseline, sizes at run time.")
      .def(py::init([](const eacik::Model& md, const eacik::DualArmTopology& t,
                       const eacik::SolverParams* p, Orientation o) {
             return std::unique_ptr<PyDlsIk>(static_cast<PyDlsIk*>(
                 make(eacik::Method::Dls, md, t, p ? *p : eacik::SolverParams{}, o).release()));
           }),
           "model"_a, "topology"_a, "params"_a = nullptr,
           "orientation"_a = Orientation::RotationVector, ctor_doc);
  py::class_<PySyncIk, PySolver>(m, "SyncIk",
                                 "The hands' relative pose first (SyncParams), sizes at run time.")
      .def(py::init([](const eacik::Model& md, const eacik::DualArmTopology& t,
                       const eacik::SolverParams* p, Orientation o) {
             return std::unique_ptr<PySyncIk>(static_cast<PySyncIk*>(
                 make(eacik::Method::Sync, md, t, p ? *p : eacik::SolverParams{}, o).release()));
           }),
           "model"_a, "topology"_a, "params"_a = nullptr,
           "orientation"_a = Orientation::RotationVector, ctor_doc);
  m.def(
      "make_solver",
      [](py::handle method, const eacik::Model& md, const eacik::DualArmTopology& t,
         const eacik::SolverParams* p, Orientation o) {
        return make(method_from(method), md, t, p ? *p : eacik::SolverParams{}, o);
      },
      "method"_a, "model"_a, "topology"_a, "params"_a = nullptr,
      "orientation"_a = Orientation::RotationVector,
      "A solver of the given Method (or 'eac', 'znn', 'dls', 'sync'): an EacIk, ZnnIk, DlsIk or "
      "SyncIk.");
}

void bind_paper(py::module_& m) {
  py::module_ p = m.def_submodule(
      "paper", "The paper's Section 4 path and posture, for examples and reproductions.");
  p.def(
      "comfort_posture", [] { return copy(eacik::paper::comfort_posture()); },
      "A comfortable posture of the shipped 22-DOF model's arms (16,) [rad], left arm first.");
  p.def(
      "torso",
      [](double t) {
        Eigen::Vector3d q, qd;
        eacik::paper::torso(t, q, qd);
        return py::make_tuple(copy(q), copy(qd));
      },
      "t"_a, "Section 4 torso motion at t [s]: (position (3,) [rad], rate (3,) [rad/s]).");
  p.def(
      "section4",
      [](int arm, double t) {
        return eacik::paper::to_pose_reference(eacik::paper::section4(arm_index(arm), t));
      },
      "arm"_a, "t"_a,
      "Section 4 reference of arm LEFT (0) or RIGHT (1) at t [s], a PoseReference.");
  p.def(
      "section4_path",
      [](py::handle times) {
        const Array ts = as_real(times, "t");
        if (ts.ndim() != 1) throw py::value_error("t: expected a 1-D array of times");
        const ssize_t T = ts.shape(0);
        py::array_t<double> tp({T, ssize_t(3)}), tv({T, ssize_t(3)});
        py::array_t<double> pos[2] = {py::array_t<double>({T, ssize_t(3)}),
                                      py::array_t<double>({T, ssize_t(3)})};
        py::array_t<double> rot[2] = {py::array_t<double>({T, ssize_t(3), ssize_t(3)}),
                                      py::array_t<double>({T, ssize_t(3), ssize_t(3)})};
        py::array_t<double> lin[2] = {py::array_t<double>({T, ssize_t(3)}),
                                      py::array_t<double>({T, ssize_t(3)})};
        py::array_t<double> ang[2] = {py::array_t<double>({T, ssize_t(3)}),
                                      py::array_t<double>({T, ssize_t(3)})};
        for (ssize_t i = 0; i < T; ++i) {
          Eigen::Vector3d q, qd;
          eacik::paper::torso(ts.data()[i], q, qd);
          Eigen::Map<Eigen::Vector3d>(tp.mutable_data() + 3 * i) = q;
          Eigen::Map<Eigen::Vector3d>(tv.mutable_data() + 3 * i) = qd;
          for (int k = 0; k < 2; ++k) {
            const Reference r =
                eacik::paper::to_pose_reference(eacik::paper::section4(k, ts.data()[i]));
            Eigen::Map<Eigen::Vector3d>(pos[k].mutable_data() + 3 * i) = r.position;
            Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rot[k].mutable_data() +
                                                                     9 * i) = r.rotation;
            Eigen::Map<Eigen::Vector3d>(lin[k].mutable_data() + 3 * i) = r.linear_velocity;
            Eigen::Map<Eigen::Vector3d>(ang[k].mutable_data() + 3 * i) = r.angular_velocity;
          }
        }
        py::dict d;
        d["torso_position"] = tp;
        d["torso_velocity"] = tv;
        const char* side[2] = {"left", "right"};
        for (int k = 0; k < 2; ++k) {
          const std::string s = side[k];
          d[(s + "_position").c_str()] = pos[k];
          d[(s + "_rotation").c_str()] = rot[k];
          d[(s + "_linear_velocity").c_str()] = lin[k];
          d[(s + "_angular_velocity").c_str()] = ang[k];
        }
        return d;
      },
      "t"_a,
      "The Section 4 path sampled at times t (T,): a dict of arrays with the keyword names of "
      "Solver.run() "
      "(solver.run(**path)).");
}

}  // namespace eacik_python

PYBIND11_MODULE(_eacik, m) {
  using namespace eacik_python;
  m.doc() =
      "eacik: real-time bimanual inverse kinematics (EAC-IK, ZNN, DLS) for humanoid upper bodies.";
  py::register_exception<eacik::ModelError>(m, "ModelError", PyExc_ValueError);
  py::register_exception<eacik::ParameterError>(m, "ParameterError", PyExc_ValueError);
  m.attr("LEFT") = int(eacik::kLeft);
  m.attr("RIGHT") = int(eacik::kRight);
  m.attr("MAX_PLACEMENT") = eacik::kMaxPlacement;
  bind_params(m);
  bind_model(m);
  bind_kinematics(m);
  bind_step_types(m);
  bind_solvers(m);
  bind_paper(m);
}
