// Scaling: fixed-size EacIk with arms of 16 joints (one solver instantiation per file, so that
// the instantiations compile in parallel).
#include "bench_scaling.hpp"

namespace {

void BM_ScalingEacIk_fixed16(benchmark::State& s) {
  eacik_bench::scaling_step<eacik::EacIk<3, 16>>(s, 16);
}
BENCHMARK(BM_ScalingEacIk_fixed16)->Name("BM_ScalingEacIk/fixed/16");

}  // namespace
