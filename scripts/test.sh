#!/usr/bin/env bash
# Builds (via setup.sh) and runs the whole test suite with CTest.
#   bash scripts/test.sh              Release build in build/
#   bash scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/
#   bash scripts/test.sh --sanitize-subset   the same, only the tests of parsing, I/O, checkpoints, the trainer and
#                                           the engine (HEADFORGE_TEST_SUBSET), in build-asan-subset/: .ci/run's step
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ "${1:-}" = "--sanitize" ] || [ "${1:-}" = "--sanitize-subset" ]; then
  if [ "$1" = "--sanitize" ]; then
    build_dir="$root/build-asan"
    bash "$root/scripts/setup.sh" --sanitize --build-dir "$build_dir"
  else
    build_dir="$root/build-asan-subset"
    bash "$root/scripts/setup.sh" --sanitize --test-subset --build-dir "$build_dir"
  fi
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
else
  build_dir="$root/build"
  bash "$root/scripts/setup.sh" --build-dir "$build_dir"
fi
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc 2>/dev/null || echo 2)"
