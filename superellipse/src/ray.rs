//! Where a ray from the centre meets a superellipse (appendix A), computed
//! without overflow for any roundness.

/// The superellipse gauge of a first-quadrant point `(x, y)` (both `>= 0`):
/// the norm is `m * g`, where `m` is the larger of the two axis ratios
/// `x / a`, `y / b` (the rectangle's max-norm) and
/// `g = (1 + (s / m)^(2/d))^(d/2)` in `[1, 2^(d/2)]` is the rounding factor
/// from the smaller ratio `s`.
///
/// Kept apart, `m` and `g` let [`crate::soft_clip`] decide most points from
/// `m` alone and find where the ray crosses a curve without dividing by `m`
/// when the crossing lies on the same major axis (that is what makes it
/// agree bit for bit with the rectangle on the axes).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Gauge {
    /// The larger axis ratio (`+inf` for a zero radius under a non-zero
    /// coordinate, NaN for invalid input).
    pub(crate) m: f32,
    /// The smaller axis ratio.
    s: f32,
    /// Whether the y ratio is the larger one (ties go to y).
    pub(crate) y_major: bool,
}

impl Gauge {
    const NAN: Gauge = Gauge {
        m: f32::NAN,
        s: f32::NAN,
        y_major: false,
    };

    /// The rounding factor `g` for roundness `d >= 0`, in `[1, 2^(d/2)]`;
    /// 1 when `m` is 0 or `+inf` (the norm is then 0 or `+inf` whatever
    /// `g` is) or NaN.
    #[inline]
    pub(crate) fn rounding(self, d: f32) -> f32 {
        if self.m > 0.0 && self.m < f32::INFINITY {
            rounding(self.s / self.m, d)
        } else {
            1.0
        }
    }

    /// The norm `m * g`: 0 at the centre, 1 on the curve.
    #[inline]
    pub(crate) fn norm(self, d: f32) -> f32 {
        self.m * self.rounding(d)
    }
}

/// `coord / radius` with `0 / 0` defined as 0: a point on the axis of a
/// degenerate curve of zero radius.
#[inline]
fn ratio(coord: f32, radius: f32) -> f32 {
    if coord == 0.0 {
        0.0
    } else {
        coord / radius
    }
}

/// `(1 + t^(2/d))^(d/2)` for `t` in `[0, 1]` and `d >= 0`.
///
/// `t^(2/d)` only ever underflows (to 0, which is the right limit), and the
/// outer power of a number in `[1, 2]` is harmless, so nothing overflows even
/// when `2/d` itself is `+inf`.
#[inline]
fn rounding(t: f32, d: f32) -> f32 {
    if d == 1.0 {
        (1.0 + t * t).sqrt()
    } else if d == 0.0 {
        // The d -> 0 limit: (1 + t^inf)^0 = 1 for every t in [0, 1].
        1.0
    } else {
        (1.0 + t.powf(2.0 / d)).powf(0.5 * d)
    }
}

/// The gauge of `(x, y)`, `x, y >= 0` (or NaN), for radii `a`, `b`.
/// Negative or NaN radii give a NaN gauge.
#[inline]
pub(crate) fn gauge(x: f32, y: f32, a: f32, b: f32) -> Gauge {
    if !(a >= 0.0 && b >= 0.0) {
        return Gauge::NAN;
    }
    let u = ratio(x, a);
    let v = ratio(y, b);
    if v >= u {
        Gauge {
            m: v,
            s: u,
            y_major: true,
        }
    } else if u > v {
        Gauge {
            m: u,
            s: v,
            y_major: false,
        }
    } else {
        // One of them is NaN.
        Gauge::NAN
    }
}

/// The superellipse norm of `P = (px, py)`: `((|Px|/a)^(2/d) + (|Py|/b)^(2/d))^(d/2)`,
/// the reciprocal of [`ray_param`].
///
/// It is 0 at the centre, 1 on the curve with radii `a`, `b` and roundness
/// `d`, and scales linearly along every ray from the centre ("how far toward
/// the curve", in units of the curve's own distance). For `d = 0` it is the
/// rectangle's max-norm `max(|Px|/a, |Py|/b)`, the `d -> 0` limit.
///
/// Same arguments, definitions and edge cases as [`ray_param`]: a zero
/// radius gives `+inf` for a point off the other axis and treats a point on
/// that axis by the other ratio alone; NaN in, negative radii or negative
/// `d` give NaN.
#[inline]
#[must_use]
pub fn norm(px: f32, py: f32, a: f32, b: f32, d: f32) -> f32 {
    if d.is_nan() || d < 0.0 {
        return f32::NAN;
    }
    gauge(px.abs(), py.abs(), a, b).norm(d)
}

/// Appendix A's ray parameter `q`: the factor by which to scale `P` so that
/// `q·P` lies on the superellipse with radii `a`, `b` and roundness `d`.
///
/// This is the paper's
/// `q = ab((b·Px)^(2/d) + (a·Py)^(2/d))^(-d/2)`, with `P` projected into the
/// first quadrant (`|Px|`, `|Py|`; so `q` does not depend on the signs). It
/// is computed as `1 / (m·(1 + (s/m)^(2/d))^(d/2))` with `m` the larger and
/// `s` the smaller of `|Px|/a` and `|Py|/b`, which never overflows nor
/// loses the answer to underflow, even for `d = 1e-6`. (The paper's form
/// raises `b·Px` to the power `2/d`: at `d = 0.05` a product of 10 already
/// overflows `f32`, and near the rectangle every product above 1 overflows
/// and every one below underflows.)
///
/// * `px`, `py`: the point, in the same units as the radii. Any sign.
/// * `a`, `b`: the x and y radii, `>= 0` (zero and `+inf` are allowed).
/// * `d`: the roundness, 1 for an ellipse, 0 for the rectangle; the paper's
///   range is `[0, 1]` (`d > 1` gives the concave curves of the same
///   equation, e.g. a diamond at `d = 2`).
///
/// Returns `q` in `[0, +inf]`: `q > 1` inside the curve, `q = 1` on it,
/// `q < 1` outside. For `d = 0`, `q = 1 / max(|Px|/a, |Py|/b)`, the
/// rectangle (the `d -> 0` limit).
///
/// Edge cases:
/// * `P = 0` (the centre): `q = +inf`.
/// * A zero radius `a = 0`: a point with `Px != 0` gives `q = 0` (no
///   positive multiple of it reaches the degenerate curve, which is the
///   segment `|y| <= b` on the y axis); a point with `Px = 0` is measured by
///   `|Py|/b` alone, `q = b / |Py|`. That is, `0/0` is taken as 0. The same
///   for `b = 0`.
/// * NaN in any argument, a negative radius or a negative `d` give NaN; so
///   does an infinite coordinate over an infinite radius.
/// * When the true `q` is beyond the range of `f32` it comes out as `+inf`
///   or `0`.
///
/// See also [`norm`], its reciprocal, and [`crate::soft_clip`].
#[inline]
#[must_use]
pub fn ray_param(px: f32, py: f32, a: f32, b: f32, d: f32) -> f32 {
    1.0 / norm(px, py, a, b, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circle_through_a_pythagorean_point() {
        // (3, 4) is at distance 5: on the circle of radius 5 (q = 1), and
        // halfway to the circle of radius 10 (q = 2).
        assert_eq!(ray_param(3.0, 4.0, 5.0, 5.0, 1.0), 1.0);
        assert_eq!(ray_param(3.0, 4.0, 10.0, 10.0, 1.0), 2.0);
        assert_eq!(norm(-3.0, 4.0, 10.0, 10.0, 1.0), 0.5);
    }

    #[test]
    fn ellipse_on_the_diagonal() {
        // x^2/4 + y^2 = 1 along (s, s): s^2 (1/4 + 1) = 1, s = 1/sqrt(1.25).
        let q = ray_param(1.0, 1.0, 2.0, 1.0, 1.0);
        assert!((q - 0.894_427_2).abs() < 1e-6, "{q}");
    }

    #[test]
    fn rounded_rectangle_on_the_diagonal() {
        // d = 1/2: exponent 4; s^4 (1 + 1) = 1, s = 2^(-1/4).
        let q = ray_param(1.0, 1.0, 1.0, 1.0, 0.5);
        assert!((q - 0.840_896_4).abs() < 1e-6, "{q}");
        // The paper's own form, ab((b Px)^(2/d) + (a Py)^(2/d))^(-d/2), for
        // P = (1, 2), a = 2, b = 3, d = 0.5: 6 (81 + 256)^(-1/4).
        let paper = 6.0 * 337.0_f64.powf(-0.25);
        let q = ray_param(1.0, 2.0, 2.0, 3.0, 0.5);
        assert!((f64::from(q) - paper).abs() < 1e-6, "{q} vs {paper}");
    }

    #[test]
    fn rectangle_is_the_max_norm() {
        assert_eq!(ray_param(1.0, 0.5, 2.0, 2.0, 0.0), 2.0);
        assert_eq!(ray_param(-1.0, -3.0, 2.0, 2.0, 0.0), 2.0 / 3.0);
        // On the diagonal of a square too: the d -> 0 limit, not 2^(-d/2).
        assert_eq!(ray_param(1.0, 1.0, 1.0, 1.0, 0.0), 1.0);
    }

    #[test]
    fn centre_and_infinity() {
        for d in [0.0, 1e-6, 0.3, 1.0] {
            assert_eq!(ray_param(0.0, 0.0, 1.0, 2.0, d), f32::INFINITY);
            assert_eq!(ray_param(-0.0, 0.0, 1.0, 2.0, d), f32::INFINITY);
            assert_eq!(ray_param(f32::INFINITY, 1.0, 1.0, 2.0, d), 0.0);
            assert_eq!(ray_param(1.0, f32::NEG_INFINITY, 1.0, 2.0, d), 0.0);
        }
    }

    #[test]
    fn zero_radii_are_defined() {
        for d in [0.0, 1e-6, 0.3, 1.0] {
            // A segment on the y axis: points on the axis reach it...
            assert_eq!(ray_param(0.0, 4.0, 0.0, 2.0, d), 0.5);
            // ... points off it never do.
            assert_eq!(ray_param(1e-30, 4.0, 0.0, 2.0, d), 0.0);
            assert_eq!(ray_param(4.0, 0.0, 2.0, 0.0, d), 0.5);
            // A point: only the centre itself is "inside".
            assert_eq!(ray_param(0.0, 0.0, 0.0, 0.0, d), f32::INFINITY);
            assert_eq!(ray_param(1.0, 0.0, 0.0, 0.0, d), 0.0);
            assert_eq!(ray_param(1.0, 1.0, 0.0, 0.0, d), 0.0);
        }
    }

    #[test]
    fn invalid_input_is_nan() {
        assert!(ray_param(f32::NAN, 1.0, 1.0, 1.0, 1.0).is_nan());
        assert!(ray_param(1.0, f32::NAN, 1.0, 1.0, 1.0).is_nan());
        assert!(ray_param(0.0, 1.0, f32::NAN, 1.0, 1.0).is_nan());
        assert!(ray_param(0.0, 1.0, -1.0, 1.0, 1.0).is_nan());
        assert!(ray_param(1.0, 1.0, 1.0, 1.0, -0.5).is_nan());
        assert!(ray_param(1.0, 1.0, 1.0, 1.0, f32::NAN).is_nan());
        assert!(ray_param(f32::INFINITY, 1.0, f32::INFINITY, 1.0, 1.0).is_nan());
        // An infinite radius with a finite coordinate is just a zero ratio.
        assert_eq!(ray_param(5.0, 2.0, f32::INFINITY, 1.0, 0.5), 0.5);
    }

    #[test]
    fn tiny_roundness_does_not_overflow() {
        // The paper's form would compute (b Px)^(2e6): overflow.
        for d in [1e-6, 1e-4, 1e-30, f32::MIN_POSITIVE / 4.0] {
            let q = ray_param(3.0, 2.999, 1.0, 1.0, d);
            assert!(q.is_finite() && q > 0.0);
            assert!((q - 1.0 / 3.0).abs() < 1e-6, "d = {d}: {q}");
        }
    }
}
