//! Exponential height falloff of the fog's density, with its closed-form
//! optical depth along a ray.

use falloff::Error;

/// Fog that thins out with height: the density at world height `y` is
///
/// ```text
/// σ(y) = density                              for y <= base
/// σ(y) = density · exp(−rate · (y − base))    for y >  base
/// ```
///
/// so `density` is the density at the base and everywhere below it (ground
/// fog lying in a valley stays as thick as at the base, rather than growing
/// without bound, which also keeps the optical depth finite for every ray).
/// `rate = 0` is constant fog.
///
/// The integral of `σ` along a straight ray has a closed form (an
/// exponential in `t` above the base, a constant below, split where the ray
/// crosses the base), so [`crate::Fog::optical_depth`] costs an `exp` or
/// two, and the march integrates the density exactly over each stratum for
/// a multiplication per stratum (the exponential is carried from one
/// stratum to the next by a constant ratio, recomputed every 16 strata).
///
/// Invariants, checked by [`HeightFalloff::new`]: `base` finite, `rate`
/// finite and >= 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeightFalloff {
    base: f32,
    rate: f32,
}

impl HeightFalloff {
    /// Falloff above world height `base` (world units, Y up) at `rate` per
    /// world unit (the density falls by `e` every `1/rate` units of height).
    ///
    /// # Errors
    ///
    /// [`ErrorKind::NotANumber`](crate::ErrorKind::NotANumber) for NaN, [`ErrorKind::OutOfRange`](crate::ErrorKind::OutOfRange) if `base` is
    /// infinite or `rate` is negative or infinite.
    pub fn new(base: f32, rate: f32) -> Result<Self, Error> {
        Error::check("height base", base, base.is_finite(), "finite")?;
        Error::check(
            "height rate",
            rate,
            rate.is_finite() && rate >= 0.0,
            "finite and >= 0",
        )?;
        Ok(HeightFalloff { base, rate })
    }

    /// The world height of the base, below which the density is constant.
    #[must_use]
    pub fn base(&self) -> f32 {
        self.base
    }

    /// The falloff rate, per world unit of height.
    #[must_use]
    pub fn rate(&self) -> f32 {
        self.rate
    }

    /// The relative density `σ(y) / density` at world height `y`, in
    /// (0, 1]: 1 at and below the base.
    #[inline]
    #[must_use]
    pub fn relative_density(&self, y: f32) -> f32 {
        let z = y - self.base;
        if z <= 0.0 {
            1.0
        } else {
            (-self.rate * z).exp()
        }
    }

    /// `∫₀^len relative_density(y0 + dy·u) du`: the relative optical depth
    /// of a straight piece of ray that starts at height `y0` and climbs `dy`
    /// per unit of length, over `len` (>= 0, may be +∞) units.
    #[inline]
    pub(crate) fn relative_depth(&self, y0: f32, dy: f32, len: f32) -> f32 {
        self.relative_depth_with(y0, dy, len, phi(self.rate * dy.abs(), len))
    }

    /// [`HeightFalloff::relative_depth`] given `phi_len = phi(rate·|dy|,
    /// len)`, which a march with a fixed step computes once.
    #[inline]
    pub(crate) fn relative_depth_with(&self, y0: f32, dy: f32, len: f32, phi_len: f32) -> f32 {
        let z0 = y0 - self.base;
        let z1 = z0 + dy * len;
        if z0 <= 0.0 && z1 <= 0.0 {
            // Below the base all along (this also covers dy = 0 below it).
            return len;
        }
        if z0 >= 0.0 && z1 >= 0.0 {
            // Above the base all along: an exponential in u, anchored at its
            // larger end (the lower height) so that nothing overflows.
            return (-self.rate * z0.min(z1)).exp() * phi_len;
        }
        // The ray crosses the base at u_c, strictly inside (0, len).
        let kabs = self.rate * dy.abs();
        let u_c = (-z0 / dy).clamp(0.0, len);
        if z0 < 0.0 {
            // Climbing: constant, then an exponential from the base up.
            u_c + phi(kabs, len - u_c)
        } else {
            // Descending: an exponential down to the base, then constant.
            phi(kabs, u_c) + (len - u_c)
        }
    }
}

/// The relative optical depths of successive strata of length `h` along a
/// ray, for a march: [`HeightFalloff::relative_depth`] of each, but with the
/// exponential carried from one stratum to the next by a constant ratio
/// while the strata stay above the base (recomputed exactly every
/// [`HeightSteps::RESYNC`] strata, so rounding cannot build up), instead of
/// one `exp` per stratum.
pub(crate) struct HeightSteps {
    falloff: HeightFalloff,
    /// Height above the base at the start of stratum 0.
    z_start: f32,
    /// Climb per stratum.
    dz: f32,
    dy: f32,
    h: f32,
    /// `phi(rate·|dy|, h)`.
    phi_h: f32,
    /// `exp(−rate·dz)`: the ratio of the exponential from one stratum
    /// boundary to the next.
    ratio: f32,
    /// `phi_h`, times `ratio` when descending (the lower end of a
    /// descending stratum is its far end).
    anchor: f32,
    /// `exp(−rate·z)` at the start of the next stratum, when `fresh > 0`.
    start: f32,
    /// How many more strata may reuse `start` before an exact recompute.
    fresh: u32,
}

impl HeightSteps {
    /// How many strata the ratio may carry the exponential before it is
    /// recomputed from scratch.
    const RESYNC: u32 = 16;

    /// Strata of length `h` from height `y0`, climbing `dy` per unit.
    pub(crate) fn new(falloff: HeightFalloff, y0: f32, dy: f32, h: f32) -> Self {
        let phi_h = phi(falloff.rate * dy.abs(), h);
        let ratio = (-falloff.rate * dy * h).exp();
        HeightSteps {
            falloff,
            z_start: y0 - falloff.base,
            dz: dy * h,
            dy,
            h,
            phi_h,
            ratio,
            anchor: if dy < 0.0 { phi_h * ratio } else { phi_h },
            start: 0.0,
            fresh: 0,
        }
    }

    /// The relative optical depth of stratum `i`; call for `i = 0, 1, …` in
    /// order.
    #[inline]
    pub(crate) fn depth(&mut self, i: u32) -> f32 {
        let z0 = self.z_start + i as f32 * self.dz;
        let z1 = z0 + self.dz;
        if z0 >= 0.0 && z1 >= 0.0 && self.anchor.is_finite() {
            if self.fresh == 0 {
                self.start = (-self.falloff.rate * z0).exp();
                self.fresh = Self::RESYNC;
            }
            // exp(−rate·min(z0, z1)) · phi_h; both ends are <= 1 here.
            let depth = self.start * self.anchor;
            self.start *= self.ratio;
            self.fresh -= 1;
            depth
        } else {
            self.fresh = 0;
            let y0 = z0 + self.falloff.base;
            self.falloff
                .relative_depth_with(y0, self.dy, self.h, self.phi_h)
        }
    }
}

/// `∫₀^len exp(−k·u) du` for `k >= 0`, `len >= 0` (either may be +∞ as long
/// as not both make it infinite): `(1 − e^{−k·len}) / k`, and `len` when
/// `k = 0`. Accurate for small `k·len` (uses `exp_m1`).
#[inline]
pub(crate) fn phi(k: f32, len: f32) -> f32 {
    if k == 0.0 || len == 0.0 {
        len
    } else {
        -(-k * len).exp_m1() / k
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use falloff::ErrorKind;

    #[test]
    fn new_checks_its_parameters() {
        assert!(HeightFalloff::new(0.0, 0.0).is_ok());
        let e = HeightFalloff::new(0.0, -1.0).unwrap_err();
        assert_eq!(e.parameter(), "height rate");
        assert!(matches!(e.kind(), ErrorKind::OutOfRange { .. }));
        let e = HeightFalloff::new(f32::INFINITY, 1.0).unwrap_err();
        assert_eq!(e.parameter(), "height base");
        assert!(matches!(e.kind(), ErrorKind::OutOfRange { .. }));
        let e = HeightFalloff::new(0.0, f32::NAN).unwrap_err();
        assert_eq!(
            (e.parameter(), *e.kind()),
            ("height rate", ErrorKind::NotANumber)
        );
    }

    #[test]
    fn relative_density_is_one_at_and_below_the_base() {
        let h = HeightFalloff::new(2.0, 0.5).unwrap();
        assert_eq!(h.relative_density(2.0), 1.0);
        assert_eq!(h.relative_density(-100.0), 1.0);
        assert!((h.relative_density(4.0) - (-1.0f32).exp()).abs() < 1e-7);
    }

    #[test]
    fn phi_limits() {
        assert_eq!(phi(0.0, 3.0), 3.0);
        assert_eq!(phi(2.0, 0.0), 0.0);
        assert_eq!(phi(2.0, f32::INFINITY), 0.5);
        assert_eq!(phi(0.0, f32::INFINITY), f32::INFINITY);
        // Small k·len: close to len, not lost to cancellation.
        assert!((phi(1e-9, 2.0) - 2.0).abs() < 1e-6);
    }

    #[test]
    fn depth_far_above_does_not_overflow() {
        // A ray coming down from very high: the exponential would overflow if
        // anchored at the top.
        let h = HeightFalloff::new(0.0, 1.0).unwrap();
        let d = h.relative_depth(500.0, -1.0, 400.0);
        assert!(d.is_finite() && d >= 0.0);
        // Reaching the base: ≈ 1/rate of exponential plus the rest.
        let d = h.relative_depth(100.0, -1.0, 150.0);
        assert!((d - 51.0).abs() < 1e-3, "{d}");
    }

    #[test]
    fn steps_match_the_closed_form_stratum_by_stratum() {
        // Rays climbing, descending and level; above, below and across the
        // base; steep enough that the descending ratio overflows.
        let cases = [
            (0.0, 0.5, 3.0, 0.3, 0.1, 200),
            (0.0, 0.5, 3.0, -0.3, 0.1, 200),
            (0.0, 0.5, -2.0, 0.4, 0.25, 100),
            (1.0, 2.0, 1.5, 0.0, 0.5, 10),
            (0.0, 3.0, 40.0, -1.0, 40.0, 3),
            (-1.0, 0.0, 5.0, -0.9, 0.1, 100),
        ];
        for (base, rate, y0, dy, h, n) in cases {
            let f = HeightFalloff::new(base, rate).unwrap();
            let mut steps = HeightSteps::new(f, y0, dy, h);
            for i in 0..n {
                let got = steps.depth(i);
                let want = f.relative_depth(y0 + dy * h * i as f32, dy, h);
                assert!(
                    (got - want).abs() <= 1e-5 * want + 1e-12,
                    "{base} {rate} {y0} {dy} {h} stratum {i}: {got} vs {want}"
                );
            }
        }
    }
}
