// Scaling: fixed-size EacIk with arms of 4 joints (one solver instantiation per file, so that
// the instantiations compile in parallel).
#include "bench_scaling.hpp"

namespace {

void BM_ScalingEacIk_fixed4(benchmark::State& s) {
  eacik_bench::scaling_step<eacik::EacIk<3, 4>>(s, 4);
}
BENCHMARK(BM_ScalingEacIk_fixed4)->Name("BM_ScalingEacIk/fixed/4");

}  // namespace
