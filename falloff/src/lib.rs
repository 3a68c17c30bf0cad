//! Falloff: edge curves, cuton/cutoff, beam distribution and distance
//! falloff (Barzel 1997, section 2.5 and appendix B). Work in progress.
#![deny(missing_docs)]

mod edge;

pub use edge::{linearstep, smootherstep, smoothstep, EdgeCurve};
