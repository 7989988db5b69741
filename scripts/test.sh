#!/usr/bin/env bash
# Builds (via setup.sh) and runs the whole test suite with CTest.
#   bash scripts/test.sh              Release build in build/
#   bash scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ "${1:-}" = "--sanitize" ]; then
  build_dir="$root/build-asan"
  bash "$root/scripts/setup.sh" --sanitize --build-dir "$build_dir"
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
else
  build_dir="$root/build"
  bash "$root/scripts/setup.sh" --build-dir "$build_dir"
fi
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc 2>/dev/null || echo 2)"
