//! Distance falloff with the smooth clamp of appendix B.

use crate::Error;

/// Intensity as a function of distance: the inverse power law `K (L/d)^α`
/// beyond the canonical distance `L`, and inside it the "Gaussian-like"
/// clamp `M e^{s (d/L)^β}` of appendix B, which meets the power law at
/// `d = L` with the same value `K` and the same slope `−Kα/L`, and rises to
/// the maximum intensity `M` at the light.
///
/// ```text
///        ⎧ M e^{s (d/L)^β}   d < L        s = ln(K/M) < 0
/// I(d) = ⎨                                β = −α/s > 0
///        ⎩ K (L/d)^α         d ≥ L
/// ```
///
/// The parameters, in the paper's names:
///
/// | | meaning | range | [`Default`] |
/// |---|---|---|---|
/// | `K` | intensity at the canonical distance | finite, >= 0 | 1 |
/// | `M` | maximum intensity, at `d = 0` (absolute, same units as `K`) | finite, > 0 | 2 |
/// | `L` | canonical distance, light-space units | finite, > 0 | 1 |
/// | `α` | attenuation exponent (2 is the physical inverse square) | finite, >= 0 | 0 |
///
/// The default (`α = 0`) is no falloff at all.
///
/// # Limits and degenerate cases
///
/// Each is the limit of the general formula, so nothing jumps when a
/// parameter crosses into it:
///
/// - **`α = 0`: no falloff.** `I(d) = K` for every `d`; `M` is ignored.
/// - **`M <= K`: a flat clamp.** As `M` falls to `K`, `β` grows without
///   bound and the clamp flattens; its limit is `I(d) = K` for `d < L`, which
///   is what `M <= K` means. (Its slope then jumps from 0 to `−Kα/L` at `L`:
///   the Mach band the paper's curve avoids. Choose `M > K` to avoid it.)
/// - **`K = 0`: a dark light.** The pointwise limit as `K` falls to 0:
///   `I(0) = M` and `I(d) = 0` for every `d > 0`. [`DistanceFalloff::factor`]
///   is 1 (it cannot divide by zero, and a light of intensity 0 is dark
///   whatever its shape).
/// - **`d <= 0`** (at or behind the light): `I = M`, or `K` in the flat
///   cases (`α = 0` or `M <= K`).
/// - **`d = +∞`**: `I = 0` when `α > 0`.
///
/// `I(d)` is always in `[0, max(M, K)]`, non-increasing in `d`, continuous
/// (except at `d = 0` for `K = 0`), and never NaN or infinite for a non-NaN
/// `d`. A NaN `d` gives NaN.
///
/// # Precision
///
/// Inputs and outputs are `f32`; the curve is evaluated in `f64` in the
/// form `I(d) = K e^{s·expm1(β ln(d/L))}` for `d < L`, which stays accurate
/// when `K/M` is close to 1 (`β` huge, `(d/L)^β` underflowing) and when
/// `M/K` is so large that `e^s` would underflow. `s` is computed as
/// `−ln_1p((M − K)/K)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DistanceFalloff {
    k: f32,
    m: f32,
    l: f32,
    alpha: f32,
    shape: Shape,
}

/// Which branch of the definition applies inside `L`, decided once.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shape {
    /// `α = 0`: `I = K` everywhere.
    Constant,
    /// `M <= K`: `I = K` inside `L`.
    Flat,
    /// `K = 0 < M`: `I = M` at 0, 0 beyond.
    Dark,
    /// The appendix's curve, `M > K > 0`, `α > 0`.
    Clamp {
        /// `s = ln(K/M) < 0`.
        s: f64,
        /// `β = −α/s > 0`.
        beta: f64,
        /// `M/K` as an `f32`, the largest factor (finite, checked).
        max_factor: f32,
    },
}

impl Default for DistanceFalloff {
    /// `K = 1`, `M = 2`, `L = 1`, `α = 0`: no falloff.
    fn default() -> Self {
        Self {
            k: 1.0,
            m: 2.0,
            l: 1.0,
            alpha: 0.0,
            shape: Shape::Constant,
        }
    }
}

impl DistanceFalloff {
    /// The falloff with intensity `k` (K) at canonical distance `l` (L),
    /// maximum intensity `m` (M) and exponent `alpha` (α); see the type's
    /// documentation for ranges and the degenerate cases.
    ///
    /// # Errors
    ///
    /// [`ErrorKind::NotANumber`](crate::ErrorKind::NotANumber) if any value is NaN; [`ErrorKind::OutOfRange`](crate::ErrorKind::OutOfRange) if
    /// any is infinite, `k < 0`, `m <= 0`, `l <= 0`, `alpha < 0`, or (when
    /// there is a clamp, `alpha > 0` and `m > k > 0`) `m / k` exceeds
    /// `f32::MAX`, so that [`DistanceFalloff::factor`] could not be
    /// represented. Never panics.
    pub fn new(k: f32, m: f32, l: f32, alpha: f32) -> Result<Self, Error> {
        Error::check(
            "intensity K",
            k,
            k.is_finite() && k >= 0.0,
            "finite and >= 0",
        )?;
        Error::check(
            "max intensity M",
            m,
            m.is_finite() && m > 0.0,
            "finite and > 0",
        )?;
        Error::check(
            "canonical distance L",
            l,
            l.is_finite() && l > 0.0,
            "finite and > 0",
        )?;
        Error::check(
            "exponent alpha",
            alpha,
            alpha.is_finite() && alpha >= 0.0,
            "finite and >= 0",
        )?;
        let shape = if alpha == 0.0 {
            Shape::Constant
        } else if m <= k {
            Shape::Flat
        } else if k == 0.0 {
            Shape::Dark
        } else {
            let (k64, m64) = (f64::from(k), f64::from(m));
            let ratio = m64 / k64;
            Error::check(
                "max intensity M",
                m,
                ratio <= f64::from(f32::MAX),
                "at most f32::MAX times the intensity K",
            )?;
            // M - K is exact in f64 (both are f32), so s keeps its relative
            // precision even when M is within an ulp of K.
            let s = -((m64 - k64) / k64).ln_1p();
            Shape::Clamp {
                s,
                beta: -f64::from(alpha) / s,
                max_factor: ratio as f32,
            }
        };
        Ok(Self {
            k,
            m,
            l,
            alpha,
            shape,
        })
    }

    /// The intensity K at the canonical distance (everywhere when there is
    /// no falloff), >= 0.
    #[inline]
    #[must_use]
    pub fn nominal_intensity(&self) -> f32 {
        self.k
    }

    /// The maximum intensity M, > 0, as given (it only matters when it
    /// exceeds K and `α > 0`).
    #[inline]
    #[must_use]
    pub fn max_intensity(&self) -> f32 {
        self.m
    }

    /// The canonical distance L, > 0, light-space units.
    #[inline]
    #[must_use]
    pub fn canonical_distance(&self) -> f32 {
        self.l
    }

    /// The attenuation exponent α, >= 0.
    #[inline]
    #[must_use]
    pub fn exponent(&self) -> f32 {
        self.alpha
    }

    /// Whether the intensity is the same at every distance (`α = 0`), so
    /// that [`DistanceFalloff::factor`] is 1 and a light can skip it.
    #[inline]
    #[must_use]
    pub fn is_constant(&self) -> bool {
        matches!(self.shape, Shape::Constant)
    }

    /// The intensity `I(d)` at distance `d` from the light (light-space
    /// units), in `[0, max(M, K)]`; see the type's documentation for the
    /// formula and every edge case. Finite for every non-NaN `d`; NaN for a
    /// NaN `d` (or `K` when there is no falloff). Never panics.
    #[inline]
    #[must_use]
    pub fn intensity(&self, d: f32) -> f32 {
        match self.shape {
            Shape::Constant => self.k,
            _ if d >= self.l => self.power_law(d),
            Shape::Flat => {
                if d.is_nan() {
                    d
                } else {
                    self.k
                }
            }
            Shape::Dark => {
                if d <= 0.0 {
                    self.m
                } else {
                    d * 0.0 // 0, or NaN for a NaN d
                }
            }
            Shape::Clamp { s, beta, .. } => {
                if d <= 0.0 {
                    self.m
                } else {
                    let i = f64::from(self.k) * Self::inner_log_factor(s, beta, self.x(d)).exp();
                    (i as f32).clamp(self.k, self.m)
                }
            }
        }
    }

    /// The multiplier a light applies to its nominal intensity K at distance
    /// `d`: `I(d) / K`, in `[0, max(M/K, 1)]`; exactly 1 at `d = L`, and 1
    /// everywhere when there is no falloff or when `K = 0` (a dark light has
    /// no shape to give). Finite for every non-NaN `d`. Never panics.
    #[inline]
    #[must_use]
    pub fn factor(&self, d: f32) -> f32 {
        match self.shape {
            Shape::Constant | Shape::Dark => 1.0,
            _ if d >= self.l => self.power_ratio(d) as f32,
            Shape::Flat => {
                if d.is_nan() {
                    d
                } else {
                    1.0
                }
            }
            Shape::Clamp {
                s,
                beta,
                max_factor,
            } => {
                if d <= 0.0 {
                    max_factor
                } else {
                    let f = Self::inner_log_factor(s, beta, self.x(d)).exp();
                    (f as f32).clamp(1.0, max_factor)
                }
            }
        }
    }

    /// [`DistanceFalloff::factor`] at every distance of `d`, bit for bit
    /// (property-tested). Beyond `L` with the inverse square or the
    /// inverse law (`α` 2 or 1, no `powf`), the power law's arithmetic
    /// runs over all the lanes at once, branch-free, so that the compiler
    /// can keep it in SIMD registers; the other distances (inside `L`,
    /// NaN) and the other exponents go through `factor` one by one.
    #[inline]
    #[must_use]
    pub fn factor_lanes<const N: usize>(&self, d: &[f32; N]) -> [f32; N] {
        if matches!(self.shape, Shape::Constant | Shape::Dark) {
            return [1.0; N];
        }
        if !(self.alpha == 2.0 || self.alpha == 1.0) {
            return d.map(|d| self.factor(d));
        }
        // `power_ratio`, in every lane.
        let l = f64::from(self.l);
        let mut out = [0.0f32; N];
        if self.alpha == 2.0 {
            for (o, &d) in out.iter_mut().zip(d) {
                let r = l / f64::from(d);
                *o = (r * r) as f32;
            }
        } else {
            for (o, &d) in out.iter_mut().zip(d) {
                *o = (l / f64::from(d)) as f32;
            }
        }
        // The lanes inside `L` (or NaN), alone.
        let beyond = |d: f32| d >= self.l;
        if !d.iter().fold(true, |all, &d| all & beyond(d)) {
            for (o, &d) in out.iter_mut().zip(d) {
                if !beyond(d) {
                    *o = self.factor(d);
                }
            }
        }
        out
    }

    /// The slope `I'(d)`, intensity per light-space unit, <= 0: the
    /// analytic derivative of [`DistanceFalloff::intensity`].
    ///
    /// - `d >= L`: `−α I(d) / d`; at `d = L` it is `−Kα/L`, which the clamp
    ///   matches from the inside. 0 at `d = +∞`.
    /// - `0 < d < L` (the clamp): `−α I(d) (d/L)^(β−1) / L`.
    /// - `d = 0`: the right-hand slope: 0 when `β > 1`, `−αM/L` when
    ///   `β = 1`, and −∞ when `β < 1` (the clamp has a vertical tangent at
    ///   the light: `β < 1` whenever `α < ln(M/K)`) or `K = 0`.
    /// - `d < 0`, no falloff (`α = 0`), and inside `L` for a flat clamp
    ///   (`M <= K`): 0. A flat clamp's slope jumps at `L`.
    ///
    /// Near `d = 0` with `β < 1`, or for an extreme `α`, the true slope can
    /// exceed the `f32` range and comes out as −∞. NaN for a NaN `d`. Never
    /// panics.
    #[must_use]
    pub fn slope(&self, d: f32) -> f32 {
        let alpha = f64::from(self.alpha);
        match self.shape {
            Shape::Constant => 0.0,
            _ if d >= self.l => {
                let i = f64::from(self.k) * self.power_ratio(d);
                (-alpha * i / f64::from(d)) as f32
            }
            _ if d < 0.0 => 0.0,
            Shape::Flat => d * 0.0,
            Shape::Dark => {
                if d == 0.0 {
                    f32::NEG_INFINITY
                } else {
                    d * 0.0
                }
            }
            Shape::Clamp { s, beta, .. } => {
                let l = f64::from(self.l);
                if d == 0.0 {
                    return if beta > 1.0 {
                        0.0
                    } else if beta == 1.0 {
                        (-alpha * f64::from(self.m) / l) as f32
                    } else {
                        f32::NEG_INFINITY
                    };
                }
                let x = self.x(d);
                let i = f64::from(self.k) * Self::inner_log_factor(s, beta, x).exp();
                // (d/L)^(β−1) / L, in the log domain so that neither factor
                // overflows or underflows on its own.
                (-alpha * i * ((beta - 1.0) * x.ln()).exp() / l) as f32
            }
        }
    }

    /// `d / L` in `f64`; `d > 0`.
    #[inline]
    fn x(&self, d: f32) -> f64 {
        f64::from(d) / f64::from(self.l)
    }

    /// `ln(I(d)/K)` inside `L`: `s (x^β − 1) = s·expm1(β ln x)`, for
    /// `0 < x < 1`. It lies in `(0, −s)`: `I` is between `K` and `M`.
    #[inline]
    fn inner_log_factor(s: f64, beta: f64, x: f64) -> f64 {
        s * (beta * x.ln()).exp_m1()
    }

    /// `(L/d)^α` for `d >= L`, in `(0, 1]` (0 at `d = +∞`). The inverse
    /// square and the inverse law skip `powf`.
    #[inline]
    fn power_ratio(&self, d: f32) -> f64 {
        let r = f64::from(self.l) / f64::from(d);
        if self.alpha == 2.0 {
            r * r
        } else if self.alpha == 1.0 {
            r
        } else {
            r.powf(f64::from(self.alpha))
        }
    }

    /// `K (L/d)^α` for `d >= L`, at most K.
    #[inline]
    fn power_law(&self, d: f32) -> f32 {
        ((f64::from(self.k) * self.power_ratio(d)) as f32).min(self.k)
    }
}

#[cfg(test)]
mod tests {
    //! Checks in `f64`, on the private evaluation, where finite differences
    //! are accurate enough to check the slope tightly; the public `f32`
    //! API is checked in `tests/props.rs`.
    use super::*;
    use proptest::prelude::*;

    /// `I(d)` in `f64`, straight from the appendix's formula.
    fn reference(k: f64, m: f64, l: f64, alpha: f64, d: f64) -> f64 {
        if d < l {
            let s = (k / m).ln();
            let beta = -alpha / s;
            m * (s * (d / l).powf(beta)).exp()
        } else {
            k * (l / d).powf(alpha)
        }
    }

    /// The private `f64` evaluation of the clamp inside `L`.
    fn inner(f: &DistanceFalloff, d: f64) -> f64 {
        let Shape::Clamp { s, beta, .. } = f.shape else {
            panic!("not a clamp")
        };
        f64::from(f.k) * DistanceFalloff::inner_log_factor(s, beta, d / f64::from(f.l)).exp()
    }

    #[test]
    fn appendix_worked_example() {
        // K = 1, M = 4, L = 1, α = 2: s = ln(1/4) = −2 ln 2, β = 2/ln 4 =
        // 1/ln 2, so (1/2)^β = e^{−1} and I(1/2) = 4 e^{−2 ln 2 / e} =
        // 4^{1 − 1/e}; likewise I(1/4) = 4^{1 − e^{−2}}.
        let f = DistanceFalloff::new(1.0, 4.0, 1.0, 2.0).unwrap();
        let Shape::Clamp { s, beta, .. } = f.shape else {
            panic!("expected the clamp")
        };
        assert!((s - (-1.386_294_361_119_890_6)).abs() < 1e-15);
        assert!((beta - std::f64::consts::LOG2_E).abs() < 1e-15);
        let cases = [
            // d, I(d), I'(d), from python3 (math.exp/log in f64).
            (0.0, 4.0, 0.0),
            (0.25, 3.315_736_666_454_671, -3.589_889_287_141_319),
            (0.5, 2.402_008_269_125_482_3, -3.534_597_838_940_263_7),
            (0.75, 1.601_439_129_203_092_7, -2.819_880_292_166_377_3),
            (1.0, 1.0, -2.0),
            (2.0, 0.25, -0.25),
            (4.0, 0.0625, -0.031_25),
        ];
        for (d, i, slope) in cases {
            let got = f.intensity(d);
            assert!(
                (f64::from(got) - i).abs() <= 2e-7 * i,
                "I({d}) = {got}, want {i}"
            );
            let got = f.slope(d);
            assert!(
                (f64::from(got) - slope).abs() <= 2e-6 * slope.abs(),
                "I'({d}) = {got}, want {slope}"
            );
            assert!((f64::from(f.factor(d)) - i).abs() <= 2e-7 * i);
        }
    }

    #[test]
    fn second_worked_example_has_a_cusp() {
        // K = 2, M = 10, L = 3, α = 1: β = 1/ln 5 ≈ 0.621 < 1, so the
        // slope at the light is −∞ and very steep just after it.
        let f = DistanceFalloff::new(2.0, 10.0, 3.0, 1.0).unwrap();
        let cases = [
            (1e-6, 9.998_478_823_937_901, -945.087_937_627_407_9),
            (1.5, 3.512_539_145_367_616_5, -1.522_262_192_507_623),
            (3.0, 2.0, -0.666_666_666_666_666_6),
            (6.0, 1.0, -0.166_666_666_666_666_66),
        ];
        for (d, i, slope) in cases {
            assert!((f64::from(f.intensity(d)) - i).abs() <= 2e-7 * i, "I({d})");
            assert!(
                (f64::from(f.slope(d)) - slope).abs() <= 2e-6 * slope.abs(),
                "I'({d})"
            );
            assert!((f64::from(f.factor(d)) - i / 2.0).abs() <= 2e-7 * i);
        }
        assert_eq!(f.intensity(0.0), 10.0);
        assert_eq!(f.factor(0.0), 5.0);
        assert_eq!(f.slope(0.0), f32::NEG_INFINITY);
        assert_eq!(f.slope(-1.0), 0.0);
    }

    #[test]
    fn beta_one_has_a_finite_slope_at_the_light() {
        // β = 1 exactly when α = ln(M/K): K = 1, M = e^2 ≈ 7.389, α = ln M.
        let m = 2f32.exp();
        let f = DistanceFalloff::new(1.0, m, 2.0, m.ln()).unwrap();
        let Shape::Clamp { beta, .. } = f.shape else {
            panic!()
        };
        if beta == 1.0 {
            assert_eq!(f.slope(0.0), -m.ln() * m / 2.0);
        }
        // Whatever the rounding of β, the slope just after 0 is close to it.
        let near = f.slope(1e-7);
        assert!((near / (-m.ln() * m / 2.0) - 1.0).abs() < 1e-3, "{near}");
    }

    #[test]
    fn default_is_no_falloff() {
        let f = DistanceFalloff::default();
        assert!(f.is_constant());
        assert_eq!(f, DistanceFalloff::new(1.0, 2.0, 1.0, 0.0).unwrap());
        for d in [-1.0, 0.0, 0.5, 1.0, 1e30, f32::INFINITY] {
            assert_eq!(f.intensity(d), 1.0);
            assert_eq!(f.factor(d), 1.0);
            assert_eq!(f.slope(d), 0.0);
        }
    }

    #[test]
    fn degenerate_cases() {
        // M <= K: flat inside L.
        let flat = DistanceFalloff::new(3.0, 2.0, 2.0, 2.0).unwrap();
        for d in [-5.0, 0.0, 1.0, 1.999] {
            assert_eq!(flat.intensity(d), 3.0);
            assert_eq!(flat.factor(d), 1.0);
            assert_eq!(flat.slope(d), 0.0);
        }
        assert_eq!(flat.intensity(4.0), 0.75);
        assert_eq!(flat.slope(2.0), -3.0);
        // M == K is flat too.
        assert_eq!(
            DistanceFalloff::new(3.0, 3.0, 2.0, 2.0).unwrap().shape,
            Shape::Flat
        );
        // K = 0: M at the light, 0 beyond, factor 1.
        let dark = DistanceFalloff::new(0.0, 5.0, 1.0, 2.0).unwrap();
        assert_eq!(dark.intensity(0.0), 5.0);
        assert_eq!(dark.intensity(-1.0), 5.0);
        for d in [1e-30, 0.5, 1.0, 7.0, f32::INFINITY] {
            assert_eq!(dark.intensity(d), 0.0);
            assert_eq!(dark.factor(d), 1.0);
            assert_eq!(dark.slope(d), 0.0);
        }
        assert_eq!(dark.slope(0.0), f32::NEG_INFINITY);
        // K = 0 and α = 0: 0 everywhere.
        assert_eq!(
            DistanceFalloff::new(0.0, 5.0, 1.0, 0.0)
                .unwrap()
                .intensity(0.0),
            0.0
        );
        // d = +inf.
        let f = DistanceFalloff::new(1.0, 4.0, 1.0, 2.0).unwrap();
        assert_eq!(f.intensity(f32::INFINITY), 0.0);
        assert_eq!(f.factor(f32::INFINITY), 0.0);
        assert_eq!(f.slope(f32::INFINITY), 0.0);
        assert_eq!(f.intensity(f32::NEG_INFINITY), 4.0);
        // NaN in, NaN out.
        assert!(f.intensity(f32::NAN).is_nan());
        assert!(f.factor(f32::NAN).is_nan());
        assert!(f.slope(f32::NAN).is_nan());
        assert!(flat.intensity(f32::NAN).is_nan());
        assert!(dark.intensity(f32::NAN).is_nan());
    }

    #[test]
    fn new_rejects_bad_parameters() {
        let bad = [
            (DistanceFalloff::new(-1.0, 2.0, 1.0, 1.0), "intensity K"),
            (
                DistanceFalloff::new(f32::INFINITY, 2.0, 1.0, 1.0),
                "intensity K",
            ),
            (DistanceFalloff::new(1.0, 0.0, 1.0, 1.0), "max intensity M"),
            (
                DistanceFalloff::new(1.0, f32::NAN, 1.0, 1.0),
                "max intensity M",
            ),
            (
                DistanceFalloff::new(1.0, 2.0, 0.0, 1.0),
                "canonical distance L",
            ),
            (
                DistanceFalloff::new(1.0, 2.0, f32::INFINITY, 1.0),
                "canonical distance L",
            ),
            (DistanceFalloff::new(1.0, 2.0, 1.0, -1.0), "exponent alpha"),
            (
                DistanceFalloff::new(1.0, 2.0, 1.0, f32::INFINITY),
                "exponent alpha",
            ),
            (
                DistanceFalloff::new(1e-30, 1e30, 1.0, 1.0),
                "max intensity M",
            ),
        ];
        for (result, parameter) in bad {
            assert_eq!(result.unwrap_err().parameter(), parameter);
        }
        // The ratio only matters when there is a clamp.
        assert!(DistanceFalloff::new(1e-30, 1e30, 1.0, 0.0).is_ok());
        assert!(DistanceFalloff::new(1e-30, 1e8, 1.0, 2.0).is_ok());
    }

    proptest! {
        /// The private f64 evaluation agrees with the textbook formula.
        #[test]
        fn matches_the_formula(
            k in 1e-3f32..1e3, ratio in 1.001f32..1e4, l in 1e-2f32..1e2,
            alpha in 0.05f32..8.0, t in 0.0f64..1.0,
        ) {
            let m = k * ratio;
            let f = DistanceFalloff::new(k, m, l, alpha).unwrap();
            let d = t * f64::from(l);
            let want = reference(f64::from(k), f64::from(m), f64::from(l), f64::from(alpha), d);
            if d > 0.0 {
                let got = inner(&f, d);
                prop_assert!((got - want).abs() <= 1e-9 * want, "{got} vs {want}");
            }
        }

        /// At d = L both pieces have value K and slope −Kα/L: one-sided
        /// finite differences in f64 from each side, relative 1e-5, and the
        /// analytic slope from each side, relative 1e-5.
        #[test]
        fn value_and_slope_match_at_l(
            k in 1e-3f32..1e3, ratio in 1.01f32..1e4, l in 1e-2f32..1e2,
            alpha in 0.05f32..8.0,
        ) {
            let f = DistanceFalloff::new(k, k * ratio, l, alpha).unwrap();
            let (k64, l64, a64) = (f64::from(k), f64::from(l), f64::from(alpha));
            let want = -k64 * a64 / l64;
            // Truncation error ~ (β + α) h / 2L, rounding ~ 1e-16 L / (α h).
            let h = 1e-8 * l64;
            let below = inner(&f, l64 - h);
            prop_assert!((below - k64).abs() <= 1e-5 * k64);
            let left = (k64 - inner(&f, l64 - h)) / h;
            let right = (k64 * (l64 / (l64 + h)).powf(a64) - k64) / h;
            prop_assert!((left - want).abs() <= 1e-5 * want.abs(), "left {left} vs {want}");
            prop_assert!((right - want).abs() <= 1e-5 * want.abs(), "right {right} vs {want}");
            // The analytic slope at the f32 just below L and at L (f32
            // output); the slope changes by ~ (β + α) ulp / L over that gap.
            let inside = f64::from(f.slope(f32::from_bits(l.to_bits() - 1)));
            let at = f64::from(f.slope(l));
            prop_assert!((inside - want).abs() <= 1e-4 * want.abs(), "inside {inside} vs {want}");
            prop_assert!((at - want).abs() <= 1e-6 * want.abs(), "at {at} vs {want}");
        }

        /// The analytic slope is the derivative: a central difference in f64
        /// at interior points of either piece, relative 1e-5.
        #[test]
        fn slope_is_the_derivative(
            k in 1e-3f32..1e3, ratio in 1.01f32..1e3, l in 1e-1f32..1e1,
            alpha in 0.1f32..6.0, t in 0.05f32..3.0,
        ) {
            let f = DistanceFalloff::new(k, k * ratio, l, alpha).unwrap();
            let d = t * l;
            prop_assume!((t - 1.0).abs() > 1e-3);
            let d64 = f64::from(d);
            let i = |x: f64| {
                if x < f64::from(l) {
                    inner(&f, x)
                } else {
                    f64::from(k) * (f64::from(l) / x).powf(f64::from(alpha))
                }
            };
            let h = 1e-6 * d64;
            let numeric = (i(d64 + h) - i(d64 - h)) / (2.0 * h);
            let analytic = f64::from(f.slope(d));
            // Relative 1e-5, plus the rounding noise of the difference
            // (1e-16 I / h = 1e-10 I / d) where the slope is nearly 0.
            prop_assert!(
                (numeric - analytic).abs() <= 1e-5 * numeric.abs() + 1e-9 * i(d64) / d64,
                "numeric {numeric} vs analytic {analytic}"
            );
        }
    }
}
