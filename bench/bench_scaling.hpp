// Scaling runs: one step() on generated chains (3-joint torso, arms of na joints) along a circle.
#pragma once

#include <benchmark/benchmark.h>

#include "bench_common.hpp"

namespace eacik_bench {

/// EAC-IK, stacked ZNN or stacked DLS (paper parameters) stepping along chain_scenario(na).
template <typename Solver>
void scaling_step(benchmark::State& state, int na) {
  PathRunner<Solver> run(chain_scenario(na), eacik::SolverParams::paper());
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
