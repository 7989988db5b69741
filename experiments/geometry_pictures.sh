#!/usr/bin/env bash
# Pictures of a trained geometry generator F (docs/results.md, "Geometry generator F"): class-conditional heads
# (gender x age, one seed each; both views) and per-part editing (one head, then its nose and its chin resampled;
# front views), each tile a `generate --preview` render captioned with oiiotool.
# Usage (repository root, after building): experiments/geometry_pictures.sh CKPT OUT_PREFIX
#   writes OUT_PREFIX_classes.png and OUT_PREFIX_parts.png
# Environment: HF (default ./build/headforge), WORK (default /tmp/geometry_pictures), SEED (default 1).
set -euo pipefail
HF=${HF:-./build/headforge}
WORK=${WORK:-/tmp/geometry_pictures}
SEED=${SEED:-1}
CKPT=$1
PREFIX=$(realpath -m "$2")
FONT=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf  # fonts-dejavu-core (scripts/setup.sh)
rm -rf "$WORK"
mkdir -p "$WORK"
caption() {  # caption IN_PNG OUT_PNG TEXT: the preview (both views) with a line of text under it
  oiiotool --create 512x280 3 --fill:color=1,1,1 512x280+0+0 -o "$WORK/canvas.png"
  oiiotool "$1" "$WORK/canvas.png" --paste +0+0 --text:x=8:y=272:size=16:color=0,0,0:font="$FONT" "$3" -o "$2"
}
front_caption() {  # front_caption IN_PNG OUT_PNG TEXT: the front view only, captioned
  oiiotool --create 256x276 3 --fill:color=1,1,1 256x276+0+0 -o "$WORK/canvas_front.png"
  oiiotool "$1" --cut 256x256+0+0 "$WORK/canvas_front.png" --paste +0+0 \
    --text:x=6:y=270:size=13:color=0,0,0:font="$FONT" "$3" -o "$2"
}
tiles=()
for gender in female male; do
  for age in young adult old; do
    d="$WORK/$gender-$age"
    "$HF" generate --geometry "$CKPT" --class gender=$gender --class age=$age --seed "$SEED" --preview --out "$d"
    caption "$d/preview.png" "$d/tile.png" "gender=$gender age=$age (seed $SEED)"
    tiles+=("$d/tile.png")
  done
done
oiiotool "${tiles[@]}" --mosaic:pad=4 3x2 -o "${PREFIX}_classes.png"
base="$WORK/base"
"$HF" generate --geometry "$CKPT" --class gender=female --class age=adult --seed "$SEED" --preview --out "$base"
front_caption "$base/preview.png" "$base/tile.png" "a head (female, adult)"
tiles=("$base/tile.png")
for part in nose chin; do
  for s in 1 2; do
    d="$WORK/$part-$s"
    "$HF" generate --geometry "$CKPT" --from "$base/latent.yaml" --resample-part $part --seed $s --preview --out "$d"
    front_caption "$d/preview.png" "$d/tile.png" "its $part resampled (seed $s)"
    tiles+=("$d/tile.png")
  done
done
oiiotool "${tiles[@]}" --mosaic:pad=4 5x1 -o "${PREFIX}_parts.png"
echo "wrote ${PREFIX}_classes.png and ${PREFIX}_parts.png" >&2
