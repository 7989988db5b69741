#!/bin/bash
# Super-resolution's figures (issue 13; docs/results.md, docs/performance.md), on SYNTHETIC data and random weights:
#  1. quality: the small config (RRDBNet 2 blocks, nf 16, gc 8, x4 16² -> 64²) trained on C of 200 synthetic subjects
#     at 64², then PSNR / SSIM on the held-out split against bicubic (eval superres), with the tile seams at pad 10;
#  2. speed: RRDBNet at paper size (23 blocks, nf 64, gc 32) and SRVGGNetCompact at realesr-general-x4v3's size
#     (nf 64, 32 convs), random weights shared with PyTorch through scripts/convert_weights.py: the first TILES tiles
#     of 256² and 1024² inputs timed by headforge-superres-bench beside bench/superres_torch.py --max-tiles (same
#     network, tiles and pad, one after the other) and extrapolated to the whole map; the peak memory of `maps
#     upscale` by /usr/bin/time -v; the machine's FP32 peak (../shared/bench/torch_ref/peak_flops.cpp).
#   bash experiments/superres_figures.sh [WORKDIR] [quality|speed|all]      (default /tmp/superres-figures, all)
# Needs the headforge and headforge-superres-bench targets built. RRDBNet's 1024 -> 4096 is ~37 TFLOP (~48 with the
# tiles' padding, ~45 min on 2 idle cores): only its first TILES tiles are timed; RRDB_4K_FULL=1 also runs `maps
# upscale` on all of it.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
H="$ROOT/build/headforge"
PY=/usr/bin/python3
W="${1:-/tmp/superres-figures}"
WHAT="${2:-all}"
TILE="${TILE:-128}"
TILES="${TILES:-4}"  # tiles timed a network and size (0: all)
PAD="${PAD:-10}"
mkdir -p "$W"
cd "$W"
timed() {  # timed LABEL CMD...: wall time and peak RSS of CMD, with the load
  local label="$1"
  shift
  echo "== $label ($(uptime | sed 's/.*load/load/'))"
  /usr/bin/time -v "$@" 2> "$label.time" > "$label.out" || { cat "$label.time"; exit 1; }
  cat "$label.out"
  grep -E "Elapsed \(wall|Maximum resident" "$label.time"
}

if [ "$WHAT" = quality ] || [ "$WHAT" = all ]; then
  if [ ! -f data.h5 ]; then  # (a link to an existing dataset made by the same two commands is taken as it is)
    [ -d scans ] || "$H" synth --subjects 200 --res 64 --seed 1 --out scans --quiet
    "$H" prepare --scans scans --out data.h5 --res 64 --quiet
  fi
  [ -f sr/checkpoints/latest.h5 ] || timed train "$H" train "$ROOT/configs/small/superres.yaml" data=data.h5 --out sr --quiet
  "$H" eval superres --weights sr/checkpoints/latest.h5 --data data.h5 --split test --tile 4 --tile-pad 10
  "$H" eval superres --weights sr/checkpoints/latest.h5 --data data.h5 --split test --tile 4 --tile-pad 40
fi

if [ "$WHAT" = speed ] || [ "$WHAT" = all ]; then
  # The probe as its README builds it, its AVX-512 part compiled for that target and run only where the CPU has it
  # (a Zen 3 VM has AVX2 only and the unguarded probe does not compile with -march=native there).
  if [ ! -x peak_flops ]; then
    sed -e 's/__attribute__((noinline)) float fma512/__attribute__((noinline, target("avx512f"))) float fma512/' \
      -e 's/  add("fma_avx512_\(.\)t_gflops", fma_gflops(\(.\), true));/  if (__builtin_cpu_supports("avx512f")) add("fma_avx512_\1t_gflops", fma_gflops(\2, true));/' \
      "$ROOT/../shared/bench/torch_ref/peak_flops.cpp" > peak_flops.cpp
    g++ -O3 -march=native -fopenmp -I/usr/include/eigen3 -I/usr/include/x86_64-linux-gnu/openblas-pthread peak_flops.cpp \
      -o peak_flops -lopenblas
  fi
  timed peak ./peak_flops
  for net in rrdbnet srvgg; do
    [ -f $net.pth ] || $PY "$ROOT/bench/superres_torch.py" --net $net --size 8 --save-weights $net.pth
    [ -f $net.h5 ] || $PY "$ROOT/scripts/convert_weights.py" --kind real-esrgan $net.pth $net.h5
  done
  # Time: the same first TILES tiles (row-major) of a 256² and a 1024² input on both sides, in one run, and the
  # extrapolation to every tile (labelled so in the JSON); 256² at tile 128 is 4 tiles, so all of it by default.
  for net in srvgg rrdbnet; do
    for size in 256 1024; do
      timed "hf_${net}_$size" "$ROOT/build/headforge-superres-bench" --weights $net.h5 --size $size --tile $TILE \
        --pad $PAD --max-tiles "$TILES"
      timed "torch_${net}_$size" env BENCH_THREADS=2 $PY "$ROOT/bench/superres_torch.py" --net $net --size $size \
        --tile $TILE --pad $PAD --weights $net.pth --max-tiles "$TILES"
    done
  done
  # Peak memory of the verb itself (uniform noise, 16-bit RGB PNG in and out): srvgg 1024 -> 4096 whole (a 4096²
  # output), RRDBNet 256 -> 1024 whole (its tiles' working set is the same at 4096; RRDB_4K_FULL=1 runs that too).
  for size in 256 1024; do
    [ -f in$size.png ] || oiiotool --pattern noise:type=uniform:min=0:max=1 ${size}x$size 3 -d uint16 -o in$size.png
  done
  timed mem_srvgg_256 "$H" maps upscale --weights srvgg.h5 --in in256.png --out out_srvgg_256.png --tile $TILE \
    --tile-pad $PAD
  timed mem_rrdbnet_256 "$H" maps upscale --weights rrdbnet.h5 --in in256.png --out out_rrdbnet_256.png --tile $TILE \
    --tile-pad $PAD
  timed mem_srvgg_1024 "$H" maps upscale --weights srvgg.h5 --in in1024.png --out out_srvgg_1024.png --tile $TILE \
    --tile-pad $PAD
  if [ "${RRDB_4K_FULL:-0}" = 1 ]; then
    timed mem_rrdbnet_1024 "$H" maps upscale --weights rrdbnet.h5 --in in1024.png --out out_rrdbnet_1024.png \
      --tile $TILE --tile-pad $PAD
  fi
fi
