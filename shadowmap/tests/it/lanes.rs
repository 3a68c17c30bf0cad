//! `DepthMap::visibility_lanes` (8 points per call, SIMD lanes) against
//! `DepthMap::visibility_clamped` (one point): the same bits in every live
//! lane, over maps with holes, steps, extreme depths and edges, every
//! filter setting, both projections, points inside and outside the window,
//! behind the apex and not finite; and `shadow_factor_lanes` against
//! `shadow_factor`.

use glam::{Vec2, Vec3};
use projector::{Frame, Projection};
use proptest::prelude::*;
use shadowmap::{shadow_factor, shadow_factor_lanes, DepthMap, ShadowFilter, LANES};

/// A uniform `f32` in `[lo, hi]` drawn through an integer (proptest's own
/// float ranges can trip a debug assertion on some seeds).
fn span(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    const STEPS: u32 = 1 << 20;
    (0u32..=STEPS).prop_map(move |i| lo + (hi - lo) * (i as f32 / STEPS as f32))
}

/// A frame above the origin looking down, tilted and rolled at random,
/// perspective or parallel, with a random window and shear.
fn frame() -> impl Strategy<Value = Frame> {
    (
        prop::bool::ANY,
        (span(-3.0, 3.0), span(6.0, 12.0), span(-3.0, 3.0)),
        (span(-2.0, 2.0), span(-2.0, 2.0)),
        span(-1.0, 1.0),
        (span(0.1, 2.0), span(0.1, 2.0)),
        (span(-0.5, 0.5), span(-0.5, 0.5)),
    )
        .prop_map(
            |(parallel, (fx, fy, fz), (tx, tz), roll, (hx, hy), (sx, sy))| {
                let projection = if parallel {
                    Projection::Parallel
                } else {
                    Projection::Perspective
                };
                let up = Vec3::new(roll, 0.0, -1.0);
                Frame::look_at(Vec3::new(fx, fy, fz), Vec3::new(tx, 0.0, tz), up)
                    .unwrap()
                    .with_window(projection, Vec2::new(hx, hy))
                    .unwrap()
                    .with_shear(Vec2::new(sx, sy))
            },
        )
}

/// A depth: mostly a surface between 3 and 12 frame units, some holes
/// (seeing nothing), a flat step, and now and then an extreme value
/// (whose differences overflow to infinity in the slope).
fn depth() -> impl Strategy<Value = f32> {
    prop_oneof![
        12 => span(3.0, 12.0),
        3 => Just(f32::INFINITY),
        2 => Just(6.0f32),
        1 => Just(f32::MAX),
        1 => Just(-f32::MAX),
        1 => Just(f32::NEG_INFINITY),
        1 => span(-20.0, 3.0),
    ]
}

/// A map of 1 to 48 texels a side (so some have no inside at all) of
/// [`depth`]s.
fn map() -> impl Strategy<Value = DepthMap> {
    (frame(), 1u32..48, 1u32..48).prop_flat_map(|(frame, w, h)| {
        proptest::collection::vec(depth(), (w * h) as usize)
            .prop_map(move |depths| DepthMap::new(frame, w, h, depths).unwrap())
    })
}

/// Any filter, clamped: often sharp (blur 0 or one sample) or a few texels
/// wide, sometimes as wide as the map, with or without either bias.
fn filter() -> impl Strategy<Value = ShadowFilter> {
    let blur = prop_oneof![
        2 => Just(0.0f32),
        4 => span(0.0, 0.1),
        1 => span(0.0, 1.5),
        1 => Just(f32::NAN),
    ];
    let samples = prop_oneof![Just(1u32), Just(4), Just(16), 0u32..300];
    let bias = prop_oneof![Just(0.0f32), span(0.0, 0.5), span(-1.0, 0.0)];
    let slope = prop_oneof![
        Just(0.0f32),
        Just(1.5f32),
        span(0.0, 3.0),
        Just(f32::INFINITY)
    ];
    (blur, samples, bias, slope).prop_map(|(blur, samples, bias, slope_bias)| {
        ShadowFilter {
            blur,
            samples,
            bias,
            slope_bias,
        }
        .clamped()
    })
}

/// Where a point is drawn: through the window (texture coordinates, a
/// little beyond it too) at a depth near the map's, or anywhere, or at
/// the apex, or not finite.
#[derive(Clone, Copy, Debug)]
enum Where {
    Window(Vec2, f32),
    World(Vec3),
    Apex,
    Behind(Vec2),
    Fixed(Vec3),
}

fn point() -> impl Strategy<Value = Where> {
    prop_oneof![
        12 => ((span(-0.3, 1.3), span(-0.3, 1.3)), span(0.5, 14.0))
            .prop_map(|((s, t), d)| Where::Window(Vec2::new(s, t), d)),
        3 => (span(-20.0, 20.0), span(-5.0, 20.0), span(-20.0, 20.0))
            .prop_map(|(x, y, z)| Where::World(Vec3::new(x, y, z))),
        1 => Just(Where::Apex),
        1 => (span(0.0, 1.0), span(0.0, 1.0)).prop_map(|(s, t)| Where::Behind(Vec2::new(s, t))),
        1 => prop_oneof![
            Just(Vec3::new(f32::NAN, 0.0, 0.0)),
            Just(Vec3::new(0.0, f32::INFINITY, 0.0)),
            Just(Vec3::new(0.0, 0.0, f32::NEG_INFINITY)),
            Just(Vec3::new(3e38, -3e38, 3e38)),
            Just(Vec3::new(1e30, 5.0, -1e30)),
        ]
        .prop_map(Where::Fixed),
    ]
}

fn place(frame: &Frame, w: Where) -> Vec3 {
    match w {
        Where::Window(st, d) => frame.unproject(st, d),
        Where::World(p) | Where::Fixed(p) => p,
        Where::Apex => frame.origin(),
        Where::Behind(st) => match frame.projection() {
            Projection::Perspective => frame.origin() - (frame.unproject(st, 1.0) - frame.origin()),
            Projection::Parallel => frame.unproject(st, -3.0),
        },
    }
}

/// The bits of a visibility, every NaN the same.
fn bits(v: f32) -> u32 {
    if v.is_nan() {
        f32::NAN.to_bits()
    } else {
        v.to_bits()
    }
}

/// Checks every live lane of one call against `visibility_clamped`.
fn check(map: &DepthMap, points: &[Vec3; LANES], live: u32, f: &ShadowFilter) {
    let x = points.map(|p| p.x);
    let y = points.map(|p| p.y);
    let z = points.map(|p| p.z);
    let lanes = map.visibility_lanes(&x, &y, &z, live, f);
    for (i, p) in points.iter().enumerate() {
        if live >> i & 1 == 1 {
            let one = map.visibility_clamped(*p, f);
            assert_eq!(bits(lanes[i]), bits(one), "lane {i} at {p}, {f:?}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    #[test]
    fn lanes_are_one_by_one(
        map in map(),
        wheres in prop::array::uniform8(point()),
        f in filter(),
        live in prop_oneof![Just(u32::MAX), Just(0xffu32), any::<u32>()],
    ) {
        let points = wheres.map(|w| place(map.frame(), w));
        check(&map, &points, live, &f);
    }

    /// Unclamped filters of finite fields give unspecified values, in
    /// lanes and in `visibility_clamped`, but never a panic (a negative
    /// blur once let a footprint over the edge of a small map pass
    /// `visibility_clamped`'s test for a footprint inside; it is now a
    /// single tap).
    #[test]
    fn unclamped_filters_do_not_panic(
        map in map(),
        wheres in prop::array::uniform8(point()),
        blur in prop_oneof![span(-2.0, 2.0), Just(-1e9f32), Just(1e9f32)],
        samples in 0u32..400,
        bias in span(-2.0, 2.0),
        slope_bias in span(-2.0, 2.0),
    ) {
        let points = wheres.map(|w| place(map.frame(), w));
        let f = ShadowFilter { blur, samples, bias, slope_bias };
        let _ = map.visibility_lanes(&points.map(|p| p.x), &points.map(|p| p.y), &points.map(|p| p.z), u32::MAX, &f);
        for p in points {
            let _ = map.visibility_clamped(p, &f);
        }
    }

    #[test]
    fn shadow_factor_lanes_is_shadow_factor(
        v in prop::array::uniform8(prop_oneof![
            4 => span(0.0, 1.0), 1 => span(-2.0, 3.0), 1 => Just(f32::NAN),
            1 => Just(f32::INFINITY), 1 => Just(0.0f32), 1 => Just(1.0f32),
        ]),
        density in prop_oneof![span(0.0, 1.0), span(-1.0, 2.0), Just(f32::NAN), Just(1.0f32)],
        color in (span(-0.5, 1.5), span(0.0, 1.0), span(0.0, 1.0)),
    ) {
        let color = Vec3::new(color.0, color.1, color.2);
        let lanes = shadow_factor_lanes(&v, density, color);
        for (i, &v) in v.iter().enumerate() {
            let one = shadow_factor(v, density, color);
            for (c, one) in one.to_array().into_iter().enumerate() {
                prop_assert_eq!(bits(lanes[c][i]), bits(one), "lane {} channel {}", i, c);
            }
        }
    }
}

/// A 1024² map of a rippled occluder (the bench's) read with the peers
/// key's filter (a footprint half a texel wide, 4 taps, constant and
/// slope-scaled bias) and others, over a dense grid of points through the
/// window in front of, on and behind it: every point agrees, most are
/// inside the map (the lanes' own path) and many lie in the penumbra, so a
/// wrong tap, bias or weight would show.
#[test]
fn a_dense_grid_under_a_rippled_occluder() {
    let frame = Frame::look_at(Vec3::new(0.0, 10.0, 0.0), Vec3::ZERO, -Vec3::Z)
        .unwrap()
        .with_window(Projection::Perspective, Vec2::splat(0.6))
        .unwrap();
    let size = 1024;
    let map = DepthMap::from_fn(frame, size, size, |x, y| {
        let (_, dir) = DepthMap::pixel_ray(&frame, size, size, x, y);
        let l = frame.dir_to_local(dir);
        8.0 + 0.5 * (l.x * 23.0).sin() * (l.y * 17.0).cos()
    })
    .unwrap();
    let filters = [
        ShadowFilter {
            blur: 0.0005,
            samples: 4,
            bias: 0.01,
            ..ShadowFilter::default()
        },
        ShadowFilter {
            blur: 0.004,
            samples: 16,
            bias: 1e-3,
            ..ShadowFilter::default()
        },
        ShadowFilter {
            blur: 0.0,
            samples: 1,
            bias: 0.01,
            slope_bias: 0.0,
        },
    ];
    let n = 128;
    for f in filters.map(|f| f.clamped()) {
        let mut penumbra = 0;
        for k in 0..n * n / LANES {
            let points: [Vec3; LANES] = std::array::from_fn(|i| {
                let k = k * LANES + i;
                let (s, t) = ((k % n) as f32 / n as f32, (k / n) as f32 / n as f32);
                // Depths 7.2 to 8.8: in front of, on and behind the ripples.
                let d = 7.2 + 1.6 * ((k * 7919) % 1000) as f32 / 1000.0;
                frame.unproject(Vec2::new(s * 1.1 - 0.05, t * 1.1 - 0.05), d)
            });
            check(&map, &points, u32::MAX, &f);
            for p in points {
                let v = map.visibility_clamped(p, &f);
                penumbra += usize::from(v > 0.0 && v < 1.0);
            }
        }
        assert!(penumbra > 50, "{f:?}: {penumbra} points in the penumbra");
    }
}
