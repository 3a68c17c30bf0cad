//! `ray_param` against a direct numeric root-find.

use glam::Vec2;
use proptest::prelude::*;
use superellipse::{norm, ray_param, soft_clip};

use crate::common::{bisect_q, curve};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4096))]

    /// q from the stable formula agrees with bisection on the curve's
    /// equation in f64 to a few f32 rounding errors, for every roundness in
    /// (0, 1], including the tiny ones where the paper's closed form
    /// overflows.
    #[test]
    fn agrees_with_bisection(
        x in prop_oneof![Just(0.0f32), -100.0f32..100.0],
        y in -100.0f32..100.0,
        a in 0.01f32..100.0,
        b in 0.01f32..100.0,
        d in prop_oneof![Just(1.0f32), Just(1e-6f32), Just(1e-4f32), 1e-6f32..=1.0],
    ) {
        prop_assume!(y != 0.0);
        let q = ray_param(x, y, a, b, d);
        let want = bisect_q(x, y, a, b, d);
        prop_assert!((f64::from(q) / want - 1.0).abs() < 2e-6, "q = {} want {}", q, want);
        prop_assert!((norm(x, y, a, b, d) * q - 1.0).abs() <= 2.0 * f32::EPSILON);
    }

    /// d = 0 is the max-norm, the limit of the bisection as d -> 0.
    #[test]
    fn rectangle_is_the_limit(
        x in -100.0f32..100.0,
        y in -100.0f32..100.0,
        a in 0.01f32..100.0,
        b in 0.01f32..100.0,
    ) {
        prop_assume!(x != 0.0 || y != 0.0);
        let q = ray_param(x, y, a, b, 0.0);
        prop_assert_eq!(q, 1.0 / (x.abs() / a).max(y.abs() / b));
        // The round q decreases toward it as d falls (the curve fills out
        // toward the rectangle), within 2^(-d/2) of it.
        let near = bisect_q(x, y, a, b, 1e-6);
        prop_assert!((near / f64::from(q) - 1.0).abs() < 1e-6);
    }

    /// Scaling the point scales q inversely, and the signs do not matter.
    #[test]
    fn homogeneous_and_even(
        x in -10.0f32..10.0,
        y in -10.0f32..10.0,
        a in 0.1f32..10.0,
        b in 0.1f32..10.0,
        d in 0.0f32..=1.0,
        k in 0i32..20,
    ) {
        let q = ray_param(x, y, a, b, d);
        let s = 2f32.powi(k - 10);
        prop_assert_eq!(ray_param(s * x, s * y, a, b, d), q / s);
        prop_assert_eq!(ray_param(-x, y, a, b, d), q);
        prop_assert_eq!(ray_param(x, -y, a, b, d), q);
    }

    /// `soft_clip` is appendix A's `1 - step(q, r, 1)` with `q` and `r`
    /// from `ray_param`, everywhere (inside, in the edge zone, outside), to
    /// within rounding amplified by the edge width.
    #[test]
    fn soft_clip_is_the_papers_step(
        a in 0.1f32..5.0,
        b in 0.1f32..5.0,
        ea in 0.05f32..3.0,
        eb in 0.05f32..3.0,
        x in -10.0f32..10.0,
        y in -10.0f32..10.0,
        d in prop_oneof![Just(1.0f32), Just(1e-6f32), 1e-6f32..=1.0],
        curve in curve(),
    ) {
        let (inner, outer) = (Vec2::new(a, b), Vec2::new(a + ea, b + eb));
        let q = ray_param(x, y, a, b, d);
        let r = ray_param(x, y, outer.x, outer.y, d);
        let paper = 1.0 - curve.step(q, r, 1.0);
        let ours = soft_clip(Vec2::new(x, y), inner, outer, d, curve);
        prop_assert!((ours - paper).abs() < 1e-4, "{} vs the paper's {}", ours, paper);
    }
}
