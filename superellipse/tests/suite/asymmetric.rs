//! Per-side edges: each side's edge where expected, and no seam on the
//! axes where the sides meet.

use glam::Vec2;
use proptest::prelude::*;
use superellipse::{Edges, Superellipse};

use crate::common::{curve, edges, roundness};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    /// On each half-axis the clip is exactly that side's edge:
    /// `1 - curve((|t| - radius) / edge)`, 0 beyond radius + edge, whatever
    /// the other sides and the roundness.
    #[test]
    fn each_side_has_its_own_edge(
        w in 0.05f32..5.0,
        h in 0.05f32..5.0,
        e in edges(),
        d in roundness(),
        curve in curve(),
        f in 0.0f32..1.0,
    ) {
        let s = Superellipse::new(w, h, e, d, curve).unwrap();
        // (direction, radius, edge) for left (+x), right, top (+y), bottom.
        let sides = [
            (Vec2::X, w, e.left),
            (-Vec2::X, w, e.right),
            (Vec2::Y, h, e.top),
            (-Vec2::Y, h, e.bottom),
        ];
        for (dir, radius, edge) in sides {
            let p = dir * (radius + edge * f);
            let want = if edge > 0.0 { 1.0 - curve.step(radius, radius + edge, radius + edge * f) } else { 0.0 };
            prop_assert_eq!(s.clip(p), want, "at {} for {:?}", p, s);
            prop_assert_eq!(s.clip(dir * (radius + edge) * 1.0001), 0.0);
            prop_assert_eq!(s.clip(dir * radius * 0.9999), 1.0);
            // radial is 1 exactly where that side's outer radius is.
            prop_assert_eq!(s.radial(dir * (radius + edge)), 1.0);
        }
    }

    /// Stepping across an axis by a hair changes the clip by a hair, even
    /// though the edge on the far side may be very different.
    #[test]
    fn no_seam_on_the_axes(
        w in 0.25f32..4.0,
        h in 0.25f32..4.0,
        e in (0.05f32..3.0, 0.05f32..3.0, 0.05f32..3.0, 0.05f32..3.0),
        d in roundness(),
        curve in curve(),
        t in -8.0f32..8.0,
    ) {
        let edges = Edges { left: e.0, right: e.1, top: e.2, bottom: e.3 };
        let s = Superellipse::new(w, h, edges, d, curve).unwrap();
        let eps = 1e-5;
        let min_edge = e.0.min(e.1).min(e.2).min(e.3);
        // Generous: a quarter-unit seam would need an edge narrower than
        // ten thousandths of these.
        let bound = 1e-3 / min_edge * 4.0 + 1e-4;
        let across_y = (s.clip(Vec2::new(eps, t)) - s.clip(Vec2::new(-eps, t))).abs();
        let across_x = (s.clip(Vec2::new(t, eps)) - s.clip(Vec2::new(t, -eps))).abs();
        prop_assert!(across_y <= bound, "across the y axis at y = {}: {}", t, across_y);
        prop_assert!(across_x <= bound, "across the x axis at x = {}: {}", t, across_x);
        // On the axis itself the value is the limit from either side.
        let on = s.clip(Vec2::new(0.0, t));
        prop_assert!((on - s.clip(Vec2::new(-eps, t))).abs() <= bound);
        let r = (s.radial(Vec2::new(eps, t)) - s.radial(Vec2::new(-eps, t))).abs();
        prop_assert!(r <= 1e-4, "radial seam {}", r);
    }
}

/// A worked example: a light with a wide soft edge on its left (+x) and a
/// nearly hard one on its right, at mid-height of each edge zone, and the
/// two outer quarter curves meeting on the y axis.
#[test]
fn wide_left_hard_right() {
    let e = Edges {
        left: 2.0,
        right: 0.25,
        top: 0.5,
        bottom: 0.5,
    };
    let s = Superellipse::new(1.0, 1.0, e, 1.0, superellipse::EdgeCurve::Linear).unwrap();
    // Left: linear from x = 1 to 3.
    assert_eq!(s.clip(Vec2::new(2.0, 0.0)), 0.5);
    assert_eq!(s.clip(Vec2::new(2.5, 0.0)), 0.25);
    // Right: from -1 to -1.25.
    assert_eq!(s.clip(Vec2::new(-1.125, 0.0)), 0.5);
    assert_eq!(s.clip(Vec2::new(-1.25, 0.0)), 0.0);
    // Top and bottom are shared: at (0, 1.25) both quadrants agree.
    assert_eq!(s.clip(Vec2::new(0.0, 1.25)), 0.5);
    assert_eq!(s.clip(Vec2::new(-0.0, -1.25)), 0.5);
    // On the diagonal of the +x, +y quadrant the ellipses are 1 x 1 and
    // 3 x 1.5: the ray (1, 1) meets them at 1/sqrt(2) and
    // 1/sqrt(1/9 + 1/2.25) = 1.3416; halfway between is linear 0.5.
    let mid = 0.5 * (std::f32::consts::FRAC_1_SQRT_2 + 1.0 / (1.0f32 / 9.0 + 1.0 / 2.25).sqrt());
    let c = s.clip(Vec2::splat(mid));
    assert!((c - 0.5).abs() < 1e-5, "{c}");
}
