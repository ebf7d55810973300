// Scaling, run-time sizes (Eigen::Dynamic) for every arm length, and fixed sizes for na = 8 (the
// precompiled instantiations; the other fixed sizes are bench_scaling_fixed.cpp, compiled once
// per solver and size).
#include "bench_scaling.hpp"

namespace {

void BM_ScalingEacIk_dynamic(benchmark::State& s) {
  eacik_bench::scaling_step<eacik::DynamicEacIk>(s, static_cast<int>(s.range(0)));
}
void BM_ScalingZnn_dynamic(benchmark::State& s) {
  eacik_bench::scaling_step<eacik::ZnnIk<Eigen::Dynamic, Eigen::Dynamic>>(
      s, static_cast<int>(s.range(0)));
}
void BM_ScalingDls_dynamic(benchmark::State& s) {
  eacik_bench::scaling_step<eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic>>(
      s, static_cast<int>(s.range(0)));
}
void BM_ScalingEacIk_fixed8(benchmark::State& s) {
  eacik_bench::scaling_step<eacik::EacIk<3, 8>>(s, 8);
}
void BM_ScalingZnn_fixed8(benchmark::State& s) {
  eacik_bench::scaling_step<eacik::ZnnIk<3, 8>>(s, 8);
}
void BM_ScalingDls_fixed8(benchmark::State& s) {
  eacik_bench::scaling_step<eacik::DlsIk<3, 8>>(s, 8);
}

BENCHMARK(BM_ScalingEacIk_dynamic)
    ->Name("BM_ScalingEacIk/dynamic")
    ->Arg(4)
    ->Arg(6)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16);
BENCHMARK(BM_ScalingZnn_dynamic)
    ->Name("BM_ScalingZnn/dynamic")
    ->Arg(4)
    ->Arg(6)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16);
BENCHMARK(BM_ScalingDls_dynamic)
    ->Name("BM_ScalingDls/dynamic")
    ->Arg(4)
    ->Arg(6)
    ->Arg(8)
    ->Arg(12)
    ->Arg(16);
BENCHMARK(BM_ScalingEacIk_fixed8)->Name("BM_ScalingEacIk/fixed/8");
BENCHMARK(BM_ScalingZnn_fixed8)->Name("BM_ScalingZnn/fixed/8");
BENCHMARK(BM_ScalingDls_fixed8)->Name("BM_ScalingDls/fixed/8");

}  // namespace
