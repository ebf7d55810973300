// Throughput across many robots: N independent solvers stepped one period each per iteration, as a
// simulator farm for learning runs them, on 1 and 2 threads (each thread steps its share of the N
// solvers, built before the timed loop). items_per_second is periods per second over all threads;
// bytes_per_solver (one thread only) is one more solver's memory, its object and its heap blocks
// (glibc's mallinfo2 over 64 copies of one), bytes_shared (over 64) the robot's description that a
// solver built from the model allocates in its kinematics and its copies share. EAC-IK with the
// recommended parameters on the Section 4 path, fixed (PaperEacIk) and run-time (DynamicEacIk)
// sizes.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "bench_common.hpp"

namespace {

using eacik_bench::PathRunner;

// Bytes in use: the heap's blocks and the ones mapped apart (glibc serves large blocks, such as
// the vectors of copies below, with mmap, which uordblks leaves out).
std::size_t bytes_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

// Measured over 64 objects, so that what glibc's per-thread caches hold back or keep (at most
// seven blocks of a size) weighs little in the mean.
constexpr int kCopies = 64;

// One solver's bytes: the object and what it allocates, measured over copies of `proto`.
template <typename Solver>
double solver_bytes(const Solver& proto) {
  const std::size_t before = bytes_in_use();
  std::vector<Solver> copies;
  copies.reserve(kCopies);  // the vector's block holds the objects themselves
  for (int i = 0; i < kCopies; ++i) copies.push_back(proto);
  const std::size_t after = bytes_in_use();
  return double(after - before) / kCopies;
}

// The robot's description that the kinematics of a solver built from the model allocates and its
// copies share: kinematics built apart from the model, less their objects.
template <typename Solver>
double shared_bytes(const eacik_bench::Scenario& s) {
  using Kinematics = typename Solver::Kinematics;
  const std::size_t before = bytes_in_use();
  std::vector<Kinematics> built;
  built.reserve(kCopies);
  for (int i = 0; i < kCopies; ++i) built.emplace_back(s.model, s.topo);
  const std::size_t after = bytes_in_use();
  return double(after - before) / kCopies - double(sizeof(Kinematics));
}

template <typename Solver>
void BM_Throughput(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto threads = static_cast<std::size_t>(state.threads());
  const auto index = static_cast<std::size_t>(state.thread_index());
  // This thread's share of the farm: solvers index, index + threads, ...
  const std::size_t share = n / threads + (index < n % threads ? 1 : 0);
  const PathRunner<Solver> proto(eacik_bench::paper_scenario(), eacik::SolverParams::recommended());
  std::vector<PathRunner<Solver>> farm(share, proto);
  for (auto _ : state) {
    for (PathRunner<Solver>& r : farm) {
      benchmark::DoNotOptimize(r.step());
      if (r.advance()) r.restart();
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * share));
  state.counters["solvers"] = benchmark::Counter(double(n), benchmark::Counter::kAvgThreads);
  if (threads == 1) {
    // mallinfo2 sees the main arena only, where a lone thread allocates.
    PathRunner<Solver> probe = proto;
    state.counters["bytes_shared"] = shared_bytes<Solver>(eacik_bench::paper_scenario());
    state.counters["bytes_per_solver"] = solver_bytes(probe.solver());
  }
}

void BM_Throughput_fixed(benchmark::State& s) {
  BM_Throughput<eacik::PaperEacIk>(s);
}
void BM_Throughput_dynamic(benchmark::State& s) {
  BM_Throughput<eacik::DynamicEacIk>(s);
}
// Two threads from 16 solvers on: with one, a thread would idle.
BENCHMARK(BM_Throughput_fixed)
    ->Name("BM_Throughput/fixed")
    ->Arg(1)
    ->Arg(16)
    ->Arg(256)
    ->Arg(4096)
    ->UseRealTime();
BENCHMARK(BM_Throughput_fixed)
    ->Name("BM_Throughput/fixed")
    ->Arg(16)
    ->Arg(256)
    ->Arg(4096)
    ->Threads(2)
    ->UseRealTime();
BENCHMARK(BM_Throughput_dynamic)
    ->Name("BM_Throughput/dynamic")
    ->Arg(1)
    ->Arg(16)
    ->Arg(256)
    ->Arg(4096)
    ->UseRealTime();
BENCHMARK(BM_Throughput_dynamic)
    ->Name("BM_Throughput/dynamic")
    ->Arg(16)
    ->Arg(256)
    ->Arg(4096)
    ->Threads(2)
    ->UseRealTime();

}  // namespace
