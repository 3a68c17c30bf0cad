//! `Light::illuminate_many` (8 points per step, SIMD-friendly) against
//! `Light::illuminate_with` (one point): the same bits for every point, for
//! lights using every stage it has a lane form for (shadow maps among
//! them) and those it runs per lane, with points inside, on the edges,
//! behind the apex, at the apex and not finite.

mod common;

use glam::{Vec2, Vec3};
use lightrig::{
    BlockerDesc, BlockerParams, BlockerSource, Channel, CutParams, FrameDesc, Illumination,
    ImageCache, Light, LightDesc, LightParams, NoiseMode, Occluder, Placement, PointLanes,
    Projection, Resources, ShadowDesc, ShadowMethod, ShadowTarget, ShapeParams, SideEdges,
    TextureDesc, TextureKind, LANES,
};
use proptest::prelude::*;
use shadowmap::DepthMap;
use std::sync::Arc;

fn desc(params: LightParams, enabled: bool, blockers: Vec<String>) -> LightDesc {
    let from = Vec3::new(0.5, 4.0, 0.25);
    LightDesc {
        enabled,
        blockers,
        ..common::key_light(from, Vec3::ZERO, Vec3::Z, params)
    }
}

fn card(name: &str, source: BlockerSource) -> BlockerDesc {
    BlockerDesc {
        name: name.into(),
        params: BlockerParams {
            center: Vec3::new(0.2, 2.0, 0.0),
            normal: Vec3::Y,
            up: Vec3::Z,
            width: 0.4,
            height: 0.3,
            edges: SideEdges::symmetric(0.1, 0.1),
            roundness: 0.5,
            density: 0.7,
            color: Vec3::new(0.2, 0.5, 1.0),
            source,
            ..BlockerParams::default()
        },
    }
}

/// A uniform `f32` in `[lo, hi]` drawn through an integer: proptest 1.12's
/// own float-range sampler can trip a debug assertion on some seeds.
fn span(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    const STEPS: u32 = 1 << 20;
    (0u32..=STEPS).prop_map(move |i| lo + (hi - lo) * (i as f32 / STEPS as f32))
}

/// The two cards lights may name: one in the light's own rays, one
/// cheated along a direction of its own.
fn cards() -> [BlockerDesc; 2] {
    [
        card("card", BlockerSource::Light),
        card(
            "cheated",
            BlockerSource::Direction(Vec3::new(0.3, -1.0, 0.1)),
        ),
    ]
}

/// A light of any shape (none, a pyramid of roundness 0, 1 or between,
/// sheared or truncated), with or without cutoff, falloff, beam, a blocker,
/// color and ultraviolet, radial or parallel, on or off.
fn any_light() -> impl Strategy<Value = Light> {
    any_desc().prop_map(|d| Light::compile(&d, &cards()).unwrap())
}

/// [`any_light`]'s description, naming blockers of [`cards`].
fn any_desc() -> impl Strategy<Value = LightDesc> {
    (
        (
            0u8..5,
            span(0.05, 1.5),
            span(0.05, 1.5),
            span(0.0, 0.5),
            prop_oneof![Just(0.0f32), Just(1.0f32), span(0.0, 1.0)],
            (span(-0.5, 0.5), span(-0.5, 0.5)),
        ),
        (
            prop::bool::ANY,
            prop_oneof![Just(0.0f32), Just(1.0f32), Just(2.0f32), span(0.5, 3.0)],
            prop_oneof![Just(0.0f32), span(0.5, 3.0)],
            0u8..3,
        ),
        (
            prop::bool::ANY,
            prop::bool::ANY,
            span(0.0, 2.0),
            prop::bool::ANY,
        ),
    )
        .prop_map(
            |(
                (kind, w, h, e, d, (sx, sy)),
                (cut, alpha, beam, block),
                (parallel, enabled, uv, colored),
            )| {
                let shape = (kind > 0).then(|| ShapeParams {
                    width: w,
                    height: h,
                    edges: SideEdges::symmetric(e, e * 0.5),
                    roundness: d,
                    shear: if kind >= 3 {
                        Vec2::new(sx, sy)
                    } else {
                        Vec2::ZERO
                    },
                    lamp_width: if kind == 4 { 0.3 } else { 0.0 },
                    lamp_height: if kind == 4 { 0.1 } else { 0.0 },
                    ..ShapeParams::default()
                });
                let params = LightParams {
                    shape,
                    cut: CutParams {
                        cutoff: cut.then_some(3.5),
                        cutoff_edge: 0.5,
                        cuton: cut.then_some(0.5),
                        cuton_edge: 0.25,
                        ..CutParams::default()
                    },
                    color: if colored {
                        Vec3::new(1.0, 0.5, 0.0)
                    } else {
                        Vec3::ONE
                    },
                    ultraviolet: uv,
                    ..common::dropoff(alpha, beam, parallel)
                };
                let blockers = match block {
                    0 => vec![],
                    1 => vec!["card".to_string()],
                    _ => vec!["card".to_string(), "cheated".to_string()],
                };
                desc(params, enabled, blockers)
            },
        )
}

/// A shadow-map filter within its documented ranges: often sharp (blur 0,
/// or one sample) or a few texels wide, sometimes wide; with or without
/// either bias.
fn any_filter() -> impl Strategy<Value = (f32, u32, f32, f32)> {
    (
        prop_oneof![2 => Just(0.0f32), 4 => span(0.0, 0.08), 1 => span(0.0, 1.0)],
        prop_oneof![Just(1u32), Just(4u32), Just(16u32), 1u32..=256],
        prop_oneof![Just(0.0f32), Just(0.01f32), span(0.0, 0.5)],
        prop_oneof![Just(0.0f32), Just(1.5f32), span(0.0, 3.0)],
    )
}

/// One of a light's shadows: a map seen from the light's own window, a
/// map from a cheated perspective or parallel camera, or ray-traced (the
/// last answered by [`Slab`]).
#[derive(Clone, Debug)]
enum ShadowKind {
    Map {
        camera: Option<FrameDesc>,
        filter: (f32, u32, f32, f32),
        size: (u32, u32),
        seed: u32,
    },
    Traced,
}

fn any_shadow() -> impl Strategy<Value = ShadowKind> {
    let camera = prop_oneof![
        2 => Just(None),
        1 => (prop::bool::ANY, span(-1.0, 1.0), span(0.2, 2.0), span(-0.3, 0.3)).prop_map(
            |(parallel, x, half, shear)| Some(FrameDesc {
                placement: Placement::LookAt {
                    from: Vec3::new(x, 6.0, 0.5),
                    to: Vec3::new(0.0, 0.0, x * 0.5),
                    up: Vec3::Z,
                },
                projection: if parallel {
                    Projection::Parallel
                } else {
                    Projection::Perspective
                },
                half_size: Some(if parallel {
                    Vec2::new(3.0 * half, 2.5 * half)
                } else {
                    Vec2::new(half, 0.8 * half)
                }),
                shear: Vec2::new(shear, -0.5 * shear),
            })
        ),
    ];
    prop_oneof![
        4 => (camera, any_filter(), (1u32..48, 1u32..48), any::<u32>()).prop_map(
            |(camera, filter, size, seed)| ShadowKind::Map { camera, filter, size, seed }
        ),
        1 => Just(ShadowKind::Traced),
    ]
}

/// The depths of a `w × h` map from `seed`: mostly an occluder 1 to 9
/// frame units away (the points lie 0 to 10 units from the light and its
/// cameras), some texels seeing nothing, some a flat step.
fn depths(w: u32, h: u32, seed: u32) -> Vec<f32> {
    (0..w * h)
        .map(|i| {
            let mut s = i.wrapping_mul(0x9E37_79B9) ^ seed;
            s ^= s >> 15;
            s = s.wrapping_mul(0x85EB_CA6B);
            s ^= s >> 13;
            let r = (s >> 8) as f32 / (1u32 << 24) as f32;
            if r < 0.15 {
                f32::INFINITY
            } else if r < 0.3 {
                4.0
            } else {
                1.0 + 8.0 * r
            }
        })
        .collect()
}

/// [`any_desc`] with one or two shadows of [`any_shadow`] (their maps
/// built over each shadow's camera), of random density and color.
fn any_shadowed_light() -> impl Strategy<Value = Light> {
    (
        any_desc(),
        prop::collection::vec(
            (
                any_shadow(),
                span(0.0, 1.0),
                (span(0.0, 1.0), span(0.0, 1.0)),
            ),
            1..3,
        ),
    )
        .prop_map(|(mut d, kinds)| {
            let mut shadows = Vec::new();
            let mut maps = Vec::new();
            let window = lightrig::window_frame(&d).unwrap();
            for (i, (kind, density, (g, b))) in kinds.into_iter().enumerate() {
                let name = format!("shadow{i}");
                let color = Vec3::new(0.0, g, b);
                match kind {
                    ShadowKind::Map {
                        camera,
                        filter: (blur, samples, bias, slope_bias),
                        size: (w, h),
                        seed,
                    } => {
                        let method = ShadowMethod::Map {
                            resolution: w,
                            blur,
                            samples,
                            bias,
                            slope_bias,
                            file: None,
                            save: None,
                        };
                        let sd = ShadowDesc {
                            camera,
                            ..common::shadow(&name, method, density, color)
                        };
                        let frame = lightrig::shadow_camera(&sd, &window).unwrap();
                        let map = DepthMap::new(frame, w, h, depths(w, h, seed)).unwrap();
                        shadows.push(sd);
                        maps.push(Some(Arc::new(map)));
                    }
                    ShadowKind::Traced => {
                        let method = ShadowMethod::Raytraced {
                            soft_radius: 0.0,
                            samples: 1,
                            bias: 1e-3,
                        };
                        shadows.push(common::shadow(&name, method, density, color));
                        maps.push(None);
                    }
                }
                d.shadows.push(name);
            }
            let cards = cards();
            let res = Resources {
                blockers: &cards,
                textures: &[],
                shadows: &shadows,
                maps: &maps,
                images: None,
                shadow_origins: &[],
            };
            Light::compile_with(&d, &res).unwrap()
        })
}

/// Points around the light's cone, its apex, behind it, and not finite.
fn point() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        8 => (span(-3.0, 3.0), span(-1.0, 9.0), span(-3.0, 3.0)).prop_map(|(x, y, z)| Vec3::new(x, y, z)),
        1 => Just(Vec3::new(0.5, 4.0, 0.25)),
        1 => Just(Vec3::new(f32::NAN, 0.0, 0.0)),
        1 => Just(Vec3::new(0.0, f32::INFINITY, 0.0)),
    ]
}

fn bits(i: &Option<Illumination>) -> Option<[u32; 8]> {
    i.map(|i| {
        [
            i.color.x.to_bits(),
            i.color.y.to_bits(),
            i.color.z.to_bits(),
            i.ultraviolet.to_bits(),
            i.to_light.x.to_bits(),
            i.to_light.y.to_bits(),
            i.to_light.z.to_bits(),
            i.distance.to_bits(),
        ]
    })
}

/// `Light::illuminate_many` against `Light::illuminate_with` at every
/// point, and the portable and the dispatched builds against both.
fn check_many<O: Occluder>(l: &Light, points: &[Vec3], occ: &O) -> Result<(), TestCaseError> {
    let mut out = vec![None; points.len()];
    l.illuminate_many(points, occ, &mut out);
    for (i, p) in points.iter().enumerate() {
        prop_assert_eq!(
            bits(&out[i]),
            bits(&l.illuminate_with(*p, occ)),
            "point {} {}",
            i,
            p
        );
    }
    for (c, chunk) in points.chunks(LANES).enumerate() {
        let lanes = PointLanes::from_points(chunk);
        let portable = l.illuminate_lanes_portable(&lanes, occ);
        let dispatched = l.illuminate_lanes(&lanes, occ);
        for i in 0..chunk.len() {
            prop_assert_eq!(
                bits(&portable.get(i)),
                bits(&out[c * LANES + i]),
                "point {} {}",
                c * LANES + i,
                chunk[i]
            );
            prop_assert_eq!(bits(&dispatched.get(i)), bits(&out[c * LANES + i]));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    /// Lights with shadow maps (the lanes' `DepthMap::visibility_lanes`),
    /// from their own window or a cheated camera, with every filter, next
    /// to ray-traced shadows and every other stage of [`any_light`].
    #[test]
    fn shadow_maps_many_is_one_by_one(
        l in any_shadowed_light(),
        points in prop::collection::vec(point(), 1..(3 * LANES + 3)),
    ) {
        check_many(&l, &points, &Slab)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    #[test]
    fn many_is_one_by_one(
        l in any_light(),
        // Not a multiple of LANES, so the last chunk is partial.
        points in prop::collection::vec(point(), 1..(3 * LANES + 3)),
    ) {
        let mut out = vec![None; points.len() + 2];
        // Past the points' end, `out` is left alone.
        let sentinel = Some(Illumination { color: Vec3::ONE, ultraviolet: 7.0, to_light: Vec3::Z, distance: 1.0 });
        out[points.len()] = sentinel;
        l.illuminate_many(&points, &lightrig::NoOcclusion, &mut out);
        for (i, p) in points.iter().enumerate() {
            let one = l.illuminate(*p);
            prop_assert_eq!(bits(&out[i]), bits(&one), "point {} {}", i, p);
        }
        prop_assert_eq!(bits(&out[points.len()]), bits(&sentinel));
        // The baseline build (the default dispatches to AVX2 where there is
        // one) gives the same.
        for (c, chunk) in points.chunks(LANES).enumerate() {
            let lanes = PointLanes::from_points(chunk);
            let portable = l.illuminate_lanes_portable(&lanes, &lightrig::NoOcclusion);
            let dispatched = l.illuminate_lanes(&lanes, &lightrig::NoOcclusion);
            for i in 0..chunk.len() {
                prop_assert_eq!(bits(&portable.get(i)), bits(&out[c * LANES + i]), "point {} {}", c * LANES + i, chunk[i]);
                prop_assert_eq!(bits(&dispatched.get(i)), bits(&out[c * LANES + i]));
            }
        }
    }
}

/// Most points of a lit cone are decided by the lanes' quick tests, some by
/// the soft edge: both kinds agree over a dense grid, and there are many of
/// each.
#[test]
fn a_dense_grid_through_a_cone() {
    let params = LightParams {
        shape: Some(ShapeParams {
            width: 0.5,
            height: 0.3,
            edges: SideEdges::symmetric(0.2, 0.1),
            ..ShapeParams::default()
        }),
        falloff: 2.0,
        max_intensity: Some(3.0),
        ..LightParams::default()
    };
    let l = Light::compile(&desc(params, true, vec![]), &[]).unwrap();
    let points: Vec<Vec3> = (0..200 * 200)
        .map(|k| {
            Vec3::new(
                (k % 200) as f32 / 50.0 - 2.0,
                0.0,
                (k / 200) as f32 / 50.0 - 2.0,
            )
        })
        .collect();
    let mut out = vec![None; points.len()];
    l.illuminate_many(&points, &lightrig::NoOcclusion, &mut out);
    let (mut full, mut edge) = (0, 0);
    for (p, o) in points.iter().zip(&out) {
        assert_eq!(bits(o), bits(&l.illuminate(*p)), "at {p}");
        if let Some(i) = o {
            let c = i.color.x * i.distance * i.distance;
            if c > 0.999 {
                full += 1;
            } else {
                edge += 1;
            }
        }
    }
    assert!(
        full > 1000 && edge > 1000,
        "{full} full, {edge} in the edge"
    );
}

/// A shapeless light (it fills all of space, also behind and above the
/// apex) with a card and a cheated card, over a grid of points around
/// both: every point agrees, and the cards really block (some points are
/// dimmed by each, some are not, and some lie beyond the light, where the
/// card is behind the source).
#[test]
fn blockers_on_a_dense_grid() {
    let params = LightParams {
        shape: None,
        ..LightParams::default()
    };
    let cards = [
        card("card", BlockerSource::Light),
        card(
            "cheated",
            BlockerSource::Direction(Vec3::new(0.3, -1.0, 0.1)),
        ),
    ];
    let names = vec!["card".to_string(), "cheated".to_string()];
    let l = Light::compile(&desc(params, true, names), &cards).unwrap();
    let n = 40;
    let points: Vec<Vec3> = (0..n * n * n)
        .map(|k| {
            let (i, j, m) = (k % n, (k / n) % n, k / (n * n));
            Vec3::new(
                i as f32 / n as f32 * 4.0 - 2.0,
                j as f32 / n as f32 * 10.0 - 1.0,
                m as f32 / n as f32 * 4.0 - 2.0,
            )
        })
        .collect();
    let mut out = vec![None; points.len()];
    l.illuminate_many(&points, &lightrig::NoOcclusion, &mut out);
    let mut dimmed = 0;
    for (p, o) in points.iter().zip(&out) {
        let one = l.illuminate(*p);
        assert_eq!(bits(o), bits(&one), "at {p}");
        if one.is_some_and(|i| i.color.x < 0.999 * i.color.z) {
            dimmed += 1;
        }
    }
    let lit = out.iter().flatten().count();
    assert!(
        dimmed > 100 && lit > dimmed + 1000,
        "{dimmed} dimmed of {lit}"
    );
}

/// Half of space in shadow for the ray-traced shadow: the points with
/// world x > 0.3 see a quarter of the light.
struct Slab;

impl Occluder for Slab {
    fn visibility(&self, _shadow: usize, p: Vec3, _target: ShadowTarget) -> f32 {
        if p.x > 0.3 {
            0.25
        } else {
            1.0
        }
    }
}

/// The stages the lanes run per lane with the scalar code — a cookie, a
/// slide, color noise and a ray-traced shadow — and a shadow map (looked
/// up in lanes), after the cut, a sheared shape and a card, before the
/// falloff and the beam: every
/// point of a grid agrees bit for bit, and each stage really acts (its
/// probe factor is below 1 at some lit points, so a stage the lanes
/// skipped would show).
#[test]
fn textures_and_shadows_on_a_dense_grid() {
    let dir = tempfile::tempdir().unwrap();
    // A checkerboard of 2-texel squares, gray and white, in RGB: a cookie
    // (its luminance) and a slide (its color).
    let file = dir.path().join("checker.png");
    image::RgbImage::from_fn(16, 16, |x, y| {
        if (x / 2 + y / 2) % 2 == 0 {
            image::Rgb([255, 255, 255])
        } else {
            image::Rgb([64, 128, 255])
        }
    })
    .save(&file)
    .unwrap();
    let texture = |name: &str, kind: TextureKind| TextureDesc {
        intensity: 0.8,
        ..common::texture(name, kind)
    };
    let textures = [
        texture(
            "cookie",
            TextureKind::Cookie {
                file: file.clone(),
                channel: Channel::Luminance,
                invert: false,
            },
        ),
        texture("slide", TextureKind::Slide { file }),
        texture(
            "noise",
            TextureKind::Noise {
                amplitude: 0.5,
                frequency: 3.0,
                offset: Vec2::ZERO,
                octaves: 2,
                seed: 7,
                mode: NoiseMode::Color,
            },
        ),
    ];
    let shadow = |name: &str, method| common::shadow(name, method, 0.9, Vec3::new(0.0, 0.2, 0.4));
    let shadows = [
        shadow(
            "map",
            ShadowMethod::Map {
                resolution: 32,
                blur: 0.01,
                samples: 4,
                bias: 0.01,
                slope_bias: 0.0,
                file: None,
                save: None,
            },
        ),
        shadow(
            "traced",
            ShadowMethod::Raytraced {
                soft_radius: 0.0,
                samples: 1,
                bias: 1e-3,
            },
        ),
    ];
    let params = LightParams {
        shape: Some(ShapeParams {
            width: 0.6,
            height: 0.4,
            edges: SideEdges::symmetric(0.2, 0.1),
            roundness: 0.6,
            shear: Vec2::new(0.05, -0.1),
            ..ShapeParams::default()
        }),
        cut: CutParams {
            cutoff: Some(4.5),
            cutoff_edge: 1.0,
            ..CutParams::default()
        },
        falloff: 2.0,
        max_intensity: Some(3.0),
        beam_distribution: 1.0,
        ..LightParams::default()
    };
    let mut light = desc(params, true, vec!["card".into()]);
    light.textures = vec!["cookie".into(), "slide".into(), "noise".into()];
    light.shadows = vec!["map".into(), "traced".into()];
    // The map: an occluder 2 units from the light over the window's
    // lower-left quarter.
    let window = lightrig::window_frame(&light).unwrap();
    let map = DepthMap::from_fn(window, 32, 32, |x, y| {
        if x < 16 && y >= 16 {
            2.0
        } else {
            f32::INFINITY
        }
    })
    .unwrap();
    let maps = [Some(Arc::new(map)), None];
    let cache = ImageCache::new();
    let cards = [card("card", BlockerSource::Light)];
    let l = Light::compile_with(
        &light,
        &Resources {
            blockers: &cards,
            textures: &textures,
            shadows: &shadows,
            maps: &maps,
            images: Some(&cache),
            shadow_origins: &[],
        },
    )
    .unwrap();
    assert_eq!(l.stage_count(), 10);
    let n = 120;
    let points: Vec<Vec3> = (0..n * n)
        .map(|k| {
            let (i, j) = (k % n, k / n);
            Vec3::new(
                i as f32 / n as f32 * 6.0 - 3.0,
                (i + j) as f32 * 0.003,
                j as f32 / n as f32 * 6.0 - 3.0,
            )
        })
        .collect();
    let mut out = vec![None; points.len()];
    l.illuminate_many(&points, &Slab, &mut out);
    let mut dimmed = [0usize; 5];
    for (p, o) in points.iter().zip(&out) {
        let one = l.illuminate_with(*p, &Slab);
        assert_eq!(bits(o), bits(&one), "at {p}");
        if one.is_some() {
            let f = l.probe_with(*p, &Slab).factors;
            for (count, below) in dimmed.iter_mut().zip([
                f.cookies < 0.999,
                f.slides.min_element() < 0.999,
                f.noise.min_element() < 0.999,
                f.shadow.min_element() < 0.3,
                f.shadow.min_element() < 0.999 && f.shadow.min_element() >= 0.3,
            ]) {
                *count += usize::from(below);
            }
        }
    }
    let lit = out.iter().flatten().count();
    assert!(lit > 2000, "{lit} lit");
    assert!(dimmed.iter().all(|&c| c > 50), "{dimmed:?} of {lit}");
}

/// An occluder that lets a fixed fraction through everywhere.
struct Constant(f32);

impl Occluder for Constant {
    fn visibility(&self, _shadow: usize, _p: Vec3, _target: ShadowTarget) -> f32 {
        self.0
    }
}

/// `illuminate_lanes_each`: each lane's ray-traced shadow is answered by
/// that lane's own occluder, so lane `i` is `illuminate_with(p_i, occ_i)`
/// (each lane a different visibility, which a shared occluder could not
/// give), bit for bit.
#[test]
fn each_lane_asks_its_own_occluder() {
    let shadows = [common::shadow(
        "traced",
        ShadowMethod::Raytraced {
            soft_radius: 0.0,
            samples: 1,
            bias: 1e-3,
        },
        1.0,
        Vec3::ZERO,
    )];
    let mut light = desc(LightParams::default(), true, vec![]);
    light.shadows = vec!["traced".into()];
    let l = Light::compile_with(
        &light,
        &Resources {
            shadows: &shadows,
            ..Resources::blockers(&[])
        },
    )
    .unwrap();
    let occluders: Vec<Constant> = (0..LANES).map(|i| Constant(i as f32 / 7.0)).collect();
    let refs: [&Constant; LANES] = std::array::from_fn(|i| &occluders[i]);
    // Points on the light's axis (down from the default placement), all lit.
    let points: Vec<Vec3> = (0..LANES)
        .map(|i| {
            let f = lightrig::window_frame(&light).unwrap();
            f.origin() + f.axis() * (1.0 + i as f32 * 0.25)
        })
        .collect();
    let lanes = l.illuminate_lanes_each(&PointLanes::from_points(&points), &refs);
    let mut seen = Vec::new();
    for (i, p) in points.iter().enumerate() {
        let one = l.illuminate_with(*p, refs[i]);
        assert_eq!(bits(&lanes.get(i)), bits(&one), "lane {i}");
        seen.push(one.map_or(0.0, |il| il.color.x));
    }
    // Lane 0 sees nothing, lane 7 everything, and the rest in between, in order.
    assert!(lanes.get(0).is_none() && lanes.get(LANES - 1).is_some());
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
}
