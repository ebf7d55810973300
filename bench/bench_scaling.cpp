// Scaling, run-time sizes (Eigen::Dynamic, precompiled) for every arm length, paper and
// recommended parameters. The fixed sizes are bench_scaling_fixed.cpp, compiled once per solver
// and size.
#include <cstdint>
#include <vector>

#include "bench_scaling.hpp"

namespace {

template <typename Solver, eacik_bench::ScalingParams kParams>
void BM_ScalingDynamic(benchmark::State& s) {
  eacik_bench::scaling_step<Solver>(s, static_cast<int>(s.range(0)), kParams);
}

using eacik_bench::ScalingParams;
using DynamicZnn = eacik::ZnnIk<Eigen::Dynamic, Eigen::Dynamic>;
using DynamicDls = eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic>;
const std::vector<int64_t> kArmLengths{4, 6, 8, 12, 16};
BENCHMARK_TEMPLATE(BM_ScalingDynamic, eacik::DynamicEacIk, ScalingParams::Paper)
    ->Name("BM_ScalingEacIk/dynamic")
    ->ArgsProduct({kArmLengths});
BENCHMARK_TEMPLATE(BM_ScalingDynamic, DynamicZnn, ScalingParams::Paper)
    ->Name("BM_ScalingZnn/dynamic")
    ->ArgsProduct({kArmLengths});
BENCHMARK_TEMPLATE(BM_ScalingDynamic, DynamicDls, ScalingParams::Paper)
    ->Name("BM_ScalingDls/dynamic")
    ->ArgsProduct({kArmLengths});
BENCHMARK_TEMPLATE(BM_ScalingDynamic, eacik::DynamicEacIk, ScalingParams::Recommended)
    ->Name("BM_ScalingEacIkRecommended/dynamic")
    ->ArgsProduct({kArmLengths});
BENCHMARK_TEMPLATE(BM_ScalingDynamic, DynamicZnn, ScalingParams::Recommended)
    ->Name("BM_ScalingZnnRecommended/dynamic")
    ->ArgsProduct({kArmLengths});
BENCHMARK_TEMPLATE(BM_ScalingDynamic, DynamicDls, ScalingParams::Recommended)
    ->Name("BM_ScalingDlsRecommended/dynamic")
    ->ArgsProduct({kArmLengths});

}  // namespace
