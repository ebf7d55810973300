// Small driver for valgrind --tool=callgrind --collect-atstart=no: runs N periods of one solver
// (or N kinematics passes) along the Section 4 path, with collection switched on only around the
// loop, so that instructions / N is the cost of one period.
//   bench_callgrind eac_paper|eac_paper_euler|eac_paper_euler_exact|eac_recommended|znn|znn_fair|
//                   znn_fair_posture|znn_recommended|dls|kinematics [N]
// and on the scaling benchmarks' generated chains (arms of NA joints, run-time sizes):
//   bench_callgrind chain_{eac,znn,dls}_{paper,recommended} N NA
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench_common.hpp"

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define EACIK_BENCH_TOGGLE() CALLGRIND_TOGGLE_COLLECT
#endif
#endif
#ifndef EACIK_BENCH_TOGGLE
#define EACIK_BENCH_TOGGLE() (void)0
#endif

namespace {

template <typename Solver>
int run_solver(const eacik::SolverParams& params, long n,
               const eacik_bench::Scenario& scenario = eacik_bench::paper_scenario()) {
  eacik_bench::PathRunner<Solver> run(scenario, params);
  int bad = 0;
  EACIK_BENCH_TOGGLE();
  for (long i = 0; i < n; ++i) {
    if (run.step() == eacik::StepStatus::RejectedInput) ++bad;
    if (run.advance()) run.restart();
  }
  EACIK_BENCH_TOGGLE();
  return bad;
}

int run_kinematics(long n) {
  const eacik_bench::Scenario& s = eacik_bench::paper_scenario();
  const eacik::PaperKinematics kin(s.model, s.topo);
  auto l = kin.make_tip(0), r = kin.make_tip(1);
  eacik::PaperKinematics::ArmVector q1 = s.start.head<8>(), q2 = s.start.tail<8>();
  double sum = 0;
  EACIK_BENCH_TOGGLE();
  for (long i = 0; i < n; ++i) {
    const auto& x = s.path[static_cast<std::size_t>(i % eacik_bench::kPathSteps)];
    q1[0] += 1e-6;
    kin.compute(x.torso_position, q1, q2, l, r);
    sum += l.jacobian(0, 0) + r.jacobian(0, 0);
  }
  EACIK_BENCH_TOGGLE();
  return sum == 12345.0 ? 1 : 0;
}

// A chain_<method>_<params> mode on chain_scenario(na), or 2 for an unknown one.
int run_chain(const char* mode, long n, int na) {
  const eacik_bench::Scenario& s = eacik_bench::chain_scenario(na);
  constexpr int D = Eigen::Dynamic;
  for (const bool paper : {true, false}) {
    const eacik::SolverParams p =
        paper ? eacik::SolverParams::paper() : eacik::SolverParams::recommended();
    const std::string suffix = paper ? "_paper" : "_recommended";
    if (mode == "chain_eac" + suffix) return run_solver<eacik::DynamicEacIk>(p, n, s);
    if (mode == "chain_znn" + suffix) return run_solver<eacik::ZnnIk<D, D>>(p, n, s);
    if (mode == "chain_dls" + suffix) return run_solver<eacik::DlsIk<D, D>>(p, n, s);
  }
  std::fprintf(stderr, "unknown mode %s\n", mode);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: %s eac_paper|eac_paper_euler|eac_paper_euler_exact|eac_recommended|znn|"
                 "znn_fair|znn_fair_posture|znn_recommended|dls|kinematics [N]\n"
                 "       %s chain_{eac,znn,dls}_{paper,recommended} N NA\n",
                 argv[0], argv[0]);
    return 2;
  }
  const long n = argc > 2 ? std::atol(argv[2]) : 2000;
  const char* mode = argv[1];
  if (std::strncmp(mode, "chain_", 6) == 0) {
    const int na = argc > 3 ? std::atoi(argv[3]) : 0;
    if (na < 1) {
      std::fprintf(stderr, "%s: give the arm length NA (joints per arm)\n", mode);
      return 2;
    }
    eacik_bench::chain_scenario(na);  // set-up outside the measured loop
    return run_chain(mode, n, na);
  }
  eacik_bench::paper_scenario();  // set-up outside the measured loop
  if (std::strcmp(mode, "eac_paper") == 0) {
    return run_solver<eacik::PaperEacIk>(eacik::SolverParams::paper(), n);
  }
  if (std::strcmp(mode, "eac_paper_euler") == 0) {
    // One evaluation per period (diagnostic).
    return run_solver<eacik::PaperEacIk>(eacik_bench::paper_euler_params(), n);
  }
  if (std::strcmp(mode, "eac_paper_euler_exact") == 0) {
    // The same with the exact smallest eigenvalue every period (what the certificate saves).
    eacik::SolverParams p = eacik_bench::paper_euler_params();
    p.eac.exact_min_eigenvalue = true;
    return run_solver<eacik::PaperEacIk>(p, n);
  }
  if (std::strcmp(mode, "eac_recommended") == 0) {
    return run_solver<eacik::PaperEacIk>(eacik::SolverParams::recommended(), n);
  }
  if (std::strcmp(mode, "znn") == 0) {
    return run_solver<eacik::ZnnIk<3, 8>>(eacik::SolverParams::paper(), n);
  }
  if (std::strcmp(mode, "znn_fair") == 0) {
    // Block-diagonal, Euler with the matched decay (BM_Paired/znn_fair_over_eac_paper_euler).
    return run_solver<eacik::ZnnIk<3, 8>>(eacik_bench::znn_fair_params(), n);
  }
  if (std::strcmp(mode, "znn_fair_posture") == 0) {
    return run_solver<eacik::ZnnIk<3, 8>>(eacik_bench::znn_fair_posture_params(), n);
  }
  if (std::strcmp(mode, "znn_recommended") == 0) {
    return run_solver<eacik::ZnnIk<3, 8>>(eacik::SolverParams::recommended(), n);
  }
  if (std::strcmp(mode, "dls") == 0) {
    return run_solver<eacik::DlsIk<3, 8>>(eacik::SolverParams::paper(), n);
  }
  if (std::strcmp(mode, "kinematics") == 0) return run_kinematics(n);
  std::fprintf(stderr, "unknown mode %s\n", mode);
  return 2;
}
