//! Ray-traced shadows (`[[shadow]] method = "raytraced"`) through `.rig`
//! files (`render/tests/rigs/`), each against a derivation of its own: the
//! shadow of a card projected by hand from the shadow's origin, the map
//! method on the same scene, the offset the format documents for `bias`,
//! and the analytic penumbra of a disk source behind a straight edge.
//!
//! The scenes are seen from straight above by an orthographic camera, so a
//! floor pixel's point is where its centre's camera ray meets y = 0; one
//! sample per pixel, box filter. Points are classified only when they lie
//! farther than a margin (two to three pixels) from every predicted shadow
//! edge, so where inside a pixel its one sample falls does not matter.

use glam::Vec3;
use lightrig::{ShadowMethod, ShadowTarget};
use lightrig_render::{Camera, Frame, RenderOptions, Scene};
use rig::Document;
use std::path::Path;

fn load(name: &str) -> Document {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/rigs")
        .join(name);
    rig::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn scene(doc: &Document) -> Scene {
    Scene::from_document(doc).unwrap_or_else(|e| panic!("{e}"))
}

fn render(doc: &Document) -> Frame {
    lightrig_render::render(&scene(doc), &RenderOptions::default()).expect("render")
}

/// Light `name`'s layer.
fn layer<'a>(frame: &'a Frame, name: &str) -> &'a [Vec3] {
    &frame
        .lights
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no layer {name}"))
        .pixels
}

/// The index of object `name` in the document (its `id`).
fn id(doc: &Document, name: &str) -> f32 {
    doc.objects.iter().position(|o| o.name == name).unwrap() as f32
}

/// Every pixel that sees the floor, with the floor point (y = 0) its
/// centre's camera ray meets.
fn floor_pixels(doc: &Document, frame: &Frame) -> Vec<(usize, Vec3)> {
    let camera = Camera::new(&doc.camera, frame.width, frame.height).unwrap();
    let floor = id(doc, "floor");
    (0..frame.id.len())
        .filter(|&i| frame.id[i] == floor)
        .map(|i| {
            let (x, y) = (i as u32 % frame.width, i as u32 / frame.width);
            let ray = camera.ray(x as f32 + 0.5, y as f32 + 0.5);
            let t = -ray.origin.y / ray.direction.y;
            (i, ray.origin + ray.direction * t)
        })
        .collect()
}

/// The map method with the documented defaults (`docs/rig-format.md`).
fn map_method() -> ShadowMethod {
    ShadowMethod::Map {
        resolution: 1024,
        blur: 0.002,
        samples: 16,
        bias: 0.02,
        slope_bias: 1.0,
        file: None,
        save: None,
    }
}

/// The document with every light's shadows removed.
fn unshadowed(doc: &Document) -> Document {
    let mut open = doc.clone();
    for l in &mut open.lights {
        l.shadows.clear();
    }
    open
}

/// Where the segment from floor point `p` to `source` crosses the plane
/// y = `h` (between them), by hand: `p + s (source − p)` with
/// `s = (h − p.y) / (source.y − p.y)`.
fn crossing(p: Vec3, source: Vec3, h: f32) -> Vec3 {
    p + (source - p) * ((h - p.y) / (source.y - p.y))
}

/// How far, at least, `q` (on the plane of a square card) is from the
/// card's edges: positive inside the square of half-size `half` around
/// `centre` (x and z), negative outside.
fn inside_square(q: Vec3, centre: Vec3, half: f32) -> f32 {
    (half - (q.x - centre.x).abs()).min(half - (q.z - centre.z).abs())
}

/// `shared_raytraced.rig`: the key at A and the fill at B share one
/// ray-traced shadow, which has no camera, so its origin is A (the first
/// light with a shape that names it; the fill comes first in the file but
/// has none). A floor point is dark for both lights exactly when the
/// segment from it to A crosses the card (the card's square, scaled by
/// 5/3 from A onto the floor); the fill is lit where the card hides B. The
/// map method on the same shared shadow (its camera is the key's frame,
/// at A) gives the same layers away from the edges.
#[test]
fn a_shared_raytraced_shadow_is_cast_from_its_own_origin_for_every_light() {
    let doc = load("shared_raytraced.rig");
    assert!(doc.shadows[0].camera.is_none() && doc.lights[0].params.shape.is_none());
    let (a, b) = (Vec3::new(-2.0, 5.0, 0.0), Vec3::new(3.0, 4.0, 1.0));
    let (card, half, h) = (Vec3::new(0.0, 2.0, 0.0), 0.5, 2.0);
    // The origins lightrig was handed: the key's apex for the shadow.
    let s = scene(&doc);
    assert_eq!(s.shadows().origins, vec![Some(ShadowTarget::Point(a))]);

    let traced = render(&doc);
    let mut mapped_doc = doc.clone();
    mapped_doc.shadows[0].method = map_method();
    let mapped = render(&mapped_doc);
    let open = render(&unshadowed(&doc));

    // A margin of 0.1 world units on the card is at least 0.1 · 5/3 on the
    // floor: over 3 pixels (160 pixels over 7 units).
    let margin = 0.1;
    let (mut in_a, mut in_b, mut outside) = (0, 0, 0);
    for (i, p) in floor_pixels(&doc, &traced) {
        let from_a = inside_square(crossing(p, a, h), card, half);
        let from_b = inside_square(crossing(p, b, h), card, half);
        let near_edge = from_a.abs() < margin || from_b.abs() < margin;
        if near_edge {
            continue;
        }
        for light in ["fill", "key"] {
            let (t, m, o) = (
                layer(&traced, light)[i],
                layer(&mapped, light)[i],
                layer(&open, light)[i],
            );
            if from_a > 0.0 {
                // In the shadow A casts: dark, for both lights, both methods.
                assert_eq!(t, Vec3::ZERO, "{light} at {p}: traced {t}");
                assert_eq!(m, Vec3::ZERO, "{light} at {p}: mapped {m}");
            } else {
                // Lit (also where the card hides B from the fill): the
                // unshadowed light exactly (lit points get a factor of
                // exactly 1), for both methods. (The key's cone does not
                // reach every floor point; the fill, shapeless, does.)
                assert!(
                    light == "key" || o.max_element() > 0.01,
                    "{light} lights {p}"
                );
                assert_eq!(t, o, "{light} at {p}: traced {t}, unshadowed {o}");
                assert_eq!(m, o, "{light} at {p}: mapped {m}, unshadowed {o}");
            }
        }
        if from_a > 0.0 {
            in_a += 1;
        } else if from_b > 0.0 {
            in_b += 1;
        } else {
            outside += 1;
        }
    }
    // Enough pixels of each kind: the visible part of A's shadow (x from
    // 0.5 to 2.17, beside the card) and of B's (x from -3.5 to -2).
    assert!(
        in_a > 300 && in_b > 300 && outside > 5000,
        "{in_a} {in_b} {outside}"
    );
}

/// `grazing.rig`: `bias` is an offset along the surface normal. A light 4°
/// above the floor; every shadow ray starts 0.1 (the bias) straight above
/// its floor point. So the card `low` (at 0.05, below that start) casts no
/// shadow at all, and `high` (at 0.3) is dark exactly where the segment
/// from `p + 0.1 y` to the light crosses it. Along the ray, the start would
/// be only 0.007 above the floor: `low` would shadow the floor beside it
/// and `high`'s shadow would lie about 1.4 units further along +x.
#[test]
fn raytraced_bias_offsets_along_the_normal_on_a_grazing_floor() {
    let doc = load("grazing.rig");
    let light = Vec3::new(-59.853_843, 4.185_388, 0.0);
    let bias = 0.1;
    let frame = render(&doc);
    let open = render(&unshadowed(&doc));
    let (sun, lit) = (layer(&frame, "sun"), layer(&open, "sun"));
    let (low, high) = (Vec3::new(0.0, 0.05, 0.0), Vec3::new(0.0, 0.3, 3.0));
    // The crossing moves 0.95 times as far as the floor point (the
    // segment rises 0.2 of the light's 4.1 before it crosses `high`), so
    // 0.12 on a card is 0.126 on the floor: 2.5 pixels (20 per unit).
    let margin = 0.12;
    let (mut dark, mut lit_count, mut would_be_dark) = (0, 0, 0);
    for (i, p) in floor_pixels(&doc, &frame) {
        let start = p + Vec3::Y * bias;
        let through_high = inside_square(crossing(start, light, high.y), high, 0.5);
        if through_high.abs() < margin {
            continue;
        }
        assert!(lit[i].max_element() > 0.01, "the sun lights {p}");
        if through_high > 0.0 {
            assert_eq!(sun[i], Vec3::ZERO, "{p} is in `high`'s shadow: {}", sun[i]);
            dark += 1;
        } else {
            assert_eq!(sun[i], lit[i], "{p} is lit");
            lit_count += 1;
            // Where a start along the ray (0.1 toward the light) would
            // see a card: beside `low`, and in `high`'s displaced shadow.
            let along = p + (light - p).normalize() * bias;
            if inside_square(crossing(along, light, low.y), low, 0.5) > margin
                || inside_square(crossing(along, light, high.y), high, 0.5) > margin
            {
                would_be_dark += 1;
            }
        }
    }
    assert!(dark > 200, "{dark} pixels in `high`'s shadow");
    assert!(lit_count > 5000, "{lit_count} lit pixels");
    assert!(
        would_be_dark > 400,
        "{would_be_dark} pixels tell the offsets apart"
    );
}

/// The rendered layers of the shared scene with the shadow translucent or
/// colored: in the shadow (away from its edges) each channel is the
/// unshadowed light times `1 − density · (1 − color)` (the format's
/// formula), and the same as the map method gives.
///
/// Tolerance: away from the edges both methods' visibilities are exactly
/// 0 or 1 (the map's lookups there compare against depths far from the
/// bias), so both give the factor by the same formula and the layers agree
/// to rounding: 1e-6 relative. The hand formula is computed here in f32 by
/// another association of the same product, so it agrees to 1e-6 too.
#[test]
fn translucent_and_colored_raytraced_shadows_match_the_map_method() {
    let (a, card, h) = (Vec3::new(-2.0, 5.0, 0.0), Vec3::new(0.0, 2.0, 0.0), 2.0);
    for (density, color) in [
        (0.6, Vec3::ZERO),
        (1.0, Vec3::new(1.0, 0.5, 0.2)),
        (0.7, Vec3::new(0.2, 0.9, 0.4)),
    ] {
        let mut doc = load("shared_raytraced.rig");
        doc.shadows[0].density = density;
        doc.shadows[0].color = color;
        let traced = render(&doc);
        let mut mapped_doc = doc.clone();
        mapped_doc.shadows[0].method = map_method();
        let mapped = render(&mapped_doc);
        let open = render(&unshadowed(&doc));
        let factor = Vec3::ONE - density * (Vec3::ONE - color);
        let mut shadowed = 0;
        for (i, p) in floor_pixels(&doc, &traced) {
            let from_a = inside_square(crossing(p, a, h), card, 0.5);
            if from_a.abs() < 0.1 {
                continue;
            }
            for light in ["fill", "key"] {
                let (t, m, o) = (
                    layer(&traced, light)[i],
                    layer(&mapped, light)[i],
                    layer(&open, light)[i],
                );
                let want = if from_a > 0.0 { o * factor } else { o };
                let close =
                    |x: Vec3, y: Vec3| (x - y).abs().max_element() <= 1e-6 * y.max_element();
                assert!(close(t, want), "{light} at {p}: traced {t}, want {want}");
                assert!(close(m, t), "{light} at {p}: mapped {m}, traced {t}");
            }
            shadowed += usize::from(from_a > 0.0);
        }
        assert!(shadowed > 300, "{shadowed}");
    }
}

/// The share of a disk of radius `r` on the far side of a line at signed
/// distance `d` from its centre (d > 0: the centre is on the near side):
/// the circular segment `r² acos(d/r) − d √(r² − d²)` over `π r²`.
fn segment_share(d: f32, r: f32) -> f32 {
    let d = f64::from(d.clamp(-r, r));
    let r = f64::from(r);
    ((r * r * (d / r).acos() - d * (r * r - d * d).sqrt()) / (std::f64::consts::PI * r * r)) as f32
}

/// `soft.rig`: a disk of radius R = 0.5 around O = (1, 4, 0), perpendicular
/// to the direction from the floor point p toward O, behind the card
/// y = 2, x < 0. The rays from p (started `bias` above it, at p') that the
/// card stops are those that cross the plane through p' and the card's
/// edge (the line y = 2, x = 0) on the card's side, so the disk is cut by
/// that plane's line in the disk's plane: the visible share is a circular
/// segment (`segment_share`) at the signed distance of O from that line,
/// `δ / |m⊥|`, where `m` is the plane's unit normal, `δ = m · (O − p')`
/// and `m⊥` is `m` without its part along the disk's axis.
///
/// Tolerance: each lookup counts 256 rays toward a correlated
/// multi-jittered pattern over the disk (`r = R √a`, `φ = 2π b`), seeded by
/// the point. Only the samples whose strata (a 16 × 16 grid in (a, b),
/// which the polar map turns into 16 rings of 16 sectors) the cutting line
/// crosses can land on either side; a line crosses each ring at most twice
/// and at most 16 + 2 sector boundaries, so at most about 3 · 16 = 48 of
/// the 256 strata, each off by 0 or ±1/256 with an independent jitter: a
/// standard deviation σ of at most √48 / (2 · 256) ≈ 0.014. We allow 4σ =
/// 0.055 at each point, and σ itself for the root-mean-square error over
/// the points inside the penumbra (their patterns are independent, so the
/// RMS estimates the true deviation, which is below the bound): that
/// catches a systematic error the single points could hide (a disk 10 %
/// too wide gives an RMS of 0.021 here).
#[test]
fn soft_raytraced_shadows_follow_the_analytic_penumbra_of_a_disk() {
    let doc = load("soft.rig");
    let s = scene(&doc);
    let (origin, radius, bias) = (Vec3::new(1.0, 4.0, 0.0), 0.5, 1e-4);
    let lamp = &s.lights()[0];
    let occluder = s.occluder().with_normal(Vec3::Y);
    let edge = (Vec3::new(0.0, 2.0, 0.0), Vec3::Z);
    let (mut n, mut squares) = (0, 0.0f32);
    let mut seen = (false, false);
    for k in 0..25 {
        // Across the penumbra and a little beyond (x from -1.7 to -0.3),
        // at a z off the axis so that the disk is tilted.
        let p = Vec3::new(-1.7 + 1.4 * k as f32 / 24.0, 0.0, 0.3);
        let start = p + Vec3::Y * bias;
        let axis = (origin - start).normalize();
        let m = (edge.0 - start).cross(edge.1).normalize();
        let delta = m.dot(origin - start);
        let m_perp = m - axis * m.dot(axis);
        let d = delta / m_perp.length();
        // Which side is the lit one: O itself is seen past the edge when
        // the segment from p' to O crosses y = 2 at x >= 0.
        let o_visible = crossing(start, origin, 2.0).x >= 0.0;
        let expected = if o_visible {
            1.0 - segment_share(d.abs(), radius)
        } else {
            segment_share(d.abs(), radius)
        };
        let got = lamp.probe_with(p, &occluder).factors.shadow;
        assert!(got.x == got.y && got.y == got.z, "{got}");
        let err = got.x - expected;
        assert!(
            err.abs() <= 0.055,
            "at {p}: {} rendered, {expected} analytic",
            got.x
        );
        if expected > 0.0 && expected < 1.0 {
            squares += err * err;
            n += 1;
        }
        seen.0 |= expected > 0.2 && expected < 0.8;
        seen.1 |= expected == 0.0 || expected == 1.0;
    }
    assert!(seen.0 && seen.1 && n >= 15, "the points cross the penumbra");
    let rms = (squares / n as f32).sqrt();
    assert!(rms <= 0.014, "RMS error {rms} over {n} points");
}
