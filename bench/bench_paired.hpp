// Two workloads timed in alternation, for ratios that a change of the machine's speed between
// benchmarks cannot distort (the shared VM of docs/performance.md has a fast and a slow state,
// about 1.3x apart, lasting seconds to minutes, so separately measured medians can come from
// both).
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <vector>

#include "bench_common.hpp"

namespace eacik_bench {

/// One period of a PathRunner, for paired(): step, then the next sample (the reset at the wrap of
/// the 40 s path, once in 40 000 calls, is timed too).
template <typename Solver>
void step_once(PathRunner<Solver>& run) {
  benchmark::DoNotOptimize(run.step());
  benchmark::DoNotOptimize(run.output().command_position.data());
  if (run.advance()) run.restart();
}

/// Calls one workload of each kind per call of the functors: `den()` and `num()`. Each benchmark
/// iteration times `block` calls of den, then `num_block` calls of num (`block` when 0;
/// steady_clock, about a millisecond in all, so both fall in one state of the machine). Counters:
/// den_ns and num_ns, the medians over the iterations of the time per call [ns], and ratio, the
/// median over the iterations of num / den [-]. Run it with a fixed iteration count. A longer
/// block for the cheaper side keeps its first calls after the other side's block, with cold
/// caches, from weighing on its time per call (KDL's period is 15-40 times eacik's).
template <typename Den, typename Num>
void paired(benchmark::State& state, Den&& den, Num&& num, int block = 100, int num_block = 0) {
  if (num_block <= 0) num_block = block;
  using clock = std::chrono::steady_clock;
  std::vector<double> den_ns, num_ns, ratio;
  const auto n = static_cast<std::size_t>(state.max_iterations);
  den_ns.reserve(n);
  num_ns.reserve(n);
  ratio.reserve(n);
  for (auto _ : state) {
    const auto t0 = clock::now();
    for (int i = 0; i < block; ++i) den();
    const auto t1 = clock::now();
    for (int i = 0; i < num_block; ++i) num();
    const auto t2 = clock::now();
    const double a = std::chrono::duration<double, std::nano>(t1 - t0).count() / block;
    const double b = std::chrono::duration<double, std::nano>(t2 - t1).count() / num_block;
    den_ns.push_back(a);
    num_ns.push_back(b);
    ratio.push_back(b / a);
  }
  const auto median = [](std::vector<double>& v) {
    if (v.empty()) return 0.0;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
  };
  state.counters["den_ns"] = median(den_ns);
  state.counters["num_ns"] = median(num_ns);
  state.counters["ratio"] = median(ratio);
}

}  // namespace eacik_bench
