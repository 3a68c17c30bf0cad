//! Property tests of the public `f32` API: ranges, monotonicity, limits and
//! the appendix B matching conditions. (The tight slope checks, done with
//! `f64` finite differences, live next to the code in `src/distance.rs`.)

use falloff::{
    beam, beam_ratio, linearstep, shapeless_beam, smootherstep, smoothstep, CutOnOff,
    DistanceFalloff, EdgeCurve,
};
use proptest::num::f32 as pf32;
use proptest::prelude::*;

/// Any finite f32, either sign, subnormals and zeros included.
fn finite() -> impl Strategy<Value = f32> {
    pf32::NORMAL | pf32::SUBNORMAL | pf32::ZERO
}

/// Any finite f32 >= 0.
fn finite_nonneg() -> impl Strategy<Value = f32> {
    pf32::POSITIVE | pf32::NORMAL | pf32::SUBNORMAL | pf32::ZERO
}

/// Any f32 but NaN.
fn not_nan() -> impl Strategy<Value = f32> {
    pf32::NORMAL | pf32::SUBNORMAL | pf32::ZERO | pf32::INFINITE
}

fn curve() -> impl Strategy<Value = EdgeCurve> {
    prop::sample::select(EdgeCurve::ALL.to_vec())
}

/// Parameters of a light with a real clamp: K in [1e-3, 1e3], M/K in
/// [1.05, 1e4], L in [1e-2, 1e2], α in [0.05, 8] or exactly 1 or 2 (the
/// laws with a fast path).
fn clamp_params() -> impl Strategy<Value = (f32, f32, f32, f32)> {
    let alpha = prop_oneof![Just(1.0f32), Just(2.0f32), 0.05f32..8.0];
    (1e-3f32..1e3, 1.05f32..1e4, 1e-2f32..1e2, alpha)
        .prop_map(|(k, ratio, l, alpha)| (k, k * ratio, l, alpha))
}

/// Any valid parameters, degenerate ones included; `None` when `new`
/// rightly refuses them (only for an unrepresentable M/K).
fn any_falloff() -> impl Strategy<Value = DistanceFalloff> {
    (
        finite_nonneg(),
        finite_nonneg(),
        finite_nonneg(),
        prop_oneof![Just(0.0f32), 0.0f32..10.0, finite_nonneg()],
    )
        .prop_filter_map("M/K beyond f32::MAX", |(k, m, l, alpha)| {
            let (m, l) = (m.max(f32::MIN_POSITIVE), l.max(f32::MIN_POSITIVE));
            match DistanceFalloff::new(k, m, l, alpha) {
                Ok(f) => Some(f),
                Err(e) => {
                    assert!(
                        f64::from(m) / f64::from(k) > f64::from(f32::MAX),
                        "refused {k} {m} {l} {alpha}: {e}"
                    );
                    None
                }
            }
        })
}

/// The next f32 towards +∞ (`f32::next_up` needs Rust 1.86; the MSRV is
/// 1.85).
fn next_up(x: f32) -> f32 {
    if x.is_nan() || x == f32::INFINITY {
        x
    } else if x == 0.0 {
        f32::from_bits(1)
    } else if x > 0.0 {
        f32::from_bits(x.to_bits() + 1)
    } else {
        f32::from_bits(x.to_bits() - 1)
    }
}

/// The next f32 towards −∞.
fn next_down(x: f32) -> f32 {
    -next_up(-x)
}

mod edge {
    use super::*;

    proptest! {
        #[test]
        fn step_between_is_step(
            c in curve(),
            a in -1e6f32..1e6,
            w in prop_oneof![1e-6f32..1e-3, 1e-3f32..1e3],
            t in 0.0f32..1.0,
        ) {
            // The preconditions, drawn directly: `b` at least one ulp above
            // `a` (a width below an ulp of `a` rounds away), `x` in [a, b).
            let b = (a + w).max(next_up(a));
            let x = (a + (b - a) * t).clamp(a, next_down(b));
            prop_assert!(a < b && a <= x && x < b, "{a} {b} {x}");
            prop_assert_eq!(c.step_between(a, b, x).to_bits(), c.step(a, b, x).to_bits());
        }

        #[test]
        fn in_unit_range_and_never_nan(c in curve(), a in not_nan(), b in not_nan(), x in not_nan()) {
            let v = c.step(a, b, x);
            prop_assert!((0.0..=1.0).contains(&v), "step({a}, {b}, {x}) = {v}");
        }

        #[test]
        fn monotone_in_x(c in curve(), a in finite(), w in finite_nonneg(), x1 in finite(), x2 in finite()) {
            let b = a + w;
            let (lo, hi) = if x1 <= x2 { (x1, x2) } else { (x2, x1) };
            prop_assert!(c.step(a, b, lo) <= c.step(a, b, hi));
        }

        #[test]
        fn monotone_on_a_fine_grid(c in curve(), a in -10f32..10.0, w in 1e-3f32..10.0, x in 0f32..1.0) {
            // Neighbouring f32s inside the zone: rounding must not step back.
            let b = a + w;
            let x = a + x * w;
            prop_assert!(c.step(a, b, x) <= c.step(a, b, next_up(x)));
            prop_assert!(c.unit(x / 10.0) <= c.unit(next_up(x / 10.0)));
        }

        #[test]
        fn endpoints(c in curve(), a in finite(), b in finite()) {
            let (a, b) = if a <= b { (a, b) } else { (b, a) };
            prop_assume!(b > a);
            prop_assert_eq!(c.step(a, b, a), 0.0);
            prop_assert_eq!(c.step(a, b, next_down(a)), 0.0);
            prop_assert_eq!(c.step(a, b, b), 1.0);
            prop_assert_eq!(c.unit(0.0), 0.0);
            prop_assert_eq!(c.unit(1.0), 1.0);
            prop_assert_eq!(c.unit(-1.0), 0.0);
            prop_assert_eq!(c.unit(2.0), 1.0);
        }

        #[test]
        fn zero_width_is_a_hard_step(c in curve(), a in not_nan(), x in not_nan()) {
            prop_assert_eq!(c.step(a, a, x), if x >= a { 1.0 } else { 0.0 });
        }

        #[test]
        fn reversed_ends_are_a_hard_step_at_a(c in curve(), a in finite(), b in finite(), x in finite()) {
            let (a, b) = if a >= b { (a, b) } else { (b, a) };
            prop_assume!(b < a);
            prop_assert_eq!(c.step(a, b, x), if x >= a { 1.0 } else { 0.0 });
        }

        #[test]
        fn symmetric(c in curve(), t in 0f32..=1.0) {
            prop_assert!((c.unit(1.0 - t) - (1.0 - c.unit(t))).abs() <= 1e-6);
        }

        #[test]
        fn free_functions_are_the_curves(a in -5f32..5.0, w in 0f32..5.0, x in -6f32..11.0) {
            let b = a + w;
            prop_assert_eq!(smoothstep(a, b, x), EdgeCurve::Smoothstep.step(a, b, x));
            prop_assert_eq!(linearstep(a, b, x), EdgeCurve::Linear.step(a, b, x));
            prop_assert_eq!(smootherstep(a, b, x), EdgeCurve::Smootherstep.step(a, b, x));
        }

        #[test]
        fn polynomials(t in 0f32..=1.0) {
            let t64 = f64::from(t);
            let want = [
                3.0 * t64 * t64 - 2.0 * t64 * t64 * t64,
                t64,
                6.0 * t64.powi(5) - 15.0 * t64.powi(4) + 10.0 * t64.powi(3),
            ];
            for (c, want) in EdgeCurve::ALL.into_iter().zip(want) {
                prop_assert!((f64::from(c.unit(t)) - want).abs() <= 1e-7);
            }
        }
    }

    #[test]
    fn infinite_and_huge_ends() {
        for c in EdgeCurve::ALL {
            // Spans wider than f32::MAX do not overflow into NaN.
            assert_eq!(c.step(-3e38, 3e38, 0.0), c.unit(0.5));
            // An infinite end counts as ±f32::MAX: 1 or 0 to within rounding.
            assert!(c.step(f32::NEG_INFINITY, 1.0, 0.0) >= 1.0 - 1e-6);
            assert!(c.step(0.0, f32::INFINITY, 1.0) <= 1e-30);
            assert_eq!(c.step(f32::NEG_INFINITY, f32::INFINITY, 0.0), c.unit(0.5));
            assert!(c.step(0.0, 1.0, f32::NAN).is_nan());
            assert!(c.step(0.0, 0.0, f32::NAN).is_nan());
        }
    }

    #[test]
    fn names_round_trip() {
        for c in EdgeCurve::ALL {
            assert_eq!(EdgeCurve::from_name(c.name()), Some(c));
        }
        assert_eq!(EdgeCurve::from_name("hermite"), None);
        assert_eq!(EdgeCurve::default(), EdgeCurve::Smoothstep);
    }
}

mod cut {
    use super::*;

    /// A valid cuton/cutoff, with or without each end.
    fn any_cut() -> impl Strategy<Value = CutOnOff> {
        (
            prop::option::of(-100f32..100.0),
            prop_oneof![Just(0.0f32), 0f32..20.0],
            prop::option::of(-100f32..100.0),
            prop_oneof![Just(0.0f32), 0f32..20.0],
            curve(),
        )
            .prop_map(|(on, on_edge, off, off_edge, c)| {
                CutOnOff::from_options(on, on_edge, off, off_edge, c).unwrap()
            })
    }

    proptest! {
        #[test]
        fn in_unit_range(c in any_cut(), z in not_nan()) {
            for v in [c.eval(z), c.cuton_factor(z), c.cutoff_factor(z)] {
                prop_assert!((0.0..=1.0).contains(&v), "{c:?} at {z}: {v}");
            }
        }

        #[test]
        fn zero_edges_are_hard_steps(on in -100f32..100.0, off in -100f32..100.0, z in -200f32..200.0, curve in curve()) {
            let c = CutOnOff::new(on, 0.0, off, 0.0, curve).unwrap();
            let lit = on <= z && z < off;
            prop_assert_eq!(c.eval(z), if lit { 1.0 } else { 0.0 });
        }

        #[test]
        fn monotone_in_each_zone(c in any_cut(), z1 in -150f32..150.0, z2 in -150f32..150.0) {
            let (lo, hi) = if z1 <= z2 { (z1, z2) } else { (z2, z1) };
            prop_assert!(c.cuton_factor(lo) <= c.cuton_factor(hi));
            prop_assert!(c.cutoff_factor(lo) >= c.cutoff_factor(hi));
            // Before both the cuton and the cutoff eval only rises; past
            // both it only falls (a cuton past the cutoff can rise there).
            if hi <= c.cuton() && hi < c.cutoff() {
                prop_assert!(c.eval(lo) <= c.eval(hi));
            }
            if lo >= c.cutoff() && lo >= c.cuton() {
                prop_assert!(c.eval(lo) >= c.eval(hi));
            }
        }

        #[test]
        fn full_between_cuton_and_cutoff(c in any_cut(), t in 0f32..1.0) {
            let lo = c.cuton().max(-1e3);
            let hi = c.cutoff().min(1e3);
            let z = lo + t * (hi - lo);
            if c.cuton() <= z && z < c.cutoff() {
                prop_assert_eq!(c.eval(z), 1.0);
            }
        }

        #[test]
        fn zero_outside_the_support(c in any_cut(), z in not_nan()) {
            // An infinite end (no cuton or no cutoff) excludes nothing.
            let (start, end) = c.support();
            if z < start || (z >= end && end.is_finite()) {
                prop_assert_eq!(c.eval(z), 0.0);
            }
        }

        #[test]
        fn factors_are_the_formula(on in -50f32..50.0, e1 in 0.01f32..10.0, off in -50f32..50.0, e2 in 0.01f32..10.0, z in -80f32..80.0, curve in curve()) {
            let c = CutOnOff::new(on, e1, off, e2, curve).unwrap();
            prop_assert_eq!(c.cuton_factor(z), curve.step(on - e1, on, z));
            prop_assert_eq!(c.cutoff_factor(z), 1.0 - curve.step(off, off + e2, z));
            prop_assert_eq!(c.eval(z), c.cuton_factor(z) * c.cutoff_factor(z));
        }

        #[test]
        fn default_is_one_everywhere(z in not_nan()) {
            prop_assert_eq!(CutOnOff::default().eval(z), 1.0);
        }

        #[test]
        fn new_refuses_negative_edges(e in finite(), curve in curve()) {
            let ok = e >= 0.0;
            prop_assert_eq!(CutOnOff::new(0.0, e, 1.0, 0.0, curve).is_ok(), ok);
            prop_assert_eq!(CutOnOff::new(0.0, 0.0, 1.0, e, curve).is_ok(), ok);
        }
    }
}

mod distance {
    use super::*;

    proptest! {
        #[test]
        fn max_intensity_at_the_light((k, m, l, alpha) in clamp_params(), behind in finite_nonneg()) {
            let f = DistanceFalloff::new(k, m, l, alpha).unwrap();
            prop_assert_eq!(f.intensity(0.0), m);
            prop_assert_eq!(f.intensity(-behind), m);
            prop_assert_eq!(f.intensity(l), k);
            prop_assert_eq!(f.factor(l), 1.0);
        }

        #[test]
        fn finite_bounded_and_not_nan(f in any_falloff(), d in finite()) {
            let top = f.max_intensity().max(f.nominal_intensity());
            let i = f.intensity(d);
            prop_assert!(i.is_finite() && (0.0..=top).contains(&i), "{f:?} I({d}) = {i}");
            let factor = f.factor(d);
            prop_assert!(factor.is_finite() && factor >= 0.0, "{f:?} factor({d}) = {factor}");
            if f.nominal_intensity() > 0.0 {
                prop_assert!(factor <= top / f.nominal_intensity() * (1.0 + 1e-6));
            }
            let slope = f.slope(d);
            prop_assert!(!slope.is_nan() && slope <= 0.0, "{f:?} I'({d}) = {slope}");
            // Tiny and huge distances, and infinity.
            for d in [f32::MIN_POSITIVE, 1e-45, f32::MAX, f32::INFINITY] {
                let i = f.intensity(d);
                prop_assert!(i.is_finite() && (0.0..=top).contains(&i), "{f:?} I({d}) = {i}");
                prop_assert!(f.factor(d).is_finite());
            }
        }

        #[test]
        fn non_increasing(f in any_falloff(), d1 in finite(), d2 in finite()) {
            let (near, far) = if d1 <= d2 { (d1, d2) } else { (d2, d1) };
            prop_assert!(f.intensity(near) >= f.intensity(far), "{f:?} {near} {far}");
            prop_assert!(f.factor(near) >= f.factor(far));
        }

        #[test]
        fn non_increasing_near_l((k, m, l, alpha) in clamp_params(), steps in 0u32..64) {
            // Walk f32 by f32 across L.
            let f = DistanceFalloff::new(k, m, l, alpha).unwrap();
            let mut d = f32::from_bits(l.to_bits() - 32 + steps);
            for _ in 0..8 {
                prop_assert!(f.intensity(d) >= f.intensity(next_up(d)));
                d = next_up(d);
            }
        }

        /// Continuity at L: the neighbouring f32s on either side are within
        /// relative 1e-5 of K (the slope is −Kα/L, so one ulp moves I by
        /// about α · 6e-8 relative).
        #[test]
        fn continuous_across_l((k, m, l, alpha) in clamp_params()) {
            let f = DistanceFalloff::new(k, m, l, alpha).unwrap();
            prop_assert_eq!(f.intensity(l), k);
            for d in [next_down(l), next_up(l)] {
                prop_assert!((f.intensity(d) - k).abs() <= 1e-5 * k, "I({d}) = {}", f.intensity(d));
            }
        }

        /// The slopes meet at L: `slope` just inside L and at L are both
        /// −Kα/L to relative 1e-4; and one-sided f32 finite differences over
        /// h = L/1024 from each side agree with it to relative 2e-2 (the
        /// truncation error of a first-order difference, ~(β + α) h / 2L,
        /// with β <= 8 / ln 1.5 here).
        #[test]
        fn slopes_match_at_l(k in 1e-3f32..1e3, ratio in 1.5f32..1e4, l in 1e-2f32..1e2, alpha in 0.05f32..8.0) {
            let f = DistanceFalloff::new(k, k * ratio, l, alpha).unwrap();
            let want = -k * alpha / l;
            let rel = |x: f32| ((x - want) / want).abs();
            prop_assert!(rel(f.slope(l)) <= 1e-6);
            prop_assert!(rel(f.slope(next_down(l))) <= 1e-4, "{} vs {want}", f.slope(next_down(l)));
            let h = l / 1024.0;
            let left = (f.intensity(l) - f.intensity(l - h)) / h;
            let right = (f.intensity(l + h) - f.intensity(l)) / h;
            let beta = alpha / ratio.ln();
            let tol = (beta + alpha + 1.0) / 1024.0 + 1e-3;
            prop_assert!(rel(left) <= tol, "left {left} vs {want}");
            prop_assert!(rel(right) <= tol, "right {right} vs {want}");
        }

        /// As M falls to K the clamp approaches the flat clamp: never more
        /// than M − K above it, and equal beyond L.
        #[test]
        fn flat_limit(k in 1e-2f32..1e2, eps in 1e-6f32..1e-2, l in 0.1f32..10.0, alpha in 0.1f32..4.0, t in 0f32..3.0) {
            let m = k * (1.0 + eps);
            let near_flat = DistanceFalloff::new(k, m, l, alpha).unwrap();
            let flat = DistanceFalloff::new(k, k, l, alpha).unwrap();
            let d = t * l;
            let (a, b) = (near_flat.intensity(d), flat.intensity(d));
            prop_assert!(a >= b && a - b <= m - k, "{a} vs {b} at {d}");
            if d >= l {
                prop_assert_eq!(a, b);
            }
            // M <= K is flat inside L.
            let below = DistanceFalloff::new(k, k * (1.0 - eps), l, alpha).unwrap();
            prop_assert_eq!(below.intensity(d), b);
        }

        #[test]
        fn power_law_beyond_l((k, m, l, alpha) in clamp_params(), t in 1f32..100.0) {
            let f = DistanceFalloff::new(k, m, l, alpha).unwrap();
            let d = t * l;
            let want = f64::from(k) * (f64::from(l) / f64::from(d)).powf(f64::from(alpha));
            prop_assert!((f64::from(f.intensity(d)) - want).abs() <= 1e-6 * want + 1e-37);
            prop_assert!((f64::from(f.factor(d)) - want / f64::from(k)).abs() <= 1e-6 * want / f64::from(k) + 1e-37);
        }

        #[test]
        fn factor_is_intensity_over_k((k, m, l, alpha) in clamp_params(), t in 0f32..4.0) {
            let f = DistanceFalloff::new(k, m, l, alpha).unwrap();
            let d = t * l;
            let ratio = f.intensity(d) / k;
            prop_assert!((f.factor(d) - ratio).abs() <= 1e-6 * ratio);
        }

        #[test]
        fn no_falloff_when_alpha_is_zero(k in finite_nonneg(), m in 1e-3f32..1e3, l in 1e-3f32..1e3, d in not_nan()) {
            let f = DistanceFalloff::new(k, m, l, 0.0).unwrap();
            prop_assert_eq!(f.intensity(d), k);
            prop_assert_eq!(f.factor(d), 1.0);
            prop_assert_eq!(f.slope(d), 0.0);
        }

        #[test]
        fn dark_light_has_factor_one(m in 1e-3f32..1e3, l in 1e-3f32..1e3, alpha in 0f32..8.0, d in not_nan()) {
            let f = DistanceFalloff::new(0.0, m, l, alpha).unwrap();
            prop_assert_eq!(f.factor(d), 1.0);
            if d > 0.0 {
                prop_assert_eq!(f.intensity(d), 0.0);
            }
        }
    }

    /// 8 distances around `l`: mostly beyond it (the lanes' own path),
    /// some inside, at it, at 0, behind, infinite or NaN.
    fn lane_distances(l: f32) -> impl Strategy<Value = [f32; 8]> {
        prop::array::uniform8(prop_oneof![
            8 => (1.0f32..1e4).prop_map(move |x| l * x),
            2 => (0.0f32..1.0).prop_map(move |x| l * x),
            1 => Just(l),
            1 => prop_oneof![
                Just(0.0f32), Just(-0.0f32), Just(-1.0f32),
                Just(f32::INFINITY), Just(f32::NAN),
            ],
            1 => not_nan(),
        ])
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2048))]

        /// `factor_lanes` is `factor` in every lane, bit for bit (any NaN
        /// equal to any NaN), for every kind of falloff.
        #[test]
        fn factor_lanes_is_factor(
            (f, d) in prop_oneof![
                clamp_params().prop_map(|(k, m, l, a)| DistanceFalloff::new(k, m, l, a).unwrap()),
                any_falloff(),
            ]
            .prop_flat_map(|f| (Just(f), lane_distances(f.canonical_distance()))),
        ) {
            let lanes = f.factor_lanes(&d);
            for (d, v) in d.iter().zip(lanes) {
                let one = f.factor(*d);
                prop_assert!(v.to_bits() == one.to_bits() || (v.is_nan() && one.is_nan()), "{:?} at {}: {} != {}", f, d, v, one);
            }
        }
    }
}

mod beam {
    use super::*;
    use std::f32::consts::FRAC_PI_2;

    proptest! {
        #[test]
        fn one_on_the_axis(edge in 1e-6f32..3.0, n in 0f32..100.0) {
            prop_assert_eq!(beam(0.0, edge, n), 1.0);
            prop_assert_eq!(beam_ratio(0.0, n), 1.0);
        }

        #[test]
        fn zero_at_and_beyond_the_edge(edge in 1e-6f32..3.0, n in 1e-3f32..100.0, beyond in finite_nonneg()) {
            prop_assert_eq!(beam(edge, edge, n), 0.0);
            prop_assert_eq!(beam(edge + beyond, edge, n), 0.0);
            prop_assert_eq!(beam(-edge, edge, n), 0.0);
            prop_assert_eq!(beam_ratio(1.0 + beyond, n), 0.0);
        }

        #[test]
        fn non_increasing_outward(edge in 1e-3f32..3.0, n in 0f32..50.0, t1 in 0f32..4.0, t2 in 0f32..4.0) {
            let (inner, outer) = if t1 <= t2 { (t1, t2) } else { (t2, t1) };
            prop_assert!(beam(inner, edge, n) >= beam(outer, edge, n));
            prop_assert!(beam_ratio(inner, n) >= beam_ratio(outer, n));
        }

        #[test]
        fn in_unit_range(theta in not_nan(), edge in not_nan(), n in finite()) {
            let v = beam(theta, edge, n);
            prop_assert!((0.0..=1.0).contains(&v), "beam({theta}, {edge}, {n}) = {v}");
        }

        #[test]
        fn zero_exponent_is_one(theta in not_nan(), edge in not_nan()) {
            prop_assert_eq!(beam(theta, edge, 0.0), 1.0);
            prop_assert_eq!(beam_ratio(theta, 0.0), 1.0);
            prop_assert_eq!(shapeless_beam(theta, 0.0), 1.0);
        }

        #[test]
        fn is_the_normalized_cosine(
            edge in 1e-2f32..1.5,
            n in prop_oneof![Just(1.0f32), Just(2.0f32), 0.1f32..20.0],
            t in 0f32..1.0,
        ) {
            let theta = t * edge;
            let ratio = f64::from(theta) / f64::from(edge);
            let want = (std::f64::consts::FRAC_PI_2 * ratio).cos().powf(f64::from(n));
            prop_assert!((f64::from(beam(theta, edge, n)) - want).abs() <= 2e-6, "{want}");
        }

        #[test]
        fn shapeless_edge_is_ninety_degrees(theta in 0f32..4.0, n in 0f32..10.0) {
            prop_assert_eq!(shapeless_beam(theta, n), beam(theta, FRAC_PI_2, n));
        }
    }
}
