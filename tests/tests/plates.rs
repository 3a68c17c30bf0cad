//! The Toy Story plates as scenes (Barzel 1997, section 4, Plates 1–6, and
//! an offscreen door opening; issue 9): `examples/plates/*.rig`.
//!
//! Each scene loads and renders small; then one test per plate checks the
//! technique it shows by rendering it beside a variant without that
//! technique (no cookie, no shadow, an opaque shadow, no fluorescence...)
//! and comparing light layers over the pixels of named objects (the `id`
//! AOV is the object's index in the document). One sample per pixel and
//! the box filter, so a pixel's every buffer comes from one camera ray.
//! Tests about surfaces turn the fog off (DECISIONS.md: a light's layer is
//! its surface light plus its fog).
#![allow(clippy::needless_range_loop)] // pixel loops index several layers in step

use glam::Vec3;
use lightrig::{ShadowMethod, TextureKind};

use render::{Frame, RenderOptions, Scene};
use rig::{Document, PixelFilter};
use std::path::{Path, PathBuf};

const PLATES: [&str; 7] = [
    "plate1.rig",
    "plate2.rig",
    "plate3.rig",
    "plate4.rig",
    "plate5.rig",
    "plate6.rig",
    "door.rig",
];

fn plate(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/plates")
        .join(name)
}

/// The shipped plate at `frame` (its default frame when `None`), at
/// `w` × `h`, one sample per pixel, box filter.
fn load_at(name: &str, frame: Option<f32>, w: u32, h: u32) -> Document {
    let path = plate(name);
    let mut doc = match frame {
        Some(f) => rig::load_frame(&path, f),
        None => rig::load(&path),
    }
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    doc.render.width = w;
    doc.render.height = h;
    doc.render.spp = 1;
    doc.render.filter = PixelFilter::Box;
    doc
}

fn load(name: &str, w: u32, h: u32) -> Document {
    load_at(name, None, w, h)
}

fn render(doc: &Document) -> Frame {
    let scene = Scene::from_document(doc).unwrap_or_else(|e| panic!("scene: {e}"));
    render::render(&scene, &RenderOptions::default()).expect("render")
}

/// The layer of light `name`, as one number per pixel (R + G + B).
fn layer(frame: &Frame, name: &str) -> Vec<f32> {
    frame
        .lights
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no light layer {name}"))
        .pixels
        .iter()
        .map(|p| p.x + p.y + p.z)
        .collect()
}

/// The pixels that show an object whose name `pick` accepts.
fn pixels_of(doc: &Document, frame: &Frame, pick: impl Fn(&str) -> bool) -> Vec<usize> {
    let ids: Vec<f32> = doc
        .objects
        .iter()
        .enumerate()
        .filter(|(_, o)| pick(&o.name))
        .map(|(i, _)| i as f32)
        .collect();
    assert!(!ids.is_empty(), "no such objects");
    (0..frame.id.len())
        .filter(|&i| ids.contains(&frame.id[i]))
        .collect()
}

fn light<'a>(doc: &'a mut Document, name: &str) -> &'a mut lightrig::LightDesc {
    doc.lights
        .iter_mut()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no light {name}"))
}

/// Where the ray from `from` through `through` first meets one of the
/// spheres `(name, centre, radius)` beyond `through`: the point and the
/// sphere's name, by the quadratic of |o + t d − c| = r.
fn first_sphere<'a>(
    from: Vec3,
    through: Vec3,
    spheres: &[(&'a str, Vec3, f32)],
) -> Option<(Vec3, &'a str)> {
    let d = (through - from).normalize();
    spheres
        .iter()
        .filter_map(|&(name, c, r)| {
            let oc = through - c;
            let b = oc.dot(d);
            let disc = b * b - (oc.dot(oc) - r * r);
            let t = -b - disc.sqrt();
            (disc >= 0.0 && t > 0.0).then_some((t, name))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(t, name)| (through + d * t, name))
}

/// The pixel (index into a frame's buffers) where world point `p` appears
/// through the document's camera, by the camera's projection.
fn pixel_of(doc: &Document, p: Vec3) -> usize {
    let (w, h) = (doc.render.width, doc.render.height);
    let camera = render::Camera::new(&doc.camera, w, h).expect("camera");
    let (x, y) = camera.project(p).expect("in front of the camera");
    assert!(
        x >= 0.0 && y >= 0.0 && x < w as f32 && y < h as f32,
        "{p} is outside the image: ({x}, {y})"
    );
    y as usize * w as usize + x as usize
}

/// The origin (`from`) of a light's or a shadow camera's placement.
fn origin_of(placement: &lightrig::Placement) -> Vec3 {
    match placement {
        lightrig::Placement::LookAt { from, .. } => *from,
        lightrig::Placement::Matrix(m) => m.w_axis.truncate(),
    }
}

#[test]
fn every_plate_loads_and_renders_small_and_says_what_it_shows() {
    for name in PLATES {
        let text = std::fs::read_to_string(plate(name)).unwrap();
        let first = text.lines().next().unwrap_or_default();
        assert!(
            first.starts_with("# Plate ") || first.starts_with("# An offscreen door"),
            "{name}: a header comment naming the plate, got {first:?}"
        );
        let doc = load(name, 32, 24);
        let frame = render(&doc);
        assert_eq!(frame.beauty.len(), 32 * 24);
        assert!(
            frame.beauty.iter().all(|p| p.iter().all(|v| v.is_finite())),
            "{name}: non-finite pixels"
        );
        // Every light of the plate does something somewhere: at the default
        // frame, or for an animated plate at its last (the door is shut at
        // frame 1). Plate 3's LED, which lights only itself, is smaller
        // than a pixel here.
        let last = doc
            .render
            .frames
            .map(|r| render(&load_at(name, Some(r.last() as f32), 32, 24)));
        for (k, l) in frame
            .lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.name != "led")
        {
            let lights = |f: &Frame| f.lights[k].pixels.iter().any(|p| p.max_element() > 0.0);
            assert!(
                lights(&frame) || last.as_ref().is_some_and(lights),
                "{name}: light {} lights nothing at 32 x 24",
                l.name
            );
        }
    }
    // The animated plates are the two with frames.
    let animated: Vec<&str> = PLATES
        .into_iter()
        .filter(|n| load(n, 32, 24).render.frames.is_some())
        .collect();
    assert_eq!(animated, ["plate6.rig", "door.rig"]);
}

/// Plate 1: the key is a barn door framing the character, and its shadow
/// is translucent: where an opaque version of the shadow is black, the
/// plate keeps 1 − density of the unshadowed light.
#[test]
fn plate1_barn_door_and_partial_opacity_shadows() {
    let doc = load("plate1.rig", 64, 48);
    let key = doc.lights.iter().find(|l| l.name == "key").unwrap();
    let shape = key.params.shape.as_ref().expect("a shaped key");
    assert_eq!(shape.roundness, 0.0, "a rectangle: barn doors");
    let density = doc.shadows[0].density;
    assert!(density > 0.2 && density < 0.8, "{density}");
    match doc.shadows[0].method {
        ShadowMethod::Map { blur, .. } => assert!(blur > 0.0, "soft"),
        ref other => panic!("{other:?}"),
    }

    let plate = layer(&render(&doc), "key");
    let mut opaque_doc = doc.clone();
    opaque_doc.shadows[0].density = 1.0;
    let opaque = layer(&render(&opaque_doc), "key");
    let mut open_doc = doc.clone();
    light(&mut open_doc, "key").shadows.clear();
    let open = layer(&render(&open_doc), "key");

    let umbra: Vec<usize> = (0..open.len())
        .filter(|&i| open[i] > 0.05 && opaque[i] < 1e-4)
        .collect();
    assert!(
        umbra.len() >= 10,
        "only {} pixels in full shadow",
        umbra.len()
    );
    for &i in &umbra {
        let kept = plate[i] / open[i];
        assert!(
            (kept - (1.0 - density)).abs() < 0.02,
            "pixel {i}: keeps {kept}, want {}",
            1.0 - density
        );
    }

    // Framing: the rectangle is in the frame, on the wall around the
    // character: along the wall row at the character's head, the wall is
    // dark, then lit, then dark again.
    let f = render(&doc);
    let head = pixels_of(&doc, &f, |n| n == "woody_head");
    let row = head[head.len() / 2] / 64;
    let wall = pixels_of(&doc, &f, |n| n == "wall");
    let in_row: Vec<usize> = wall.iter().copied().filter(|&i| i / 64 == row).collect();
    let lit: Vec<usize> = in_row.iter().copied().filter(|&i| open[i] > 0.05).collect();
    assert!(!lit.is_empty(), "the wall behind the head is lit");
    let (first, last) = (lit[0], *lit.last().unwrap());
    assert!(
        in_row.iter().any(|&i| i < first && open[i] == 0.0)
            && in_row.iter().any(|&i| i > last && open[i] == 0.0),
        "dark wall on both sides of the rectangle in row {row}"
    );
    let (head_x0, head_x1) = (
        head.iter().map(|i| i % 64).min().unwrap(),
        head.iter().map(|i| i % 64).max().unwrap(),
    );
    assert!(
        first % 64 < head_x0 && last % 64 > head_x1,
        "the head is framed"
    );
}

/// Plate 2: the slat light lights the slats and nothing else; the stripes
/// come from the key's cookie, not from shadows (there are none).
#[test]
fn plate2_slat_light_and_blind_cookie() {
    let doc = load("plate2.rig", 64, 48);
    assert!(doc.shadows.is_empty(), "the stripes are not shadows");
    let frame = render(&doc);
    let slat_light = layer(&frame, "slat_light");
    let slats = pixels_of(&doc, &frame, |n| n.starts_with("slat"));
    assert!(slats.len() > 20, "{} slat pixels", slats.len());
    for i in 0..slat_light.len() {
        if !slats.contains(&i) {
            assert_eq!(slat_light[i], 0.0, "pixel {i} (object {})", frame.id[i]);
        }
    }
    let lit = slats.iter().filter(|&&i| slat_light[i] > 0.01).count();
    assert!(
        lit * 2 > slats.len(),
        "{lit} of {} slat pixels lit from below",
        slats.len()
    );

    // Without the cookie the key is smooth; with it, a good part of what it
    // lights falls in the gaps between the bars.
    let key = layer(&frame, "key");
    let mut plain = doc.clone();
    light(&mut plain, "key").textures.clear();
    let smooth = layer(&render(&plain), "key");
    let characters = pixels_of(&doc, &frame, |n| {
        n.starts_with("buzz_") || n.starts_with("woody_")
    });
    let lit: Vec<usize> = characters
        .iter()
        .copied()
        .filter(|&i| smooth[i] > 0.05)
        .collect();
    let gaps = lit.iter().filter(|&&i| key[i] < 0.3 * smooth[i]).count();
    let bars = lit.iter().filter(|&&i| key[i] > 0.9 * smooth[i]).count();
    assert!(
        gaps * 5 > lit.len() && bars * 5 > lit.len(),
        "gaps {gaps}, bars {bars} of {}",
        lit.len()
    );
}

/// Plate 3: the blue light only on the foreground characters; the rear
/// cone light's own cookie breaks up its pool; the key's leaves too.
#[test]
fn plate3_blue_foreground_light_and_two_cookies() {
    let doc = load("plate3.rig", 64, 48);
    let frame = render(&doc);
    let blue = layer(&frame, "blue_rim");
    let fg = pixels_of(&doc, &frame, |n| n.starts_with("fg_"));
    for i in 0..blue.len() {
        if !fg.contains(&i) {
            assert_eq!(blue[i], 0.0, "pixel {i} (object {})", frame.id[i]);
        }
    }
    assert!(fg.iter().filter(|&&i| blue[i] > 0.01).count() > fg.len() / 4);
    // Blue: its layer's blue channel dominates.
    let layer_rgb = &frame
        .lights
        .iter()
        .find(|l| l.name == "blue_rim")
        .unwrap()
        .pixels;
    assert!(fg.iter().all(|&i| layer_rgb[i].z >= layer_rgb[i].x));

    for (name, cookie) in [("rear_spot", "rearspot"), ("key", "leaves")] {
        let textured = layer(&frame, name);
        let mut plain = doc.clone();
        let l = light(&mut plain, name);
        assert_eq!(l.textures, [cookie]);
        l.textures.clear();
        let smooth = layer(&render(&plain), name);
        let lit: Vec<usize> = (0..smooth.len()).filter(|&i| smooth[i] > 0.05).collect();
        let shaded = lit
            .iter()
            .filter(|&&i| textured[i] < 0.5 * smooth[i])
            .count();
        assert!(
            lit.len() > 10 && shaded * 10 > lit.len(),
            "{name}: {shaded} of {} darkened",
            lit.len()
        );
    }
    // The rear spot is on the soldier.
    let soldier = pixels_of(&doc, &frame, |n| n.starts_with("soldier_"));
    let rear = layer(&frame, "rear_spot");
    assert!(soldier.iter().any(|&i| rear[i] > 0.05));
}

/// Plate 4: the beam lights only fog (zero everywhere without fog), its
/// cutoff keeps that fog off the character; the shirt fluoresces under the
/// ultraviolet light.
#[test]
fn plate4_fog_only_beam_with_cutoff_and_fluorescent_shirt() {
    let doc = load("plate4.rig", 64, 48);
    assert!(doc.fog.is_some());
    let frame = render(&doc);
    let beam = layer(&frame, "beam");
    assert!(beam.iter().any(|&v| v > 0.05), "the beam shows in the fog");
    let woody = pixels_of(&doc, &frame, |n| n.starts_with("woody_"));
    let on_woody: f32 = woody.iter().map(|&i| beam[i]).sum::<f32>() / woody.len() as f32;

    let mut no_fog = doc.clone();
    no_fog.fog = None;
    let dry = render(&no_fog);
    assert!(
        layer(&dry, "beam").iter().all(|&v| v == 0.0),
        "fog only: no surface light"
    );
    assert!(layer(&dry, "flashlight").iter().any(|&v| v > 0.05));

    let mut uncut = doc.clone();
    light(&mut uncut, "beam").params.cut.cutoff = None;
    let veil = layer(&render(&uncut), "beam");
    let uncut_on_woody: f32 = woody.iter().map(|&i| veil[i]).sum::<f32>() / woody.len() as f32;
    assert!(
        uncut_on_woody > 10.0 * on_woody.max(1e-4),
        "the cutoff keeps the fog off the character: {on_woody} with, {uncut_on_woody} without"
    );

    let shirt = pixels_of(&no_fog, &dry, |n| n == "woody_shirt");
    assert!(!shirt.is_empty());
    assert!(
        shirt.iter().all(|&i| dry.ultraviolet[i] > 0.0),
        "ultraviolet reaches the shirt"
    );
    let glow = &dry
        .lights
        .iter()
        .find(|l| l.name == "blacklight")
        .unwrap()
        .pixels;
    let mut plain = no_fog.clone();
    for m in &mut plain.materials {
        m.fluorescence = glam::Vec3::ZERO;
    }
    let plain = render(&plain);
    let dull = &plain
        .lights
        .iter()
        .find(|l| l.name == "blacklight")
        .unwrap()
        .pixels;
    for &i in &shirt {
        assert!(
            glow[i].z > 3.0 * dull[i].z && glow[i].z > glow[i].x,
            "pixel {i}: the shirt glows blue: {} vs {}",
            glow[i],
            dull[i]
        );
    }
}

/// Plate 5: the crate's X falls on the face but not on the eyes or the
/// mouth; the shadow has a camera of its own (cheated); the blockers
/// darken the background.
#[test]
fn plate5_cheated_x_misses_the_eyes_and_blockers_darken_the_background() {
    let doc = load("plate5.rig", 192, 144);
    let frame = render(&doc);
    let key = layer(&frame, "key");
    let mut open = doc.clone();
    light(&mut open, "key").shadows.clear();
    let open_frame = render(&open);
    let unshadowed = layer(&open_frame, "key");

    let kept = |i: usize| key[i] / unshadowed[i].max(1e-6);
    // The cheat, by hand: both slats are centred on (-0.9, 2.015, 1.38),
    // so that is where the X crosses. Cast from the shadow's own camera
    // (its `from`) onto the face (head, nose and eyes: spheres from the
    // file), the crossing lands where the key is in shadow; cast from the
    // key's apex, it would land elsewhere, where the cheated render is lit,
    // and the same shadow without its camera (the key's own frame) puts it
    // there instead.
    let slats = Vec3::new(-0.9, 2.015, 1.38);
    let face = [
        ("head", Vec3::new(0.0, 1.22, 0.0), 0.36),
        ("nose", Vec3::new(0.0, 1.26, 0.36), 0.05),
        ("eye_l", Vec3::new(-0.11, 1.36, 0.315), 0.045),
        ("eye_r", Vec3::new(0.11, 1.36, 0.315), 0.045),
    ];
    let camera = origin_of(&doc.shadows[0].camera.as_ref().expect("cheated").placement);
    let apex = origin_of(&doc.lights[0].params.placement);
    let (cheated, on) = first_sphere(camera, slats, &face).expect("the X falls on the face");
    let (honest, on_honest) = first_sphere(apex, slats, &face).expect("on the face");
    let (at, at_honest) = (pixel_of(&doc, cheated), pixel_of(&doc, honest));
    let ids = |n: &str| doc.objects.iter().position(|o| o.name == n).unwrap() as f32;
    assert_eq!(frame.id[at], ids(on), "the crossing's pixel sees the {on}");
    assert_eq!(frame.id[at_honest], ids(on_honest));
    let apart = |a: usize, b: usize| {
        let w = frame.width as i64;
        let (a, b) = (a as i64, b as i64);
        (a % w - b % w).abs().max((a / w - b / w).abs())
    };
    assert!(
        apart(at, at_honest) >= 8,
        "{cheated} and {honest} are apart"
    );
    assert!(
        kept(at) < 0.5,
        "the cheated crossing is shadowed: {}",
        kept(at)
    );
    assert!(
        kept(at_honest) > 0.9,
        "the apex's crossing is lit: {}",
        kept(at_honest)
    );
    let mut uncheated = doc.clone();
    uncheated.shadows[0].camera = None;
    let from_apex = render(&uncheated);
    let kept_apex = |i: usize| layer(&from_apex, "key")[i] / unshadowed[i].max(1e-6);
    assert!(
        kept_apex(at_honest) < 0.5,
        "from the apex: {}",
        kept_apex(at_honest)
    );
    assert!(kept_apex(at) > 0.9, "from the apex: {}", kept_apex(at));
    let eyes = pixels_of(&doc, &frame, |n| n.starts_with("eye_"));
    let mouth = pixels_of(&doc, &frame, |n| n == "mouth");
    assert!(
        eyes.len() > 10 && mouth.len() > 10,
        "eyes {}, mouth {}",
        eyes.len(),
        mouth.len()
    );
    for &i in eyes.iter().chain(&mouth) {
        if unshadowed[i] > 0.01 {
            assert!(
                kept(i) > 0.97,
                "pixel {i} (object {}) shadowed: {}",
                frame.id[i],
                kept(i)
            );
        }
    }
    let head = pixels_of(&doc, &frame, |n| n == "head");
    let crossed = head
        .iter()
        .filter(|&&i| unshadowed[i] > 0.01 && kept(i) < 0.3)
        .count();
    assert!(
        crossed * 20 > head.len(),
        "the X covers {crossed} of {} head pixels",
        head.len()
    );

    // Blockers: the wall is darker with them than without.
    let wall = pixels_of(&doc, &frame, |n| n == "wall");
    let mut unblocked = doc.clone();
    for l in &mut unblocked.lights {
        l.blockers.clear();
    }
    let bright = render(&unblocked);
    let sum = |f: &Frame| -> f32 {
        wall.iter()
            .map(|&i| f.beauty[i][0] + f.beauty[i][1] + f.beauty[i][2])
            .sum()
    };
    assert!(
        sum(&frame) < 0.75 * sum(&bright),
        "{} vs {}",
        sum(&frame),
        sum(&bright)
    );
    // ... and the face is not: they darken the background only.
    let face = |f: &Frame| -> f32 { head.iter().map(|&i| f.beauty[i][0]).sum() };
    assert!((face(&frame) - face(&bright)).abs() < 1e-3 * face(&bright));
}

/// Plate 6: the rain cookie is a sequence of files, one per frame, and the
/// rain light changes from frame to frame (nothing else does); the grazing
/// light lights only the desk, the rim light only the character.
#[test]
fn plate6_animated_rain_grazing_desk_light_and_character_only_rim() {
    let f1 = load_at("plate6.rig", Some(1.0), 64, 48);
    let f2 = load_at("plate6.rig", Some(2.0), 64, 48);
    let rain_file = |d: &Document| match &d.textures.iter().find(|t| t.name == "rain").unwrap().kind
    {
        TextureKind::Cookie { file, .. } => file.clone(),
        other => panic!("{other:?}"),
    };
    assert!(
        rain_file(&f1).ends_with("rain.0001.png"),
        "{:?}",
        rain_file(&f1)
    );
    assert!(
        rain_file(&f2).ends_with("rain.0002.png"),
        "{:?}",
        rain_file(&f2)
    );
    let (a, b) = (render(&f1), render(&f2));
    let (ra, rb) = (layer(&a, "rain"), layer(&b, "rain"));
    let changed = ra
        .iter()
        .zip(&rb)
        .filter(|(x, y)| (**x - **y).abs() > 1e-3)
        .count();
    assert!(
        changed > ra.len() / 50,
        "the rain moved in only {changed} pixels"
    );
    assert_eq!(
        layer(&a, "key"),
        layer(&b, "key"),
        "only the rain is animated"
    );

    let desk = pixels_of(&f1, &a, |n| n == "desk");
    let graze = layer(&a, "graze");
    for i in 0..graze.len() {
        if !desk.contains(&i) {
            assert_eq!(graze[i], 0.0, "graze at pixel {i} (object {})", a.id[i]);
        }
    }
    assert!(desk.iter().any(|&i| graze[i] > 0.01));
    let character = pixels_of(&f1, &a, |n| n.starts_with("char_"));
    let rim = layer(&a, "rim");
    for i in 0..rim.len() {
        if !character.contains(&i) {
            assert_eq!(rim[i], 0.0, "rim at pixel {i}");
        }
    }
    assert!(character.iter().any(|&i| rim[i] > 0.01));

    // The cheat, by hand: the head (a sphere at (0, 1.63, -0.4)) cast from
    // the shadow's own camera falls on the wall (the plane z = -1.6) up and
    // to the left, where the key is in shadow; from the key's apex it would
    // fall lower and nearer the character, where the cheated render is lit
    // (and the same shadow without its camera darkens it instead). The
    // projection of a sphere's centre lies inside its shadow, by at least
    // its radius times the magnification (here over 0.2 units, 4 pixels).
    let doc = load_at("plate6.rig", Some(1.0), 160, 120);
    let head = Vec3::new(0.0, 1.63, -0.4);
    let on_wall = |from: Vec3| {
        let p = from + (head - from) * ((-1.6 - from.z) / (head.z - from.z));
        assert!(p.y > 0.0 && p.x.abs() < 7.0, "{p} is on the wall");
        // Not on the desk first: where the ray drops to the desk's top
        // (y = 0.8), it is already behind it (the desk ends at z = -1.2).
        let top = from + (head - from) * ((0.8 - from.y) / (head.y - from.y));
        assert!(p.y > 0.8 || top.z < -1.2, "{top} is not on the desk");
        p
    };
    let camera = origin_of(&doc.shadows[0].camera.as_ref().expect("cheated").placement);
    let apex = origin_of(
        &doc.lights
            .iter()
            .find(|l| l.name == "key")
            .unwrap()
            .params
            .placement,
    );
    let (cheated, honest) = (on_wall(camera), on_wall(apex));
    let (at, at_honest) = (pixel_of(&doc, cheated), pixel_of(&doc, honest));
    let frame = render(&doc);
    let mut open = doc.clone();
    light(&mut open, "key").shadows.clear();
    let unshadowed = layer(&render(&open), "key");
    let mut uncheated = doc.clone();
    uncheated.shadows[0].camera = None;
    let from_apex = layer(&render(&uncheated), "key");
    let key = layer(&frame, "key");
    let wall = doc.objects.iter().position(|o| o.name == "wall").unwrap() as f32;
    for i in [at, at_honest] {
        assert_eq!(frame.id[i], wall, "pixel {i} sees the wall");
        assert!(unshadowed[i] > 0.01, "the key lights pixel {i}");
    }
    let kept = |l: &[f32], i: usize| l[i] / unshadowed[i];
    assert!(
        kept(&key, at) < 0.5,
        "cheated shadow at {cheated}: {}",
        kept(&key, at)
    );
    assert!(
        kept(&key, at_honest) > 0.9,
        "lit at {honest}: {}",
        kept(&key, at_honest)
    );
    assert!(
        kept(&from_apex, at_honest) < 0.5,
        "{}",
        kept(&from_apex, at_honest)
    );
    assert!(kept(&from_apex, at) > 0.9, "{}", kept(&from_apex, at));
}

/// The door: the hall light on the back wall grows as the door opens,
/// from nothing at frame 1 (closed) to most of the shaft at frame 24.
#[test]
fn door_opens_over_the_frames() {
    let mut last = -1.0f32;
    let mut first = 0.0;
    for f in [1.0, 8.0, 16.0, 24.0] {
        let doc = load_at("door.rig", Some(f), 48, 36);
        let frame = render(&doc);
        let hall = layer(&frame, "hall");
        let wall = pixels_of(&doc, &frame, |n| n == "wall");
        let on_wall: f32 = wall.iter().map(|&i| hall[i]).sum();
        assert!(on_wall > last, "frame {f}: {on_wall} after {last}");
        if f == 1.0 {
            first = on_wall;
        }
        last = on_wall;
    }
    assert!(first < 0.01 * last, "closed {first}, open {last}");
}
