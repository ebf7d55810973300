// The kinematics pass of one evaluation along the Section 4 path, shared by the kinematics and
// the KDL benchmarks: the torso follows paper::torso() and the arms the joint trajectory of EAC-IK
// (paper parameters) on that path, precomputed once.
#pragma once

#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

#include "bench_common.hpp"

namespace eacik_bench {

/// Joint positions of one period of the precomputed path.
struct JointSample {
  eacik::PaperKinematics::TorsoVector qb;  ///< torso joints [rad]
  eacik::PaperKinematics::ArmVector q1;    ///< left arm joints [rad]
  eacik::PaperKinematics::ArmVector q2;    ///< right arm joints [rad]
};

/// The joint path of EAC-IK (paper parameters) on the Section 4 path, kPathSteps samples.
inline const std::vector<JointSample>& paper_joint_path() {
  static const std::vector<JointSample> path = [] {
    const Scenario& s = paper_scenario();
    PathRunner<eacik::PaperEacIk> run(s, eacik::SolverParams::paper());
    std::vector<JointSample> out(s.path.size());
    for (std::size_t i = 0; i < s.path.size(); ++i) {
      out[i].qb = s.path[i].torso_position;
      out[i].q1 = run.solver().position().head<8>();
      out[i].q2 = run.solver().position().tail<8>();
      run.step();
      run.advance();
    }
    return out;
  }();
  return path;
}

/// One kinematics pass (FK and both 6x11 Jacobians) per call, along paper_joint_path().
class KinematicsAlongPath {
 public:
  KinematicsAlongPath()
      : path_(paper_joint_path()),
        kin_(paper_scenario().model, paper_scenario().topo),
        l_(kin_.make_tip(0)),
        r_(kin_.make_tip(1)) {}
  void operator()() {
    const JointSample& q = path_[i_];
    kin_.compute(q.qb, q.q1, q.q2, l_, r_);
    benchmark::DoNotOptimize(l_.jacobian.data());
    benchmark::DoNotOptimize(r_.jacobian.data());
    benchmark::ClobberMemory();
    if (++i_ == path_.size()) i_ = 0;
  }
  /// The kinematics model (joint names).
  const eacik::PaperKinematics& kinematics() const { return kin_; }

 private:
  const std::vector<JointSample>& path_;
  const eacik::PaperKinematics kin_;
  eacik::PaperKinematics::Tip l_, r_;
  std::size_t i_ = 0;
};

}  // namespace eacik_bench
