#!/bin/sh
# The plates in the gallery (issue 9): renders examples/plates/*.rig to
# docs/gallery/plates/ (the animated ones at frames 1, 8, 16 and 24) and
# writes docs/plates.md; then appends the same "Plates" section to
# docs/gallery.md, replacing an earlier one. docs/gallery.md is rewritten
# by docs/gallery.sh, so run this after it:
#
#   docs/gallery.sh && examples/plates/gallery.sh
#
# Environment (all optional): PROFILE=dev|release (default dev), WIDTH,
# HEIGHT (default 320 x 240; the frames of animated plates at 3/4 of it),
# SPP (default 4).
set -eu

root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
PROFILE=${PROFILE:-dev}
WIDTH=${WIDTH:-320}
HEIGHT=${HEIGHT:-240}
SPP=${SPP:-4}
case "$PROFILE" in
    release) flag=--release; bin=target/release/lightrig ;;
    dev) flag=; bin=target/debug/lightrig ;;
    *) echo "gallery.sh: PROFILE must be release or dev" >&2; exit 2 ;;
esac
cargo build -q $flag -p lightrig-cli

out=docs/gallery/plates
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT INT TERM
mkdir -p "$out"
rm -f "$out"/*.png

for n in 1 2 3 4 5; do
    "$bin" render examples/plates/plate$n.rig -o "$scratch/plate$n.exr" \
        --png "$out/plate$n.png" --width "$WIDTH" --height "$HEIGHT" --spp "$SPP" -q
    echo "rendered $out/plate$n.png" >&2
done
fw=$((WIDTH * 3 / 4))
fh=$((HEIGHT * 3 / 4))
for p in plate6 door; do
    for f in 1 8 16 24; do
        "$bin" render examples/plates/$p.rig -o "$scratch/$p.####.exr" \
            --png "$out/$p.####.png" --frame $f --width "$fw" --height "$fh" --spp "$SPP" -q
    done
    echo "rendered $out/$p.00{01,08,16,24}.png" >&2
done

section() {
    cat <<'MD'
## Plates

Section 4 of the paper shows six *Toy Story* frames (Plates 1–6) and says
which of the controls each uses. `examples/plates/` restages each on a set
of primitives (a "character" is a cylinder, a sphere and a hat) with small
generated cookies (`examples/textures/make_textures.py`,
`examples/plates/make_plate_textures.py`), plus an offscreen door opening
done with an animated blocker. Each scene's header says which keys do
what; `tests/tests/plates.rs` checks each technique. Made by
`examples/plates/gallery.sh` (320 × 240, 4 samples per pixel; the animated
plates at frames 1, 8, 16 and 24).

### Plate 1: barn door and soft shadows

![Plate 1](gallery/plates/plate1.png)

A rectangular barn-door key (`roundness = 0`, narrow soft edges) frames the
character on the wall: it is placed for the composition, not where the
window offscreen to the right would put it. Its shadow map is translucent
(`density = 0.55`) and blurred, so the shadows of the character and the
bedposts on the wall are soft and partial. Scene:
[`examples/plates/plate1.rig`](../examples/plates/plate1.rig).

### Plate 2: venetian-blind stripes from a cookie

![Plate 2](gallery/plates/plate2.png)

The stripes on the characters and the wall are not shadows of the slats
(the scene has no shadows at all): they are the cookie
`textures/blinds.png` through the key, rolled and tiled for effect. The
slats are lit from below by a light of their own, `include = ["slat*"]`,
which touches nothing else. Scene:
[`examples/plates/plate2.rig`](../examples/plates/plate2.rig).

### Plate 3: dappled leaves, a rear spot, a blue foreground light

![Plate 3](gallery/plates/plate3.png)

The key throws the leaf cookie of Figs. 18–19; a narrow cone with its own
cookie (`rearspot.png`, a pool broken by leaves) picks out the soldier
crouching in the rear; a blue light with `include = ["fg_*"]` gives only
the two foreground characters their blue highlights. The red LED on the
box is a practical: one light makes it glow (ambient only, on the LED
alone), another spills a little red on the box and the floor. Scene:
[`examples/plates/plate3.rig`](../examples/plates/plate3.rig).

### Plate 4: the flashlight, its fog beam and the ultraviolet glow

![Plate 4](gallery/plates/plate4.png)

The flashlight is two lights with one placement: `flashlight` lights the
surfaces through the lens-ring cookie (and casts the character's shadow
inside the ring), `beam` lights only the fog (`surfaces = false`) and has a
`cutoff` so the glow fades well before the character instead of veiling
it. A third light carries `ultraviolet` and almost no visible color; the
shirt's `fluorescence` turns it into the blue glow. Scene:
[`examples/plates/plate4.rig`](../examples/plates/plate4.rig).

### Plate 5: a cheated X and a darkened background

![Plate 5](gallery/plates/plate5.png)

Two crossed slats of a milk crate, offscreen, cast an X across the face
through a shadow with a camera of its own (`from`, `to`, `width`,
`height` on the `[[shadow]]`), placed so that the X crosses at the nose
and clears the eyes and the mouth. Three soft blockers on the key and the
fill darken the wall around the head. Scene:
[`examples/plates/plate5.rig`](../examples/plates/plate5.rig).

### Plate 6: soft key, cheated shadow, grazing light, falling rain

![Plate 6, frame 1](gallery/plates/plate6.0001.png) ![frame 8](gallery/plates/plate6.0008.png) ![frame 16](gallery/plates/plate6.0016.png) ![frame 24](gallery/plates/plate6.0024.png)

A key with wide soft edges; the character's shadow cheated (its own camera)
to fall to the left across the desk and up the wall; a light skimming the
desktop from the left with `include = ["desk"]` and a stretched noise for
grain; a rim light on the character only; and the rain: a cookie with
`file = "rain.####.png"` reads `rain.0001.png` at frame 1, `rain.0002.png`
at frame 2, ..., so the streaks on the wall fall from frame to frame
(frames 1, 8, 16, 24 above; `[render] frames = "1-24"`). Scene:
[`examples/plates/plate6.rig`](../examples/plates/plate6.rig).

### An offscreen door opening

![door, frame 1](gallery/plates/door.0001.png) ![frame 8](gallery/plates/door.0008.png) ![frame 16](gallery/plates/door.0016.png) ![frame 24](gallery/plates/door.0024.png)

The hall light is a barn door the shape of the doorway; the door is one
large blocker across it whose `width` and `center` are keyed over frames
1–24 (the hinge edge fixed), so the shaft of light on the floor and the
wall widens as the door swings open, from shut at frame 1. Scene:
[`examples/plates/door.rig`](../examples/plates/door.rig).
MD
}

{
    echo "# Plates"
    echo
    echo "The Toy Story plates of Barzel 1997 as lightrig scenes; the same section"
    echo "is appended to [gallery.md](gallery.md)."
    echo
    section | sed '1,2d'
} > docs/plates.md

if [ -f docs/gallery.md ]; then
    # Drop an earlier Plates section (always the last), then append.
    awk '/^## Plates$/ { exit } { print }' docs/gallery.md > "$scratch/gallery.md"
    { cat "$scratch/gallery.md"; section; } > docs/gallery.md
fi
echo "wrote docs/plates.md and the Plates section of docs/gallery.md" >&2
