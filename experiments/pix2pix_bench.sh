#!/usr/bin/env bash
# The translators' step time beside PyTorch (issue 12; docs/results.md "Step time of U-Net + discriminator"): ROUNDS
# rounds, each the torch reference then headforge-bench's Pix2PixStep, with `uptime` before each, on the same machine.
# Usage (from the repository root, after building): ROUNDS=3 experiments/pix2pix_bench.sh > /tmp/p2p.log
set -euo pipefail
ROOT=$(pwd)
ROUNDS=${ROUNDS:-3}
for i in $(seq "$ROUNDS"); do
  echo "load: $(uptime)"
  (cd ../shared/bench/torch_ref && BENCH_THREADS=2 BENCH_ITERS=20 /usr/bin/python3 bench_pix2pix.py)
  echo "load: $(uptime)"
  HEADFORGE_THREADS=2 "$ROOT/build/headforge-bench" --benchmark_filter=Pix2PixStep --benchmark_min_time=5 2>&1 |
    grep -E "Pix2PixStep"
done
echo "load: $(uptime)"
