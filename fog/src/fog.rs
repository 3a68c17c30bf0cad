//! The fog medium and its single-scattering march.

use crate::height::HeightSteps;
use crate::{HeightFalloff, Phase, Sampling};
use falloff::Error;
use glam::Vec3;

/// A homogeneous (or height-graded) fog that scatters light toward the
/// viewer once, and optionally dims what it scatters and what lies behind.
///
/// - `density` σ: the scattering coefficient, per world unit, finite
///   and `>= 0` (the fraction of the light scattered per unit of path, for
///   thin fog). 0 is no fog at all. With a [`HeightFalloff`] it is the density at
///   the base and below.
/// - `color`: a linear-RGB tint of the scattered light (albedo-like), each
///   channel finite and >= 0; usually <= 1.
/// - `phase`: the angular distribution, used with its mean-1 normalization
///   ([`Phase::factor`]). Default [`Phase::Isotropic`].
/// - `sampling`: the march's step ([`Sampling`]). Default `Steps(64)`.
/// - `extinction`: whether the fog also absorbs, with the same coefficient
///   σ, both the light it scatters (on its way from the scattering point to
///   the viewer) and the surface behind ([`Fog::transmittance`]). Default
///   off: the fog only adds light, as in the paper's figures.
/// - `height`: an optional exponential falloff of σ with world height.
///   Default none (constant density).
///
/// Invariants, checked by [`Fog::new`] and the `with_*` methods: the ranges
/// above, and those of [`Phase`] and [`Sampling`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fog {
    density: f32,
    color: Vec3,
    phase: Phase,
    sampling: Sampling,
    extinction: bool,
    height: Option<HeightFalloff>,
}

impl Fog {
    /// Constant, isotropic fog of `density` σ (per world unit, finite and
    /// `>= 0`) and `color` (linear RGB, each channel finite and >= 0),
    /// sampled with `Steps(64)`, without extinction.
    ///
    /// # Errors
    ///
    /// [`ErrorKind::NotANumber`](crate::ErrorKind::NotANumber) or [`ErrorKind::OutOfRange`](crate::ErrorKind::OutOfRange) naming `"density"` or
    /// `"color"`.
    pub fn new(density: f32, color: Vec3) -> Result<Fog, Error> {
        Error::check(
            "density",
            density,
            density.is_finite() && density >= 0.0,
            "finite and >= 0",
        )?;
        for c in color.to_array() {
            Error::check("color", c, c.is_finite() && c >= 0.0, "finite and >= 0")?;
        }
        Ok(Fog {
            density,
            color,
            phase: Phase::Isotropic,
            sampling: Sampling::default(),
            extinction: false,
            height: None,
        })
    }

    /// This fog with phase function `phase`.
    ///
    /// # Errors
    ///
    /// As [`Phase::validate`] (a Henyey-Greenstein `g` outside (−1, 1)).
    pub fn with_phase(mut self, phase: Phase) -> Result<Fog, Error> {
        phase.validate()?;
        self.phase = phase;
        Ok(self)
    }

    /// This fog sampled with `sampling`.
    ///
    /// # Errors
    ///
    /// As [`Sampling::validate`] (`Steps(0)`, a step length <= 0 or not
    /// finite).
    pub fn with_sampling(mut self, sampling: Sampling) -> Result<Fog, Error> {
        sampling.validate()?;
        self.sampling = sampling;
        Ok(self)
    }

    /// This fog with extinction on or off.
    #[must_use]
    pub fn with_extinction(mut self, extinction: bool) -> Fog {
        self.extinction = extinction;
        self
    }

    /// This fog with a height falloff (or constant density for `None`).
    #[must_use]
    pub fn with_height(mut self, height: Option<HeightFalloff>) -> Fog {
        self.height = height;
        self
    }

    /// The density σ, per world unit (at the base and below, with a height
    /// falloff).
    #[must_use]
    pub fn density(&self) -> f32 {
        self.density
    }

    /// The tint of the scattered light, linear RGB.
    #[must_use]
    pub fn color(&self) -> Vec3 {
        self.color
    }

    /// The phase function.
    #[must_use]
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The march's sampling.
    #[must_use]
    pub fn sampling(&self) -> Sampling {
        self.sampling
    }

    /// Whether the fog absorbs as well as scatters.
    #[must_use]
    pub fn extinction(&self) -> bool {
        self.extinction
    }

    /// The height falloff, if any.
    #[must_use]
    pub fn height(&self) -> Option<HeightFalloff> {
        self.height
    }

    /// The density σ at world point `p`, per world unit.
    #[inline]
    #[must_use]
    pub fn density_at(&self, p: Vec3) -> f32 {
        match self.height {
            None => self.density,
            Some(h) => self.density * h.relative_density(p.y),
        }
    }

    /// The optical depth `τ(t) = ∫₀ᵗ σ(origin + u·dir) du` from `origin` to
    /// the point `t` world units along the unit vector `dir`; dimensionless,
    /// `>= 0`. Closed form, for constant density and for the height falloff
    /// alike. A `t` below 0 counts as 0; `t = +∞` is allowed (the result may
    /// then be +∞).
    ///
    /// This is a property of the medium: it does not depend on
    /// [`Fog::extinction`].
    ///
    /// See also [`Fog::transmittance`].
    #[inline]
    #[must_use]
    pub fn optical_depth(&self, origin: Vec3, dir: Vec3, t: f32) -> f32 {
        let t = t.max(0.0);
        if self.density == 0.0 || t == 0.0 {
            return 0.0;
        }
        match self.height {
            None => self.density * t,
            Some(h) => self.density * h.relative_depth(origin.y, dir.y, t),
        }
    }

    /// The fraction `T(t_max) = exp(−τ(t_max))` of the light leaving the
    /// point `t_max` along the ray (the surface hit, say) that reaches
    /// `origin`, in [0, 1]; exactly 1 when extinction is off (the fog then
    /// only adds light) or the density is 0. Multiply the surface's
    /// radiance by it.
    ///
    /// See also [`Fog::optical_depth`].
    #[inline]
    #[must_use]
    pub fn transmittance(&self, origin: Vec3, dir: Vec3, t_max: f32) -> f32 {
        if !self.extinction {
            return 1.0;
        }
        (-self.optical_depth(origin, dir, t_max)).exp()
    }

    /// The radiance one light scatters toward `origin` from the fog on the
    /// segment `[0, t_max]` of the ray `origin + t·dir`:
    ///
    /// ```text
    /// color ⊙ ∫ σ(t) · T(t) · factor(cos θ(t)) · L(t) dt   over the lit spans ∩ [0, t_max]
    /// ```
    ///
    /// where `L(t)` is the light arriving at the point `t` (black where the
    /// closure returns `None` or outside `spans`), `cos θ = to_light · −dir`
    /// ([`Phase`]), `factor` is the mean-1 phase ([`Phase::factor`]: 1 when
    /// isotropic) and `T(t) = exp(−τ(t))` when extinction is on, 1 when off.
    /// Add the result (for each light) to the surface's radiance times
    /// [`Fog::transmittance`].
    ///
    /// - `origin`: the eye (world space). `dir`: the ray's direction, a unit
    ///   vector, so that `t` is in world units.
    /// - `t_max`: the end of the segment, world units (the hit distance);
    ///   may be +∞ for a ray that hits nothing, in which case spans that
    ///   reach infinity are skipped (they cannot be sampled) and
    ///   `Steps(n)`'s step is the far end of the last finite span over `n`.
    /// - `spans`: the intervals `(t0, t1)` of `t` where the light *can* be
    ///   non-zero, in increasing order of `t0`; they are clipped to
    ///   `[0, t_max]`, and the part of a span before the end of an earlier
    ///   one is skipped, so overlapping spans are counted once. Outside them
    ///   the light is assumed zero and never called. [`crate::WHOLE_RAY`]
    ///   for no bound; [`crate::clip_spans`] to tidy an unordered list.
    /// - `jitter`: the offset of the light sample inside every stratum, in
    ///   [0, 1) (one value per call, from the renderer's per-pixel
    ///   sequence; 0.5 is the midpoint rule). Clamped to [0, 1]; NaN counts
    ///   as 0.5.
    /// - `light(p)`: the light's color arriving at world point `p` and the
    ///   unit direction from `p` toward the light, or `None` for no light.
    ///   Called once per stratum, in increasing `t`.
    ///
    /// # The estimate
    ///
    /// Each span is cut into strata of equal length ([`Sampling`]); the
    /// light is called once per stratum, at `start + jitter · h`, and
    /// weighted by the exact integral of `σ·T` over the stratum (`τ(b) −
    /// τ(a)` without extinction, `T(a) − T(b)` with it). So a light that is
    /// constant over each stratum is integrated exactly (up to rounding) for
    /// any density profile and step count, and for a smooth light the error
    /// falls with the step as the midpoint (jitter 0.5) or rectangle rule's.
    /// The result is a deterministic function of the arguments: the same
    /// jitter gives bit-identical output.
    ///
    /// Zero density, zero color, an empty or NaN segment or no lit span
    /// give exactly zero without calling `light`. Never panics.
    pub fn integrate<F>(
        &self,
        origin: Vec3,
        dir: Vec3,
        t_max: f32,
        spans: &[(f32, f32)],
        jitter: f32,
        mut light: F,
    ) -> Vec3
    where
        F: FnMut(Vec3) -> Option<(Vec3, Vec3)>,
    {
        if self.density == 0.0 || self.color == Vec3::ZERO || t_max.is_nan() || t_max <= 0.0 {
            return Vec3::ZERO;
        }
        let jitter = if jitter.is_nan() {
            0.5
        } else {
            jitter.clamp(0.0, 1.0)
        };
        // The length Steps(n) divides by: the segment, or for an unbounded
        // one, the far end of the last finite span.
        let t_ref = if t_max.is_finite() {
            t_max
        } else {
            spans
                .iter()
                .filter(|s| s.0 <= s.1 && s.1.is_finite())
                .fold(0.0f32, |far, s| far.max(s.1))
        };
        let mut march = March {
            fog: self,
            origin,
            dir,
            jitter,
            sum: Vec3::ZERO,
            transmittance: 1.0,
        };
        let mut covered = 0.0f32;
        for &(t0, t1) in spans {
            // Skip NaN spans (f32::max and min would drop a NaN operand).
            if t0.is_nan() || t1.is_nan() {
                continue;
            }
            let (a, b) = (t0.max(covered), t1.min(t_max));
            if b <= a || !b.is_finite() {
                continue;
            }
            covered = b;
            let strata = self.sampling.strata(b - a, t_ref);
            let h = (b - a) / strata as f32;
            let done = match (self.extinction, self.height) {
                (false, None) => {
                    let dtau = self.density * h;
                    march.span::<false, _, _, _>(a, h, strata, &mut light, |_| dtau, |_| 0.0)
                }
                (true, None) => {
                    // The same optical depth for every stratum of the span.
                    let dtau = self.density * h;
                    let absorbed = absorbed(dtau);
                    march.span::<true, _, _, _>(a, h, strata, &mut light, |_| dtau, |_| absorbed)
                }
                (ext, Some(hf)) => {
                    let mut steps = HeightSteps::new(hf, origin.y + dir.y * a, dir.y, h);
                    let depth = |i| self.density * steps.depth(i);
                    if ext {
                        march.span::<true, _, _, _>(a, h, strata, &mut light, depth, absorbed)
                    } else {
                        march.span::<false, _, _, _>(a, h, strata, &mut light, depth, |_| 0.0)
                    }
                }
            };
            if done {
                break;
            }
        }
        self.color * march.sum
    }
}

/// The state of one call of [`Fog::integrate`] across its spans.
struct March<'a> {
    fog: &'a Fog,
    origin: Vec3,
    dir: Vec3,
    jitter: f32,
    /// The accumulated `Σ L · factor · weight`.
    sum: Vec3,
    /// T at the end of the last stratum marched (extinction only).
    transmittance: f32,
}

impl March<'_> {
    /// Marches `strata` strata of length `h` from `a`. `depth(i)` is the
    /// optical depth of stratum `i` (called once for each, in order) and
    /// `absorbed(τ)` is `1 − e^{−τ}` for such a depth (extinction only).
    /// Returns true when the transmittance has reached exactly 0, so nothing
    /// further can count.
    #[inline(always)]
    fn span<const EXT: bool, F, D, A>(
        &mut self,
        a: f32,
        h: f32,
        strata: u32,
        light: &mut F,
        mut depth: D,
        absorbed: A,
    ) -> bool
    where
        F: FnMut(Vec3) -> Option<(Vec3, Vec3)>,
        D: FnMut(u32) -> f32,
        A: Fn(f32) -> f32,
    {
        if EXT {
            // Spans may leave gaps: restart from the closed form.
            self.transmittance = (-self.fog.optical_depth(self.origin, self.dir, a)).exp();
        }
        for i in 0..strata {
            let dtau = depth(i);
            let weight = if EXT {
                // T(ta) − T(tb), exactly the integral of σ·T over the stratum.
                let w = self.transmittance * absorbed(dtau);
                self.transmittance -= w;
                w
            } else {
                dtau
            };
            let t = a + (i as f32 + self.jitter) * h;
            if let Some((color, to_light)) = light(self.origin + self.dir * t) {
                let factor = self.fog.phase.factor(-to_light.dot(self.dir));
                self.sum += color * (factor * weight);
            }
            if EXT && self.transmittance == 0.0 {
                return true;
            }
        }
        false
    }
}

/// `1 − e^{−τ}` for an optical depth `τ >= 0`: the fraction of the light
/// absorbed over it. A short series for small `τ` (relative error below
/// 1e-9 from truncation, so f32 rounding dominates), `exp_m1` beyond.
#[inline]
fn absorbed(tau: f32) -> f32 {
    if tau < 0.125 {
        // Horner on x − x²/2 + x³/6 − x⁴/24 + x⁵/120 − x⁶/720, with
        // multiplications only (a division by 3 would not be).
        let x = tau;
        const C: [f32; 6] = [1.0, -0.5, 1.0 / 6.0, -1.0 / 24.0, 1.0 / 120.0, -1.0 / 720.0];
        x * (C[0] + x * (C[1] + x * (C[2] + x * (C[3] + x * (C[4] + x * C[5])))))
    } else {
        -(-tau).exp_m1()
    }
}

#[cfg(test)]
mod tests {
    use super::absorbed;

    #[test]
    fn absorbed_matches_the_exponential() {
        for i in 0..=4000 {
            let tau = i as f32 * 1e-4;
            let want = -(-f64::from(tau)).exp_m1();
            let got = f64::from(absorbed(tau));
            assert!((got - want).abs() <= 2e-7 * want, "{tau}: {got} vs {want}");
        }
        assert_eq!(absorbed(0.0), 0.0);
        assert_eq!(absorbed(f32::INFINITY), 1.0);
    }
}
