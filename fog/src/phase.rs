//! Phase functions: how much of the light arriving at a fog particle is
//! scattered toward the viewer, as a function of the angle between the two.

use falloff::Error;
use std::f32::consts::PI;

/// The angular distribution of the light a fog particle scatters.
///
/// # The angle
///
/// `cos_theta` is the cosine of the angle between the unit direction from
/// the particle **toward the light** and the unit direction from the
/// particle **toward the viewer** (`-dir` for a view ray along `dir`), the
/// convention of pbrt's `HenyeyGreenstein(Dot(wo, wi), g)`, both vectors
/// pointing away from the particle. So `cos_theta = -1` when the viewer
/// looks straight into the light (the light is behind the fog), and
/// `cos_theta = 1` when the light is behind the viewer.
///
/// # Two normalizations
///
/// - [`Phase::eval`] is the phase function as physics defines it: a
///   probability density over the sphere of directions, integrating to 1
///   (the isotropic phase is `1/(4π)` everywhere).
/// - [`Phase::factor`] is `4π · eval`: the same shape normalized to a
///   **mean of 1 over the sphere**, so the isotropic factor is exactly 1.
///   [`crate::Fog::integrate`] uses this one, so that an isotropic fog
///   scatters "the light arriving" as a RenderMan-style light shader sees
///   it: a constant light `L` in thin constant fog of density `σ` over a
///   length `s` scatters `σ·s·L·color` toward the viewer.
///
/// Invariant: `g` is in the open interval (−1, 1). [`Phase::henyey_greenstein`]
/// checks it; [`crate::Fog::with_phase`] checks it again for a `Phase` built
/// from the variant directly.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Phase {
    /// The same in every direction: `eval = 1/(4π)`, `factor = 1`.
    #[default]
    Isotropic,
    /// Henyey and Greenstein's one-parameter lobe,
    /// `eval(c) = (1 − g²) / (4π · (1 + g² + 2·g·c)^{3/2})`.
    /// `g > 0` scatters forward: the fog glows brighter when the viewer looks
    /// toward the light (`c` near −1). `g < 0` scatters back toward the
    /// light; `g = 0` is isotropic.
    HenyeyGreenstein {
        /// The anisotropy, the mean cosine of the deflection of the
        /// scattered light; in (−1, 1).
        g: f32,
    },
}

impl Phase {
    /// A Henyey-Greenstein phase with anisotropy `g`.
    ///
    /// # Errors
    ///
    /// [`ErrorKind::NotANumber`](crate::ErrorKind::NotANumber) if `g` is NaN, [`ErrorKind::OutOfRange`](crate::ErrorKind::OutOfRange) unless
    /// `−1 < g < 1`.
    pub fn henyey_greenstein(g: f32) -> Result<Phase, Error> {
        let phase = Phase::HenyeyGreenstein { g };
        phase.validate()?;
        Ok(phase)
    }

    /// Checks the invariant (`g` in (−1, 1)) of a `Phase` however it was
    /// built.
    ///
    /// # Errors
    ///
    /// As [`Phase::henyey_greenstein`].
    pub fn validate(&self) -> Result<(), Error> {
        match *self {
            Phase::Isotropic => Ok(()),
            Phase::HenyeyGreenstein { g } => {
                Error::check("henyey-greenstein g", g, g > -1.0 && g < 1.0, "in (-1, 1)")
            }
        }
    }

    /// The phase function normalized over the sphere (integrates to 1 over
    /// all directions), in units of 1/steradian, for the cosine `cos_theta`
    /// between the directions toward the light and toward the viewer (see
    /// the type's doc). `eval = factor / (4π)`.
    ///
    /// `cos_theta` should be in [−1, 1]; it is clamped there.
    ///
    /// See also [`Phase::factor`].
    #[inline]
    #[must_use]
    pub fn eval(&self, cos_theta: f32) -> f32 {
        self.factor(cos_theta) * (0.25 / PI)
    }

    /// The phase function normalized to a mean of 1 over the sphere
    /// (`4π · eval`): exactly 1 for [`Phase::Isotropic`] and for
    /// Henyey-Greenstein with `g = 0`. Dimensionless, >= 0.
    ///
    /// `cos_theta` should be in [−1, 1]; it is clamped there.
    ///
    /// See also [`Phase::eval`].
    #[inline]
    #[must_use]
    pub fn factor(&self, cos_theta: f32) -> f32 {
        match *self {
            Phase::Isotropic => 1.0,
            Phase::HenyeyGreenstein { g } => {
                let c = cos_theta.clamp(-1.0, 1.0);
                // 1 + g² + 2gc >= (1 − |g|)² > 0 for |g| < 1.
                let denom = (1.0 + g * g + 2.0 * g * c).max(f32::MIN_POSITIVE);
                (1.0 - g * g) / (denom * denom.sqrt())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use falloff::ErrorKind;

    #[test]
    fn isotropic_is_one_over_four_pi() {
        assert_eq!(Phase::Isotropic.factor(0.3), 1.0);
        assert!((Phase::Isotropic.eval(-0.7) - 1.0 / (4.0 * PI)).abs() < 1e-9);
    }

    #[test]
    fn henyey_greenstein_refuses_g_outside_the_open_interval() {
        for g in [-1.0, 1.0, 1.5, f32::INFINITY] {
            assert!(matches!(
                Phase::henyey_greenstein(g).map_err(|e| *e.kind()),
                Err(ErrorKind::OutOfRange { .. })
            ));
        }
        let e = Phase::henyey_greenstein(f32::NAN).unwrap_err();
        assert_eq!(
            (e.parameter(), *e.kind()),
            ("henyey-greenstein g", ErrorKind::NotANumber)
        );
        assert!(Phase::henyey_greenstein(0.99).is_ok());
    }

    #[test]
    fn henyey_greenstein_extremes_match_the_closed_form() {
        // Looking into the light: (1 + g) / (1 − g)²; away: (1 − g) / (1 + g)².
        let g = 0.6f32;
        let p = Phase::henyey_greenstein(g).unwrap();
        assert!((p.factor(-1.0) - (1.0 + g) / ((1.0 - g) * (1.0 - g))).abs() < 1e-5);
        assert!((p.factor(1.0) - (1.0 - g) / ((1.0 + g) * (1.0 + g))).abs() < 1e-6);
        // Clamped outside [−1, 1].
        assert_eq!(p.factor(-3.0), p.factor(-1.0));
    }
}
