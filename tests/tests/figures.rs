//! The paper's render figures as scenes (Barzel 1997, Figs. 1–3, 5–7 and
//! 9–16; issue 8), with the shadow tests of issue 5 and the fog tests of
//! issue 7.
//!
//! Each test loads the shipped `examples/figNN.rig` with
//! [`rig::load`], renders it small (64 × 48, one sample per pixel,
//! the box filter) and asserts what the figure demonstrates against the
//! figure it is "the same as", or against a computation by hand from the
//! paper's formulas, so that breaking the feature breaks the test. Tests
//! about surfaces turn the fog off (`doc.fog = None`, DECISIONS.md: a
//! light's layer is its surface light plus its fog); the fog tests keep it.
//!
//! With one sample per pixel and the box filter, every buffer of a pixel
//! comes from the same camera sample, so the world point a pixel shows is
//! the sample's ray times its depth ([`Shot::point`] rebuilds it and checks
//! it against the scene). The key's light space, falloff and shape are
//! recomputed here from the paper (appendices A and B) and DECISIONS.md,
//! not taken from the renderer.

use glam::{Vec2, Vec3};
use lightrig::{BlockerDesc, Light, Placement, ShadowMethod, ShapeParams};
use render::{Camera, Frame, RenderOptions, Scene};
use rig::{Document, PixelFilter};
use std::path::{Path, PathBuf};

const W: u32 = 96;
const H: u32 = 72;

// ---------------------------------------------------------------------------
// Loading and rendering
// ---------------------------------------------------------------------------

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name)
}

/// The shipped scene, at 96 × 72, one sample per pixel, box filter (fog as
/// the file says).
fn load(name: &str) -> Document {
    let mut doc = rig::load(&example(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    doc.render.width = W;
    doc.render.height = H;
    doc.render.spp = 1;
    doc.render.filter = PixelFilter::Box;
    doc
}

/// The shipped scene with the fog off: surfaces only.
fn surfaces(name: &str) -> Document {
    let mut doc = load(name);
    doc.fog = None;
    doc
}

/// A rendered document with what the tests need to read it.
struct Shot {
    doc: Document,
    scene: Scene,
    frame: Frame,
    camera: Camera,
}

fn shoot(doc: Document) -> Shot {
    assert_eq!(doc.render.spp, 1, "Shot::point needs one sample per pixel");
    let scene = Scene::from_document(&doc).unwrap_or_else(|e| panic!("scene: {e}"));
    let frame = render::render(&scene, &RenderOptions::default()).expect("render");
    let camera = Camera::new(scene.camera(), W, H).expect("camera");
    Shot {
        doc,
        scene,
        frame,
        camera,
    }
}

impl Shot {
    fn pixels(&self) -> std::ops::Range<usize> {
        0..self.frame.id.len()
    }

    fn layer(&self, name: &str) -> &[Vec3] {
        &self
            .frame
            .lights
            .iter()
            .find(|l| l.name == name)
            .unwrap_or_else(|| panic!("no layer {name}"))
            .pixels
    }

    /// The key layer's red channel (every light here is white).
    fn key(&self, i: usize) -> f32 {
        self.layer("key")[i].x
    }

    fn object(&self, name: &str) -> usize {
        self.doc
            .objects
            .iter()
            .position(|o| o.name == name)
            .unwrap_or_else(|| panic!("no object {name}"))
    }

    /// The object a pixel shows, if any.
    fn id(&self, i: usize) -> Option<usize> {
        let id = self.frame.id[i];
        (id >= 0.0).then_some(id as usize)
    }

    /// The camera ray of pixel `i`'s one sample (the renderer's pattern:
    /// `cmj(0, 1, pixel_seed(x, y))`, offset from the pixel's corner).
    fn ray(&self, i: usize) -> (Vec3, Vec3) {
        let (x, y) = ((i % W as usize) as u32, (i / W as usize) as u32);
        let (u, v) = render::sample::cmj(0, 1, render::sample::pixel_seed(x, y));
        let r = self.camera.ray(x as f32 + u, y as f32 + v);
        (r.origin, r.direction)
    }

    /// The world point pixel `i` shows (`None` on a miss), checked against
    /// the scene: the same ray finds the same object at the same depth.
    fn point(&self, i: usize) -> Option<Vec3> {
        let depth = self.frame.depth[i];
        if !depth.is_finite() {
            return None;
        }
        let (o, d) = self.ray(i);
        let hit = self
            .scene
            .geometry()
            .intersect(o, d, 0.0, f32::INFINITY)
            .expect("the pixel's ray hits");
        assert!(
            (hit.t - depth).abs() <= 1e-4 * depth.max(1.0),
            "pixel {i}: depth {depth} but the ray hits at {}",
            hit.t
        );
        assert_eq!(
            self.scene.geometry().object_of(hit.triangle) as f32,
            self.frame.id[i]
        );
        Some(o + d * depth)
    }

    /// Where the fog of pixel `i`'s ray ends: the hit, or where the ray
    /// leaves the scene.
    fn ray_end(&self, i: usize) -> f32 {
        let depth = self.frame.depth[i];
        if depth.is_finite() {
            depth
        } else {
            let (o, d) = self.ray(i);
            self.scene.geometry().exit_distance(o, d)
        }
    }

    /// The material (color red, kd) of the object pixel `i` shows.
    fn material(&self, i: usize) -> (f32, f32) {
        let object = &self.doc.objects[self.id(i).expect("a hit")];
        let name = object
            .material
            .as_ref()
            .expect("base.rig gives every object a material");
        let m = self
            .doc
            .materials
            .iter()
            .find(|m| &m.name == name)
            .expect("material");
        assert_eq!(
            (m.ka, m.ks),
            (0.0, 0.0),
            "base.rig's materials are diffuse only"
        );
        (m.color.x, m.kd)
    }

    fn light(&self, name: &str) -> &Light {
        self.scene
            .lights()
            .iter()
            .find(|l| l.name == name)
            .unwrap_or_else(|| panic!("no light {name}"))
    }
}

fn close(a: f32, b: f32, rel: f32) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + 1e-7
}

// ---------------------------------------------------------------------------
// The key light by hand (DECISIONS.md "Coordinates", appendices A and B)
// ---------------------------------------------------------------------------

/// The key's placement and radiometry, from the document: light space by
/// Gram-Schmidt, falloff `K (L/d)^alpha` (d >= L everywhere on the set).
struct Key {
    from: Vec3,
    x: Vec3,
    y: Vec3,
    z: Vec3,
    k: f32,
    alpha: f32,
    l: f32,
}

impl Key {
    fn of(doc: &Document) -> Self {
        let key = doc.lights.iter().find(|l| l.name == "key").expect("a key");
        let Placement::LookAt { from, to, up } = key.params.placement else {
            panic!("the key is placed with from/to/up");
        };
        let z = (to - from).normalize();
        let y = (up - up.dot(z) * z).normalize();
        let x = y.cross(z);
        Self {
            from,
            x,
            y,
            z,
            k: key.params.intensity,
            alpha: key.params.falloff,
            l: key.params.falloff_distance,
        }
    }

    fn local(&self, p: Vec3) -> Vec3 {
        let d = p - self.from;
        Vec3::new(d.dot(self.x), d.dot(self.y), d.dot(self.z))
    }

    /// What an unshaped key delivers at `p` (appendix B, d >= L).
    fn arriving(&self, p: Vec3) -> f32 {
        let d = (p - self.from).length();
        assert!(d >= self.l, "the set is beyond the canonical distance");
        self.k * (self.l / d).powf(self.alpha)
    }

    /// The key's diffuse share at pixel `i` before its shape and cuts:
    /// `Cs · Kd · max(0, N·L) · I(d)`; `None` on a miss.
    fn unclipped(&self, shot: &Shot, i: usize) -> Option<f32> {
        let p = shot.point(i)?;
        let (cs, kd) = shot.material(i);
        let n = shot.frame.normal[i];
        let cos = n.dot((self.from - p).normalize()).max(0.0);
        Some(cs * kd * cos * self.arriving(p))
    }
}

/// RenderMan's smoothstep (a == b is a step at a).
fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    if x < a {
        0.0
    } else if x >= b {
        1.0
    } else {
        let t = (x - a) / (b - a);
        t * t * (3.0 - 2.0 * t)
    }
}

/// Appendix A: the ray parameter q of the superellipse with radii (a, b)
/// and roundness d through the window point (px, py).
fn superellipse_q(p: Vec2, a: f32, b: f32, d: f32) -> f32 {
    let e = 2.0 / d;
    ((p.x.abs() / a).powf(e) + (p.y.abs() / b).powf(e)).powf(-d / 2.0)
}

/// Appendix A's soft clip of window point `p` between the inner radii
/// (a, b) and the outer (A, B).
fn clip(p: Vec2, inner: Vec2, outer: Vec2, d: f32) -> f32 {
    if d == 0.0 {
        (1.0 - smoothstep(inner.x, outer.x, p.x.abs()))
            * (1.0 - smoothstep(inner.y, outer.y, p.y.abs()))
    } else {
        let q = superellipse_q(p, inner.x, inner.y, d);
        let r = superellipse_q(p, outer.x, outer.y, d);
        1.0 - smoothstep(q, r, 1.0)
    }
}

fn key_shape(doc: &Document) -> ShapeParams {
    doc.lights
        .iter()
        .find(|l| l.name == "key")
        .and_then(|l| l.params.shape)
        .expect("the key has a shape")
}

/// Every hit pixel's (index, window point on z = 1, light-space point,
/// unclipped key share).
fn window_points(shot: &Shot, key: &Key) -> Vec<(usize, Vec2, Vec3, f32)> {
    shot.pixels()
        .filter_map(|i| {
            let p = shot.point(i)?;
            let l = key.local(p);
            assert!(l.z > 1.0, "the set is in front of the key");
            Some((
                i,
                Vec2::new(l.x / l.z, l.y / l.z),
                l,
                key.unclipped(shot, i)?,
            ))
        })
        .collect()
}

// ---------------------------------------------------------------------------
// Shadows by hand: occlusion rays toward the key's apex
// ---------------------------------------------------------------------------

/// How the key's apex sees pixel `i`'s point, robustly: the rays toward the
/// apex and toward six points 0.2 around it, from just off the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Seen {
    /// Every ray reaches the apex, and the surface faces the key (N·L >
    /// 0.3).
    Lit,
    /// Every ray is stopped by `object`, more than 0.1 from the point.
    Umbra(usize),
    /// Anything else (penumbra of the test's robustness, edges, self-shadow
    /// terminators).
    Unsure,
}

fn seen_from(shot: &Shot, from: Vec3, i: usize, mask: &[bool]) -> Seen {
    let Some(p) = shot.point(i) else {
        return Seen::Unsure;
    };
    let n = shot.frame.normal[i];
    let start = p + n * 2e-3;
    let mut lit = 0;
    let mut blockers = Vec::new();
    let offsets = [
        Vec3::ZERO,
        Vec3::X,
        -Vec3::X,
        Vec3::Y,
        -Vec3::Y,
        Vec3::Z,
        -Vec3::Z,
    ];
    for o in offsets {
        let target = from + o * 0.2;
        let d = target - start;
        let len = d.length();
        match shot
            .scene
            .geometry()
            .intersect_masked(start, d / len, 0.0, len, mask)
        {
            None => lit += 1,
            Some(hit) if hit.t > 0.1 => {
                blockers.push(shot.scene.geometry().object_of(hit.triangle) as usize)
            }
            Some(_) => return Seen::Unsure,
        }
    }
    // Away from the terminator, where a depth map's bias and filter darken
    // grazing surfaces a little.
    let facing = n.dot((from - p).normalize()) > 0.3;
    if lit == offsets.len() && facing {
        Seen::Lit
    } else if blockers.len() == offsets.len() && blockers.iter().all(|&b| b == blockers[0]) {
        Seen::Umbra(blockers[0])
    } else {
        Seen::Unsure
    }
}

fn all_objects(shot: &Shot) -> Vec<bool> {
    vec![true; shot.doc.objects.len()]
}

fn key_shadow(doc: &mut Document) -> &mut lightrig::ShadowDesc {
    doc.shadows
        .iter_mut()
        .find(|s| s.name == "key_shadow")
        .expect("the key's shadow")
}

// ---------------------------------------------------------------------------
// Fig. 1, 2, 3: the set, the key, selection
// ---------------------------------------------------------------------------

/// Fig. 1: "a sample scene lit only by fill lights". No key; the fills
/// light the set as they do in Fig. 2 (the key adds to them, nothing
/// else), and no light scatters in the fog (the fills have `fog = false`).
#[test]
fn fig01_is_lit_by_the_fills_alone() {
    let fig01 = load("fig01.rig");
    let names: Vec<_> = fig01.lights.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["fill1", "fill2"]);
    let with_fog = shoot(fig01);
    assert!(!with_fog.frame.fog.is_empty(), "the scene has fog");
    assert!(
        with_fog.frame.fog.iter().all(|f| *f == Vec3::ZERO),
        "no light of Fig. 1 scatters in the fog"
    );
    let fig02 = shoot(load("fig02.rig"));
    assert!(
        fig02.frame.fog.iter().filter(|f| f.x > 1e-3).count() > 300,
        "the key of Fig. 2 shows in the fog"
    );

    let fig01 = shoot(surfaces("fig01.rig"));
    let fig02 = shoot(surfaces("fig02.rig"));
    let mut lit = 0;
    for i in fig01.pixels() {
        let fills = fig02.layer("fill1")[i] + fig02.layer("fill2")[i];
        let b = fig01.frame.beauty[i];
        assert!((Vec3::new(b[0], b[1], b[2]) - fills).abs().max_element() <= 1e-6);
        if fig01.id(i).is_some() {
            assert!(fills.x > 0.0, "pixel {i}: the fills light every surface");
            lit += 1;
        }
    }
    assert_eq!(lit, fig01.pixels().len(), "the set fills the frame");
}

/// Fig. 3: "Same as Fig. 2, but the torus is unaffected by the key light."
/// The torus's pixels have no key light and equal the fills-only Fig. 1
/// there; every other pixel equals Fig. 2.
#[test]
fn fig03_selection_leaves_the_torus_to_the_fills() {
    let fig01 = shoot(surfaces("fig01.rig"));
    let fig02 = shoot(surfaces("fig02.rig"));
    let fig03 = shoot(surfaces("fig03.rig"));
    let torus = fig03.object("torus") as f32;
    let (mut on_torus, mut keyed_in_fig02) = (0, 0);
    for i in fig03.pixels() {
        assert_eq!(fig03.frame.id[i], fig02.frame.id[i]);
        let b3 = fig03.frame.beauty[i];
        if fig03.frame.id[i] == torus {
            on_torus += 1;
            assert_eq!(
                fig03.layer("key")[i],
                Vec3::ZERO,
                "pixel {i}: key on the torus"
            );
            let b1 = fig01.frame.beauty[i];
            for c in 0..4 {
                assert!(
                    (b3[c] - b1[c]).abs() <= 1e-6,
                    "pixel {i}: torus differs from Fig. 1"
                );
            }
            if fig02.key(i) > 1e-3 {
                keyed_in_fig02 += 1;
            }
        } else {
            let b2 = fig02.frame.beauty[i];
            for c in 0..4 {
                assert!(
                    (b3[c] - b2[c]).abs() <= 1e-6,
                    "pixel {i}: differs from Fig. 2"
                );
            }
        }
    }
    assert!(on_torus > 60, "the torus is in view ({on_torus} pixels)");
    assert!(
        keyed_in_fig02 > on_torus / 2,
        "in Fig. 2 the key lights the torus ({keyed_in_fig02} of {on_torus} pixels)"
    );
}

// ---------------------------------------------------------------------------
// Figs. 5, 6, 7: shape
// ---------------------------------------------------------------------------

/// Fig. 5: "Rounded rectangle shape". With hard edges, every pixel's key
/// share is the hand computation: inside the superellipse of roundness d
/// (appendix A) it is the whole unclipped share, outside exactly zero. And
/// the shape is a rounded rectangle, not an ellipse or a rectangle: pixels
/// lit beyond the ellipse of the same radii, and dark in the rectangle's
/// corners.
#[test]
fn fig05_the_key_is_a_hard_rounded_rectangle() {
    let shot = shoot(surfaces("fig05.rig"));
    let key = Key::of(&shot.doc);
    let s = key_shape(&shot.doc);
    let d = s.roundness;
    assert!(d > 0.1 && d < 0.9, "a rounded rectangle (d = {d})");
    assert_eq!(s.edges, lightrig::SideEdges::default(), "hard edges");
    let radii = Vec2::new(s.width, s.height);
    let (mut lit, mut dark, mut beyond_ellipse, mut cut_corners) = (0, 0, 0, 0);
    for (i, w, _, full) in window_points(&shot, &key) {
        let q = superellipse_q(w, radii.x, radii.y, d);
        if (q - 1.0).abs() < 2e-3 {
            continue; // on the outline
        }
        let got = shot.key(i);
        if q > 1.0 {
            assert!(
                close(got, full, 2e-3),
                "pixel {i}: {got} inside, want {full}"
            );
            if full > 0.0 {
                lit += 1;
                if superellipse_q(w, radii.x, radii.y, 1.0) < 1.0 {
                    beyond_ellipse += 1;
                }
            }
        } else {
            assert_eq!(got, 0.0, "pixel {i}: light outside the hard shape");
            dark += 1;
            if w.x.abs() < radii.x && w.y.abs() < radii.y {
                cut_corners += 1;
            }
        }
    }
    assert!(lit > 500 && dark > 300, "lit {lit}, dark {dark}");
    assert!(
        beyond_ellipse > 20,
        "lit beyond the ellipse: {beyond_ellipse}"
    );
    assert!(
        cut_corners > 10,
        "dark in the rectangle's corners: {cut_corners}"
    );
}

/// Fig. 6: "A sheared barn door light". A hard rectangle (roundness 0)
/// with a lamp face (a truncated pyramid) and a sheared centre line: at
/// depth z the lit region is `|x − z·sx| <= lamp_width + z·width` and
/// `|y − z·sy| <= lamp_height + z·height` (light space). Both the shear and
/// the lamp face move the outline: pixels lit only because of each.
#[test]
fn fig06_the_key_is_a_sheared_truncated_barn_door() {
    let shot = shoot(surfaces("fig06.rig"));
    let key = Key::of(&shot.doc);
    let s = key_shape(&shot.doc);
    assert_eq!(s.roundness, 0.0, "a barn door is a rectangle");
    assert_eq!(s.edges, lightrig::SideEdges::default(), "hard edges");
    assert!(s.shear != Vec2::ZERO && s.lamp_width > 0.0 && s.lamp_height > 0.0);
    // Signed distance inside the barn door at light-space point l (> 0 in).
    let inside = |l: Vec3, shear: Vec2, lamp: Vec2| -> f32 {
        let c = Vec2::new(l.x, l.y) - l.z * shear;
        let half = lamp + l.z * Vec2::new(s.width, s.height);
        (half.x - c.x.abs()).min(half.y - c.y.abs())
    };
    let lamp = Vec2::new(s.lamp_width, s.lamp_height);
    let (mut lit, mut dark, mut by_shear, mut by_lamp) = (0, 0, 0, 0);
    for (i, _, l, full) in window_points(&shot, &key) {
        let m = inside(l, s.shear, lamp);
        if m.abs() < 2e-3 * l.z {
            continue;
        }
        let got = shot.key(i);
        if m > 0.0 {
            assert!(
                close(got, full, 2e-3),
                "pixel {i}: {got} inside, want {full}"
            );
            if full > 0.0 {
                lit += 1;
                by_shear += usize::from(inside(l, Vec2::ZERO, lamp) < 0.0);
                by_lamp += usize::from(inside(l, s.shear, Vec2::ZERO) < 0.0);
            }
        } else {
            assert_eq!(got, 0.0, "pixel {i}: light outside the barn door");
            dark += 1;
        }
    }
    assert!(lit > 300 && dark > 300, "lit {lit}, dark {dark}");
    assert!(by_shear > 30, "lit only because of the shear: {by_shear}");
    assert!(by_lamp > 30, "lit only because of the lamp face: {by_lamp}");
}

/// Fig. 7: "Same as Fig. 5, but with soft edges (Fig. 8)." Two nested
/// pyramids: inside the inner one the key is exactly Fig. 5's, between them
/// it is appendix A's smoothstep clip (intermediate values, where Fig. 5 is
/// either full or nothing), and outside the outer one nothing.
#[test]
fn fig07_soft_edges_grade_the_rounded_rectangle() {
    let fig05 = shoot(surfaces("fig05.rig"));
    let fig07 = shoot(surfaces("fig07.rig"));
    let key = Key::of(&fig07.doc);
    let (s5, s7) = (key_shape(&fig05.doc), key_shape(&fig07.doc));
    assert_eq!(
        (s7.width, s7.height, s7.roundness),
        (s5.width, s5.height, s5.roundness),
        "the same inner shape as Fig. 5"
    );
    let inner = Vec2::new(s7.width, s7.height);
    let outer = inner + Vec2::new(s7.edges.left, s7.edges.top);
    assert_eq!(
        (s7.edges.left, s7.edges.top),
        (s7.edges.right, s7.edges.bottom)
    );
    assert!(outer.x > inner.x && outer.y > inner.y, "soft edges");
    let (mut soft7, mut soft5, mut same) = (0, 0, 0);
    for (i, w, _, full) in window_points(&fig07, &key) {
        if full < 1e-3 {
            continue;
        }
        let want = full * clip(w, inner, outer, s7.roundness);
        let got = fig07.key(i);
        assert!(
            (got - want).abs() <= 2e-3 * full,
            "pixel {i}: {got}, want {want} (full {full})"
        );
        let (r7, r5) = (got / full, fig05.key(i) / full);
        soft7 += usize::from(r7 > 0.05 && r7 < 0.95);
        soft5 += usize::from(r5 > 0.05 && r5 < 0.95);
        if fig05.key(i) > 0.0 && superellipse_q(w, inner.x, inner.y, s7.roundness) > 1.002 {
            assert!(
                close(got, fig05.key(i), 1e-5),
                "pixel {i}: inner pyramid differs"
            );
            same += 1;
        }
    }
    assert!(soft7 > 150, "Fig. 7 grades its edge over {soft7} pixels");
    assert_eq!(soft5, 0, "Fig. 5 has hard edges");
    assert!(same > 400, "the inner pyramid is Fig. 5's ({same} pixels)");
}

// ---------------------------------------------------------------------------
// Figs. 9, 10: cutoff
// ---------------------------------------------------------------------------

fn key_cut(doc: &Document) -> (f32, f32) {
    let cut = doc
        .lights
        .iter()
        .find(|l| l.name == "key")
        .expect("a key")
        .params
        .cut;
    (cut.cutoff.expect("a cutoff"), cut.cutoff_edge)
}

/// Fig. 9: "same as Fig. 2, but with a sharp cutoff." No key light at all on
/// points farther along the key's axis than the cutoff; before it, exactly
/// Fig. 2.
#[test]
fn fig09_nothing_beyond_the_sharp_cutoff() {
    let fig02 = shoot(surfaces("fig02.rig"));
    let fig09 = shoot(surfaces("fig09.rig"));
    let key = Key::of(&fig09.doc);
    let (cutoff, edge) = key_cut(&fig09.doc);
    assert_eq!(edge, 0.0, "a sharp cutoff");
    let (mut cut, mut kept) = (0, 0);
    for (i, _, l, _) in window_points(&fig09, &key) {
        if l.z > cutoff + 1e-3 {
            assert_eq!(
                fig09.layer("key")[i],
                Vec3::ZERO,
                "pixel {i} at depth {}",
                l.z
            );
            cut += usize::from(fig02.key(i) > 1e-3);
        } else if l.z < cutoff - 1e-3 {
            assert!(
                close(fig09.key(i), fig02.key(i), 1e-6),
                "pixel {i} before the cutoff"
            );
            kept += usize::from(fig02.key(i) > 1e-3);
        }
    }
    assert!(
        cut > 200,
        "the cutoff removes Fig. 2's key from {cut} pixels"
    );
    assert!(kept > 200, "and keeps it on {kept}");
}

/// Fig. 10: "Same as Fig. 2, but with a gradual cutoff." The key is Fig. 2's
/// times `1 − smoothstep(cutoff, cutoff + edge, z)`: intermediate values over
/// the ramp, decreasing monotonically along the axis.
#[test]
fn fig10_the_gradual_cutoff_ramps_down_along_the_axis() {
    let fig02 = shoot(surfaces("fig02.rig"));
    let fig10 = shoot(surfaces("fig10.rig"));
    let key = Key::of(&fig10.doc);
    let (cutoff, edge) = key_cut(&fig10.doc);
    assert!(edge > 1.0, "a gradual cutoff");
    let mut ramp = Vec::new();
    for (i, _, l, _) in window_points(&fig10, &key) {
        let base = fig02.key(i);
        if base < 1e-3 {
            continue;
        }
        let ratio = fig10.key(i) / base;
        let want = 1.0 - smoothstep(cutoff, cutoff + edge, l.z);
        assert!(
            (ratio - want).abs() < 1e-3,
            "pixel {i}: {ratio}, want {want}"
        );
        ramp.push((l.z, ratio));
    }
    let between = ramp.iter().filter(|(_, r)| *r > 0.05 && *r < 0.95).count();
    assert!(between > 500, "intermediate values on {between} pixels");
    ramp.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in ramp.windows(2) {
        assert!(
            w[1].1 <= w[0].1 + 1e-3,
            "not monotone: {:?} then {:?}",
            w[0],
            w[1]
        );
    }
    let (first, last) = (ramp[0], ramp[ramp.len() - 1]);
    assert!(
        first.1 > 0.999 && last.1 < 0.2,
        "from {first:?} to {last:?}"
    );
}

// ---------------------------------------------------------------------------
// Figs. 11–14: shadows
// ---------------------------------------------------------------------------

/// Fig. 11: "Basic shadows. Same as Fig. 2, but with shadows from the key
/// light." Shadows only darken; on points the key's apex cannot see (an
/// umbra, by occlusion rays here) the key is exactly zero, on points it
/// sees it is Fig. 2's; the floor is darkened behind the cylinder and the
/// cube. The fills cast no shadows: their layers equal Fig. 2's.
#[test]
fn fig11_the_key_casts_shadows() {
    let fig02 = shoot(surfaces("fig02.rig"));
    let fig11 = shoot(surfaces("fig11.rig"));
    let key = Key::of(&fig11.doc);
    let mask = all_objects(&fig11);
    let floor = fig11.object("floor");
    let mut behind = vec![0usize; fig11.doc.objects.len()];
    let (mut lit, mut unsure) = (0, 0);
    for i in fig11.pixels() {
        let (k11, k02) = (fig11.key(i), fig02.key(i));
        assert!(
            k11 <= k02 * (1.0 + 1e-5) + 1e-7,
            "pixel {i}: a shadow brightens"
        );
        for fill in ["fill1", "fill2"] {
            assert_eq!(fig11.layer(fill)[i], fig02.layer(fill)[i]);
        }
        match seen_from(&fig11, key.from, i, &mask) {
            Seen::Umbra(by) => {
                assert_eq!(k11, 0.0, "pixel {i}: light in the umbra of {by}");
                if fig11.id(i) == Some(floor) && k02 > 1e-3 {
                    behind[by] += 1;
                }
            }
            Seen::Lit => {
                assert!(
                    close(k11, k02, 1e-5),
                    "pixel {i}: lit {k11} vs Fig. 2 {k02}"
                );
                lit += 1;
            }
            Seen::Unsure => unsure += 1,
        }
    }
    let (cylinder, cube) = (fig11.object("cylinder"), fig11.object("cube"));
    assert!(
        behind[cylinder] > 20,
        "cylinder's shadow on the floor: {}",
        behind[cylinder]
    );
    assert!(
        behind[cube] > 10,
        "cube's shadow on the floor: {}",
        behind[cube]
    );
    assert!(lit > 1500, "lit {lit}, unsure {unsure}");
}

/// Fig. 12: "Shadow selection. Same as Fig. 11, but the cube casts no
/// shadow." Where only the cube hides the key's apex, the floor is as
/// bright as with no shadows (Fig. 2) and dark in Fig. 11; the cylinder
/// still shadows.
#[test]
fn fig12_the_cube_casts_no_shadow() {
    let fig02 = shoot(surfaces("fig02.rig"));
    let fig11 = shoot(surfaces("fig11.rig"));
    let fig12 = shoot(surfaces("fig12.rig"));
    let key = Key::of(&fig12.doc);
    let all = all_objects(&fig12);
    let cube = fig12.object("cube");
    let mut no_cube = all.clone();
    no_cube[cube] = false;
    assert!(!fig12.doc.objects[cube].casts_shadows);
    let (mut behind_cube, mut behind_others) = (0, 0);
    for i in fig12.pixels() {
        match seen_from(&fig12, key.from, i, &all) {
            Seen::Umbra(by) if by == cube => {
                if fig12.id(i) == Some(cube) {
                    continue;
                }
                if seen_from(&fig12, key.from, i, &no_cube) == Seen::Lit {
                    assert!(
                        close(fig12.key(i), fig02.key(i), 1e-5),
                        "pixel {i} behind the cube"
                    );
                    assert_eq!(
                        fig11.key(i),
                        0.0,
                        "pixel {i}: Fig. 11 has the cube's shadow"
                    );
                    behind_cube += usize::from(fig02.key(i) > 1e-3);
                }
            }
            Seen::Umbra(_) => {
                assert_eq!(fig12.key(i), 0.0, "pixel {i}: the others still shadow");
                behind_others += 1;
            }
            _ => {}
        }
    }
    assert!(behind_cube > 10, "{behind_cube} pixels behind the cube");
    assert!(
        behind_others > 20,
        "{behind_others} pixels behind the others"
    );
}

/// Fig. 13: "Cheated shadows. All light parameters are the same as in Fig.
/// 11, but the shadow directions have been cheated so that the torus
/// slightly shadows the cylinder." The lights are Fig. 11's, only the
/// shadow camera moved. The torus's share of the cylinder's darkness is
/// measured as the key on the cylinder with the torus left out of the
/// shadow minus the key with it: in Fig. 13 it is several times Fig. 11's
/// (where the torus's shadow only clips the cylinder's rim), over a patch of
/// pixels that the torus darkens to less than half.
#[test]
fn fig13_the_cheated_torus_shadows_the_cylinder() {
    let fig11 = shoot(surfaces("fig11.rig"));
    let fig13 = shoot(surfaces("fig13.rig"));
    assert_eq!(
        fig13.doc.lights, fig11.doc.lights,
        "the lights are Fig. 11's"
    );
    assert!(
        fig13.doc.shadows[0].camera.is_some(),
        "the shadow camera is cheated"
    );
    assert!(
        fig11.doc.shadows[0].camera.is_none(),
        "Fig. 11's is the key's"
    );
    let without_torus = |shot: &Shot| {
        let mut doc = shot.doc.clone();
        key_shadow(&mut doc).exclude = vec!["torus".into()];
        shoot(doc)
    };
    let (free11, free13) = (without_torus(&fig11), without_torus(&fig13));
    let cylinder = fig13.object("cylinder") as f32;
    let (mut torus11, mut torus13, mut patch13, mut patch11) = (0.0, 0.0, 0, 0);
    for i in fig13.pixels() {
        if fig13.frame.id[i] != cylinder {
            continue;
        }
        torus11 += free11.key(i) - fig11.key(i);
        torus13 += free13.key(i) - fig13.key(i);
        patch11 += usize::from(fig11.key(i) < 0.5 * free11.key(i));
        patch13 += usize::from(fig13.key(i) < 0.5 * free13.key(i));
    }
    eprintln!(
        "torus on the cylinder: Fig. 11 {torus11} ({patch11} px), Fig. 13 {torus13} ({patch13} px)"
    );
    assert!(
        torus13 > 2.0 * torus11.max(0.0),
        "Fig. 13 {torus13} vs Fig. 11 {torus11}"
    );
    assert!(
        patch13 >= 15 && patch13 >= 2 * patch11,
        "{patch13} pixels vs {patch11}"
    );
}

/// Fig. 14: "Shared shadows. Same as Fig. 11, but the key light shares its
/// shadows with the fill lights." The key is Fig. 11's; in the key's umbra
/// the fills, which light it in Fig. 11, are inhibited too (zero); where
/// the key's apex sees the point, the fills are Fig. 11's.
#[test]
fn fig14_the_fills_share_the_key_shadow() {
    let fig11 = shoot(surfaces("fig11.rig"));
    let fig14 = shoot(surfaces("fig14.rig"));
    let key = Key::of(&fig14.doc);
    let mask = all_objects(&fig14);
    let (mut umbra, mut lit) = (0, 0);
    let mut differ = 0;
    for i in fig14.pixels() {
        differ += usize::from(!close(fig14.key(i), fig11.key(i), 1e-4));
        let fills11 = fig11.layer("fill1")[i] + fig11.layer("fill2")[i];
        let fills14 = fig14.layer("fill1")[i] + fig14.layer("fill2")[i];
        match seen_from(&fig14, key.from, i, &mask) {
            Seen::Umbra(_) => {
                assert_eq!(fills14, Vec3::ZERO, "pixel {i}: fills in the key's umbra");
                umbra += usize::from(fills11.x > 1e-3);
            }
            Seen::Lit => {
                assert!((fills14 - fills11).abs().max_element() <= 1e-5 * fills11.x.max(1.0));
                lit += 1;
            }
            Seen::Unsure => {}
        }
        assert!(fills14.x <= fills11.x * (1.0 + 1e-5) + 1e-7);
    }
    assert!(
        differ <= 3,
        "the key's shadow is Fig. 11's ({differ} pixels differ)"
    );
    assert!(umbra > 100, "fills darkened in {umbra} umbra pixels");
    assert!(lit > 1000, "{lit} pixels the key's apex sees");
}

// ---------------------------------------------------------------------------
// Figs. 15, 16: blockers
// ---------------------------------------------------------------------------

/// A blocker card by hand (DECISIONS.md "Blockers"): the crossing of the
/// segment from a point to the key's apex with the card's plane, in the
/// card's frame.
struct Card {
    center: Vec3,
    normal: Vec3,
    x: Vec3,
    y: Vec3,
    inner: Vec2,
    outer: Vec2,
    roundness: f32,
}

impl Card {
    fn of(b: &BlockerDesc) -> Self {
        let p = &b.params;
        let normal = p.normal.normalize();
        let y = (p.up - p.up.dot(normal) * normal).normalize();
        assert_eq!((p.edges.left, p.edges.top), (p.edges.right, p.edges.bottom));
        Self {
            center: p.center,
            normal,
            x: y.cross(normal),
            y,
            inner: Vec2::new(p.width, p.height),
            outer: Vec2::new(p.width + p.edges.left, p.height + p.edges.top),
            roundness: p.roundness,
        }
    }

    /// Where the segment from `p` to `apex` crosses the card's plane, in
    /// card coordinates; `None` when it does not.
    fn crossing(&self, p: Vec3, apex: Vec3) -> Option<Vec2> {
        let den = (apex - p).dot(self.normal);
        if den == 0.0 {
            return None;
        }
        let s = (self.center - p).dot(self.normal) / den;
        (s > 0.0 && s < 1.0).then(|| {
            let q = p + (apex - p) * s - self.center;
            Vec2::new(q.dot(self.x), q.dot(self.y))
        })
    }

    /// Clearly outside the outer (soft) boundary: beyond its bounding
    /// rectangle by 2 %.
    fn clear(&self, p: Vec3, apex: Vec3) -> bool {
        self.crossing(p, apex)
            .is_none_or(|c| c.x.abs() > self.outer.x * 1.02 || c.y.abs() > self.outer.y * 1.02)
    }

    /// Clearly inside the opaque inner superellipse.
    fn opaque(&self, p: Vec3, apex: Vec3) -> bool {
        self.crossing(p, apex).is_some_and(|c| {
            if self.roundness == 0.0 {
                c.x.abs() < self.inner.x * 0.98 && c.y.abs() < self.inner.y * 0.98
            } else {
                superellipse_q(c, self.inner.x, self.inner.y, self.roundness) > 1.02
            }
        })
    }
}

fn card(doc: &Document, name: &str) -> Card {
    Card::of(
        doc.blockers
            .iter()
            .find(|b| b.name == name)
            .expect("the blocker"),
    )
}

/// Fig. 15: "Faked shadow. Same as Fig. 2, but with a blocker that casts a
/// shadow." The key differs from Fig. 2 only where the segment to its apex
/// crosses the card: zero inside the opaque card, Fig. 2's outside it.
#[test]
fn fig15_the_blocker_darkens_only_its_projection() {
    let fig02 = shoot(surfaces("fig02.rig"));
    let fig15 = shoot(surfaces("fig15.rig"));
    let key = Key::of(&fig15.doc);
    let card = card(&fig15.doc, "card");
    let (mut shadowed, mut outside, mut differ_outside) = (0, 0, 0);
    for i in fig15.pixels() {
        let Some(p) = fig15.point(i) else { continue };
        let (k15, k02) = (fig15.key(i), fig02.key(i));
        assert!(
            k15 <= k02 * (1.0 + 1e-6) + 1e-7,
            "pixel {i}: the card brightens"
        );
        if card.opaque(p, key.from) {
            assert_eq!(k15, 0.0, "pixel {i}: light through the opaque card");
            shadowed += usize::from(k02 > 1e-3);
        } else if card.clear(p, key.from) {
            differ_outside += usize::from(!close(k15, k02, 1e-6));
            outside += 1;
        }
    }
    assert_eq!(
        differ_outside, 0,
        "the key changed outside the card's projection"
    );
    assert!(shadowed > 60, "the card shadows {shadowed} lit pixels");
    assert!(outside > 2500, "{outside} pixels outside the projection");
}

/// Fig. 16: "Shape trimming. Same as Fig. 2, but a large blocker has been
/// placed just in front of the rear wall". The wall gets no key light (it
/// does in Fig. 2); everything in front of the card is Fig. 2.
#[test]
fn fig16_the_back_wall_gets_no_key_light() {
    let fig02 = shoot(surfaces("fig02.rig"));
    let fig16 = shoot(surfaces("fig16.rig"));
    let wall = fig16.object("wall") as f32;
    let card = card(&fig16.doc, "wall_card");
    assert!(card.normal.z.abs() > 0.999, "the card faces the wall");
    let (mut wall_lit_in_fig02, mut in_front) = (0, 0);
    for i in fig16.pixels() {
        let Some(p) = fig16.point(i) else { continue };
        if fig16.frame.id[i] == wall {
            assert_eq!(
                fig16.layer("key")[i],
                Vec3::ZERO,
                "pixel {i}: key on the wall"
            );
            wall_lit_in_fig02 += usize::from(fig02.key(i) > 1e-3);
        } else if p.z > card.center.z + 1e-3 {
            assert!(
                close(fig16.key(i), fig02.key(i), 1e-6),
                "pixel {i} in front of the card"
            );
            in_front += 1;
        }
    }
    assert!(
        wall_lit_in_fig02 > 500,
        "Fig. 2's key lights {wall_lit_in_fig02} wall pixels"
    );
    assert!(in_front > 1000);
}

// ---------------------------------------------------------------------------
// Issue 5: ray-traced shadows, translucent and colored shadows, map files
// ---------------------------------------------------------------------------

/// Fig. 11 with `method = "raytraced"` agrees with the shadow map away from
/// the shadows' edges: on pixels that the key's apex robustly sees or
/// robustly does not, at most 1 % of the pixels differ by more than 1 % of
/// Fig. 2's key there, and the mean difference is below 0.2 % of the mean
/// key. (The two differ at edges: the map's filtered boundary, its bias.)
#[test]
fn raytraced_shadows_agree_with_the_map_away_from_edges() {
    let map = shoot(surfaces("fig11.rig"));
    let mut doc = surfaces("fig11.rig");
    key_shadow(&mut doc).method = ShadowMethod::Raytraced {
        soft_radius: 0.0,
        samples: 1,
        bias: 1e-3,
    };
    let traced = shoot(doc);
    let key = Key::of(&map.doc);
    let mask = all_objects(&map);
    let (mut n, mut differ, mut sum_diff, mut sum_key, mut umbra) = (0, 0, 0.0f64, 0.0f64, 0);
    for i in map.pixels() {
        let seen = seen_from(&map, key.from, i, &mask);
        if seen == Seen::Unsure {
            continue;
        }
        let (a, b) = (map.key(i), traced.key(i));
        n += 1;
        umbra += usize::from(matches!(seen, Seen::Umbra(_)));
        let scale = a.max(b).max(1e-3);
        differ += usize::from((a - b).abs() > 0.01 * scale);
        sum_diff += f64::from((a - b).abs());
        sum_key += f64::from(a);
    }
    let share = differ as f64 / n as f64;
    let mean = sum_diff / sum_key.max(1e-9);
    eprintln!("map vs raytraced: {differ} of {n} pixels differ ({share:.4}), mean |diff| {mean:.5} of the mean key");
    assert!(
        n > 2000 && umbra > 50,
        "{n} pixels compared, {umbra} in umbra"
    );
    assert!(share <= 0.01, "{differ} of {n} pixels differ");
    assert!(mean <= 0.002, "mean difference {mean} of the mean key");
    // And over the whole frame they are the same picture up to edges.
    let everywhere = map
        .pixels()
        .filter(|&i| (map.key(i) - traced.key(i)).abs() > 0.01 * map.key(i).max(1e-3))
        .count();
    eprintln!(
        "map vs raytraced over the whole frame: {everywhere} of {} pixels differ",
        map.pixels().len()
    );
    assert!(
        everywhere * 50 < map.pixels().len(),
        "{everywhere} pixels differ in all"
    );
}

/// Translucent (density 0.5) and colored (density 1, color [1, 0.5, 0])
/// shadows: in the umbra the key is Fig. 2's times `1 − density · (1 −
/// color)`; outside it, Fig. 2's.
#[test]
fn translucent_and_colored_shadows() {
    let fig02 = shoot(surfaces("fig02.rig"));
    for (density, color) in [(0.5, Vec3::ZERO), (1.0, Vec3::new(1.0, 0.5, 0.0))] {
        let mut doc = surfaces("fig11.rig");
        let shadow = key_shadow(&mut doc);
        shadow.density = density;
        shadow.color = color;
        let shot = shoot(doc);
        let key = Key::of(&shot.doc);
        let mask = all_objects(&shot);
        let factor = Vec3::ONE - density * (Vec3::ONE - color);
        let mut umbra = 0;
        for i in shot.pixels() {
            let (got, base) = (shot.layer("key")[i], fig02.layer("key")[i]);
            let want = match seen_from(&shot, key.from, i, &mask) {
                Seen::Umbra(_) => {
                    umbra += usize::from(base.x > 1e-3);
                    base * factor
                }
                Seen::Lit => base,
                Seen::Unsure => continue,
            };
            for c in 0..3 {
                assert!(
                    close(got[c], want[c], 1e-4),
                    "density {density}, color {color}: pixel {i} channel {c}: {got} want {want}"
                );
            }
        }
        assert!(umbra > 50, "{umbra} umbra pixels");
    }
}

/// A map saved with `save` and read back with `file` gives the same image;
/// a map read from a file is really used (Fig. 13's cheated map read into
/// Fig. 11 gives Fig. 13); a missing or corrupt map file is an error that
/// names the file and the shadow.
#[test]
fn shadow_map_files() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let saved = dir.path().join("key_shadow.exr");
    let cheated = dir.path().join("cheated.exr");
    let set = |doc: &mut Document, file: Option<&Path>, save: Option<&Path>| {
        let ShadowMethod::Map {
            file: f, save: s, ..
        } = &mut key_shadow(doc).method
        else {
            panic!("Fig. 11 uses a shadow map");
        };
        *f = file.map(Path::to_path_buf);
        *s = save.map(Path::to_path_buf);
    };

    let mut doc = surfaces("fig11.rig");
    set(&mut doc, None, Some(&saved));
    let made = shoot(doc);
    assert!(saved.is_file(), "the map was saved");
    let mut doc = surfaces("fig13.rig");
    set(&mut doc, None, Some(&cheated));
    let fig13 = shoot(doc);

    let mut doc = surfaces("fig11.rig");
    set(&mut doc, Some(&saved), None);
    let read = shoot(doc);
    let mut doc = surfaces("fig11.rig");
    set(&mut doc, Some(&cheated), None);
    let read_cheated = shoot(doc);
    let mut differs_from_fig11 = 0;
    for i in made.pixels() {
        assert!(
            close(read.key(i), made.key(i), 1e-6),
            "pixel {i}: the map read back differs"
        );
        assert!(
            close(read_cheated.key(i), fig13.key(i), 1e-6),
            "pixel {i}: not Fig. 13's map"
        );
        differs_from_fig11 += usize::from(!close(fig13.key(i), made.key(i), 1e-3));
    }
    assert!(
        differs_from_fig11 > 20,
        "the two maps differ ({differs_from_fig11} pixels)"
    );

    let missing = dir.path().join("missing.exr");
    let corrupt = dir.path().join("corrupt.exr");
    std::fs::write(&corrupt, b"this is not an OpenEXR file").expect("write");
    for bad in [&missing, &corrupt] {
        let mut doc = surfaces("fig11.rig");
        set(&mut doc, Some(bad), None);
        let message = match Scene::from_document(&doc) {
            Ok(_) => panic!("{} was accepted", bad.display()),
            Err(e) => e.to_string(),
        };
        let file_name = bad.file_name().unwrap().to_str().unwrap();
        assert!(
            message.contains(file_name),
            "{message:?} does not name {file_name}"
        );
        assert!(
            message.contains("key_shadow"),
            "{message:?} does not name the shadow"
        );
        assert!(
            message.contains("fig11.rig"),
            "{message:?} does not name the scene"
        );
    }

    // A map of the wrong size (the table says another resolution) is an
    // error too, naming the file and both sizes' key.
    let mut doc = surfaces("fig11.rig");
    set(&mut doc, Some(&saved), None);
    if let ShadowMethod::Map { resolution, .. } = &mut key_shadow(&mut doc).method {
        *resolution /= 2;
    }
    let message = match Scene::from_document(&doc) {
        Ok(_) => panic!("a map of the wrong size was accepted"),
        Err(e) => e.to_string(),
    };
    assert!(
        message.contains("key_shadow.exr") && message.contains("resolution"),
        "{message:?}"
    );
}

// ---------------------------------------------------------------------------
// Issue 7: fog
// ---------------------------------------------------------------------------

/// `∫ light(o + t d) dt` over `[0, t_end]` (red), by the midpoint rule with
/// steps of about 0.01, and the length of the ray where the light is not
/// zero.
fn light_integral(light: &Light, (o, d): (Vec3, Vec3), t_end: f32) -> (f32, f32) {
    let n = (t_end / 0.01).ceil().max(1.0) as usize;
    let h = t_end / n as f32;
    let (mut sum, mut lit) = (0.0, 0.0);
    for k in 0..n {
        let c = light.probe(o + d * (h * (k as f32 + 0.5))).color.x;
        sum += c * h;
        if c > 0.0 {
            lit += h;
        }
    }
    (sum, lit)
}

/// Fig. 2's fog is the key's alone (the fills have `fog = false`) and lies
/// only inside the key's pyramid, within its soft edge: zero on every ray
/// that the key's `ray_span` misses and on every ray along which the light
/// (probed every 0.01) is zero; on rays through the beam it is the fog's
/// density times the light integrated along the ray (thin isotropic fog),
/// within 10 %. The fog is part of the key's layer: key with fog = key
/// without + fog.
#[test]
fn fog_lies_only_inside_the_key_pyramid() {
    // A fine march (the shipped 0.4 relies on many samples per pixel to
    // average its jitter): the comparison is with the exact integral.
    let mut doc = load("fig02.rig");
    doc.fog.as_mut().expect("Fig. 2 has fog").step_length = 0.1;
    let shot = shoot(doc);
    let density = shot.doc.fog.as_ref().expect("Fig. 2 has fog").density;
    let plain = shoot(surfaces("fig02.rig"));
    let key = shot.light("key");
    let (mut outside, mut inside) = (0, 0);
    for i in shot.pixels() {
        let fog = shot.frame.fog[i];
        let with = shot.layer("key")[i];
        let without = plain.layer("key")[i];
        assert!(
            (with - (without + fog)).abs().max_element() <= 1e-5 * with.x.max(1.0),
            "pixel {i}: the key's layer is its surface light plus its fog"
        );
        assert_eq!(shot.layer("fill1")[i], plain.layer("fill1")[i]);
        let ray = shot.ray(i);
        let t_end = shot.ray_end(i);
        if key.ray_span(ray.0, ray.1, t_end).is_none() {
            assert_eq!(fog, Vec3::ZERO, "pixel {i}: fog outside the key's span");
            outside += 1;
            continue;
        }
        let (integral, lit) = light_integral(key, ray, t_end);
        if integral == 0.0 {
            // The march may still catch the very tail of the soft edge
            // between the probes.
            assert!(fog.x <= 1e-6, "pixel {i}: fog {fog} where the key is zero");
            outside += 1;
        } else if lit > 2.0 {
            let want = density * integral;
            assert!(
                (fog.x - want).abs() <= 0.1 * want,
                "pixel {i}: fog {} vs {want} (lit over {lit})",
                fog.x
            );
            inside += 1;
        }
    }
    assert!(outside > 100, "{outside} rays miss the key");
    assert!(inside > 500, "{inside} rays cross the beam");
}

/// A blocker casts a dark shaft through the fog: Fig. 15's fog is Fig. 2's
/// on every ray that never passes behind the card (as seen from the key's
/// apex), and clearly less on rays that pass behind it for a while.
#[test]
fn a_blocker_casts_a_dark_shaft_through_the_fog() {
    let fig02 = shoot(load("fig02.rig"));
    let fig15 = shoot(load("fig15.rig"));
    let key = Key::of(&fig15.doc);
    let card = card(&fig15.doc, "card");
    let (mut clear, mut shaft) = (0, 0);
    for i in fig15.pixels() {
        let (f15, f02) = (fig15.frame.fog[i].x, fig02.frame.fog[i].x);
        assert!(
            f15 <= f02 * (1.0 + 1e-6) + 1e-7,
            "pixel {i}: the card adds fog"
        );
        let (o, d) = fig15.ray(i);
        let t_end = fig15.ray_end(i);
        let n = (t_end / 0.01).ceil() as usize;
        let h = t_end / n as f32;
        let (mut behind, mut touched) = (0.0, false);
        for k in 0..n {
            let p = o + d * (h * (k as f32 + 0.5));
            if fig02.light("key").probe(p).color.x <= 0.0 {
                continue;
            }
            touched |= !card.clear(p, key.from);
            if card.opaque(p, key.from) {
                behind += h;
            }
        }
        if !touched {
            assert!(
                close(f15, f02, 1e-6),
                "pixel {i}: fog changed off the shaft"
            );
            clear += 1;
        } else if behind > 0.5 && f02 > 1e-3 {
            assert!(f15 < 0.9 * f02, "pixel {i}: shaft fog {f15} vs {f02}");
            shaft += 1;
        }
    }
    assert!(clear > 2000, "{clear} rays clear of the shaft");
    assert!(shaft > 30, "{shaft} rays through the shaft");
}

/// The fog-only light of `fog_only.rig` (Plate 4's flashlight beam) leaves
/// surfaces untouched: with fog, its layer is exactly the fog layer (the
/// only light that scatters) and nothing else; without fog, its layer is
/// zero and the image equals the render without it. The same light with
/// `surfaces = true` (and without its cutoff, which stops it short of the
/// floor) would light the floor, so the test can tell.
#[test]
fn a_fog_only_light_leaves_surfaces_untouched() {
    let doc = load("fog_only.rig");
    let beam = doc
        .lights
        .iter()
        .find(|l| l.name == "beam")
        .expect("the beam");
    assert!(!beam.surfaces && beam.fog);
    let flashlight = doc
        .lights
        .iter()
        .find(|l| l.name == "flashlight")
        .expect("flashlight");
    assert!(flashlight.surfaces && !flashlight.fog);
    let shot = shoot(doc);
    let mut glowing = 0;
    for i in shot.pixels() {
        assert_eq!(
            shot.layer("beam")[i],
            shot.frame.fog[i],
            "pixel {i}: the beam is only fog"
        );
        glowing += usize::from(shot.frame.fog[i].x > 1e-3);
    }
    assert!(
        glowing > 100,
        "the beam shows in the fog on {glowing} pixels"
    );

    let with_beam = shoot(surfaces("fog_only.rig"));
    let mut doc = surfaces("fog_only.rig");
    doc.lights.retain(|l| l.name != "beam");
    let without = shoot(doc);
    let mut doc = surfaces("fog_only.rig");
    let beam = doc.lights.iter_mut().find(|l| l.name == "beam").unwrap();
    beam.surfaces = true;
    beam.params.cut = lightrig::CutParams::default();
    let lighting = shoot(doc);
    let mut would_light = 0;
    for i in with_beam.pixels() {
        assert_eq!(with_beam.layer("beam")[i], Vec3::ZERO, "pixel {i}");
        assert_eq!(
            with_beam.frame.beauty[i], without.frame.beauty[i],
            "pixel {i}"
        );
        would_light += usize::from(lighting.layer("beam")[i].x > 1e-3);
    }
    assert!(
        would_light > 50,
        "as a surface light the beam lights {would_light} pixels"
    );
}

/// A shadow without a camera of its own takes the frame of the first light
/// with a shape that references it: Fig. 14 without its written-out camera
/// (the fills, which come first in the file, share the shadow but have no
/// shape) renders exactly as with it.
#[test]
fn shared_shadow_defaults_to_the_shaped_light_frame() {
    let with_camera = shoot(surfaces("fig14.rig"));
    let mut doc = surfaces("fig14.rig");
    assert!(key_shadow(&mut doc).camera.is_some());
    key_shadow(&mut doc).camera = None;
    let default_camera = shoot(doc);
    let mut differ = 0;
    for i in with_camera.pixels() {
        for layer in ["key", "fill1", "fill2"] {
            let (a, b) = (with_camera.layer(layer)[i], default_camera.layer(layer)[i]);
            differ += usize::from(!(0..3).all(|c| close(a[c], b[c], 1e-4)));
        }
    }
    assert_eq!(differ, 0);
}

/// Fig. 23 with a shadow map instead of ray-traced shadows: a light with
/// parallel rays gets a parallel shadow camera along its rays by default,
/// so the map agrees with the ray-traced shadows away from edges.
#[test]
fn parallel_rays_get_a_parallel_shadow_map() {
    let traced = shoot(surfaces("fig23.rig"));
    let mut doc = surfaces("fig23.rig");
    let shadow = doc
        .shadows
        .iter_mut()
        .find(|s| s.name == "key")
        .expect("fig23's shadow");
    assert!(matches!(
        shadow.method,
        lightrig::ShadowMethod::Raytraced { .. }
    ));
    shadow.method = lightrig::ShadowMethod::Map {
        resolution: 1024,
        blur: 0.0,
        samples: 1,
        bias: 0.02,
        slope_bias: 1.5,
        file: None,
        save: None,
    };
    let mapped = shoot(doc);
    let (mut differ, mut dark) = (0usize, 0usize);
    for i in traced.pixels() {
        let (a, b) = (traced.key(i), mapped.key(i));
        differ += usize::from(!close(a, b, 0.05));
        dark += usize::from(a == 0.0 && traced.frame.id[i] >= 0.0);
    }
    let n = traced.pixels().len();
    assert!(dark > n / 50, "the figure has shadows ({dark} dark pixels)");
    assert!(
        differ * 100 < n * 3,
        "{differ} of {n} pixels differ (radial map shadows would)"
    );
}
