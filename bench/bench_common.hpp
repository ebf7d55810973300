// Shared set-up of the benchmarks: the paper's robot on the Section 4 path, generated chains for
// the scaling runs, and a driver that steps a solver along a precomputed path.
#pragma once

#include <eacik/eacik.hpp>
#include <eacik/paper.hpp>

#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace eacik_bench {

constexpr double kDt = 1e-3;            ///< control period [s]
constexpr double kPathDuration = 40.0;  ///< the Section 4 path, wrapped [s]
constexpr int kPathSteps = 40000;       ///< kPathDuration / kDt

/// One period of a path: torso motion and both tool references.
struct PathSample {
  Eigen::Vector3d torso_position;
  Eigen::Vector3d torso_velocity;
  std::array<eacik::PoseReference<double>, 2> reference;
};

/// A robot and the path it follows.
struct Scenario {
  eacik::Model model;
  eacik::DualArmTopology topo;
  std::vector<PathSample> path;  ///< kPathSteps samples, t = i * kDt
  Eigen::VectorXd start;         ///< initial guess of the static solve (both arms)
  Eigen::VectorXd posture;       ///< posture target (both arms)
};

/// The 22-DOF model along the Section 4 path; start = paper::comfort_posture().
const Scenario& paper_scenario();

/// The paper's parameters with explicit Euler: the paper's law with one evaluation per period
/// instead of PECE's two. Not the paper's options; it separates an evaluation from the integrator.
inline eacik::SolverParams paper_euler_params() {
  eacik::SolverParams p = eacik::SolverParams::paper();
  p.integration.scheme = eacik::Integrator::Euler;
  return p;
}

/// The fair ZNN against the paper's law on Euler: the two arms' 6-row blocks solved apart,
/// explicit Euler with the matched decay, the paper's other settings (limits among them).
inline eacik::SolverParams znn_fair_params() {
  eacik::SolverParams p = paper_euler_params();
  p.znn.block_diagonal = true;
  p.integration.matched_decay = true;
  return p;
}

/// The fair ZNN with the recommended posture regulation (secondary.posture_gain), the one to
/// set against the recommended EAC-IK step. Its own task rows carry the reference feedforward
/// a_k, so secondary.feedforward stays off: it would add a second per-arm solve of the same
/// motion.
inline eacik::SolverParams znn_fair_posture_params() {
  eacik::SolverParams p = znn_fair_params();
  p.secondary.posture_gain = eacik::SolverParams::recommended().secondary.posture_gain;
  return p;
}

/// A generated robot: 3-joint torso (z, y, x), two serial arms of `na` joints with alternating
/// axes (z, x, y, ...) and 0.1-0.15 m links, following the tool poses of a joint trajectory that
/// swings each joint by 0.1 rad (period 4 s) around a bent start posture, with the Section 4
/// torso motion: trackable exactly at every arm length.
const Scenario& chain_scenario(int na);

/// The URDF text of chain_scenario(na).
std::string chain_urdf(int na);

/// Steps `ik` along the scenario path from a static solve at t = 0; call step() per iteration.
template <typename Solver>
class PathRunner {
 public:
  PathRunner(const Scenario& s, const eacik::SolverParams& params)
      : scenario_(s), ik_(s.model, s.topo, params) {
    const int na1 = ik_.kinematics().na(0), na2 = ik_.kinematics().na(1);
    ik_.set_posture(typename Solver::JointVector(s.posture));
    q1_ = s.start.head(na1);
    q2_ = s.start.tail(na2);
    const PathSample& p0 = s.path.front();
    const auto res = ik_.solve_static(typename Solver::TorsoVector(p0.torso_position),
                                      p0.reference[0], p0.reference[1], q1_, q2_);
    if (!res.converged) throw std::runtime_error("bench: static solve failed: " + res.message);
    ik_.reset(q1_, q2_);
    in_ = ik_.make_input();
    out_ = ik_.make_output();
    load(0);
  }

  /// One control period; returns true when the path wrapped (the solver was then reset to the
  /// static solution: call outside the timed region if possible).
  eacik::StepStatus step() { return ik_.step(in_, out_); }
  /// Moves on to the next sample; returns true at the wrap of the path (solver reset needed).
  bool advance() {
    if (++index_ == scenario_.path.size()) {
      index_ = 0;
      load(0);
      return true;
    }
    load(index_);
    return false;
  }
  void restart() { ik_.reset(q1_, q2_); }

  Solver& solver() { return ik_; }
  const typename Solver::Output& output() const { return out_; }

 private:
  void load(std::size_t i) {
    const PathSample& p = scenario_.path[i];
    in_.torso_position = p.torso_position;
    in_.torso_velocity = p.torso_velocity;
    in_.reference = p.reference;
  }

  const Scenario& scenario_;
  Solver ik_;
  typename Solver::ArmVector q1_, q2_;
  typename Solver::Input in_;
  typename Solver::Output out_;
  std::size_t index_ = 0;
};

}  // namespace eacik_bench
