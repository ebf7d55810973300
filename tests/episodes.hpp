// Limit episodes on generated robots: hold a reachable pose, command a target out of reach for a
// while, command the reachable pose again, and measure whether and how fast the solver recovers.
// A template over the solver type (any DualArmIk), so tests and benchmarks share it.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "eacik/eacik.hpp"
#include "robot_generator.hpp"

namespace eacik_test {

/// A generated robot, loaded: its spec, model, topology and double kinematics.
struct GeneratedRobot {
  RobotSpec spec;
  eacik::Model model;
  eacik::DualArmTopology topo;
  eacik::DynamicKinematics kin;

  explicit GeneratedRobot(const RobotSpec& s)
      : spec(s),
        model(eacik::load_urdf_string(generate_robot_urdf(s))),
        topo(eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool")),
        kin(model, topo) {}

  /// Position of arm k's shoulder (first arm joint) in the base frame at torso position qb [m].
  Eigen::Vector3d shoulder(int k, const Eigen::VectorXd& qb) const {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_joints());
    for (int i = 0; i < topo.nb(); ++i) q[topo.torso[i]] = qb[i];
    const std::string& link = model.joints()[topo.arms[k][0]].child_link;
    return model.link_pose(link, q).translation;
  }
  /// Both tools' poses at (qb, q_left, q_right).
  std::array<eacik::PoseReference<double>, 2> poses(const Eigen::VectorXd& qb,
                                                    const Eigen::VectorXd& q_left,
                                                    const Eigen::VectorXd& q_right) const {
    auto tl = kin.make_tip(0), tr = kin.make_tip(1);
    kin.forward(qb, q_left, q_right, tl, tr);
    std::array<eacik::PoseReference<double>, 2> out;
    out[0].position = tl.position;
    out[0].rotation = tl.rotation;
    out[1].position = tr.position;
    out[1].rotation = tr.rotation;
    return out;
  }
};

/// Rotation angle between two rotations [rad], whatever the solver's orientation convention.
inline double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(0.5 * ((a.transpose() * b).trace() - 1.0), -1.0, 1.0);
  // acos loses precision near 0: the sine part from the skew part of a^T b.
  const Eigen::Matrix3d r = a.transpose() * b;
  const double s =
      0.5 * Eigen::Vector3d(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)).norm();
  return std::atan2(s, c);
}

/// A configuration inside the limits and its poses: what an episode starts at and returns to.
struct StartPose {
  Eigen::VectorXd qb;                                 ///< torso [rad] or [m]
  std::array<Eigen::VectorXd, 2> q;                   ///< left, right arm [rad] or [m]
  std::array<eacik::PoseReference<double>, 2> poses;  ///< tool poses there (base frame)
};

/// Smallest singular value of arm k's own 6 x na Jacobian columns at the start [-].
inline double arm_sigma_min(const GeneratedRobot& r, const StartPose& s, int k) {
  auto tl = r.kin.make_tip(0), tr = r.kin.make_tip(1);
  r.kin.compute(s.qb, s.q[0], s.q[1], tl, tr);
  const auto& tip = k == 0 ? tl : tr;
  const Eigen::MatrixXd J = tip.jacobian.rightCols(r.kin.na(k));
  return Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues().minCoeff();
}

/// A uniform draw inside [lo + m, hi - m], m = min(0.2, 0.15 (hi - lo)); [-pi, pi] if unbounded.
inline double draw_inside(SeededRandom& rng, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return rng.uniform(-M_PI, M_PI);
  const double m = std::min(0.2, 0.15 * (hi - lo));
  return rng.uniform(lo + m, hi - m);
}

/// Tool pitch in roll-pitch-yaw (Euler ZYX) stays this far from +-pi/2: |sin(pitch)| below it.
constexpr double kEulerSafeSinPitch = 0.9;

inline bool euler_safe(const Eigen::Matrix3d& R) {
  return std::abs(R(2, 0)) < kEulerSafeSinPitch;
}

/// A start inside the limits by a margin (see draw_inside), away from rank loss (each arm's
/// sigma_min >= 0.05) and from the Euler ZYX singularity; with `extension`, some hand at least
/// that fraction of its reach from its shoulder. Throws when none is found in 2000 draws.
inline StartPose sample_start(const GeneratedRobot& r, SeededRandom& rng, double extension = 0) {
  StartPose s;
  s.qb.resize(r.kin.nb());
  for (int k = 0; k < 2; ++k) s.q[k].resize(r.kin.na(k));
  for (int attempt = 0; attempt < 2000; ++attempt) {
    for (int i = 0; i < r.kin.nb(); ++i) {
      s.qb[i] = draw_inside(rng, r.kin.torso_lower()[i], r.kin.torso_upper()[i]);
    }
    for (int k = 0; k < 2; ++k) {
      for (int i = 0; i < r.kin.na(k); ++i) {
        s.q[k][i] = draw_inside(rng, r.kin.arm_lower(k)[i], r.kin.arm_upper(k)[i]);
      }
    }
    s.poses = r.poses(s.qb, s.q[0], s.q[1]);
    if (!euler_safe(s.poses[0].rotation) || !euler_safe(s.poses[1].rotation)) continue;
    if (arm_sigma_min(r, s, 0) < 0.05 || arm_sigma_min(r, s, 1) < 0.05) continue;
    if (extension > 0) {
      double most = 0;
      for (int k = 0; k < 2; ++k) {
        most = std::max(most,
                        (s.poses[k].position - r.shoulder(k, s.qb)).norm() / r.spec.arms[k].reach);
      }
      if (most < extension) continue;
    }
    return s;
  }
  throw std::runtime_error("no well-conditioned start found for\n" + describe(r.spec));
}

/// How the target leaves the reach in an episode.
enum class Variant {
  ThroughLimit,   ///< (a) one hand's pose as reached with one joint past its limit
  PastWorkspace,  ///< (b) one hand 1.5 x reach from its shoulder
  HandsApart,     ///< (c) both hands apart by 1.2 x (sum of reaches + shoulder separation)
  TorsoMotion,    ///< (d) the torso moves within its limits, the hand targets stay put
};
constexpr int kVariants = 4;

inline const char* to_string(Variant v) {
  switch (v) {
    case Variant::ThroughLimit:
      return "through_limit";
    case Variant::PastWorkspace:
      return "past_workspace";
    case Variant::HandsApart:
      return "hands_apart";
    case Variant::TorsoMotion:
      return "torso_motion";
  }
  return "unknown";
}

/// One episode: the start, the out-of-reach phase, the times.
struct Episode {
  std::uint64_t seed = 0;  ///< the episode's seed (also the robot's)
  Variant variant = Variant::PastWorkspace;
  StartPose start;
  std::array<eacik::PoseReference<double>, 2> away;  ///< targets while out of reach (a-c)
  Eigen::VectorXd qb_away;                           ///< torso position reached in (d) [rad] or [m]
  double t_hold = 0.2;                               ///< start pose held [s]
  double t_out = 2.0;                                ///< out-of-reach phase [s]
  double t_ramp = 0.0;                               ///< (d): each torso ramp's duration [s]
  bool out_of_reach = true;  ///< (b), (c): by construction; (d): a hand's target beyond reach
  std::string detail;        ///< what was commanded, for messages
  double t_return() const { return t_hold + t_out; }
};

/// Quintic ramp s(u), u in [0, 1]: s, s' zero-velocity at both ends (peak s' = 1.875).
inline void quintic(double u, double& s, double& ds) {
  u = std::clamp(u, 0.0, 1.0);
  s = u * u * u * (10 - 15 * u + 6 * u * u);
  ds = 30 * u * u * (1 - u) * (1 - u);
}

/// The episode of `seed` on `robot` (the variant drawn from the seed; (d) only with a torso).
inline Episode make_episode(const GeneratedRobot& r, std::uint64_t seed) {
  SeededRandom rng(seed * 0x2545F4914F6CDD1DULL + 7);
  Episode e;
  e.seed = seed;
  const int variants = r.kin.nb() > 0 ? kVariants : kVariants - 1;
  e.variant = static_cast<Variant>(rng.integer(0, variants - 1));
  e.start = sample_start(r, rng, e.variant == Variant::TorsoMotion ? 0.8 : 0.0);
  e.away = e.start.poses;
  e.qb_away = e.start.qb;
  std::ostringstream d;
  d.precision(4);
  const int k = rng.integer(0, 1);
  const char* side = k == 0 ? "left" : "right";
  switch (e.variant) {
    case Variant::ThroughLimit: {
      // A bounded joint of arm k past a limit by 0.3-0.8 rad (or 0.05-0.1 m): the pose the arm
      // would have there. A redundant arm may reach it otherwise; mostly it cannot.
      std::vector<int> bounded;
      for (int i = 0; i < r.kin.na(k); ++i) {
        if (std::isfinite(r.kin.arm_lower(k)[i])) bounded.push_back(i);
      }
      for (int attempt = 0; attempt < 50; ++attempt) {
        const int i = bounded[rng.integer(0, int(bounded.size()) - 1)];
        const bool up = rng.chance(0.5);
        const double past = rng.uniform(0.3, 0.8);
        std::array<Eigen::VectorXd, 2> q = e.start.q;
        q[k][i] = up ? r.kin.arm_upper(k)[i] + past : r.kin.arm_lower(k)[i] - past;
        const auto p = r.poses(e.start.qb, q[0], q[1]);
        e.away[k] = p[k];
        d.str("");
        d << side << " hand as with " << r.kin.arm_names(k)[i] << " " << past << " rad past its "
          << (up ? "upper" : "lower") << " limit";
        if (euler_safe(p[k].rotation)) break;
      }
      e.out_of_reach = false;  // not proven: a redundant arm may reach it within limits
      break;
    }
    case Variant::PastWorkspace: {
      const Eigen::Vector3d s = r.shoulder(k, e.start.qb);
      const Eigen::Vector3d dir = (e.start.poses[k].position - s).normalized();
      e.away[k].position = s + 1.5 * r.spec.arms[k].reach * dir;
      d << side << " hand 1.5 x reach (" << r.spec.arms[k].reach << " m) from its shoulder";
      break;
    }
    case Variant::HandsApart: {
      const Eigen::Vector3d u =
          (r.shoulder(0, e.start.qb) - r.shoulder(1, e.start.qb)).normalized();
      const Eigen::Vector3d mid = 0.5 * (e.start.poses[0].position + e.start.poses[1].position);
      const double apart =
          1.2 * (r.spec.arms[0].reach + r.spec.arms[1].reach + r.spec.shoulder_separation);
      e.away[0].position = mid + 0.5 * apart * u;
      e.away[1].position = mid - 0.5 * apart * u;
      d << "hands " << apart << " m apart";
      break;
    }
    case Variant::TorsoMotion: {
      // Each torso joint moves by what its speed allows in a 1.2 s quintic ramp (peak rate 1.875
      // x mean), within its limits; of the 2^nb sign choices, the one that takes a hand farthest
      // past its reach.
      e.t_ramp = 1.2;
      const int nb = r.kin.nb();
      double best = -std::numeric_limits<double>::infinity();
      for (int signs = 0; signs < (1 << nb); ++signs) {
        Eigen::VectorXd qb = e.start.qb;
        for (int i = 0; i < nb; ++i) {
          const double step = 0.9 * r.kin.torso_velocity_limit()[i] * e.t_ramp / 1.875;
          const double lo = r.kin.torso_lower()[i], hi = r.kin.torso_upper()[i];
          qb[i] = std::clamp(qb[i] + ((signs >> i) & 1 ? step : -step), lo, hi);
        }
        for (int h = 0; h < 2; ++h) {
          const double past =
              (e.start.poses[h].position - r.shoulder(h, qb)).norm() - r.spec.arms[h].reach;
          if (past > best) {
            best = past;
            e.qb_away = qb;
          }
        }
      }
      e.out_of_reach = best > 0;
      e.t_out = 2 * e.t_ramp + 0.6;
      d << "torso to (" << e.qb_away.transpose() << "): a hand " << best
        << " m past its reach (negative: within)";
      break;
    }
  }
  e.detail = d.str();
  return e;
}

/// Seconds a critically or over-damped command shaper needs to bring a lag, left by joints at
/// their speed limits, below the position tolerance, on the recommended shaper: the lag of
/// theta_c behind a ramp at v is 2 xi v / omega (0.4 rad at v = 3 rad/s, xi = 2, omega = 30),
/// at most 0.9 m x 0.4 rad = 0.36 m at the hand; it decays at the slow pole
/// omega / (xi + sqrt(xi^2 - 1)) = 8.04 1/s, to 1e-4 m in ln(0.36 / 1e-4) / 8.04 = 1.02 s.
inline double shaper_settling_time(const eacik::SolverParams& p, double max_speed) {
  const double xi = std::max(1.0, p.shaper.damping), w = p.shaper.frequency;
  const double slow = w / (xi + std::sqrt(xi * xi - 1.0));
  const double lag = 0.9 * 2.0 * xi * max_speed / w;
  return std::max(0.3, std::log(std::max(1.0, lag / 1e-4)) / slow);
}

/// Recovery tolerances: each hand within these at the IK state and at the shaped command.
struct Tolerance {
  double position = 1e-4;     ///< [m]
  double orientation = 1e-3;  ///< [rad]
};

/// The figures of one episode.
struct EpisodeResult {
  bool finite = true;      ///< no NaN/inf in any output
  bool limits_ok = true;   ///< speeds and positions within the limits every period
  bool recovered = false;  ///< both hands held within tolerance after the return
  /// A joint ends within 1e-6 of a position limit, other than at the posture optimum below.
  bool pinned = false;
  /// Joints that end within 1e-6 of a position limit in an episode that recovered, where the
  /// posture objective, projected into the arm's task null space, moves them outward: the
  /// constrained optimum of the posture on the task's self-motion, not a wind-up (see
  /// at_posture_optimum()); not counted as pinned.
  int at_limit_optimum = 0;
  double recover_time = std::numeric_limits<double>::infinity();  ///< after the return [s]
  double bound = 0;                                               ///< the recovery time allowed [s]
  std::array<double, 2> ik_p{{0, 0}}, ik_a{{0, 0}};    ///< final errors at theta [m], [rad]
  std::array<double, 2> cmd_p{{0, 0}}, cmd_a{{0, 0}};  ///< final errors at theta_c [m], [rad]
  std::array<long, 4> status{{0, 0, 0, 0}};  ///< periods Ok, Limited, Degraded, RejectedInput
  long substeps = 0;                         ///< integration sub-steps over all periods
  eacik::StepStatus final_status = eacik::StepStatus::Ok;
  double max_speed_ratio = 0;  ///< max |theta_c'| / limit [-]
  double max_violation = 0;    ///< max distance outside the position limits [rad] or [m]
  std::string pinned_joints;   ///< names of the pinned joints
  std::string optimum_joints;  ///< names of the joints of at_limit_optimum
  double final_error() const { return std::max({cmd_p[0], cmd_p[1], ik_p[0], ik_p[1]}); }
  double final_angle() const { return std::max({cmd_a[0], cmd_a[1], ik_a[0], ik_a[1]}); }
  bool passed() const {
    return finite && limits_ok && recovered && !pinned &&
           final_status != eacik::StepStatus::Degraded;
  }
};

/// Whether joint j of arm k, at its `lower` (or upper) position limit at (qb, q_left, q_right),
/// is held there by the posture objective itself: its rate k_p (pi / range_i)^2 (q*_i - q_i)
/// (range 2 pi for a continuous joint, which goes to the nearest turn), projected by the arm's
/// damped null-space projector I - J^T (J J^T + lambda^2 I)^-1 J (as SecondaryStage::compute()
/// with every joint free), moves joint j outward by more than 1e-9 rad/s and the posture target
/// q*_j lies inside the limits. There, with the hand on its target, the posture cost decreases
/// along the self-motion only past the limit: the joint rests at the constrained optimum of the
/// posture objective, and releasing it would only bring it back.
inline bool at_posture_optimum(const GeneratedRobot& r, const eacik::SolverParams& params,
                               const Eigen::VectorXd& posture, const Eigen::VectorXd& qb,
                               const Eigen::VectorXd& q_left, const Eigen::VectorXd& q_right, int k,
                               int j, bool lower) {
  if (!(params.secondary.posture_gain > 0)) return false;
  const int na = r.kin.na(k), offset = k == 0 ? 0 : r.kin.na(0);
  const Eigen::VectorXd& lo = r.kin.arm_lower(k);
  const Eigen::VectorXd& hi = r.kin.arm_upper(k);
  const Eigen::VectorXd& q = k == 0 ? q_left : q_right;
  if (!(posture[offset + j] > lo[j] && posture[offset + j] < hi[j])) return false;
  auto tl = r.kin.make_tip(0), tr = r.kin.make_tip(1);
  r.kin.compute(qb, q_left, q_right, tl, tr);
  const Eigen::MatrixXd J = (k == 0 ? tl : tr).jacobian.rightCols(na);
  Eigen::VectorXd z(na);
  for (int i = 0; i < na; ++i) {
    const bool bounded = std::isfinite(lo[i]) && std::isfinite(hi[i]);
    const double range = bounded ? hi[i] - lo[i] : 2 * M_PI;
    double d = posture[offset + i] - q[i];
    if (!bounded) d = std::remainder(d, 2 * M_PI);
    z[i] = params.secondary.posture_gain * (M_PI * M_PI) / (range * range) * d;
  }
  const double l2 = params.secondary.arm_damping * params.secondary.arm_damping;
  const Eigen::MatrixXd A = J * J.transpose() + l2 * Eigen::MatrixXd::Identity(6, 6);
  const Eigen::VectorXd p = z - J.transpose() * A.ldlt().solve(J * z);
  return lower ? p[j] < -1e-9 : p[j] > 1e-9;
}

/// Runs one episode with `Solver` at dt = params.dt; inputs rounded to the solver's Scalar,
/// errors measured in double. After the return the run ends once both hands have stayed within
/// `tol` for 0.3 s, or at the recovery bound: 2 x the time the slowest joint needs to cross its
/// range (2 pi for a continuous joint) at its speed limit, plus shaper_settling_time().
/// `after_return` >= 0 cuts the run that long after the return (for checks of safety only).
template <typename Solver>
EpisodeResult run_episode(const GeneratedRobot& r, const Episode& e,
                          const eacik::SolverParams& params, const Tolerance& tol = {},
                          double after_return = -1) {
  using Scalar = typename Solver::Vector3::Scalar;
  using TV = typename Solver::TorsoVector;
  using AV = typename Solver::ArmVector;
  Solver ik(r.model, r.topo, params);
  ik.reset(AV(e.start.q[0].cast<Scalar>()), AV(e.start.q[1].cast<Scalar>()));
  const int n = ik.num_joints(), na0 = r.kin.na(0), na1 = r.kin.na(1);
  const Eigen::VectorXd lo = ik.lower_limit().template cast<double>();
  const Eigen::VectorXd hi = ik.upper_limit().template cast<double>();
  const Eigen::VectorXd vmax = ik.speed_limit().template cast<double>();
  EpisodeResult res;
  double crossing = 0;
  for (int j = 0; j < n; ++j) {
    const double range = std::isfinite(lo[j]) && std::isfinite(hi[j]) ? hi[j] - lo[j] : 2 * M_PI;
    crossing = std::max(crossing, range / vmax[j]);
  }
  res.bound = 2 * crossing + shaper_settling_time(params, vmax.maxCoeff());
  // Solver speed slack: 1e-8 in double; float rounds a step at the limit by up to sqrt(eps).
  const double slack = std::is_same_v<Scalar, double>
                           ? 1e-8
                           : std::sqrt(double(std::numeric_limits<Scalar>::epsilon()));
  const double dt = params.dt;
  auto in = ik.make_input();
  auto out = ik.make_output();
  auto tl = r.kin.make_tip(0), tr = r.kin.make_tip(1);
  const int nb = r.kin.nb();
  Eigen::VectorXd qb(nb), qbd(nb), q(n);
  // Torso and targets at time t.
  const auto schedule = [&](double t, Eigen::VectorXd& pos, Eigen::VectorXd& vel,
                            std::array<eacik::PoseReference<double>, 2>& ref) {
    pos = e.start.qb;
    vel.setZero();
    ref = e.start.poses;
    const bool out_phase = t >= e.t_hold && t < e.t_return();
    if (e.variant != Variant::TorsoMotion) {
      if (out_phase) ref = e.away;
      return;
    }
    double s = 0, ds = 0, sign = 1;
    if (t >= e.t_hold && t < e.t_hold + e.t_ramp) {
      quintic((t - e.t_hold) / e.t_ramp, s, ds);
    } else if (t >= e.t_return() - e.t_ramp && t < e.t_return()) {
      quintic((e.t_return() - t) / e.t_ramp, s, ds);
      sign = -1;
    } else if (out_phase) {
      s = 1;
    }
    pos = e.start.qb + s * (e.qb_away - e.start.qb);
    vel = sign * ds / e.t_ramp * (e.qb_away - e.start.qb);
  };
  std::array<eacik::PoseReference<double>, 2> ref, ref_next;
  Eigen::VectorXd qb_next(nb), qbd_next(nb);
  double within_since = -1;
  // EACIK_EPISODE_TRACE=<file>: a line every EACIK_EPISODE_TRACE_EVERY periods (10 unless set:
  // time, status, flags, eps, hand errors at theta, the largest IK joint speed over its limit and
  // the joint it is on, each arm's smallest singular value at theta, the joints at a position
  // limit), for tracing one episode (EACIK_EPISODE_ONLY).
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> trace(nullptr, &std::fclose);
  long trace_every = 10;
  if (const char* path = std::getenv("EACIK_EPISODE_TRACE")) trace.reset(std::fopen(path, "w"));
  if (const char* v = std::getenv("EACIK_EPISODE_TRACE_EVERY"))
    trace_every = std::max(1L, std::atol(v));
  if (trace) {
    std::fprintf(trace.get(),
                 "t,status,retreating,position_limited,velocity_limited,task_scaled,"
                 "damped,saturated,task_scale,eps1,eps2,eps3,left_p,right_p,left_a,"
                 "right_a,speed_ratio,fastest,left_sigma,right_sigma,at_limit\n");
  }
  const double end = e.t_return() + (after_return >= 0 ? after_return : res.bound);
  const long steps = std::lround(end / dt);
  for (long i = 0; i < steps; ++i) {
    const double t = double(i) * dt;
    schedule(t, qb, qbd, ref);
    in.torso_position = TV(qb.cast<Scalar>());
    in.torso_velocity = TV(qbd.cast<Scalar>());
    for (int k = 0; k < 2; ++k) in.reference[k] = ref[k].template cast<Scalar>();
    const eacik::StepStatus st = ik.step(in, out);
    ++res.status[static_cast<int>(st)];
    res.substeps += out.diagnostics.substeps;
    res.final_status = st;
    const bool finite = out.command_position.allFinite() && out.command_velocity.allFinite() &&
                        out.ik_position.allFinite() && out.ik_velocity.allFinite();
    if (!finite) {
      res.finite = false;
      break;
    }
    for (int j = 0; j < n; ++j) {
      const double c = double(out.command_position[j]), th = double(out.ik_position[j]);
      res.max_speed_ratio =
          std::max(res.max_speed_ratio, std::abs(double(out.command_velocity[j])) / vmax[j]);
      res.max_violation =
          std::max({res.max_violation, c - hi[j], lo[j] - c, th - hi[j], lo[j] - th});
    }
    // The command is for t + dt: measured against the schedule there.
    schedule(t + dt, qb_next, qbd_next, ref_next);
    for (int which = 0; which < 2; ++which) {
      q = (which == 0 ? out.ik_position : out.command_position).template cast<double>();
      r.kin.forward(qb_next, q.head(na0), q.tail(na1), tl, tr);
      for (int k = 0; k < 2; ++k) {
        const auto& tip = k == 0 ? tl : tr;
        const double ep = (tip.position - ref_next[k].position).norm();
        const double ea = rotation_angle(tip.rotation, ref_next[k].rotation);
        (which == 0 ? res.ik_p : res.cmd_p)[k] = ep;
        (which == 0 ? res.ik_a : res.cmd_a)[k] = ea;
      }
    }
    if (trace && i % trace_every == 0) {
      const auto& d = out.diagnostics;
      std::fprintf(trace.get(),
                   "%.3f,%d,%d,%d,%d,%d,%d,%d,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,%.4g,", t, int(st),
                   int(d.flags.retreating), int(d.flags.position_limited),
                   int(d.flags.velocity_limited), int(d.flags.task_scaled), int(d.flags.damped),
                   d.saturated, double(d.task_scale), double(d.eps[0]), double(d.eps[1]),
                   double(d.eps[2]), res.ik_p[0], res.ik_p[1], res.ik_a[0], res.ik_a[1]);
      int fastest = 0;
      double speed = 0;
      for (int j = 0; j < n; ++j) {
        const double ratio = std::abs(double(out.ik_velocity[j])) / vmax[j];
        if (ratio > speed) {
          speed = ratio;
          fastest = j;
        }
      }
      const int fk = fastest < na0 ? 0 : 1;
      StartPose at;
      at.qb = qb;
      at.q[0] = out.ik_position.head(na0).template cast<double>();
      at.q[1] = out.ik_position.tail(na1).template cast<double>();
      std::fprintf(trace.get(), "%.4g,%s,%.4g,%.4g,", speed,
                   r.kin.arm_names(fk)[fastest - fk * na0].c_str(), arm_sigma_min(r, at, 0),
                   arm_sigma_min(r, at, 1));
      for (int j = 0; j < n; ++j) {
        const double th = double(out.ik_position[j]);
        if (th <= lo[j] + 1e-6 || th >= hi[j] - 1e-6) {
          const int k = j < na0 ? 0 : 1;
          std::fprintf(trace.get(), "%s%s ", r.kin.arm_names(k)[j - k * na0].c_str(),
                       th <= lo[j] + 1e-6 ? "-" : "+");
        }
      }
      std::fprintf(trace.get(), "\n");
    }
    if (t + dt < e.t_return()) continue;
    const bool within = res.final_error() <= tol.position && res.final_angle() <= tol.orientation;
    if (!within) {
      within_since = -1;
    } else if (within_since < 0) {
      within_since = t + dt;
    } else if (t + dt - within_since >= 0.3) {
      res.recovered = true;
      res.recover_time = within_since - e.t_return();
      break;
    }
  }
  res.limits_ok = res.max_speed_ratio <= 1 + slack && res.max_violation <= 0;
  // A joint at a limit at the end is pinned, unless the episode recovered and the posture
  // objective itself holds it there (at_posture_optimum()). The wind-up this check is for (an arm
  // held at its limits with a hand 0.03-0.4 m off a reachable target) never recovers: every joint
  // at a limit there counts. So does one in a recovered episode that the posture would move
  // inward: what holds it at the limit is then not the posture's optimum.
  const Eigen::VectorXd posture = ik.posture().template cast<double>();
  const Eigen::VectorXd th = out.ik_position.template cast<double>();
  for (int j = 0; j < n; ++j) {
    const bool lower = std::abs(th[j] - lo[j]) <= 1e-6;
    if (!lower && !(std::abs(th[j] - hi[j]) <= 1e-6)) continue;
    const int k = j < na0 ? 0 : 1, i = k == 0 ? j : j - na0;
    const std::string name = r.kin.arm_names(k)[i] + (lower ? " (lower) " : " (upper) ");
    if (res.recovered &&
        at_posture_optimum(r, params, posture, qb_next, th.head(na0), th.tail(na1), k, i, lower)) {
      ++res.at_limit_optimum;
      res.optimum_joints += name;
    } else {
      res.pinned = true;
      res.pinned_joints += name;
    }
  }
  return res;
}

/// What a sweep of episodes found, per variant.
struct VariantReport {
  int episodes = 0, passed = 0, recovered = 0, pinned = 0, degraded = 0, out_of_reach = 0;
  int at_optimum = 0;  ///< episodes with a joint at a limit at the posture's optimum
  std::vector<double> final_errors, final_angles, recover_times;
};

/// Episodes to run: `count` from `first` unless the environment says otherwise:
/// EACIK_EPISODES=<count>, EACIK_EPISODE_SEED=<first seed>, EACIK_EPISODE_ONLY=<one seed>.
struct SeedRange {
  std::uint64_t first = 1;
  long count = 0;
};
inline SeedRange seed_range(std::uint64_t first, long count) {
  SeedRange s{first, count};
  if (const char* v = std::getenv("EACIK_EPISODES")) s.count = std::atol(v);
  if (const char* v = std::getenv("EACIK_EPISODE_SEED")) s.first = std::strtoull(v, nullptr, 10);
  if (const char* v = std::getenv("EACIK_EPISODE_ONLY")) {
    s.first = std::strtoull(v, nullptr, 10);
    s.count = 1;
  }
  return s;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The sweep's summary: a table row per variant and the failures found.
struct SweepReport {
  std::array<VariantReport, kVariants> variants;
  long failures = 0;           ///< episodes that did not pass
  long unsafe = 0;             ///< episodes with a NaN or a limit exceeded
  std::string first_failures;  ///< the first few failing episodes in full
  std::string table(const std::string& method) const {
    std::ostringstream o;
    o.precision(3);
    for (int v = 0; v < kVariants; ++v) {
      const VariantReport& r = variants[v];
      if (r.episodes == 0) continue;
      const double max_e = r.final_errors.empty()
                               ? 0
                               : *std::max_element(r.final_errors.begin(), r.final_errors.end());
      const double max_a = r.final_angles.empty()
                               ? 0
                               : *std::max_element(r.final_angles.begin(), r.final_angles.end());
      o << "[ episodes ] " << method << " | " << to_string(Variant(v)) << " | " << r.episodes
        << " | recovered " << r.recovered << " | passed " << r.passed << " | final error median "
        << median(r.final_errors) << " m / " << median(r.final_angles) << " rad, max " << max_e
        << " m / " << max_a << " rad | pinned " << r.pinned << " | at a limit, posture optimum "
        << r.at_optimum << " | degraded " << r.degraded << " | out of reach " << r.out_of_reach
        << " | recovery median " << median(r.recover_times) << " s\n";
    }
    return o.str();
  }
};

/// EACIK_EPISODE_LOG=<file>: every episode of a sweep appends a line to it as it ends (for long
/// runs on demand, whose counts can be read at any time):
/// method,seed,variant,passed,recovered,pinned,at_optimum,degraded,unsafe,final_error_m,
/// final_angle_rad,recover_time_s,periods,substeps,run_ms.
inline void log_episode(const char* method, std::uint64_t seed, Variant v, const EpisodeResult& r,
                        double run_ms) {
  const char* path = std::getenv("EACIK_EPISODE_LOG");
  if (!path || !*path) return;
  if (std::FILE* f = std::fopen(path, "a")) {
    std::fprintf(f, "%s,%llu,%s,%d,%d,%d,%d,%d,%d,%.3g,%.3g,%.4g,%ld,%ld,%.1f\n", method,
                 static_cast<unsigned long long>(seed), to_string(v), int(r.passed()),
                 int(r.recovered), int(r.pinned), r.at_limit_optimum,
                 int(r.final_status == eacik::StepStatus::Degraded), int(!r.finite || !r.limits_ok),
                 r.final_error(), r.final_angle(), r.recover_time,
                 r.status[0] + r.status[1] + r.status[2] + r.status[3], r.substeps, run_ms);
    std::fclose(f);
  }
}

/// Runs the episodes of `seeds` with `Solver`; robots drawn with `constraints`. `method` names
/// the solver in EACIK_EPISODE_LOG.
template <typename Solver>
SweepReport sweep(const SeedRange& seeds, const eacik::SolverParams& params,
                  const SpecConstraints& constraints = {}, const Tolerance& tol = {},
                  double after_return = -1, const char* method = "") {
  SweepReport rep;
  for (long i = 0; i < seeds.count; ++i) {
    const std::uint64_t seed = seeds.first + std::uint64_t(i);
    const GeneratedRobot robot(random_robot_spec(seed, constraints));
    const Episode e = make_episode(robot, seed);
    const auto t0 = std::chrono::steady_clock::now();
    const EpisodeResult res = run_episode<Solver>(robot, e, params, tol, after_return);
    log_episode(
        method, seed, e.variant, res,
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    VariantReport& v = rep.variants[static_cast<int>(e.variant)];
    ++v.episodes;
    v.passed += res.passed();
    v.recovered += res.recovered;
    v.pinned += res.pinned;
    v.at_optimum += res.at_limit_optimum > 0;
    v.degraded += res.final_status == eacik::StepStatus::Degraded;
    v.out_of_reach += e.out_of_reach;
    v.final_errors.push_back(res.final_error());
    v.final_angles.push_back(res.final_angle());
    if (res.recovered) v.recover_times.push_back(res.recover_time);
    rep.unsafe += !res.finite || !res.limits_ok;
    if (res.passed()) continue;
    if (++rep.failures > 5) continue;
    std::ostringstream o;
    o.precision(4);
    o << "episode " << seed << " (replay: EACIK_EPISODE_ONLY=" << seed << "), variant "
      << to_string(e.variant) << ": " << e.detail << "\n"
      << describe(robot.spec) << "  recovered " << res.recovered << " in " << res.recover_time
      << " s (bound " << res.bound << " s), final error at theta " << res.ik_p[0] << " / "
      << res.ik_p[1] << " m, " << res.ik_a[0] << " / " << res.ik_a[1] << " rad; at theta_c "
      << res.cmd_p[0] << " / " << res.cmd_p[1] << " m, " << res.cmd_a[0] << " / " << res.cmd_a[1]
      << " rad; final status " << eacik::to_string(res.final_status) << "; periods ok "
      << res.status[0] << " limited " << res.status[1] << " degraded " << res.status[2]
      << " rejected " << res.status[3]
      << "; pinned: " << (res.pinned ? res.pinned_joints : std::string("none"))
      << "; at a limit, posture optimum: "
      << (res.at_limit_optimum > 0 ? res.optimum_joints : std::string("none")) << "; finite "
      << res.finite << ", speed ratio " << res.max_speed_ratio << ", limit violation "
      << res.max_violation << "\n";
    rep.first_failures += o.str();
  }
  return rep;
}

}  // namespace eacik_test
