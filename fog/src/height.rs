//! Exponential height falloff of the fog's density, with its closed-form
//! optical depth along a ray.

use crate::Error;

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
/// crosses the base), so height falloff costs one `exp` per step of the
/// march and nothing extra in [`crate::Fog::optical_depth`].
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
    /// [`Error::NotANumber`] for NaN, [`Error::OutOfRange`] if `base` is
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

    #[test]
    fn new_checks_its_parameters() {
        assert!(HeightFalloff::new(0.0, 0.0).is_ok());
        assert!(matches!(
            HeightFalloff::new(0.0, -1.0),
            Err(Error::OutOfRange {
                parameter: "height rate",
                ..
            })
        ));
        assert!(matches!(
            HeightFalloff::new(f32::INFINITY, 1.0),
            Err(Error::OutOfRange {
                parameter: "height base",
                ..
            })
        ));
        assert_eq!(
            HeightFalloff::new(0.0, f32::NAN),
            Err(Error::NotANumber {
                parameter: "height rate"
            })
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
}
