// Both hands holding one rigid object: the hands' references follow the object's pose through
// constant grasps, and the figures are the object's strain (the hands' relative pose against the
// grasps' one) and each hand's absolute error, per phase of a run. Shared by
// examples/held_object and the priority tests; header-only, not part of the library.
#pragma once

#include <eacik/eacik.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace held {

/// The object's pose and twist and the torso's motion at one instant (base frame).
struct Motion {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< object origin [m]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< of the origin [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< [rad/s]
  Eigen::VectorXd torso_position, torso_velocity;              ///< [rad] or [m], per second
};

/// Where each hand holds the object: hand k's pose in the object frame.
struct Grasp {
  std::array<Eigen::Vector3d, 2> position;  ///< [m]
  std::array<Eigen::Matrix3d, 2> rotation;
};

/// Hand k's reference when the object is at m.
inline eacik::PoseReference<double> hand_reference(const Motion& m, const Grasp& g, int k) {
  eacik::PoseReference<double> r;
  const Eigen::Vector3d arm = m.rotation * g.position[k];
  r.position = m.position + arm;
  r.rotation = m.rotation * g.rotation[k];
  r.linear_velocity = m.linear_velocity + m.angular_velocity.cross(arm);
  r.angular_velocity = m.angular_velocity;
  return r;
}

/// Rotation angle between two rotations [rad] (accurate near 0).
inline double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d r = a.transpose() * b;
  const double c = std::clamp(0.5 * (r.trace() - 1.0), -1.0, 1.0);
  const double s =
      0.5 * Eigen::Vector3d(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)).norm();
  return std::atan2(s, c);
}

/// The object's strain for hand poses (p, R) against their references (pr, Rr): the right
/// hand's pose in the left hand's frame against the same in the references [m], [rad].
inline std::array<double, 2> strain(const std::array<eacik::PoseReference<double>, 2>& ref,
                                    const std::array<Eigen::Vector3d, 2>& p,
                                    const std::array<Eigen::Matrix3d, 2>& R) {
  const Eigen::Vector3d rel = R[0].transpose() * (p[1] - p[0]);
  const Eigen::Vector3d rel_ref = ref[0].rotation.transpose() * (ref[1].position - ref[0].position);
  return {(rel - rel_ref).norm(),
          angle_between(R[0].transpose() * R[1], ref[0].rotation.transpose() * ref[1].rotation)};
}

/// A named interval of a run [s].
struct Phase {
  std::string name;
  double begin = 0, end = 0;
};

/// The figures of one phase (errors at the IK state theta and at the shaped command theta_c).
struct PhaseFigures {
  std::string name;
  long periods = 0;
  std::array<double, 2> strain_max{{0, 0}};          ///< relative pose at theta [m], [rad]
  std::array<double, 2> strain_mean{{0, 0}};         ///< relative pose at theta [m], [rad]
  std::array<double, 2> command_strain_max{{0, 0}};  ///< relative pose at theta_c [m], [rad]
  std::array<double, 2> position_max{{0, 0}};        ///< each hand's position at theta [m]
  std::array<double, 2> position_mean{{0, 0}};       ///< each hand's position at theta [m]
  std::array<double, 2> angle_max{{0, 0}};           ///< each hand's orientation at theta [rad]
  long limited = 0, degraded = 0;                    ///< periods Limited, Degraded
  /// From the phase's start, until both hands and the strain stay within 1e-4 m and 1e-3 rad
  /// for 0.3 s (inf: not within the phase) [s].
  double recover = std::numeric_limits<double>::infinity();
};

/// One run: the motion, its phases, and whether every output stayed finite and inside limits.
struct RunFigures {
  std::vector<PhaseFigures> phases;
  bool finite = true;
  double max_violation = 0;    ///< furthest outside a position limit [rad] or [m]
  double max_speed_ratio = 0;  ///< max |theta_c'| / speed limit [-]
  /// Strain at theta per period [m], [rad] (with `keep_series`).
  std::vector<std::array<double, 2>> series;
  long retreat_periods = 0;  ///< periods of a retreat out of a limit trap (flags.retreating)
  std::array<double, 2> retreat_strain{{0, 0}};  ///< largest strain in them [m], [rad]
  /// Largest strain in a period just before a retreat started [m], [rad].
  std::array<double, 2> retreat_entry_strain{{0, 0}};
};

/// Runs Solver ik from its reset state along `schedule` for `duration` s; phases must cover it
/// in order. Errors measured at t + dt, where the command applies.
template <typename Solver>
RunFigures run(Solver& ik, const Grasp& grasp, const std::function<void(double, Motion&)>& schedule,
               const std::vector<Phase>& phases, double duration, bool keep_series = false) {
  using TV = typename Solver::TorsoVector;
  using AV = typename Solver::ArmVector;
  const auto& kin = ik.kinematics();
  const double dt = ik.params().dt;
  const int na0 = kin.na(0), na1 = kin.na(1), n = ik.num_joints();
  auto in = ik.make_input();
  auto out = ik.make_output();
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  RunFigures run;
  for (const Phase& p : phases) run.phases.push_back(PhaseFigures{p.name});
  std::vector<double> within_since(phases.size(), -1);
  Motion m, next;
  bool was_retreating = false;
  std::array<double, 2> last_strain{{0, 0}};
  const long steps = std::lround(duration / dt);
  for (long i = 0; i < steps; ++i) {
    const double t = double(i) * dt;
    schedule(t, m);
    schedule(t + dt, next);
    in.torso_position = TV(m.torso_position);
    in.torso_velocity = TV(m.torso_velocity);
    for (int k = 0; k < 2; ++k) in.reference[k] = hand_reference(m, grasp, k);
    const eacik::StepStatus st = ik.step(in, out);
    if (!out.command_position.allFinite() || !out.ik_position.allFinite()) {
      run.finite = false;
      break;
    }
    for (int j = 0; j < n; ++j) {
      const double c = out.command_position[j];
      run.max_violation = std::max(
          {run.max_violation, c - ik.upper_limit()[j], ik.lower_limit()[j] - c,
           out.ik_position[j] - ik.upper_limit()[j], ik.lower_limit()[j] - out.ik_position[j]});
      run.max_speed_ratio =
          std::max(run.max_speed_ratio, std::abs(out.command_velocity[j]) / ik.speed_limit()[j]);
    }
    std::size_t ph = 0;
    while (ph + 1 < phases.size() && t >= phases[ph].end) ++ph;
    PhaseFigures& f = run.phases[ph];
    const std::array<eacik::PoseReference<double>, 2> ref{
        {hand_reference(next, grasp, 0), hand_reference(next, grasp, 1)}};
    std::array<std::array<double, 2>, 2> strains;
    double worst_p = 0, worst_a = 0;
    for (int which = 0; which < 2; ++which) {
      const auto& q = which == 0 ? out.ik_position : out.command_position;
      kin.forward(TV(next.torso_position), AV(q.head(na0)), AV(q.tail(na1)), tl, tr);
      const std::array<Eigen::Vector3d, 2> p{{tl.position, tr.position}};
      const std::array<Eigen::Matrix3d, 2> R{{tl.rotation, tr.rotation}};
      strains[which] = strain(ref, p, R);
      if (which == 1) continue;
      for (int k = 0; k < 2; ++k) {
        const double ep = (p[k] - ref[k].position).norm();
        const double ea = angle_between(R[k], ref[k].rotation);
        f.position_max[k] = std::max(f.position_max[k], ep);
        f.position_mean[k] += ep;
        f.angle_max[k] = std::max(f.angle_max[k], ea);
        worst_p = std::max(worst_p, ep);
        worst_a = std::max(worst_a, ea);
      }
    }
    for (int c = 0; c < 2; ++c) {
      f.strain_max[c] = std::max(f.strain_max[c], strains[0][c]);
      f.strain_mean[c] += strains[0][c];
      f.command_strain_max[c] = std::max(f.command_strain_max[c], strains[1][c]);
    }
    if (keep_series) run.series.push_back(strains[0]);
    if (out.diagnostics.flags.retreating) {
      ++run.retreat_periods;
      for (int c = 0; c < 2; ++c) {
        run.retreat_strain[c] = std::max(run.retreat_strain[c], strains[0][c]);
        if (!was_retreating) {
          run.retreat_entry_strain[c] = std::max(run.retreat_entry_strain[c], last_strain[c]);
        }
      }
    }
    was_retreating = out.diagnostics.flags.retreating;
    last_strain = strains[0];
    ++f.periods;
    f.limited += st == eacik::StepStatus::Limited;
    f.degraded += st == eacik::StepStatus::Degraded;
    const bool within =
        std::max(worst_p, strains[0][0]) <= 1e-4 && std::max(worst_a, strains[0][1]) <= 1e-3;
    if (!within) {
      within_since[ph] = -1;
    } else if (within_since[ph] < 0) {
      within_since[ph] = t + dt;
    } else if (!std::isfinite(f.recover) && t + dt - within_since[ph] >= 0.3) {
      f.recover = within_since[ph] - phases[ph].begin;
    }
  }
  for (PhaseFigures& f : run.phases) {
    if (f.periods == 0) continue;
    for (int c = 0; c < 2; ++c) {
      f.strain_mean[c] /= double(f.periods);
      f.position_mean[c] /= double(f.periods);
    }
  }
  return run;
}

/// Quintic ramp s(u), u in [0, 1], with its derivative: at rest at both ends (peak s' = 1.875).
inline void quintic(double u, double& s, double& ds) {
  u = std::clamp(u, 0.0, 1.0);
  s = u * u * u * (10 - 15 * u + 6 * u * u);
  ds = 30 * u * u * (1 - u) * (1 - u);
}

/// An excursion and back: 0 before `begin`, a quintic ramp to 1 over `ramp` s, held, a ramp back
/// to 0 ending at `end`; s and ds/dt [1/s].
inline void excursion(double t, double begin, double ramp, double end, double& s, double& ds) {
  s = 0;
  ds = 0;
  if (t < begin || t >= end) return;
  double u = 0;
  if (t < begin + ramp) {
    quintic((t - begin) / ramp, s, u);
    ds = u / ramp;
  } else if (t >= end - ramp) {
    quintic((end - t) / ramp, s, u);
    ds = -u / ramp;
  } else {
    s = 1;
  }
}

}  // namespace held
