#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan + libFuzzer, the libraries instrumented
# too) in one tree and runs each for SECONDS (default 60) over its checked-in seed corpus, the
# targets side by side (one core each):
#   fuzz_scenario  the scenario loader and the --set parser      corpus: tests/fuzz/corpus/
#   fuzz_cli       the CLI option parsers (apps/cli_args.c)      corpus: tests/fuzz/corpus_cli/
# Fails on any crash, leak, timeout (10 s per input), out-of-memory (2 GiB) or UB report.
# Prints one summary line per target: "fuzz TARGET: N executions in S s, ...".
#   tests/fuzz/run.sh [SECONDS] [TARGET...]    (default: both targets)
#   env: SUBSIM_FUZZ_BUILD (the tree, default build-fuzz), CC, CXX (default clang, clang++), JOBS
# scripts/test.sh runs it for 60 s; a longer local run: tests/fuzz/run.sh 600 fuzz_cli
set -euo pipefail
secs=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scenario fuzz_cli)
src=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${SUBSIM_FUZZ_BUILD:-$src/build-fuzz}
cc=${CC:-clang}
cxx=${CXX:-clang++}
if ! command -v "$cc" >/dev/null; then
  echo "run.sh: $cc not found (apt-get install clang libclang-rt-14-dev)" >&2
  exit 2
fi
# SUBSIM_WERROR=OFF: the project is kept warning-free with gcc (its normal compiler); clang
# warns where gcc does not (NAN/INFINITY are float in glibc's math.h -> -Wdouble-promotion;
# `omp simd` loops it cannot vectorise under the sanitizers -> -Wpass-failed). This tree is for
# finding crashes, not warnings.
san="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -Wno-pass-failed"
t0=$(date +%s)
mkdir -p "$build"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="$cc" \
  -DCMAKE_CXX_COMPILER="$cxx" -DBUILD_SHARED_LIBS=OFF -DSUBSIM_FUZZ=ON -DSUBSIM_WERROR=OFF -DCMAKE_C_FLAGS="$san" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log" >&2; exit 2; }
cmake --build "$build" --target "${targets[@]}" -j"${JOBS:-2}" >"$build/build.log" 2>&1 ||
  { tail -n 40 "$build/build.log" >&2; exit 2; }
echo "run.sh: built ${targets[*]} in $(( $(date +%s) - t0 )) s"

corpus_of() {
  case "$1" in
    fuzz_scenario) echo "$src/tests/fuzz/corpus" ;;
    fuzz_cli) echo "$src/tests/fuzz/corpus_cli" ;;
    *) echo "run.sh: unknown target $1" >&2; exit 2 ;;
  esac
}

pids=()
for t in "${targets[@]}"; do
  corpus=$(corpus_of "$t")
  work="$build/fuzz-run/$t"
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts"
  # new inputs go to $work/corpus (the checked-in corpus is only read)
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$build/tests/$t" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
    -max_len=16384 -print_final_stats=1 -artifact_prefix="$work/artifacts/" \
    "$work/corpus" "$corpus" >"$work/log" 2>&1 &
  pids+=($!)
done

status=0
for k in "${!targets[@]}"; do
  t=${targets[$k]}
  work="$build/fuzz-run/$t"
  set +e
  wait "${pids[$k]}"
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$' || true)
  took=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$work/log" | grep -o 'in [0-9]*' | grep -o '[0-9]*' || true)
  cov=$(grep -o 'cov: [0-9]*' "$work/log" | tail -n 1 | grep -o '[0-9]*' || true)
  if [ "$rc" -ne 0 ] || [ -n "$(ls -A "$work/artifacts")" ]; then
    tail -n 40 "$work/log"
    echo "fuzz $t: FAILED (exit code $rc) after ${execs:-?} executions; artifacts in $work/artifacts:" >&2
    ls -l "$work/artifacts" >&2
    status=1
  else
    echo "fuzz $t: ${execs:-?} executions in ${took:-$secs} s, coverage ${cov:-?} edges, no crash, leak, timeout or UB (log: $work/log)"
  fi
done
exit $status
