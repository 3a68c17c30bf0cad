//! `Superellipse::clip` decides most points before, and instead of, the
//! straightforward `soft_clip`; it must give the same bits everywhere.

use glam::Vec2;
use proptest::prelude::*;
use superellipse::{soft_clip, Superellipse};

use crate::common::{curve, curve_point, edges, roundness, shape, signs};

/// `soft_clip` with the outer radii of `p`'s quadrant: the reference.
fn reference(s: &Superellipse, p: Vec2) -> f32 {
    soft_clip(p, s.inner(), s.outer_for(p), s.roundness(), s.curve())
}

/// Shapes with zero inner radii too (a segment or a point inside the
/// edge), which the quick tests must leave to the full computation.
fn any_shape() -> impl Strategy<Value = Superellipse> {
    prop_oneof![
        4 => shape(),
        1 => (
            prop_oneof![Just(0.0f32), 0.05f32..5.0],
            prop_oneof![Just(0.0f32), 0.05f32..5.0],
            edges(),
            roundness(),
            curve()
        )
            .prop_filter_map("outer radius zero", |(w, h, e, d, c)| {
                Superellipse::new(w, h, e, d, c).ok()
            }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4096))]

    /// Anywhere, and in particular near the inner and outer curves, where
    /// the quick tests' margin matters, and on the axes.
    #[test]
    fn clip_is_soft_clip(
        s in any_shape(),
        sign in signs(),
        phi in 0.0f32..=std::f32::consts::FRAC_PI_2,
        lambda in prop_oneof![
            0.0f32..2.0,
            0.999f32..1.001,
            0.99999f32..1.00001,
        ],
        on_outer in any::<bool>(),
        axis in 0u8..4,
        xy in (-10.0f32..10.0, -10.0f32..10.0),
    ) {
        let radii = if on_outer { s.outer_for(sign) } else { s.inner() };
        let on = sign * curve_point(radii.x, radii.y, s.roundness(), phi) * lambda;
        let p = match axis {
            0 => on,
            1 => Vec2::new(on.x, 0.0),
            2 => Vec2::new(0.0, on.y),
            _ => Vec2::new(xy.0, xy.1),
        };
        let (fast, slow) = (s.clip(p), reference(&s, p));
        prop_assert_eq!(fast.to_bits(), slow.to_bits(), "at {} for {:?}: {} vs {}", p, s, fast, slow);
    }
}

#[test]
fn special_points_are_soft_clip() {
    let nan = f32::NAN;
    let inf = f32::INFINITY;
    for d in [0.0, 0.3, 1.0] {
        for (w, h) in [(1.0, 0.5), (0.0, 0.5), (1.0, 0.0), (0.0, 0.0)] {
            let e = superellipse::Edges::uniform(0.25);
            let s = Superellipse::new(w, h, e, d, superellipse::EdgeCurve::Smoothstep).unwrap();
            for p in [
                Vec2::ZERO,
                Vec2::new(-0.0, 0.0),
                Vec2::new(0.0, 0.3),
                Vec2::new(0.3, 0.0),
                Vec2::new(nan, 0.0),
                Vec2::new(0.1, nan),
                Vec2::new(inf, 0.0),
                Vec2::new(-inf, 0.1),
                Vec2::new(1.1, 0.6),
            ] {
                let (fast, slow) = (s.clip(p), reference(&s, p));
                assert_eq!(fast.to_bits(), slow.to_bits(), "{p} {s:?}");
            }
        }
    }
}

/// A uniform `f32` in `[lo, hi]` drawn through an integer: proptest 1.12's
/// own float-range sampler can trip a debug assertion on some seeds, and
/// this test draws many floats per case.
fn span(lo: f32, hi: f32) -> impl Strategy<Value = f32> {
    const STEPS: u32 = 1 << 20;
    (0u32..=STEPS).prop_map(move |i| lo + (hi - lo) * (i as f32 / STEPS as f32))
}

/// A coordinate for the lanes test: anywhere, near the radii (where the
/// quick tests' margin matters), on an axis, or not finite.
fn lane_coordinate() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => span(-6.0, 6.0),
        2 => (span(0.0, 5.0), span(0.999, 1.001), any::<bool>()).prop_map(|(r, l, neg)| {
            if neg { -r * l } else { r * l }
        }),
        1 => Just(0.0f32),
        1 => Just(-0.0f32),
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    /// `clip_lanes` gives every lane `clip`'s bits, whichever lanes the
    /// quick tests decide.
    #[test]
    fn clip_lanes_is_clip(
        s in any_shape(),
        xs in proptest::array::uniform8(lane_coordinate()),
        ys in proptest::array::uniform8(lane_coordinate()),
        near in proptest::array::uniform8(span(0.0, std::f32::consts::FRAC_PI_2)),
        on in proptest::array::uniform8(0u8..4),
    ) {
        // Some lanes on the inner or outer curve (scaled by ~1), the rest
        // as drawn.
        let mut x = xs;
        let mut y = ys;
        for i in 0..superellipse::LANES {
            if on[i] < 2 {
                let sign = Vec2::new(if xs[i] < 0.0 { -1.0 } else { 1.0 }, if ys[i] < 0.0 { -1.0 } else { 1.0 });
                let radii = if on[i] == 0 { s.inner() } else { s.outer_for(sign) };
                let p = sign * curve_point(radii.x, radii.y, s.roundness(), near[i]);
                x[i] = p.x;
                y[i] = p.y;
            }
        }
        let lanes = s.clip_lanes(&x, &y);
        for i in 0..superellipse::LANES {
            let one = s.clip(Vec2::new(x[i], y[i]));
            prop_assert_eq!(lanes[i].to_bits(), one.to_bits(), "lane {} at ({}, {}) for {:?}", i, x[i], y[i], s);
        }
    }
}
