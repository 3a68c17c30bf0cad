//! Why a superellipse could not be built.

use std::fmt;

/// A parameter of [`Superellipse::new`](crate::Superellipse::new) out of
/// range.
///
/// Each variant names the parameter (in the paper's vocabulary) and carries
/// the offending value.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum ShapeError {
    /// The width or height (an inner radius) is NaN, infinite or negative.
    Radius {
        /// `"width"` or `"height"`.
        name: &'static str,
        /// The value given.
        value: f32,
    },
    /// An edge width is NaN, infinite or negative.
    Edge {
        /// `"left"`, `"right"`, `"top"` or `"bottom"`.
        side: &'static str,
        /// The value given.
        value: f32,
    },
    /// The roundness `d` is NaN or outside `[0, 1]`.
    Roundness {
        /// The value given.
        value: f32,
    },
    /// The outer curve has zero size on one side (radius plus edge is 0,
    /// e.g. `width = 0` with `left = 0`), or that sum overflows to infinity.
    /// The centre must lie strictly inside the outer curve.
    Outer {
        /// `"left"`, `"right"`, `"top"` or `"bottom"`.
        side: &'static str,
        /// The outer radius on that side: radius plus edge.
        value: f32,
    },
}

impl fmt::Display for ShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ShapeError::Radius { name, value } => write!(
                f,
                "superellipse {name} must be finite and non-negative, got {value}"
            ),
            ShapeError::Edge { side, value } => write!(
                f,
                "superellipse {side} edge width must be finite and non-negative, got {value}"
            ),
            ShapeError::Roundness { value } => {
                write!(f, "superellipse roundness must be in [0, 1], got {value}")
            }
            ShapeError::Outer { side, value } => write!(
                f,
                "superellipse outer radius on the {side} side (radius plus edge) \
                 must be positive and finite, got {value}"
            ),
        }
    }
}

impl std::error::Error for ShapeError {}
