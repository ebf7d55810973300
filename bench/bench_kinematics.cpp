// Cost of forward kinematics and both Jacobians on the 22-DOF model along the Section 4 path: the
// torso follows paper::torso() and the arms the joint trajectory of EAC-IK (paper parameters) on
// that path, precomputed, so the work is the kinematics pass that one EAC-IK evaluation needs.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_common.hpp"
#include "bench_paired.hpp"

namespace {

struct JointSample {
  eacik::PaperKinematics::TorsoVector qb;
  eacik::PaperKinematics::ArmVector q1, q2;
};

const std::vector<JointSample>& paper_joint_path() {
  static const std::vector<JointSample> path = [] {
    const eacik_bench::Scenario& s = eacik_bench::paper_scenario();
    eacik_bench::PathRunner<eacik::PaperEacIk> run(s, eacik::SolverParams::paper());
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

// One kinematics pass per call, along the precomputed joint path.
class KinematicsAlongPath {
 public:
  KinematicsAlongPath()
      : path_(paper_joint_path()),
        kin_(eacik_bench::paper_scenario().model, eacik_bench::paper_scenario().topo),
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

 private:
  const std::vector<JointSample>& path_;
  const eacik::PaperKinematics kin_;
  eacik::PaperKinematics::Tip l_, r_;
  std::size_t i_ = 0;
};

void BM_Kinematics_paper22(benchmark::State& state) {
  KinematicsAlongPath kinematics;
  for (auto _ : state) kinematics();
}
BENCHMARK(BM_Kinematics_paper22)->Name("BM_Kinematics/paper22");

// EAC-IK against the kinematics pass, timed in alternation: ratio = EAC / kin.
void paired_kinematics(benchmark::State& state, const eacik::SolverParams& params) {
  KinematicsAlongPath kinematics;
  eacik_bench::PathRunner<eacik::PaperEacIk> eac(eacik_bench::paper_scenario(), params);
  eacik_bench::paired(state, kinematics, [&] { eacik_bench::step_once(eac); });
}
void BM_Paired_kinematics(benchmark::State& s) {
  paired_kinematics(s, eacik::SolverParams::paper());
}
void BM_Paired_kinematics_euler(benchmark::State& s) {
  paired_kinematics(s, eacik_bench::paper_euler_params());  // the paper's law, one evaluation
}
BENCHMARK(BM_Paired_kinematics)->Name("BM_Paired/eac_paper_over_kinematics")->Iterations(4000);
BENCHMARK(BM_Paired_kinematics_euler)
    ->Name("BM_Paired/eac_paper_euler_over_kinematics")
    ->Iterations(4000);

}  // namespace
