#!/usr/bin/env bash
# Builds the benchmarks (Release), runs them (5 repetitions, medians) and callgrind, and writes
# results/bench/latest.{json,md} (and callgrind.*). See docs/performance.md.
#   BUILD_DIR=build  JOBS=1  ALL_SIZES=1  CALLGRIND=1  CALLGRIND_STEPS=2000
#   PLOT=docs/img/scaling.png
#   scripts/bench.sh [extra Google Benchmark flags, e.g. --benchmark_filter=EacIk]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
jobs=${JOBS:-1}
out=results/bench
mkdir -p "$out"

# ALL_SIZES=1 (default): the fixed-size scaling benchmarks at every arm length, DLS included
# (EACIK_BENCH_ALL_SIZES, twelve more solver instantiations; the option stays in the cache).
all_sizes=$([ "${ALL_SIZES:-1}" != 0 ] && echo ON || echo OFF)
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DEACIK_BENCH_ALL_SIZES="$all_sizes"
else
  cmake -S . -B "$build" -DEACIK_BENCH_ALL_SIZES="$all_sizes" > /dev/null
fi
type=$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "$build/CMakeCache.txt")
if [ "$type" != "Release" ]; then
  echo "bench.sh: $build is configured '$type', not Release (set BUILD_DIR)" >&2
  exit 1
fi
cmake --build "$build" --target eacik_bench bench_callgrind -j "$jobs"

"$build/bench/eacik_bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out/latest.json" --benchmark_out_format=json "$@"

report_args=()
if [ "${CALLGRIND:-1}" != 0 ] && command -v valgrind > /dev/null; then
  steps=${CALLGRIND_STEPS:-2000}
  printf '{' > "$out/callgrind.json"
  sep=""
  for mode in kinematics eac_paper eac_paper_euler eac_paper_euler_exact eac_recommended znn \
    znn_fair znn_fair_posture znn_recommended dls; do
    file="$out/callgrind.$mode.out"
    valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$file" \
      "$build/bench/bench_callgrind" "$mode" "$steps" 2> "$out/callgrind.$mode.log"
    ir=$(sed -n 's/^totals: \([0-9]*\).*/\1/p' "$file" | head -n 1)
    [ -n "$ir" ] || ir=$(sed -n 's/^summary: \([0-9]*\).*/\1/p' "$file" | head -n 1)
    printf '%s"%s": %s' "$sep" "$mode" "$(/usr/bin/python3 -c "print($ir / $steps)")" \
      >> "$out/callgrind.json"
    sep=", "
    callgrind_annotate --inclusive=yes "$file" 2> /dev/null | head -n 60 > "$out/callgrind.$mode.txt"
  done
  printf '}\n' >> "$out/callgrind.json"
  report_args+=(--callgrind "$out/callgrind.json")
fi
if [ -n "${PLOT:-}" ]; then
  mkdir -p "$(dirname "$PLOT")"
  report_args+=(--plot "$PLOT")
fi
/usr/bin/python3 bench/report.py "$out/latest.json" "$out/latest.md" "${report_args[@]}"
echo "wrote $out/latest.json and $out/latest.md"
