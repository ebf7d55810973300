// One full step() of EAC-IK and of the stacked baselines on the 22-DOF model along the Section 4
// path (t advances 1 ms per iteration and wraps at 40 s), and the per-period worst case.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "bench_paired.hpp"

namespace {

using eacik_bench::PathRunner;

template <typename Solver>
void step_along_path(benchmark::State& state, const eacik::SolverParams& params) {
  PathRunner<Solver> run(eacik_bench::paper_scenario(), params);
  double substeps = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(run.step());
    benchmark::DoNotOptimize(run.output().command_position.data());
    substeps += run.output().diagnostics.substeps;
    if (run.advance()) {
      state.PauseTiming();
      run.restart();
      state.ResumeTiming();
    }
  }
  // Mean integration sub-steps per period (each costs one or two kinematics evaluations).
  state.counters["substeps"] = benchmark::Counter(substeps, benchmark::Counter::kAvgIterations);
}

eacik::SolverParams block_diagonal() {
  eacik::SolverParams p = eacik::SolverParams::paper();
  p.znn.block_diagonal = p.dls.block_diagonal = true;
  return p;
}

void BM_EacIkStep_paper(benchmark::State& s) {
  step_along_path<eacik::PaperEacIk>(s, eacik::SolverParams::paper());
}
void BM_EacIkStep_recommended(benchmark::State& s) {
  step_along_path<eacik::PaperEacIk>(s, eacik::SolverParams::recommended());
}
void BM_ZnnStep_paper(benchmark::State& s) {
  step_along_path<eacik::ZnnIk<3, 8>>(s, eacik::SolverParams::paper());
}
void BM_ZnnStep_blockdiag(benchmark::State& s) {
  step_along_path<eacik::ZnnIk<3, 8>>(s, block_diagonal());
}
void BM_DlsStep_paper(benchmark::State& s) {
  step_along_path<eacik::DlsIk<3, 8>>(s, eacik::SolverParams::paper());
}
// Diagnostic, not a target: the paper's parameters with explicit Euler (one evaluation per period
// instead of PECE's two), to separate the cost of one evaluation from the integrator.
void BM_EacIkStep_euler(benchmark::State& s) {
  step_along_path<eacik::PaperEacIk>(s, eacik_bench::paper_euler_params());
}
BENCHMARK(BM_EacIkStep_paper)->Name("BM_EacIkStep/paper22");
BENCHMARK(BM_EacIkStep_euler)->Name("BM_EacIkStep/paper22_euler");
BENCHMARK(BM_EacIkStep_recommended)->Name("BM_EacIkStep/recommended");
BENCHMARK(BM_ZnnStep_paper)->Name("BM_ZnnStep/paper22");
BENCHMARK(BM_ZnnStep_blockdiag)->Name("BM_ZnnStep/blockdiag");
BENCHMARK(BM_DlsStep_paper)->Name("BM_DlsStep/paper22");

// A baseline against EAC-IK, timed in alternation: ratio = baseline / EAC (EAC-IK with the
// paper's parameters unless `eac_params` says otherwise).
template <typename Baseline>
void paired_with_eac(benchmark::State& state, const eacik::SolverParams& baseline,
                     const eacik::SolverParams& eac_params = eacik::SolverParams::paper()) {
  PathRunner<eacik::PaperEacIk> eac(eacik_bench::paper_scenario(), eac_params);
  PathRunner<Baseline> other(eacik_bench::paper_scenario(), baseline);
  eacik_bench::paired(
      state, [&] { eacik_bench::step_once(eac); }, [&] { eacik_bench::step_once(other); });
}
void BM_Paired_znn(benchmark::State& s) {
  paired_with_eac<eacik::ZnnIk<3, 8>>(s, eacik::SolverParams::paper());
}
void BM_Paired_znn_blockdiag(benchmark::State& s) {
  paired_with_eac<eacik::ZnnIk<3, 8>>(s, block_diagonal());
}
BENCHMARK(BM_Paired_znn)->Name("BM_Paired/znn_over_eac_paper")->Iterations(2000);
BENCHMARK(BM_Paired_znn_blockdiag)
    ->Name("BM_Paired/znn_blockdiag_over_eac_paper")
    ->Iterations(2000);
// The paper's law with one evaluation per period (Euler), against PECE (the integrator's cost)
// and against ZNN on Euler too (both methods on the same integrator).
void BM_Paired_pece_over_euler(benchmark::State& s) {
  paired_with_eac<eacik::PaperEacIk>(s, eacik::SolverParams::paper(),
                                     eacik_bench::paper_euler_params());
}
void BM_Paired_znn_euler(benchmark::State& s) {
  paired_with_eac<eacik::ZnnIk<3, 8>>(s, eacik_bench::paper_euler_params(),
                                      eacik_bench::paper_euler_params());
}
BENCHMARK(BM_Paired_pece_over_euler)
    ->Name("BM_Paired/eac_paper_over_eac_paper_euler")
    ->Iterations(2000);
BENCHMARK(BM_Paired_znn_euler)->Name("BM_Paired/znn_euler_over_eac_paper_euler")->Iterations(2000);

// Two solvers along the path, timed in alternation: ratio = Num / Den.
template <typename Den, typename Num>
void paired_solvers(benchmark::State& state, const eacik::SolverParams& den,
                    const eacik::SolverParams& num) {
  PathRunner<Den> d(eacik_bench::paper_scenario(), den);
  PathRunner<Num> n(eacik_bench::paper_scenario(), num);
  eacik_bench::paired(
      state, [&] { eacik_bench::step_once(d); }, [&] { eacik_bench::step_once(n); });
}
// Fair baselines. ZNN as a careful engineer would run it against the paper's law on Euler: the two
// arms' 6-row blocks solved apart, explicit Euler with the matched decay, the same limits
// (znn_fair_params); against the recommended step, the same with the recommended posture
// regulation (znn_fair_posture_params), and, for reference, ZNN with every recommended parameter
// (feedforward, adaptive sub-steps and the retreat out of limit traps too).
void BM_Paired_znn_fair(benchmark::State& s) {
  paired_with_eac<eacik::ZnnIk<3, 8>>(s, eacik_bench::znn_fair_params(),
                                      eacik_bench::paper_euler_params());
}
void BM_Paired_recommended_over_znn(benchmark::State& s) {
  paired_solvers<eacik::ZnnIk<3, 8>, eacik::PaperEacIk>(s, eacik_bench::znn_fair_posture_params(),
                                                        eacik::SolverParams::recommended());
}
void BM_Paired_recommended_over_znn_recommended(benchmark::State& s) {
  paired_solvers<eacik::ZnnIk<3, 8>, eacik::PaperEacIk>(s, eacik::SolverParams::recommended(),
                                                        eacik::SolverParams::recommended());
}
BENCHMARK(BM_Paired_znn_fair)->Name("BM_Paired/znn_fair_over_eac_paper_euler")->Iterations(2000);
BENCHMARK(BM_Paired_recommended_over_znn)
    ->Name("BM_Paired/eac_recommended_over_znn_fair")
    ->Iterations(2000);
// And against the fair ZNN without any posture regulation (the recommended step does more).
void BM_Paired_recommended_over_znn_no_posture(benchmark::State& s) {
  paired_solvers<eacik::ZnnIk<3, 8>, eacik::PaperEacIk>(s, eacik_bench::znn_fair_params(),
                                                        eacik::SolverParams::recommended());
}
BENCHMARK(BM_Paired_recommended_over_znn_no_posture)
    ->Name("BM_Paired/eac_recommended_over_znn_fair_no_posture")
    ->Iterations(2000);
BENCHMARK(BM_Paired_recommended_over_znn_recommended)
    ->Name("BM_Paired/eac_recommended_over_znn_recommended")
    ->Iterations(2000);

// What the exact smallest eigenvalue of the reported evaluation costs: the paper's law on Euler
// with eac.exact_min_eigenvalue against the certificate alone (the default): ratio = exact /
// certificate.
void BM_Paired_exact_eigenvalue(benchmark::State& s) {
  eacik::SolverParams exact = eacik_bench::paper_euler_params();
  exact.eac.exact_min_eigenvalue = true;
  paired_with_eac<eacik::PaperEacIk>(s, exact, eacik_bench::paper_euler_params());
}
BENCHMARK(BM_Paired_exact_eigenvalue)
    ->Name("BM_Paired/eac_paper_euler_exact_over_certified")
    ->Iterations(2000);

// The limit-aware solve against limits applied after the solve (the paper's way), timed in
// alternation: on the Section 4 path, where no limit binds, and on the same path with every joint
// capped at 0.3 rad/s, where speed limits bind in most periods.
eacik::SolverParams limits_after_solve(eacik::SolverParams p) {
  p.limits.saturate_in_solve = false;
  return p;
}
eacik::SolverParams slow_joints(eacik::SolverParams p) {
  p.limits.max_joint_speed = 0.3;
  return p;
}
void BM_Paired_limits_eac(benchmark::State& s) {
  const eacik::SolverParams p = eacik::SolverParams::recommended();
  paired_with_eac<eacik::PaperEacIk>(s, p, limits_after_solve(p));
}
void BM_Paired_limits_eac_binding(benchmark::State& s) {
  const eacik::SolverParams p = slow_joints(eacik::SolverParams::recommended());
  paired_with_eac<eacik::PaperEacIk>(s, p, limits_after_solve(p));
}
template <typename Solver>
void paired_limits(benchmark::State& state, const eacik::SolverParams& p) {
  PathRunner<Solver> after(eacik_bench::paper_scenario(), limits_after_solve(p));
  PathRunner<Solver> inside(eacik_bench::paper_scenario(), p);
  eacik_bench::paired(
      state, [&] { eacik_bench::step_once(after); }, [&] { eacik_bench::step_once(inside); });
}
void BM_Paired_limits_znn(benchmark::State& s) {
  paired_limits<eacik::ZnnIk<3, 8>>(s, eacik::SolverParams::recommended());
}
void BM_Paired_limits_znn_binding(benchmark::State& s) {
  paired_limits<eacik::ZnnIk<3, 8>>(s, slow_joints(eacik::SolverParams::recommended()));
}
BENCHMARK(BM_Paired_limits_eac)
    ->Name("BM_Paired/eac_limits_in_solve_over_after/section4")
    ->Iterations(2000);
BENCHMARK(BM_Paired_limits_eac_binding)
    ->Name("BM_Paired/eac_limits_in_solve_over_after/binding")
    ->Iterations(2000);
BENCHMARK(BM_Paired_limits_znn)
    ->Name("BM_Paired/znn_limits_in_solve_over_after/section4")
    ->Iterations(2000);
BENCHMARK(BM_Paired_limits_znn_binding)
    ->Name("BM_Paired/znn_limits_in_solve_over_after/binding")
    ->Iterations(2000);

// Percentiles of per-period times [ns] as counters (reorders `ns`).
void time_counters(benchmark::State& state, std::vector<double>& ns) {
  if (ns.empty()) return;
  const auto quantile = [&](double q) {
    // Nearest rank: the ceil(q n)-th smallest.
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(ns.size())));
    const std::size_t k = std::min(ns.size(), std::max<std::size_t>(rank, 1)) - 1;
    std::nth_element(ns.begin(), ns.begin() + static_cast<std::ptrdiff_t>(k), ns.end());
    return ns[k];
  };
  state.counters["p50_ns"] = quantile(0.50);
  state.counters["p99_ns"] = quantile(0.99);
  state.counters["p999_ns"] = quantile(0.999);
  state.counters["max_ns"] = *std::max_element(ns.begin(), ns.end());
  state.counters["periods"] = static_cast<double>(ns.size());
}

// Each iteration runs the whole 40 s path (40 000 periods) from the static solve, timing every
// step() with steady_clock; the counters are percentiles over all periods of all iterations
// (the clock's own cost, ~20-30 ns, is included).
template <typename Solver>
void worst_case(benchmark::State& state, const eacik::SolverParams& params) {
  PathRunner<Solver> run(eacik_bench::paper_scenario(), params);
  std::vector<double> ns, free_ns, limited_ns;
  double substeps = 0, substepped = 0, rank_trigger = 0, error_trigger = 0;
  ns.reserve(static_cast<std::size_t>(eacik_bench::kPathSteps) * 4);
  free_ns.reserve(ns.capacity());
  limited_ns.reserve(ns.capacity());
  for (auto _ : state) {
    state.PauseTiming();
    run.restart();
    state.ResumeTiming();
    bool wrapped = false;
    while (!wrapped) {
      const auto t0 = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(run.step());
      const auto t1 = std::chrono::steady_clock::now();
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
      const auto& d = run.output().diagnostics;
      // Periods where a limit shaped the solve or the rates (the limit-aware solve's extra
      // passes, the retreat) apart from the others.
      const bool limited = d.saturated > 0 || d.flags.velocity_limited ||
                           d.flags.position_limited || d.flags.task_scaled || d.flags.retreating;
      (limited ? limited_ns : free_ns).push_back(ns.back());
      substeps += d.substeps;
      substepped += d.substeps > params.integration.substeps ? 1 : 0;
      // How often each condition of step()'s adaptive sub-stepping holds at the start of the
      // period (the rank condition sub-steps only with a large correction as well).
      rank_trigger += std::sqrt(d.min_eigenvalue) < params.integration.substep_singular ? 1 : 0;
      error_trigger += d.eps.maxCoeff() > params.integration.substep_error ? 1 : 0;
      wrapped = run.advance();
    }
  }
  if (ns.empty()) return;
  const double n = static_cast<double>(ns.size());
  time_counters(state, ns);
  // Median and p99 of the periods no limit touched and of those a limit shaped [ns], and the
  // fraction of the latter.
  const auto nearest_rank = [](std::vector<double>& v, double q) {
    if (v.empty()) return 0.0;
    const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    const std::size_t k = std::min(v.size(), std::max<std::size_t>(rank, 1)) - 1;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  };
  state.counters["free_p50_ns"] = nearest_rank(free_ns, 0.50);
  state.counters["free_p99_ns"] = nearest_rank(free_ns, 0.99);
  state.counters["limited_p50_ns"] = nearest_rank(limited_ns, 0.50);
  state.counters["limited"] = static_cast<double>(limited_ns.size()) / n;
  state.counters["substeps"] = substeps / n;
  state.counters["substepped"] = substepped / n;        // periods with more than `substeps`
  state.counters["rank_trigger"] = rank_trigger / n;    // sigma_min(N) < substep_singular
  state.counters["error_trigger"] = error_trigger / n;  // max eps > substep_error
}

// The machine's own tail, for comparison: the same timing around a fixed chain of dependent
// floating-point operations of about a step's length (no memory, no branches that vary), as many
// times as the worst-case benchmarks time periods. What it shows in p99.9 and the maximum is
// interruption of the process (timer ticks, the hypervisor), not work.
void BM_TimingReference_spin(benchmark::State& state) {
  std::vector<double> ns;
  ns.reserve(static_cast<std::size_t>(eacik_bench::kPathSteps) * 4);
  double x = 1.0;
  for (auto _ : state) {
    for (int p = 0; p < eacik_bench::kPathSteps; ++p) {
      benchmark::DoNotOptimize(x);  // x from memory: the chain cannot start before t0
      const auto t0 = std::chrono::steady_clock::now();
      // A dependent multiply and add per round: 1000 rounds take about as long as a step.
      for (int k = 0; k < 1000; ++k) x = x * 0.9999999 + 1e-7;
      benchmark::DoNotOptimize(x);
      const auto t1 = std::chrono::steady_clock::now();
      ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    }
  }
  time_counters(state, ns);
}

// Per-period latency of every method on the Section 4 path and on the limit-binding path
// (slow_joints: every joint capped at 0.3 rad/s): worst_case's counters, with p99 / p50 and
// max / p50 (p99_over_p50, max_over_p50).
template <typename Solver>
void latency(benchmark::State& state, const eacik::SolverParams& params) {
  worst_case<Solver>(state, params);
  const double p50 = state.counters["p50_ns"];
  if (p50 > 0) {
    state.counters["p99_over_p50"] = state.counters["p99_ns"] / p50;
    state.counters["max_over_p50"] = state.counters["max_ns"] / p50;
  }
}
template <typename Solver>
void register_latency(const char* method, const eacik::SolverParams& params) {
  for (const bool binding : {false, true}) {
    const std::string name =
        std::string("BM_PeriodLatency/") + method + (binding ? "/binding" : "/section4");
    const eacik::SolverParams p = binding ? slow_joints(params) : params;
    benchmark::RegisterBenchmark(name.c_str(), [p](benchmark::State& s) { latency<Solver>(s, p); })
        ->Iterations(3)
        ->Unit(benchmark::kMillisecond);
  }
}
[[maybe_unused]] const bool latency_registered = [] {
  register_latency<eacik::PaperEacIk>("eac_paper", eacik::SolverParams::paper());
  register_latency<eacik::PaperEacIk>("eac_paper_euler", eacik_bench::paper_euler_params());
  register_latency<eacik::PaperEacIk>("eac_recommended", eacik::SolverParams::recommended());
  register_latency<eacik::ZnnIk<3, 8>>("znn_paper", eacik::SolverParams::paper());
  register_latency<eacik::ZnnIk<3, 8>>("znn_fair", eacik_bench::znn_fair_params());
  register_latency<eacik::ZnnIk<3, 8>>("znn_fair_posture", eacik_bench::znn_fair_posture_params());
  register_latency<eacik::ZnnIk<3, 8>>("znn_recommended", eacik::SolverParams::recommended());
  register_latency<eacik::DlsIk<3, 8>>("dls_paper", eacik::SolverParams::paper());
  return true;
}();

void BM_EacIkWorstCase_paper(benchmark::State& s) {
  worst_case<eacik::PaperEacIk>(s, eacik::SolverParams::paper());
}
void BM_EacIkWorstCase_recommended(benchmark::State& s) {
  worst_case<eacik::PaperEacIk>(s, eacik::SolverParams::recommended());
}
BENCHMARK(BM_EacIkWorstCase_paper)
    ->Name("BM_EacIkWorstCase/paper22")
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EacIkWorstCase_recommended)
    ->Name("BM_EacIkWorstCase/recommended")
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TimingReference_spin)
    ->Name("BM_TimingReference/spin")
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace
