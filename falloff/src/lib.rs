//! The dropoff functions of Barzel's light model ("Lighting Controls for
//! Computer Cinematography", JGT 1997): scalar factors in [0, 1] (or
//! intensities) that a light multiplies together, each a small pure
//! function of one light-space quantity. [`EdgeCurve`] is the family of soft
//! steps that carries every soft edge of the model (appendix A's
//! `smoothstep`, plus linear and smootherstep); [`CutOnOff`] is the near and
//! far truncation of section 2.2 (Figs. 9, 10, and the first lines of
//! Fig. 24); [`beam`] is the beam distribution of section 2.5, a cosine
//! power normalized to reach 0 at the beam's edge; and [`DistanceFalloff`]
//! is section 2.5's inverse-power distance falloff with appendix B's smooth
//! clamp to a maximum intensity.
//!
//! The key design decision is that every function is total: parameters are
//! checked once, by the constructors, which return [`Error`]; nothing in
//! the crate panics; evaluation never returns NaN or infinity for non-NaN
//! input (except where a documented slope is truly infinite); and each
//! degenerate parameter (an edge of width 0, no cuton, `M <= K`, `α = 0`,
//! `n = 0`) is the limit of the general formula, so nothing jumps when a
//! lighting artist drags a value to its end. Evaluation is in `f32` for
//! speed, with `f64` inside where the formulas lose precision.
//!
//! # Conventions
//!
//! - Angles are radians.
//! - Distances are light-space units: the light's apex is at the origin and
//!   it looks down +Z; cuton and cutoff are measured along +Z, the distance
//!   falloff from the apex (or along the axis, for parallel rays).
//! - Every factor is dimensionless and in [0, 1], except
//!   [`DistanceFalloff::intensity`] (units of the intensity K) and
//!   [`DistanceFalloff::factor`] (`I(d)/K`, up to `M/K`).
//!
//! # Example
//!
//! A light with a soft cuton, a hard cutoff, a beam exponent and inverse
//! square falloff, evaluated at one point the way Fig. 24 does:
//!
//! ```
//! use falloff::{beam, CutOnOff, DistanceFalloff, EdgeCurve};
//!
//! # fn main() -> Result<(), falloff::Error> {
//! // Light from z = 1 (soft over 0.5 before it) to z = 10 (hard).
//! let cut = CutOnOff::new(1.0, 0.5, 10.0, 0.0, EdgeCurve::Smoothstep)?;
//! // Intensity K = 1 at L = 2, inverse square, clamped smoothly to M = 3.
//! let distance = DistanceFalloff::new(1.0, 3.0, 2.0, 2.0)?;
//!
//! let (z, d, theta, theta_edge) = (4.0, 4.0, 0.1_f32, 0.4_f32);
//! let atten = cut.eval(z) * beam(theta, theta_edge, 2.0) * distance.factor(d);
//!
//! // Fully inside the cuts; (L/d)^2 = 1/4; cos(π/8)^2 ≈ 0.854.
//! let want = 0.25 * (std::f32::consts::PI / 8.0).cos().powi(2);
//! assert!((atten - want).abs() < 1e-6);
//! // The clamp: M at the light, K at L, nothing beyond the cutoff.
//! assert_eq!(distance.intensity(0.0), 3.0);
//! assert_eq!(distance.intensity(2.0), 1.0);
//! assert_eq!(cut.eval(10.0), 0.0);
//! # Ok(())
//! # }
//! ```
#![deny(missing_docs)]

mod beam;
mod cut;
mod distance;
mod edge;
mod error;

pub use beam::{beam, beam_ratio, shapeless_beam};
pub use cut::CutOnOff;
pub use distance::DistanceFalloff;
pub use edge::{linearstep, smootherstep, smoothstep, EdgeCurve};
pub use error::{Error, ErrorKind};
