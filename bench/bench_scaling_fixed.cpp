// Scaling: one fixed-size solver instantiation, arms of EACIK_SCALING_NA joints. The build
// compiles this file once per (solver, size), each in its own object, so that the
// instantiations compile in parallel (bench/CMakeLists.txt).
//   EACIK_SCALING_SOLVER: EacIk, ZnnIk or DlsIk;  EACIK_SCALING_NAME: its benchmark name
//   (BM_Scaling<NAME>/fixed/<NA>, paper parameters; BM_Scaling<NAME>Recommended/fixed/<NA>);
//   EACIK_SCALING_NA: joints per arm.
#include "bench_scaling.hpp"

#include <string>

#if !defined(EACIK_SCALING_SOLVER) || !defined(EACIK_SCALING_NAME) || !defined(EACIK_SCALING_NA)
#error "bench_scaling_fixed.cpp: define EACIK_SCALING_SOLVER, EACIK_SCALING_NAME, EACIK_SCALING_NA"
#endif

namespace {

using Solver = eacik::EACIK_SCALING_SOLVER<3, EACIK_SCALING_NA>;
using eacik_bench::ScalingParams;

template <ScalingParams kParams>
void BM_ScalingFixed(benchmark::State& s) {
  eacik_bench::scaling_step<Solver>(s, EACIK_SCALING_NA, kParams);
}
// Both parameter sets from one instantiation: BM_Scaling<NAME>/fixed/<NA> (paper) and
// BM_Scaling<NAME>Recommended/fixed/<NA>.
BENCHMARK_TEMPLATE(BM_ScalingFixed, ScalingParams::Paper)
    ->Name(std::string("BM_Scaling") + EACIK_SCALING_NAME + "/fixed/" +
           std::to_string(EACIK_SCALING_NA));
BENCHMARK_TEMPLATE(BM_ScalingFixed, ScalingParams::Recommended)
    ->Name(std::string("BM_Scaling") + EACIK_SCALING_NAME + "Recommended/fixed/" +
           std::to_string(EACIK_SCALING_NA));

}  // namespace
