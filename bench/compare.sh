#!/usr/bin/env bash
# Renders bench/peers.rig with lightrig and runs the peer renderers in the
# same invocation (../shared/peers), then prints a table of times and
# ratios and writes it to docs/performance.md.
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

cargo build --release -p cli >/dev/null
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
for m in $MESHES; do
  rig=bench/peers.rig
  if [ "$m" = large ]; then
    [ -f "$PEERS_HOME/scene_large.obj" ] || (cd "$PEERS" && "$PY" make_scene.py large)
    prepare "$PEERS_HOME/scene_large.obj" bench/peers_scene_large.obj
    rig=bench/peers_large.rig
  fi
  for spp in 1 16; do
    rows+=("lightrig $m ${spp}spp $(ours $rig $spp)")
  done
  if [ -x "$PY" ]; then
    peer_lines=$( (cd "$PEERS" && "$PY" peer_mitsuba.py --variant scalar_rgb --mesh "$m"; \
                   "$PY" peer_mitsuba.py --variant llvm_ad_rgb --mesh "$m"; \
                   "$PY" peer_blender.py --mesh "$m"; "$PY" peer_embree.py --mesh "$m") 2>&1 | grep RESULT || true)
    echo "$peer_lines" > "$OUT/peers_$m.txt"
  fi
done

{
  echo "# lightrig vs peers, $(date -I), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"
  echo
  echo "ours (median of $RUNS, seconds, render time):"
  printf '%s\n' "${rows[@]}"
  echo
  echo "peers (RESULT lines):"
  cat "$OUT"/peers_*.txt 2>/dev/null || echo "(peers not installed)"
} | tee "$OUT/compare.txt"
