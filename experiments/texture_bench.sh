#!/usr/bin/env bash
# The texture generator's step costs against PyTorch (docs/results.md, "Throughput and the R1 step against
# PyTorch"): the load, ../shared/bench/torch_ref/bench_stylegan2.py's nonfused variant, the load, headforge-bench's
# StyleGAN2 cases (StyleGAN2Step, StyleGAN2R1Step, StyleGAN2DRealStep), the load; back to back on one machine, 2 threads each. Run from the repository root after
# building; OUT (default /tmp/texture_bench) and TAG (default 1) name the outputs.
set -euo pipefail
OUT=${OUT:-/tmp/texture_bench}
TAG=${TAG:-1}
ROOT=$(pwd)
mkdir -p "$OUT"
uptime > "$OUT/load_$TAG.txt"
(cd ../shared/bench/torch_ref && BENCH_THREADS=2 BENCH_ITERS=5 BENCH_VARIANTS=nonfused /usr/bin/python3 bench_stylegan2.py) \
  > "$OUT/torch_$TAG.json"
uptime >> "$OUT/load_$TAG.txt"
HEADFORGE_THREADS=2 "$ROOT/build/headforge-bench" --benchmark_filter=StyleGAN2 --benchmark_format=json > "$OUT/hf_$TAG.json"
uptime >> "$OUT/load_$TAG.txt"
