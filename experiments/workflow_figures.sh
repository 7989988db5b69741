#!/usr/bin/env bash
# The artist workflow's contact sheets of docs/results.md ("The artist workflow", issue 14), from one `headforge demo`
# run: the four heads of different classes, the retone strip (five alphas), the edit before/after (the beard region
# erased from H), and, when ../shared/data is there, the real Lee Perry-Smith scan before/after its beard was erased,
# with the scan's CC BY 3.0 attribution and what was changed written on the figure (as experiments/skin_statistics.sh
# does). Tiled with OpenImageIO's oiiotool.
# Usage (repository root, after building): experiments/workflow_figures.sh
# Environment: HF (default ./build/headforge), WORK (default /tmp/workflow_figures: the demo's folder), DEMO_ARGS
# (extra demo flags, default none: the demo's own defaults), FIGURES (default docs/figures), REUSE=1 (keep an earlier
# demo in WORK instead of running it again).
set -euo pipefail
HF=${HF:-./build/headforge}
WORK=${WORK:-/tmp/workflow_figures}
FIGURES=${FIGURES:-docs/figures}
FONT=/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf  # fonts-dejavu-core (scripts/setup.sh)
mkdir -p "$FIGURES" "$WORK"
if [ "${REUSE:-0}" != 1 ] || [ ! -f "$WORK/demo/index.html" ]; then
  # shellcheck disable=SC2086
  "$HF" demo --out "$WORK/demo" ${DEMO_ARGS:-} | tee "$WORK/demo.txt"
fi
D="$WORK/demo"
T="$WORK/tiles"
rm -rf "$T"
mkdir -p "$T"
# One tile: a picture resized to 256x256 with a caption under it (white band 20 px); a grey map (H) as RGB.
tile() {  # tile IN OUT CAPTION
  local ch=()
  [ "$(oiiotool --info -v "$1" | grep -c 'channel list: Y')" = 1 ] && ch=(--ch 0,0,0)
  oiiotool "$1" "${ch[@]}" --resize 256x256 --create 256x276 3 --fill:color=1,1,1 256x276+0+0 --paste +0+0 \
    --text:x=4:y=271:size=13:color=0,0,0:font="$FONT" "$3" -d uint8 -o "$2"
}
i=0
for c in "adult female g1" "adult male g6" "old male g3" "young female g5"; do
  tile "$D/heads/head$i/preview.png" "$T/head$i.png" "$c"
  i=$((i + 1))
done
oiiotool "$T"/head0.png "$T"/head1.png "$T"/head2.png "$T"/head3.png --mosaic:pad=3 4x1 \
  -o "$FIGURES/workflow_heads.png"
strip=()
for a in 0.5 0.75 1 1.5 2.5; do
  tile "$D/retone/alpha_$a/preview.png" "$T/alpha_$a.png" "alpha $a"
  strip+=("$T/alpha_$a.png")
done
oiiotool "${strip[@]}" --mosaic:pad=3 5x1 -o "$FIGURES/workflow_retone.png"
tile "$D/heads/head1/preview.png" "$T/edit_before.png" "before"
tile "$D/edit/head1_no_beard/preview.png" "$T/edit_after.png" "beard region erased from H"
tile "$D/heads/head1/maps/detail_H.png" "$T/h_before.png" "H before"
tile "$D/edit/head1_no_beard/maps/detail_H.png" "$T/h_after.png" "H after"
oiiotool "$T/edit_before.png" "$T/edit_after.png" "$T/h_before.png" "$T/h_after.png" --mosaic:pad=3 4x1 \
  -o "$FIGURES/workflow_edit.png"
R="$D/real_scan"
if [ -d "$R/head_no_beard" ]; then
  tile "$R/head/preview.png" "$T/real_before.png" "real scan"
  tile "$R/head_no_beard/preview.png" "$T/real_after.png" "beard erased"
  tile "$R/head/three_quarter.png" "$T/real_before_q.png" "real scan"
  tile "$R/head_no_beard/three_quarter.png" "$T/real_after_q.png" "beard erased"
  tile "$R/head/maps/detail_H.png" "$T/real_h_before.png" "H (Sobel of C)"
  tile "$R/head_no_beard/maps/detail_H.png" "$T/real_h_after.png" "H, mask erased"
  oiiotool "$T/real_before.png" "$T/real_after.png" "$T/real_before_q.png" "$T/real_after_q.png" \
    "$T/real_h_before.png" "$T/real_h_after.png" --mosaic:pad=3 6x1 -o "$T/real.png"
  # The attribution (CC BY 3.0) and what was changed, under the pictures.
  oiiotool "$T/real.png" --create 1551x326 3 --fill:color=1,1,1 1551x326+0+0 --paste +0+0 \
    --text:x=6:y=296:size=13:color=0,0,0:font="$FONT" "Infinite, 3D Head Scan by Lee Perry-Smith is licensed under a Creative Commons Attribution 3.0 Unported License. Based on a work at www.triplegangers.com." \
    --text:x=6:y=316:size=13:color=0,0,0:font="$FONT" "Changed by headforge: imported, resampled to the demo's resolution, rendered, and its beard erased from H (edit --erase-mask) with C, S, displacement and N re-derived." \
    -o "$FIGURES/workflow_real_scan.png"
else
  echo "no $R/head_no_beard (the demo found no ../shared/data): the real-scan figure is skipped" >&2
fi
ls -l "$FIGURES"/workflow_*.png >&2
