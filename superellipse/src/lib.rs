//! Soft-edged superellipses: the cross-section of a light's pyramid and the
//! shape of its blockers, from Barzel's "Lighting Controls for Computer
//! Cinematography" (JGT 1997). A superellipse `(x/a)^(2/d) + (y/b)^(2/d) =
//! 1` varies with its roundness `d` from an ellipse (`d = 1`) through
//! rounded rectangles to a rectangle (`d -> 0`); section 2.2 nests two of
//! them to make a soft edge, full intensity inside the inner one and none
//! outside the outer one. This crate implements the paper's appendix A:
//! [`ray_param`] finds where the ray from the centre through a point meets a
//! superellipse, [`soft_clip`] turns the two crossings into a clip factor,
//! and [`Superellipse`] is a validated shape with per-side edge widths
//! ([`Edges`]) and a choice of edge curve ([`EdgeCurve`], re-exported from
//! `falloff`), both of which the paper suggests but does not do.
//!
//! The key design decision is how the crossing is computed. The paper's
//! closed form `q = ab((b·Px)^(2/d) + (a·Py)^(2/d))^(-d/2)` raises numbers to
//! the power `2/d`: for a rounded rectangle of `d = 0.05` with radii and
//! coordinates around 10 that is already beyond `f32`, and near the
//! rectangle it overflows or underflows for almost every point. We factor
//! out the larger of the two axis ratios, `m = max(|Px|/a, |Py|/b)`, and
//! write the superellipse norm as `m·(1 + (s/m)^(2/d))^(d/2)` with `s` the
//! smaller ratio: now the only large power is of a number in `[0, 1]`, which
//! can only underflow, and to the right limit, so the formula holds from
//! `d = 1` down to `d = 1e-6` and beyond, and `d = 0` is simply the max-norm
//! of the rectangle. [`soft_clip`] goes one step further and measures each ray by
//! its coordinate on the outer curve's major axis, in which the crossings are
//! a radius divided by the rounding factor; on the axes they are then
//! exactly the radii, so the round formula and the paper's separate
//! rectangle formula (`d = 0`) agree there bit for bit.
//!
//! # Conventions
//!
//! * Points are given in the superellipse's own plane, centred on it (for a
//!   light, the z = 1 plane of light space, looking down +z); every function
//!   projects them into the first quadrant, `(|x|, |y|)`, as appendix A
//!   assumes.
//! * Radii (`width`, `height`, `a`, `b`) are half the full extent, and edge
//!   widths are in the same units as the radii and the points.
//! * The roundness `d` is in `[0, 1]`: 1 an ellipse, 0 a rectangle.
//! * Sides are named from the light's point of view: `left` is +x, `right`
//!   is −x, `top` is +y, `bottom` is −y.
//! * All arithmetic is `f32`; no function panics. NaN coordinates give NaN.
//!
//! # Example
//!
//! ```
//! use glam::Vec2;
//! use superellipse::{EdgeCurve, Edges, Superellipse};
//!
//! // A rounded rectangle 4 wide and 2 high, with half a unit of soft edge
//! // at the sides and a quarter at the top and bottom.
//! let shape = Superellipse::new(2.0, 1.0, Edges::symmetric(0.5, 0.25), 0.3, EdgeCurve::Smoothstep)?;
//!
//! assert_eq!(shape.clip(Vec2::ZERO), 1.0); // full inside the inner curve
//! assert_eq!(shape.clip(Vec2::new(-1.9, 0.5)), 1.0);
//! assert_eq!(shape.clip(Vec2::new(2.25, 0.0)), 0.5); // halfway through the edge
//! assert_eq!(shape.clip(Vec2::new(2.5, 1.25)), 0.0); // outside the outer curve
//!
//! // The beam distribution measures distance toward the outer curve.
//! assert_eq!(shape.radial(Vec2::new(0.0, -0.625)), 0.5);
//!
//! // Appendix A's ray parameter: (3, 4) * q lies on the circle of radius 10.
//! assert_eq!(superellipse::ray_param(3.0, 4.0, 10.0, 10.0, 1.0), 2.0);
//! # Ok::<(), superellipse::Error>(())
//! ```
#![deny(missing_docs)]

mod clip;
mod ray;
mod shape;

pub use clip::soft_clip;
pub use falloff::{EdgeCurve, Error, ErrorKind};
pub use ray::{norm, ray_param};
pub use shape::{Edges, Superellipse, LANES};
