//! How densely the fog is sampled along a ray.

use falloff::Error;

/// How many light samples the march takes along a ray.
///
/// The march cuts each lit span into strata of equal length `h` and calls
/// the light once per stratum, at `stratum start + jitter · h` (the
/// caller's jitter, the same for every stratum of the call: jitter 0.5 is
/// the midpoint rule). The step is the same in every span of the ray, so
/// the cost is proportional to the lit length:
///
/// - [`Sampling::Steps`]`(n)`: a nominal step of `t_max / n`, i.e. `n` light
///   calls when the whole segment `[0, t_max]` is lit.
/// - [`Sampling::StepLength`]`(l)`: a nominal step of `l` world units,
///   whatever the segment's length.
///
/// A span of width `w` gets `ceil(w / nominal step)` strata (at least one,
/// at most [`Sampling::MAX_STEPS_PER_SPAN`]) of length `w / strata`, so the
/// strata tile it exactly.
///
/// Invariants, checked by [`crate::Fog::with_sampling`] ([`Sampling::validate`]):
/// `n >= 1`; `l` finite and > 0.
///
/// The [`Default`] is `Steps(64)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Sampling {
    /// `n` strata over the whole segment `[0, t_max]`; `n >= 1`.
    Steps(u32),
    /// Strata of (at most) this many world units; finite and > 0.
    StepLength(f32),
}

impl Default for Sampling {
    /// `Steps(64)`.
    fn default() -> Self {
        Sampling::Steps(64)
    }
}

impl Sampling {
    /// The most strata the march puts in one span, whatever the sampling
    /// asks for, so that a tiny step length on a long ray cannot stall a
    /// render: 65 536.
    pub const MAX_STEPS_PER_SPAN: u32 = 1 << 16;

    /// Checks the invariant (`n >= 1`; `l` finite and > 0).
    ///
    /// # Errors
    ///
    /// [`ErrorKind::OutOfRange`](crate::ErrorKind::OutOfRange) for `Steps(0)` or a step length <= 0 or
    /// infinite, [`ErrorKind::NotANumber`](crate::ErrorKind::NotANumber) for a NaN step length.
    pub fn validate(&self) -> Result<(), Error> {
        match *self {
            Sampling::Steps(n) => Error::check("steps", n as f32, n >= 1, ">= 1"),
            Sampling::StepLength(l) => {
                Error::check("step length", l, l.is_finite() && l > 0.0, "finite and > 0")
            }
        }
    }

    /// The number of strata for a span of width `width` on a segment of
    /// length `t_max` (both finite, `width > 0`, `t_max >= width`).
    #[inline]
    pub(crate) fn strata(&self, width: f32, t_max: f32) -> u32 {
        let n = match *self {
            // width / t_max is exactly 1 for the whole segment, so that case
            // gets exactly n strata.
            Sampling::Steps(n) => (width / t_max) * n as f32,
            Sampling::StepLength(l) => width / l,
        };
        // `as` saturates (and maps NaN to 0); the clamp bounds the rest.
        (n.ceil() as u32).clamp(1, Self::MAX_STEPS_PER_SPAN)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use falloff::ErrorKind;

    #[test]
    fn validate_refuses_empty_sampling() {
        assert!(Sampling::Steps(0).validate().is_err());
        assert!(Sampling::Steps(1).validate().is_ok());
        assert!(Sampling::StepLength(0.0).validate().is_err());
        assert!(Sampling::StepLength(f32::INFINITY).validate().is_err());
        assert!(matches!(
            Sampling::StepLength(f32::NAN)
                .validate()
                .map_err(|e| *e.kind()),
            Err(ErrorKind::NotANumber)
        ));
        assert!(Sampling::StepLength(0.25).validate().is_ok());
    }

    #[test]
    fn strata_follow_the_nominal_step() {
        let s = Sampling::Steps(64);
        assert_eq!(s.strata(7.3, 7.3), 64);
        assert_eq!(s.strata(1.0, 10.0), 7); // ceil(6.4)
        assert_eq!(s.strata(1e-6, 10.0), 1);
        let l = Sampling::StepLength(0.5);
        assert_eq!(l.strata(2.0, 100.0), 4);
        assert_eq!(l.strata(2.1, 100.0), 5);
        assert_eq!(
            Sampling::StepLength(1e-30).strata(1e3, 1e3),
            Sampling::MAX_STEPS_PER_SPAN
        );
        assert_eq!(
            Sampling::Steps(u32::MAX).strata(1.0, 1.0),
            Sampling::MAX_STEPS_PER_SPAN
        );
    }
}
