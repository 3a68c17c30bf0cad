#!/usr/bin/env bash
# Renders bench/peers.rig with lightrig and runs the peer renderers in the
# same invocation (../shared/peers), then prints a table of times and
# ratios and writes it to docs/performance.md (between the markers
# `<!-- compare.sh begin -->` and `<!-- compare.sh end -->`).
#
# usage: bench/compare.sh [small|large|both] [runs]     (default: small 5)
#
# Our figure is the renderer's own "render" time (first ray to last pixel,
# shadow pass included, file writing excluded) from a warm process: one
# discarded run, then the median of `runs`. The peers' RESULT lines count
# the same span (DECISIONS.md). Peer set-up: see ../shared/peers/run_all.sh
# (a venv under $PEERS_HOME, default ~/.cache/lightrig-peers).
set -euo pipefail
cd "$(dirname "$0")/.."
MESHES=${1:-small}; [ "$MESHES" = both ] && MESHES="small large"
RUNS=${2:-5}
PEERS=${PEERS:-$(cd .. && pwd)/shared/peers}
export PEERS_HOME=${PEERS_HOME:-$HOME/.cache/lightrig-peers}
PY=$PEERS_HOME/venv/bin/python
OUT=bench/out; mkdir -p "$OUT"

cargo build --release -p lightrig-cli >/dev/null
BIN=target/release/lightrig

# The shared OBJ with an mtllib line, so each group gets its albedo.
prepare() {  # $1 = source obj, $2 = destination
  [ -f "$2" ] && [ "$2" -nt "$1" ] && return
  { echo "mtllib peers.mtl"; cat "$1"; } > "$2.tmp" && mv "$2.tmp" "$2"
}
prepare "$PEERS/scene.obj" bench/peers_scene.obj

median() { sort -g | awk '{a[NR]=$1} END {m=int((NR+1)/2); if (NR%2) print a[m]; else printf "%.4f\n", (a[m]+a[m+1])/2}'; }

ours() {  # $1 = rig, $2 = spp -> median render seconds
  local rig=$1 spp=$2 t=()
  "$BIN" render "$rig" -o "$OUT/peers.exr" --spp "$spp" --quiet >/dev/null 2>&1  # warm-up, discarded
  for _ in $(seq "$RUNS"); do
    "$BIN" render "$rig" -o "$OUT/peers.exr" --spp "$spp" 2>&1 | sed -n 's/.* render \([0-9.]*\) s.*/\1/p'
  done | median
}

rows=()
: > "$OUT/peers.txt"
for m in $MESHES; do
  rig=bench/peers.rig
  if [ "$m" = large ]; then
    [ -f "$PEERS_HOME/scene_large.obj" ] || (cd "$PEERS" && "$PY" make_scene.py large)
    prepare "$PEERS_HOME/scene_large.obj" bench/peers_scene_large.obj
    rig=bench/peers_large.rig
  fi
  for spp in 1 16; do
    rows+=("$m $spp $(ours $rig $spp)")
  done
  if [ -x "$PY" ]; then
    # Only the 1920x1080 renders, each a median of $RUNS (the scripts'
    # own warm-up is discarded), in the same invocation as ours.
    (cd "$PEERS" && "$PY" peer_mitsuba.py --variant scalar_rgb --mesh "$m" --res 1920x1080 --runs "$RUNS" --no-images; \
                   "$PY" peer_mitsuba.py --variant llvm_ad_rgb --mesh "$m" --res 1920x1080 --runs "$RUNS" --no-images; \
                   "$PY" peer_blender.py --mesh "$m" --res 1920x1080 --runs "$RUNS" --no-images; \
                   "$PY" peer_embree.py --mesh "$m" --threads 2 --runs "$RUNS" --no-images) 2>&1 \
      | grep RESULT >> "$OUT/peers.txt" || true
  fi
done

# The peers' median for one renderer, mesh and spp (empty if absent).
peer() {  # $1 = peer=... or variant=... tag, $2 = mesh, $3 = spp
  grep -F "$1" "$OUT/peers.txt" | grep -F "mesh=$2 " | grep -F "res=1920x1080 spp=$3 " \
    | sed -n 's/.*median_render_s=\([0-9.]*\).*/\1/p' | head -1
}
ratio() { [ -n "$2" ] && awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }' || echo "-"; }

table=$(
  echo "| mesh | spp | lightrig (s) | Mitsuba scalar_rgb (s) | Mitsuba llvm_ad_rgb (s) | Cycles (s) | ours / scalar | ours / llvm | ours / Cycles |"
  echo "|---|---|---|---|---|---|---|---|---|"
  for r in "${rows[@]}"; do
    set -- $r
    sc=$(peer variant=scalar_rgb "$1" "$2"); ll=$(peer variant=llvm_ad_rgb "$1" "$2"); cy=$(peer variant=cycles-cpu "$1" "$2")
    echo "| $1 | $2 | $3 | ${sc:--} | ${ll:--} | ${cy:--} | $(ratio "$3" "$sc") | $(ratio "$3" "$ll") | $(ratio "$3" "$cy") |"
  done
)
header="Run of \`bench/compare.sh $*\` on $(date -I), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores: 1920x1080, render seconds, medians of $RUNS (ours: the summary line's render time; peers: their RESULT lines' median_render_s). A ratio below 1 means lightrig is faster."
report=$(printf '%s\n\n%s\n\nEmbree (embreex, single rays, 2 threads):\n\n```\n%s\n```\n' "$header" "$table" \
  "$(grep -F peer=embreex "$OUT/peers.txt" | grep -F 'threads=2 ' | sed 's/^RESULT //' || true)")
echo "$report" | tee "$OUT/compare.txt"

# Replace the generated section of docs/performance.md (between the
# markers), so the document always carries the latest run.
DOC=docs/performance.md
if grep -q '<!-- compare.sh begin -->' "$DOC"; then
  awk -v file="$OUT/compare.txt" '
    /<!-- compare.sh begin -->/ { print; while ((getline line < file) > 0) print line; skip = 1; next }
    /<!-- compare.sh end -->/ { skip = 0 }
    !skip { print }' "$DOC" > "$DOC.tmp" && mv "$DOC.tmp" "$DOC"
fi
