//! Shared strategies, reference computations in f64, and constructions of
//! points on the curves.

use glam::Vec2;
use proptest::prelude::*;
use superellipse::{EdgeCurve, Edges, Superellipse};

/// The point of the first-quadrant superellipse with radii `a`, `b` and
/// roundness `d` at parameter `phi` in `[0, pi/2]`:
/// `(a cos(phi)^d, b sin(phi)^d)`, which satisfies the curve's equation
/// since `(cos^d)^(2/d) = cos^2`.
pub fn curve_point(a: f32, b: f32, d: f32, phi: f32) -> Vec2 {
    let (s, c) = f64::from(phi).sin_cos();
    let d = f64::from(d);
    Vec2::new(
        (f64::from(a) * c.max(0.0).powf(d)) as f32,
        (f64::from(b) * s.max(0.0).powf(d)) as f32,
    )
}

/// The superellipse norm in f64, straight from the equation but factored as
/// the crate does so that it does not overflow: the reference for widths.
pub fn norm64(x: f64, y: f64, a: f64, b: f64, d: f64) -> f64 {
    let (u, v) = (x.abs() / a, y.abs() / b);
    let (m, s) = if u >= v { (u, v) } else { (v, u) };
    if m == 0.0 {
        return 0.0;
    }
    if d == 0.0 {
        return m;
    }
    m * (1.0 + (s / m).powf(2.0 / d)).powf(d / 2.0)
}

/// `q` by bisection on `f(s) = (s|x|/a)^(2/d) + (s|y|/b)^(2/d) - 1` in f64:
/// only the sign of `f` is used, so overflow to `+inf` and underflow to 0
/// do not matter. Requires `(x, y) != 0` and `d > 0`.
pub fn bisect_q(x: f32, y: f32, a: f32, b: f32, d: f32) -> f64 {
    let (x, y, a, b, d) = (
        f64::from(x).abs(),
        f64::from(y).abs(),
        f64::from(a),
        f64::from(b),
        f64::from(d),
    );
    let e = 2.0 / d;
    let f = |s: f64| (s * x / a).powf(e) + (s * y / b).powf(e) - 1.0;
    let m = (x / a).max(y / b);
    let (mut lo, mut hi) = (0.0, 2.0 / m);
    assert!(f(lo) < 0.0 && f(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The largest slope of each edge curve on [0, 1].
pub fn max_slope(curve: EdgeCurve) -> f32 {
    match curve {
        EdgeCurve::Smoothstep => 1.5,
        EdgeCurve::Linear => 1.0,
        EdgeCurve::Smootherstep => 1.875,
    }
}

/// A roundness: the ends, tiny values near the rectangle, and anything.
pub fn roundness() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0f32),
        Just(1.0f32),
        Just(1e-6f32),
        Just(1e-3f32),
        0.0f32..=1.0,
    ]
}

/// Any edge curve.
pub fn curve() -> impl Strategy<Value = EdgeCurve> {
    prop::sample::select(EdgeCurve::ALL.to_vec())
}

/// An edge width: often zero (a hard edge), otherwise up to 3.
pub fn edge() -> impl Strategy<Value = f32> {
    prop_oneof![1 => Just(0.0f32), 4 => 0.01f32..3.0]
}

/// Four independent edges.
pub fn edges() -> impl Strategy<Value = Edges> {
    (edge(), edge(), edge(), edge()).prop_map(|(left, right, top, bottom)| Edges {
        left,
        right,
        top,
        bottom,
    })
}

/// A valid shape with positive radii and any edges.
pub fn shape() -> impl Strategy<Value = Superellipse> {
    (0.05f32..5.0, 0.05f32..5.0, edges(), roundness(), curve())
        .prop_map(|(w, h, e, d, c)| Superellipse::new(w, h, e, d, c).unwrap())
}

/// A valid shape whose edges are symmetric (left = right, top = bottom).
pub fn symmetric_shape() -> impl Strategy<Value = Superellipse> {
    (
        0.05f32..5.0,
        0.05f32..5.0,
        edge(),
        edge(),
        roundness(),
        curve(),
    )
        .prop_map(|(w, h, ew, eh, d, c)| {
            Superellipse::new(w, h, Edges::symmetric(ew, eh), d, c).unwrap()
        })
}

/// Quadrant signs.
pub fn signs() -> impl Strategy<Value = Vec2> {
    prop::sample::select(vec![
        Vec2::new(1.0, 1.0),
        Vec2::new(-1.0, 1.0),
        Vec2::new(1.0, -1.0),
        Vec2::new(-1.0, -1.0),
    ])
}
