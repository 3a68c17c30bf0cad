//! The paper's texture and direction figures as tests (Barzel 1997,
//! sections 2.4 and 2.6): Fig. 17 (a cookie cutter), Fig. 18 (a dappled-leaf
//! matte), Fig. 20 (a color slide), Fig. 23 (parallel against radial rays),
//! and the controls section 2.4 lists with them: blur that grows with the
//! projection distance, noise ("dirty" lights), a cheated projection frame,
//! and bad texture input. Then the scenes of the paper's diagram figures:
//! Fig. 4 (the superellipse family), Fig. 8 (the nested pyramids in the
//! fog), Fig. 19 (the two mattes), Fig. 21 (the beam distribution) and
//! Fig. 22 (distance falloff).
//!
//! Every test renders small images (at most 128 × 96, 1–4 samples per
//! pixel; 200 × 150 and 256 × 192 for the fog profile of Fig. 8 and the
//! outlines of Fig. 4). Tests about surfaces turn the fog off (`doc.fog = None`,
//! DECISIONS.md: a light's layer holds its fog too) and read the key's own
//! layer, so the fills never count. Predictions are made independently of
//! the renderer: the projection's (s, t) from the light's frame
//! (`projector::Frame::project`, or by hand from the conventions of
//! DECISIONS.md), and the image's texels read here with the `image` crate.

use glam::{Vec2, Vec3};
use lightrig::{Rays, TextureKind};
use render::{Camera, Scene};
use rig::{self, Document};
use std::path::{Path, PathBuf};

// --- helpers ---------------------------------------------------------------

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples")
}

fn load(name: &str) -> Document {
    rig::load(&examples().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn parse(text: &str) -> Document {
    rig::parse_str(text, None).unwrap_or_else(|e| panic!("{e}"))
}

/// Small image, no fog (the tests compare surfaces).
fn shrink(doc: &mut Document, width: u32, height: u32, spp: u32) {
    doc.render.width = width;
    doc.render.height = height;
    doc.render.spp = spp;
    doc.fog = None;
}

fn render_doc(doc: &Document) -> (Scene, render::Frame) {
    let scene = Scene::from_document(doc).unwrap_or_else(|e| panic!("{e}"));
    let frame =
        render::render(&scene, &render::RenderOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    (scene, frame)
}

fn layer<'a>(frame: &'a render::Frame, name: &str) -> &'a [Vec3] {
    &frame
        .lights
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no layer {name}"))
        .pixels
}

fn light<'a>(scene: &'a Scene, name: &str) -> &'a lightrig::Light {
    scene
        .lights()
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no light {name}"))
}

fn light_desc<'a>(doc: &'a mut Document, name: &str) -> &'a mut lightrig::LightDesc {
    doc.lights
        .iter_mut()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no light {name}"))
}

fn object_index(doc: &Document, name: &str) -> u32 {
    doc.objects
        .iter()
        .position(|o| o.name == name)
        .unwrap_or_else(|| panic!("no object {name}")) as u32
}

/// A 3 × 3 grid of points spread over pixel (x, y), in continuous pixels.
fn pixel_points(x: u32, y: u32) -> impl Iterator<Item = (f32, f32)> {
    const F: [f32; 3] = [0.02, 0.5, 0.98];
    F.into_iter()
        .flat_map(move |fy| F.into_iter().map(move |fx| (x as f32 + fx, y as f32 + fy)))
}

/// The first surface seen through continuous pixel position (px, py): the
/// object's index and the world point.
fn see(scene: &Scene, camera: &Camera, px: f32, py: f32) -> Option<(u32, Vec3)> {
    let ray = camera.ray(px, py);
    let hit = scene
        .geometry()
        .intersect(ray.origin, ray.direction, 0.0, f32::INFINITY)?;
    Some((
        scene.geometry().object_of(hit.triangle),
        ray.origin + ray.direction * hit.t,
    ))
}

/// The points of pixel (x, y) (see [`pixel_points`]), when they all see
/// something (and, with `only`, all that object).
fn pixel_surface(
    scene: &Scene,
    camera: &Camera,
    x: u32,
    y: u32,
    only: Option<u32>,
) -> Option<Vec<Vec3>> {
    let mut points = Vec::with_capacity(9);
    for (px, py) in pixel_points(x, y) {
        let (object, p) = see(scene, camera, px, py)?;
        if only.is_some_and(|o| o != object) {
            return None;
        }
        points.push(p);
    }
    Some(points)
}

/// An 8-bit image decoded to linear RGB (every file here is tagged sRGB),
/// looked up by nearest texel.
struct Texels {
    width: u32,
    height: u32,
    rgb: Vec<[u8; 3]>,
}

impl Texels {
    fn open(name: &str) -> Self {
        let img = image::open(examples().join("textures").join(name))
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .to_rgb8();
        Self {
            width: img.width(),
            height: img.height(),
            rgb: img.pixels().map(|p| p.0).collect(),
        }
    }

    /// The texel at (s, t) (s to the right, t up, row 0 at the top);
    /// `None` outside [0, 1]².
    fn at(&self, st: Vec2) -> Option<[u8; 3]> {
        if !(0.0..1.0).contains(&st.x) || !(0.0..1.0).contains(&st.y) {
            return None;
        }
        let col = ((st.x * self.width as f32) as u32).min(self.width - 1);
        let row = (((1.0 - st.y) * self.height as f32) as u32).min(self.height - 1);
        Some(self.rgb[(row * self.width + col) as usize])
    }

    /// The texel at (s, t) when its 3 × 3 neighbourhood is all that color
    /// (so a bilinear lookup there returns it exactly).
    fn flat_at(&self, st: Vec2) -> Option<[u8; 3]> {
        let centre = self.at(st)?;
        let (ds, dt) = (1.0 / self.width as f32, 1.0 / self.height as f32);
        for j in [-1.0, 0.0, 1.0] {
            for i in [-1.0, 0.0, 1.0] {
                if self.at(st + Vec2::new(i * ds, j * dt)) != Some(centre) {
                    return None;
                }
            }
        }
        Some(centre)
    }

    fn linear(texel: [u8; 3]) -> Vec3 {
        let f = |c: u8| projector::srgb_to_linear(c as f32 / 255.0);
        Vec3::new(f(texel[0]), f(texel[1]), f(texel[2]))
    }

    /// The mean linear luminance of the whole image.
    fn mean_gray(&self) -> f32 {
        self.rgb.iter().map(|&t| Self::linear(t).x).sum::<f32>() / self.rgb.len() as f32
    }
}

// --- Fig. 17: a cookie cutter -----------------------------------------------

/// Fig. 17: floor pixels whose every point projects onto the cut-out's
/// opaque area (or outside it) get no key light at all; floor pixels whose
/// every point projects into its window, inside the key's shape, get the
/// key's full light (what the probe says arrives, times the floor's
/// diffuse response).
#[test]
fn fig17_cookie_cuts_the_key_to_the_window() {
    let mut doc = load("fig17.rig");
    shrink(&mut doc, 64, 48, 2);
    let (scene, frame) = render_doc(&doc);
    let key = layer(&frame, "key");
    let light = light(&scene, "key");
    let camera = Camera::new(scene.camera(), 64, 48).unwrap();
    let floor = object_index(&doc, "floor");
    let matte = Texels::open("cutout.png");
    let floor_albedo = 0.7; // base.rig's floor material, kd = 1

    let (mut opaque, mut opaque_in_shape, mut window) = (0, 0, 0);
    for y in 0..48 {
        for x in 0..64 {
            let Some(points) = pixel_surface(&scene, &camera, x, y, Some(floor)) else {
                continue;
            };
            // The matte's texels where each point projects through the
            // light's frame (the cookie has no frame of its own).
            let texels: Vec<u8> = points
                .iter()
                .map(|&p| {
                    let st = light.frame().project(p).map(|q| q.st);
                    st.and_then(|st| matte.at(st)).map_or(0, |t| t[0])
                })
                .collect();
            let i = (y * 64 + x) as usize;
            if texels.iter().all(|&t| t == 0) {
                opaque += 1;
                assert_eq!(key[i], Vec3::ZERO, "pixel ({x}, {y}) is under the cookie");
                if points.iter().all(|&p| light.probe(p).factors.shape > 0.0) {
                    opaque_in_shape += 1;
                }
            } else if texels.iter().all(|&t| t == 255)
                && points.iter().all(|&p| light.probe(p).factors.shape == 1.0)
            {
                window += 1;
                let c = points[4];
                let probe = light.probe(c);
                assert_eq!(probe.factors.cookies, 1.0);
                let want = probe.color * floor_albedo * probe.to_light.y.max(0.0);
                let got = key[i];
                assert!(
                    (got - want).abs().max_element() <= 0.1 * want.max_element(),
                    "pixel ({x}, {y}) in the window: {got} vs {want}"
                );
            }
        }
    }
    // Both kinds are there, and the darkness inside the shape is the
    // cookie's (the mullions and the corners around the arch).
    assert!(
        opaque >= 20 && window >= 20,
        "opaque {opaque}, window {window}"
    );
    assert!(
        opaque_in_shape >= 8,
        "opaque inside the shape {opaque_in_shape}"
    );
}

/// A top-down test bench for projected textures: an orthographic camera
/// `ortho_height` units high over 48 rows (4.8: 0.1 units a pixel; image x
/// is world +X, row 0 at −Z), a hard square key 2 units above the floor
/// looking straight down (its window on the floor is X, Z in [−1.6, 1.6]),
/// with `texture`. The key's rays are parallel, so every lit point of the
/// default grey (0.8) floor facing it shades to exactly 0.8, while its
/// shape and the texture's projection still widen from the apex.
fn bench(texture: &str, extra_objects: &str, ortho_height: f32) -> String {
    format!(
        r#"
[render]
width = 64
height = 48
spp = 2

[camera]
from = [0, 10, 0]
to = [0, 0, 0]
up = [0, 0, -1]
projection = "orthographic"
ortho_height = {ortho_height}

[[light]]
name = "key"
from = [0, 2, 0]
to = [0, 0, 0]
up = [0, 0, -1]
roundness = 0
width = 0.8
height = 0.8
width_edge = 0
height_edge = 0
rays = "parallel"
textures = ["tex"]

[[texture]]
name = "tex"
{texture}

[[object]]
name = "floor"
primitive = "plane"
size = 20
{extra_objects}
"#
    )
}

fn checker_path() -> String {
    examples()
        .join("textures/checker.png")
        .display()
        .to_string()
        .replace('\\', "/")
}

/// Whether the 8 × 8 checker (white in the cells with an even column plus
/// row, row 0 at the top) is white at (s, t).
fn checker_white(st: Vec2) -> bool {
    let col = (st.x * 8.0).floor() as i32;
    let row = ((1.0 - st.y) * 8.0).floor() as i32;
    (0..8).contains(&col) && (0..8).contains(&row) && (col + row) % 2 == 0
}

/// Predicted lit pixels of the bench: the key's square, times the checker
/// projected from `origin` (the frame's apex, 2 above the floor, looking
/// down with +y toward −Z; s runs toward world +X, t toward −Z, over the
/// same half-size 0.8 at unit distance).
fn predicted_checker(origin: Vec2) -> Vec<bool> {
    let mut lit = Vec::new();
    for py in 0..48 {
        for px in 0..64 {
            let x = -3.2 + 0.1 * (px as f32 + 0.5);
            let z = -2.4 + 0.1 * (py as f32 + 0.5);
            let in_shape = x.abs() < 1.6 && z.abs() < 1.6;
            let st = Vec2::new((x - origin.x + 1.6) / 3.2, (-(z - origin.y) + 1.6) / 3.2);
            lit.push(in_shape && checker_white(st));
        }
    }
    lit
}

/// Panics with both masks drawn (`#` lit, `.` dark, `X` lit but predicted
/// dark, `o` dark but predicted lit) when they differ.
fn assert_masks_equal(got: &[bool], want: &[bool]) {
    if got != want {
        let mut picture = String::new();
        for y in 0..48 {
            for x in 0..64 {
                picture.push(match (got[y * 64 + x], want[y * 64 + x]) {
                    (true, true) => '#',
                    (false, false) => '.',
                    (true, false) => 'X',
                    (false, true) => 'o',
                });
            }
            picture.push('\n');
        }
        panic!("lit pixels differ from the prediction:\n{picture}");
    }
}

fn lit_mask(key: &[Vec3]) -> Vec<bool> {
    // A lit pixel is 0.8 (the default grey, facing the light, no falloff).
    key.iter().map(|c| c.x > 0.4).collect()
}

fn mask_edges_in_row(mask: &[bool], row: usize) -> Vec<usize> {
    (1..64)
        .filter(|&x| mask[row * 64 + x] != mask[row * 64 + x - 1])
        .collect()
}

/// Issue 6: a checker cookie's edges fall at the pixels the frame predicts
/// (cells of 0.4 units, 4 pixels), and a cheated texture frame (its own
/// `from`/`to`, moved by (0.2, 0.3)) moves them by 2 columns and 3 rows,
/// while the light's square stays where it was.
#[test]
fn checker_cookie_edges_land_where_the_frame_says_and_a_cheated_frame_moves_them() {
    let cookie = format!("kind = \"cookie\"\nfile = \"{}\"", checker_path());
    let (_, frame) = render_doc(&parse(&bench(&cookie, "", 4.8)));
    let lit = lit_mask(layer(&frame, "key"));
    assert_masks_equal(&lit, &predicted_checker(Vec2::ZERO));
    // Row 24 (z = 0.05) crosses checker row 4, whose first cell is white
    // and last dark: the square's left side at column 16, then a cell edge
    // every 4 columns up to 44.
    let edges: Vec<usize> = (16..=44).step_by(4).collect();
    assert_eq!(mask_edges_in_row(&lit, 24), edges);

    let cheated = format!(
        "{cookie}\nfrom = [0.2, 2, 0.3]\nto = [0.2, 0, 0.3]\nup = [0, 0, -1]\nwidth = 0.8\nheight = 0.8"
    );
    let (_, frame) = render_doc(&parse(&bench(&cheated, "", 4.8)));
    let moved = lit_mask(layer(&frame, "key"));
    assert_masks_equal(&moved, &predicted_checker(Vec2::new(0.2, 0.3)));
    // Row 24 now crosses checker row 3: black left of the cookie (columns
    // 16, 17), its first cell dark (18..22), then a cell edge every 4
    // columns, moved 2 columns right, and the square's right side at 48,
    // which did not move.
    let mut edges: Vec<usize> = (22..=46).step_by(4).collect();
    edges.push(48);
    assert_eq!(mask_edges_in_row(&moved, 24), edges);
    let changed = lit.iter().zip(&moved).filter(|(a, b)| a != b).count();
    assert!(changed > 300, "only {changed} pixels changed");
}

// --- Fig. 18: a dappled-leaf matte -------------------------------------------

/// Fig. 18: the leaves darken the key's pool by as much as the matte says:
/// over the pixels the key reaches, the mean ratio of the key with the
/// cookie to the key without it is the matte's mean there (read from
/// leaves.png at each point's projection, with the texture's scale and
/// repeat), and so is the fraction of pixels the dapple darkens by more
/// than half.
#[test]
fn fig18_dapple_darkens_the_pool_as_the_matte_says() {
    let mut doc = load("fig18.rig");
    shrink(&mut doc, 64, 48, 2);
    let tex = doc.textures.iter().find(|t| t.name == "leaves").unwrap();
    let (scale, offset) = (tex.scale, tex.offset);
    assert!(matches!(tex.kind, TextureKind::Cookie { .. }));
    let (scene, with) = render_doc(&doc);
    let mut plain = doc.clone();
    light_desc(&mut plain, "key").textures.clear();
    let (_, without) = render_doc(&plain);
    let (with, without) = (layer(&with, "key"), layer(&without, "key"));
    let light = light(&scene, "key");
    let camera = Camera::new(scene.camera(), 64, 48).unwrap();
    let matte = Texels::open("leaves.png");

    let peak = without.iter().map(|c| c.x).fold(0.0, f32::max);
    let (mut n, mut ratio_sum, mut matte_sum, mut dark, mut matte_dark) = (0, 0.0, 0.0, 0, 0);
    for y in 0..48 {
        for x in 0..64 {
            let i = (y * 64 + x) as usize;
            if without[i].x < 0.2 * peak {
                continue;
            }
            let Some(points) = pixel_surface(&scene, &camera, x, y, None) else {
                continue;
            };
            let m = points
                .iter()
                .map(|&p| {
                    let st = light.frame().project(p).unwrap().st * scale + offset;
                    let uv = Vec2::new(st.x.rem_euclid(1.0), st.y.rem_euclid(1.0));
                    Texels::linear(matte.at(uv).unwrap()).x
                })
                .sum::<f32>()
                / points.len() as f32;
            let r = with[i].x / without[i].x;
            n += 1;
            ratio_sum += r;
            matte_sum += m;
            dark += usize::from(r < 0.5);
            matte_dark += usize::from(m < 0.5);
        }
    }
    assert!(n > 400, "the pool covers {n} pixels");
    let (ratio, want) = (ratio_sum / n as f32, matte_sum / n as f32);
    assert!(
        (ratio - want).abs() < 0.03,
        "mean ratio {ratio}, matte {want}"
    );
    let (dark, matte_dark) = (dark as f32 / n as f32, matte_dark as f32 / n as f32);
    assert!(
        (dark - matte_dark).abs() < 0.06,
        "dark {dark}, matte {matte_dark}"
    );
    // A dapple, not a blackout or nothing; near the image's own mean.
    assert!((0.1..0.6).contains(&dark), "dark fraction {dark}");
    assert!((ratio - matte.mean_gray()).abs() < 0.12, "ratio {ratio}");
}

// --- Fig. 20: a color slide ---------------------------------------------------

/// Fig. 20: the slide filters the key with the card's colors: at every
/// pixel whose points all project into one flat patch of testcard.png (and
/// inside the key's shape), the key's layer divided by the key without the
/// slide is that patch's linear color. At least five different colors are
/// seen (the bars, the disk, the ramps).
#[test]
fn fig20_slide_tints_the_pool_with_the_cards_colors() {
    let mut doc = load("fig20.rig");
    shrink(&mut doc, 64, 48, 2);
    let (scene, with) = render_doc(&doc);
    let mut plain = doc.clone();
    light_desc(&mut plain, "key").textures.clear();
    let (_, without) = render_doc(&plain);
    let (with, without) = (layer(&with, "key"), layer(&without, "key"));
    let light = light(&scene, "key");
    let camera = Camera::new(scene.camera(), 64, 48).unwrap();
    let card = Texels::open("testcard.png");

    let mut colors: Vec<[u8; 3]> = Vec::new();
    let mut checked = 0;
    for y in 0..48 {
        for x in 0..64 {
            let Some(points) = pixel_surface(&scene, &camera, x, y, None) else {
                continue;
            };
            if !points.iter().all(|&p| light.probe(p).factors.shape == 1.0) {
                continue;
            }
            let texels: Vec<Option<[u8; 3]>> = points
                .iter()
                .map(|&p| light.frame().project(p).and_then(|q| card.flat_at(q.st)))
                .collect();
            let Some(first) = texels[0] else { continue };
            if texels.iter().any(|&t| t != Some(first)) {
                continue; // an edge between patches
            }
            let i = (y * 64 + x) as usize;
            let want = Texels::linear(first);
            for c in 0..3 {
                if without[i][c] > 0.01 {
                    let got = with[i][c] / without[i][c];
                    assert!(
                        (got - want[c]).abs() < 0.03,
                        "pixel ({x}, {y}) channel {c}: {got} vs {want}"
                    );
                }
            }
            checked += 1;
            if !colors.contains(&first) {
                colors.push(first);
            }
        }
    }
    assert!(checked > 100, "only {checked} flat pixels");
    assert!(colors.len() >= 5, "colors seen: {colors:?}");
}

// --- Fig. 23: parallel and radial rays ----------------------------------------

/// Fig. 23's scene without the torus, seen from straight above, with the
/// key's rays set to `rays`: the direction of the cylinder's and of the
/// cube's shadow on the floor, in that order (degrees, atan2 of z over x),
/// from the object's base centre to the centroid of its shadow. Shadow
/// pixels are floor pixels where the key with its shadow gives less than
/// half of the key without it; each of the two largest connected regions
/// belongs to the object whose base is nearest its centroid.
fn shadow_directions(rays: Rays) -> [f32; 2] {
    let mut doc = load("fig23.rig");
    shrink(&mut doc, 128, 96, 1);
    // Seen from above; the torus would throw a third shadow among them.
    doc.objects.retain(|o| o.name != "torus");
    doc.camera = rig::CameraDesc {
        from: Vec3::new(-1.0, 10.0, -0.3),
        to: Vec3::new(-1.0, 0.0, -0.3),
        up: Vec3::new(0.0, 0.0, -1.0),
        projection: rig::CameraProjection::Orthographic { height: 5.0 },
    };
    light_desc(&mut doc, "key").params.rays = rays;
    let (scene, shadowed) = render_doc(&doc);
    let mut open = doc.clone();
    light_desc(&mut open, "key").shadows.clear();
    let (_, unshadowed) = render_doc(&open);
    let floor = object_index(&doc, "floor") as f32;
    let (a, b) = (layer(&shadowed, "key"), layer(&unshadowed, "key"));
    let peak = b.iter().map(|c| c.x).fold(0.0, f32::max);
    let camera = Camera::new(scene.camera(), 128, 96).unwrap();
    let world = |i: usize| {
        let ray = camera.ray((i % 128) as f32 + 0.5, (i / 128) as f32 + 0.5);
        let p = ray.origin + ray.direction * (ray.origin.y / -ray.direction.y);
        Vec2::new(p.x, p.z)
    };
    let shadow: Vec<bool> = (0..a.len())
        .map(|i| shadowed.id[i] == floor && b[i].x > 0.2 * peak && a[i].x < 0.5 * b[i].x)
        .collect();
    // 4-connected regions of shadow.
    let mut label = vec![usize::MAX; shadow.len()];
    let mut regions: Vec<Vec<usize>> = Vec::new();
    for start in 0..shadow.len() {
        if !shadow[start] || label[start] != usize::MAX {
            continue;
        }
        let mut stack = vec![start];
        let mut region = Vec::new();
        label[start] = regions.len();
        while let Some(i) = stack.pop() {
            region.push(i);
            let (x, y) = (i % 128, i / 128);
            let mut next = Vec::new();
            if x > 0 {
                next.push(i - 1);
            }
            if x < 127 {
                next.push(i + 1);
            }
            if y > 0 {
                next.push(i - 128);
            }
            if y < 95 {
                next.push(i + 128);
            }
            for j in next {
                if shadow[j] && label[j] == usize::MAX {
                    label[j] = regions.len();
                    stack.push(j);
                }
            }
        }
        regions.push(region);
    }
    regions.sort_by_key(|r| std::cmp::Reverse(r.len()));
    assert!(regions.len() >= 2, "{} shadow regions", regions.len());
    let bases = [Vec2::new(-1.3, -0.5), Vec2::new(1.1, 0.1)]; // cylinder, cube
    let mut out = [f32::NAN; 2];
    for region in &regions[..2] {
        assert!(region.len() > 40, "a shadow of {} pixels", region.len());
        let c = region.iter().map(|&i| world(i)).sum::<Vec2>() / region.len() as f32;
        let k = if c.distance(bases[0]) < c.distance(bases[1]) {
            0
        } else {
            1
        };
        let d = c - bases[k];
        out[k] = d.y.atan2(d.x).to_degrees();
    }
    assert!(
        out.iter().all(|a| a.is_finite()),
        "both objects' shadows: {out:?}"
    );
    out
}

/// The angle from `a` to `b` in degrees, in (−180, 180].
fn angle_between(a: f32, b: f32) -> f32 {
    (b - a + 540.0).rem_euclid(360.0) - 180.0
}

/// Fig. 23 (and issue 8): with parallel rays the cylinder's and the cube's
/// shadows on the floor point the same way, along the light's axis seen
/// from above; with radial rays (the same light otherwise) they fan out
/// from the point below the apex, each along the line from there through
/// its object.
#[test]
fn fig23_parallel_rays_cast_parallel_shadows_radial_rays_do_not() {
    let doc = load("fig23.rig");
    let key = doc.lights.iter().find(|l| l.name == "key").unwrap();
    assert_eq!(key.params.rays, Rays::Parallel);
    let lightrig::Placement::LookAt { from, to, .. } = key.params.placement else {
        panic!("fig23's key is placed with from/to");
    };
    let axis = to - from;
    let along_axis = axis.z.atan2(axis.x).to_degrees();

    let parallel = shadow_directions(Rays::Parallel);
    assert!(
        angle_between(parallel[0], parallel[1]).abs() < 2.5,
        "parallel rays: shadows at {parallel:?}"
    );
    for a in parallel {
        assert!(
            angle_between(a, along_axis).abs() < 3.0,
            "{a} vs axis {along_axis}"
        );
    }

    let radial = shadow_directions(Rays::Radial);
    let spread = angle_between(radial[0], radial[1]).abs();
    assert!(spread > 6.0, "radial rays: shadows at {radial:?}");
    let below = Vec2::new(from.x, from.z);
    for (a, base) in radial
        .iter()
        .zip([Vec2::new(-1.3, -0.5), Vec2::new(1.1, 0.1)])
    {
        let d = base - below;
        let want = d.y.atan2(d.x).to_degrees();
        assert!(angle_between(*a, want).abs() < 3.0, "radial {a} vs {want}");
    }
}

// --- Blur that grows with distance --------------------------------------------

/// Section 2.4, "an unfocused projection": a checker cookie blurred from
/// 0 at depth 1 to 0.08 at depth 2 (`near_blur`, `far_blur`) stays crisp on
/// a shelf 1 below the light and goes soft on the floor 2 below; the same
/// cookie without blur is crisp on both.
#[test]
fn blur_grows_with_projection_distance() {
    // 0.05 units a pixel. The shelf covers x < 0 at height 1 (left half of
    // the image), the floor shows on the right half.
    let shelf = r#"
[[object]]
name = "shelf"
primitive = "plane"
size = 1
scale = [1.6, 1, 3.2]
translate = [-0.8, 1, 0]
"#;
    // The sharpest step between neighbouring pixels (in units of full
    // light) over the lit part of each surface away from the square's
    // sides: the shelf's columns 16..32 (x in [-0.8, 0]) and rows 8..40,
    // the floor's columns 32..64 and every row. A crisp checker steps by
    // nearly 1 across a cell edge; a blurred one ramps over several pixels.
    let steepest = |blur: &str| {
        let cookie = format!(
            "kind = \"cookie\"\nfile = \"{}\"\nnear_depth = 1\nnear_blur = 0\nfar_depth = 2\n{blur}",
            checker_path()
        );
        let (_, frame) = render_doc(&parse(&bench(&cookie, shelf, 2.4)));
        let key = layer(&frame, "key");
        let v = |x: usize, y: usize| key[y * 64 + x].x / 0.8;
        let step = |cols: std::ops::Range<usize>, rows: std::ops::Range<usize>| {
            let mut max = 0.0f32;
            for y in rows.start..rows.end - 1 {
                for x in cols.start..cols.end - 1 {
                    max = max
                        .max((v(x + 1, y) - v(x, y)).abs())
                        .max((v(x, y + 1) - v(x, y)).abs());
                }
            }
            max
        };
        (step(17..31, 9..39), step(33..63, 1..47))
    };
    let (near, far) = steepest("far_blur = 0.08");
    assert!(near > 0.7, "near: steepest step {near}");
    assert!(far < 0.35, "far: steepest step {far}");
    let (near, far) = steepest("far_blur = 0");
    assert!(near > 0.7 && far > 0.7, "unblurred: {near}, {far}");
}

// --- Noise: dirty lights ------------------------------------------------------

/// Section 2.4, "dirty" lights: noise varies the key across its pool (its
/// values spread, some well below the clean light); with amplitude 0 the
/// key's layer is exactly that of the light without the noise.
#[test]
fn noise_dirties_the_light_and_zero_amplitude_is_exact() {
    let noise =
        |amplitude: f32| format!("kind = \"noise\"\namplitude = {amplitude}\nfrequency = 4");
    let inside = |key: &[Vec3]| -> Vec<f32> {
        // The square's interior: columns 17..47, rows 9..39.
        (9..39)
            .flat_map(|y| (17..47).map(move |x| (y, x)))
            .map(|(y, x)| key[y * 64 + x].x / 0.8)
            .collect()
    };
    let (_, frame) = render_doc(&parse(&bench(&noise(0.6), "", 4.8)));
    let values = inside(layer(&frame, "key"));
    let mean = values.iter().sum::<f32>() / values.len() as f32;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / values.len() as f32;
    let min = values.iter().copied().fold(f32::INFINITY, f32::min);
    assert!(var.sqrt() > 0.05, "noise std {}", var.sqrt());
    assert!(min < 0.8, "darkest {min}");

    let (_, frame) = render_doc(&parse(&bench(&noise(0.0), "", 4.8)));
    let mut clean = parse(&bench(&noise(0.0), "", 4.8));
    light_desc(&mut clean, "key").textures.clear();
    let (_, plain) = render_doc(&clean);
    assert_eq!(layer(&frame, "key"), layer(&plain, "key"));
    assert!(layer(&plain, "key").iter().any(|c| c.x > 0.7));
}

// --- Bad texture input --------------------------------------------------------

fn build_error(doc: &Document) -> String {
    match Scene::from_document(doc) {
        Ok(_) => panic!("the scene was built"),
        Err(e) => e.to_string(),
    }
}

/// A missing image file, a corrupt one, and a cookie channel the file does
/// not have are errors (not panics) whose message names the `.rig` file,
/// the light, the texture and the image file (and the channel).
#[test]
fn bad_texture_files_are_errors_naming_file_and_key() {
    let base = load("fig18.rig");
    let set_file = |doc: &mut Document, path: PathBuf| {
        let tex = doc
            .textures
            .iter_mut()
            .find(|t| t.name == "leaves")
            .unwrap();
        let TextureKind::Cookie { file, .. } = &mut tex.kind else {
            panic!("leaves is a cookie");
        };
        *file = path;
    };

    let mut missing = base.clone();
    set_file(&mut missing, examples().join("textures/no-such-leaves.png"));
    let message = build_error(&missing);
    for part in ["fig18.rig", "key", "leaves", "no-such-leaves.png"] {
        assert!(message.contains(part), "{part:?} not in {message:?}");
    }

    let corrupt_path = std::env::temp_dir().join(format!(
        "lightrig-figures-textures-{}-corrupt.png",
        std::process::id()
    ));
    std::fs::write(&corrupt_path, b"not a png at all").unwrap();
    let mut corrupt = base.clone();
    set_file(&mut corrupt, corrupt_path.clone());
    let message = build_error(&corrupt);
    std::fs::remove_file(&corrupt_path).ok();
    for part in ["fig18.rig", "key", "leaves", "corrupt.png"] {
        assert!(message.contains(part), "{part:?} not in {message:?}");
    }

    // leaves.png is a grey image: it has no alpha.
    let mut no_alpha = base.clone();
    let tex = no_alpha
        .textures
        .iter_mut()
        .find(|t| t.name == "leaves")
        .unwrap();
    let TextureKind::Cookie { channel, .. } = &mut tex.kind else {
        panic!("leaves is a cookie");
    };
    *channel = lightrig::Channel::A;
    let message = build_error(&no_alpha);
    for part in ["fig18.rig", "key", "leaves", "leaves.png", "channel", "A"] {
        assert!(message.contains(part), "{part:?} not in {message:?}");
    }
}

// --- The diagram figures as scenes: Figs. 4, 8, 19, 21, 22 ---------------------

/// A `from`/`to`/`up` light's frame by hand (DECISIONS.md: +z toward `to`,
/// +y `up` made orthogonal to it, x = y × z, the light's left).
struct Axes {
    from: Vec3,
    x: Vec3,
    y: Vec3,
    z: Vec3,
}

impl Axes {
    fn of(desc: &lightrig::LightDesc) -> Self {
        let lightrig::Placement::LookAt { from, to, up } = desc.params.placement else {
            panic!("{} is placed with from/to", desc.name);
        };
        let z = (to - from).normalize();
        let y = (up - z * up.dot(z)).normalize();
        Self {
            from,
            x: y.cross(z),
            y,
            z,
        }
    }

    /// World point `p` in light space.
    fn local(&self, p: Vec3) -> Vec3 {
        let d = p - self.from;
        Vec3::new(d.dot(self.x), d.dot(self.y), d.dot(self.z))
    }
}

fn light_named<'a>(doc: &'a Document, name: &str) -> &'a lightrig::LightDesc {
    doc.lights
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no light {name}"))
}

/// The superellipse of appendix A with radii `a`, `b` and roundness `d`,
/// as a radius: 1 on the curve, below 1 inside, `max(|x|/a, |y|/b)` for
/// the rectangle (d = 0).
fn superellipse_radius(x: f32, y: f32, a: f32, b: f32, d: f32) -> f32 {
    let (x, y) = ((x / a).abs(), (y / b).abs());
    if d == 0.0 {
        x.max(y)
    } else {
        (x.powf(2.0 / d) + y.powf(2.0 / d)).powf(d / 2.0)
    }
}

// --- Fig. 4: the superellipse family ---------------------------------------------

/// Fig. 4: the three pools on the back wall are the superellipses of
/// appendix A for `roundness` 1, 0.5 and 0, computed here from each light's
/// frame and `width`/`height` alone. Wall pixels whose every point lies
/// inside a light's curve (on the plane z = 1 of its light space) get its
/// full light (intensity × the wall's albedo × the cosine, no falloff);
/// pixels wholly outside get none. For every pair of the family, some of
/// those pixels lie on opposite sides of the two curves, so a light drawn
/// with another roundness fails.
#[test]
fn fig04_pools_are_the_superellipse_family() {
    const W: u32 = 256;
    const H: u32 = 192;
    let mut doc = load("fig04.rig");
    shrink(&mut doc, W, H, 1);
    let (scene, frame) = render_doc(&doc);
    let camera = Camera::new(scene.camera(), W, H).unwrap();
    let wall = object_index(&doc, "wall");
    let (wall_albedo, wall_normal) = (0.6, Vec3::Z); // base.rig, kd = 1
    let family = [("ellipse", 1.0), ("rounded", 0.5), ("rectangle", 0.0)];
    for (k, &(name, d)) in family.iter().enumerate() {
        let desc = light_named(&doc, name);
        let shape = desc.params.shape.expect("a shaped light");
        assert_eq!(shape.roundness, d, "{name}");
        assert_eq!(shape.edges, lightrig::SideEdges::symmetric(0.0, 0.0));
        assert_eq!((shape.shear, shape.lamp_width), (Vec2::ZERO, 0.0));
        assert_eq!(desc.params.falloff, 0.0);
        let axes = Axes::of(desc);
        let key = layer(&frame, name);
        let (mut inside, mut outside, mut differ) = (0, 0, [0; 3]);
        for y in 0..H {
            for x in 0..W {
                let Some(points) = pixel_surface(&scene, &camera, x, y, Some(wall)) else {
                    continue;
                };
                // Inside (Some(true)) or outside (Some(false)) the curve of
                // roundness r at every point, or straddling it (None).
                let class = |r: f32| {
                    let radii: Vec<f32> = points
                        .iter()
                        .map(|&p| {
                            let q = axes.local(p);
                            assert!(q.z > 0.0);
                            superellipse_radius(q.x / q.z, q.y / q.z, shape.width, shape.height, r)
                        })
                        .collect();
                    if radii.iter().all(|&f| f < 0.98) {
                        Some(true)
                    } else if radii.iter().all(|&f| f > 1.02) {
                        Some(false)
                    } else {
                        None
                    }
                };
                let i = (y * W + x) as usize;
                let mine = class(d);
                match mine {
                    Some(true) => {
                        inside += 1;
                        let want = points
                            .iter()
                            .map(|&p| wall_normal.dot((axes.from - p).normalize()))
                            .sum::<f32>()
                            * desc.params.intensity
                            * wall_albedo
                            / points.len() as f32;
                        let got = key[i].x;
                        assert!(
                            (got - want).abs() <= 0.03 * want,
                            "{name}: pixel ({x}, {y}) inside: {got} vs {want}"
                        );
                    }
                    Some(false) => {
                        outside += 1;
                        assert_eq!(key[i], Vec3::ZERO, "{name}: pixel ({x}, {y}) outside");
                    }
                    None => continue,
                }
                for (j, &(_, other)) in family.iter().enumerate() {
                    let theirs = class(other);
                    differ[j] += usize::from(theirs.is_some() && theirs != mine);
                }
            }
        }
        assert!(
            inside > 1000 && outside > 20000,
            "{name}: inside {inside}, outside {outside}"
        );
        for (j, &(other, _)) in family.iter().enumerate() {
            if j != k {
                assert!(
                    differ[j] >= 20,
                    "{name} vs {other}: only {} pixels tell them apart",
                    differ[j]
                );
            }
        }
    }
}

// --- Fig. 8: the nested pyramids in the fog ------------------------------------

/// Fig. 8: seen along the key's x axis by the scene's orthographic camera,
/// each pixel's ray crosses the beam at one height y and depth z of light
/// space, so its fog is the light integrated across the beam at v = y/z on
/// the plane z = 1. At three depths, the fog across the beam is flat (within
/// 15 %) over the core, |v| <= 0.6 `height`; strictly between none and 0.9
/// of the core, and falling outward, in the soft zone between the inner
/// pyramid (`height`) and the outer one (`height` + `top_edge` /
/// `bottom_edge`) on each side; and zero outside the outer pyramid.
#[test]
fn fig08_fog_has_a_flat_core_and_a_graded_edge_between_the_pyramids() {
    let (w, h) = (200, 150);
    let mut doc = load("fig08.rig");
    doc.render.width = w;
    doc.render.height = h;
    doc.render.spp = 2;
    let desc = light_named(&doc, "key").clone();
    let shape = desc.params.shape.expect("a shaped key");
    let axes = Axes::of(&desc);
    let rig::CameraProjection::Orthographic { height } = doc.camera.projection else {
        panic!("Fig. 8's camera is orthographic");
    };
    let pixel = height / h as f32;
    let (scene, frame) = render_doc(&doc);
    assert_eq!(frame.fog.len(), (w * h) as usize, "the scene has fog");
    let camera = Camera::new(scene.camera(), w, h).unwrap();
    assert!(
        camera.forward().dot(axes.x) < -0.9999,
        "the camera looks along the key's -x"
    );
    let b = shape.height;
    let (top, bottom) = (shape.edges.top, shape.edges.bottom);
    let half_width = shape.width + shape.edges.left.max(shape.edges.right);
    for z0 in [2.5f32, 3.25, 4.0] {
        // (v, fog) of the pixels whose centre ray runs at depth z0 and
        // crosses the whole beam before it hits anything.
        let mut profile: Vec<(f32, f32)> = Vec::new();
        for py in 0..h {
            for px in 0..w {
                let ray = camera.ray(px as f32 + 0.5, py as f32 + 0.5);
                let o = axes.local(ray.origin);
                if (o.z - z0).abs() > 0.5 * pixel {
                    continue;
                }
                assert!(
                    o.x > half_width * o.z + 0.5,
                    "the camera is beside the beam"
                );
                let blocked = pixel_points(px, py).any(|(sx, sy)| {
                    let ray = camera.ray(sx, sy);
                    scene
                        .geometry()
                        .intersect(ray.origin, ray.direction, 0.0, f32::INFINITY)
                        .is_some_and(|hit| {
                            let q = axes.local(ray.origin + ray.direction * hit.t);
                            q.x > -(half_width * q.z + pixel)
                        })
                });
                if blocked {
                    continue; // the fog ends inside the beam
                }
                profile.push((o.y / o.z, frame.fog[(py * w + px) as usize].x));
            }
        }
        profile.sort_by(|p, q| p.0.total_cmp(&q.0));
        // A pixel's samples reach 0.71 pixels from its centre.
        let dv = 0.75 * pixel / z0;
        let core: Vec<f32> = profile
            .iter()
            .filter(|(v, _)| v.abs() <= 0.6 * b)
            .map(|p| p.1)
            .collect();
        let (lo, hi) = core
            .iter()
            .fold((f32::INFINITY, 0.0f32), |(l, h), &f| (l.min(f), h.max(f)));
        let mean = core.iter().sum::<f32>() / core.len().max(1) as f32;
        assert!(
            core.len() >= 15 && lo > 0.0 && hi <= 1.15 * lo,
            "depth {z0}: core of {} pixels from {lo} to {hi}",
            core.len()
        );
        for (side, edge) in [(1.0f32, top), (-1.0, bottom)] {
            // Outward from the inner pyramid.
            let mut zone: Vec<(f32, f32)> = profile
                .iter()
                .map(|&(v, f)| (v * side, f))
                .filter(|&(v, _)| v > b + dv && v < b + edge - dv)
                .collect();
            zone.sort_by(|p, q| p.0.total_cmp(&q.0));
            assert!(zone.len() >= 3, "depth {z0}, side {side}: {zone:?}");
            for &(v, f) in &zone {
                assert!(
                    f > 0.0 && f < 0.95 * mean,
                    "depth {z0}: fog {f} at v = {v} in the soft zone (core {mean})"
                );
            }
            for pair in zone.windows(2) {
                assert!(
                    pair[1].1 <= pair[0].1 + 0.02 * mean,
                    "depth {z0}, side {side}: the edge rises: {pair:?}"
                );
            }
            // Graded across the zone, from near the core's to near none.
            let (first, last) = (zone[0].1, zone[zone.len() - 1].1);
            assert!(
                first > 0.4 * mean && last < 0.2 * mean,
                "depth {z0}, side {side}: the zone runs from {first} to {last} (core {mean})"
            );
            let beyond = profile
                .iter()
                .filter(|&&(v, _)| v * side > b + edge + dv)
                .inspect(|&&(v, f)| {
                    assert!(
                        f <= 1e-6 * mean,
                        "depth {z0}: fog {f} at v = {v}, outside the outer pyramid"
                    );
                })
                .count();
            assert!(
                beyond >= 3,
                "depth {z0}, side {side}: {beyond} pixels outside"
            );
        }
    }
}

// --- Fig. 19: the two mattes ---------------------------------------------------

/// Fig. 19: each projector's square on the back wall shows its matte. The
/// projection is unmirrored as the camera sees it (s grows to the camera's
/// right, t upward, the light's axis at the image's centre). Over the wall
/// pixels inside a light's square, its layer over the same light without
/// the cookie is 1 where every point projects onto white texels of the
/// image, 0 where every point projects onto black; its mean is the matte's
/// mean at those points and the image's own mean (the square sees the
/// image evenly), and so is the fraction of pixels lit above half.
#[test]
fn fig19_the_wall_shows_the_window_and_the_dapple() {
    let mut doc = load("fig19.rig");
    shrink(&mut doc, 128, 96, 2);
    let (scene, with) = render_doc(&doc);
    let mut plain = doc.clone();
    for l in &mut plain.lights {
        l.textures.clear();
    }
    let (_, without) = render_doc(&plain);
    let camera = Camera::new(scene.camera(), 128, 96).unwrap();
    let wall = object_index(&doc, "wall");
    for (name, file) in [("cutout", "cutout.png"), ("leaves", "leaves.png")] {
        assert_eq!(light_named(&doc, name).textures, [name]);
        let light = light(&scene, name);
        let matte = Texels::open(file);
        let (a, b) = (layer(&with, name), layer(&without, name));
        let st = |p: Vec3| light.frame().project(p).map(|q| q.st);
        let lightrig::Placement::LookAt { to, .. } = light_named(&doc, name).params.placement
        else {
            panic!("{name} is placed with from/to");
        };
        let centre = st(to).unwrap();
        assert!((centre - Vec2::splat(0.5)).abs().max_element() < 1e-4);
        assert!(st(to + Vec3::X * 0.1).unwrap().x > centre.x + 0.01);
        assert!(st(to + Vec3::Y * 0.1).unwrap().y > centre.y + 0.01);

        let (mut n, mut ratio_sum, mut matte_sum, mut lit, mut matte_lit) = (0, 0.0, 0.0, 0, 0);
        let (mut clear, mut opaque) = (0, 0);
        for y in 0..96 {
            for x in 0..128 {
                let Some(points) = pixel_surface(&scene, &camera, x, y, Some(wall)) else {
                    continue;
                };
                let Some(uv) = points
                    .iter()
                    .map(|&p| st(p).filter(|q| q.min_element() > 0.0 && q.max_element() < 1.0))
                    .collect::<Option<Vec<Vec2>>>()
                else {
                    continue; // not all inside the square
                };
                let i = (y * 128 + x) as usize;
                assert!(
                    b[i].x > 0.3,
                    "{name}: pixel ({x}, {y}) in the square is lit"
                );
                let texels: Vec<[u8; 3]> = uv.iter().map(|&q| matte.at(q).unwrap()).collect();
                let m =
                    texels.iter().map(|&t| Texels::linear(t).x).sum::<f32>() / texels.len() as f32;
                let r = a[i].x / b[i].x;
                // Flat white or flat black around every point (so the
                // filtered lookup returns it exactly).
                let flat: Vec<Option<[u8; 3]>> = uv.iter().map(|&q| matte.flat_at(q)).collect();
                if flat.iter().all(|t| t.is_some_and(|t| t[0] == 255)) {
                    clear += 1;
                    assert!((r - 1.0).abs() < 0.02, "{name}: ({x}, {y}) clear: {r}");
                } else if flat.iter().all(|t| t.is_some_and(|t| t[0] == 0)) {
                    opaque += 1;
                    assert_eq!(a[i], Vec3::ZERO, "{name}: ({x}, {y}) under the matte");
                }
                n += 1;
                ratio_sum += r;
                matte_sum += m;
                lit += usize::from(r > 0.5);
                matte_lit += usize::from(m > 0.5);
            }
        }
        // The window's frame and mullions are solid black; the leaves are
        // soft, dark at their middles.
        let solid = if name == "cutout" { 100 } else { 0 };
        assert!(
            n > 800 && clear > 300 && opaque >= solid && n - lit > 100,
            "{name}: {n} pixels, {clear} clear, {opaque} opaque, {lit} lit"
        );
        let (ratio, want) = (ratio_sum / n as f32, matte_sum / n as f32);
        assert!(
            (ratio - want).abs() < 0.03,
            "{name}: mean {ratio}, matte {want}"
        );
        // (The pixels on the square's rim, left out, see the cutout's black
        // frame.)
        assert!(
            (ratio - matte.mean_gray()).abs() < 0.08,
            "{name}: mean {ratio}, image {}",
            matte.mean_gray()
        );
        let (lit, matte_lit) = (lit as f32 / n as f32, matte_lit as f32 / n as f32);
        assert!(
            (lit - matte_lit).abs() < 0.05,
            "{name}: lit {lit}, matte {matte_lit}"
        );
    }
}

// --- Fig. 21: the beam distribution ---------------------------------------------

/// Fig. 21: the key straight down has `beam_distribution` n = 4 and hard
/// edges at its half-angle theta_edge. Over the floor pixels inside its
/// cone, its layer over the same key without the beam distribution is
/// cos(pi/2 · theta/theta_edge)^n at the pixel's points (theta from the
/// axis, by hand; weighted by the floor's cosine), down to nearly 0 near
/// the rim while the plain key is still bright there; and along the image
/// row through the pool's centre the key falls steadily outward.
#[test]
fn fig21_the_pool_falls_off_as_the_normalized_cosine() {
    let mut doc = load("fig21.rig");
    shrink(&mut doc, 96, 72, 4);
    let desc = light_named(&doc, "key").clone();
    let n = desc.params.beam_distribution;
    assert_eq!((n, desc.params.falloff), (4.0, 0.0));
    let shape = desc.params.shape.expect("a shaped key");
    assert_eq!(shape.edges, lightrig::SideEdges::symmetric(0.0, 0.0));
    assert_eq!((shape.roundness, shape.width), (1.0, shape.height));
    let theta_edge = shape.width.atan();
    let axes = Axes::of(&desc);
    let (scene, with) = render_doc(&doc);
    let mut flat = doc.clone();
    light_desc(&mut flat, "key").params.beam_distribution = 0.0;
    let (_, without) = render_doc(&flat);
    let (a, b) = (layer(&with, "key"), layer(&without, "key"));
    let camera = Camera::new(scene.camera(), 96, 72).unwrap();
    let floor = object_index(&doc, "floor");
    let theta = |p: Vec3| {
        let q = axes.local(p);
        q.x.hypot(q.y).atan2(q.z) / theta_edge
    };
    let peak = b.iter().map(|c| c.x).fold(0.0, f32::max);

    let (mut checked, mut rim) = (0, 0);
    for y in 0..72 {
        for x in 0..96 {
            let Some(points) = pixel_surface(&scene, &camera, x, y, Some(floor)) else {
                continue;
            };
            let ratios: Vec<f32> = points.iter().map(|&p| theta(p)).collect();
            if ratios.iter().any(|&r| r >= 0.98) {
                continue;
            }
            let (mut sum, mut weight) = (0.0, 0.0);
            for (&p, &r) in points.iter().zip(&ratios) {
                let w = (axes.from - p).normalize().y;
                sum += w * (std::f32::consts::FRAC_PI_2 * r).cos().powf(n);
                weight += w;
            }
            let want = sum / weight;
            let i = (y * 96 + x) as usize;
            let got = a[i].x / b[i].x;
            assert!(
                (got - want).abs() < 0.03,
                "pixel ({x}, {y}) at theta/theta_edge {:.2}: {got} vs {want}",
                ratios[4]
            );
            checked += 1;
            if ratios.iter().all(|&r| r > 0.85) {
                rim += 1;
                assert!(got < 0.02 && b[i].x > 0.8 * peak, "({x}, {y}): rim {got}");
            }
        }
    }
    assert!(
        checked > 800 && rim > 30,
        "{checked} pixels, {rim} at the rim"
    );

    // Outward from the pool's centre along its image row.
    let (cx, cy) = camera
        .project(axes.from + axes.z * axes.from.y / -axes.z.y)
        .unwrap();
    let (cx, cy) = (cx as u32, cy as u32);
    for step in [-1i32, 1] {
        let mut row = Vec::new();
        let mut x = cx as i32;
        while (0..96).contains(&x) {
            let Some(points) = pixel_surface(&scene, &camera, x as u32, cy, Some(floor)) else {
                break;
            };
            if points.iter().any(|&p| theta(p) >= 1.0) {
                break;
            }
            row.push(a[(cy * 96) as usize + x as usize].x);
            x += step;
        }
        assert!(row.len() > 20, "{} pixels from the centre", row.len());
        for pair in row.windows(2) {
            assert!(
                pair[1] <= pair[0] + 0.005,
                "the pool brightens outward: {row:?}"
            );
        }
        assert!(row[row.len() - 1] < 0.05 * row[0], "{row:?}");
    }
}

// --- Fig. 22: distance falloff ---------------------------------------------------

/// Fig. 22: on the floor, the key's layer over the same key without
/// falloff is `falloff::DistanceFalloff`'s factor at the points' distances
/// from the apex (weighted by the floor's cosine): appendix B's smooth
/// clamp inside `falloff_distance` L (above 1, below M/K, and below the
/// inverse square it replaces) and K (L/d)^2 beyond, checked here by hand.
/// The key's layer falls with distance, bin by bin, from bright near the
/// light to nearly nothing at the far end of the floor.
#[test]
fn fig22_the_floor_shows_the_clamped_inverse_square_falloff() {
    let mut doc = load("fig22.rig");
    shrink(&mut doc, 96, 72, 4);
    let desc = light_named(&doc, "key").clone();
    let p = &desc.params;
    let (k, l, alpha) = (p.intensity, p.falloff_distance, p.falloff);
    let m = p.max_intensity.expect("Fig. 22 sets max_intensity");
    assert_eq!(alpha, 2.0);
    assert!(m > k, "the clamp rises above K");
    let curve = falloff::DistanceFalloff::new(k, m, l, alpha).unwrap();
    // Appendix B by hand: M e^{s (d/L)^beta} inside L, s = ln(K/M),
    // beta = -alpha/s; K (L/d)^alpha beyond.
    let s = (k / m).ln();
    let beta = -alpha / s;
    for d in [0.3 * l, 0.8 * l, l, 1.5 * l, 3.0 * l] {
        let hand = if d < l {
            m / k * (s * (d / l).powf(beta)).exp()
        } else {
            (l / d).powf(alpha)
        };
        assert!((curve.factor(d) - hand).abs() < 1e-4 * hand, "at {d}");
    }
    let axes = Axes::of(&desc);
    let (scene, with) = render_doc(&doc);
    let mut flat = doc.clone();
    light_desc(&mut flat, "key").params.falloff = 0.0;
    let (flat_scene, without) = render_doc(&flat);
    let (a, b) = (layer(&with, "key"), layer(&without, "key"));
    let plain = light(&flat_scene, "key");
    let camera = Camera::new(scene.camera(), 96, 72).unwrap();
    let floor = object_index(&doc, "floor");

    let (mut checked, mut clamped, mut near) = (0, 0, 0);
    let (mut max_ratio, mut min_ratio) = (0.0f32, f32::INFINITY);
    let mut bins = [(0.0f32, 0usize); 12]; // the key's layer by distance, 0.5 apart
    for y in 0..72 {
        for x in 0..96 {
            let Some(points) = pixel_surface(&scene, &camera, x, y, Some(floor)) else {
                continue;
            };
            if !points.iter().all(|&q| plain.probe(q).factors.shape == 1.0) {
                continue;
            }
            let (mut sum, mut weight) = (0.0, 0.0);
            for &q in &points {
                let w = (axes.from - q).normalize().y;
                sum += w * curve.factor(axes.from.distance(q));
                weight += w;
            }
            let want = sum / weight;
            let i = (y * 96 + x) as usize;
            let got = a[i].x / b[i].x;
            assert!(
                (got - want).abs() <= 0.03 * want + 1e-3,
                "pixel ({x}, {y}): {got} vs {want}"
            );
            checked += 1;
            max_ratio = max_ratio.max(got);
            min_ratio = min_ratio.min(got);
            let d = points.iter().map(|&q| axes.from.distance(q)).sum::<f32>() / 9.0;
            if points.iter().all(|&q| axes.from.distance(q) < l) {
                clamped += 1;
                assert!(got > 1.0, "({x}, {y}): {got} at {d}, inside L");
            }
            if points.iter().all(|&q| axes.from.distance(q) < 0.8 * l) {
                near += 1;
                let power = (l / d).powf(alpha);
                assert!(got < 0.97 * power, "({x}, {y}): {got} at {d}, not clamped");
            }
            if let Some(bin) = bins.get_mut((d / 0.5) as usize) {
                bin.0 += a[i].x;
                bin.1 += 1;
            }
        }
    }
    assert!(
        checked > 400 && clamped >= 20 && near >= 5,
        "{checked} pixels, {clamped} inside L, {near} inside 0.8 L"
    );
    assert!(max_ratio <= m / k, "the clamp holds: {max_ratio}");
    assert!(min_ratio < 0.1, "far from the light: {min_ratio}");
    let means: Vec<f32> = bins
        .iter()
        .filter(|b| b.1 >= 5)
        .map(|b| b.0 / b.1 as f32)
        .collect();
    assert!(means.len() >= 6, "{means:?}");
    for pair in means.windows(2) {
        assert!(pair[1] < pair[0], "the key grows with distance: {means:?}");
    }
    assert!(means[means.len() - 1] < 0.1 * means[0], "{means:?}");
}
