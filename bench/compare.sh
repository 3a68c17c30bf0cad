#!/usr/bin/env bash
# Renders bench/peers.rig with lightrig and runs the peer renderers in the
# same invocation (../shared/peers), then prints a table of times and
# ratios and writes it to docs/performance.md (between the markers
# `<!-- compare.sh begin -->` and `<!-- compare.sh end -->`); then the
# "time to a clean frame" section (between `<!-- clean-frame begin -->` and
# `<!-- clean-frame end -->`, see clean_frame below).
#
# usage: [SKIP_CYCLES=1] [CLEAN_ONLY=1] bench/compare.sh [small|large|both] [runs]
#        (default: small 5)
#   SKIP_CYCLES=1  leave Blender Cycles out of the table (minutes at 16 spp)
#   CLEAN_ONLY=1   run only the clean-frame section (the table and its part
#                  of docs/performance.md are left as they are)
#
# Table rows, per mesh: default settings (`[render] shading = "sample"`) at
# 1 and 16 spp, and `shading = "pixel"` (`--shading pixel`) at 16 spp.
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
SKIP_CYCLES=${SKIP_CYCLES:-0}
CLEAN_ONLY=${CLEAN_ONLY:-0}
PEERS=${PEERS:-$(cd .. && pwd)/shared/peers}
export PEERS_HOME=${PEERS_HOME:-$HOME/.cache/lightrig-peers}
PY=$PEERS_HOME/venv/bin/python
[ -f "$PEERS/scene.obj" ] || { echo "compare.sh: no peers scene at $PEERS/scene.obj (set PEERS to the shared peers directory)" >&2; exit 1; }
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

ours() {  # $1 = rig, $2 = spp, $3 = output EXR, $4... = more `lightrig render` flags -> median render seconds
  local rig=$1 spp=$2 exr=$3; shift 3
  "$BIN" render "$rig" -o "$exr" --spp "$spp" --quiet "$@" >/dev/null 2>&1  # warm-up, discarded
  for _ in $(seq "$RUNS"); do
    "$BIN" render "$rig" -o "$exr" --spp "$spp" "$@" 2>&1 | sed -n 's/.* render \([0-9.]*\) s.*/\1/p'
  done | median
}
ratio() { [ -n "$2" ] && awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }' || echo "-"; }

# Replace the generated section of docs/performance.md between the markers
# `<!-- $1 begin -->` and `<!-- $1 end -->` with the file $2, so the
# document always carries the latest run.
DOC=docs/performance.md
splice() {  # $1 = marker name, $2 = content file
  grep -qxF "<!-- $1 begin -->" "$DOC" || { echo "compare.sh: no <!-- $1 begin --> in $DOC, not written" >&2; return 0; }
  awk -v b="<!-- $1 begin -->" -v e="<!-- $1 end -->" -v file="$2" '
    $0 == b { if (!done) { print; while ((getline line < file) > 0) print line; done = 1 }; skip = 1; next }
    $0 == e { skip = 0 }
    !skip { print }' "$DOC" > "$DOC.tmp" && mv "$DOC.tmp" "$DOC"
}

switches=""
[ "$SKIP_CYCLES" = 1 ] && switches+="SKIP_CYCLES=1 "
[ "$CLEAN_ONLY" = 1 ] && switches+="CLEAN_ONLY=1 "
machine="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"

# ---------------------------------------------------------------------------
# The table: render times beside the peers at 1920x1080.
if [ "$CLEAN_ONLY" != 1 ]; then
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
    rows+=("$m $spp sample $(ours $rig $spp "$OUT/peers.exr")")
  done
  rows+=("$m 16 pixel $(ours $rig 16 "$OUT/peers.exr" --shading pixel)")
  if [ -x "$PY" ]; then
    # Only the 1920x1080 renders, each a median of $RUNS (the scripts'
    # own warm-up is discarded), in the same invocation as ours.
    (cd "$PEERS" && "$PY" peer_mitsuba.py --variant scalar_rgb --mesh "$m" --res 1920x1080 --runs "$RUNS" --no-images; \
                   "$PY" peer_mitsuba.py --variant llvm_ad_rgb --mesh "$m" --res 1920x1080 --runs "$RUNS" --no-images; \
                   if [ "$SKIP_CYCLES" != 1 ]; then "$PY" peer_blender.py --mesh "$m" --res 1920x1080 --runs "$RUNS" --no-images; fi; \
                   "$PY" peer_embree.py --mesh "$m" --threads 2 --runs "$RUNS" --no-images) 2>&1 \
      | grep RESULT >> "$OUT/peers.txt" || true
  else
    echo "compare.sh: no peers venv at $PY (set-up: $PEERS/run_all.sh's header): peer columns left empty" >&2
  fi
done

# The peers' median for one renderer, mesh and spp (empty if absent).
peer() {  # $1 = peer=... or variant=... tag, $2 = mesh, $3 = spp
  grep -F "$1" "$OUT/peers.txt" | grep -F "mesh=$2 " | grep -F "res=1920x1080 spp=$3 " \
    | sed -n 's/.*median_render_s=\([0-9.]*\).*/\1/p' | head -1
}

table=$(
  echo "| mesh | spp | shading | lightrig (s) | Mitsuba scalar_rgb (s) | Mitsuba llvm_ad_rgb (s) | Cycles (s) | ours / scalar | ours / llvm | ours / Cycles |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  for r in "${rows[@]}"; do
    set -- $r
    sc=$(peer variant=scalar_rgb "$1" "$2"); ll=$(peer variant=llvm_ad_rgb "$1" "$2"); cy=$(peer variant=cycles-cpu "$1" "$2")
    echo "| $1 | $2 | $3 | $4 | ${sc:--} | ${ll:--} | ${cy:--} | $(ratio "$4" "$sc") | $(ratio "$4" "$ll") | $(ratio "$4" "$cy") |"
  done
)
header="Run of \`${switches}bench/compare.sh $*\` on $(date -I), $machine: 1920x1080, render seconds, medians of $RUNS (ours: the summary line's render time; peers: their RESULT lines' median_render_s). A ratio below 1 means lightrig is faster. The \`shading\` column is lightrig's \`[render] shading\` (\`--shading\`): \`sample\` rows are the default settings, the \`pixel\` row is \`shading = \"pixel\"\` (one shading point per surface per pixel); the peers' figures on that row are their own at the same spp.$([ "$SKIP_CYCLES" = 1 ] && printf ' Cycles left out (SKIP_CYCLES=1).' || true)"
report=$(printf '%s\n\n%s\n\nEmbree (embreex, single rays, 2 threads):\n\n```\n%s\n```\n' "$header" "$table" \
  "$(grep -F peer=embreex "$OUT/peers.txt" | grep -F 'threads=2 ' | sed 's/^RESULT //' || true)")
echo "$report" | tee "$OUT/compare.txt"
splice compare.sh "$OUT/compare.txt"
fi

# ---------------------------------------------------------------------------
# Time to a clean frame: the peers scene, small mesh, 960x540. Each renderer
# against its own converged image (lightrig: 256 spp, Mitsuba llvm_ad_rgb:
# 1024 spp), at spp 1, 2, 4, ... until the PSNR reaches 40 dB (then stop;
# cap: the reference's spp). Time per step: lightrig's summary-line render
# time, median of $RUNS after a discarded warm-up (as in the table);
# Mitsuba's RESULT median_render_s (JIT warm-up discarded by the script).
#
# PSNR (bench/psnr.py): over the beauty's linear R, G, B of every pixel,
# each clamped to [0, 1] (what a display shows), peak 1:
#   MSE = mean of (clamp(a) - clamp(b))^2 over pixels and channels,
#   PSNR = 10 log10(1 / MSE) dB.
# Each renderer is compared only with itself, so image orientation and the
# two renderers' differences (spot edge, radiometry) do not enter.
CW=960 CH=540 TARGET_DB=40 OURS_REF=256 MI_REF=1024
CLEAN=$OUT/clean; mkdir -p "$CLEAN"
psnr() { "$PY" bench/psnr.py "$1" "$2" | awk '{ print $1 }'; }  # $1 = reference, $2 = image -> dB
reached() { awk -v p="$1" -v t="$TARGET_DB" 'BEGIN { exit !(p == "inf" || p + 0 >= t) }'; }

clean_ours() {  # $1 = shading -> lines "spp seconds psnr psnr-vs-sample-reference"
  local sh=$1 spp=1 t p q img=$CLEAN/ours_$1.exr ref=$CLEAN/ours_$1_ref.exr
  local flags=(--width $CW --height $CH --shading "$sh" --exr-compression none)
  "$BIN" render bench/peers.rig -o "$ref" --spp $OURS_REF --quiet "${flags[@]}"
  while :; do
    t=$(ours bench/peers.rig $spp "$img" "${flags[@]}")
    p=$(psnr "$ref" "$img"); q=$(psnr "$CLEAN/ours_sample_ref.exr" "$img")
    echo "$spp $t $p $q"
    if reached "$p" || [ $spp -ge $OURS_REF ]; then break; fi
    spp=$((spp * 2))
  done
}

clean_mitsuba() {  # -> lines "spp seconds psnr"
  local spp=1 line t p ref=$CLEAN/mitsuba_ref.exr
  local img=$PEERS_HOME/out/mitsuba_llvm_ad_rgb_small_${CW}x${CH}_%dspp.exr  # where peer_mitsuba.py writes its EXR
  mitsuba_at() { (cd "$PEERS" && "$PY" peer_mitsuba.py --variant llvm_ad_rgb --mesh small --res ${CW}x${CH} "$@") 2>&1 | grep RESULT; }
  # peer_mitsuba.py writes the image of its last run, seeded with --runs:
  # the reference takes a seed the series does not use.
  mitsuba_at --spp $MI_REF --runs $([ "$RUNS" = 1 ] && echo 2 || echo 1) >/dev/null
  cp "$(printf "$img" $MI_REF)" "$ref"
  while :; do
    line=$(mitsuba_at --spp $spp --runs "$RUNS")
    t=$(sed -n 's/.*median_render_s=\([0-9.]*\).*/\1/p' <<< "$line")
    p=$(psnr "$ref" "$(printf "$img" $spp)")
    echo "$spp $t $p"
    if reached "$p" || [ $spp -ge $MI_REF ]; then break; fi
    spp=$((spp * 2))
  done
}

if [ -x "$PY" ]; then
  ours_sample=$(clean_ours sample)
  ours_pixel=$(clean_ours pixel)
  mitsuba=$(clean_mitsuba)
  # The last line of a series is the first spp that reached 40 dB (or the cap).
  best() { tail -1 <<< "$1" | awk -v t="$TARGET_DB" '{ printf "%s %s %s %s", $1, $2, $3, ($3 == "inf" || $3 + 0 >= t) ? "" : "(not reached)" }'; }
  read -r mi_spp mi_t mi_p _ <<< "$(best "$mitsuba")"
  summary_row() {  # $1 = name, $2 = series
    local spp t p note
    read -r spp t p note <<< "$(best "$2")"
    echo "| $1 | $spp${note:+ $note} | $p | $t | $(awk -v a="$t" -v b="$mi_t" 'BEGIN { printf "%.3f", a / b }') |"
  }
  target() { awk -v a="$1" -v b="$2" 'BEGIN { r = a / b; printf "%.3f (%s)", r, r <= 0.02 ? "met" : sprintf("missed by %.1fx", r / 0.02) }'; }
  {
    echo "### Time to a clean frame"
    echo
    echo "Run of \`${switches}bench/compare.sh $*\` on $(date -I), $machine: the peers scene (\`bench/peers.rig\`, small mesh) at ${CW}x${CH}. Each renderer against its own converged image (lightrig: $OURS_REF spp, Mitsuba \`llvm_ad_rgb\`: $MI_REF spp), at spp 1, 2, 4, ... until the PSNR reaches $TARGET_DB dB. Render seconds: lightrig's summary-line render time, Mitsuba's RESULT median_render_s, medians of $RUNS. PSNR (\`bench/psnr.py\`): over the beauty's linear R, G, B of every pixel, each clamped to [0, 1] (what a display shows), peak 1: PSNR = 10 log10(1 / MSE). \`shading = \"pixel\"\` is compared with its own $OURS_REF-spp image; its last column is against the \`sample\` reference."
    echo
    echo "| renderer | first spp reaching $TARGET_DB dB | PSNR (dB) | render (s) | / Mitsuba |"
    echo "|---|---|---|---|---|"
    summary_row 'lightrig `shading = "sample"` (default)' "$ours_sample"
    summary_row 'lightrig `shading = "pixel"`' "$ours_pixel"
    summary_row 'Mitsuba `llvm_ad_rgb`' "$mitsuba"
    echo
    echo "Issue 16's target, lightrig / Mitsuba time to $TARGET_DB dB <= 0.02: default $(target "$(best "$ours_sample" | cut -d' ' -f2)" "$mi_t"), \`shading = \"pixel\"\` $(target "$(best "$ours_pixel" | cut -d' ' -f2)" "$mi_t")."
    echo
    echo "The steps:"
    echo
    echo "| renderer | spp | render (s) | PSNR (dB) | PSNR vs \`sample\` $OURS_REF spp (dB) |"
    echo "|---|---|---|---|---|"
    while read -r spp t p q; do echo "| lightrig sample | $spp | $t | $p | $q |"; done <<< "$ours_sample"
    while read -r spp t p q; do echo "| lightrig pixel | $spp | $t | $p | $q |"; done <<< "$ours_pixel"
    while read -r spp t p; do echo "| Mitsuba llvm_ad_rgb | $spp | $t | $p | - |"; done <<< "$mitsuba"
  } > "$OUT/clean.txt"
  cat "$OUT/clean.txt"
  splice clean-frame "$OUT/clean.txt"
else
  echo "compare.sh: no peers venv at $PY (set-up: $PEERS/run_all.sh's header): time to a clean frame skipped (PSNR needs its python)" >&2
fi
