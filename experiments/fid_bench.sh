#!/usr/bin/env bash
# The FID Inception's feature time beside PyTorch (issue 15; docs/evaluation.md "Cost"): N random 256² PNGs, then
# ROUNDS rounds of pytorch-fid's network on torchvision (scripts/inception_reference.py, float32, 2 threads, random
# weights of seed 7) and `headforge eval features --features random-inception --seed 7` (the same weights), with
# `uptime` before each, and the two feature matrices compared. Also times `eval fid` on the two .npy files (the
# low-rank route) and on their 2048-D statistics written as .npz (the eigen route).
# Usage (from the repository root, after building): N=32 ROUNDS=2 experiments/fid_bench.sh
set -euo pipefail
ROOT=$(pwd)
N=${N:-32}
ROUNDS=${ROUNDS:-2}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$TMP/img"
/usr/bin/python3 - "$TMP" "$N" <<'PY'
import sys, numpy as np, PIL.Image as I
rng = np.random.default_rng(0)
for i in range(int(sys.argv[2])):
    I.fromarray((rng.random((256, 256, 3)) * 255).astype(np.uint8)).save(f"{sys.argv[1]}/img/{i:04d}.png")
PY
for i in $(seq "$ROUNDS"); do
  echo "load: $(uptime)"
  /usr/bin/python3 - "$TMP" "$ROOT/scripts" <<'PY'
import glob, sys, time, numpy as np, torch, PIL.Image as I
sys.path.insert(0, sys.argv[2])
import inception_reference as ref
torch.set_num_threads(2)
net = ref.random_weights(ref.fid_inception_v3(), 7)
files = sorted(glob.glob(sys.argv[1] + "/img/*.png"))
t0 = time.time()
rows = []
with torch.no_grad():
    for k in range(0, len(files), 8):
        x = torch.stack([torch.from_numpy(np.asarray(I.open(f).convert("RGB"), dtype=np.float32) / 255).permute(2, 0, 1)
                         for f in files[k:k + 8]])
        rows.append(ref.pool3(net, x))
dt = time.time() - t0
np.save(sys.argv[1] + "/torch.npy", torch.cat(rows).numpy())
print(f"pytorch (torchvision, float32, 2 threads): {len(files)} images in {dt:.1f} s, {dt / len(files):.3f} s/image")
PY
  echo "load: $(uptime)"
  start=$(date +%s.%N)
  HEADFORGE_THREADS=2 "$ROOT/build/headforge" eval features --images "$TMP/img" --out "$TMP/hf.npy" \
    --features random-inception --seed 7 2>/dev/null >/dev/null
  end=$(date +%s.%N)
  echo "headforge eval features: $N images in $(echo "$end - $start" | bc) s (wall, including start-up and the weight fill)"
done
/usr/bin/python3 - "$TMP" <<'PY'
import sys, numpy as np
a, b = np.load(sys.argv[1] + "/torch.npy"), np.load(sys.argv[1] + "/hf.npy")
print(f"features: max |headforge - pytorch| = {np.abs(a - b).max():.3g} (largest value {np.abs(a).max():.3g})")
mu, sigma = a.mean(0).astype(np.float64), np.cov(a.astype(np.float64), rowvar=False)
np.savez(sys.argv[1] + "/stats.npz", mu=mu, sigma=sigma + np.eye(2048) * 1e-3)
PY
echo "load: $(uptime)"
for args in "$TMP/hf.npy $TMP/hf.npy" "$TMP/stats.npz $TMP/stats.npz"; do
  start=$(date +%s.%N)
  HEADFORGE_THREADS=2 "$ROOT/build/headforge" eval fid $args --json 2>/dev/null | grep -E '"fid"|trace_sqrt_method'
  end=$(date +%s.%N)
  echo "eval fid ${args##*/}: $(echo "$end - $start" | bc) s"
done
