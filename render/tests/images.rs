//! Integration tests of the renderer on small images: where the lights
//! land, selection, each light's layer against a render of that light
//! alone, determinism, crops, EXR/PNG output and its channel types, errors.
//! (Shadows, fog and textures have their own tests: `shadow_raster.rs`,
//! `tests/tests/figures*.rs`, `tests/tests/plates.rs`.)

mod common;

use common::fig02::{self, fig02};
use glam::Vec3;
use lightrig::*;
use lightrig_render::{render, Frame, RenderOptions, Scene, Window};
use rig::*;

fn render_doc(doc: &Document, options: &RenderOptions) -> Frame {
    let scene = Scene::from_document(doc).expect("scene");
    render(&scene, options).expect("render")
}

fn opts(threads: usize) -> RenderOptions {
    RenderOptions {
        threads,
        crop: None,
        progress: false,
    }
}

fn layer<'a>(frame: &'a Frame, name: &str) -> &'a [Vec3] {
    &frame
        .lights
        .iter()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no layer {name}"))
        .pixels
}

/// An EXR read back: its first (only) layer, every channel, flat samples.
type Exr =
    exr::prelude::Image<exr::prelude::Layer<exr::prelude::AnyChannels<exr::prelude::FlatSamples>>>;

/// The first layer of the EXR at `path`, every channel, flat samples.
fn read_exr(path: &std::path::Path) -> Exr {
    use exr::prelude::*;
    read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Channel `name` of an EXR read back.
fn exr_channel<'a>(
    image: &'a Exr,
    name: &str,
) -> &'a exr::prelude::AnyChannel<exr::prelude::FlatSamples> {
    image
        .layer_data
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .unwrap_or_else(|| panic!("no channel {name}"))
}

/// Channel `name` of an EXR read back, as f32 values (row-major over the
/// data window).
fn exr_values(image: &Exr, name: &str) -> Vec<f32> {
    exr_channel(image, name)
        .sample_data
        .values_as_f32()
        .collect()
}

/// Whether channel `name` is stored as half floats (else 32-bit floats;
/// the renderer writes no integer channels).
fn exr_is_half(image: &Exr, name: &str) -> bool {
    match exr_channel(image, name).sample_data {
        exr::prelude::FlatSamples::F16(_) => true,
        exr::prelude::FlatSamples::F32(_) => false,
        exr::prelude::FlatSamples::U32(_) => panic!("{name} is an integer channel"),
    }
}

/// Object indices of the Fig. 2 document.
const FLOOR: f32 = 0.0;
const TORUS: f32 = 4.0;

mod lights_land_where_they_should {
    use super::*;

    /// A floor seen from above, one soft spot light aimed at a point of it.
    fn spot_on_floor(aim: Vec3) -> (Document, lightrig_render::Camera) {
        let mut key = fig02::key();
        key.params.placement = Placement::LookAt {
            from: aim + Vec3::new(0.5, 5.0, 0.3),
            to: aim,
            up: Vec3::Z,
        };
        key.params.falloff = 0.0;
        key.params.intensity = 1.0;
        let (inner, outer) = (8f32.to_radians().tan(), 12f32.to_radians().tan());
        key.params.shape = Some(ShapeParams {
            width: inner,
            height: inner,
            edges: SideEdges::symmetric(outer - inner, outer - inner),
            ..ShapeParams::default()
        });
        let mut floor = fig02::object(
            "floor",
            Primitive::Plane { size: 20.0 },
            Vec3::ZERO,
            Vec3::ZERO,
            Vec3::ONE,
        );
        floor.material = None;
        let doc = Document {
            render: RenderSettings {
                width: 64,
                height: 48,
                spp: 4,
                ..RenderSettings::default()
            },
            camera: CameraDesc {
                from: Vec3::new(0.0, 9.0, 3.0),
                to: Vec3::ZERO,
                up: Vec3::Y,
                projection: CameraProjection::Perspective {
                    fov_y: 50f32.to_radians(),
                },
            },
            lights: vec![key],
            objects: vec![floor],
            ..Document::default()
        };
        let camera = lightrig_render::Camera::new(&doc.camera, 64, 48).unwrap();
        (doc, camera)
    }

    #[test]
    fn the_key_pool_is_centred_on_the_aim_point() {
        for aim in [
            Vec3::ZERO,
            Vec3::new(-1.5, 0.0, 0.8),
            Vec3::new(2.0, 0.0, -1.0),
        ] {
            let (doc, camera) = spot_on_floor(aim);
            let frame = render_doc(&doc, &opts(0));
            let key = layer(&frame, "key");
            let (ax, ay) = camera.project(aim).unwrap();
            let (mut sum, mut cx, mut cy, mut max) = (0.0f32, 0.0f32, 0.0f32, (0.0f32, 0usize));
            for (i, c) in key.iter().enumerate() {
                let (x, y) = ((i % 64) as f32 + 0.5, (i / 64) as f32 + 0.5);
                let v = c.x;
                sum += v;
                cx += v * x;
                cy += v * y;
                if v > max.0 {
                    max = (v, i);
                }
            }
            assert!(sum > 0.0, "the key lights nothing");
            let (cx, cy) = (cx / sum, cy / sum);
            assert!(
                (cx - ax).abs() < 1.5 && (cy - ay).abs() < 1.5,
                "aim {aim}: pool centroid ({cx}, {cy}) vs projected aim ({ax}, {ay})"
            );
            // The brightest pixel is inside the pool's core, near the aim.
            let (mx, my) = ((max.1 % 64) as f32 + 0.5, (max.1 / 64) as f32 + 0.5);
            assert!((mx - ax).hypot(my - ay) < 4.0);
            // Far from the aim point there is no key light at all.
            for (i, c) in key.iter().enumerate() {
                let (x, y) = ((i % 64) as f32 + 0.5, (i / 64) as f32 + 0.5);
                if (x - ax).hypot(y - ay) > 16.0 {
                    assert_eq!(*c, Vec3::ZERO, "pixel ({x}, {y}) lit far from the aim");
                }
            }
        }
    }

    #[test]
    fn fig02_key_lights_the_objects_inside_its_cone_only() {
        let doc = fig02(64, 48, 1);
        let frame = render_doc(&doc, &opts(0));
        let key = layer(&frame, "key");
        let camera = lightrig_render::Camera::new(&doc.camera, 64, 48).unwrap();
        // The aim point (between the cylinder and the cube) projects into
        // the pool: the key is at full strength around it.
        let (ax, ay) = camera.project(Vec3::new(0.0, 0.6, -0.4)).unwrap();
        let i = ay as usize * 64 + ax as usize;
        assert!(key[i].x > 0.05, "no key at the aim point: {}", key[i]);
        // The top corners of the wall are far outside the 25-degree cone.
        assert_eq!(key[0], Vec3::ZERO);
        assert_eq!(key[63], Vec3::ZERO);
    }

    #[test]
    fn fills_light_the_floor_as_point_lights_with_inverse_square_falloff() {
        let doc = fig02(64, 48, 16);
        let frame = render_doc(&doc, &opts(0));
        let camera = lightrig_render::Camera::new(&doc.camera, 64, 48).unwrap();
        let mut checked = 0;
        for (name, from, k, color) in [
            (
                "fill1",
                Vec3::new(-4.5, 3.0, 4.0),
                5.0 / std::f32::consts::PI,
                Vec3::new(1.0, 1.0, 1.1),
            ),
            (
                "fill2",
                Vec3::new(1.5, 1.2, 6.5),
                2.5 / std::f32::consts::PI,
                Vec3::ONE,
            ),
        ] {
            let fill = layer(&frame, name);
            for y in 1..47usize {
                for x in 1..63usize {
                    let i = y * 64 + x;
                    // Pixels on the open floor: the pixel and its four
                    // neighbours saw the floor, so it is not on a silhouette.
                    if [i, i - 1, i + 1, i - 64, i + 64]
                        .iter()
                        .any(|&j| frame.id[j] != FLOOR)
                    {
                        continue;
                    }
                    // The analytic value, K cos / d^2 times the albedo,
                    // averaged over the pixel's 4x4 strata.
                    let mut expected = Vec3::ZERO;
                    for sy in 0..4 {
                        for sx in 0..4 {
                            let ray = camera.ray(
                                x as f32 + (sx as f32 + 0.5) / 4.0,
                                y as f32 + (sy as f32 + 0.5) / 4.0,
                            );
                            let t = -ray.origin.y / ray.direction.y;
                            let d = from - (ray.origin + t * ray.direction);
                            expected +=
                                0.7 * k * color * (d.normalize().y / d.length_squared()) / 16.0;
                        }
                    }
                    let got = fill[i];
                    assert!(
                        (got - expected).abs().max_element() < 0.01 * expected.max_element(),
                        "{name} at ({x}, {y}): {got} vs {expected}"
                    );
                    // The fill's blue tint survives on a grey floor.
                    assert!((got.z / got.x - color.z / color.x).abs() < 1e-4);
                    checked += 1;
                }
            }
        }
        assert!(checked > 500, "only {checked} floor pixels");
        // fill2 is in front of the wall, so the wall (id 1) is lit by it.
        let fill2 = layer(&frame, "fill2");
        assert!(frame
            .id
            .iter()
            .zip(fill2)
            .any(|(&id, c)| id == 1.0 && c.x > 0.0));
    }

    #[test]
    fn white_kd1_facing_a_unit_light_at_the_canonical_distance_is_one() {
        let mut light = fig02::light("sun", Vec3::new(0.0, 1.0, 0.0), Vec3::ZERO, 1.0, Vec3::ONE);
        light.params.placement = Placement::LookAt {
            from: Vec3::new(0.0, 1.0, 0.0),
            to: Vec3::ZERO,
            up: Vec3::Z,
        };
        light.params.falloff = 2.0;
        light.params.falloff_distance = 1.0;
        let mut plane = fig02::object(
            "plane",
            Primitive::Plane { size: 4.0 },
            Vec3::ZERO,
            Vec3::ZERO,
            Vec3::ONE,
        );
        plane.material = Some("white".into());
        let mut white = fig02::material("white", Vec3::ONE);
        white.ka = 1.0; // the light's ambient scale is 0: no ambient term
        let doc = Document {
            render: RenderSettings {
                width: 4,
                height: 4,
                spp: 1,
                ..RenderSettings::default()
            },
            camera: CameraDesc {
                from: Vec3::new(0.0, 0.5, 0.0),
                to: Vec3::ZERO,
                up: Vec3::Z,
                projection: CameraProjection::Orthographic { height: 1e-3 },
            },
            lights: vec![light],
            objects: vec![plane],
            materials: vec![white],
            ..Document::default()
        };
        let frame = render_doc(&doc, &opts(1));
        for p in &frame.beauty {
            for c in &p[..3] {
                assert!((c - 1.0).abs() < 1e-3, "{p:?}");
            }
            assert_eq!(p[3], 1.0);
        }
        // The data AOVs: the camera is 0.5 above the plane, looking down.
        for i in 0..16 {
            assert!((frame.depth[i] - 0.5).abs() < 1e-6);
            assert!((frame.normal[i] - Vec3::Y).length() < 1e-6);
            assert_eq!(frame.id[i], 0.0);
        }
    }
}

mod aovs {
    use super::*;
    use std::io::Write;

    #[test]
    fn misses_have_background_no_alpha_infinite_depth_and_id_minus_one() {
        let mut doc = fig02(32, 24, 4);
        doc.render.background = Vec3::new(0.1, 0.2, 0.3);
        // Look up past the top of the wall (y = 5) into nothing.
        doc.camera.to = Vec3::new(0.0, 6.0, -2.0);
        let frame = render_doc(&doc, &opts(0));
        let mut misses = 0;
        for i in 0..frame.beauty.len() {
            let sum: Vec3 = frame.lights.iter().map(|l| l.pixels[i]).sum();
            let b = Vec3::from_slice(&frame.beauty[i][..3]);
            let alpha = frame.beauty[i][3];
            let expected = sum + (1.0 - alpha) * doc.render.background;
            assert!((b - expected).abs().max_element() < 1e-5, "{i}");
            if alpha == 0.0 {
                misses += 1;
                assert_eq!(b, doc.render.background);
                assert_eq!(frame.depth[i], f32::INFINITY);
                assert_eq!(frame.id[i], -1.0);
                assert_eq!(frame.normal[i], Vec3::ZERO);
                assert_eq!(frame.ultraviolet[i], 0.0);
            }
        }
        assert!(misses > 100 && misses < frame.beauty.len(), "{misses}");
    }

    #[test]
    fn perspective_depth_is_the_distance_from_the_eye() {
        let frame = render_doc(&fig02(32, 24, 1), &opts(0));
        let doc = fig02(32, 24, 1);
        let camera = lightrig_render::Camera::new(&doc.camera, 32, 24).unwrap();
        // The bottom row sees the floor (y = 0): the depth along the ray
        // through the sample lands on it (within the pixel's spread).
        for x in 0..32u32 {
            let i = (23 * 32 + x) as usize;
            assert_eq!(frame.id[i], FLOOR);
            let ray = camera.ray(x as f32 + 0.5, 23.5);
            let t = -ray.origin.y / ray.direction.y;
            assert!(
                (frame.depth[i] - t).abs() < 0.05 * t,
                "{} vs {t}",
                frame.depth[i]
            );
            assert!((frame.normal[i] - Vec3::Y).length() < 1e-5);
        }
    }

    #[test]
    fn mesh_vertex_normals_are_interpolated_and_transformed_as_normals() {
        let dir = tempfile::tempdir().unwrap();
        let obj = dir.path().join("quad.obj");
        // A quad in the z = 0 plane facing +Z whose vertex normals all lean
        // toward +X.
        let mut f = std::fs::File::create(&obj).unwrap();
        writeln!(
            f,
            "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 1 0 1\nf 1//1 2//1 3//1 4//1"
        )
        .unwrap();
        drop(f);
        let mut quad = fig02::object(
            "quad",
            Primitive::Plane { size: 1.0 },
            Vec3::ZERO,
            Vec3::ZERO,
            Vec3::new(2.0, 1.0, 1.0),
        );
        quad.geometry = Geometry::Mesh(obj);
        quad.material = None;
        let doc = Document {
            render: RenderSettings {
                width: 8,
                height: 8,
                spp: 1,
                ..RenderSettings::default()
            },
            camera: CameraDesc {
                from: Vec3::new(0.0, 0.0, 3.0),
                to: Vec3::ZERO,
                up: Vec3::Y,
                projection: CameraProjection::Orthographic { height: 1.0 },
            },
            lights: vec![fig02::light(
                "l",
                Vec3::new(0.0, 0.0, 5.0),
                Vec3::ZERO,
                1.0,
                Vec3::ONE,
            )],
            objects: vec![quad],
            ..Document::default()
        };
        let frame = render_doc(&doc, &opts(1));
        // Normals transform by the inverse transpose: scale x by 2 halves
        // the normal's x.
        let expected = Vec3::new(0.5, 0.0, 1.0).normalize();
        for i in 0..64 {
            assert!(
                (frame.normal[i] - expected).length() < 1e-5,
                "{}",
                frame.normal[i]
            );
        }
        // And the shading uses it: the light is straight ahead, so the
        // diffuse term is the cosine to the bent normal (the point light's
        // falloff is 2, at distance 5, the default material 0.8). Flat
        // shading would give the cosine 1 instead.
        let l = layer(&frame, "l")[27];
        let cos = expected.z;
        // (Within 1.5 %: the sample is jittered inside its pixel.)
        assert!((l.x - 0.8 * cos / 25.0).abs() < 0.015 * l.x, "{l}");
    }
}

mod selection {
    use super::*;

    /// Renders Fig. 2 with `change` applied, at 1 sample per pixel, so each
    /// pixel is one sample and its `id` says what that sample hit.
    fn fig02_with(change: impl Fn(&mut Document)) -> Frame {
        let mut doc = fig02(64, 48, 1);
        change(&mut doc);
        render_doc(&doc, &opts(0))
    }

    fn without_key(doc: &mut Document) {
        doc.lights.retain(|l| l.name != "key");
    }

    #[test]
    fn a_light_excluded_from_an_object_leaves_it_exactly_as_without_the_light() {
        let all = fig02_with(|_| {});
        let none = fig02_with(without_key);
        let excluded = fig02_with(|d| {
            d.lights
                .iter_mut()
                .find(|l| l.name == "key")
                .unwrap()
                .exclude = vec!["tor*".into()]
        });
        let ignored = fig02_with(|d| {
            d.objects
                .iter_mut()
                .find(|o| o.name == "torus")
                .unwrap()
                .ignore_lights = vec!["key".into()]
        });
        let mut torus = 0;
        let mut key_on_torus = 0;
        let mut key_elsewhere = 0;
        for i in 0..all.beauty.len() {
            assert_eq!(all.id[i], none.id[i]);
            if all.id[i] == TORUS {
                torus += 1;
                assert_eq!(excluded.beauty[i], none.beauty[i], "pixel {i}");
                assert_eq!(ignored.beauty[i], none.beauty[i], "pixel {i}");
                assert_eq!(layer(&excluded, "key")[i], Vec3::ZERO);
                key_on_torus += usize::from(all.beauty[i] != none.beauty[i]);
            } else {
                assert_eq!(excluded.beauty[i], all.beauty[i], "pixel {i}");
                key_elsewhere += usize::from(excluded.beauty[i] != none.beauty[i]);
            }
        }
        // The test means something: the torus is in view, the key does
        // light it normally, and the key still lights the rest.
        assert!(torus > 20, "torus covers {torus} pixels");
        assert!(key_on_torus > torus / 2, "{key_on_torus} of {torus}");
        assert!(key_elsewhere > 100);
    }
}

/// Each light's EXR layer against an independent derivation: a render of
/// the same document with the other lights removed from it (its beauty is
/// then that light alone), and the beauty against the sum of those renders.
mod layers {
    use super::*;
    use lightrig_render::ExrOptions;
    use std::path::Path;

    /// Renders `doc`, writes its EXR as `name.exr` into `dir` with
    /// `options`, and reads the file back.
    fn render_to_exr(doc: &Document, dir: &Path, name: &str, options: ExrOptions) -> (Frame, Exr) {
        let frame = render_doc(doc, &opts(0));
        let path = dir.join(format!("{name}.exr"));
        lightrig_render::write_exr_with(&frame, &path, options).unwrap();
        (frame, read_exr(&path))
    }

    /// `doc` with every light but `name` removed.
    fn alone(doc: &Document, name: &str) -> Document {
        let mut doc = doc.clone();
        doc.lights.retain(|l| l.name == name);
        assert_eq!(doc.lights.len(), 1, "{name}");
        doc
    }

    /// Channels `prefix.R prefix.G prefix.B` (or `R G B` for an empty
    /// prefix) of pixel `i`.
    fn rgb(channels: &[Vec<f32>; 3], i: usize) -> Vec3 {
        Vec3::new(channels[0][i], channels[1][i], channels[2][i])
    }

    fn rgb_channels(image: &Exr, prefix: &str) -> [Vec<f32>; 3] {
        ["R", "G", "B"].map(|c| {
            let name = if prefix.is_empty() {
                c.to_string()
            } else {
                format!("{prefix}.{c}")
            };
            exr_values(image, &name)
        })
    }

    fn load(dir: &Path, text: &str) -> Document {
        let path = dir.join("scene.rig");
        std::fs::write(&path, text).unwrap();
        rig::load(&path).unwrap_or_else(|e| panic!("{e}"))
    }

    /// Fig. 14 (the set of Fig. 1, three lights sharing the key's shadow
    /// map, whose camera is written out so that it does not depend on which
    /// lights exist, fog) with every term that goes to a light's layer:
    /// diffuse, specular, ambient, the fluorescence its ultraviolet causes,
    /// its shadow and its fog (on two lights).
    #[test]
    fn each_light_layer_is_a_render_of_that_light_alone() {
        let dir = tempfile::tempdir().unwrap();
        let fig14 = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/fig14.rig");
        let doc = load(
            dir.path(),
            &format!(
                r#"include = [{:?}]

[render]
width = 64
height = 48
spp = 4

[[light]]
name = "key"
ultraviolet = 0.5
ambient = 0.05

[[light]]
name = "fill1"
specular = 1
fog = true

[[material]]
name = "floor"
ka = 1
ks = 0.5
roughness = 0.1
fluorescence = [0.0, 0.2, 0.9]

[[material]]
name = "torus"
ks = 0.5
fluorescence = [0.3, 0.0, 0.6]
"#,
                fig14.to_str().unwrap()
            ),
        );
        assert_eq!(doc.lights.len(), 3);
        assert!(doc.fog.is_some());
        // A miss adds the background to the beauty alone.
        assert_eq!(doc.render.background, Vec3::ZERO);
        let (frame, exr) = render_to_exr(&doc, dir.path(), "all", ExrOptions::default());
        let n = frame.beauty.len();
        let mut sum = vec![Vec3::ZERO; n];
        for light in &doc.lights {
            let solo = render_doc(&alone(&doc, &light.name), &opts(0));
            let layer = rgb_channels(&exr, &light.name);
            let mut lit = 0;
            for (i, total) in sum.iter_mut().enumerate() {
                let expected = Vec3::from_slice(&solo.beauty[i][..3]);
                let got = rgb(&layer, i);
                assert!(
                    (got - expected).abs().max_element() <= 1e-6 * expected.max_element().max(1e-3),
                    "{} at pixel {i}: layer {got}, alone {expected}",
                    light.name
                );
                *total += expected;
                lit += usize::from(expected.min_element() > 0.0);
            }
            assert!(lit > n / 4, "{} lights {lit} of {n} pixels", light.name);
        }
        let beauty = rgb_channels(&exr, "");
        for (i, expected) in sum.iter().enumerate() {
            let b = rgb(&beauty, i);
            assert!(
                (b - *expected).abs().max_element() <= 1e-5 * b.max_element().max(1e-3),
                "pixel {i}: beauty {b}, sum of the lights alone {expected}"
            );
        }
        // The test covers what it says: fog, ultraviolet, a shadowed fill.
        assert!(frame.fog.iter().filter(|f| f.min_element() > 0.0).count() > n / 2);
        assert!(frame.ultraviolet.iter().any(|&u| u > 0.0));
    }

    /// A light of intensity 10^6 is far above the largest half float
    /// (65,504): its layer holds it, equal to the light's share of the
    /// beauty, unless `--half` (`ExrOptions::half`) asks for half floats,
    /// which this test also reads back, channel type by channel type.
    #[test]
    fn a_light_of_intensity_1e6_survives_in_its_layer() {
        let dir = tempfile::tempdir().unwrap();
        let doc = load(
            dir.path(),
            r#"[render]
width = 32
height = 24
spp = 2

[camera]
from = [0, 3, 3]
to = [0, 0, 0]

[fog]
density = 0.05
step_length = 0.5

[[light]]
name = "sun"
from = [0, 4, 0]
to = [0, 0, 0]
shape = "none"
intensity = 1e6
ultraviolet = 1

[[light]]
name = "fill"
from = [2, 3, 2]
to = [0, 0, 0]
shape = "none"
intensity = 0.5

[[object]]
name = "floor"
primitive = "plane"
size = 20
"#,
        );
        let (_, exr) = render_to_exr(&doc, dir.path(), "f32", ExrOptions::default());
        let sun = rgb_channels(&exr, "sun");
        let fill = rgb_channels(&exr, "fill");
        let beauty = rgb_channels(&exr, "");
        let solo = render_doc(&alone(&doc, "sun"), &opts(0));
        let mut above_half = 0;
        for i in 0..solo.beauty.len() {
            let (s, f, b) = (rgb(&sun, i), rgb(&fill, i), rgb(&beauty, i));
            let expected = Vec3::from_slice(&solo.beauty[i][..3]);
            assert!(s.is_finite(), "pixel {i}: {s}");
            assert!(
                (s - expected).abs().max_element() <= 1e-6 * expected.max_element(),
                "pixel {i}: layer {s}, the sun alone {expected}"
            );
            assert!(
                (s + f - b).abs().max_element() <= 1e-6 * b.max_element(),
                "pixel {i}: {s} + {f} vs beauty {b}"
            );
            above_half += usize::from(s.max_element() > 65_504.0);
        }
        assert!(above_half > 100, "{above_half} pixels above 65504");

        // Every channel is 32-bit by default; with `half`, the light
        // layers, fog and AOVs are half floats (and the sun's brightest
        // pixels overflow to infinity, as documented), the beauty and id
        // stay 32-bit.
        let (_, half) = render_to_exr(
            &doc,
            dir.path(),
            "half",
            ExrOptions {
                half: true,
                ..ExrOptions::default()
            },
        );
        let halves = [
            "sun.R",
            "sun.G",
            "sun.B",
            "fill.R",
            "fill.G",
            "fill.B",
            "fog.R",
            "fog.G",
            "fog.B",
            "Z",
            "N.X",
            "N.Y",
            "N.Z",
            "ultraviolet",
        ];
        let full = ["R", "G", "B", "A", "id"];
        assert_eq!(
            exr.layer_data.channel_data.list.len(),
            halves.len() + full.len()
        );
        for name in halves {
            assert!(!exr_is_half(&exr, name), "{name} is half by default");
            assert!(exr_is_half(&half, name), "{name} is not half with `half`");
        }
        for name in full {
            assert!(!exr_is_half(&exr, name), "{name}");
            assert!(!exr_is_half(&half, name), "{name} is half with `half`");
        }
        let sun_half = exr_values(&half, "sun.R");
        let r_half = exr_values(&half, "R");
        for i in 0..sun_half.len() {
            assert_eq!(sun_half[i].is_infinite(), sun[0][i] > 65_504.0, "{i}");
            assert_eq!(r_half[i], beauty[0][i]);
        }
    }
}

mod determinism {
    use super::*;

    fn assert_same(a: &Frame, b: &Frame, offset: (u32, u32), full_width: u32) {
        let w = b.window;
        for y in 0..w.height() {
            for x in 0..w.width() {
                let i = (y * w.width() + x) as usize;
                let j = ((y + offset.1) * full_width + x + offset.0) as usize;
                assert_eq!(a.beauty[j], b.beauty[i], "({x}, {y})");
                assert_eq!(a.depth[j].to_bits(), b.depth[i].to_bits());
                assert_eq!(a.normal[j], b.normal[i]);
                assert_eq!(a.id[j], b.id[i]);
                for (la, lb) in a.lights.iter().zip(&b.lights) {
                    assert_eq!(la.pixels[j], lb.pixels[i]);
                }
            }
        }
    }

    #[test]
    fn same_pixels_at_1_and_2_threads_and_in_a_crop() {
        let mut doc = fig02(70, 50, 5);
        doc.render.filter = PixelFilter::Gaussian { radius: 1.0 };
        let scene = Scene::from_document(&doc).unwrap();
        let one = render(&scene, &opts(1)).unwrap();
        let two = render(&scene, &opts(2)).unwrap();
        assert_eq!(one.stats.threads, 1);
        assert_eq!(two.stats.threads, 2);
        assert_same(&one, &two, (0, 0), 70);
        let crop = Window {
            x0: 13,
            y0: 7,
            x1: 61,
            y1: 40,
        };
        let cropped = render(
            &scene,
            &RenderOptions {
                crop: Some(crop),
                ..opts(2)
            },
        )
        .unwrap();
        assert_eq!(
            (cropped.width, cropped.height, cropped.window),
            (70, 50, crop)
        );
        assert_eq!(cropped.beauty.len(), 48 * 33);
        assert_same(&one, &cropped, (13, 7), 70);
    }

    #[test]
    fn absurd_thread_counts_are_errors() {
        let scene = Scene::from_document(&fig02(8, 8, 1)).unwrap();
        let err = render(&scene, &opts(lightrig_render::MAX_THREADS + 1)).unwrap_err();
        assert!(
            matches!(err, lightrig_render::RenderError::Threads { .. }),
            "{err}"
        );
        assert_eq!(err.kind(), lightrig_render::ErrorKind::Options);
    }

    #[test]
    fn bad_crops_are_errors() {
        let scene = Scene::from_document(&fig02(32, 24, 1)).unwrap();
        for crop in [
            Window {
                x0: 5,
                y0: 0,
                x1: 5,
                y1: 10,
            },
            Window {
                x0: 0,
                y0: 0,
                x1: 33,
                y1: 10,
            },
            Window {
                x0: 0,
                y0: 20,
                x1: 10,
                y1: 25,
            },
        ] {
            let err = render(
                &scene,
                &RenderOptions {
                    crop: Some(crop),
                    ..opts(1)
                },
            )
            .unwrap_err();
            assert!(
                matches!(err, lightrig_render::RenderError::Crop { .. }),
                "{err}"
            );
            assert_eq!(err.kind(), lightrig_render::ErrorKind::Options);
        }
    }
}

mod output {
    use super::*;
    use exr::prelude::*;

    #[test]
    fn exr_round_trip_with_the_expected_channels_and_windows() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("fig02.exr");
        let scene = Scene::from_document(&fig02(40, 30, 2)).unwrap();
        let crop = Window {
            x0: 5,
            y0: 4,
            x1: 37,
            y1: 22,
        };
        let frame = render(
            &scene,
            &RenderOptions {
                crop: Some(crop),
                ..opts(0)
            },
        )
        .unwrap();
        lightrig_render::write_exr(&frame, &path).unwrap();

        let image = read_exr(&path);
        let layer = &image.layer_data;
        let mut names: Vec<String> = layer
            .channel_data
            .list
            .iter()
            .map(|c| c.name.to_string())
            .collect();
        names.sort();
        let mut expected: Vec<String> = [
            "A",
            "B",
            "G",
            "R",
            "N.X",
            "N.Y",
            "N.Z",
            "Z",
            "id",
            "ultraviolet",
            "fill1.R",
            "fill1.G",
            "fill1.B",
            "fill2.R",
            "fill2.G",
            "fill2.B",
            "key.R",
            "key.G",
            "key.B",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        expected.sort();
        assert_eq!(names, expected);
        assert_eq!(image.attributes.display_window.size, Vec2(40, 30));
        assert_eq!(image.attributes.display_window.position, Vec2(0, 0));
        assert_eq!(layer.attributes.layer_position, Vec2(5, 4));
        assert_eq!(layer.size, Vec2(32, 18));

        let r = exr_values(&image, "R");
        let a = exr_values(&image, "A");
        let z = exr_values(&image, "Z");
        let id = exr_values(&image, "id");
        let key = exr_values(&image, "key.G");
        // Every channel 32-bit by default.
        for name in &names {
            assert!(!exr_is_half(&image, name), "{name} is half");
        }
        let key_index = frame.lights.iter().position(|l| l.name == "key").unwrap();
        for i in 0..frame.beauty.len() {
            assert_eq!(r[i], frame.beauty[i][0]);
            assert_eq!(a[i], frame.beauty[i][3]);
            assert_eq!(z[i].to_bits(), frame.depth[i].to_bits());
            assert_eq!(id[i], frame.id[i]);
            assert_eq!(key[i], frame.lights[key_index].pixels[i].y);
        }
    }

    /// Every compression is lossless: the same channels and the same bits
    /// as ZIP, and the files differ in size in the documented order.
    #[test]
    fn every_exr_compression_reads_back_the_same() {
        let dir = tempfile::tempdir().unwrap();
        let scene = Scene::from_document(&fig02(40, 30, 2)).unwrap();
        let frame = render(&scene, &opts(0)).unwrap();
        let read_back = |c: lightrig_render::ExrCompression| {
            let path = dir.path().join(format!("{c:?}.exr"));
            let options = lightrig_render::ExrOptions {
                compression: c,
                half: false,
            };
            lightrig_render::write_exr_with(&frame, &path, options).unwrap();
            let image = read_exr(&path);
            let channels: Vec<(String, Vec<u32>)> = image
                .layer_data
                .channel_data
                .list
                .iter()
                .map(|ch| {
                    let bits = match &ch.sample_data {
                        FlatSamples::F32(v) => v.iter().map(|x| x.to_bits()).collect(),
                        FlatSamples::F16(v) => v.iter().map(|x| u32::from(x.to_bits())).collect(),
                        FlatSamples::U32(v) => v.clone(),
                    };
                    (ch.name.to_string(), bits)
                })
                .collect();
            let size = std::fs::metadata(&path).unwrap().len();
            (channels, size)
        };
        let (zip, zip_size) = read_back(lightrig_render::ExrCompression::Zip);
        assert_eq!(zip.len(), 19);
        let (none, none_size) = read_back(lightrig_render::ExrCompression::Uncompressed);
        for c in [
            lightrig_render::ExrCompression::Rle,
            lightrig_render::ExrCompression::Piz,
        ] {
            let (channels, size) = read_back(c);
            assert_eq!(channels, zip, "{c:?}");
            assert!(size < none_size, "{c:?}: {size} vs {none_size}");
        }
        assert_eq!(none, zip);
        assert!(zip_size < none_size);
    }

    #[test]
    fn png_holds_the_crop_alone() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("crop.png");
        let scene = Scene::from_document(&fig02(40, 30, 1)).unwrap();
        let crop = Window {
            x0: 10,
            y0: 5,
            x1: 30,
            y1: 17,
        };
        let frame = render(
            &scene,
            &RenderOptions {
                crop: Some(crop),
                ..opts(0)
            },
        )
        .unwrap();
        lightrig_render::write_png(&frame, &path).unwrap();
        let png = image::open(&path).unwrap().to_rgb8();
        assert_eq!(png.dimensions(), (20, 12));
        let b = frame.beauty[3 * 20 + 7];
        let p = png.get_pixel(7, 3);
        for c in 0..3 {
            assert_eq!(p[c], lightrig_render::output::to_srgb8(b[c]));
        }
    }

    #[test]
    fn a_failed_write_leaves_the_earlier_file_intact() {
        let dir = tempfile::tempdir().unwrap();
        let scene = Scene::from_document(&fig02(16, 12, 1)).unwrap();
        let frame = render(&scene, &opts(1)).unwrap();
        // An earlier image at the path; then a write that cannot complete
        // (the destination is a directory, so the rename fails after the
        // temporary file was written).
        let blocked = dir.path().join("blocked.exr");
        std::fs::create_dir(&blocked).unwrap();
        std::fs::write(blocked.join("keep"), b"old").unwrap();
        let err = lightrig_render::write_exr(&frame, &blocked).unwrap_err();
        assert!(
            matches!(err, lightrig_render::RenderError::Output { .. }),
            "{err}"
        );
        assert_eq!(err.kind(), lightrig_render::ErrorKind::Output);
        assert!(err.to_string().contains("blocked.exr"), "{err}");
        assert_eq!(std::fs::read(blocked.join("keep")).unwrap(), b"old");
        // A folder that does not exist: an error, no panic.
        let missing = dir.path().join("no/such/dir/x.png");
        assert!(lightrig_render::write_png(&frame, &missing).is_err());
        // No temporary file is left behind.
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["blocked.exr".to_string()]);
        // A successful write replaces an earlier file.
        let ok = dir.path().join("ok.exr");
        std::fs::write(&ok, b"old").unwrap();
        lightrig_render::write_exr(&frame, &ok).unwrap();
        assert_ne!(std::fs::read(&ok).unwrap(), b"old");
    }
}

mod errors {
    use super::*;
    use lightrig_render::{ErrorKind, RenderError};

    fn err(change: impl Fn(&mut Document)) -> RenderError {
        let mut doc = fig02(32, 24, 1);
        doc.path = Some("scene.rig".into());
        change(&mut doc);
        match Scene::from_document(&doc) {
            Ok(scene) => render(&scene, &opts(1)).expect_err("an error"),
            Err(e) => e,
        }
    }

    #[test]
    fn bad_input_is_an_error_naming_the_file_and_key() {
        let cases: Vec<(RenderError, ErrorKind, &[&str])> = vec![
            (
                err(|d| d.objects[2].geometry = Geometry::Mesh("missing/cyl.obj".into())),
                ErrorKind::Mesh,
                &["scene.rig", "cylinder", "mesh", "missing/cyl.obj"],
            ),
            (
                err(|d| d.objects[3].material = Some("steel".into())),
                ErrorKind::Object,
                &["scene.rig", "cube", "material", "steel"],
            ),
            (
                err(|d| d.render.width = 0),
                ErrorKind::Settings,
                &["scene.rig", "render.width", "no pixels"],
            ),
            (
                err(|d| d.render.height = 20_000),
                ErrorKind::Settings,
                &["render.width/height", "16384"],
            ),
            (
                err(|d| {
                    d.render.width = 16_000;
                    d.render.height = 16_000;
                }),
                ErrorKind::Settings,
                &["pixels in all"],
            ),
            (
                err(|d| d.render.spp = 0),
                ErrorKind::Settings,
                &["render.spp"],
            ),
            (
                err(|d| d.objects[4].transform.scale = Vec3::new(1.0, 0.0, 1.0)),
                ErrorKind::Object,
                &["torus", "singular"],
            ),
            (
                err(|d| d.lights[0].name = "Z".into()),
                ErrorKind::Light,
                &["name = \"Z\"", "reserved"],
            ),
            (
                err(|d| d.lights[1].name = "fill1".into()),
                ErrorKind::Light,
                &["fill1", "two lights"],
            ),
            (
                err(|d| d.lights[1].name = "a.b".into()),
                ErrorKind::Light,
                &["a.b", "`.`"],
            ),
            (
                err(|d| d.camera.to = d.camera.from),
                ErrorKind::Camera,
                &["[camera]"],
            ),
        ];
        for (e, kind, words) in cases {
            let text = e.to_string();
            assert_eq!(e.kind(), kind, "{text}");
            for w in words {
                assert!(text.contains(w), "`{text}` lacks `{w}`");
            }
        }
    }

    /// A document built in code skips the `.rig` reader's check of light
    /// names; the renderer refuses every name the reader refuses, from the
    /// same list.
    #[test]
    fn every_reserved_layer_name_is_refused() {
        for name in rig::RESERVED_NAMES {
            let e = err(|d| d.lights[0].name = name.into());
            assert!(matches!(e, RenderError::LightName { .. }), "{name}: {e}");
            assert_eq!(e.kind(), ErrorKind::Light);
            assert!(e.to_string().contains("reserved"), "{e}");
        }
    }
}

mod shipped_example {
    use super::*;

    #[test]
    fn examples_fig02_rig_is_the_fig02_scene() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/fig02.rig");
        let mut from_file = rig::load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(
            (from_file.render.width, from_file.render.height),
            (640, 480)
        );
        // base.rig adds fog; the in-code scene compares surfaces, fog off
        // (DECISIONS.md: surface tests compare with fog off).
        assert!(from_file.fog.is_some());
        from_file.fog = None;
        from_file.render.width = 64;
        from_file.render.height = 48;
        from_file.render.spp = 2;
        let in_code = fig02(64, 48, 2);
        let a = render_doc(&from_file, &opts(0));
        let b = render_doc(&in_code, &opts(0));
        let names = |f: &Frame| f.lights.iter().map(|l| l.name.clone()).collect::<Vec<_>>();
        let mut na = names(&a);
        let mut nb = names(&b);
        na.sort();
        nb.sort();
        assert_eq!(na, nb);
        assert_eq!(a.id, b.id);
        for i in 0..a.beauty.len() {
            for c in 0..4 {
                let (x, y) = (a.beauty[i][c], b.beauty[i][c]);
                assert!(
                    (x - y).abs() <= 1e-4 * x.abs().max(1.0),
                    "pixel {i}: {x} vs {y}"
                );
            }
        }
    }
}
