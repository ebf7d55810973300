#!/usr/bin/env bash
# What a user's file pays to compile: installs eacik from a build tree into a scratch prefix, then
# compiles (g++ -O2, one translation unit) a file that includes <eacik/eacik.hpp> and builds a
# solver, once with an instantiation the installed library precompiles (DynamicEacIk) and once
# with one it does not (run-time sizes in float), reporting wall time and peak memory of each.
#   BUILD_DIR=build  RUNS=3  bench/consumer_compile.sh
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
runs=${RUNS:-3}
work=$(mktemp -d "${TMPDIR:-/tmp}/eacik-consumer.XXXXXX")
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > /dev/null
cat > "$work/consumer.cpp" <<'CPP'
#include <eacik/eacik.hpp>
#ifdef UNCOMPILED
using Solver = eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic, eacik::RotationVector, float>;
#else
using Solver = eacik::DynamicEacIk;
#endif
int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const eacik::Model model = eacik::load_urdf_file(argv[1]);
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  Solver ik(model, topo);
  auto in = ik.make_input();
  auto out = ik.make_output();
  return ik.step(in, out) == eacik::StepStatus::RejectedInput ? 1 : 0;
}
CPP
flags=(-std=c++17 -O2 -I"$work/prefix/include" -I/usr/include/eigen3 -c "$work/consumer.cpp")
for variant in precompiled uncompiled; do
  extra=()
  [ "$variant" = uncompiled ] && extra=(-DUNCOMPILED)
  for ((i = 1; i <= runs; ++i)); do
    /usr/bin/time -f "$variant: %e s wall, %M kB peak" g++ "${flags[@]}" "${extra[@]}" \
      -o "$work/consumer_$variant.o" 2>&1 | tail -n 1
  done
done
