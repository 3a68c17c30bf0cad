//! lightrig: one cinematographic light (Barzel 1997, Fig. 24) and the
//! `.rig` file format. Work in progress.
#![deny(missing_docs)]

pub mod light;
pub mod params;
pub mod rig;
pub mod select;

pub use light::{Factors, Illumination, Light, LightError, Probe};
pub use params::*;
