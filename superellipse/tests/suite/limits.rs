//! The rectangle as the limit of the round formula, and tiny roundness.

use glam::Vec2;
use proptest::prelude::*;
use superellipse::{norm, ray_param, soft_clip, EdgeCurve};

use crate::common::{bisect_q, curve};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    /// On the axes the round formula for any d > 0 and the rectangle
    /// (d = 0) are the same numbers, bit for bit: on the x axis `|Py| = 0`,
    /// the rounding factor is exactly 1 and both crossings are exactly the
    /// radii a and A, so both sides compute `1 - step(a, A, |Px|)` (times
    /// `1 - step(b, B, 0) = 1` for the rectangle).
    #[test]
    fn round_equals_rectangle_on_the_axes(
        a in 0.01f32..10.0,
        b in 0.01f32..10.0,
        ea in 0.0f32..5.0,
        eb in 0.0f32..5.0,
        t in -20.0f32..20.0,
        d in prop_oneof![Just(1.0f32), Just(1e-6f32), Just(f32::MIN_POSITIVE), 0.0f32..=1.0],
        curve in curve(),
    ) {
        let (inner, outer) = (Vec2::new(a, b), Vec2::new(a + ea, b + eb));
        for p in [Vec2::new(t, 0.0), Vec2::new(0.0, t)] {
            let round = soft_clip(p, inner, outer, d, curve);
            let rect = soft_clip(p, inner, outer, 0.0, curve);
            prop_assert_eq!(round.to_bits(), rect.to_bits(), "at {} d {}: {} vs {}", p, d, round, rect);
        }
    }

    /// No overflow, underflow or NaN near the rectangle, over forty orders
    /// of magnitude of coordinates, and still the right answer.
    #[test]
    fn tiny_roundness_is_stable(
        d in prop::sample::select(vec![1e-6f32, 1e-4, 1e-3]),
        x in -20.0f32..20.0,
        y in -20.0f32..20.0,
        a in -3.0f32..3.0,
        b in -3.0f32..3.0,
        curve in curve(),
    ) {
        let (x, y) = (10f32.powf(x), 10f32.powf(y));
        let (a, b) = (10f32.powf(a), 10f32.powf(b));
        let q = ray_param(x, y, a, b, d);
        prop_assert!(q.is_finite() && q > 0.0, "q = {}", q);
        let want = bisect_q(x, y, a, b, d);
        prop_assert!((f64::from(q) / want - 1.0).abs() < 2e-6, "q = {} want {}", q, want);
        let n = norm(x, y, a, b, d);
        prop_assert!(n.is_finite() && n > 0.0);
        let c = soft_clip(Vec2::new(x, y), Vec2::new(a, b), Vec2::new(2.0 * a, 1.5 * b), d, curve);
        prop_assert!((0.0..=1.0).contains(&c), "clip {}", c);
    }
}

/// The paper's closed form in f32 breaks down exactly where the stable one
/// is needed.
#[test]
fn the_papers_form_overflows_where_ours_does_not() {
    let paper = |px: f32, py: f32, a: f32, b: f32, d: f32| {
        a * b * ((b * px).powf(2.0 / d) + (a * py).powf(2.0 / d)).powf(-d / 2.0)
    };
    // A rounded rectangle of radii 10 x 10 at a point inside it: the paper
    // computes 100^40, beyond f32.
    let (px, py, r, d) = (3.0, 4.0, 10.0, 0.05);
    assert_eq!(paper(px, py, r, r, d), 0.0);
    let q = ray_param(px, py, r, r, d);
    assert!((f64::from(q) / bisect_q(px, py, r, r, d) - 1.0).abs() < 2e-6);
    // Near the rectangle, a unit square: 0.5^20000 underflows to 0, and
    // 0^(-d/2) is +inf.
    let d = 1e-4;
    assert_eq!(paper(0.5, 0.5, 1.0, 1.0, d), f32::INFINITY);
    let q = ray_param(0.5, 0.5, 1.0, 1.0, d);
    assert!((q - 2.0 * 2f32.powf(-d / 2.0)).abs() < 1e-6, "{q}");
}

/// The largest difference between the round formula at `d` and the
/// rectangle, over a 401 x 401 grid of the corner region
/// `[a, A] x [b, B]`, with the point where it occurs.
fn corner_difference(inner: Vec2, outer: Vec2, d: f32, curve: EdgeCurve) -> (f32, Vec2) {
    let n = 400;
    let mut worst = (0.0f32, Vec2::ZERO);
    for i in 0..=n {
        for j in 0..=n {
            let f = Vec2::new(i as f32, j as f32) / n as f32;
            let p = inner + (outer - inner) * f;
            let diff = (soft_clip(p, inner, outer, d, curve)
                - soft_clip(p, inner, outer, 0.0, curve))
            .abs();
            if diff > worst.0 {
                worst = (diff, p);
            }
        }
    }
    worst
}

/// Appendix A: the pure rectangle "gives a different falloff at the
/// corners than the limit of the round calculation". Measured here at
/// d = 1e-3 over the corner region `[a, A] x [b, B]`:
///
/// | inner  | outer     | curve        | largest difference | at            |
/// |--------|-----------|--------------|--------------------|---------------|
/// | 1 x 1  | 1.5 x 1.5 | smoothstep   | 0.2487             | (1.25, 1.25)  |
/// | 2 x 1  | 3 x 1.5   | smoothstep   | 0.2487             | (2.5, 1.25)   |
/// | 1 x 1  | 1.5 x 1.5 | linear       | 0.2491             | (1.25, 1.25)  |
/// | 1 x 1  | 1.5 x 1.5 | smootherstep | 0.2484             | (1.25, 1.25)  |
/// | 2 x 1  | 2.2 x 2   | smoothstep   | 0.5979             | (2.01, 1.23)  |
///
/// With edges proportional to the radii the round limit is
/// `1 - S(max(tx, ty))` against the rectangle's `(1 - S(tx))(1 - S(ty))`,
/// whose difference `S(ty)(1 - S(tx))` is at most 1/4, reached in the middle
/// of the corner's diagonal (where the round formula gives 1/2 and the
/// rectangle 1/4; at d = 1e-3 the corner is rounded by a factor
/// `2^(-d/2)`, hence 0.2487). With disproportionate edges (0.2 at the
/// sides, 1 at the top) the round formula measures the corner along rays
/// that leave through the narrow side edge, and the difference grows to 0.6.
#[test]
fn corner_difference_is_measured() {
    let square = (Vec2::ONE, Vec2::splat(1.5));
    let cases = [
        (square, EdgeCurve::Smoothstep, 0.2487, Vec2::splat(1.25)),
        (
            (Vec2::new(2.0, 1.0), Vec2::new(3.0, 1.5)),
            EdgeCurve::Smoothstep,
            0.2487,
            Vec2::new(2.5, 1.25),
        ),
        (square, EdgeCurve::Linear, 0.2491, Vec2::splat(1.25)),
        (square, EdgeCurve::Smootherstep, 0.2484, Vec2::splat(1.25)),
        (
            (Vec2::new(2.0, 1.0), Vec2::new(2.2, 2.0)),
            EdgeCurve::Smoothstep,
            0.5979,
            Vec2::new(2.01, 1.23),
        ),
    ];
    for ((inner, outer), curve, want, want_at) in cases {
        let (worst, at) = corner_difference(inner, outer, 1e-3, curve);
        eprintln!("corner difference {inner} -> {outer} {curve:?}: {worst} at {at}");
        assert!(
            (worst - want).abs() < 1e-4,
            "{inner} -> {outer} {curve:?}: {worst} at {at}"
        );
        assert!(
            (at - want_at).length() < 0.01,
            "{inner} -> {outer} {curve:?}: at {at}"
        );
    }
    // And the round formula does approach the limit 1/4 as d -> 0.
    let (worst, _) = corner_difference(square.0, square.1, 1e-6, EdgeCurve::Smoothstep);
    assert!((worst - 0.25).abs() < 1e-5, "{worst}");
}

/// Outside the corner region, with edges proportional to the radii, the
/// round formula near the rectangle is the rectangle exactly: the rounding
/// factor underflows to 1 once the smaller axis ratio is a little below
/// the larger.
#[test]
fn outside_the_corners_the_limit_is_the_rectangle() {
    let (inner, outer) = (Vec2::new(2.0, 1.0), Vec2::new(3.0, 1.5));
    let curve = EdgeCurve::Smoothstep;
    for i in 0..=300 {
        for j in 0..=90 {
            // x through the edge zone, y up to 0.9 b.
            let p = Vec2::new(2.0 + i as f32 / 300.0, j as f32 / 100.0);
            // And its mirror: y through the top edge zone, x up to 0.9 a.
            let mirror = Vec2::new(p.y * 2.0, 1.0 + (p.x - 2.0) / 2.0);
            for p in [p, mirror] {
                let round = soft_clip(p, inner, outer, 1e-3, curve);
                let rect = soft_clip(p, inner, outer, 0.0, curve);
                assert_eq!(round, rect, "at {p}");
            }
        }
    }
}
