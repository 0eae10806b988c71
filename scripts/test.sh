#!/usr/bin/env bash
# The test command (README and CI): install what is missing, then
#   1. build the release tree (build/) and the ASan+UBSan tree (build-asan/);
#   2. run the whole CTest suite in build/, and the tests not labelled slow in build-asan/;
#   3. fuzz: build both libFuzzer targets with clang (build-fuzz/) and run each for
#      SUBSIM_FUZZ_SECONDS (default 60) side by side (tests/fuzz/run.sh);
#   4. valgrind memcheck of the tests not labelled slow in build/, their subsim CLI children
#      included, with the smaller workload SUBSIM_TEST_SCALE=quick (scripts/memcheck.sh).
# Any failure (a test, a fuzz crash/leak/timeout/UB, a memcheck error or definite leak) makes
# it exit 1, after every stage has run. The last lines are a summary with the time of each stage.
#   env: SUBSIM_FUZZ_SECONDS=0 or SUBSIM_MEMCHECK=0 skip stage 3 or 4 (local use only)
set -euo pipefail
SUBSIM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
. "$SUBSIM_ROOT/scripts/deps.sh"
subsim_install_deps

status=0
summary=()
# stage NAME COMMAND...: runs it, records "NAME: ok|FAILED, N s"
stage() {
  local name="$1"; shift
  local t0 rc
  t0=$(date +%s)
  echo "== $name =="
  set +e
  "$@"
  rc=$?
  set -e
  local dt=$(( $(date +%s) - t0 ))
  if [ "$rc" -eq 0 ]; then
    summary+=("$(printf '%-34s ok      %4d s' "$name" "$dt")")
  else
    summary+=("$(printf '%-34s FAILED  %4d s' "$name" "$dt")")
    status=1
  fi
  return 0
}

build_all() {
  mkdir -p "$SUBSIM_ROOT/build" "$SUBSIM_ROOT/build-asan"
  subsim_build build -DCMAKE_BUILD_TYPE=Release &&
    subsim_build build-asan -DCMAKE_BUILD_TYPE=Debug -DSUBSIM_SANITIZE=ON
}
tests_release() {
  ctest --test-dir "$SUBSIM_ROOT/build" --output-on-failure -j "$(nproc)"
}
tests_asan() {
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir "$SUBSIM_ROOT/build-asan" --output-on-failure -j "$(nproc)" -LE slow
}
fuzz() {
  mkdir -p "$SUBSIM_ROOT/build-fuzz"
  SUBSIM_FUZZ_BUILD="$SUBSIM_ROOT/build-fuzz" bash "$SUBSIM_ROOT/tests/fuzz/run.sh" "${SUBSIM_FUZZ_SECONDS:-60}" |
    tee "$SUBSIM_ROOT/build-fuzz/fuzz.summary"
  return "${PIPESTATUS[0]}"
}
memcheck() {
  bash "$SUBSIM_ROOT/scripts/memcheck.sh" "$SUBSIM_ROOT/build" | tee "$SUBSIM_ROOT/build/memcheck.summary"
  return "${PIPESTATUS[0]}"
}

t_start=$(date +%s)
stage "build (release, ASan+UBSan)" build_all
if [ "$status" -eq 0 ]; then
  stage "tests: release build" tests_release
  stage "tests: ASan + UBSan build" tests_asan
  if [ "${SUBSIM_FUZZ_SECONDS:-60}" != 0 ]; then stage "fuzz: both targets (clang)" fuzz; fi
  if [ "${SUBSIM_MEMCHECK:-1}" != 0 ]; then stage "valgrind memcheck (quick scale)" memcheck; fi
fi
echo "== summary =="
for s in "${summary[@]}"; do echo "  $s"; done
if [ -f "$SUBSIM_ROOT/build-fuzz/fuzz.summary" ] && [ "${SUBSIM_FUZZ_SECONDS:-60}" != 0 ]; then
  grep '^fuzz ' "$SUBSIM_ROOT/build-fuzz/fuzz.summary" | sed 's/ (log: .*//; s/^/  /' || true
fi
if [ -f "$SUBSIM_ROOT/build/memcheck.summary" ] && [ "${SUBSIM_MEMCHECK:-1}" != 0 ]; then
  grep '^memcheck: [0-9]' "$SUBSIM_ROOT/build/memcheck.summary" | sed 's/^/  /' || true
fi
echo "  total $(( $(date +%s) - t_start )) s: $([ "$status" -eq 0 ] && echo PASSED || echo FAILED)"
exit $status
