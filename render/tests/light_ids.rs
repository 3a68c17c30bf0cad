//! A material's response to light ids (section 2.7: "an identifier for
//! each light source so that surfaces can react differently to specific
//! lights"), through a `.rig` file and the rendered layers.
//!
//! The independent derivation is linearity: a light's share of a surface
//! is linear in the light, so a material's gain `g` for id 2 must give, on
//! that material, exactly the layers of a scene whose id-2 lights are `g`
//! times as intense (and a tint, lights of the tinted color), while every
//! other surface and every other light's layer stays as without the rule.
//! The scene has no fog, one sample per pixel and a box filter, so each
//! pixel is one surface, told apart by the `id` AOV.

use glam::Vec3;
use lightrig_render::{render, Frame, RenderOptions, Scene};

/// A floor (object 0, material "floor") and a ball (object 1, the default
/// material) under three shapeless lights: "one" (id 1), "two" and "three"
/// (both id 2; "two" has a color and a specular highlight on the floor).
/// `{rules}` goes into the floor's material; `{two}` and `{three}` are
/// the intensity and color of lights "two" and "three" ([`TWO`], [`THREE`]
/// unless a test changes them).
const SCENE: &str = r#"
[render]
width = 32
height = 24
spp = 1

[camera]
from = [0, 5, 6]
to = [0, 0.5, 0]

[[light]]
name = "one"
id = 1
shape = "none"
from = [3, 5, 2]
to = [0, 0, 0]
intensity = 0.7

[[light]]
name = "two"
id = 2
shape = "none"
from = [-2, 3, 4]
to = [0, 0, 0]
{two}

[[light]]
name = "three"
id = 2
shape = "none"
from = [0, 6, -3]
to = [0, 0, 0]
{three}

[[material]]
name = "floor"
color = [0.7, 0.6, 0.5]
ks = 0.4
roughness = 0.2
{rules}

[[object]]
name = "floor"
primitive = "plane"
size = 40
material = "floor"

[[object]]
name = "ball"
primitive = "sphere"
radius = 1
translate = [0, 1, 0]
"#;

const TWO: &str = "intensity = 0.9\ncolor = [1, 0.8, 0.6]";
const THREE: &str = "intensity = 0.5";

const FLOOR: f32 = 0.0;
const BALL: f32 = 1.0;

fn scene(rules: &str, two: &str, three: &str) -> String {
    SCENE
        .replace("{rules}", rules)
        .replace("{two}", two)
        .replace("{three}", three)
}

fn render_text(text: &str) -> Frame {
    let doc = rig::parse_str(text, None).unwrap_or_else(|e| panic!("{e}"));
    let scene = Scene::from_document(&doc).expect("scene");
    let options = RenderOptions {
        threads: 1,
        crop: None,
        progress: false,
    };
    render(&scene, &options).expect("render")
}

fn layer<'a>(frame: &'a Frame, name: &str) -> &'a [Vec3] {
    &frame
        .lights
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no layer {name}"))
        .pixels
}

/// The pixels that see `object`, with the index of each.
fn pixels_of(frame: &Frame, object: f32) -> Vec<usize> {
    let p: Vec<usize> = (0..frame.id.len())
        .filter(|&i| frame.id[i] == object)
        .collect();
    assert!(
        p.len() > 20,
        "too few pixels of object {object}: {}",
        p.len()
    );
    p
}

#[track_caller]
fn assert_close(a: Vec3, b: Vec3, what: &str) {
    let tol = 2e-6 * (1.0 + a.abs().max(b.abs()).max_element());
    assert!((a - b).abs().max_element() <= tol, "{what}: {a} vs {b}");
}

/// Every light's layer sums to the beauty, pixel by pixel.
#[track_caller]
fn layers_sum_to_the_beauty(frame: &Frame) {
    for i in 0..frame.beauty.len() {
        let sum: Vec3 = frame.lights.iter().map(|l| l.pixels[i]).sum();
        let b = frame.beauty[i];
        assert_close(sum, Vec3::new(b[0], b[1], b[2]), "layers vs beauty");
    }
}

#[test]
fn a_gain_for_an_id_is_that_id_s_lights_dimmed_on_that_material_only() {
    let plain = render_text(&scene("", TWO, THREE));
    let ruled = render_text(&scene("light_gain = { 2 = 0.5 }", TWO, THREE));
    // The id-2 lights at half intensity, for every surface.
    let dimmed = render_text(&scene(
        "",
        "intensity = 0.45\ncolor = [1, 0.8, 0.6]",
        "intensity = 0.25",
    ));
    let floor = pixels_of(&plain, FLOOR);
    let ball = pixels_of(&plain, BALL);
    assert_eq!(plain.id, ruled.id);
    for name in ["two", "three"] {
        let (p, r) = (layer(&plain, name), layer(&ruled, name));
        let d = layer(&dimmed, name);
        for &i in &floor {
            assert!(p[i].max_element() > 0.0, "{name} lights the floor at {i}");
            // Halving is exact in floating point.
            assert_eq!(r[i], p[i] * 0.5, "{name} on the floor at {i}");
            assert_close(r[i], d[i], "gain vs a dimmer light");
        }
        for &i in &ball {
            assert_eq!(r[i], p[i], "{name} on the ball at {i}");
        }
    }
    // The id-1 light is untouched everywhere.
    assert_eq!(layer(&ruled, "one"), layer(&plain, "one"));
    layers_sum_to_the_beauty(&ruled);
}

#[test]
fn a_tint_for_an_id_is_that_light_in_the_tinted_color() {
    let tint = "light_tint = { 2 = [1, 0.5, 0.25] }\nlight_gain = { 2 = 2 }";
    let ruled = render_text(&scene(tint, TWO, THREE));
    // Light "two" is [1, 0.8, 0.6] · 0.9; tinted and doubled on the floor:
    // [1, 0.4, 0.15] · 1.8. Light "three" (white) becomes [1, 0.5, 0.25] · 1.
    let recolored = render_text(&scene(
        "",
        "color = [1, 0.4, 0.15]\nintensity = 1.8",
        "color = [1, 0.5, 0.25]\nintensity = 1.0",
    ));
    let plain = render_text(&scene("", TWO, THREE));
    for &i in &pixels_of(&ruled, FLOOR) {
        for name in ["two", "three"] {
            assert_close(
                layer(&ruled, name)[i],
                layer(&recolored, name)[i],
                &format!("{name} at {i}"),
            );
        }
    }
    for &i in &pixels_of(&ruled, BALL) {
        for name in ["two", "three"] {
            assert_eq!(layer(&ruled, name)[i], layer(&plain, name)[i]);
        }
    }
    layers_sum_to_the_beauty(&ruled);
}

#[test]
fn only_light_ids_zeroes_the_other_lights_on_that_material() {
    let plain = render_text(&scene("", TWO, THREE));
    let only = render_text(&scene("only_light_ids = [1]", TWO, THREE));
    let floor = pixels_of(&plain, FLOOR);
    let ball = pixels_of(&plain, BALL);
    for name in ["two", "three"] {
        let (p, o) = (layer(&plain, name), layer(&only, name));
        for &i in &floor {
            assert!(p[i].max_element() > 0.0);
            assert_eq!(o[i], Vec3::ZERO, "{name} on the floor at {i}");
        }
        for &i in &ball {
            assert_eq!(o[i], p[i], "{name} on the ball at {i}");
        }
    }
    assert_eq!(layer(&only, "one"), layer(&plain, "one"));
    layers_sum_to_the_beauty(&only);
    // The floor's beauty is then light "one" alone: the image with the
    // id-2 lights disabled.
    let alone = render_text(&scene("", "enabled = false", "enabled = false"));
    for &i in &floor {
        assert_eq!(only.beauty[i], alone.beauty[i], "floor beauty at {i}");
    }
}
