#!/bin/bash
# The translators' figures of docs/results.md (issue 12), on SYNTHETIC data: 20 subjects at 64² (4 test), G_A with
# alphas 1.25 and 2.5 held out of training, G_C for 60 epochs; then eval skin-tone and eval edit-effect.
#   bash experiments/translator_figures.sh [WORKDIR]   (default /tmp/translator-figures; about 15 min on 2 quiet cores)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
H="$ROOT/build/headforge"
W="${1:-/tmp/translator-figures}"
mkdir -p "$W"
cd "$W"
[ -d scans ] || "$H" synth --out scans --subjects 20 --res 64 --seed 3 --quiet
[ -f data64.h5 ] || "$H" prepare --scans scans --out data64.h5 --res 64 --test-fraction 0.2 --quiet
[ -f ga/checkpoints/latest.h5 ] || "$H" train "$ROOT/configs/small/skin_tone.yaml" data=data64.h5 \
  'alpha.held_out=[1.25,2.5]' --out ga --quiet
[ -f gc/checkpoints/latest.h5 ] || "$H" train "$ROOT/configs/small/reflectance.yaml" data=data64.h5 \
  train.epochs=60 schedule.step_epochs=12 --out gc --quiet
"$H" eval skin-tone --model ga/checkpoints/latest.h5 --data data64.h5 --held-out 1.25,2.5 --split test
"$H" eval skin-tone --model ga/checkpoints/latest.h5 --data data64.h5 --held-out 1.25,2.5 --split train
for edit in "--erase beard --wrinkles 0" "--erase '' --wrinkles 3" "--erase beard --wrinkles 3"; do
  eval "\"$H\" eval edit-effect --model gc/checkpoints/latest.h5 --data data64.h5 $edit --out edit"
done
