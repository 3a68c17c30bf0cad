//! Small moves give small changes: a Lipschitz bound derived from the
//! geometry, checked in the edge zone and across the axes.
//!
//! With `n_i`, `n_o` the inner and outer superellipse norms, the clip factor
//! is `1 - curve(t)` with `t = n_o (n_i - 1) / (n_i - n_o)` in the edge zone.
//! A norm whose unit ball contains a disc of radius `r` is `1/r`-Lipschitz
//! (for `d <= 1` the curve contains the ellipse with the same radii, so
//! `r = min(a, b)`), and working the partial derivatives through gives
//! `|grad t| <= (alpha / min(a, b) + beta / min(A, B)) / (beta - alpha)`,
//! where `alpha` and `beta` are the distances from the centre to the inner
//! and outer curves along the ray and `beta - alpha` is the edge zone's
//! radial width. Bounding `alpha`, `beta` by the corners' distances and the
//! width by its minimum over directions gives the constant `L` below.

use glam::Vec2;
use proptest::prelude::*;
use superellipse::{Edges, Superellipse};

use crate::common::{curve, max_slope, norm64, roundness};

/// The Lipschitz constant of `s.clip`, from the bound above (the minimum
/// radial width is sampled over 4096 directions per quadrant, in f64).
fn lipschitz(s: &Superellipse) -> f32 {
    let (w, h, d) = (
        f64::from(s.width()),
        f64::from(s.height()),
        f64::from(s.roundness()),
    );
    let mut min_width = f64::INFINITY;
    let mut min_outer = f64::INFINITY;
    let mut max_outer = 0.0f64;
    for sign in [Vec2::ONE, -Vec2::ONE, Vec2::X - Vec2::Y, Vec2::Y - Vec2::X] {
        let outer = s.outer_for(sign);
        let (ao, bo) = (f64::from(outer.x), f64::from(outer.y));
        min_outer = min_outer.min(ao.min(bo));
        max_outer = max_outer.max(ao.hypot(bo));
        for k in 0..=4096 {
            let phi = std::f64::consts::FRAC_PI_2 * f64::from(k) / 4096.0;
            let (y, x) = phi.sin_cos();
            let alpha = 1.0 / norm64(x, y, w, h, d);
            let beta = 1.0 / norm64(x, y, ao, bo, d);
            min_width = min_width.min(beta - alpha);
        }
    }
    let inner = w.hypot(h) / w.min(h);
    let outer = max_outer / min_outer;
    (f64::from(max_slope(s.curve())) * (inner + outer) / min_width) as f32
}

/// Coordinates concentrated near the axes as well as spread over the shape.
fn near_axis() -> impl Strategy<Value = f32> {
    prop_oneof![-1e-3f32..1e-3, -8.0f32..8.0]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1024))]

    #[test]
    fn lipschitz_everywhere(
        w in 0.25f32..4.0,
        h in 0.25f32..4.0,
        e in (0.05f32..2.0, 0.05f32..2.0, 0.05f32..2.0, 0.05f32..2.0),
        d in roundness(),
        curve in curve(),
        x in near_axis(),
        y in near_axis(),
        delta in (-1e-4f32..1e-4, -1e-4f32..1e-4),
    ) {
        let edges = Edges { left: e.0, right: e.1, top: e.2, bottom: e.3 };
        let s = Superellipse::new(w, h, edges, d, curve).unwrap();
        let l = lipschitz(&s);
        let p = Vec2::new(x, y);
        let q = p + Vec2::new(delta.0, delta.1);
        let change = (s.clip(p) - s.clip(q)).abs();
        // Plus room for rounding, which the edge width amplifies.
        let bound = l * (q - p).length() + 1e-4;
        prop_assert!(change <= bound, "{} > {} between {} and {} for {:?}", change, bound, p, q, s);
    }
}

/// A dense scan across the edge zone of one rounded rectangle with very
/// different edges on each side, crossing both axes: no neighbouring
/// samples differ by more than the bound, and the bound is not vacuous
/// (a hard edge would break it by orders of magnitude).
#[test]
fn dense_scan_across_the_axes() {
    let edges = Edges {
        left: 1.5,
        right: 0.1,
        top: 0.3,
        bottom: 0.8,
    };
    for d in [0.0, 1e-3, 0.3, 1.0] {
        let s = Superellipse::new(2.0, 1.0, edges, d, superellipse::EdgeCurve::Smoothstep).unwrap();
        let l = lipschitz(&s);
        let step = 1e-3f32;
        assert!(l * step < 0.1, "the bound means something: {l}");
        let (lo, hi) = s.outer_bounds();
        let n = 400;
        for i in 0..=n {
            // Rows and columns through the whole shape, including both axes.
            let f = i as f32 / n as f32;
            let y = lo.y + (hi.y - lo.y) * f;
            let x = lo.x + (hi.x - lo.x) * f;
            for (p, dir) in [(Vec2::new(lo.x, y), Vec2::X), (Vec2::new(x, lo.y), Vec2::Y)] {
                let mut prev = s.clip(p);
                let len = if dir == Vec2::X {
                    hi.x - lo.x
                } else {
                    hi.y - lo.y
                };
                let mut t = 0.0;
                while t < len {
                    t += step;
                    let c = s.clip(p + dir * t);
                    assert!(
                        (c - prev).abs() <= l * step + 1e-4,
                        "d {d}: jump {prev} -> {c} at {}",
                        p + dir * t
                    );
                    prev = c;
                }
            }
        }
    }
}

/// With a zero edge the clip is a hard step: the bound above must fail,
/// which shows the scan can see a discontinuity.
#[test]
fn a_hard_edge_is_a_jump() {
    let s = Superellipse::new(
        2.0,
        1.0,
        Edges::NONE,
        0.5,
        superellipse::EdgeCurve::Smoothstep,
    )
    .unwrap();
    let below = s.clip(Vec2::new(1.9999, 0.0));
    let above = s.clip(Vec2::new(2.0001, 0.0));
    assert_eq!((below, above), (1.0, 0.0));
}
