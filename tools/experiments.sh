#!/bin/bash
# The seed's experiments end to end: the sweeps of Tables 5-1, 5-2, 6-1, 6-2 and 6-3, the space
# blobs count, plots and snapshot strips, into results/experiments (about 10 minutes on 2 cores).
#   bash tools/experiments.sh [BUILD_DIR]      (default build/release)
#   RENDER_ONLY=1 bash tools/experiments.sh    (pictures again from the kept mesh frames)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build/release}
S=$BUILD/tools/softlab/softlab
R=$BUILD/tools/render/softlab-render
OUT=results/experiments
FRAMES=results/latest/frames          # mesh frames (large, not committed)
mkdir -p "$OUT"

if [ -z "${RENDER_ONLY:-}" ]; then
$S sweep wine_glass --set case=A,B,C,D,E,F --set collider_mode=triangles,points \
   --out "$OUT/table5-1" --frames-out "$FRAMES/table5-1" --every 100
$S sweep face --set case=A,B,C,D,E,F --out "$OUT/table5-2" --frames-out "$FRAMES/table5-2" --every 100
$S sweep lungs --set case=t61A,t61B,t61C,t61D --out "$OUT/table6-1" --frames-out "$FRAMES/table6-1" --every 100
$S sweep lungs --set case=t62A,t62B,t62C --out "$OUT/table6-2"
$S sweep lungs --set case=t63A,t63B,t63C,t63D,t63E --out "$OUT/table6-3"
/usr/bin/python3 tools/bench_suite.py blobs --out "$OUT/space_blobs"

fi

gnuplot -e "dir='$OUT/table5-1'" tools/plots/table5-1.gp
gnuplot -e "dir='$OUT'" tools/plots/lungs.gp

# Snapshot strips like the seed's figures: frames 100, 1000, 2000, 3000, 4000 and 6000.
if [ -x "$R" ]; then
  for dir in "$FRAMES"/table5-1/*/ "$FRAMES"/table5-2/*/; do
    run=$(basename "$dir")
    table=$(basename "$(dirname "$dir")")
    view=(--scene wine_glass); [ "$table" = table5-2 ] && view=(--up z)
    tiles=()
    for f in 100 1000 2000 3000 4000 6000; do tiles+=("$(printf '%s/frame_%06d_body0.obj' "$dir" "$f")"); done
    "$R" "${view[@]}" --size 300 --out "$OUT/$table/$run.png" "${tiles[@]}"
  done
  for dir in "$FRAMES"/table6-1/*/; do  # the two lobes share a tile: end of inhalation, of exhalation
    run=$(basename "$dir")
    tiles=()
    for f in 0 200 400 1800 2000; do
      tiles+=("$(printf '%s/frame_%06d_body0.obj+%s/frame_%06d_body1.obj' "$dir" "$f" "$dir" "$f")")
    done
    "$R" --size 300 --out "$OUT/table6-1/$run.png" "${tiles[@]}"
  done
else
  echo "experiments: $R not built (needs libosmesa6-dev, libpng-dev): no snapshots" >&2
fi
echo "experiments: results in $OUT"
