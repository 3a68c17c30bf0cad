//! The clip factor's range, its plateaus, its symmetry and its monotony.

use glam::Vec2;
use proptest::prelude::*;
use superellipse::Superellipse;

use crate::common::{curve_point, shape, signs, symmetric_shape};

/// Any coordinate: ordinary, tiny, huge, zero, infinite.
fn coordinate() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -20.0f32..20.0,
        1 => Just(0.0f32),
        1 => Just(-0.0f32),
        1 => -1e-30f32..1e-30,
        1 => -3e38f32..3e38,
        1 => prop::sample::select(vec![f32::INFINITY, f32::NEG_INFINITY, f32::MIN_POSITIVE]),
    ]
}

/// The point on the outer curve of `s` in the quadrant `sign`, at `phi`.
fn outer_point(s: &Superellipse, sign: Vec2, phi: f32) -> Vec2 {
    let outer = s.outer_for(sign);
    sign * curve_point(outer.x, outer.y, s.roundness(), phi)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    #[test]
    fn clip_is_in_the_unit_interval(s in shape(), x in coordinate(), y in coordinate()) {
        let c = s.clip(Vec2::new(x, y));
        prop_assert!((0.0..=1.0).contains(&c), "{c} at ({x}, {y}) for {s:?}");
        let r = s.radial(Vec2::new(x, y));
        prop_assert!(r >= 0.0, "radial {r}");
    }

    #[test]
    fn one_inside_the_inner_curve(
        s in shape(),
        sign in signs(),
        phi in 0.0f32..=std::f32::consts::FRAC_PI_2,
        lambda in 0.0f32..0.999,
    ) {
        let p = sign * curve_point(s.width(), s.height(), s.roundness(), phi) * lambda;
        prop_assert_eq!(s.clip(p), 1.0, "at {} for {:?}", p, s);
    }

    #[test]
    fn zero_outside_the_outer_curve(
        s in shape(),
        sign in signs(),
        phi in 0.0f32..=std::f32::consts::FRAC_PI_2,
        lambda in 1.001f32..100.0,
    ) {
        let on = outer_point(&s, sign, phi);
        let p = on * lambda;
        prop_assert_eq!(s.clip(p), 0.0, "at {} for {:?}", p, s);
        // And radial measures the same curve: 1 on it, lambda beyond.
        let r = s.radial(on);
        prop_assert!((r - 1.0).abs() < 1e-5, "radial {} on the outer curve", r);
        let r = s.radial(p);
        prop_assert!((r / lambda - 1.0).abs() < 1e-5, "radial {} at {} x the curve", r, lambda);
    }

    #[test]
    fn symmetric_in_the_signs(s in symmetric_shape(), x in coordinate(), y in coordinate()) {
        let c = s.clip(Vec2::new(x, y));
        for p in [Vec2::new(-x, y), Vec2::new(x, -y), Vec2::new(-x, -y)] {
            prop_assert_eq!(s.clip(p).to_bits(), c.to_bits(), "{} vs ({}, {})", p, x, y);
            prop_assert_eq!(s.radial(p), s.radial(Vec2::new(x, y)));
        }
    }

    /// Doubling a point is exact in floating point, so the crossings are
    /// the same numbers and the clip factor must not increase at all.
    #[test]
    fn exactly_non_increasing_under_doubling(
        s in shape(),
        sign in signs(),
        phi in 0.0f32..=std::f32::consts::FRAC_PI_2,
        start in 0.01f32..1.0,
    ) {
        let (sin, cos) = phi.sin_cos();
        let mut p = sign * Vec2::new(cos, sin) * start;
        let mut last = s.clip(p);
        for _ in 0..12 {
            p *= 2.0;
            let c = s.clip(p);
            prop_assert!(c <= last, "{} after {} at {} for {:?}", c, last, p, s);
            last = c;
        }
    }

    /// Along a ray at arbitrary steps, allowing only rounding: the
    /// crossings are recomputed from rounded coordinates at every point.
    #[test]
    fn non_increasing_along_rays(
        w in 0.2f32..5.0,
        h in 0.2f32..5.0,
        e in (0.05f32..2.0, 0.05f32..2.0, 0.05f32..2.0, 0.05f32..2.0),
        d in crate::common::roundness(),
        curve in crate::common::curve(),
        sign in signs(),
        phi in 0.0f32..=std::f32::consts::FRAC_PI_2,
        mut steps in prop::collection::vec(0.0f32..8.0, 2..40),
    ) {
        let edges = superellipse::Edges { left: e.0, right: e.1, top: e.2, bottom: e.3 };
        let s = Superellipse::new(w, h, edges, d, curve).unwrap();
        steps.sort_by(f32::total_cmp);
        let (sin, cos) = phi.sin_cos();
        let dir = sign * Vec2::new(cos, sin);
        let mut last = 1.0;
        for t in steps {
            let c = s.clip(dir * t);
            prop_assert!(c <= last + 1e-4, "{} after {} at {} for {:?}", c, last, dir * t, s);
            last = c;
        }
    }
}

#[test]
fn full_at_the_centre_and_zero_at_infinity() {
    let s = Superellipse::new(
        1.0,
        2.0,
        superellipse::Edges::uniform(0.5),
        0.5,
        superellipse::EdgeCurve::Linear,
    )
    .unwrap();
    assert_eq!(s.clip(Vec2::ZERO), 1.0);
    assert_eq!(s.clip(Vec2::new(f32::INFINITY, 0.0)), 0.0);
    assert_eq!(s.clip(Vec2::new(f32::INFINITY, f32::NEG_INFINITY)), 0.0);
    assert!(s.clip(Vec2::new(0.0, f32::NAN)).is_nan());
}
