//! The light model's loose ends through the binary: per-side lamp-face
//! edges seen by `lightrig probe` against the superellipse window at depth
//! z computed by hand, and a light placed by a keyed `transform` rendered
//! with `lightrig render --frames` against the still scene placed by the
//! hand-composed matrix.

mod common;
use common::lightrig;

use glam::{Mat4, Vec3};
use lightrig::{ColorSpace, ImageCache};
use serde_json::Value;
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// A truncated pyramid from a lamp face, apex at the origin looking down
/// +Z with up +Y, so light space is world space (+x is the light's left).
/// Rectangular (roundness 0: the clip is the product of one linear edge
/// per axis), linear edges, no falloff.
const LAMP: &str = r#"
[[light]]
name = "lamp"
from = [0, 0, 0]
to = [0, 0, 1]
up = [0, 1, 0]
roundness = 0
edge_curve = "linear"
lamp_width = 1
lamp_height = 0.5
width = 0.2
height = 0.1
width_edge = 0
height_edge = 0
left_edge = 0.1
lamp_left_edge = 0.5
lamp_right_edge = 0.1
lamp_top_edge = 0.4
lamp_bottom_edge = 0.2
"#;

/// The shape factor by hand. At depth z the inner half-sizes are
/// `lamp + z · slope`: (1 + 0.2 z, 0.5 + 0.1 z); the outer curve adds the
/// side's `lamp_<side>_edge + z · <side>_edge`: left 0.5 + 0.1 z, right
/// 0.1, top 0.4, bottom 0.2. With roundness 0 and linear edges the clip
/// is (1 − ramp_x)(1 − ramp_y), ramp = clamp((|c| − inner) / edge, 0, 1).
fn by_hand(p: Vec3) -> f64 {
    let (x, y, z) = (f64::from(p.x), f64::from(p.y), f64::from(p.z));
    let (inner_x, inner_y) = (1.0 + 0.2 * z, 0.5 + 0.1 * z);
    let edge_x = if x >= 0.0 { 0.5 + 0.1 * z } else { 0.1 };
    let edge_y = if y >= 0.0 { 0.4 } else { 0.2 };
    let ramp = |c: f64, inner: f64, edge: f64| ((c.abs() - inner) / edge).clamp(0.0, 1.0);
    (1.0 - ramp(x, inner_x, edge_x)) * (1.0 - ramp(y, inner_y, edge_y))
}

#[test]
fn the_probe_shows_each_side_of_the_lamp_face_with_its_own_edge() {
    let dir = tempfile::tempdir().unwrap();
    let rig = write(dir.path(), "lamp.rig", LAMP);
    let points = [
        // z = 2: inner x 1.4, left edge 0.7 (to 2.1), right edge 0.1.
        (Vec3::new(1.575, 0.0, 2.0), 0.75),
        (Vec3::new(-1.45, 0.0, 2.0), 0.5),
        // The mirror image of the first point is beyond the right edge.
        (Vec3::new(-1.575, 0.0, 2.0), 0.0),
        // Inner y 0.7; top edge 0.4, bottom edge 0.2.
        (Vec3::new(0.0, 0.8, 2.0), 0.75),
        (Vec3::new(0.0, -0.8, 2.0), 0.5),
        (Vec3::new(1.575, 0.8, 2.0), 0.5625),
        // Near the lamp face, z = 0.5: inner x 1.1, right edge still 0.1.
        (Vec3::new(-1.15, 0.0, 0.5), 0.5),
        // z = 4: inner x 1.8, left edge 0.9.
        (Vec3::new(2.25, 0.0, 4.0), 0.5),
        (Vec3::new(0.3, -0.2, 3.0), 1.0),
    ];
    let mut args = vec!["probe".to_owned(), rig, "--json".to_owned()];
    for (p, _) in &points {
        args.push("--at".into());
        args.push(format!("{},{},{}", p.x, p.y, p.z));
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (ok, out, err) = lightrig(&args);
    assert!(ok, "{err}");
    let lines: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), points.len());
    for ((p, hand), line) in points.iter().zip(&lines) {
        let shape = line["lights"][0]["factors"]["shape"].as_f64().unwrap();
        assert!(
            (by_hand(*p) - hand).abs() < 1e-6,
            "the hand computation at {p}"
        );
        assert!(
            (shape - hand).abs() < 1e-5,
            "shape at {p}: probe {shape}, by hand {hand}"
        );
    }
}

/// The values of one channel of an EXR, row-major over its data window.
fn channel(path: &Path, name: &str) -> Vec<f32> {
    let img = ImageCache::new()
        .load(path, ColorSpace::Linear)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let c = img
        .channel_index(name)
        .unwrap_or_else(|| panic!("{}: no channel {name}", path.display()));
    let mut v = Vec::new();
    for y in 0..img.height() {
        for x in 0..img.width() {
            v.push(img.texel(0, x, y, c));
        }
    }
    v
}

/// A soft spot over a floor, placed by `transform = {transform}`.
fn spot(transform: &str) -> String {
    format!(
        r#"
[render]
width = 32
height = 24
spp = 1

[camera]
from = [0, 3, 4]
to = [0, 0, 0]

[[light]]
name = "spot"
angle = 20
width_edge = 0.1
height_edge = 0.1
transform = {transform}
intensity = 2

[[object]]
name = "floor"
primitive = "plane"
size = 40
"#
    )
}

/// Row-major text of a matrix.
fn rows(m: Mat4) -> String {
    let r: Vec<String> = (0..4)
        .map(|i| {
            let row = m.row(i);
            format!("[{}, {}, {}, {}]", row.x, row.y, row.z, row.w)
        })
        .collect();
    format!("[{}]", r.join(", "))
}

#[test]
fn a_light_placed_by_a_keyed_transform_animates_through_render_frames() {
    // Light space looks down +Z; rotating 90 degrees about X points it
    // straight down. Frame 1: above x = −0.5; frame 3: above x = 0.5 and
    // tilted 20 degrees about Z. Halfway (frame 2), by hand: above x = 0,
    // tilted 10 degrees (slerp from q0 to Rz(20)·q0 at 1/2 is Rz(10)·q0).
    let down = Mat4::from_rotation_x(90f32.to_radians());
    let tilt = |deg: f32| Mat4::from_rotation_z(deg.to_radians());
    let at = |x: f32| Mat4::from_translation(Vec3::new(x, 4.0, 0.0));
    let key1 = at(-0.5) * down;
    let key3 = at(0.5) * tilt(20.0) * down;
    let mid = at(0.0) * tilt(10.0) * down;

    let dir = tempfile::tempdir().unwrap();
    let keyed = write(
        dir.path(),
        "keyed.rig",
        &spot(&format!("[[1, {}], [3, {}]]", rows(key1), rows(key3))),
    );
    let still = write(dir.path(), "still.rig", &spot(&rows(mid)));
    let out = dir.path().join("keyed.####.exr");
    let (ok, _, err) = lightrig(&[
        "render",
        &keyed,
        "-o",
        out.to_str().unwrap(),
        "--frames",
        "1-3",
        "--quiet",
    ]);
    assert!(ok, "{err}");
    let still_out = dir.path().join("still.exr");
    let (ok, _, err) = lightrig(&[
        "render",
        &still,
        "-o",
        still_out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(ok, "{err}");

    let frame = |n: u32| channel(&dir.path().join(format!("keyed.000{n}.exr")), "R");
    let (f1, f2, f3) = (frame(1), frame(2), frame(3));
    let reference = channel(&still_out, "R");
    assert!(reference.iter().any(|&v| v > 0.1), "the spot is in view");
    for (i, (a, b)) in f2.iter().zip(&reference).enumerate() {
        assert!(
            (a - b).abs() <= 1e-4 * (1.0 + b.abs()),
            "frame 2 vs the hand-composed still at pixel {i}: {a} vs {b}"
        );
    }
    // The light moved: frames 1 and 3 differ from frame 2 and each other.
    let moved = |a: &[f32], b: &[f32]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f32::max)
    };
    assert!(moved(&f1, &f2) > 0.1 && moved(&f3, &f2) > 0.1 && moved(&f1, &f3) > 0.1);
    // The spot's brightest column goes left to right.
    let brightest_column = |v: &[f32]| {
        let (i, _) =
            v.iter().enumerate().fold(
                (0, f32::MIN),
                |best, (i, &x)| if x > best.1 { (i, x) } else { best },
            );
        i % 32
    };
    assert!(brightest_column(&f1) < brightest_column(&f2));
    assert!(brightest_column(&f2) < brightest_column(&f3));
}
