// Scaling runs: one step() on generated chains (3-joint torso, arms of na joints) along a circle.
#pragma once

#include <benchmark/benchmark.h>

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

}  // namespace eacik_bench
