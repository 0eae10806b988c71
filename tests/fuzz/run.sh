#!/usr/bin/env bash
# Builds the libFuzzer target of the scenario loader with clang (ASan + UBSan + libFuzzer) in its
# own tree and runs it for SECONDS (default 60) over the checked-in seed corpus. Fails on any
# crash, leak, timeout, out-of-memory or UB report (libFuzzer exits non-zero).
#   tests/fuzz/run.sh [SECONDS]        env: SUBSIM_FUZZ_BUILD (default build-fuzz), CC, CXX, JOBS
set -euo pipefail
secs=${1:-60}
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${SUBSIM_FUZZ_BUILD:-$src/build-fuzz}
cc=${CC:-clang}
cxx=${CXX:-clang++}
if ! command -v "$cc" >/dev/null; then
  echo "run.sh: $cc not found (apt-get install clang)" >&2
  exit 2
fi
# SUBSIM_WERROR=OFF: the project is kept warning-free with gcc (its normal compiler); clang
# warns where gcc does not (NAN/INFINITY are float in glibc's math.h -> -Wdouble-promotion;
# `omp simd` loops it cannot vectorise under the sanitizers -> -Wpass-failed). This tree is for
# finding crashes, not warnings.
san="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -Wno-pass-failed"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="$cc" \
  -DCMAKE_CXX_COMPILER="$cxx" -DBUILD_SHARED_LIBS=OFF -DSUBSIM_FUZZ=ON -DSUBSIM_WERROR=OFF -DCMAKE_C_FLAGS="$san" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log" >&2; exit 2; }
cmake --build "$build" --target fuzz_scenario -j"${JOBS:-2}"
work="$build/fuzz-run"
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
set +e
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  "$build/tests/fuzz_scenario" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
  -max_len=16384 -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
  "$work/corpus" "$src/tests/fuzz/corpus" >"$work/log" 2>&1
rc=$?
set -e
tail -n 25 "$work/log"
execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$' || true)
echo "run.sh: ${secs} s, ${execs:-?} executions, exit code $rc (log: $work/log)"
if [ "$rc" -ne 0 ] || [ -n "$(ls -A "$work/artifacts")" ]; then
  echo "run.sh: FAILED: crash/leak/timeout artifacts in $work/artifacts:" >&2
  ls -l "$work/artifacts" >&2
  exit 1
fi
