#!/bin/bash
# Time to generate one complete head (issue 14's figure; docs/results.md) at each resolution each pipeline reaches,
# with untrained weights (`train --random-init`: speed does not depend on the weights): the small pipeline (64, 256)
# and the paper-size one (512, 1024; 4096 is extrapolated, see below). Per head: the whole `generate` process
# (loading every network, F, G, the translators, SR, normals, the maps, preview.png, head.glb) by /usr/bin/time -v,
# and generate --verbose's per-step breakdown, with the machine's load beside each.
#   bash experiments/pipeline_timing.sh [WORKDIR] [small|paper|tiles|all]      (default /tmp/pipeline-timing, all;
#   tiles: only the 4k networks' one-tile timing, on a paper pipeline WORKDIR/paper already written)
# The paper pipeline at 4096² runs RRDBNet (23 blocks) over 3 x 64 input tiles of 128² (~110 TFLOP, an hour or more
# on 2 cores): by default it is not run; the script times one tile of the 4k network (`maps upscale` on a 128² map, pad
# 10 as the pipeline runs it) and the figure extrapolates level 2 as 3 x 64 x that. PAPER_4K_FULL=1 runs it.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
H="$ROOT/build/headforge"
W="${1:-/tmp/pipeline-timing}"
WHAT="${2:-all}"
mkdir -p "$W"
cd "$W"
timed() {  # timed LABEL CMD...: wall time and peak RSS of CMD, its stderr kept, with the load before it
  local label="$1"
  shift
  echo "== $label ($(uptime | sed 's/.*load/load/'))"
  /usr/bin/time -v "$@" 2> "$label.time" > "$label.out" || { cat "$label.time"; exit 1; }
  grep -E "^headforge: .*: .* s$" "$label.time" | sed 's/^headforge: [^:]*: /   /' || true
  grep -E "User time|System time|Elapsed \(wall|Maximum resident" "$label.time"
}
pipeline() {  # pipeline SIZE RES...
  local size="$1"
  shift
  [ -f "$size/pipeline.yaml" ] || timed "$size-random-init" "$H" train "$ROOT/configs/$size/pipeline.yaml" \
    --random-init --out "$size" --quiet
  for r in "$@"; do
    rm -rf "head-$size-$r"
    timed "generate-$size-$r" "$H" generate --pipeline "$size" --out "head-$size-$r" --seed 1 --texture-res "$r" --verbose
  done
}
if [ "$WHAT" = small ] || [ "$WHAT" = all ]; then pipeline small 64 256; fi
if [ "$WHAT" = paper ] || [ "$WHAT" = all ]; then
  if [ "${PAPER_4K_FULL:-0}" = 1 ]; then pipeline paper 512 1024 4096; else pipeline paper 512 1024; fi
fi
if [ "$WHAT" = paper ] || [ "$WHAT" = tiles ] || [ "$WHAT" = all ]; then
  # One 128² input tile through each 4k network (a 128² map is one tile; the pad is clipped at its border, so this is
  # a lower bound of an inner tile's 148² padded work: the figure scales it by (148/128)²).
  python3 - <<'PY'
import random, struct, zlib
def png(path, channels):  # an 8-bit 128x128 PNG of seeded noise: the cost does not depend on the content
    random.seed(1)
    raw = b"".join(b"\0" + bytes(random.randrange(256) for _ in range(128 * channels)) for _ in range(128))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    colour = 2 if channels == 3 else 0
    open(path, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 128, 128, 8, colour, 0, 0, 0))
                           + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))
png("tile_rgb.png", 3)
png("tile_grey.png", 1)
PY
  timed "tile-4k-colour" "$H" maps upscale --weights paper/superres_4k_colour/checkpoints/latest.h5 \
    --in tile_rgb.png --out tile_rgb_x4.png
  timed "tile-4k-data" "$H" maps upscale --weights paper/superres_4k_data/checkpoints/latest.h5 \
    --in tile_grey.png --out tile_grey_x4.png
fi
