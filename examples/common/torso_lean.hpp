// Targets that only a torso motion makes reachable, and a run of a solver through them: the hands
// go from a start to such targets (a quintic ramp, then a hold), out of reach of every joint for
// a while, and back. Shared by examples/torso_lean and tests/test_upper_body.cpp; header-only,
// not part of the library.
#pragma once

#include <eacik/eacik.hpp>
#include <eacik/upper_body.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace lean {

using Pose = eacik::PoseReference<double>;

/// An upper bound on arm k's reach from its first joint's origin [m]: the lengths of every joint
/// placement on the way to the tool, a prismatic joint's travel included.
inline double reach_bound(const eacik::Model& model, const eacik::DualArmTopology& topo, int k) {
  const int first = topo.arms[k].front();
  const eacik::Link& tool = model.links()[model.find_link(topo.tip_links[k])];
  double reach = tool.placement.translation.norm();
  const auto travel = [&](const eacik::Joint& j) {
    return j.type == eacik::JointType::Prismatic ? std::max(std::abs(j.lower), std::abs(j.upper))
                                                 : 0.0;
  };
  for (int j = tool.joint; j >= 0 && j != first; j = model.joints()[j].parent) {
    reach += model.joints()[j].placement.translation.norm() + travel(model.joints()[j]);
  }
  return reach + travel(model.joints()[first]);
}

/// Arm k's first joint's origin in the base frame at torso position qb [m].
inline Eigen::Vector3d shoulder(const eacik::Model& model, const eacik::DualArmTopology& topo,
                                int k, const Eigen::VectorXd& qb) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_joints());
  for (int i = 0; i < topo.nb(); ++i) q[topo.torso[i]] = qb[i];
  return model.link_pose(model.joints()[topo.arms[k].front()].child_link, q).translation;
}

/// Both tools' poses at the stacked configuration q = [torso; left; right].
inline std::array<Pose, 2> poses(const eacik::DynamicKinematics& kin, const Eigen::VectorXd& q) {
  const int nb = kin.nb(), n0 = kin.na(0), n1 = kin.na(1);
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  kin.forward(q.head(nb), q.segment(nb, n0), q.tail(n1), tl, tr);
  std::array<Pose, 2> out;
  out[0].position = tl.position;
  out[0].rotation = tl.rotation;
  out[1].position = tr.position;
  out[1].rotation = tr.rotation;
  return out;
}

/// How far hand k's target lies beyond its reach from the start's torso [m] (> 0: the arm alone
/// cannot reach it, whatever its joints do).
inline double beyond_reach(const eacik::Model& model, const eacik::DualArmTopology& topo, int k,
                           const Eigen::VectorXd& start_torso, const Pose& target) {
  return (target.position - shoulder(model, topo, k, start_torso)).norm() -
         reach_bound(model, topo, k);
}

/// One phase: the references go from `from` to `to` along a quintic ramp of `ramp` s (0: at
/// once), then hold, `duration` s in all.
struct Phase {
  std::string name;
  std::array<Pose, 2> from, to;
  double ramp = 0;      ///< [s]
  double duration = 0;  ///< [s]
};

/// What a solver did in one phase. Errors are the IK state's (the diagnostics' E1, E2 at each
/// period's start), the limits' figures over the IK state and the commands.
struct PhaseResult {
  std::string name;
  std::array<double, 2> final_p{{0, 0}}, final_a{{0, 0}};  ///< at the phase's end [m], [rad]
  double max_p = 0;               ///< largest position error over both hands [m]
  double recover_s = -1;          ///< first time from which both hands stay within tolerance
  int limited = 0, degraded = 0;  ///< periods with those statuses
  double max_violation = 0;       ///< largest excursion of a position past its limit
  double max_speed_ratio = 0;     ///< largest |IK step| / (v_max dt) [-]
  bool finite = true;             ///< every output finite
  eacik::StepStatus final_status = eacik::StepStatus::Ok;  ///< of the phase's last period
  std::vector<double> final_q;                             ///< the IK state at the phase's end
};

/// The tolerances a hand is "on target" within [m], [rad].
constexpr double kPositionTolerance = 1e-4, kOrientationTolerance = 1e-3;

/// Runs the phases on a solver. `set_input(in)` writes what the method needs beyond the
/// references (the given torso of DualArmIk); `ik_state(out)` and the limits are the solver's.
template <typename Solver, typename SetInput>
std::vector<PhaseResult> run(Solver& ik, const std::vector<Phase>& phases, double dt,
                             SetInput&& set_input) {
  auto in = ik.make_input();
  auto out = ik.make_output();
  const auto lo = ik.lower_limit(), hi = ik.upper_limit(), vmax = ik.speed_limit();
  Eigen::VectorXd last = ik.position();
  std::vector<PhaseResult> results;
  for (const Phase& ph : phases) {
    PhaseResult r;
    r.name = ph.name;
    const int periods = int(std::lround(ph.duration / dt));
    for (int i = 0; i < periods; ++i) {
      const double t = i * dt;
      double s = 1, ds = 0;
      if (ph.ramp > 0 && t < ph.ramp) {
        const double u = t / ph.ramp;
        s = u * u * u * (10 - 15 * u + 6 * u * u);
        ds = 30 * u * u * (1 - u) * (1 - u) / ph.ramp;
      }
      for (int k = 0; k < 2; ++k) {
        const Pose &a = ph.from[k], &b = ph.to[k];
        Pose& ref = in.reference[k];
        ref.position = a.position + s * (b.position - a.position);
        ref.linear_velocity = ds * (b.position - a.position);
        const Eigen::AngleAxisd d(a.rotation.transpose() * b.rotation);
        ref.rotation = a.rotation * Eigen::AngleAxisd(s * d.angle(), d.axis()).toRotationMatrix();
        ref.angular_velocity = ds * d.angle() * (a.rotation * d.axis());
      }
      set_input(in);
      const eacik::StepStatus status = ik.step(in, out);
      const auto& d = out.diagnostics;
      std::array<double, 2> ep{{d.e1.template head<3>().norm(), d.e2.template head<3>().norm()}};
      std::array<double, 2> ea{{d.e1.template tail<3>().norm(), d.e2.template tail<3>().norm()}};
      r.max_p = std::max({r.max_p, ep[0], ep[1]});
      const bool on = std::max(ep[0], ep[1]) <= kPositionTolerance &&
                      std::max(ea[0], ea[1]) <= kOrientationTolerance;
      if (!on) {
        r.recover_s = -1;
      } else if (r.recover_s < 0) {
        r.recover_s = t;
      }
      r.final_p = ep;
      r.final_a = ea;
      r.final_status = status;
      r.limited += status == eacik::StepStatus::Limited ? 1 : 0;
      r.degraded += status == eacik::StepStatus::Degraded ? 1 : 0;
      r.finite = r.finite && out.command_position.allFinite() && out.ik_position.allFinite() &&
                 out.command_velocity.allFinite();
      const Eigen::VectorXd q = out.ik_position.template cast<double>();
      const Eigen::VectorXd qc = out.command_position.template cast<double>();
      for (Eigen::Index j = 0; j < q.size(); ++j) {
        r.max_violation =
            std::max({r.max_violation, q[j] - hi[j], lo[j] - q[j], qc[j] - hi[j], lo[j] - qc[j]});
        if (std::isfinite(double(vmax[j]))) {
          r.max_speed_ratio =
              std::max(r.max_speed_ratio, std::abs(q[j] - last[j]) / (vmax[j] * dt));
        }
      }
      last = q;
    }
    // The diagnostics are taken at each period's start: the final figures are those of the state
    // the last period began from, which is what a phase of holds has converged to.
    r.final_q.assign(last.data(), last.data() + last.size());
    results.push_back(r);
  }
  return results;
}

}  // namespace lean
