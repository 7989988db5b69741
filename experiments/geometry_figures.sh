#!/usr/bin/env bash
# The geometry generator's figures (issue 6 "Figures"; results in docs/results.md, "Geometry generator F"), on
# SYNTHETIC scan sets: for each template, synth -> prepare -> train the small geometry config -> eval
# reconstruction (held-out error beside the data-data nearest-neighbour distance, with a UV heat map),
# part-control (resampling from the prior and from the data statistics) and class-samples.
# Usage (from the repository root, after building):
#   experiments/geometry_figures.sh                      # both templates, 200 subjects
#   TEMPLATES=builtin SUBJECTS=200 experiments/geometry_figures.sh
# Environment: HF (the binary, default ./build/headforge), OUT (work folder, default /tmp/geometry_figures),
# SUBJECTS (default 200), TEMPLATES (default "builtin ../shared/data/ict-facekit"), SEED (default 1),
# TRAIN_ARGS (extra key=value overrides for headforge train), FIGURES (PNG folder, default docs/figures).
set -euo pipefail
HF=${HF:-./build/headforge}
OUT=${OUT:-/tmp/geometry_figures}
SUBJECTS=${SUBJECTS:-200}
TEMPLATES=${TEMPLATES:-"builtin ../shared/data/ict-facekit"}
SEED=${SEED:-1}
TRAIN_ARGS=${TRAIN_ARGS:-}
FIGURES=${FIGURES:-docs/figures}
mkdir -p "$OUT" "$FIGURES"
for t in $TEMPLATES; do
  name=$(basename "$t")
  work="$OUT/$name"
  mkdir -p "$work"
  echo "== $name: synth $SUBJECTS subjects" >&2
  [ -f "$work/scans/manifest.yaml" ] || /usr/bin/time -f "synth %e s" "$HF" synth --template "$t" --subjects "$SUBJECTS" --res 32 --seed "$SEED" --out "$work/scans"
  [ -f "$work/data.h5" ] || /usr/bin/time -f "prepare %e s" "$HF" prepare --scans "$work/scans" --out "$work/data.h5" --res 32
  if [ ! -f "$work/run/checkpoints/latest.h5" ]; then
    # shellcheck disable=SC2086
    /usr/bin/time -f "train %e s" "$HF" train configs/small/geometry.yaml data="$work/data.h5" --out "$work/run" --quiet $TRAIN_ARGS
  fi
  ckpt="$work/run/checkpoints/latest.h5"
  "$HF" eval reconstruction --geometry "$ckpt" --data "$work/data.h5" --json \
    --error-map "$FIGURES/geometry_error_uv_$name.png" > "$work/reconstruction.json"
  "$HF" eval part-control --geometry "$ckpt" --data "$work/data.h5" --samples 16 --json > "$work/part_control_prior.json"
  "$HF" eval part-control --geometry "$ckpt" --data "$work/data.h5" --samples 16 --resample-from data --json \
    > "$work/part_control_data.json"
  "$HF" eval class-samples --geometry "$ckpt" --data "$work/data.h5" --samples 32 --json > "$work/class_samples.json"
  echo "== $name: results in $work/*.json" >&2
done
