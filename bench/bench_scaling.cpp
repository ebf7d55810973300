// Scaling, run-time sizes (Eigen::Dynamic, precompiled) for every arm length, paper and
// recommended parameters. The fixed sizes are bench_scaling_fixed.cpp, compiled once per solver
// and size.
#include <cstdint>
#include <vector>

#include "bench_scaling.hpp"

namespace {

using eacik_bench::register_scaling;
constexpr int kDynamic = Eigen::Dynamic;
const std::vector<int64_t> kArmLengths{4, 6, 8, 12, 16};
[[maybe_unused]] const bool kRegistered =
    register_scaling<eacik::DynamicEacIk>("EacIk", "dynamic", kArmLengths) &&
    register_scaling<eacik::ZnnIk<kDynamic, kDynamic>>("Znn", "dynamic", kArmLengths) &&
    register_scaling<eacik::DlsIk<kDynamic, kDynamic>>("Dls", "dynamic", kArmLengths);

}  // namespace
