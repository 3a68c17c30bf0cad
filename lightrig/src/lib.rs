//! lightrig: one cinematographic light (Barzel 1997, Fig. 24) and the
//! `.rig` file format. Work in progress.
#![deny(missing_docs)]

pub mod anim;
pub mod light;
pub mod params;
pub mod resources;
pub mod rig;
pub mod select;

pub use light::{shadow_camera, window_frame, Factors, Illumination, Light, LightError, Probe};
pub use params::*;
pub use projector::ImageCache;
pub use resources::{NoOcclusion, Occluder, Resources, ShadowTarget};
