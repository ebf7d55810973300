// Closed loop in MuJoCo: each method's joint commands drive a simulated robot with mass, inertia,
// servos and torque limits along the paper's paths, and a box held by both hands (models/README.md
// describes the simulated robot, docs/results.md the measurements). The IK runs open loop on its
// own state, as in the paper; the simulation only shows whether its commands can be tracked.
#include <mujoco/mujoco.h>
#include <eacik/eacik.hpp>
#include <eacik/paper.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <unistd.h>

namespace {

using eacik::paper::RpyReference;
using PathFn = RpyReference (*)(int arm, double t);
using ModelPtr = std::unique_ptr<mjModel, void (*)(mjModel*)>;
using DataPtr = std::unique_ptr<mjData, void (*)(mjData*)>;

constexpr double kPeriod = 1e-3;       // control period [s]
constexpr double kBandwidth = 15.0;    // servo natural frequency [Hz]
constexpr double kDampingRatio = 1.0;  // servo damping ratio [-] (critical)
constexpr double kBoxMass = 1.0;       // held box [kg]
constexpr double kWeldTime = 0.002;    // weld constraint time constant [s]
constexpr double kLimitMargin = 0.01;  // allowed excursion past a joint limit [rad]
constexpr double kBoundFactor = 2.0;   // bound = factor * (lag + sag), for pose-dependent terms
constexpr int kRecordEvery = 10;       // periods between recorded samples

// Znn and Dls with the paper's settings; ZnnRecommended: ZNN with SolverParams::recommended(),
// the same integrator, posture objective and limit handling as EacRecommended; SyncStrict: the
// relative pose first (SyncIk, strict), recommended, without the retreat out of limit traps (the
// carrying configuration), for the held box only.
enum class Method { EacPaper, EacRecommended, Znn, Dls, ZnnRecommended, SyncStrict };
constexpr Method kMethods[] = {Method::EacPaper, Method::EacRecommended, Method::Znn, Method::Dls,
                               Method::ZnnRecommended};
constexpr Method kHeldMethods[] = {Method::EacPaper, Method::EacRecommended, Method::Znn,
                                   Method::Dls,      Method::ZnnRecommended, Method::SyncStrict};

const char* name(Method m) {
  switch (m) {
    case Method::EacPaper:
      return "eac_paper";
    case Method::EacRecommended:
      return "eac_recommended";
    case Method::Znn:
      return "znn";
    case Method::Dls:
      return "dls";
    case Method::ZnnRecommended:
      return "znn_recommended";
    case Method::SyncStrict:
      return "sync_strict";
  }
  return "unknown";
}

/// Solver parameters of a method, as the reproduction programs use them (the paper's, except
/// EAC-IK, ZNN and the relative-first law recommended).
eacik::SolverParams params_for(Method m) {
  if (m == Method::SyncStrict) {
    eacik::SolverParams p = eacik::SolverParams::recommended();
    p.sync.mode = eacik::SyncMode::Strict;
    p.recovery.enabled = false;
    return p;
  }
  return m == Method::EacRecommended || m == Method::ZnnRecommended
             ? eacik::SolverParams::recommended()
             : eacik::SolverParams::paper();
}

RpyReference circle_path(int arm, double t) {
  return eacik::paper::circle(arm, t);
}
RpyReference transport_path(int arm, double t) {
  return eacik::paper::square(arm, t);
}

struct Path {
  const char* name;
  PathFn fn;
  double duration;  ///< [s], as the reproduction programs run it
};
const Path kPaths[] = {{"section4", eacik::paper::section4, 40.0},
                       {"circle", circle_path, 20.0},
                       {"transport", transport_path, 10.0}};

/// Rotor inertia reflected through the gearbox [kg m^2], by joint group (models/README.md).
double armature(const std::string& joint) {
  if (joint.rfind("waist", 0) == 0) return 0.1;
  if (joint.find("shoulder_roll") != std::string::npos) return 0.02;
  if (joint.find("shoulder") != std::string::npos) return 0.03;
  if (joint.find("elbow") != std::string::npos) return 0.02;
  return 0.005;  // wrist and neck
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path);
  if (!(f << text)) throw std::runtime_error("cannot write " + path.string());
}

/// The effort limit of `joint` in the URDF text [N m].
double urdf_effort(const std::string& urdf, const std::string& joint) {
  const size_t j = urdf.find("<joint name=\"" + joint + "\"");
  const size_t end = urdf.find("</joint>", j);
  const size_t e = urdf.find("effort=\"", j);
  if (j == std::string::npos || e == std::string::npos || e > end) {
    throw std::runtime_error("joint " + joint +
                             " has no <limit effort=...> in the URDF: the servo needs one");
  }
  return std::stod(urdf.substr(e + 8));
}

/// Inserts `what` after the end of the first tag that starts with `tag`.
void insert_after_tag(std::string& text, const std::string& tag, const std::string& what) {
  const size_t at = text.find(tag);
  if (at == std::string::npos) throw std::runtime_error("MuJoCo model has no " + tag);
  text.insert(text.find('>', at) + 1, what);
}

ModelPtr load_xml(const std::filesystem::path& path) {
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) throw std::runtime_error("MuJoCo cannot load " + path.string() + ": " + error);
  return ModelPtr(m, mj_deleteModel);
}

int id_of(const mjModel* m, int type, const std::string& object) {
  const int id = mj_name2id(m, type, object.c_str());
  if (id < 0) throw std::runtime_error("MuJoCo model has no " + object);
  return id;
}

/// One joint's position servo: tau = kp (q_c - q) + kv (qd_c - qd), clamped to +-limit.
struct Servo {
  std::string joint;
  int qpos = 0, dof = 0, actuator = 0;
  double armature = 0, inertia = 0;  ///< reflected rotor and joint-space inertia [kg m^2]
  double kp = 0, kv = 0;             ///< [N m/rad], [N m s/rad]
  double limit = 0;                  ///< effort limit [N m]
  double lower = 0, upper = 0;       ///< joint range [rad]
};

/// The simulated robot: servos in the order torso (3), left arm (8), right arm (8), neck (3).
struct Plant {
  ModelPtr model{nullptr, mj_deleteModel};
  std::vector<Servo> servos;
  int site[2] = {-1, -1};
  int box = -1, box_qpos = -1, box_dof = -1, weld[2] = {-1, -1};  ///< with the held box
};

/// Builds the simulated robot from the URDF: MuJoCo compiles the URDF (tool bodies kept, visual
/// geometry dropped), then a site at each tool frame, contacts off (the IK does not avoid
/// collisions), a 0.5 ms step, one servo per joint and, with `held`, a free box welded to both
/// tools. The URDF's kinematics and inertials are used as they are.
Plant build_plant(const std::string& urdf_path, const std::vector<std::string>& joints, bool held,
                  int substeps, const std::filesystem::path& dir) {
  const std::string urdf = read_text(urdf_path);
  std::string patched = urdf;
  insert_after_tag(patched, "<robot",
                   "<mujoco><compiler fusestatic=\"false\" discardvisual=\"true\"/></mujoco>");
  write_text(dir / "robot.urdf", patched);
  {
    ModelPtr compiled = load_xml(dir / "robot.urdf");
    if (compiled->njnt != static_cast<int>(joints.size())) {
      throw std::runtime_error("MuJoCo compiled " + std::to_string(compiled->njnt) +
                               " joints from the URDF, expected " + std::to_string(joints.size()));
    }
    char error[1000] = "";
    if (!mj_saveLastXML((dir / "robot.xml").c_str(), compiled.get(), error, sizeof error)) {
      throw std::runtime_error(std::string("MuJoCo cannot save the MJCF: ") + error);
    }
  }
  std::string xml = read_text((dir / "robot.xml").string());
  char option[160];
  std::snprintf(option, sizeof option,
                "<option timestep=\"%g\" jacobian=\"dense\"><flag contact=\"disable\"/></option>",
                kPeriod / substeps);
  insert_after_tag(xml, "<compiler", option);
  insert_after_tag(xml, "<body name=\"left_tool\"", "<site name=\"left_tool\"/>");
  insert_after_tag(xml, "<body name=\"right_tool\"", "<site name=\"right_tool\"/>");
  std::string tail = "<actuator>";
  for (const std::string& j : joints) {
    const double e = urdf_effort(urdf, j);
    tail += "<general name=\"" + j + "\" joint=\"" + j +
            "\" biastype=\"affine\" forcelimited=\"true\" forcerange=\"" + std::to_string(-e) +
            " " + std::to_string(e) + "\"/>";
  }
  tail += "</actuator>";
  if (held) {
    char box[400];
    std::snprintf(box, sizeof box,
                  "<body name=\"box\"><freejoint name=\"box\"/><geom type=\"box\" size=\"0.05 "
                  "0.6 0.05\" mass=\"%g\"/></body>",
                  kBoxMass);
    xml.insert(xml.rfind("</worldbody>"), box);
    char weld[400];
    std::snprintf(weld, sizeof weld,
                  "<equality><weld name=\"left_grip\" body1=\"box\" body2=\"left_tool\" "
                  "solref=\"%g 1\"/><weld name=\"right_grip\" body1=\"box\" body2=\"right_tool\" "
                  "solref=\"%g 1\"/></equality>",
                  kWeldTime, kWeldTime);
    tail += weld;
  }
  xml.insert(xml.rfind("</mujoco>"), tail);
  write_text(dir / (held ? "held.xml" : "robot_servo.xml"), xml);

  Plant p;
  p.model = load_xml(dir / (held ? "held.xml" : "robot_servo.xml"));
  mjModel* m = p.model.get();
  if (mj_isSparse(m)) throw std::logic_error("expected a dense constraint Jacobian");
  for (const std::string& j : joints) {
    Servo s;
    s.joint = j;
    const int jid = id_of(m, mjOBJ_JOINT, j);
    s.qpos = m->jnt_qposadr[jid];
    s.dof = m->jnt_dofadr[jid];
    s.actuator = id_of(m, mjOBJ_ACTUATOR, j);
    s.armature = armature(j);
    s.limit = urdf_effort(urdf, j);
    s.lower = m->jnt_range[2 * jid];
    s.upper = m->jnt_range[2 * jid + 1];
    m->dof_armature[s.dof] = s.armature;
    p.servos.push_back(s);
  }
  p.site[0] = id_of(m, mjOBJ_SITE, "left_tool");
  p.site[1] = id_of(m, mjOBJ_SITE, "right_tool");
  if (held) {
    p.box = id_of(m, mjOBJ_BODY, "box");
    const int jid = id_of(m, mjOBJ_JOINT, "box");
    p.box_qpos = m->jnt_qposadr[jid];
    p.box_dof = m->jnt_dofadr[jid];
    p.weld[0] = id_of(m, mjOBJ_EQUALITY, "left_grip");
    p.weld[1] = id_of(m, mjOBJ_EQUALITY, "right_grip");
  }
  return p;
}

/// Sets the joint positions of the servoed joints: torso, arms (left then right), neck at 0.
void set_joints(const Plant& p, mjData* d, const Eigen::Vector3d& qb,
                const Eigen::Matrix<double, 16, 1>& q) {
  for (int i = 0; i < 3; ++i) d->qpos[p.servos[i].qpos] = qb[i];
  for (int i = 0; i < 16; ++i) d->qpos[p.servos[3 + i].qpos] = q[i];
  for (size_t i = 19; i < p.servos.size(); ++i) d->qpos[p.servos[i].qpos] = 0.0;
}

/// Servo gains from the joint-space inertia at the start posture of the Section 4 path (no box):
/// kp = M_ii w^2, kv = 2 zeta M_ii w, so each joint alone is a second-order system of natural
/// frequency kBandwidth and damping ratio kDampingRatio. M_ii includes the armature.
void tune_servos(Plant& p, std::vector<Servo>* copy_to) {
  const mjModel* m = p.model.get();
  DataPtr d(mj_makeData(m), mj_deleteData);
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  set_joints(p, d.get(), qb, eacik::paper::comfort_posture());
  mj_forward(m, d.get());
  std::vector<mjtNum> M(static_cast<size_t>(m->nv) * m->nv);
  mj_fullM(m, M.data(), d->qM);
  const double w = 2 * M_PI * kBandwidth;
  for (Servo& s : p.servos) {
    s.inertia = M[static_cast<size_t>(s.dof) * m->nv + s.dof];
    s.kp = s.inertia * w * w;
    s.kv = 2 * kDampingRatio * s.inertia * w;
  }
  {
    const int nv = m->nv;
    Eigen::MatrixXd Mf =
        Eigen::Map<Eigen::Matrix<double, -1, -1, Eigen::RowMajor>>(M.data(), nv, nv);
    Eigen::MatrixXd Kp = Eigen::MatrixXd::Zero(nv, nv), Kv = Kp;
    for (const Servo& s : p.servos) {
      Kp(s.dof, s.dof) = s.kp;
      Kv(s.dof, s.dof) = s.kv;
    }
    Eigen::MatrixXd A = Mf.ldlt().solve(Kv);
    Eigen::MatrixXd B = Mf.ldlt().solve(Kp);
    // The servos are tuned joint by joint; coupled through M, their fastest mode is faster, and
    // the explicit velocity feedback is stable only while h * max eig(M^-1 Kv) < 2.
    const double stiff = A.eigenvalues().real().maxCoeff() * m->opt.timestep;
    std::printf(
        "servos: h max eig(M^-1 Kv) = %.3f (explicit step stable below 2), fastest "
        "coupled mode %.2f x the bandwidth\n",
        stiff, std::sqrt(B.eigenvalues().real().maxCoeff()) / w);
    if (!(stiff < 2)) {
      throw std::runtime_error("the servos are unstable at this MuJoCo step: raise --substeps");
    }
  }
  if (copy_to) {
    for (size_t i = 0; i < p.servos.size(); ++i) {
      (*copy_to)[i].inertia = p.servos[i].inertia;
      (*copy_to)[i].kp = p.servos[i].kp;
      (*copy_to)[i].kv = p.servos[i].kv;
    }
  }
}

/// Writes each servo's gains into the MuJoCo actuators: force = ctrl - kp q - kv qd.
void apply_gains(Plant& p) {
  mjModel* m = p.model.get();
  for (const Servo& s : p.servos) {
    double* gain = m->actuator_gainprm + mjNGAIN * s.actuator;
    double* bias = m->actuator_biasprm + mjNBIAS * s.actuator;
    gain[0] = 1.0;
    bias[0] = 0.0;
    bias[1] = -s.kp;
    bias[2] = -s.kv;
  }
}

/// What one run simulates.
struct Case {
  const Path* path = nullptr;
  Method method = Method::EacPaper;
  bool held = false;    ///< the box welded to both hands
  double snr = 55;      ///< reference noise [dB]; inf = none
  bool shaped = true;   ///< command theta_c, theta_c' (else the IK state theta, theta')
  double duration = 0;  ///< [s]
  bool gravity_compensation = true;  ///< feed the links' gravity torque forward
  int delay = 0;                     ///< periods between the IK's command and the servos
  double settle = 0.5;               ///< hold at the start pose before t = 0 [s]
  std::string label() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s_%s_%s_%s_snr%g", path->name, name(method),
                  held ? "held" : "free", shaped ? "shaped" : "unshaped", snr);
    return buf;
  }
};

/// One recorded sample, at the end of a control period.
struct Sample {
  double t = 0;
  Eigen::Vector3d ref[2], pos[2];  ///< clean reference and simulated tool positions [m]
  double e_pos[2] = {0, 0}, e_ang[2] = {0, 0};  ///< [m], [rad]
  double q_err = 0;                             ///< max |q - q_c| over the 19 IK joints [rad]
  double dev = 0;               ///< max over hands of |p_sim - p_kinematic(q_c)| [m]
  double tau_max = 0;           ///< max |tau| over actuators [N m]
  double rate_rms = 0;          ///< RMS over the arm joints of d(tau)/dt over the period [N m/s]
  double f_int = 0, t_int = 0;  ///< internal force [N] and torque [N m] of the held box
};

/// Everything a run measures (after the settling hold).
struct Result {
  Case c;
  double e_pos_mean = 0, e_pos_max = 0, e_ang_mean = 0, e_ang_max = 0;
  double q_err_mean = 0, q_err_max = 0;
  double tau_rms = 0, tau_max = 0, rate_rms = 0;  ///< arm RMS, max over all, arm rate RMS
  double saturation = 0;                          ///< fraction of periods with a servo at its limit
  long sat_periods = 0;                           ///< periods with a servo at its limit
  std::string tau_max_joint, sat_joint;           ///< the joint of tau_max, the most saturated
  double f_int_mean = 0, f_int_max = 0, t_int_mean = 0, t_int_max = 0;
  double dev_mean = 0, dev_max = 0, bound = 0;  ///< hands vs kinematic prediction, bound [m]
  double limit_excess = 0;                      ///< largest excursion past a joint range [rad]
  bool stable = true;                           ///< finite state, no MuJoCo instability warning
  long ik_not_ok = 0;                           ///< IK steps whose status was not Ok
  std::vector<Sample> samples;
  /// The bound assumes smooth commands: it is checked on the shaped runs only (the unshaped
  /// ones, the IK's own noisy state sent to the servos, are the comparison the shaper is for).
  bool within_bound() const { return dev_max <= bound; }
  bool passed() const {
    return stable && limit_excess <= kLimitMargin && (within_bound() || !c.shaped);
  }
};

Eigen::Matrix3d site_rotation(const mjData* d, int site) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
}
Eigen::Vector3d site_position(const mjData* d, int site) {
  return Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site);
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

/// The wrench each weld applies to the box, at the weld's tool point, in the world frame
/// (force [N], torque [N m]): the weld rows' forces mapped onto the box's free joint,
/// g = J^T f restricted to its 6 dofs, then solved for the wrench at the box origin with the
/// box's body Jacobian (g = Jbox^T w) and moved to the tool point.
std::array<Eigen::Matrix<double, 6, 1>, 2> weld_wrenches(const Plant& p, const mjModel* m,
                                                         const mjData* d,
                                                         std::vector<mjtNum>& jac) {
  std::array<Eigen::Matrix<double, 6, 1>, 2> w;
  jac.resize(6 * static_cast<size_t>(m->nv));
  mj_jacBody(m, d, jac.data(), jac.data() + 3 * m->nv, p.box);
  Eigen::Matrix<double, 6, 6> jbox;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) jbox(r, c) = jac[static_cast<size_t>(r) * m->nv + p.box_dof + c];
  }
  const Eigen::Vector3d origin = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * p.box);
  for (int k = 0; k < 2; ++k) {
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i = 0; i < d->nefc; ++i) {
      if (d->efc_type[i] != mjCNSTR_EQUALITY || d->efc_id[i] != p.weld[k]) continue;
      for (int c = 0; c < 6; ++c) {
        g[c] += d->efc_J[static_cast<size_t>(i) * m->nv + p.box_dof + c] * d->efc_force[i];
      }
    }
    const Eigen::Matrix<double, 6, 1> at_origin = jbox.transpose().partialPivLu().solve(g);
    const Eigen::Vector3d f = at_origin.head<3>();
    w[k].head<3>() = f;
    w[k].tail<3>() = at_origin.tail<3>() + (origin - site_position(d, p.site[k])).cross(f);
  }
  return w;
}

/// The internal part of the two end wrenches: the component in the null space of the grasp
/// matrix G = [G_L G_R], G_k = [I 0; [p_k - o]x I] (o the box origin), i.e. w - G^+ G w. Returns
/// |f_int| (the same at both ends) [N] and the RMS over the ends of |t_int| [N m].
std::pair<double, double> internal_wrench(const std::array<Eigen::Matrix<double, 6, 1>, 2>& w,
                                          const Eigen::Vector3d& o, const Eigen::Vector3d& p0,
                                          const Eigen::Vector3d& p1) {
  Eigen::Matrix<double, 6, 12> G = Eigen::Matrix<double, 6, 12>::Zero();
  for (int k = 0; k < 2; ++k) {
    G.block<3, 3>(0, 6 * k).setIdentity();
    G.block<3, 3>(3, 6 * k + 3).setIdentity();
    G.block<3, 3>(3, 6 * k) = skew((k == 0 ? p0 : p1) - o);
  }
  Eigen::Matrix<double, 12, 1> ww;
  ww << w[0], w[1];
  const Eigen::Matrix<double, 6, 6> GGt = G * G.transpose();
  const Eigen::Matrix<double, 12, 1> wint = ww - G.transpose() * GGt.ldlt().solve(G * ww);
  const double f = 0.5 * (wint.segment<3>(0).norm() + wint.segment<3>(6).norm());
  const double t =
      std::sqrt(0.5 * (wint.segment<3>(3).squaredNorm() + wint.segment<3>(9).squaredNorm()));
  return {f, t};
}

/// The shipped robot as eacik loads it.
struct Robot {
  eacik::Model model;
  eacik::DualArmTopology topo;
};

template <typename Solver>
Result run_case(const Case& c, const Robot& robot, const Plant& proto, unsigned seed) {
  Result r;
  r.c = c;
  const PathFn path = c.path->fn;
  Solver ik(robot.model, robot.topo, params_for(c.method));
  const Eigen::Matrix<double, 16, 1> posture = eacik::paper::comfort_posture();
  ik.set_posture(posture);
  using TV = typename Solver::TorsoVector;
  using AV = typename Solver::ArmVector;
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  AV q1 = posture.head<8>(), q2 = posture.tail<8>();
  const auto start = ik.solve_static(TV(qb), eacik::paper::to_pose_reference(path(0, 0.0)),
                                     eacik::paper::to_pose_reference(path(1, 0.0)), q1, q2);
  if (!start.converged) throw std::runtime_error("static solve at t = 0: " + start.message);
  ik.reset(q1, q2);
  std::unique_ptr<eacik::paper::ReferenceNoise> noise;
  if (std::isfinite(c.snr)) {
    noise = std::make_unique<eacik::paper::ReferenceNoise>(path, c.duration, kPeriod, c.snr, seed);
  }

  ModelPtr model(mj_copyModel(nullptr, proto.model.get()), mj_deleteModel);
  mjModel* m = model.get();
  DataPtr data(mj_makeData(m), mj_deleteData), kin(mj_makeData(m), mj_deleteData);
  mjData* d = data.get();
  Eigen::Matrix<double, 16, 1> q0;
  q0 << q1, q2;
  set_joints(proto, d, qb, q0);
  if (c.held) {
    // The box at the midpoint of the tools, world-aligned; each weld's relative pose (body2 =
    // tool in the frame of body1 = box: eq_data[3..5] position, [6..9] quaternion) as it is now.
    mj_kinematics(m, d);
    const Eigen::Vector3d mid =
        0.5 * (site_position(d, proto.site[0]) + site_position(d, proto.site[1]));
    for (int i = 0; i < 3; ++i) d->qpos[proto.box_qpos + i] = mid[i];
    d->qpos[proto.box_qpos + 3] = 1.0;
    for (int i = 4; i < 7; ++i) d->qpos[proto.box_qpos + i] = 0.0;
    mj_kinematics(m, d);
    for (int k = 0; k < 2; ++k) {
      const int tool = m->site_bodyid[proto.site[k]];
      double* eq = m->eq_data + mjNEQDATA * proto.weld[k];
      for (int i = 0; i < 3; ++i) eq[3 + i] = d->xpos[3 * tool + i] - mid[i];
      for (int i = 0; i < 4; ++i) eq[6 + i] = d->xquat[4 * tool + i];
    }
  }
  mj_forward(m, d);
  for (int i = 0; i < d->nefc; ++i) {
    if (d->efc_type[i] == mjCNSTR_EQUALITY && std::abs(d->efc_pos[i]) > 1e-9) {
      throw std::logic_error("the box's welds do not hold at the start pose");
    }
  }
  {
    // MuJoCo's compiled URDF and eacik's model place the tools alike at the start pose.
    const auto& fk = ik.kinematics();
    auto tl = fk.make_tip(0), tr = fk.make_tip(1);
    fk.forward(TV(qb), q1, q2, tl, tr);
    double gap = 0;
    for (int k = 0; k < 2; ++k) {
      const auto& tip = k == 0 ? tl : tr;
      gap = std::max({gap, (site_position(d, proto.site[k]) - tip.position).norm(),
                      (site_rotation(d, proto.site[k]) - tip.rotation).norm()});
    }
    if (!(gap < 1e-9)) {
      throw std::logic_error("MuJoCo's tool frames differ from eacik's forward kinematics by " +
                             std::to_string(gap));
    }
  }

  const auto& servos = proto.servos;
  const int substeps = static_cast<int>(std::lround(kPeriod / m->opt.timestep));
  const int nact = static_cast<int>(servos.size());
  Eigen::Vector3d qb_c = qb, qbd_c = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 16, 1> q_c = q0, qd_c = Eigen::Matrix<double, 16, 1>::Zero();
  // What the servos receive: the command of `c.delay` periods before (a fault injected to show
  // that the check below fails; none by default).
  using Command = std::tuple<Eigen::Vector3d, Eigen::Vector3d, Eigen::Matrix<double, 16, 1>,
                             Eigen::Matrix<double, 16, 1>>;
  std::vector<Command> sent(static_cast<size_t>(c.delay) + 1, Command{qb_c, qbd_c, q_c, qd_c});
  Eigen::Vector3d sqb = qb_c, sqbd = qbd_c;
  Eigen::Matrix<double, 16, 1> sq = q_c, sqd = qd_c;
  // With c.gravity_compensation, the gravity and velocity torques of the robot's own links and,
  // holding the box, half its weight at each tool point (tau = J_k^T (-m g / 2), a known payload)
  // at the last simulated state are fed forward.
  std::vector<mjtNum> jac_ff(3 * static_cast<size_t>(m->nv)), payload(m->nv, 0.0);
  const auto set_ctrl = [&] {
    if (c.held && c.gravity_compensation) {
      std::fill(payload.begin(), payload.end(), 0.0);
      for (int k = 0; k < 2; ++k) {
        mj_jacSite(m, d, jac_ff.data(), nullptr, proto.site[k]);
        for (int v = 0; v < m->nv; ++v) {
          for (int a = 0; a < 3; ++a) {
            payload[v] -= 0.5 * kBoxMass * m->opt.gravity[a] * jac_ff[a * m->nv + v];
          }
        }
      }
    }
    for (int i = 0; i < nact; ++i) {
      const double pos = i < 3 ? sqb[i] : i < 19 ? sq[i - 3] : 0.0;
      const double vel = i < 3 ? sqbd[i] : i < 19 ? sqd[i - 3] : 0.0;
      const int v = servos[i].dof;
      const double ff = c.gravity_compensation ? d->qfrc_bias[v] + payload[v] : 0.0;
      d->ctrl[servos[i].actuator] = servos[i].kp * pos + servos[i].kv * vel + ff;
    }
  };
  set_ctrl();
  for (long i = 0; i < std::lround(c.settle / kPeriod) * substeps; ++i) {
    set_ctrl();
    mj_step(m, d);
  }

  // Bound on the hands' deviation from the kinematic prediction at q_c: servo lag (the error of a
  // critically damped servo following a ramp at the hands' largest reference speed, 2 zeta / w,
  // an upper bound with the velocity feed-forward) plus, without the gravity feed-forward, the
  // gravity sag at the start pose (sum over joints of the tool's lever |dp/dq_j| times
  // tau_gravity_j / kp_j, for the links' weight and the box's half weight).
  {
    double v_max = 0;
    // Over the path's whole duration (not the run's): a short run gets the full run's bound.
    for (long i = 0; i <= std::lround(c.path->duration / kPeriod); ++i) {
      for (int k = 0; k < 2; ++k) v_max = std::max(v_max, path(k, i * kPeriod).velocity.norm());
    }
    mj_forward(m, d);
    std::vector<mjtNum> jacp(3 * static_cast<size_t>(m->nv));
    double sag = 0;
    for (int k = 0; k < 2; ++k) {
      mj_jacSite(m, d, jacp.data(), nullptr, proto.site[k]);
      double s = 0;
      for (const Servo& sv : servos) {
        // Gravity at rest (velocities are ~0 after settling), unless it is fed forward.
        double tau = 0;
        if (!c.gravity_compensation) {
          tau = d->qfrc_bias[sv.dof];
          if (c.held) tau += -0.5 * kBoxMass * m->opt.gravity[2] * jacp[2 * m->nv + sv.dof];
        }
        const double lever =
            Eigen::Vector3d(jacp[sv.dof], jacp[m->nv + sv.dof], jacp[2 * m->nv + sv.dof]).norm();
        s += lever * std::abs(tau) / sv.kp;
      }
      sag = std::max(sag, s);
    }
    const double lag = v_max * 2 * kDampingRatio / (2 * M_PI * kBandwidth);
    r.bound = kBoundFactor * (lag + sag);
  }

  auto in = ik.make_input();
  auto out = ik.make_output();
  const long n = std::lround(c.duration / kPeriod);
  // Torque rate: the change of each arm servo's torque over a control period (as a drive sampling
  // at 1 kHz sees it), so the steps of the held command within the period do not enter.
  std::vector<double> tau_prev(nact);
  std::vector<long> sat_steps(nact, 0);
  for (int a = 0; a < nact; ++a) tau_prev[a] = d->actuator_force[servos[a].actuator];
  std::vector<mjtNum> jac;
  double tau_sq = 0, rate_sq = 0;
  long samples = 0;
  for (long i = 0; i < n && r.stable; ++i) {
    const double t = i * kPeriod;
    eacik::paper::torso(t, qb, qbd);
    in.torso_position = TV(qb);
    in.torso_velocity = TV(qbd);
    for (int k = 0; k < 2; ++k) {
      RpyReference ref = path(k, t);
      if (noise) noise->apply(k, ref);
      in.reference[k] = eacik::paper::to_pose_reference(ref);
    }
    if (ik.step(in, out) != eacik::StepStatus::Ok) ++r.ik_not_ok;
    q_c = c.shaped ? out.command_position : out.ik_position;
    qd_c = c.shaped ? out.command_velocity : out.ik_velocity;
    eacik::paper::torso(t + kPeriod, qb_c, qbd_c);
    sent[static_cast<size_t>(i % (c.delay + 1))] = Command{qb_c, qbd_c, q_c, qd_c};
    std::tie(sqb, sqbd, sq, sqd) = sent[static_cast<size_t>((i + 1) % (c.delay + 1))];
    set_ctrl();

    bool at_limit = false;
    double period_rate_sq = 0, f_int = 0, t_int = 0;
    for (int s = 0; s < substeps; ++s) {
      set_ctrl();
      mj_step(m, d);
      // actuator_force and the constraint forces are those of the step just taken.
      for (int a = 0; a < nact; ++a) {
        const double tau = d->actuator_force[servos[a].actuator];
        if (a >= 3 && a < 19) tau_sq += tau * tau;
        if (std::abs(tau) > r.tau_max) {
          r.tau_max = std::abs(tau);
          r.tau_max_joint = servos[a].joint;
        }
        if (std::abs(tau) >= servos[a].limit * (1 - 1e-9)) {
          at_limit = true;
          ++sat_steps[a];
        }
      }
      ++samples;
      if (c.held) {
        const auto w = weld_wrenches(proto, m, d, jac);
        const Eigen::Vector3d o = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * proto.box);
        std::tie(f_int, t_int) =
            internal_wrench(w, o, site_position(d, proto.site[0]), site_position(d, proto.site[1]));
      }
    }
    r.sat_periods += at_limit;
    for (int a = 3; a < 19; ++a) {
      const double tau = d->actuator_force[servos[a].actuator];
      const double rate = (tau - tau_prev[a]) / kPeriod;
      period_rate_sq += rate * rate;
    }
    for (int a = 0; a < nact; ++a) tau_prev[a] = d->actuator_force[servos[a].actuator];
    rate_sq += period_rate_sq;
    mj_kinematics(m, d);  // the state after the period
    for (int w : {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC}) {
      r.stable = r.stable && d->warning[w].number == 0;
    }
    for (int k = 0; k < m->nq; ++k) r.stable = r.stable && std::isfinite(d->qpos[k]);

    Sample smp;
    smp.t = t + kPeriod;
    for (int k = 0; k < 2; ++k) {
      const eacik::PoseReference<double> ref =
          eacik::paper::to_pose_reference(path(k, t + kPeriod));
      const Eigen::Vector3d p = site_position(d, proto.site[k]);
      const Eigen::Matrix<double, 6, 1> e = eacik::pose_error<eacik::RotationVector, double>(
          ref.position, ref.rotation, p, site_rotation(d, proto.site[k]));
      smp.ref[k] = ref.position;
      smp.pos[k] = p;
      smp.e_pos[k] = e.head<3>().norm();
      smp.e_ang[k] = e.tail<3>().norm();
      r.e_pos_mean += 0.5 * smp.e_pos[k];
      r.e_ang_mean += 0.5 * smp.e_ang[k];
      r.e_pos_max = std::max(r.e_pos_max, smp.e_pos[k]);
      r.e_ang_max = std::max(r.e_ang_max, smp.e_ang[k]);
    }
    for (int a = 0; a < 19; ++a) {
      const double cmd = a < 3 ? qb_c[a] : q_c[a - 3];
      smp.q_err = std::max(smp.q_err, std::abs(d->qpos[servos[a].qpos] - cmd));
    }
    for (const Servo& sv : servos) {
      const double q = d->qpos[sv.qpos];
      r.limit_excess = std::max({r.limit_excess, q - sv.upper, sv.lower - q});
    }
    r.q_err_mean += smp.q_err;
    r.q_err_max = std::max(r.q_err_max, smp.q_err);
    // Kinematic prediction: the tools at the commanded joints.
    mju_copy(kin->qpos, d->qpos, m->nq);
    Eigen::Matrix<double, 16, 1> qc16 = q_c;
    set_joints(proto, kin.get(), qb_c, qc16);
    mj_kinematics(m, kin.get());
    for (int k = 0; k < 2; ++k) {
      smp.dev = std::max(
          smp.dev,
          (site_position(d, proto.site[k]) - site_position(kin.get(), proto.site[k])).norm());
    }
    r.dev_mean += smp.dev;
    r.dev_max = std::max(r.dev_max, smp.dev);
    r.f_int_mean += f_int;
    r.t_int_mean += t_int;
    r.f_int_max = std::max(r.f_int_max, f_int);
    r.t_int_max = std::max(r.t_int_max, t_int);
    if (i % kRecordEvery == 0) {
      for (int a = 0; a < nact; ++a) {
        smp.tau_max = std::max(smp.tau_max, std::abs(d->actuator_force[servos[a].actuator]));
      }
      smp.rate_rms = std::sqrt(period_rate_sq / 16);
      smp.f_int = f_int;
      smp.t_int = t_int;
      r.samples.push_back(smp);
    }
  }
  const double periods = double(n);
  r.e_pos_mean /= periods;
  r.e_ang_mean /= periods;
  r.q_err_mean /= periods;
  r.dev_mean /= periods;
  r.f_int_mean /= periods;
  r.t_int_mean /= periods;
  r.tau_rms = std::sqrt(tau_sq / (double(samples) * 16));
  r.rate_rms = std::sqrt(rate_sq / (periods * 16));
  r.saturation = double(r.sat_periods) / periods;
  const auto most = std::max_element(sat_steps.begin(), sat_steps.end());
  if (*most > 0) r.sat_joint = servos[static_cast<size_t>(most - sat_steps.begin())].joint;
  return r;
}

Result run(const Case& c, const Robot& robot, const Plant& plant, unsigned seed) {
  using eacik::RotationVector;
  switch (c.method) {
    case Method::EacPaper:
    case Method::EacRecommended:
      return run_case<eacik::EacIk<3, 8, RotationVector>>(c, robot, plant, seed);
    case Method::Znn:
    case Method::ZnnRecommended:
      return run_case<eacik::ZnnIk<3, 8, RotationVector>>(c, robot, plant, seed);
    case Method::Dls:
      return run_case<eacik::DlsIk<3, 8, RotationVector>>(c, robot, plant, seed);
    case Method::SyncStrict:
      return run_case<eacik::SyncIk<3, 8, RotationVector>>(c, robot, plant, seed);
  }
  throw std::logic_error("unknown method");
}

std::ofstream open_csv(const std::filesystem::path& file) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream f(file);
  if (!f) throw std::runtime_error("cannot write " + file.string());
  f.precision(6);
  return f;
}

void write_table(const std::filesystem::path& file, const std::vector<Result>& rows) {
  std::ofstream f = open_csv(file);
  f << "path,method,held,snr,shaper,gravity_comp,e_pos_mean,e_pos_max,e_ang_mean,e_ang_max,q_err_"
       "mean,"
       "q_err_max,tau_rms,tau_max,tau_max_joint,tau_rate_rms,saturation,sat_periods,sat_joint,"
       "f_int_mean,f_int_max,"
       "t_int_mean,t_int_max,dev_mean,dev_max,dev_bound,limit_excess,ik_not_ok,stable,within_bound,"
       "passed\n";
  for (const Result& r : rows) {
    f << r.c.path->name << ',' << name(r.c.method) << ',' << r.c.held << ',' << r.c.snr << ','
      << r.c.shaped << ',' << r.c.gravity_compensation << ',' << r.e_pos_mean << ',' << r.e_pos_max
      << ',' << r.e_ang_mean << ',' << r.e_ang_max << ',' << r.q_err_mean << ',' << r.q_err_max
      << ',' << r.tau_rms << ',' << r.tau_max << ',' << r.tau_max_joint << ',' << r.rate_rms << ','
      << r.saturation << ',' << r.sat_periods << ',' << r.sat_joint << ',' << r.f_int_mean << ','
      << r.f_int_max << ',' << r.t_int_mean << ',' << r.t_int_max << ',' << r.dev_mean << ','
      << r.dev_max << ',' << r.bound << ',' << r.limit_excess << ',' << r.ik_not_ok << ','
      << r.stable << ',' << r.within_bound() << ',' << r.passed() << '\n';
  }
}

void write_series(const std::filesystem::path& file, const Result& r) {
  std::ofstream f = open_csv(file);
  f << "t,p1r_x,p1r_y,p1r_z,p1_x,p1_y,p1_z,p2r_x,p2r_y,p2r_z,p2_x,p2_y,p2_z,e1p,e1a,e2p,e2a,"
       "q_err,dev,tau_max,tau_rate_rms,f_int,t_int\n";
  for (const Sample& s : r.samples) {
    f << s.t;
    for (int k = 0; k < 2; ++k) {
      for (int a = 0; a < 3; ++a) f << ',' << s.ref[k][a];
      for (int a = 0; a < 3; ++a) f << ',' << s.pos[k][a];
    }
    f << ',' << s.e_pos[0] << ',' << s.e_ang[0] << ',' << s.e_pos[1] << ',' << s.e_ang[1] << ','
      << s.q_err << ',' << s.dev << ',' << s.tau_max << ',' << s.rate_rms << ',' << s.f_int << ','
      << s.t_int << '\n';
  }
}

void write_servos(const std::filesystem::path& file, const std::vector<Servo>& servos) {
  std::ofstream f = open_csv(file);
  f << "joint,armature,inertia,kp,kv,effort\n";
  for (const Servo& s : servos) {
    f << s.joint << ',' << s.armature << ',' << s.inertia << ',' << s.kp << ',' << s.kv << ','
      << s.limit << '\n';
  }
}

struct Options {
  double duration = 0;  ///< > 0: every path runs this long [s]
  double snr = 55;
  unsigned seed = 1;
  int threads = 2;
  int substeps = 10;  ///< MuJoCo steps per 1 ms control period
  bool gravity_compensation = true;
  int delay = 0;        ///< injected command delay [periods]
  double settle = 0.5;  ///< [s]
  std::string path;     ///< run this path only (empty: all)
  std::string out = "results/mujoco";
};

const char* kUsage =
    "usage: mujoco_closed_loop [options]\n"
    "Drives a MuJoCo simulation of the shipped robot (servo per joint, torque limits) with each\n"
    "method's commands along the Section 4 path, the circle and the transport, and the transport\n"
    "holding a box welded to both hands. Exits 3 if a simulation goes unstable, a joint leaves\n"
    "its range by more than 0.01 rad, or, with the shaped commands, a hand strays from the\n"
    "forward kinematics at its command by more than the bound (twice the servo lag, plus the\n"
    "gravity sag without the gravity feed-forward).\n"
    "  --duration S   run every path S seconds (default: 40, 20, 10 as the reproductions)\n"
    "  --snr DB       reference noise [dB] of the noisy runs (default 55)\n"
    "  --seed N       noise seed (default 1; every method gets the same noise)\n"
    "  --substeps N   MuJoCo steps per 1 ms control period (default 10)\n"
    "  --gravity-compensation on|off\n"
    "                 feed the links' gravity torque forward in the servos (default on)\n"
    "  --settle S     hold the start pose S seconds before t = 0 (default 0.5)\n"
    "  --path NAME    run only section4, circle or transport (default: all)\n"
    "  --delay N      deliver each command N periods late to the servos, a fault that the check\n"
    "                 must catch (default 0)\n"
    "  --threads N    worker threads (default 2)\n"
    "  --out DIR      output directory (default results/mujoco)\n";

bool parse(int argc, char** argv, Options& o, int& code) {
  code = 0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string key = argv[i];
      if (key == "--help" || key == "-h") {
        std::printf("%s", kUsage);
        return false;
      }
      if (i + 1 >= argc) throw std::invalid_argument(key + " needs a value");
      const std::string v = argv[++i];
      if (key == "--duration") {
        o.duration = std::stod(v);
      } else if (key == "--snr") {
        o.snr = std::stod(v);
      } else if (key == "--seed") {
        o.seed = static_cast<unsigned>(std::stoul(v));
      } else if (key == "--threads") {
        o.threads = std::stoi(v);
      } else if (key == "--substeps") {
        o.substeps = std::stoi(v);
      } else if (key == "--gravity-compensation") {
        if (v != "on" && v != "off")
          throw std::invalid_argument("--gravity-compensation: on | off");
        o.gravity_compensation = v == "on";
      } else if (key == "--settle") {
        o.settle = std::stod(v);
      } else if (key == "--delay") {
        o.delay = std::stoi(v);
      } else if (key == "--path") {
        o.path = v;
      } else if (key == "--out") {
        o.out = v;
      } else {
        throw std::invalid_argument("unknown option " + key);
      }
    }
    if (!(o.duration >= 0)) throw std::invalid_argument("--duration must be positive");
    if (o.substeps < 1) throw std::invalid_argument("--substeps must be at least 1");
    if (o.threads < 1) throw std::invalid_argument("--threads must be at least 1");
    if (!(o.settle >= 0)) throw std::invalid_argument("--settle must not be negative");
    if (o.delay < 0) throw std::invalid_argument("--delay must not be negative");
    if (!o.path.empty() && o.path != "section4" && o.path != "circle" && o.path != "transport") {
      throw std::invalid_argument("--path: section4 | circle | transport");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n\n%s", e.what(), kUsage);
    code = 2;
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  int code = 0;
  if (!parse(argc, argv, o, code)) return code;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("eacik_mujoco_" + std::to_string(getpid()));
  try {
    const std::string urdf = std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf";
    Robot robot;
    robot.model = eacik::load_urdf_file(urdf);
    robot.topo = eacik::make_dual_arm_topology(robot.model, "base_link", "left_tool", "right_tool");
    std::vector<std::string> joints = robot.topo.torso_names(robot.model);
    for (int k = 0; k < 2; ++k) {
      for (const std::string& j : robot.topo.arm_names(robot.model, k)) joints.push_back(j);
    }
    for (const char* j : {"neck_yaw", "neck_pitch", "neck_roll"}) joints.push_back(j);
    std::filesystem::create_directories(dir);
    Plant free = build_plant(urdf, joints, false, o.substeps, dir);
    Plant held = build_plant(urdf, joints, true, o.substeps, dir);
    std::filesystem::remove_all(dir);
    tune_servos(free, &held.servos);
    apply_gains(free);
    apply_gains(held);

    std::vector<Case> cases;
    const auto add = [&](const Path& p, Method m, bool held, double snr, bool shaped) {
      if (!o.path.empty() && o.path != p.name) return;
      cases.push_back({&p, m, held, snr, shaped, o.duration > 0 ? o.duration : p.duration,
                       o.gravity_compensation, o.delay, o.settle});
    };
    for (const Path& p : kPaths) {
      for (bool shaped : {true, false}) {
        for (Method m : kMethods) add(p, m, false, o.snr, shaped);
      }
    }
    const Path& transport = kPaths[2];
    for (Method m : kHeldMethods) add(transport, m, true, INFINITY, true);
    for (Method m : kHeldMethods) add(transport, m, true, o.snr, true);
    for (Method m : kHeldMethods) add(transport, m, true, o.snr, false);

    std::printf("mujoco_closed_loop: %zu runs, servos at %g Hz, zeta %g, MuJoCo step %g ms\n",
                cases.size(), kBandwidth, kDampingRatio, 1e3 * kPeriod / o.substeps);
    std::vector<Result> results(cases.size());
    std::vector<std::string> errors(cases.size());
    std::atomic<size_t> next{0};
    std::mutex print;
    const auto worker = [&] {
      for (size_t i = next++; i < cases.size(); i = next++) {
        try {
          results[i] = run(cases[i], robot, cases[i].held ? held : free, o.seed);
        } catch (const std::exception& e) {
          errors[i] = e.what();
        }
        std::lock_guard<std::mutex> lock(print);
        std::printf("done %s%s%s\n", cases[i].label().c_str(), errors[i].empty() ? "" : ": ",
                    errors[i].c_str());
        std::fflush(stdout);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < o.threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    for (size_t i = 0; i < cases.size(); ++i) {
      if (!errors[i].empty()) throw std::runtime_error(cases[i].label() + ": " + errors[i]);
    }

    std::printf("\n%-44s %9s %9s %9s %9s %8s %8s %8s %9s %6s %8s %8s %8s %8s\n", "run", "ep mean",
                "ep max", "ea mean", "ea max", "q max", "tau rms", "tau max", "rate rms", "sat",
                "f_int", "t_int", "dev", "bound");
    bool ok = true;
    for (const Result& r : results) {
      std::printf(
          "%-44s %9.2e %9.2e %9.2e %9.2e %8.1e %8.2f %8.2f %9.1f %6.4f %8.2f %8.3f %8.1e "
          "%8.1e%s\n",
          r.c.label().c_str(), r.e_pos_mean, r.e_pos_max, r.e_ang_mean, r.e_ang_max, r.q_err_max,
          r.tau_rms, r.tau_max, r.rate_rms, r.saturation, r.f_int_max, r.t_int_max, r.dev_max,
          r.bound,
          !r.passed()        ? "  FAILED"
          : r.within_bound() ? ""
                             : "  (beyond the bound: unshaped, not checked)");
      if (!r.passed()) {
        ok = false;
        std::printf("  %s: %s%s%s\n", r.c.label().c_str(), r.stable ? "" : "unstable; ",
                    r.limit_excess > kLimitMargin ? "joint past its range; " : "",
                    r.within_bound() ? "" : "hand beyond the bound");
      }
    }
    std::printf(
        "ep/ea: hands vs reference [m]/[rad]; q: max |q - q_c| [rad]; tau [N m]; rate: "
        "RMS d(tau)/dt [N m/s]; sat: fraction of periods with an actuator at its limit; "
        "f_int/t_int: max internal force [N]/torque [N m]; dev: max hand deviation from "
        "the kinematic prediction [m]\n");
    const std::filesystem::path out(o.out);
    write_table(out / "table.csv", results);
    write_servos(out / "servos.csv", free.servos);
    for (const Result& r : results) write_series(out / ("series_" + r.c.label() + ".csv"), r);
    std::printf("wrote %s/table.csv, servos.csv, series_<run>.csv\n", o.out.c_str());
    std::fflush(stdout);
    if (!ok) {
      std::fprintf(stderr, "mujoco_closed_loop: a run failed its check (see FAILED above)\n");
      return 3;
    }
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    std::fprintf(stderr, "mujoco_closed_loop: %s\n", e.what());
    return 1;
  }
  return 0;
}
