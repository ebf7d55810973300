// Cost of forward kinematics and both Jacobians on the 22-DOF model along the Section 4 path: the
// torso follows paper::torso() and the arms the joint trajectory of EAC-IK (paper parameters) on
// that path, precomputed, so the work is the kinematics pass that one EAC-IK evaluation needs.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench_common.hpp"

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

void BM_Kinematics_paper22(benchmark::State& state) {
  const eacik_bench::Scenario& s = eacik_bench::paper_scenario();
  const std::vector<JointSample>& path = paper_joint_path();
  const eacik::PaperKinematics kin(s.model, s.topo);
  auto l = kin.make_tip(0), r = kin.make_tip(1);
  std::size_t i = 0;
  for (auto _ : state) {
    const JointSample& q = path[i];
    kin.compute(q.qb, q.q1, q.q2, l, r);
    benchmark::DoNotOptimize(l.jacobian.data());
    benchmark::DoNotOptimize(r.jacobian.data());
    benchmark::ClobberMemory();
    if (++i == path.size()) i = 0;
  }
}
BENCHMARK(BM_Kinematics_paper22)->Name("BM_Kinematics/paper22");

}  // namespace
