#!/usr/bin/env bash
# Camera and shadow rays per second through our BVH (render::Scene, obvhs
# BVH2; single rays and packets over 4x4 pixel blocks) against Embree (../shared/peers/peer_embree.py, embreex), the same
# workload, in the same invocation, alternating, and prints a table with the
# ratio ours / Embree.
#
# usage: bench/rays.sh [small|large|both] [runs] [rounds]   (default: both 5 3)
#
# Workload (peer_embree.py's): one camera ray per pixel centre at 1920x1080
# with scene.json's camera, closest hit; one shadow ray per hit toward the
# key light, first hit; 2 threads; BVH build excluded (reported apart). Each
# process does one discarded warm-up run and reports the median of `runs`;
# ours and Embree's processes then alternate `rounds` times, and the table
# gives the median over rounds and the range of the per-round ratios.
# Ours: render/examples/rays.rs, which times single rays (Scene::intersect,
# Scene::occluded_masked) and packets (Scene::intersect_packet over 4x4 pixel
# blocks, Scene::occluded_packet) alternating in one process, and fails
# (status 1) if any packet ray's hit differs from its single ray's. Peer set-up: ../shared/peers/run_all.sh
# (a venv under $PEERS_HOME, default ~/.cache/lightrig-peers).
set -euo pipefail
cd "$(dirname "$0")/.."
MESHES=${1:-both}; [ "$MESHES" = both ] && MESHES="small large"
RUNS=${2:-5}
ROUNDS=${3:-3}
THREADS=${THREADS:-2}
PEERS=${PEERS:-$(cd .. && pwd)/shared/peers}
export PEERS_HOME=${PEERS_HOME:-$HOME/.cache/lightrig-peers}
PY=$PEERS_HOME/venv/bin/python
OUT=bench/out; mkdir -p "$OUT"
TARGET=${CARGO_TARGET_DIR:-target}

cargo build --release -p lightrig-render --example rays >/dev/null
BIN=$TARGET/release/examples/rays
[ -x "$PY" ] || { echo "no peer venv at $PY (see $PEERS/run_all.sh)" >&2; exit 1; }

# The shared OBJ with an mtllib line (as bench/compare.sh).
prepare() {  # $1 = source obj, $2 = destination
  [ -f "$2" ] && [ "$2" -nt "$1" ] && return
  { echo "mtllib peers.mtl"; cat "$1"; } > "$2.tmp" && mv "$2.tmp" "$2"
}
prepare "$PEERS/scene.obj" bench/peers_scene.obj

# key=value from a RESULT line: field LINE KEY
field() { tr ' ' '\n' <<<"$1" | sed -n "s/^$2=//p"; }
median() { sort -g | awk '{a[NR]=$1} END {m=int((NR+1)/2); if (NR%2) print a[m]; else printf "%.4f\n", (a[m]+a[m+1])/2}'; }

LOG=$OUT/rays.txt; : > "$LOG"
for m in $MESHES; do
  rig=bench/peers.rig
  if [ "$m" = large ]; then
    [ -f "$PEERS_HOME/scene_large.obj" ] || (cd "$PEERS" && "$PY" make_scene.py large)
    prepare "$PEERS_HOME/scene_large.obj" bench/peers_scene_large.obj
    rig=bench/peers_large.rig
  fi
  for r in $(seq "$ROUNDS"); do
    "$BIN" "$rig" --mesh "$m" --runs "$RUNS" --threads "$THREADS" > "$OUT/rays_ours.txt" \
      || { cat "$OUT/rays_ours.txt" >&2; echo "rays example failed (packet hits differ?)" >&2; exit 1; }
    grep '^RESULT' "$OUT/rays_ours.txt" | sed "s/^RESULT/RESULT round=$r/" >> "$LOG"
    (cd "$PEERS" && "$PY" peer_embree.py --mesh "$m" --threads "$THREADS" --runs "$RUNS" --no-images) \
      | grep '^RESULT' | sed "s/^RESULT/RESULT round=$r/" >> "$LOG"
  done
done

{
  echo "# Camera rays against Embree, $(date -u '+%Y-%m-%d %H:%M UTC'), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "# 1920x1080, $THREADS threads; per process: median of $RUNS after a warm-up; $ROUNDS alternating rounds"
  echo
  echo "| mesh | triangles | rays | ours single M rays/s | ours packets M rays/s | Embree M rays/s | single / Embree | **packets / Embree** | per-round ratios packets (single) | BVH build ours / Embree |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for m in $MESHES; do
    ours=$(grep "peer=lightrig" "$LOG" | grep "mesh=$m " || true)
    emb=$(grep "peer=embreex" "$LOG" | grep "mesh=$m " || true)
    tris=$(field "$(head -1 <<<"$ours")" tris)
    bo=$(while read -r l; do field "$l" bvh_build_s; done <<<"$ours" | median)
    be=$(while read -r l; do field "$l" bvh_build_s; done <<<"$emb" | median)
    for kind in primary shadow; do
      key=${kind}_Mrays_s
      col() { while read -r l; do field "$l" "$1"; done <<<"$2"; }
      o=$(col "$key" "$ours" | median)
      op=$(col "packet_$key" "$ours" | median)
      e=$(col "$key" "$emb" | median)
      ratios=$(paste <(col "$key" "$ours") <(col "$key" "$emb") | awk '{printf "%s%.2f", (NR>1?" ":""), $1/$2}')
      pratios=$(paste <(col "packet_$key" "$ours") <(col "$key" "$emb") | awk '{printf "%s%.2f", (NR>1?" ":""), $1/$2}')
      rmed=$(tr ' ' '\n' <<<"$ratios" | median)
      pmed=$(tr ' ' '\n' <<<"$pratios" | median)
      label=$([ "$kind" = primary ] && echo camera || echo shadow)
      echo "| $m | $tris | $label | $o | $op | $e | $rmed | **$pmed** | $pratios ($ratios) | ${bo} s / ${be} s |"
    done
  done
  echo
  echo "RESULT lines: $LOG"
} | tee "$OUT/rays_table.md"
