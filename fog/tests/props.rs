//! Property and unit tests of the public API: closed forms for constant
//! light, linearity in the density, step-count and jitter independence for
//! smooth lights, span skipping, the phase functions and the height
//! falloff's closed-form optical depth.
//!
//! Tolerances (relative unless said otherwise):
//! - closed forms for a light constant along the ray: 1e-4 (f32 sums of up
//!   to a few thousand terms; the estimator itself is exact there);
//! - doubling the density without extinction: bit-exact; with extinction
//!   the ratio lies in [2·e^{−σs}, 2] (so ≈ 2 for σs ≪ 1);
//! - 64 vs 1024 steps for the smooth light of `smooth_light`: 5e-4 at the
//!   midpoint (jitter 0.5); with arbitrary jitters, the estimator's
//!   first-order bound σ·h·TV(L) for each (h the step, TV(L) the light's
//!   total variation along the ray), i.e. σ·(h₆₄ + h₁₀₂₄)·TV(L); two
//!   jitters at the same step differ by at most σ·h·TV(L);
//! - spans vs the whole ray for a light that is zero outside the span: the
//!   light vanishes smoothly at the span's ends, so 1e-3;
//! - height falloff optical depth against a 20 000-interval numerical
//!   integral in f64: 1e-4, plus 1e-6 absolute.

use glam::Vec3;
use lightrig_fog::{clip_spans, Fog, HeightFalloff, Phase, Sampling, WHOLE_RAY};
use proptest::prelude::*;
use std::f64::consts::PI;

/// A unit direction from two angles.
fn unit() -> impl Strategy<Value = Vec3> {
    (-1.0f32..1.0, 0.0f32..std::f32::consts::TAU).prop_map(|(z, phi)| {
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z).normalize()
    })
}

fn color() -> impl Strategy<Value = Vec3> {
    (0.0f32..1.0, 0.0f32..1.0, 0.0f32..1.0).prop_map(|(r, g, b)| Vec3::new(r, g, b))
}

fn phase() -> impl Strategy<Value = Phase> {
    prop_oneof![
        Just(Phase::Isotropic),
        (-0.95f32..0.95).prop_map(|g| Phase::henyey_greenstein(g).unwrap()),
    ]
}

fn sampling() -> impl Strategy<Value = Sampling> {
    prop_oneof![
        (1u32..2048).prop_map(Sampling::Steps),
        (0.01f32..5.0).prop_map(Sampling::StepLength),
    ]
}

fn close(got: Vec3, want: Vec3, rel: f32, abs: f32) -> bool {
    (got - want).abs().max_element() <= rel * want.abs().max_element() + abs
}

/// A directional light: constant color from a constant direction.
fn directional(l: Vec3, to_light: Vec3) -> impl Fn(Vec3) -> Option<(Vec3, Vec3)> + Copy {
    move |_| Some((l, to_light))
}

/// A light that varies smoothly along the test rays: a sum of two sines of
/// the position (frequency up to 0.6 per unit), always > 0, from a fixed
/// direction.
fn smooth_light(p: Vec3) -> Option<(Vec3, Vec3)> {
    let v = 1.0 + 0.5 * (0.6 * p.x + 0.3 * p.z).sin() + 0.25 * (0.4 * p.y - 0.2 * p.z).cos();
    Some((Vec3::new(v, 0.5 * v, 0.25 + v), Vec3::new(0.0, 0.6, 0.8)))
}

mod closed_form {
    use super::*;

    proptest! {
        #[test]
        fn constant_light_without_extinction(
            sigma in 0.0f32..2.0, s in 0.01f32..50.0, l in color(), c in color(),
            p in phase(), to_light in unit(), dir in unit(),
            sampling in sampling(), jitter in 0.0f32..1.0,
        ) {
            let fog = Fog::new(sigma, c)?.with_phase(p)?.with_sampling(sampling)?;
            let got = fog.integrate(Vec3::ONE, dir, s, WHOLE_RAY, jitter, directional(l, to_light));
            let want = sigma * s * l * c * p.factor(-to_light.dot(dir));
            prop_assert!(close(got, want, 1e-4, 1e-7), "{got} vs {want}");
        }

        #[test]
        fn constant_light_with_extinction(
            sigma in 0.0f32..2.0, s in 0.01f32..50.0, l in color(), c in color(),
            to_light in unit(), dir in unit(), sampling in sampling(), jitter in 0.0f32..1.0,
        ) {
            let fog = Fog::new(sigma, c)?.with_sampling(sampling)?.with_extinction(true);
            let got = fog.integrate(Vec3::ONE, dir, s, WHOLE_RAY, jitter, directional(l, to_light));
            let want = l * c * -(-sigma * s).exp_m1();
            prop_assert!(close(got, want, 1e-4, 1e-7), "{got} vs {want}");
            let t = fog.transmittance(Vec3::ONE, dir, s);
            prop_assert!((t - (-sigma * s).exp()).abs() <= 1e-6);
        }

        /// With height falloff the weights are exact too: L·color·τ without
        /// extinction, L·color·(1 − T) with it.
        #[test]
        fn constant_light_in_height_fog(
            sigma in 0.0f32..2.0, s in 0.01f32..50.0, l in color(),
            base in -5.0f32..5.0, rate in 0.0f32..3.0, oy in -5.0f32..5.0,
            dir in unit(), sampling in sampling(), jitter in 0.0f32..1.0,
        ) {
            let hf = HeightFalloff::new(base, rate)?;
            let fog = Fog::new(sigma, Vec3::ONE)?.with_sampling(sampling)?.with_height(Some(hf));
            let origin = Vec3::new(0.0, oy, 0.0);
            let light = directional(l, Vec3::Y);
            let tau = fog.optical_depth(origin, dir, s);
            let got = fog.integrate(origin, dir, s, WHOLE_RAY, jitter, light);
            prop_assert!(close(got, l * tau, 1e-4, 1e-7), "{got} vs {}", l * tau);
            let fog = fog.with_extinction(true);
            let got = fog.integrate(origin, dir, s, WHOLE_RAY, jitter, light);
            let want = l * -(-tau).exp_m1();
            prop_assert!(close(got, want, 1e-4, 1e-7), "{got} vs {want}");
            prop_assert!((fog.transmittance(origin, dir, s) - (-tau).exp()).abs() <= 1e-6);
        }
    }

    #[test]
    fn transmittance_is_one_without_extinction() {
        let fog = Fog::new(1.0, Vec3::ONE).unwrap();
        assert_eq!(fog.transmittance(Vec3::ZERO, Vec3::X, 100.0), 1.0);
        assert_eq!(fog.optical_depth(Vec3::ZERO, Vec3::X, 100.0), 100.0);
        assert_eq!(fog.optical_depth(Vec3::ZERO, Vec3::X, -1.0), 0.0);
        let fog = fog.with_extinction(true);
        assert_eq!(fog.transmittance(Vec3::ZERO, Vec3::X, f32::INFINITY), 0.0);
    }
}

mod density {
    use super::*;

    proptest! {
        /// Without extinction the result is linear in σ, bit for bit.
        #[test]
        fn doubling_the_density_doubles_the_fog_exactly(
            sigma in 1e-4f32..1.0, s in 0.1f32..30.0, dir in unit(),
            p in phase(), sampling in sampling(), jitter in 0.0f32..1.0,
            height in prop::option::of((-3.0f32..3.0, 0.0f32..2.0)),
        ) {
            let hf = height.map(|(b, r)| HeightFalloff::new(b, r).unwrap());
            let fog = |sigma| {
                Fog::new(sigma, Vec3::new(1.0, 0.7, 0.3)).unwrap()
                    .with_phase(p).unwrap()
                    .with_sampling(sampling).unwrap()
                    .with_height(hf)
            };
            let origin = Vec3::new(-2.0, 1.0, 0.5);
            let one = fog(sigma).integrate(origin, dir, s, WHOLE_RAY, jitter, smooth_light);
            let two = fog(2.0 * sigma).integrate(origin, dir, s, WHOLE_RAY, jitter, smooth_light);
            prop_assert_eq!(two, 2.0 * one);
        }

        /// With extinction every stratum's weight ratio lies in
        /// [2·e^{−τ}, 2], hence so does the total's: ≈ 2 for thin fog.
        #[test]
        fn doubling_thin_fog_with_extinction_nearly_doubles(
            sigma in 1e-4f32..0.5, s in 0.1f32..30.0, dir in unit(),
            sampling in sampling(), jitter in 0.0f32..1.0,
        ) {
            let fog = |sigma| {
                Fog::new(sigma, Vec3::ONE).unwrap()
                    .with_sampling(sampling).unwrap()
                    .with_extinction(true)
            };
            let origin = Vec3::new(-2.0, 1.0, 0.5);
            let one = fog(sigma).integrate(origin, dir, s, WHOLE_RAY, jitter, smooth_light);
            let two = fog(2.0 * sigma).integrate(origin, dir, s, WHOLE_RAY, jitter, smooth_light);
            let lo = 2.0 * (-sigma * s).exp() * (1.0 - 1e-4);
            let hi = 2.0 * (1.0 + 1e-4);
            for (a, b) in two.to_array().into_iter().zip(one.to_array()) {
                let ratio = a / b;
                prop_assert!(ratio >= lo && ratio <= hi, "ratio {ratio}, σs = {}", sigma * s);
            }
        }

        /// No fog, no light, no closure calls.
        #[test]
        fn zero_density_is_exactly_zero(
            s in 0.0f32..100.0, dir in unit(), p in phase(), sampling in sampling(),
            ext in any::<bool>(), jitter in 0.0f32..1.0,
        ) {
            let fog = Fog::new(0.0, Vec3::ONE)?.with_phase(p)?.with_sampling(sampling)?
                .with_extinction(ext)
                .with_height(Some(HeightFalloff::new(0.0, 1.0)?));
            let mut calls = 0;
            let got = fog.integrate(Vec3::ZERO, dir, s, WHOLE_RAY, jitter, |p| {
                calls += 1;
                smooth_light(p)
            });
            prop_assert_eq!(got, Vec3::ZERO);
            prop_assert_eq!(calls, 0);
            prop_assert_eq!(fog.transmittance(Vec3::ZERO, dir, s), 1.0);
            prop_assert_eq!(fog.optical_depth(Vec3::ZERO, dir, s), 0.0);
        }
    }

    #[test]
    fn new_refuses_bad_density_and_color() {
        assert!(Fog::new(-0.1, Vec3::ONE).is_err());
        assert!(Fog::new(f32::INFINITY, Vec3::ONE).is_err());
        assert!(Fog::new(f32::NAN, Vec3::ONE).is_err());
        let e = Fog::new(0.1, Vec3::new(1.0, -1.0, 0.0)).unwrap_err();
        assert_eq!(e.parameter(), "color");
        let fog = Fog::new(0.1, Vec3::ONE).unwrap();
        assert!(fog.with_phase(Phase::HenyeyGreenstein { g: 1.0 }).is_err());
        assert!(fog.with_sampling(Sampling::Steps(0)).is_err());
    }
}

mod sampling {
    use super::*;

    fn smooth_fog(sigma: f32, ext: bool, steps: u32) -> Fog {
        Fog::new(sigma, Vec3::ONE)
            .unwrap()
            .with_sampling(Sampling::Steps(steps))
            .unwrap()
            .with_extinction(ext)
    }

    /// The total variation of `smooth_light` along the ray, per channel, in
    /// f64 over 20 000 pieces (the light's direction is constant, so the
    /// isotropic factor is 1).
    fn variation(origin: Vec3, dir: Vec3, s: f32) -> Vec3 {
        let n = 20_000;
        let at = |i: usize| {
            smooth_light(origin + dir * (s * i as f32 / n as f32))
                .unwrap()
                .0
        };
        (1..=n).map(|i| (at(i) - at(i - 1)).abs()).sum()
    }

    /// Per channel, `|a − b| <= bound` (plus f32 rounding of the sums).
    fn within(a: Vec3, b: Vec3, bound: Vec3) -> bool {
        let slack = 1e-5 * a.abs().max(b.abs());
        ((a - b).abs() - bound - slack).max_element() <= 0.0
    }

    proptest! {
        /// With the midpoint (jitter 0.5) the rule is second order: 64 and
        /// 1024 steps agree to 5e-4 relative.
        #[test]
        fn the_step_count_does_not_matter_at_the_midpoint(
            sigma in 0.01f32..0.3, s in 1.0f32..20.0, dir in unit(), ext in any::<bool>(),
        ) {
            let origin = Vec3::new(1.0, -1.0, 2.0);
            let coarse = smooth_fog(sigma, ext, 64).integrate(origin, dir, s, WHOLE_RAY, 0.5, smooth_light);
            let fine = smooth_fog(sigma, ext, 1024).integrate(origin, dir, s, WHOLE_RAY, 0.5, smooth_light);
            prop_assert!(close(coarse, fine, 5e-4, 0.0), "{coarse} vs {fine}");
        }

        /// With any jitters, each estimate is within σ·h·TV(L) of the
        /// integral (every stratum's weight is at most σ·h, and the light
        /// varies by at most its variation over the stratum), so 64 and 1024
        /// steps agree within σ·(h₆₄ + h₁₀₂₄)·TV(L).
        #[test]
        fn the_step_count_does_not_matter_beyond_the_first_order_bound(
            sigma in 0.01f32..0.3, s in 1.0f32..20.0, dir in unit(), ext in any::<bool>(),
            j64 in 0.0f32..1.0, j1024 in 0.0f32..1.0,
        ) {
            let origin = Vec3::new(1.0, -1.0, 2.0);
            let coarse = smooth_fog(sigma, ext, 64).integrate(origin, dir, s, WHOLE_RAY, j64, smooth_light);
            let fine = smooth_fog(sigma, ext, 1024).integrate(origin, dir, s, WHOLE_RAY, j1024, smooth_light);
            let bound = sigma * (s / 64.0 + s / 1024.0) * variation(origin, dir, s);
            prop_assert!(within(coarse, fine, bound), "{coarse} vs {fine}, bound {bound}");
        }

        /// Two jitters sample the same strata at two points each, so they
        /// differ by at most σ·h·TV(L); the same jitter gives the same bits.
        #[test]
        fn jitter_changes_the_result_only_within_the_sampling_tolerance(
            sigma in 0.01f32..0.3, s in 1.0f32..20.0, dir in unit(), ext in any::<bool>(),
            jitter in 0.0f32..1.0,
        ) {
            let fog = smooth_fog(sigma, ext, 64);
            let origin = Vec3::new(1.0, -1.0, 2.0);
            let mid = fog.integrate(origin, dir, s, WHOLE_RAY, 0.5, smooth_light);
            let got = fog.integrate(origin, dir, s, WHOLE_RAY, jitter, smooth_light);
            let bound = sigma * (s / 64.0) * variation(origin, dir, s);
            prop_assert!(within(got, mid, bound), "{got} vs {mid}, bound {bound}");
            let again = fog.integrate(origin, dir, s, WHOLE_RAY, jitter, smooth_light);
            prop_assert_eq!(got.to_array().map(f32::to_bits), again.to_array().map(f32::to_bits));
        }
    }

    /// The bound above is not slack: a jitter of 0 vs 1 moves the result by
    /// a good fraction of it, and the move shrinks 16-fold from 64 to 1024
    /// steps (first order in the step).
    #[test]
    fn the_jitter_effect_is_first_order_in_the_step() {
        let (origin, s) = (Vec3::new(1.0, -1.0, 2.0), 15.0);
        let dir = Vec3::new(0.3, 0.1, 1.0).normalize();
        let spread = |steps| {
            let fog = smooth_fog(0.1, false, steps);
            let lo = fog.integrate(origin, dir, s, WHOLE_RAY, 0.0, smooth_light);
            let hi = fog.integrate(origin, dir, s, WHOLE_RAY, 1.0, smooth_light);
            (hi - lo).abs().x
        };
        let (s64, s1024) = (spread(64), spread(1024));
        let bound = 0.1 * (s / 64.0) * variation(origin, dir, s).x;
        assert!(s64 <= bound && s64 > 0.1 * bound, "{s64} vs bound {bound}");
        assert!((s64 / s1024 - 16.0).abs() < 0.5, "{s64} / {s1024}");
    }

    #[test]
    fn step_length_sets_the_number_of_calls() {
        let fog = Fog::new(0.1, Vec3::ONE)
            .unwrap()
            .with_sampling(Sampling::StepLength(0.5))
            .unwrap();
        let mut ts = Vec::new();
        fog.integrate(Vec3::ZERO, Vec3::Z, 2.2, WHOLE_RAY, 0.5, |p| {
            ts.push(p.z);
            None
        });
        // ceil(2.2 / 0.5) = 5 strata of 0.44, sampled at their midpoints.
        let want: Vec<f32> = (0..5).map(|i| (i as f32 + 0.5) * 0.44).collect();
        assert_eq!(ts.len(), 5);
        for (t, w) in ts.iter().zip(&want) {
            assert!((t - w).abs() < 1e-5, "{ts:?}");
        }
    }

    #[test]
    fn jitter_outside_the_unit_interval_is_clamped() {
        let fog = smooth_fog(0.1, false, 16);
        let run = |j| fog.integrate(Vec3::ZERO, Vec3::Z, 5.0, WHOLE_RAY, j, smooth_light);
        assert_eq!(run(-3.0), run(0.0));
        assert_eq!(run(7.0), run(1.0));
        assert_eq!(run(f32::NAN), run(0.5));
    }
}

mod spans {
    use super::*;

    /// A light that is zero outside t in [a, b] on the +Z ray from the
    /// origin, rising and falling smoothly (sin²) inside.
    fn bump(a: f32, b: f32) -> impl Fn(Vec3) -> Option<(Vec3, Vec3)> {
        move |p| {
            let u = (p.z - a) / (b - a);
            if !(0.0..=1.0).contains(&u) {
                return None;
            }
            let v = (std::f32::consts::PI * u).sin().powi(2);
            Some((Vec3::splat(v), Vec3::X))
        }
    }

    proptest! {
        #[test]
        fn a_span_gives_the_same_fog_with_fewer_calls(
            a in 0.0f32..15.0, w in 1.0f32..5.0, ext in any::<bool>(),
            p in phase(), jitter in 0.0f32..1.0,
        ) {
            let (s, b) = (20.0, a + w);
            let fog = Fog::new(0.2, Vec3::ONE)?.with_phase(p)?
                .with_sampling(Sampling::Steps(1024))?.with_extinction(ext);
            let light = bump(a, b);
            let (mut all_calls, mut span_calls) = (0u32, 0u32);
            let all = fog.integrate(Vec3::ZERO, Vec3::Z, s, WHOLE_RAY, jitter, |p| {
                all_calls += 1;
                light(p)
            });
            let lit = fog.integrate(Vec3::ZERO, Vec3::Z, s, &[(a, b)], jitter, |p| {
                span_calls += 1;
                light(p)
            });
            prop_assert!(close(lit, all, 1e-3, 0.0), "{lit} vs {all}");
            prop_assert_eq!(all_calls, 1024);
            // The same step inside the span: ceil(1024 · w / s) calls.
            prop_assert_eq!(span_calls, ((b.min(s) - a) / s * 1024.0).ceil() as u32);
            prop_assert!(span_calls < all_calls / 3);
        }
    }

    #[test]
    fn overlapping_and_clipped_spans_count_once() {
        let fog = Fog::new(0.1, Vec3::ONE)
            .unwrap()
            .with_sampling(Sampling::StepLength(0.1))
            .unwrap();
        let light = directional(Vec3::ONE, Vec3::X);
        let run =
            |spans: &[(f32, f32)]| fog.integrate(Vec3::ZERO, Vec3::Z, 10.0, spans, 0.5, light);
        let want = run(&[(-5.0, 12.0)]);
        assert!(close(want, Vec3::splat(1.0), 1e-5, 0.0));
        let got = run(&[
            (-1.0, 4.0),
            (3.0, 6.0),
            (5.0, 5.5),
            (f32::NAN, 1.0),
            (6.0, 20.0),
        ]);
        assert!(close(got, want, 1e-5, 0.0), "{got}");
        assert_eq!(run(&[]), Vec3::ZERO);
        assert_eq!(run(&[(11.0, 12.0), (3.0, 2.0)]), Vec3::ZERO);
        // An unordered list, tidied first.
        let mut spans = [(6.0, 20.0), (-1.0, 4.0), (3.0, 6.5)];
        let n = clip_spans(&mut spans, 10.0);
        assert_eq!(&spans[..n], &[(0.0, 10.0)]);
    }

    #[test]
    fn an_unbounded_segment_samples_the_finite_spans() {
        let fog = Fog::new(0.1, Vec3::ONE)
            .unwrap()
            .with_sampling(Sampling::Steps(8))
            .unwrap();
        let mut calls = 0;
        let light = directional(Vec3::ONE, Vec3::X);
        let got = fog.integrate(
            Vec3::ZERO,
            Vec3::Z,
            f32::INFINITY,
            &[(2.0, 4.0), (30.0, f32::INFINITY)],
            0.5,
            |p| {
                calls += 1;
                light(p)
            },
        );
        // Step 4 / 8 over [2, 4]; the unbounded span is skipped.
        assert_eq!(calls, 4);
        assert!(close(got, Vec3::splat(0.2), 1e-5, 0.0), "{got}");
        // No finite span at all: nothing.
        assert_eq!(
            fog.integrate(Vec3::ZERO, Vec3::Z, f32::INFINITY, WHOLE_RAY, 0.5, light),
            Vec3::ZERO
        );
    }
}

mod phase {
    use super::*;

    /// (1/2)∫₋₁¹ factor(c) dc: the mean over the sphere, by Simpson's rule in
    /// f64 over the f32 function.
    fn sphere_mean(p: Phase) -> f64 {
        let n = 200_000;
        let h = 2.0 / n as f64;
        let f = |i: usize| f64::from(p.factor((-1.0 + i as f64 * h) as f32));
        let mut sum = f(0) + f(n);
        for i in 1..n {
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i);
        }
        sum * h / 3.0 / 2.0
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        #[test]
        fn henyey_greenstein_has_mean_one_over_the_sphere(g in -0.9f32..0.9) {
            let p = Phase::henyey_greenstein(g)?;
            let mean = sphere_mean(p);
            prop_assert!((mean - 1.0).abs() < 1e-4, "g = {g}: mean {mean}");
            // eval integrates to 1 over the sphere: 4π · mean(eval) = 1.
            let c = 0.3f32;
            prop_assert!((f64::from(p.eval(c)) * 4.0 * PI - f64::from(p.factor(c))).abs() < 1e-5);
        }

        #[test]
        fn g_zero_is_isotropic(c in -1.0f32..1.0) {
            prop_assert_eq!(Phase::henyey_greenstein(0.0)?.factor(c), 1.0);
            prop_assert_eq!(Phase::Isotropic.factor(c), 1.0);
        }

        /// g > 0: brighter looking into the light than with the light behind
        /// the viewer, and monotone in between; g < 0 the reverse.
        #[test]
        fn forward_scattering_is_larger_toward_the_light(g in 0.01f32..0.95, c0 in -1.0f32..1.0, c1 in -1.0f32..1.0) {
            let p = Phase::henyey_greenstein(g)?;
            let q = Phase::henyey_greenstein(-g)?;
            let (lo, hi) = if c0 < c1 { (c0, c1) } else { (c1, c0) };
            prop_assert!(p.factor(lo) >= p.factor(hi));
            prop_assert!(q.factor(lo) <= q.factor(hi));
            prop_assert!(p.factor(-1.0) > p.factor(1.0));
        }
    }

    #[test]
    fn isotropic_sphere_mean_is_one() {
        assert!((sphere_mean(Phase::Isotropic) - 1.0).abs() < 1e-12);
    }

    /// Through `integrate`: a directional light straight ahead of the viewer
    /// glows brighter with g > 0 than the same light behind the viewer.
    #[test]
    fn forward_scattering_through_integrate() {
        let fog = Fog::new(0.1, Vec3::ONE)
            .unwrap()
            .with_phase(Phase::henyey_greenstein(0.7).unwrap())
            .unwrap();
        let dir = Vec3::Z;
        let into = fog.integrate(
            Vec3::ZERO,
            dir,
            5.0,
            WHOLE_RAY,
            0.5,
            directional(Vec3::ONE, dir),
        );
        let away = fog.integrate(
            Vec3::ZERO,
            dir,
            5.0,
            WHOLE_RAY,
            0.5,
            directional(Vec3::ONE, -dir),
        );
        let iso = Fog::new(0.1, Vec3::ONE).unwrap().integrate(
            Vec3::ZERO,
            dir,
            5.0,
            WHOLE_RAY,
            0.5,
            directional(Vec3::ONE, dir),
        );
        assert!(
            into.x > 10.0 * iso.x && away.x < 0.5 * iso.x,
            "{into} {away} {iso}"
        );
    }
}

mod height {
    use super::*;

    /// ∫₀ᵗ σ(y(u)) du by the midpoint rule over 20 000 intervals in f64,
    /// straight from the definition of the density.
    fn numeric_depth(density: f64, base: f64, rate: f64, oy: f64, dy: f64, t: f64) -> f64 {
        let n = 20_000;
        let h = t / n as f64;
        (0..n)
            .map(|i| {
                let y = oy + dy * (i as f64 + 0.5) * h;
                density
                    * if y <= base {
                        1.0
                    } else {
                        (-rate * (y - base)).exp()
                    }
            })
            .sum::<f64>()
            * h
    }

    proptest! {
        #[test]
        fn closed_form_optical_depth_matches_numeric_integration(
            density in 0.0f32..3.0, base in -10.0f32..10.0, rate in 0.0f32..4.0,
            oy in -20.0f32..20.0, dir in unit(), t in 0.0f32..60.0,
        ) {
            let fog = Fog::new(density, Vec3::ONE)?.with_height(Some(HeightFalloff::new(base, rate)?));
            let origin = Vec3::new(3.0, oy, -1.0);
            let got = f64::from(fog.optical_depth(origin, dir, t));
            let want = numeric_depth(
                f64::from(density), f64::from(base), f64::from(rate),
                f64::from(oy), f64::from(dir.y), f64::from(t),
            );
            prop_assert!((got - want).abs() <= 1e-4 * want + 1e-6, "{got} vs {want}");
            // And the density at a point agrees with the definition.
            let p = origin + dir * t;
            let d = if p.y <= base { density } else { density * (-rate * (p.y - base)).exp() };
            prop_assert!((fog.density_at(p) - d).abs() <= 1e-6 * density);
        }
    }

    #[test]
    fn zero_rate_is_constant_fog() {
        let fog = Fog::new(0.3, Vec3::ONE).unwrap();
        let graded = fog.with_height(Some(HeightFalloff::new(0.0, 0.0).unwrap()));
        let dir = Vec3::new(0.0, 0.6, 0.8);
        let a = fog.integrate(Vec3::ZERO, dir, 9.0, WHOLE_RAY, 0.3, smooth_light);
        let b = graded.integrate(Vec3::ZERO, dir, 9.0, WHOLE_RAY, 0.3, smooth_light);
        assert!(close(a, b, 1e-6, 0.0), "{a} vs {b}");
    }
}
