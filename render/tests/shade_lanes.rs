//! `Material::shade_lanes` (8 points per call, SIMD lanes) against
//! `Material::shade` (one point, glam's scalar arithmetic): the same bits
//! in every shaded lane (any NaN for a NaN) and `0.0` in every other, in
//! the dispatched build (AVX2 where the processor has it) and the portable
//! one. The draws cover unit normals and view vectors in general position
//! and on the axes with signed zeros, views at grazing (`n · v` near 0),
//! lights from the mirror direction, at grazing, from behind, and at
//! `l = -v` (the half vector degenerates to zero), non-finite colors and
//! directions, every term of the material switched on and off (`ks = 0`,
//! tiny roughness, a light without specular, fluorescence with and without
//! ultraviolet), a response to the light's id (a gain, a tint, none, and
//! one that is zero), and partial masks with unlit lanes.

use glam::Vec3;
use lightrig::{Illumination, IlluminationLanes, Light, LightDesc, LightParams, Placement};
use lightrig_render::shade::{Material, LANES};
use proptest::prelude::*;
use rig::LightResponse;
use std::f32::consts::TAU;

/// A bit per lane.
const ALL: u32 = (1 << LANES) - 1;

/// A uniform `f32` in `[lo, hi]` drawn through an integer (proptest's own
/// float-range sampler can trip a debug assertion on some seeds).
fn span(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    const STEPS: u32 = 1 << 20;
    (0u32..=STEPS).prop_map(move |i| lo + (hi - lo) * (i as f32 / STEPS as f32))
}

/// A unit vector, uniform on the sphere (no rejection).
fn sphere() -> impl Strategy<Value = Vec3> {
    (span(-1.0, 1.0), span(0.0, TAU)).prop_map(|(z, phi)| {
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

/// `±X`, `±Y` or `±Z` with each zero component `+0.0` or `-0.0`.
fn axis() -> impl Strategy<Value = Vec3> {
    (0usize..3, prop::bool::ANY, 0u8..4).prop_map(|(a, negative, zeros)| {
        let mut c = [0.0f32; 3];
        c[a] = if negative { -1.0 } else { 1.0 };
        let mut z = zeros;
        for (k, c) in c.iter_mut().enumerate() {
            if k != a {
                if z & 1 == 1 {
                    *c = -0.0;
                }
                z >>= 1;
            }
        }
        Vec3::from_array(c)
    })
}

/// A unit vector: on the sphere mostly, on an axis sometimes.
fn unit() -> impl Strategy<Value = Vec3> {
    prop_oneof![4 => sphere(), 1 => axis()]
}

/// A unit vector in the tangent plane of unit `n`, at angle `phi`.
fn tangent(n: Vec3, phi: f32) -> Vec3 {
    let (a, b) = n.any_orthonormal_pair();
    a * phi.cos() + b * phi.sin()
}

/// A channel of light: mostly in `[0, 3]`, sometimes a zero of either sign
/// or not finite.
fn channel() -> impl Strategy<Value = f32> {
    prop_oneof![
        24 => span(0.0, 3.0),
        3 => Just(0.0f32),
        3 => Just(-0.0f32),
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
    ]
}

/// One point's inputs: the normal, the view vector, and what the light
/// delivers there.
#[derive(Clone, Copy, Debug)]
struct Point {
    n: Vec3,
    v: Vec3,
    illumination: Illumination,
}

fn point() -> impl Strategy<Value = Point> {
    (
        unit(),
        (0u8..5, unit(), span(0.0, TAU), prop_oneof![Just(0.0f32), Just(1e-7), Just(-1e-7), Just(1e-4), span(-0.01, 0.01)]),
        (0u8..9, unit(), span(0.0, TAU), prop_oneof![Just(0.0f32), Just(1e-7), Just(-1e-6), span(-0.05, 0.05)]),
        (channel(), channel(), channel()),
        prop_oneof![3 => Just(0.0f32), 3 => span(0.0, 2.0), 1 => Just(-0.0f32), 1 => Just(f32::NAN)],
        prop_oneof![12 => Just(false), 1 => Just(true)],
    )
        .prop_map(
            |(n, (view, rv, vphi, ve), (to, rl, lphi, le), (r, g, b), ultraviolet, nan)| {
                // The view: face-forwarded, grazing, along n, or from behind.
                let face = |w: Vec3| if n.dot(w) < 0.0 { -w } else { w };
                let v = match view {
                    0 | 1 => face(rv),
                    2 => (tangent(n, vphi) + ve * n).normalize(),
                    3 => n,
                    _ => rv,
                };
                let grazing = (tangent(n, lphi) + le * n).normalize();
                let l = match to {
                    0 | 1 => rl,
                    2 => -v,
                    3 => v,
                    // The mirror direction: H along n.
                    4 => (2.0 * n.dot(v) * n - v).normalize_or_zero(),
                    5 => grazing,
                    6 => -face(rl),
                    7 => n,
                    // Nearly -v: a half vector of almost no length.
                    _ => (-v + le * 1e-3 * rl).normalize_or_zero(),
                };
                let mut p = Point {
                    n,
                    v,
                    illumination: Illumination {
                        color: Vec3::new(r, g, b),
                        ultraviolet,
                        to_light: l,
                        distance: 1.0,
                    },
                };
                if nan {
                    // A direction that is not finite.
                    match to % 3 {
                        0 => p.n.y = f32::NAN,
                        1 => p.v.x = f32::NAN,
                        _ => p.illumination.to_light.z = f32::NAN,
                    }
                }
                p
            },
        )
}

/// `Ka`, `Kd` or `Ks`: in `[0, 1]`, or a zero of either sign.
fn coefficient() -> impl Strategy<Value = f32> {
    prop_oneof![2 => Just(0.0f32), 1 => Just(-0.0f32), 6 => span(0.0, 1.0)]
}

fn color() -> impl Strategy<Value = Vec3> {
    (span(0.0, 1.0), span(0.0, 1.0), span(0.0, 1.0)).prop_map(|(r, g, b)| Vec3::new(r, g, b))
}

/// A material: any of its terms off or on, roughness from 1 down to the
/// smallest float, with or without fluorescence and a response to light
/// ids (of `id`, the light's: a gain, a tint, zero, or another id's).
fn material(id: i64) -> impl Strategy<Value = Material> {
    (
        (color(), coefficient(), coefficient(), coefficient()),
        prop_oneof![
            4 => span(0.001, 1.0),
            1 => Just(1.0f32),
            1 => Just(0.5f32),
            1 => Just(1.0f32 / 3.0),
            1 => Just(1e-4f32),
            1 => Just(f32::MIN_POSITIVE),
            1 => Just(1e30f32),
        ],
        color(),
        prop_oneof![Just(Vec3::ZERO), color().prop_map(|c| 2.0 * c)],
        (0u8..9, span(0.0, 3.0), color()),
    )
        .prop_map(
            move |(
                (c, ka, kd, ks),
                roughness,
                specular_color,
                fluorescence,
                (rule, gain, tint),
            )| {
                let mut response = LightResponse::default();
                match rule {
                    0..=2 => {}
                    3 | 4 => {
                        response.gain.insert(id, gain);
                    }
                    5 => {
                        response.tint.insert(id, tint);
                        response.gain.insert(id + 1, 0.0);
                    }
                    6 => response.only = Some(vec![id + 1]),
                    7 => {
                        response.gain.insert(id, 0.0);
                    }
                    _ => {
                        response.only = Some(vec![id, id + 2]);
                        response.tint.insert(id, tint);
                        response.gain.insert(id, gain);
                    }
                }
                Material {
                    color: c,
                    ka,
                    kd,
                    ks,
                    exponent: 1.0 / roughness.max(f32::MIN_POSITIVE),
                    specular_color,
                    fluorescence,
                    light_response: (!response.is_identity()).then(|| Box::new(response)),
                }
            },
        )
}

/// A shapeless light with effect scales `(a, d, s)` and id `id`.
fn light(a: f32, d: f32, s: f32, id: i64) -> Light {
    let desc = LightDesc {
        name: "l".into(),
        enabled: true,
        params: LightParams {
            placement: Placement::LookAt {
                from: Vec3::new(0.0, 1.0, 0.0),
                to: Vec3::ZERO,
                up: Vec3::Z,
            },
            ..LightParams::default()
        },
        include: vec!["*".into()],
        ..LightDesc::default()
    };
    let mut light = Light::compile(&desc, &[]).unwrap();
    light.ambient = a;
    light.diffuse = d;
    light.specular = s;
    light.id = id;
    light
}

fn scale() -> impl Strategy<Value = f32> {
    prop_oneof![1 => Just(0.0f32), 3 => span(0.0, 2.0)]
}

/// The lanes of `points` as `Light::illuminate_lanes` would give them, lit
/// where `lit` has a bit; unlit lanes hold `points`' values or, with
/// `garbage`, NaN.
fn lanes(points: &[Point; LANES], lit: u32, garbage: bool) -> IlluminationLanes {
    let mut il = IlluminationLanes {
        lit,
        ..IlluminationLanes::default()
    };
    for (i, p) in points.iter().enumerate() {
        let mut q = p.illumination;
        if lit >> i & 1 == 0 && garbage {
            q.color = Vec3::NAN;
            q.ultraviolet = f32::NAN;
            q.to_light = Vec3::NAN;
        }
        for k in 0..3 {
            il.color[k][i] = q.color[k];
            il.to_light[k][i] = q.to_light[k];
        }
        il.ultraviolet[i] = q.ultraviolet;
        il.distance[i] = q.distance;
    }
    il
}

/// The same `f32` bit for bit, or NaN both.
fn same(a: f32, b: f32) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Every lane of both builds against `Material::shade`.
fn check(
    m: &Material,
    l: &Light,
    points: &[Point; LANES],
    lit: u32,
    mask: u32,
    garbage: bool,
) -> Result<(), TestCaseError> {
    let il = lanes(points, lit, garbage);
    let n: [[f32; LANES]; 3] = std::array::from_fn(|k| std::array::from_fn(|i| points[i].n[k]));
    let v: [[f32; LANES]; 3] = std::array::from_fn(|k| std::array::from_fn(|i| points[i].v[k]));
    for (build, out) in [
        ("dispatched", m.shade_lanes(l, &il, mask, &n, &v)),
        ("portable", m.shade_lanes_portable(l, &il, mask, &n, &v)),
    ] {
        for (i, p) in points.iter().enumerate() {
            let expected = if (mask & lit) >> i & 1 == 1 {
                m.shade(l, &p.illumination, p.n, p.v)
            } else {
                Vec3::ZERO
            };
            let got = Vec3::new(out[0][i], out[1][i], out[2][i]);
            for k in 0..3 {
                prop_assert!(
                    same(got[k], expected[k]),
                    "{} build, lane {}, channel {}: {:?} ({:#x}) vs shade's {:?} ({:#x}); point {:?}",
                    build,
                    i,
                    k,
                    got[k],
                    got[k].to_bits(),
                    expected[k],
                    expected[k].to_bits(),
                    p
                );
            }
        }
    }
    Ok(())
}

fn masks() -> impl Strategy<Value = u32> {
    prop_oneof![1 => Just(ALL), 1 => Just(0u32), 4 => 0..=ALL]
}

proptest! {
    #[test]
    fn lanes_are_shade_bit_for_bit(
        (id, m) in (0i64..3).prop_flat_map(|id| (Just(id), material(id))),
        (a, d, s) in (scale(), scale(), scale()),
        points in prop::array::uniform8(point()),
        lit in masks(),
        mask in masks(),
        garbage in prop::bool::ANY,
    ) {
        check(&m, &light(a, d, s, id), &points, lit, mask, garbage)?;
    }

    /// Every lane shaded, with the light's specular and diffuse on, so most
    /// lanes have a lobe to raise (`powf`) and glow when they can.
    #[test]
    fn every_lane_lit_with_highlights(
        (id, m) in (0i64..3).prop_flat_map(|id| (Just(id), material(id))),
        (a, d, s) in (scale(), span(0.1, 2.0), span(0.1, 2.0)),
        points in prop::array::uniform8(point()),
    ) {
        let m = Material { ks: m.ks.max(0.25), ..m };
        check(&m, &light(a, d, s, id), &points, ALL, ALL, false)?;
    }
}

/// The draws reach what they are meant to: among the shaded lanes of 2048
/// draws (fixed seed), enough with a specular lobe, with a degenerate half
/// vector under a lobe, with glow, with a zero response, and with NaN.
#[test]
fn draws_cover_the_cases() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let strategy = (
        (0i64..3).prop_flat_map(|id| (Just(id), material(id))),
        (scale(), scale(), scale()),
        prop::array::uniform8(point()),
        masks(),
        masks(),
    );
    let mut runner = TestRunner::deterministic();
    let (mut shaded, mut lobe, mut degenerate, mut glow, mut silenced, mut nan) =
        (0, 0, 0, 0, 0, 0);
    for _ in 0..2048 {
        let ((id, m), (_, d, s), points, lit, mask) =
            strategy.new_tree(&mut runner).unwrap().current();
        for (i, p) in points.iter().enumerate() {
            if (lit & mask) >> i & 1 == 0 {
                continue;
            }
            shaded += 1;
            let il = p.illumination;
            if m.response(id) == Vec3::ZERO {
                silenced += 1;
                continue;
            }
            if m.ks > 0.0 && s > 0.0 && p.n.dot(il.to_light) > 0.0 {
                lobe += 1;
                if (il.to_light + p.v).length_squared() < 1e-12 {
                    degenerate += 1;
                }
            }
            if il.ultraviolet > 0.0 && m.fluorescence != Vec3::ZERO && d > 0.0 {
                glow += 1;
            }
            if m.shade(&light(0.5, d, s, id), &il, p.n, p.v).is_nan() {
                nan += 1;
            }
        }
    }
    eprintln!("{shaded} shaded lanes: {lobe} with a lobe ({degenerate} degenerate), {glow} glowing, {silenced} silenced, {nan} NaN");
    assert!(shaded > 2048 * 3 / 2, "{shaded}");
    assert!(lobe * 8 > shaded, "{lobe} of {shaded}");
    assert!(degenerate > 20, "{degenerate}");
    assert!(glow * 20 > shaded, "{glow} of {shaded}");
    assert!(silenced * 20 > shaded, "{silenced} of {shaded}");
    assert!(nan * 50 > shaded, "{nan} of {shaded}");
}

/// Signed zeros and the degenerate half vector, by hand: every lane on the
/// axes, with `l = -v` (H = 0, lobe `0^e`) and `n · l = -0.0`.
#[test]
fn axes_and_degenerate_half_vectors() {
    let axes = [
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(-0.0, 1.0, -0.0),
        Vec3::new(0.0, -0.0, -1.0),
        Vec3::new(-1.0, -0.0, 0.0),
        Vec3::new(-0.0, -1.0, -0.0),
        Vec3::new(0.0, 0.0, 1.0),
    ];
    let m = Material {
        color: Vec3::new(0.5, 0.25, 1.0),
        ka: 0.0,
        kd: 1.0,
        ks: 1.0,
        exponent: 3.0,
        specular_color: Vec3::ONE,
        fluorescence: Vec3::new(0.0, 1.0, 0.5),
        light_response: None,
    };
    let l = light(0.0, 1.0, 1.0, 0);
    let mut points = Vec::new();
    for &n in &axes {
        for &v in &axes {
            for &to in &axes {
                for (to, ultraviolet) in [(to, 0.5), (-v, 0.0), (to, 0.0), (-v, 0.5)] {
                    points.push(Point {
                        n,
                        v,
                        illumination: Illumination {
                            color: Vec3::new(1.0, -0.0, 0.0),
                            ultraviolet,
                            to_light: to,
                            distance: 1.0,
                        },
                    });
                }
            }
        }
    }
    for chunk in points.chunks_exact(LANES) {
        let chunk: [Point; LANES] = chunk.try_into().unwrap();
        check(&m, &l, &chunk, ALL, ALL, false).unwrap();
    }
}
