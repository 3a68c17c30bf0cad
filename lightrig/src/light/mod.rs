//! The light model, one file per box of Fig. 24 of the paper:
//!
//! - [`placement`]: placement and light space ("P1 = transform P to
//!   light's coords"), and the direction of the rays;
//! - [`cut`]: cuton and cutoff ("Clip to near/far planes");
//! - [`shape`]: the superellipse pyramid ("Clip to shape boundary");
//! - [`blockers`]: the cards ("Apply blockers");
//! - [`textures`]: cookies, slides and noise;
//! - [`shadows`]: shadow maps and ray-traced shadows ("Apply shadows");
//! - [`dropoff`]: distance falloff and beam distribution ("Intensity
//!   dropoff");
//! - [`properties`]: intensity, color, ultraviolet ("Final output").
//!
//! [`compile`] turns a description into the list of stages the light uses,
//! in the figure's order; [`evaluate`] runs that list at a point, stopping
//! as soon as nothing arrives; [`lanes`] runs it at 8 points at once,
//! [`probe`] reports each factor, [`span`] bounds where along a ray the
//! light can be non-zero — all from the same list.

mod blockers;
mod compile;
mod cut;
mod dropoff;
mod error;
mod evaluate;
mod lanes;
mod placement;
mod point_lanes;
mod probe;
mod properties;
mod shadows;
mod shape;
mod span;
mod textures;

pub use compile::Light;
pub use error::{LightError, LightErrorKind};
pub use evaluate::Illumination;
pub use lanes::{IlluminationLanes, PointLanes, LANES};
pub use placement::window_frame;
pub use probe::{Factors, Probe};
pub use shadows::shadow_camera;
