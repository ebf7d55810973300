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

// Both parameter sets from one instantiation: BM_Scaling<NAME>/fixed/<NA> (paper) and
// BM_Scaling<NAME>Recommended/fixed/<NA>.
[[maybe_unused]] const bool kRegistered =
    eacik_bench::register_scaling<eacik::EACIK_SCALING_SOLVER<3, EACIK_SCALING_NA>>(
        EACIK_SCALING_NAME, "fixed", {EACIK_SCALING_NA});

}  // namespace
