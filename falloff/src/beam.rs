//! The beam distribution: dropoff across the beam, an exponentiated cosine
//! of the angle normalized to reach 0 at the beam's edge (section 2.5).

use std::f32::consts::FRAC_PI_2;

/// The beam distribution at angle `theta` from the light's centre line:
/// `cos(π/2 · min(theta / theta_edge, 1))^n` (section 2.5, "the angle is
/// normalized so that the intensity attenuates to 0 at the edge of the
/// beam").
///
/// - `theta`: radians, >= 0 (a negative angle counts as `|theta|`, since
///   the cosine is even).
/// - `theta_edge`: the angle of the beam's edge in the same direction,
///   radians, > 0. For the light model it is `atan(rho_edge)`, the angle of
///   the outer superellipse (DECISIONS.md); π/2 for a shapeless light (see
///   [`shapeless_beam`]). `theta_edge <= 0` (or NaN) is a beam of zero
///   width: 1 on the axis (`theta == 0`), 0 elsewhere.
/// - `n`: the exponent, >= 0; 0 (or anything not > 0, NaN included) is no
///   dropoff: exactly 1 for every input, at and beyond the edge too.
///
/// The result is in [0, 1]: exactly 1 on the axis, non-increasing in
/// `|theta|`, and for `n > 0` exactly 0 at and beyond the edge (an infinite
/// `theta` is beyond every edge, an infinite one included). A NaN `theta`
/// gives NaN when `n > 0`. Never panics. See also [`beam_ratio`].
#[inline]
#[must_use]
pub fn beam(theta: f32, theta_edge: f32, n: f32) -> f32 {
    if no_dropoff(n) {
        return 1.0;
    }
    if theta_edge.is_nan() || theta_edge <= 0.0 {
        return if theta == 0.0 {
            1.0
        } else if theta.is_nan() {
            theta
        } else {
            0.0
        };
    }
    if theta.is_infinite() {
        // Beyond any edge, an infinite one too (no inf / inf NaN).
        return 0.0;
    }
    beam_ratio(theta / theta_edge, n)
}

/// The beam distribution for an already normalized angle: `cos(π/2 ·
/// min(ratio, 1))^n`, in [0, 1].
///
/// `ratio` is `theta / theta_edge` for radial rays, or `rho / rho_edge` on
/// the lamp-face plane for parallel rays (DECISIONS.md); dimensionless and
/// `>= 0` (a negative ratio counts as `|ratio|`). `ratio >= 1` (the edge
/// and beyond, +∞ included) gives exactly 0 for `n > 0`. `n` as in
/// [`beam`]: 0 (or anything not above 0) is exactly 1 everywhere. A NaN
/// `ratio` gives NaN when `n > 0`. Never panics.
#[inline]
#[must_use]
pub fn beam_ratio(ratio: f32, n: f32) -> f32 {
    if no_dropoff(n) {
        return 1.0;
    }
    let r = ratio.abs();
    if r >= 1.0 {
        return 0.0;
    }
    // cos(π/2 · r) = sin(π/2 · (1 − r)): 1 − r is exact near the edge, so
    // the result goes to 0 without the cosine's rounding (cos of the f32
    // nearest π/2 is −4.4e-8). The clamp guards the last bit anyway.
    let c = (FRAC_PI_2 * (1.0 - r)).sin().clamp(0.0, 1.0);
    // The common exponents skip powf.
    if n == 1.0 {
        c
    } else if n == 2.0 {
        c * c
    } else {
        c.powf(n)
    }
}

/// Whether the exponent means "no dropoff": 0, negative or NaN.
#[inline]
fn no_dropoff(n: f32) -> bool {
    n.is_nan() || n <= 0.0
}

/// The beam distribution of a shapeless light, whose edge is at π/2
/// (90 degrees, DECISIONS.md): `beam(theta, π/2, n)`. `theta` in radians;
/// 0 from π/2 on (for `n > 0`). Never panics.
#[inline]
#[must_use]
pub fn shapeless_beam(theta: f32, n: f32) -> f32 {
    beam(theta, FRAC_PI_2, n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::PI;

    #[test]
    fn worked_examples() {
        // Halfway to the edge, cos(π/4)^2 = 1/2.
        assert!((beam(0.2, 0.4, 2.0) - 0.5).abs() < 1e-6);
        // A third of the way, cos(π/6)^4 = (3/4)^2 = 0.5625.
        assert!((beam(0.1, 0.3, 4.0) - 0.5625).abs() < 1e-6);
        // cos(π/3)^1 = 0.5, parallel rays.
        assert!((beam_ratio(2.0 / 3.0, 1.0) - 0.5).abs() < 1e-6);
        // A shapeless light at 45 degrees with n = 2: cos(π/4)^2.
        assert!((shapeless_beam(PI / 4.0, 2.0) - 0.5).abs() < 1e-6);
        assert_eq!(shapeless_beam(PI / 2.0, 2.0), 0.0);
        assert_eq!(shapeless_beam(PI, 2.0), 0.0);
    }

    #[test]
    fn axis_edge_and_beyond() {
        for n in [0.5, 1.0, 2.0, 50.0] {
            assert_eq!(beam(0.0, 0.3, n), 1.0);
            assert_eq!(beam(0.3, 0.3, n), 0.0);
            assert_eq!(beam(1.0, 0.3, n), 0.0);
            assert_eq!(beam(f32::INFINITY, 0.3, n), 0.0);
            assert_eq!(beam(f32::INFINITY, f32::INFINITY, n), 0.0);
            assert_eq!(beam(1.0, f32::INFINITY, n), 1.0);
            assert_eq!(beam_ratio(1.0, n), 0.0);
            // Just inside the edge, 1 − r = 2^-24: sin(π/2 · 2^-24)^n,
            // accurate (not the cosine's rounding noise, not negative).
            let just = beam_ratio(f32::from_bits(1f32.to_bits() - 1), n);
            let want = (std::f64::consts::FRAC_PI_2 * 2f64.powi(-24)).powf(f64::from(n));
            if want > 1e-37 {
                assert!(
                    (f64::from(just) / want - 1.0).abs() < 1e-5,
                    "{just} vs {want}"
                );
            } else {
                // Below the f32 normals (n = 50): underflows towards 0.
                assert!((0.0..=1e-37).contains(&just), "{just}");
            }
            // Symmetric.
            assert_eq!(beam(-0.1, 0.3, n), beam(0.1, 0.3, n));
            assert!(beam(f32::NAN, 0.3, n).is_nan());
        }
    }

    #[test]
    fn zero_exponent_is_no_dropoff() {
        for theta in [0.0, 0.1, 0.3, 2.0, f32::INFINITY, f32::NAN] {
            assert_eq!(beam(theta, 0.3, 0.0), 1.0);
            assert_eq!(beam(theta, 0.0, 0.0), 1.0);
            assert_eq!(beam_ratio(theta, 0.0), 1.0);
            assert_eq!(beam(theta, 0.3, -1.0), 1.0);
        }
    }

    #[test]
    fn zero_width_beam() {
        for edge in [0.0, -1.0, f32::NAN] {
            assert_eq!(beam(0.0, edge, 2.0), 1.0);
            assert_eq!(beam(1e-30, edge, 2.0), 0.0);
            assert_eq!(beam(1.0, edge, 2.0), 0.0);
        }
    }
}
