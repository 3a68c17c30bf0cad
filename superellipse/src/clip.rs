//! Soft clipping to two nested superellipses (appendix A).

use falloff::EdgeCurve;
use glam::Vec2;

use crate::ray::gauge;

/// Appendix A's soft clip: 1 inside the inner superellipse, 0 outside the
/// outer one, and `curve` in between.
///
/// * `p`: the point in the superellipses' plane, same units as the radii;
///   any quadrant (it is projected into the first, `|Px|`, `|Py|`).
/// * `inner`: the inner radii `(a, b)`, `>= 0`.
/// * `outer`: the outer radii `(A, B)`, with `A >= a`, `B >= b`.
/// * `d`: the roundness in `[0, 1]`: 1 an ellipse, 0 a rectangle.
/// * `curve`: the edge curve ([`EdgeCurve::Smoothstep`] is the paper's).
///
/// For `d > 0` this is the paper's `1 - step(q, r, 1)`, with `q` and `r`
/// the [`ray_param`](crate::ray_param)s of `p` for the inner and outer radii:
/// along each ray from the centre the edge runs linearly in distance from
/// the inner crossing to the outer one, shaped by `curve`. It is evaluated
/// as `1 - step(Qc, Rc, Pc)`, the same three numbers multiplied by `Pc`, the
/// point's coordinate on the outer curve's major axis for this ray (the
/// step only depends on their ratios); the crossings `Qc`, `Rc` then come
/// out as a radius divided by the rounding factor, so on the axes they are
/// exactly `a, A` or `b, B` and the result is bit for bit the rectangle's.
/// Points beyond the outer radius on the major axis, or well inside the
/// inner curve, are decided from the axis ratios alone, without powers.
///
/// For `d = 0` it is the paper's pure rectangle, composed from x and y
/// clipping: `(1 - step(a, A, |Px|)) * (1 - step(b, B, |Py|))`. This has a
/// different falloff in the corners `a < |Px| < A`, `b < |Py| < B` than the
/// `d -> 0` limit of the round formula (there it is the product of two edge
/// values rather than the edge value along the ray). Measured at `d = 1e-3`
/// over the corner region (test `limits::corner_difference_is_measured`):
/// with edges proportional to the radii (e.g. inner 1 x 1, edges 0.5,
/// smoothstep) the two differ by up to 0.2487, in the middle of the corner's
/// diagonal, where the round formula gives about 1/2 and the rectangle 1/4
/// (the `d -> 0` limit of the difference is exactly 1/4; linear 0.2491,
/// smootherstep 0.2484). With disproportionate edges the rays through a
/// corner leave through the narrower edge and the difference is larger:
/// 0.598 for inner 2 x 1 with edges 0.2 at the sides and 1 at the top. On
/// the axes the two agree exactly, and outside the corners they agree
/// whenever the edges are proportional to the radii.
///
/// The result is in `[0, 1]`, exactly 1 at the centre and strictly inside
/// the inner curve, exactly 0 outside the outer curve (with a zero edge the
/// step is hard and the curve itself counts as outside), non-increasing
/// along every ray
/// from the centre, and continuous when the inner radii are positive. (With
/// a zero inner radius and `d > 0` the inner curve is a segment on the
/// other axis; the segment itself gets 1 while points beside it fall off
/// radially from the centre.)
///
/// A NaN coordinate, a negative radius or a negative `d` give NaN. Radii
/// that do not nest (`A < a`) still give 1 inside both curves and 0 outside
/// both, and a value in `[0, 1]` between them.
///
/// See also [`Superellipse::clip`](crate::Superellipse::clip), which picks
/// the outer radii per quadrant for asymmetric edges.
#[inline]
#[must_use]
pub fn soft_clip(p: Vec2, inner: Vec2, outer: Vec2, d: f32, curve: EdgeCurve) -> f32 {
    if d.is_nan() || d < 0.0 {
        return f32::NAN;
    }
    let (x, y) = (p.x.abs(), p.y.abs());
    if d == 0.0 {
        if !(inner.x >= 0.0 && inner.y >= 0.0 && outer.x >= 0.0 && outer.y >= 0.0) {
            return f32::NAN;
        }
        return (1.0 - curve.step(inner.x, outer.x, x)) * (1.0 - curve.step(inner.y, outer.y, y));
    }
    let o = gauge(x, y, outer.x, outer.y);
    let i = gauge(x, y, inner.x, inner.y);
    if o.m.is_nan() || i.m.is_nan() {
        return f32::NAN;
    }
    if x == 0.0 && y == 0.0 {
        // q = r = +inf: the centre is inside every curve.
        return 1.0;
    }
    // Measure the ray by its coordinate c on the outer curve's major axis.
    let (c, outer_major, inner_major) = if o.y_major {
        (y, outer.y, inner.y)
    } else {
        (x, outer.x, inner.x)
    };
    // Two early answers that need no powers, with the same result as the
    // full computation below. Beyond the outer radius on the major axis the
    // point is outside (the crossing, radius / g, is at most the radius).
    if c >= outer_major {
        return 0.0;
    }
    // Well inside the inner curve: its norm m·g is below 1, as
    // g <= 2^(d/2) <= 1 + 0.41422 d for d in [0, 1] (a convex function under
    // its chord), with a margin for rounding.
    if d <= 1.0 && i.m * (1.0 + 0.415 * d) < 0.999 {
        return 1.0;
    }
    // The outer crossing is c / (m·g) with m = c / radius: radius / g.
    let far = outer_major / o.rounding(d);
    let near = if i.y_major == o.y_major {
        inner_major / i.rounding(d)
    } else {
        // The inner curve's major axis is the other one; c / (m·g) is at
        // most the inner radius on c's axis, so it cannot overflow.
        c / i.norm(d)
    };
    1.0 - curve.step(near, far, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray_param;

    const CIRCLE_IN: Vec2 = Vec2::new(1.0, 1.0);
    const CIRCLE_OUT: Vec2 = Vec2::new(2.0, 2.0);

    #[test]
    fn circle_edge_by_hand() {
        let s = EdgeCurve::Smoothstep;
        // Halfway through the edge: smoothstep(0.5) = 0.5.
        assert_eq!(
            soft_clip(Vec2::new(1.5, 0.0), CIRCLE_IN, CIRCLE_OUT, 1.0, s),
            0.5
        );
        // A quarter of the way: 1 - (3/16 - 2/64) = 0.84375.
        assert_eq!(
            soft_clip(Vec2::new(0.0, -1.25), CIRCLE_IN, CIRCLE_OUT, 1.0, s),
            0.84375
        );
        // Off the axes, at distance 1.5 along (3, 4)/5: also halfway.
        let c = soft_clip(Vec2::new(0.9, 1.2), CIRCLE_IN, CIRCLE_OUT, 1.0, s);
        assert!((c - 0.5).abs() < 1e-6, "{c}");
    }

    #[test]
    fn matches_the_papers_form() {
        // 1 - smoothstep(q, r, 1) with q, r from the paper's ray parameters.
        // The last shape has disproportionate edges, so that at (1.8, 1.05)
        // the ray leaves the inner curve through its top and the outer
        // through its side.
        let cases = [
            (
                Vec2::new(2.0, 1.0),
                Vec2::new(3.0, 1.5),
                Vec2::new(2.2, 0.3),
            ),
            (
                Vec2::new(2.0, 1.0),
                Vec2::new(3.0, 1.5),
                Vec2::new(1.5, 1.1),
            ),
            (
                Vec2::new(2.0, 1.0),
                Vec2::new(3.0, 1.5),
                Vec2::new(-0.4, 1.2),
            ),
            (
                Vec2::new(2.0, 1.0),
                Vec2::new(2.2, 2.0),
                Vec2::new(1.8, -1.05),
            ),
        ];
        for d in [1.0, 0.6, 0.3, 0.05] {
            for (inner, outer, p) in cases {
                let q = ray_param(p.x, p.y, inner.x, inner.y, d);
                let r = ray_param(p.x, p.y, outer.x, outer.y, d);
                let paper = 1.0 - falloff::smoothstep(q, r, 1.0);
                let ours = soft_clip(p, inner, outer, d, EdgeCurve::Smoothstep);
                assert!(
                    (ours - paper).abs() < 1e-5,
                    "d {d} p {p}: {ours} vs {paper}"
                );
                assert!(paper > 0.0 && paper < 1.0, "in the edge zone");
            }
        }
    }

    #[test]
    fn rectangle_by_hand() {
        let s = EdgeCurve::Smoothstep;
        // Each axis halfway through its edge: 0.5 * 0.5.
        assert_eq!(
            soft_clip(Vec2::new(1.5, -1.5), CIRCLE_IN, CIRCLE_OUT, 0.0, s),
            0.25
        );
        // Only x in its edge.
        assert_eq!(
            soft_clip(Vec2::new(-1.5, 0.9), CIRCLE_IN, CIRCLE_OUT, 0.0, s),
            0.5
        );
        assert_eq!(
            soft_clip(Vec2::new(0.99, 0.99), CIRCLE_IN, CIRCLE_OUT, 0.0, s),
            1.0
        );
        assert_eq!(
            soft_clip(Vec2::new(0.0, 2.0), CIRCLE_IN, CIRCLE_OUT, 0.0, s),
            0.0
        );
    }

    #[test]
    fn each_curve_by_hand() {
        // A quarter of the way through the edge on the axis, for every d:
        // 1 - curve(1/4).
        let expected = [
            (EdgeCurve::Smoothstep, 0.84375),
            (EdgeCurve::Linear, 0.75),
            // 1 - (1/64)(10 - 15/4 + 6/16) = 1 - 53/512.
            (EdgeCurve::Smootherstep, 459.0 / 512.0),
        ];
        for (curve, want) in expected {
            for d in [0.0, 1e-6, 0.3, 1.0] {
                let c = soft_clip(Vec2::new(1.25, 0.0), CIRCLE_IN, CIRCLE_OUT, d, curve);
                assert_eq!(c, want, "{curve:?} d {d}");
            }
        }
    }

    #[test]
    fn hard_edge() {
        let r = Vec2::new(2.0, 1.0);
        for d in [0.0, 0.5, 1.0] {
            let s = EdgeCurve::Smoothstep;
            assert_eq!(soft_clip(Vec2::new(1.999, 0.0), r, r, d, s), 1.0);
            assert_eq!(soft_clip(Vec2::new(2.0, 0.0), r, r, d, s), 0.0);
            assert_eq!(soft_clip(Vec2::new(0.0, -1.0), r, r, d, s), 0.0);
        }
    }

    #[test]
    fn centre_and_degenerate_radii() {
        let s = EdgeCurve::Smoothstep;
        for d in [0.0, 0.5, 1.0] {
            assert_eq!(soft_clip(Vec2::ZERO, Vec2::ZERO, Vec2::ONE, d, s), 1.0);
            // A point-like inner curve: a radial falloff from the centre.
            let c = soft_clip(Vec2::new(0.0, 0.5), Vec2::ZERO, Vec2::ONE, d, s);
            assert_eq!(c, 0.5);
            assert!(!soft_clip(Vec2::new(0.3, 0.3), Vec2::ZERO, Vec2::ZERO, d, s).is_nan());
        }
        assert!(soft_clip(Vec2::new(f32::NAN, 0.0), Vec2::ONE, CIRCLE_OUT, 1.0, s).is_nan());
        assert!(soft_clip(Vec2::ONE, -Vec2::ONE, CIRCLE_OUT, 0.0, s).is_nan());
        assert!(soft_clip(Vec2::ONE, Vec2::ONE, CIRCLE_OUT, -1.0, s).is_nan());
    }
}
