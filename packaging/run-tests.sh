#!/usr/bin/env bash
# The test command of the README: installs what is missing, builds, runs every test.
#   1. the release build's unit, CLI and GUI tests (GUI tests under a virtual X display)
#   2. the engine's non-GUI tests again under AddressSanitizer + UndefinedBehaviorSanitizer
#      (label `slow`: end-to-end runs whose code the engine tests already cover; release only)
# Each stage prints its time, so a CI log shows where the time goes.
# Usage: packaging/run-tests.sh [--no-asan]
set -euo pipefail
cd "$(dirname "$0")/.."
asan=1
[ "${1:-}" = "--no-asan" ] && asan=0

started=$SECONDS
stage_start=$SECONDS
stage() {
  echo "== $1 (previous stage $((SECONDS - stage_start)) s, total $((SECONDS - started)) s)"
  stage_start=$SECONDS
}

stage "packages"
bash packaging/setup-debian.sh
jobs=$(nproc)

stage "release build"
cmake --preset default >/dev/null
cmake --build --preset default -j "$jobs"
stage "release tests"
xvfb-run -a -s "-screen 0 1280x800x24" ctest --preset default -j "$jobs"

if [ "$asan" = 1 ]; then
  stage "sanitizer build (ASan + UBSan)"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  stage "sanitizer tests (non-GUI)"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --preset asan -j "$jobs"
fi
stage "all tests passed"
