#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, -DHEADFORGE_FUZZ=ON, folder build-fuzz/) and runs each for N executions from
# its committed seed corpus (fuzz/corpus/<target>/; new inputs go to a scratch copy, the seeds stay as committed).
#   bash scripts/fuzz.sh [--runs N] [--max-time S] [--only TARGET] [--no-build]
# Default N = 1000000; --max-time S stops each target after S seconds if N is not reached (libFuzzer's
# -max_total_time; 0, the default, sets no limit). Prints, per target, libFuzzer's "Done N runs in S second(s)"
# line; exits 1 when a target finds a crash, a sanitizer report or a leak (its reproducer is left in
# build-fuzz/findings/).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs=1000000
only=""
max_time=0
build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --max-time) max_time="$2"; shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
out="$root/build-fuzz"
if [ "$build" = 1 ]; then
  bash "$root/scripts/setup.sh" --fuzz --no-build
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  CC=clang CXX=clang++ cmake -S "$root" -B "$out" -DCMAKE_BUILD_TYPE=Release -DHEADFORGE_FUZZ=ON "${launcher[@]}" >/dev/null
  cmake --build "$out" --target fuzz_all -j "$(nproc 2>/dev/null || echo 2)"
fi
mkdir -p "$out/findings"
# The loaders run on one thread; an OpenMP pool per process only costs start-up time (30 times fewer executions/s).
export OMP_NUM_THREADS=1
# The tests' suppressions: OpenMesh, OpenImageIO and the OpenMP runtime keep allocations they never free, per process.
export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp"
status=0
for target in config manifest mesh checkpoint; do
  [ -z "$only" ] || [ "$only" = "$target" ] || continue
  scratch="$(mktemp -d)"
  log="$out/fuzz_$target.log"
  echo "fuzz_$target: $runs runs from fuzz/corpus/$target ($(uptime | sed 's/.*load/load/'))"
  # -timeout: one input may take 10 s (a slow input is a finding too); -rss_limit_mb: 2 GiB.
  t0=$SECONDS
  if "$out/fuzz/fuzz_$target" -runs="$runs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -max_total_time="$max_time" \
       -artifact_prefix="$out/findings/$target-" "$scratch" "$root/fuzz/corpus/$target" >"$log" 2>&1; then
    grep -E '^Done [0-9]+ runs' "$log" || tail -3 "$log"
  else
    echo "fuzz_$target: FAILED, see $log"; tail -30 "$log"; status=1
  fi
  grep -E 'stat::number_of_executed_units|stat::average_exec_per_sec|stat::peak_rss_mb' "$log" || true
  echo "fuzz_$target: $((SECONDS - t0)) s wall ($(uptime | sed 's/.*load/load/'))"
  rm -rf "$scratch"
done
exit "$status"
