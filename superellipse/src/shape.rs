//! A light's (or blocker's) cross-section: a superellipse with per-side
//! soft edges (section 2.2).

use falloff::{EdgeCurve, Error};
use glam::Vec2;
use wide::{f32x8, CmpGe, CmpGt, CmpLt};

use crate::clip::soft_clip;
use crate::ray::gauge;

/// The widths of the soft edge zone on each side of a superellipse, in the
/// same units as its radii, each finite and `>= 0`.
///
/// The edge of a side is added to the radius on that side to give the
/// outer curve: the outer x radius is `width + left` for `x >= 0` and
/// `width + right` for `x < 0`. Sides are named from the light's point of
/// view looking down +z: `left` is +x, `right` is −x, `top` is +y, `bottom`
/// is −y.
///
/// The default is no edge at all (a hard-edged shape). The paper has one
/// width edge and one height edge ([`Edges::symmetric`]); separate sides go
/// beyond it, as its appendix A suggests.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Edges {
    /// The edge width on the +x side. Default 0.
    pub left: f32,
    /// The edge width on the −x side. Default 0.
    pub right: f32,
    /// The edge width on the +y side. Default 0.
    pub top: f32,
    /// The edge width on the −y side. Default 0.
    pub bottom: f32,
}

impl Edges {
    /// No soft edge: a hard-edged shape.
    pub const NONE: Edges = Edges::uniform(0.0);

    /// The paper's edges: `width_edge` on the left and right, `height_edge`
    /// on the top and bottom.
    #[inline]
    #[must_use]
    pub const fn symmetric(width_edge: f32, height_edge: f32) -> Edges {
        Edges {
            left: width_edge,
            right: width_edge,
            top: height_edge,
            bottom: height_edge,
        }
    }

    /// The same edge width `e` on all four sides.
    #[inline]
    #[must_use]
    pub const fn uniform(e: f32) -> Edges {
        Edges::symmetric(e, e)
    }
}

/// A superellipse cross-section with soft edges: the shape of a light's
/// pyramid (section 2.2, appendix A) or of a blocker.
///
/// Invariants, checked by [`Superellipse::new`]: `width` and `height` are
/// finite and `>= 0`; every edge is finite and `>= 0`; the roundness `d` is
/// in `[0, 1]`; every outer radius (radius plus the edge on that side) is
/// positive and finite, so the centre is strictly inside the outer curve.
///
/// Points are in the shape's plane, centred on it, in the units of the
/// radii (for a light, the z = 1 plane of light space). The value is full
/// (1) inside the inner curve, with radii `width` and `height`, and 0
/// outside the outer curve, whose radii are widened by the edges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Superellipse {
    width: f32,
    height: f32,
    edges: Edges,
    roundness: f32,
    curve: EdgeCurve,
    /// Precomputed by [`Superellipse::new`] for the exact early answers of
    /// [`Superellipse::clip`] (functions of the fields above, so they do not
    /// change what equality means).
    quick: Quick,
}

/// What [`Superellipse::clip`] decides most points with, without a
/// division: the outer radii of the `x >= 0, y >= 0` and `x < 0, y < 0`
/// sides and the reciprocals of every radius (`+inf` for a zero inner
/// radius, which the tests then never pass).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Quick {
    /// `(width + left, height + top)`.
    outer_pos: Vec2,
    /// `(width + right, height + bottom)`.
    outer_neg: Vec2,
    /// `1 / outer_pos`.
    inv_outer_pos: Vec2,
    /// `1 / outer_neg`.
    inv_outer_neg: Vec2,
    /// `1 / (width, height)`.
    inv_inner: Vec2,
}

/// The margin, on the squared ellipse norm, by which the quick tests of
/// [`Superellipse::clip`] stay away from the inner and outer curves: far
/// more than the few ulps by which the reciprocal products differ from the
/// quotients of [`soft_clip`], so that a point they decide gets exactly
/// the value the full computation gives.
const QUICK_MARGIN: f32 = 1e-5;

/// The number of points [`Superellipse::clip_lanes`] clips at once: 8, one
/// AVX register of `f32`s (two SSE registers in the portable build).
pub const LANES: usize = 8;

impl Superellipse {
    /// A superellipse with inner radii `width` (x) and `height` (y), soft
    /// edges `edges`, roundness `d` and edge curve `curve`.
    ///
    /// * `width`, `height`: the inner x and y radii (half the full extent),
    ///   finite and `>= 0`. A zero radius makes the inner curve a segment.
    /// * `edges`: each side's edge width, finite and `>= 0`, same units.
    /// * `roundness`: the paper's `d`, in `[0, 1]`: 1 an ellipse, 0 a
    ///   rectangle, between a rounded rectangle.
    /// * `curve`: the transition across the edge zone (the paper's is
    ///   [`EdgeCurve::Smoothstep`], the default of `EdgeCurve`).
    ///
    /// # Errors
    ///
    /// [`Error`] names the first parameter out of range: a NaN, infinite
    /// or negative radius (`width`, `height`) or edge (`left edge`, ...), a
    /// roundness (`roundness d`) outside `[0, 1]`, or an outer radius
    /// (`left outer radius (radius plus edge)`, ...) that is zero (or
    /// infinite) on some side.
    pub fn new(
        width: f32,
        height: f32,
        edges: Edges,
        roundness: f32,
        curve: EdgeCurve,
    ) -> Result<Superellipse, Error> {
        let nonneg =
            |name, v: f32| Error::check(name, v, v.is_finite() && v >= 0.0, "finite and >= 0");
        nonneg("width", width)?;
        nonneg("height", height)?;
        // Per side: the radius it extends and its edge.
        let sides = [
            (width, edges.left),
            (width, edges.right),
            (height, edges.top),
            (height, edges.bottom),
        ];
        const EDGE: [&str; 4] = ["left edge", "right edge", "top edge", "bottom edge"];
        for (name, &(_, edge)) in EDGE.iter().zip(&sides) {
            nonneg(name, edge)?;
        }
        let d = roundness;
        Error::check("roundness d", d, (0.0..=1.0).contains(&d), "in [0, 1]")?;
        const OUTER: [&str; 4] = [
            "left outer radius (radius plus edge)",
            "right outer radius (radius plus edge)",
            "top outer radius (radius plus edge)",
            "bottom outer radius (radius plus edge)",
        ];
        for (name, &(radius, edge)) in OUTER.iter().zip(&sides) {
            let value = radius + edge;
            let ok = value > 0.0 && value.is_finite();
            Error::check(name, value, ok, "positive and finite")?;
        }
        let outer_pos = Vec2::new(width + edges.left, height + edges.top);
        let outer_neg = Vec2::new(width + edges.right, height + edges.bottom);
        Ok(Superellipse {
            width,
            height,
            edges,
            roundness,
            curve,
            quick: Quick {
                outer_pos,
                outer_neg,
                inv_outer_pos: outer_pos.recip(),
                inv_outer_neg: outer_neg.recip(),
                inv_inner: Vec2::new(width, height).recip(),
            },
        })
    }

    /// The inner x radius, `>= 0`.
    #[inline]
    #[must_use]
    pub fn width(&self) -> f32 {
        self.width
    }

    /// The inner y radius, `>= 0`.
    #[inline]
    #[must_use]
    pub fn height(&self) -> f32 {
        self.height
    }

    /// The edge widths.
    #[inline]
    #[must_use]
    pub fn edges(&self) -> Edges {
        self.edges
    }

    /// The roundness `d`, in `[0, 1]`.
    #[inline]
    #[must_use]
    pub fn roundness(&self) -> f32 {
        self.roundness
    }

    /// The edge curve.
    #[inline]
    #[must_use]
    pub fn curve(&self) -> EdgeCurve {
        self.curve
    }

    /// The inner radii `(width, height)`: the curve inside which the value
    /// is 1.
    #[inline]
    #[must_use]
    pub fn inner(&self) -> Vec2 {
        Vec2::new(self.width, self.height)
    }

    /// The outer radii `(A, B)` that apply in `p`'s quadrant: `A = width +
    /// left` for `p.x >= 0` (−0 included) and `width + right` otherwise;
    /// `B = height + top` for `p.y >= 0` and `height + bottom` otherwise.
    /// Both positive and finite.
    ///
    /// The outer curve is made of four quarter superellipses, one per
    /// quadrant, which meet on the axes.
    #[inline]
    #[must_use]
    pub fn outer_for(&self, p: Vec2) -> Vec2 {
        let e = self.edges;
        Vec2::new(
            self.width + if p.x >= 0.0 { e.left } else { e.right },
            self.height + if p.y >= 0.0 { e.top } else { e.bottom },
        )
    }

    /// The bounding rectangle of the outer curve, as `(min, max)` corners:
    /// `(-(width + right), -(height + bottom))` and `(width + left, height +
    /// top)`. [`Superellipse::clip`] is 0 outside it.
    #[inline]
    #[must_use]
    pub fn outer_bounds(&self) -> (Vec2, Vec2) {
        let e = self.edges;
        (
            Vec2::new(-(self.width + e.right), -(self.height + e.bottom)),
            Vec2::new(self.width + e.left, self.height + e.top),
        )
    }

    /// The soft clip factor at `p`, in `[0, 1]`: 1 inside the inner curve,
    /// 0 on or outside the outer curve, the edge curve between
    /// ([`soft_clip`](crate::soft_clip) with the outer radii of `p`'s
    /// quadrant, [`Superellipse::outer_for`]).
    ///
    /// Continuous (for a positive width and height), also across the axes
    /// where the edges change: on an axis the other axis's edge has no
    /// influence. Symmetric in the sign of x and y when the edges are.
    /// A NaN coordinate gives NaN.
    ///
    /// The result is bit for bit [`soft_clip`]'s (property test
    /// `quick::clip_is_soft_clip`); most points are decided before it, with
    /// no division: outside the outer curve's bounding rectangle (0 for
    /// every roundness), and for the ellipse (`d = 1`) clearly outside the
    /// outer or inside the inner ellipse by their squared norms from
    /// precomputed reciprocals, for the rectangle (`d = 0`) inside the
    /// inner one, and for other roundnesses well inside the inner curve
    /// (the same bound as [`soft_clip`]'s own early answer).
    #[inline]
    #[must_use]
    pub fn clip(&self, p: Vec2) -> f32 {
        let q = &self.quick;
        let x = p.x.abs();
        let y = p.y.abs();
        // The same sides as `outer_for` (−0 counts as positive).
        let (outer_x, inv_outer_x) = if p.x >= 0.0 {
            (q.outer_pos.x, q.inv_outer_pos.x)
        } else {
            (q.outer_neg.x, q.inv_outer_neg.x)
        };
        let (outer_y, inv_outer_y) = if p.y >= 0.0 {
            (q.outer_pos.y, q.inv_outer_pos.y)
        } else {
            (q.outer_neg.y, q.inv_outer_neg.y)
        };
        // Beyond the outer radius on either axis: `soft_clip` answers 0
        // for every roundness (for d > 0, the ratio on that axis is >= 1, so
        // the major coordinate is at least its outer radius; for d = 0, that
        // axis's step is 1).
        if x >= outer_x || y >= outer_y {
            return 0.0;
        }
        let d = self.roundness;
        if d == 1.0 {
            let (u, v) = (x * inv_outer_x, y * inv_outer_y);
            if u * u + v * v > 1.0 + QUICK_MARGIN {
                return 0.0;
            }
            let (u, v) = (x * q.inv_inner.x, y * q.inv_inner.y);
            if u * u + v * v < 1.0 - QUICK_MARGIN {
                return 1.0;
            }
            if !(x.is_nan() || y.is_nan()) {
                return ellipse_edge(x, y, self.inner(), Vec2::new(outer_x, outer_y), self.curve);
            }
        } else if d == 0.0 {
            if x < self.width && y < self.height {
                return 1.0;
            }
        } else {
            // soft_clip's early answer is `m (1 + 0.415 d) < 0.999`, with m
            // the larger quotient; the products are within 2 ulps of them.
            // (Both ratios are tested, rather than their max, so that a NaN
            // fails.)
            let k = 1.0 + 0.415 * d;
            if x * q.inv_inner.x * k < 0.998 && y * q.inv_inner.y * k < 0.998 {
                return 1.0;
            }
        }
        slow_clip(p, self.inner(), Vec2::new(outer_x, outer_y), d, self.curve)
    }

    /// [`Superellipse::clip`] of [`LANES`] points at once, `(x[i], y[i])`
    /// each: bit for bit the same values (property test
    /// `quick::clip_lanes_is_clip`). The quick tests run over all lanes
    /// together, without branches, so that the compiler can keep them in
    /// SIMD registers; only the lanes they leave undecided (in the soft
    /// edge, or NaN) go through [`Superellipse::clip`] one by one.
    #[inline]
    #[must_use]
    pub fn clip_lanes(&self, x: &[f32; LANES], y: &[f32; LANES]) -> [f32; LANES] {
        let q = &self.quick;
        let d = self.roundness;
        let (px, py) = (f32x8::new(*x), f32x8::new(*y));
        let (ax, ay) = (px.abs(), py.abs());
        let zero = f32x8::ZERO;
        let (pos_x, pos_y) = (px.cmp_ge(zero), py.cmp_ge(zero));
        let side = |pos: f32x8, a: f32, b: f32| pos.blend(f32x8::splat(a), f32x8::splat(b));
        let outer_x = side(pos_x, q.outer_pos.x, q.outer_neg.x);
        let outer_y = side(pos_y, q.outer_pos.y, q.outer_neg.y);
        // The same tests, in the same order, as `clip`.
        let beyond = ax.cmp_ge(outer_x) | ay.cmp_ge(outer_y);
        let (outside, inside) = if d == 1.0 {
            let u = ax * side(pos_x, q.inv_outer_pos.x, q.inv_outer_neg.x);
            let v = ay * side(pos_y, q.inv_outer_pos.y, q.inv_outer_neg.y);
            let s = ax * f32x8::splat(q.inv_inner.x);
            let t = ay * f32x8::splat(q.inv_inner.y);
            (
                beyond | (u * u + v * v).cmp_gt(f32x8::splat(1.0 + QUICK_MARGIN)),
                (s * s + t * t).cmp_lt(f32x8::splat(1.0 - QUICK_MARGIN)),
            )
        } else if d == 0.0 {
            (
                beyond,
                ax.cmp_lt(f32x8::splat(self.width)) & ay.cmp_lt(f32x8::splat(self.height)),
            )
        } else {
            let k = f32x8::splat(1.0 + 0.415 * d);
            let limit = f32x8::splat(0.998);
            (
                beyond,
                (ax * f32x8::splat(q.inv_inner.x) * k).cmp_lt(limit)
                    & (ay * f32x8::splat(q.inv_inner.y) * k).cmp_lt(limit),
            )
        };
        let one = inside & !outside;
        let mut out = one.blend(f32x8::ONE, zero).to_array();
        // The soft edge (and NaN): neither test decided.
        let mut undecided = !(outside | inside).move_mask() & 0xff;
        while undecided != 0 {
            let i = undecided.trailing_zeros() as usize;
            out[i] = self.clip(Vec2::new(x[i], y[i]));
            undecided &= undecided - 1;
        }
        out
    }

    /// How far `p` is from the centre toward the outer curve: 0 at the
    /// centre, 1 on the outer curve, 2 twice as far along the same ray, and
    /// so on; `1 / `[`Superellipse::outer_ray_param`].
    ///
    /// With `rho` the distance of `p` from the centre, `rho / radial(p)` is
    /// the distance from the centre to the outer curve in `p`'s direction
    /// (the beam distribution's `rho_edge`). For `d = 0` it is the
    /// rectangle's max-norm `max(|x| / A, |y| / B)`, the `d -> 0` limit.
    /// Continuous, `>= 0`, linear along each ray. A NaN coordinate gives
    /// NaN.
    #[inline]
    #[must_use]
    pub fn radial(&self, p: Vec2) -> f32 {
        let outer = self.outer_for(p);
        gauge(p.x.abs(), p.y.abs(), outer.x, outer.y).norm(self.roundness)
    }

    /// Appendix A's `r`: the factor by which to scale `p` to land on the
    /// outer curve, in `(0, +inf]`; `+inf` at the centre, `> 1` inside the
    /// outer curve, `< 1` outside. See [`ray_param`](crate::ray_param) and
    /// [`Superellipse::radial`], its reciprocal.
    #[inline]
    #[must_use]
    pub fn outer_ray_param(&self, p: Vec2) -> f32 {
        1.0 / self.radial(p)
    }
}

/// [`soft_clip`] for the ellipse (`d = 1`), for a first-quadrant point
/// `(x, y)` inside the outer radii's rectangle (`0 <= x < outer.x`, `0 <= y
/// < outer.y`) of a valid [`Superellipse`] (`inner >= 0`, `outer > 0`,
/// finite): the same operations in the same order, so the same bits, with
/// the four axis quotients in one vector division and the two rounding
/// factors' in another, and without the checks the caller has made.
#[inline(never)]
fn ellipse_edge(x: f32, y: f32, inner: Vec2, outer: Vec2, curve: EdgeCurve) -> f32 {
    use glam::Vec4;
    // The gauges' ratios x / A, y / B, x / a, y / b, with 0 / 0 taken as 0
    // (a zero inner radius under a zero coordinate; 0 / A is 0 anyway).
    let coords = Vec4::new(x, y, x, y);
    let q = coords / Vec4::new(outer.x, outer.y, inner.x, inner.y);
    let q = Vec4::select(coords.cmpeq(Vec4::ZERO), Vec4::ZERO, q);
    let [u, v, ui, vi] = q.to_array();
    if x == 0.0 && y == 0.0 {
        return 1.0;
    }
    // Ties go to y, as in the gauge.
    let outer_y_major = v >= u;
    let inner_y_major = vi >= ui;
    let (mo, so) = if outer_y_major { (v, u) } else { (u, v) };
    let (mi, si) = if inner_y_major { (vi, ui) } else { (ui, vi) };
    let (c, outer_major, inner_major) = if outer_y_major {
        (y, outer.y, inner.y)
    } else {
        (x, outer.x, inner.x)
    };
    // soft_clip's early answer (its other one, c >= the outer radius, the
    // caller has excluded).
    if mi * (1.0 + 0.415 * 1.0f32) < 0.999 {
        return 1.0;
    }
    // The rounding factors sqrt(1 + (s/m)^2), 1 where m is 0 or +inf.
    let proper = |m: f32| m > 0.0 && m < f32::INFINITY;
    let t = Vec4::new(so, si, 0.0, 0.0) / Vec4::new(mo, mi, 1.0, 1.0);
    let g = (Vec4::ONE + t * t).sqrt();
    let g_o = if proper(mo) { g.x } else { 1.0 };
    let g_i = if proper(mi) { g.y } else { 1.0 };
    // far = A_major / g_o; near = a_major / g_i on the same major axis,
    // else c / (m_i g_i).
    let same = inner_y_major == outer_y_major;
    let num = Vec4::new(outer_major, if same { inner_major } else { c }, 0.0, 0.0);
    let den = Vec4::new(g_o, if same { g_i } else { mi * g_i }, 1.0, 1.0);
    let r = num / den;
    // 1 - curve.step(near, far, c), its ends decided here.
    let (near, far) = (r.y, r.x);
    if c < near {
        1.0
    } else if c >= far {
        0.0
    } else if far > near {
        1.0 - curve.step_between(near, far, c)
    } else {
        f32::NAN
    }
}

/// [`soft_clip`] itself, out of line so that the quick tests of
/// [`Superellipse::clip`] stay small enough to inline.
#[inline(never)]
fn slow_clip(p: Vec2, inner: Vec2, outer: Vec2, d: f32, curve: EdgeCurve) -> f32 {
    soft_clip(p, inner, outer, d, curve)
}

#[cfg(test)]
mod tests {
    use super::*;
    use falloff::ErrorKind;

    fn shape(w: f32, h: f32, e: Edges, d: f32) -> Result<Superellipse, Error> {
        Superellipse::new(w, h, e, d, EdgeCurve::Smoothstep)
    }

    /// The parameter an error names, and its value (`None` for NaN).
    fn bad(r: Result<Superellipse, Error>) -> (&'static str, Option<f32>) {
        let e = r.unwrap_err();
        let value = match *e.kind() {
            ErrorKind::OutOfRange { value, .. } => Some(value),
            ErrorKind::NotANumber => None,
            _ => unreachable!("{e}"),
        };
        (e.parameter(), value)
    }

    #[test]
    fn constructor_rejects_bad_parameters() {
        let ok = Edges::uniform(0.5);
        assert_eq!(bad(shape(-1.0, 1.0, ok, 1.0)), ("width", Some(-1.0)));
        assert_eq!(bad(shape(1.0, f32::NAN, ok, 1.0)), ("height", None));
        assert_eq!(
            bad(shape(1.0, f32::INFINITY, ok, 1.0)),
            ("height", Some(f32::INFINITY))
        );
        let edges = Edges { top: -0.1, ..ok };
        assert_eq!(bad(shape(1.0, 1.0, edges, 1.0)), ("top edge", Some(-0.1)));
        let edges = Edges {
            right: f32::INFINITY,
            ..ok
        };
        assert_eq!(bad(shape(1.0, 1.0, edges, 1.0)).0, "right edge");
        for d in [-0.01, 1.01, f32::NAN, f32::INFINITY] {
            assert_eq!(bad(shape(1.0, 1.0, ok, d)).0, "roundness d");
        }
        let edges = Edges { bottom: 0.0, ..ok };
        assert_eq!(
            bad(shape(1.0, 0.0, edges, 1.0)),
            ("bottom outer radius (radius plus edge)", Some(0.0))
        );
        assert_eq!(
            bad(shape(f32::MAX, 1.0, Edges::uniform(f32::MAX), 1.0)).0,
            "left outer radius (radius plus edge)"
        );
        // Zero inner radii are fine when the edges give the outer curve a
        // size; so are hard edges on a non-degenerate shape.
        assert!(shape(0.0, 0.0, Edges::uniform(1.0), 0.5).is_ok());
        assert!(shape(1.0, 2.0, Edges::NONE, 0.0).is_ok());
    }

    #[test]
    fn errors_display_the_parameter() {
        let e = shape(1.0, 1.0, Edges::NONE, 2.0).unwrap_err();
        assert_eq!(e.to_string(), "roundness d is 2, expected in [0, 1]");
        let e = shape(1.0, 0.0, Edges::symmetric(1.0, 0.0), 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "top outer radius (radius plus edge) is 0, expected positive and finite"
        );
        let _: &dyn std::error::Error = &e;
    }

    #[test]
    fn edges_constructors() {
        let e = Edges::symmetric(0.5, 0.25);
        assert_eq!((e.left, e.right, e.top, e.bottom), (0.5, 0.5, 0.25, 0.25));
        assert_eq!(Edges::uniform(0.1), Edges::symmetric(0.1, 0.1));
        assert_eq!(Edges::default(), Edges::NONE);
    }

    #[test]
    fn asymmetric_edges_by_hand() {
        // width 2, height 1; left 1 (+x), right 0.5 (-x), top 0.25 (+y),
        // bottom 0.5 (-y). Halfway through each side's edge is 0.5.
        let e = Edges {
            left: 1.0,
            right: 0.5,
            top: 0.25,
            bottom: 0.5,
        };
        for d in [0.0, 0.3, 1.0] {
            let s = shape(2.0, 1.0, e, d).unwrap();
            assert_eq!(s.clip(Vec2::new(2.5, 0.0)), 0.5);
            assert_eq!(s.clip(Vec2::new(-2.25, 0.0)), 0.5);
            assert_eq!(s.clip(Vec2::new(0.0, 1.125)), 0.5);
            assert_eq!(s.clip(Vec2::new(0.0, -1.25)), 0.5);
            assert_eq!(s.clip(Vec2::new(3.0, 0.0)), 0.0);
            assert_eq!(s.clip(Vec2::new(-2.5, 0.0)), 0.0);
            assert_eq!(s.clip(Vec2::new(0.0, 1.25)), 0.0);
            assert_eq!(s.clip(Vec2::new(0.0, -1.5)), 0.0);
            assert_eq!(s.clip(Vec2::new(-1.99, 0.0)), 1.0);
            assert_eq!(s.outer_for(Vec2::new(1.0, -1.0)), Vec2::new(3.0, 1.5));
            assert_eq!(s.outer_for(Vec2::new(-0.0, 0.0)), Vec2::new(3.0, 1.25));
            assert_eq!(s.outer_for(Vec2::new(-1.0, 1.0)), Vec2::new(2.5, 1.25));
            assert_eq!(
                s.outer_bounds(),
                (Vec2::new(-2.5, -1.5), Vec2::new(3.0, 1.25))
            );
        }
    }

    #[test]
    fn radial_by_hand() {
        let s = shape(2.0, 1.0, Edges::symmetric(1.0, 1.0), 1.0).unwrap();
        // Outer ellipse 3 x 2.
        assert_eq!(s.radial(Vec2::ZERO), 0.0);
        assert_eq!(s.outer_ray_param(Vec2::ZERO), f32::INFINITY);
        assert_eq!(s.radial(Vec2::new(-3.0, 0.0)), 1.0);
        assert_eq!(s.radial(Vec2::new(0.0, 1.0)), 0.5);
        assert_eq!(s.outer_ray_param(Vec2::new(0.0, -4.0)), 0.5);
        // (1.5, 1): (0.5^2 + 0.5^2)^(1/2) = sqrt(1/2).
        let r = s.radial(Vec2::new(1.5, 1.0));
        assert!((r - std::f32::consts::FRAC_1_SQRT_2).abs() < 1e-6, "{r}");
        // The rectangle: the max-norm.
        let s = shape(2.0, 1.0, Edges::symmetric(1.0, 1.0), 0.0).unwrap();
        assert_eq!(s.radial(Vec2::new(1.5, -1.9)), 0.95);
        assert!(s.radial(Vec2::new(f32::NAN, 1.0)).is_nan());
    }

    #[test]
    fn accessors() {
        let e = Edges::symmetric(0.5, 0.25);
        let s = Superellipse::new(2.0, 1.0, e, 0.3, EdgeCurve::Linear).unwrap();
        assert_eq!(s.width(), 2.0);
        assert_eq!(s.height(), 1.0);
        assert_eq!(s.edges(), e);
        assert_eq!(s.roundness(), 0.3);
        assert_eq!(s.curve(), EdgeCurve::Linear);
        assert_eq!(s.inner(), Vec2::new(2.0, 1.0));
    }
}
