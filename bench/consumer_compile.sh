#!/usr/bin/env bash
# What a user's file pays to compile: installs eacik from a build tree into a scratch prefix, then
# compiles (g++ -O2, one translation unit, -c) a file that loads a model and builds a solver:
#   dynamic      <eacik/dynamic.hpp>, a DynamicEacIk (precompiled in the installed library)
#   precompiled  <eacik/eacik.hpp>, a DynamicEacIk (precompiled)
#   float        <eacik/float.hpp>, a DynamicEacIk in float (precompiled)
#   uncompiled   <eacik/eacik.hpp>, ZNN of fixed sizes <2, 7>, not the shipped robot's (instantiated
#                in the file)
#   eigen        <Eigen/Core> alone and an empty main(): the floor of any file that uses Eigen
# Each run compiles every variant once, in turn, so that the machine's load falls on all alike;
# the summary gives each variant's median, min and max wall time and its peak memory.
#   BUILD_DIR=build  RUNS=3  VARIANTS="dynamic precompiled uncompiled"  bench/consumer_compile.sh
# BASELINE=<include directory of another version> adds the variant `baseline`: the precompiled
# file against those headers (a variant that needs <eacik/dynamic.hpp> does not exist there).
# INCLUDE=<directory> compiles against those headers instead of installing BUILD_DIR (the files
# are only compiled, not linked: the same figures without a complete build tree).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
runs=${RUNS:-3}
variants=(${VARIANTS:-dynamic precompiled uncompiled})
[ -n "${BASELINE:-}" ] && variants+=(baseline)
work=$(mktemp -d "${TMPDIR:-/tmp}/eacik-consumer.XXXXXX")
trap 'rm -rf "$work"' EXIT
include=${INCLUDE:-$work/prefix/include}
[ -n "${INCLUDE:-}" ] || cmake --install "$build" --prefix "$work/prefix" > /dev/null
cat > "$work/consumer.cpp" <<'CPP'
#ifdef EIGEN_ONLY
#include <Eigen/Core>
int main() {}
#else
#if defined(DYNAMIC_HEADER)
#include <eacik/dynamic.hpp>
#elif defined(FLOAT_SOLVER)
#include <eacik/float.hpp>
#else
#include <eacik/eacik.hpp>
#endif
#if defined(UNCOMPILED)
using Solver = eacik::ZnnIk<2, 7>;
#elif defined(FLOAT_SOLVER)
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
#endif
CPP
for ((i = 1; i <= runs; ++i)); do
  for variant in "${variants[@]}"; do
    flags=(-std=c++17 -O2 -I"$include" -I/usr/include/eigen3)
    case $variant in
      dynamic) flags+=(-DDYNAMIC_HEADER) ;;
      precompiled) ;;
      uncompiled) flags+=(-DUNCOMPILED) ;;
      float) flags+=(-DFLOAT_SOLVER) ;;
      eigen) flags+=(-DEIGEN_ONLY) ;;
      baseline) flags=(-std=c++17 -O2 -I"$BASELINE" -I/usr/include/eigen3) ;;
      *) echo "unknown variant $variant" >&2 && exit 2 ;;
    esac
    /usr/bin/time -f "$variant %e %M" -a -o "$work/times" \
      g++ "${flags[@]}" -c "$work/consumer.cpp" -o "$work/consumer_$variant.o"
    tail -n 1 "$work/times" | awk '{printf "%s: %s s wall, %d MB peak\n", $1, $2, $3 / 1024}'
  done
done
echo "over $runs runs: median (min-max) wall, peak memory"
for variant in "${variants[@]}"; do
  awk -v v="$variant" '$1 == v {print $2, $3}' "$work/times" | sort -n | awk -v v="$variant" '
    {t[NR] = $1; if ($2 > m) m = $2}
    END {med = NR % 2 ? t[(NR + 1) / 2] : (t[NR / 2] + t[NR / 2 + 1]) / 2
         printf "%-12s %.2f s (%.2f-%.2f s), %d MB\n", v, med, t[1], t[NR], m / 1024}'
done
