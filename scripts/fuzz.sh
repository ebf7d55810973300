#!/usr/bin/env bash
# Build the libFuzzer harness fuzz/fuzz_urdf.cpp (clang-14, ASan + UBSan) in build-fuzz/ and run
# it for a bounded time on a scratch copy of the seed corpus. See docs/fuzzing.md.
#
# Usage: scripts/fuzz.sh [SECONDS] [extra libFuzzer flags...]
#   SECONDS       total fuzzing time, default 60
#   extra flags   passed to libFuzzer after the script's own, e.g. -fork=2
# Environment:
#   EACIK_FUZZ_WORKDIR  keep the scratch corpus there and reuse it on the next run (default: a
#                       fresh mktemp directory, deleted after a clean run or when the script is
#                       stopped by SIGTERM, SIGINT or SIGHUP; kept with the reproducers after a
#                       finding, also when a signal comes after it)
#
# Exits non-zero when the build fails or libFuzzer reports a crash, leak, timeout, out-of-memory
# or sanitizer error; the reproducer is left in the work directory's artifacts/.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
if [[ $# -gt 0 ]]; then shift; fi
if ! [[ "${seconds}" =~ ^[0-9]+$ ]] || [[ "${seconds}" -eq 0 ]]; then
  echo "usage: $0 [SECONDS>0] [libFuzzer flags...]" >&2
  exit 2
fi

build="${root}/build-fuzz"
cmake -S "${root}" -B "${build}" -DCMAKE_CXX_COMPILER=clang++-14 -DEACIK_BUILD_FUZZERS=ON \
  -DEACIK_BUILD_TESTS=OFF -DEACIK_BUILD_EXAMPLES=OFF -DEACIK_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "${build}" --target fuzz_urdf -j "$(nproc)"
fuzzer="${build}/fuzz/fuzz_urdf"

# Work directory: corpus (seeds + whatever libFuzzer adds), artifacts, dictionary, log.
if [[ -n "${EACIK_FUZZ_WORKDIR:-}" ]]; then
  work="$(realpath -m "${EACIK_FUZZ_WORKDIR}")"
  case "${work}/" in
    "${root}/fuzz/"*)
      echo "error: EACIK_FUZZ_WORKDIR=${work} is inside fuzz/: the committed corpus stays untouched" >&2
      exit 2
      ;;
  esac
  mkdir -p "${work}"
  keep=1
else
  # Stopped from outside (scripts/test.sh stops it when a later stage fails): the scratch
  # directory goes, unless libFuzzer had already left a reproducer there (bash runs the trap only
  # once its child has ended, which may have been a crash): that is kept, and the exit status
  # says so. The traps come first, so that no signal leaves a directory behind.
  work=""
  on_signal() {
    if [[ -n "${work}" && -n "$(ls -A "${work}/artifacts" 2> /dev/null)" ]]; then
      echo "FAILED: stopped by a signal after a finding; reproducers in ${work}/artifacts:" >&2
      ls -l "${work}/artifacts" >&2
      exit 1
    fi
    if [[ -n "${work}" ]]; then rm -rf "${work}"; fi
    exit "$1"
  }
  trap 'on_signal 129' HUP
  trap 'on_signal 130' INT
  trap 'on_signal 143' TERM
  work="$(mktemp -d "${TMPDIR:-/tmp}/eacik-fuzz.XXXXXX")"
  keep=0
fi
corpus="${work}/corpus"
artifacts="${work}/artifacts"
mkdir -p "${corpus}" "${artifacts}"
# Seeds: the committed corpus and the shipped models, read at run time (models/ may change).
seed() { if [[ ! -e "$2" ]]; then cp "$1" "$2"; fi; }
for s in "${root}"/fuzz/corpus/*; do seed "${s}" "${corpus}/$(basename "${s}")"; done
shopt -s nullglob
models=("${root}"/models/*.urdf)
shopt -u nullglob
for m in "${models[@]}"; do seed "${m}" "${corpus}/model_$(basename "${m}")"; done
count() { find "$1" -type f | wc -l; }
echo "seeds: $(count "${corpus}") files in ${corpus} (${#models[@]} from models/)"

# URDF tokens for the mutator (urdfdom and TinyXML are not instrumented, so coverage alone
# would learn the grammar slowly).
dict="${work}/urdf.dict"
cat >"${dict}" <<'EOF'
"<robot name=\"r\">"
"</robot>"
"<link name=\""
"</link>"
"<joint name=\""
"</joint>"
"\"/>"
"\">"
" type=\"revolute\""
" type=\"continuous\""
" type=\"prismatic\""
" type=\"fixed\""
" type=\"floating\""
" type=\"planar\""
"<parent link=\""
"<child link=\""
"<origin xyz=\""
" rpy=\""
"<axis xyz=\""
"<limit"
" lower=\""
" upper=\""
" effort=\""
" velocity=\""
"<mimic joint=\""
" multiplier=\""
" offset=\""
"<dynamics damping=\"1\" friction=\"0\"/>"
"<calibration rising=\"0\"/>"
"<safety_controller k_velocity=\"1\"/>"
"<material name=\"m\"><color rgba=\"1 0 0 1\"/></material>"
"<visual><geometry><box size=\"1 1 1\"/></geometry></visual>"
"<inertial><mass value=\"1\"/></inertial>"
"base_link"
"left_tool"
"right_tool"
"0 0 0"
"0 0 1"
"1e308"
"-1.7976931348623157e308"
"1e200"
"1e155"
"1e-200"
"3e-8"
"1e-15"
"4.9e-324"
"3.14159265358979"
"-0"
"nan"
"inf"
EOF

log="${work}/fuzz.log"
echo "fuzzing for ${seconds} s; log ${log}"
cd "${work}"  # -jobs/-fork write their fuzz-*.log files to the current directory
set +e
UBSAN_OPTIONS="print_stacktrace=1:${UBSAN_OPTIONS:-}" \
  "${fuzzer}" -max_total_time="${seconds}" -timeout=10 -rss_limit_mb=2048 -dict="${dict}" \
  -artifact_prefix="${artifacts}/" -print_final_stats=1 "$@" "${corpus}" 2>&1 | tee "${log}"
status=${PIPESTATUS[0]}
set -e

# Executions: the final stats line, else (crash, fork mode) the last status line "#N ...".
execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "${log}" | tail -n 1)"
if [[ -z "${execs}" ]]; then
  execs="$(grep -oE '^#[0-9]+' "${log}" | tail -n 1 | tr -d '#')"
fi
echo "executions: ${execs:-unknown}"
echo "corpus: $(count "${corpus}") files, $(du -sb "${corpus}" | cut -f1) bytes"

findings=0
if [[ ${status} -ne 0 ]]; then findings=1; fi
if grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|libFuzzer)|runtime error:|fuzz_urdf finding:' "${log}"; then
  findings=1
fi
if [[ -n "$(ls -A "${artifacts}")" ]]; then findings=1; fi
if [[ ${findings} -ne 0 ]]; then
  echo "FAILED: libFuzzer exit status ${status}; reproducers in ${artifacts}:" >&2
  ls -l "${artifacts}" >&2
  exit 1
fi
echo "OK: no crash, leak or sanitizer report"
if [[ ${keep} -eq 0 ]]; then rm -rf "${work}"; fi
