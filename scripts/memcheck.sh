#!/usr/bin/env bash
# valgrind memcheck over the test suite: every ctest test whose process is a project program (the
# GoogleTest cases and the reproduction programs), on the Release build in build/. Not part of CI
# (14-21 min with JOBS=1 on the 2-core build machine; see docs/reliability.md).
#   BUILD_DIR=build  JOBS=$(nproc)  scripts/memcheck.sh [extra ctest flags, e.g. -R Urdf]
# Any memcheck error or definite, indirect or possible leak makes valgrind exit 99, which fails
# the test. Excluded: consumer_project and repro_check_* run `cmake -P` scripts (valgrind would
# check cmake itself; the consumer program is the 22-DOF load and kinematics, as in test_urdf and
# test_kinematics). Suppressions: tests/valgrind.supp (system libraries only, each explained).
# Logs: $BUILD_DIR/Testing/Temporary/MemoryChecker.*.log.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh valgrind
build=${BUILD_DIR:-build}
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$build" --parallel "$jobs"

options="--tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect,possible"
options+=" --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=99"
options+=" --num-callers=40 --gen-suppressions=all"
# test_no_alloc defines its own (counting, malloc-based) global operator new and delete. By
# default valgrind replaces operator new in the executable but not the calls to free() that the
# compiler inlined from the test's operator delete, and reports every such pair as mismatched.
# Intercept the allocation functions of the system libraries only: the test's operators then run
# as written (and count), and valgrind still sees every block through malloc and free.
options+=" --soname-synonyms=somalloc=nouserintercepts"
rm -f "$build"/Testing/Temporary/MemoryChecker.*.log
start=$SECONDS
status=0
ctest --test-dir "$build" -T memcheck --output-on-failure --parallel "$jobs" --timeout 7200 \
  --overwrite "MemoryCheckCommand=$(command -v valgrind)" \
  --overwrite "MemoryCheckCommandOptions=$options" \
  --overwrite "MemoryCheckSuppressionFile=$PWD/tests/valgrind.supp" \
  -E '^(consumer_project|repro_check_[0-9]+)$' "$@" || status=$?
echo "memcheck: $((SECONDS - start)) s"

logs=("$build"/Testing/Temporary/MemoryChecker.*.log)
bad=$(grep -lE 'ERROR SUMMARY: [1-9]|definitely lost: [1-9]|indirectly lost: [1-9]|possibly lost: [1-9]' \
  "${logs[@]}" 2>/dev/null || true)
echo "memcheck: ${#logs[@]} logs, $(grep -h 'ERROR SUMMARY' "${logs[@]}" | grep -c 'ERROR SUMMARY: 0 ') with ERROR SUMMARY: 0"
if [ -n "$bad" ] || [ "$status" -ne 0 ]; then
  echo "memcheck: FAILED (ctest status $status)${bad:+; reports in:}" >&2
  [ -z "$bad" ] || echo "$bad" >&2
  exit 1
fi
echo "memcheck: OK, no error and no leak"
