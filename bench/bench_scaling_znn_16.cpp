// Scaling: fixed-size Znn with arms of 16 joints (one solver instantiation per file, so that
// the instantiations compile in parallel).
#include "bench_scaling.hpp"

namespace {

void BM_ScalingZnn_fixed16(benchmark::State& s) {
  eacik_bench::scaling_step<eacik::ZnnIk<3, 16>>(s, 16);
}
BENCHMARK(BM_ScalingZnn_fixed16)->Name("BM_ScalingZnn/fixed/16");

}  // namespace
