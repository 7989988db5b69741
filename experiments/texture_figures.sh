#!/usr/bin/env bash
# The texture generator's figures (issue 11 "Figures"; results in docs/results.md, "Texture generator G"), on a
# SYNTHETIC scan set of the built-in template at 64^2: synth -> prepare --res 64 -> train the small geometry config
# (F) -> train the small texture config conditioned on F and unconditioned -> eval texture-gaps of both (the group
# gap, ethnicity g6 minus g1, and the beard gap, male minus female, beside the dataset's own), and the sample grids
# (real M and H beside G_ema's) copied to docs/figures.
# Usage (from the repository root, after building):
#   experiments/texture_figures.sh
#   GEO_ARGS="train.epochs=0 train.steps=56" TEX_ARGS="train.epochs=0 train.steps=120" experiments/texture_figures.sh
# Environment: HF (binary, default ./build/headforge), OUT (work folder, default /tmp/texture_figures), SUBJECTS
# (default 200), SEED (1), GEO_ARGS / TEX_ARGS (extra key=value overrides of the two trainings), COUNT (heads per
# class, default 64), FIGURES (PNG folder, default docs/figures), THREADS (HEADFORGE_THREADS of the trainings, 2).
set -euo pipefail
HF=${HF:-./build/headforge}
OUT=${OUT:-/tmp/texture_figures}
SUBJECTS=${SUBJECTS:-200}
SEED=${SEED:-1}
GEO_ARGS=${GEO_ARGS:-}
TEX_ARGS=${TEX_ARGS:-}
COUNT=${COUNT:-64}
FIGURES=${FIGURES:-docs/figures}
THREADS=${THREADS:-2}
mkdir -p "$OUT" "$FIGURES"
[ -f "$OUT/scans/manifest.yaml" ] || "$HF" synth --subjects "$SUBJECTS" --res 64 --seed "$SEED" --out "$OUT/scans" --quiet
[ -f "$OUT/data.h5" ] || "$HF" prepare --scans "$OUT/scans" --out "$OUT/data.h5" --res 64 --quiet
if [ ! -f "$OUT/geo/checkpoints/latest.h5" ]; then
  # shellcheck disable=SC2086
  HEADFORGE_THREADS=$THREADS "$HF" train configs/small/geometry.yaml data="$OUT/data.h5" --out "$OUT/geo" --quiet $GEO_ARGS
fi
geo="$OUT/geo/checkpoints/latest.h5"
for c in zg none; do
  if [ ! -f "$OUT/tex_$c/checkpoints/latest.h5" ]; then
    extra=""
    [ "$c" = zg ] && extra="geometry=$geo"
    # shellcheck disable=SC2086
    /usr/bin/time -f "train texture ($c) %e s" env HEADFORGE_THREADS=$THREADS "$HF" train configs/small/texture.yaml \
      data="$OUT/data.h5" model.conditioning=$c $extra --out "$OUT/tex_$c" --quiet $TEX_ARGS
  fi
  "$HF" eval texture-gaps --texture "$OUT/tex_$c/checkpoints/latest.h5" --geometry "$geo" --data "$OUT/data.h5" \
    --count "$COUNT" --json > "$OUT/gaps_$c.json"
  grid=$(ls "$OUT/tex_$c"/samples-*.png | sort -V | tail -1)
  cp "$grid" "$FIGURES/texture_samples_$c.png"
done
echo "== results in $OUT/gaps_{zg,none}.json, grids in $FIGURES/texture_samples_{zg,none}.png" >&2
