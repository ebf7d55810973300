#!/usr/bin/env bash
# Installs what is missing, then:
#   1. builds everything (Release, build/) and runs the whole test suite (ctest);
#   2. builds the library and the memory-safety tests with AddressSanitizer +
#      UndefinedBehaviorSanitizer (clang 14, preset `asan`, build-asan/) and runs them under the
#      sanitizers (docs/reliability.md lists the set);
#   3. builds the libFuzzer harness (clang-14, build-fuzz/) and fuzzes the URDF loader for
#      EACIK_FUZZ_SECONDS (default 60) seconds; any finding fails. Skipped, with a message, when
#      clang-14 or its runtime (libclang-rt-14-dev) is missing, or when EACIK_FUZZ_SECONDS=0.
#      It runs in the background during stage 2's build (its output, build-fuzz/fuzz.log, is
#      printed at the end): its build is short, its 60 s run takes one core, and the stages
#      before it leave a core idle in their serial parts (link steps, the last compilations).
# Each stage prints its wall time. See docs/reliability.md.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
start=$SECONDS
stage() { echo "== test.sh: $1 ($((SECONDS - start)) s so far)"; }

stage "Release build"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build --parallel "$jobs"
stage "Release ctest"
ctest --test-dir build --output-on-failure --parallel "$jobs" --timeout 900

fuzz_seconds=${EACIK_FUZZ_SECONDS:-60}
runtime_dir=$(clang++-14 -print-runtime-dir 2>/dev/null || true)
fuzz_pid=""
stop_fuzzer() {
  kill -- -"$fuzz_pid" 2>/dev/null || true
  echo "test.sh: fuzzer stopped; the end of build-fuzz/fuzz.log:" >&2
  tail -n 20 build-fuzz/fuzz.log >&2 || true
}
if [ "$fuzz_seconds" = 0 ]; then
  echo "test.sh: fuzzing skipped (EACIK_FUZZ_SECONDS=0)"
elif ! command -v clang++-14 >/dev/null 2>&1 || ! ls "$runtime_dir"/libclang_rt.fuzzer-*.a >/dev/null 2>&1; then
  echo "test.sh: fuzzing skipped: clang++-14 or libclang-rt-14-dev (libFuzzer) not installed"
else
  stage "libFuzzer build and ${fuzz_seconds} s run started in the background"
  mkdir -p build-fuzz
  # Its own process group (job control on for the launch: the group id is its pid), so that a
  # failing stage below, which ends this script, stops the fuzzer as well.
  set -m
  scripts/fuzz.sh "$fuzz_seconds" < /dev/null > build-fuzz/fuzz.log 2>&1 &
  fuzz_pid=$!
  set +m
  trap 'stop_fuzzer' EXIT
fi

# ASAN_OPTIONS and UBSAN_OPTIONS come from the test preset (CMakePresets.json).
stage "ASan+UBSan build"
cmake --preset asan
cmake --build --preset asan --parallel "$jobs"
stage "ASan+UBSan ctest"
ctest --preset asan --parallel "$jobs"

if [ -n "$fuzz_pid" ]; then
  stage "libFuzzer result"
  fuzz_rc=0
  wait "$fuzz_pid" || fuzz_rc=$?
  trap - EXIT
  cat build-fuzz/fuzz.log
  if [ "$fuzz_rc" != 0 ]; then
    echo "test.sh: the fuzzer failed (exit code $fuzz_rc): see above" >&2
    exit "$fuzz_rc"
  fi
fi
stage "done"
