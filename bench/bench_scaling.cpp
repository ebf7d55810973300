// Scaling, run-time sizes (Eigen::Dynamic, precompiled) for every arm length. The fixed sizes are
// bench_scaling_fixed.cpp, compiled once per solver and size.
#include <cstdint>
#include <vector>

#include "bench_scaling.hpp"

namespace {

template <typename Solver>
void BM_ScalingDynamic(benchmark::State& s) {
  eacik_bench::scaling_step<Solver>(s, static_cast<int>(s.range(0)));
}

const std::vector<int64_t> kArmLengths{4, 6, 8, 12, 16};
BENCHMARK_TEMPLATE(BM_ScalingDynamic, eacik::DynamicEacIk)
    ->Name("BM_ScalingEacIk/dynamic")
    ->ArgsProduct({kArmLengths});
BENCHMARK_TEMPLATE(BM_ScalingDynamic, eacik::ZnnIk<Eigen::Dynamic, Eigen::Dynamic>)
    ->Name("BM_ScalingZnn/dynamic")
    ->ArgsProduct({kArmLengths});
BENCHMARK_TEMPLATE(BM_ScalingDynamic, eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic>)
    ->Name("BM_ScalingDls/dynamic")
    ->ArgsProduct({kArmLengths});

}  // namespace
