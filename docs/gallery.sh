#!/bin/sh
# The gallery (issue 8): renders every examples/figNN.rig to
# docs/gallery/figNN.png, in parallel across figures, draws the paper's
# diagram figures (docs/gallery/figNN-diagram.png), composes the labelled
# contact sheet docs/gallery/contact.png and writes docs/gallery.md.
#
#   docs/gallery.sh                 # from anywhere in the repository
#
# Environment (all optional):
#   PROFILE=release|dev   which build of the lightrig binary and of the
#                         gallery example to use (default release)
#   JOBS=N                figures rendered at once (default: the core count;
#                         each render uses one thread)
#   WIDTH, HEIGHT, SPP    render size and samples (default 320, 240, 4)
#
# The renders go through the `lightrig render` command exactly as a user
# would run it (each scene's EXR is written to a temporary folder and
# dropped; the PNG is kept). The diagrams, contact sheet and markdown are
# made by `cargo run -p tests --example gallery -- finish`.
set -eu

root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
PROFILE=${PROFILE:-release}
JOBS=${JOBS:-$(nproc 2>/dev/null || echo 2)}
WIDTH=${WIDTH:-320}
HEIGHT=${HEIGHT:-240}
SPP=${SPP:-4}
out=docs/gallery

case "$PROFILE" in
    release) flag=--release; bin=target/release/lightrig ;;
    dev) flag=; bin=target/debug/lightrig ;;
    *) echo "gallery.sh: PROFILE must be release or dev" >&2; exit 2 ;;
esac

echo "building ($PROFILE)..." >&2
cargo build -q $flag -p lightrig-cli
cargo build -q $flag -p tests --example gallery

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT INT TERM
mkdir -p "$out"
rm -f "$out"/fig*.png "$out"/contact.png

start=$(date +%s.%N)
ls examples/fig[0-9][0-9].rig | xargs -P "$JOBS" -I{} sh -c '
    scene=$1; name=$(basename "$scene" .rig)
    "$2" render "$scene" -o "$3/$name.exr" --png "$4/$name.png" \
        --width "$5" --height "$6" --spp "$7" --threads 1 -q \
        || { echo "gallery.sh: $scene failed" >&2; exit 255; }
    echo "rendered $4/$name.png" >&2
' sh {} "$bin" "$scratch" "$out" "$WIDTH" "$HEIGHT" "$SPP"
rendered=$(date +%s.%N)

cargo run -q $flag -p tests --example gallery -- finish "$out" docs/gallery.md >&2
# The Toy Story plates (issue 9): their own renders, and a Plates section
# appended to docs/gallery.md.
examples/plates/gallery.sh >&2
done_at=$(date +%s.%N)

awk -v a="$start" -v b="$rendered" -v c="$done_at" -v j="$JOBS" 'BEGIN {
    printf "gallery: renders %.1f s (%d at a time), diagrams and contact sheet %.1f s, total %.1f s\n",
        b - a, j, c - b, c - a }'
du -ch "$out"/*.png | tail -1 | sed 's/^/gallery: images /'
