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
    /// result is in [0, 1], 0 at `t = 0` and 1 at `t = 1`, non-decreasing.
    /// A NaN `t` gives NaN.
    #[inline]
    #[must_use]
    pub fn unit(self, t: f32) -> f32 {
        let t = t.clamp(0.0, 1.0);
        match self {
            EdgeCurve::Smoothstep => t * t * (3.0 - 2.0 * t),
            EdgeCurve::Linear => t,
            EdgeCurve::Smootherstep => t * t * t * (t * (t * 6.0 - 15.0) + 10.0),
        }
    }

    /// A soft step from `a` to `b`: 0 for `x <= a`, 1 for `x >= b`, the
    /// curve between (RenderMan's `smoothstep(a, b, x)` for
    /// [`EdgeCurve::Smoothstep`]).
    ///
    /// `a == b` (an edge of width zero, including both infinite) is a hard
    /// step: 0 for `x < a`, 1 for `x >= a`. `a > b` is treated as a hard
    /// step at `a`. Units are whatever `x` is measured in.
    #[inline]
    #[must_use]
    pub fn step(self, a: f32, b: f32, x: f32) -> f32 {
        if x < a {
            0.0
        } else if x >= b {
            1.0
        } else if b > a {
            // a <= x < b, so the quotient is in [0, 1) and finite.
            self.unit((x - a) / (b - a))
        } else {
            // a > b and x >= a: treated as a hard step at a.
            1.0
        }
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
