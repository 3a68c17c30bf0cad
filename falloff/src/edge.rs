//! The edge-curve family: the transition used by every soft edge of the
//! light (shape edges, blocker edges, cuton and cutoff).

/// The curve that carries a soft edge from 0 to 1.
///
/// Every soft edge in the model is `curve.step(a, b, x)`: 0 for `x <= a`,
/// 1 for `x >= b`, and a monotone transition between. The paper uses
/// RenderMan's Hermite `smoothstep` (appendix A) and notes that "other
/// falloff functions than the Hermitian smoothstep could be useful"; linear
/// and Perlin's smootherstep are offered as well.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum EdgeCurve {
    /// RenderMan's Hermite `smoothstep`: `3t² − 2t³`. The paper's curve and
    /// the default.
    #[default]
    Smoothstep,
    /// A linear ramp: `t`. Continuous, but its slope jumps at both ends.
    Linear,
    /// Perlin's `smootherstep`: `6t⁵ − 15t⁴ + 10t³`, with zero first and
    /// second derivatives at both ends.
    Smootherstep,
}

impl EdgeCurve {
    /// Every curve, in the order of its documentation.
    pub const ALL: [EdgeCurve; 3] = [
        EdgeCurve::Smoothstep,
        EdgeCurve::Linear,
        EdgeCurve::Smootherstep,
    ];

    /// The curve's name as spelled in `.rig` files: `"smoothstep"`,
    /// `"linear"` or `"smootherstep"`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            EdgeCurve::Smoothstep => "smoothstep",
            EdgeCurve::Linear => "linear",
            EdgeCurve::Smootherstep => "smootherstep",
        }
    }

    /// The curve with that name (see [`EdgeCurve::name`]), if any.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The curve on the unit interval: `t` is clamped to [0, 1] and the
    /// result is in [0, 1], exactly 0 at `t = 0` and exactly 1 at `t = 1`,
    /// non-decreasing, and symmetric (`unit(1 - t) = 1 - unit(t)`, to within
    /// rounding). A NaN `t` gives NaN. Never panics.
    #[inline]
    #[must_use]
    pub fn unit(self, t: f32) -> f32 {
        // NaN survives the clamp and the polynomial.
        self.unit64(f64::from(t.clamp(0.0, 1.0))) as f32
    }

    /// The polynomial on an already clamped `t`, in `f64`, so that rounding
    /// cannot make the `f32` result step backwards.
    #[inline]
    fn unit64(self, t: f64) -> f64 {
        match self {
            EdgeCurve::Smoothstep => t * t * (3.0 - 2.0 * t),
            EdgeCurve::Linear => t,
            EdgeCurve::Smootherstep => t * t * t * (t * (t * 6.0 - 15.0) + 10.0),
        }
    }

    /// A soft step from `a` to `b`: 0 for `x <= a`, 1 for `x >= b`, the
    /// curve between (RenderMan's `smoothstep(a, b, x)` for
    /// [`EdgeCurve::Smoothstep`]). Units are whatever `x` is measured in.
    ///
    /// The result is in [0, 1] and non-decreasing in `x` for every non-NaN
    /// `a`, `b` and `x`, infinite ones included:
    ///
    /// - `a == b` (an edge of width zero) is a hard step: 0 for `x < a`, 1
    ///   for `x >= a`. `a > b` is a hard step at `a`.
    /// - The ramp's position is computed in `f64`, so huge finite edges
    ///   (`b - a` beyond `f32::MAX`) do not overflow.
    /// - An infinite end of a ramp counts as `±f32::MAX`: `step(-inf, b, x)`
    ///   is 1 (to within rounding) for ordinary finite `x`, and
    ///   `step(a, +inf, x)` is 0 for ordinary finite `x`; no `inf - inf` NaN.
    /// - A NaN `x` gives NaN; a NaN `a` or `b` gives NaN or a value in
    ///   [0, 1].
    ///
    /// Never panics.
    #[inline]
    #[must_use]
    pub fn step(self, a: f32, b: f32, x: f32) -> f32 {
        if x < a {
            0.0
        } else if x >= b {
            1.0
        } else if b > a {
            // a <= x < b (or x is NaN), so the quotient is in [0, 1). f64
            // keeps b - a finite for finite ends; infinite ends are clamped
            // to the largest finite f32 so that no inf - inf appears.
            // (`if` rather than `max`, which would swallow a NaN x.)
            let lo = f64::from(f32::MIN);
            let hi = f64::from(f32::MAX);
            let up = |v: f32| if f64::from(v) < lo { lo } else { f64::from(v) };
            let (a, x) = (up(a), up(x));
            let b = if f64::from(b) > hi { hi } else { f64::from(b) };
            self.unit64(((x - a) / (b - a)).clamp(0.0, 1.0)) as f32
        } else {
            // Only reached when x, a or b is NaN: every other case was
            // decided above.
            f32::NAN
        }
    }
}

impl EdgeCurve {
    /// [`EdgeCurve::step`] inside its ramp: for finite `a < b` and `a <=
    /// x < b`, the same value (bit for bit; property test
    /// `edge::step_between_is_step`), without the tests and clamps for the
    /// ends, infinite ends and NaN. Outside those preconditions the result
    /// is unspecified (but never a panic). For a caller that has already
    /// decided the ends, like `superellipse`'s ellipse edge.
    #[inline]
    #[must_use]
    pub fn step_between(self, a: f32, b: f32, x: f32) -> f32 {
        let (a, b, x) = (f64::from(a), f64::from(b), f64::from(x));
        self.unit64(((x - a) / (b - a)).clamp(0.0, 1.0)) as f32
    }
}

/// RenderMan's `smoothstep(a, b, x)`: the Hermite step
/// ([`EdgeCurve::Smoothstep`]), with the `a == b` guard of
/// [`EdgeCurve::step`].
#[inline]
#[must_use]
pub fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    EdgeCurve::Smoothstep.step(a, b, x)
}

/// A linear step from `a` to `b` ([`EdgeCurve::Linear`]).
#[inline]
#[must_use]
pub fn linearstep(a: f32, b: f32, x: f32) -> f32 {
    EdgeCurve::Linear.step(a, b, x)
}

/// Perlin's smootherstep from `a` to `b` ([`EdgeCurve::Smootherstep`]).
#[inline]
#[must_use]
pub fn smootherstep(a: f32, b: f32, x: f32) -> f32 {
    EdgeCurve::Smootherstep.step(a, b, x)
}
