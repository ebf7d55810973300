// Cost of forward kinematics and both Jacobians on the 22-DOF model along the Section 4 path: the
// torso follows paper::torso() and the arms the joint trajectory of EAC-IK (paper parameters) on
// that path, precomputed, so the work is the kinematics pass that one EAC-IK evaluation needs.
#include <benchmark/benchmark.h>

#include "bench_common.hpp"
#include "bench_kinematics_path.hpp"
#include "bench_paired.hpp"

namespace {

using eacik_bench::KinematicsAlongPath;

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
