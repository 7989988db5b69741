#!/usr/bin/env bash
# ComaStep beside PyTorch (issue 16; docs/performance.md "ComaStep"): ROUNDS rounds, each bench_coma.py with 2 torch
# threads (OpenBLAS's own pool as it comes, then OPENBLAS_NUM_THREADS=1, as ../shared/bench/torch_ref/README.md asks)
# then headforge-bench's ComaStep with 2 threads, all under /usr/bin/time -v for the peak RSS, `uptime` before each.
# Usage (from the repository root, after building headforge-bench): ROUNDS=3 experiments/coma_bench.sh > /tmp/coma.log
# PASSIVE=1 runs both sides with OMP_WAIT_POLICY=passive (libgomp's waiting threads sleep instead of spinning: both
# use libgomp, and on a machine loaded past its cores the spinning costs either side more than the step's work).
set -euo pipefail
if [ "${PASSIVE:-0}" = 1 ]; then export OMP_WAIT_POLICY=passive; fi
echo "OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-unset}"
ROOT=$(pwd)
ROUNDS=${ROUNDS:-3}
REF=$ROOT/../shared/bench/torch_ref
peak() { grep -E "Maximum resident set size" "$1" | awk '{print "peak_rss_kib " $NF}'; }
T=$(mktemp)
trap 'rm -f "$T"' EXIT
echo "load: $(uptime)"
# headforge's baseline: the same binary running no benchmark (its libraries and start-up)
/usr/bin/time -v "$ROOT/build/headforge-bench" --benchmark_filter=NONE_MATCHES >/dev/null 2>"$T" || true
echo "headforge-bench idle $(peak "$T")"
for i in $(seq "$ROUNDS"); do
  for ob in default 1; do
    echo "load: $(uptime)"
    if [ "$ob" = 1 ]; then export OPENBLAS_NUM_THREADS=1; else unset OPENBLAS_NUM_THREADS; fi
    (cd "$REF" && BENCH_THREADS=2 BENCH_ITERS=20 /usr/bin/time -v /usr/bin/python3 bench_coma.py 2>"$T")
    echo "torch OPENBLAS_NUM_THREADS=$ob $(peak "$T")"
    unset OPENBLAS_NUM_THREADS
  done
  echo "load: $(uptime)"
  HEADFORGE_THREADS=2 /usr/bin/time -v "$ROOT/build/headforge-bench" --benchmark_filter=ComaStep \
    --benchmark_repetitions=5 2>"$T" | grep -E "ComaStep"
  echo "headforge $(peak "$T")"
done
echo "load: $(uptime)"
