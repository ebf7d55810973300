// Scaling runs: one step() on generated chains (3-joint torso, arms of na joints) along a circle.
#pragma once

#include <benchmark/benchmark.h>

#include <cstdint>
#include <string>
#include <vector>

#include "bench_common.hpp"

namespace eacik_bench {

/// Parameters of a scaling series: the paper's (ABM PECE, minimum-norm inverse, the stacked
/// 12-row baselines) or the recommended ones (Euler with matched decay, feedforward, posture,
/// per-arm solves of the baselines). Limits act inside the solve in both.
enum class ScalingParams { Paper, Recommended };

/// EAC-IK, ZNN or DLS stepping along chain_scenario(na) with the given parameters.
template <typename Solver>
void scaling_step(benchmark::State& state, int na, ScalingParams which) {
  PathRunner<Solver> run(chain_scenario(na), which == ScalingParams::Paper
                                                 ? eacik::SolverParams::paper()
                                                 : eacik::SolverParams::recommended());
  for (auto _ : state) {
    benchmark::DoNotOptimize(run.step());
    benchmark::DoNotOptimize(run.output().command_position.data());
    if (run.advance()) {
      state.PauseTiming();
      run.restart();
      state.ResumeTiming();
    }
  }
  state.counters["na"] = na;
}

/// Registers BM_Scaling<method>/<kind>/<na> (the paper's parameters) and
/// BM_Scaling<method>Recommended/<kind>/<na> for every arm length na in `lengths`; returns true,
/// for a namespace-scope initializer.
template <typename Solver>
bool register_scaling(const std::string& method, const std::string& kind,
                      const std::vector<int64_t>& lengths) {
  for (const ScalingParams which : {ScalingParams::Paper, ScalingParams::Recommended}) {
    const std::string suffix = which == ScalingParams::Recommended ? "Recommended" : "";
    benchmark::RegisterBenchmark(("BM_Scaling" + method + suffix + "/" + kind).c_str(),
                                 [which](benchmark::State& state) {
                                   scaling_step<Solver>(state, static_cast<int>(state.range(0)),
                                                        which);
                                 })
        ->ArgsProduct({lengths});
  }
  return true;
}

}  // namespace eacik_bench
