//! Shadow maps for the light model of Barzel's "Lighting Controls for
//! Computer Cinematography" (JGT 1997, section 2.3 and section 3). A shadow
//! map (Williams 1978) stores, for each pixel of a camera placed in space,
//! the depth of the nearest occluder; a point is in shadow when it lies
//! farther than the stored depth. Looked up with percentage-closer
//! filtering (Reeves, Salesin and Cook 1987), which compares first and
//! filters the comparisons, the map yields a *visibility* in `[0, 1]` whose
//! edge can be blurred at will. Together the map and its frame are the
//! paper's "volume of darkness", an entity of its own: "cheating" a shadow's
//! direction is only placing the map's [`Frame`](projector::Frame)
//! somewhere other than the light, sharing a shadow is only several lights
//! looking up the same map, and shadow selection is only which objects the
//! renderer puts into it. [`shadow_factor`] turns visibility into light,
//! with translucent (density below 1) and colored shadows.
//! [`DepthMap::visibility_lanes`] and [`shadow_factor_lanes`] do the same
//! for [`LANES`] points at once in SIMD lanes, bit for bit.
//!
//! The crate knows nothing of scenes or tracers: a renderer builds a
//! [`DepthMap`] by tracing [`DepthMap::pixel_ray`]s however it likes (in
//! parallel, through its own BVH) and handing the depths to
//! [`DepthMap::new`]; [`DepthMap::write_exr`] and [`DepthMap::read_exr`]
//! keep a map, with its frame, in an OpenEXR file, so a map can be made once
//! and reused across frames and lights, as the paper's pipeline did.
//!
//! # Conventions
//! - Frames follow `projector`: frame space looks down **+Z** from the
//!   apex, x = y × z is the frame's left; texture coordinates `s` run toward
//!   the frame's right, `t` toward its top, map row 0 is at the top (`t =
//!   1`).
//! - A depth is the frame-space z of the occluder (frame units along +Z),
//!   not the distance along the ray; `f32::INFINITY` where nothing is hit.
//! - Filter widths are fractions of the map's width; biases are frame
//!   units. Visibility 1 is lit, 0 fully shadowed. Points outside the
//!   window, or behind a perspective apex, are lit.
//!
//! # Example
//! ```
//! use glam::{Vec2, Vec3};
//! use projector::{Frame, Projection};
//! use shadowmap::{shadow_factor, DepthMap, ShadowFilter};
//!
//! // A shadow camera 10 units above the origin, looking straight down.
//! let frame = Frame::look_at(Vec3::new(0.0, 10.0, 0.0), Vec3::ZERO, -Vec3::Z)?
//!     .with_window(Projection::Perspective, Vec2::splat(0.5))?;
//! // The occluder: the plane y = 2, met by every pixel's ray.
//! let map = DepthMap::from_fn(frame, 16, 16, |x, y| {
//!     let (origin, dir) = DepthMap::pixel_ray(&frame, 16, 16, x, y);
//!     let t = (2.0 - origin.y) / dir.y; // ray parameter = depth
//!     t
//! })?;
//! let filter = ShadowFilter { blur: 0.05, samples: 16, bias: 1e-3, ..Default::default() };
//! assert_eq!(map.visibility(Vec3::new(0.5, 3.0, 0.5), &filter), 1.0); // in front: lit
//! assert_eq!(map.visibility(Vec3::new(0.5, 0.0, 0.5), &filter), 0.0); // behind: dark
//! assert_eq!(map.visibility(Vec3::new(9.0, 0.0, 0.0), &filter), 1.0); // outside the window
//!
//! // A translucent blue shadow lets 60% of the blue through, 20% of the rest.
//! let factor = shadow_factor(0.0, 0.8, Vec3::new(0.0, 0.0, 0.5));
//! assert!((factor - Vec3::new(0.2, 0.2, 0.6)).length() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod error;
mod factor;
mod file;
mod lanes;
mod limits;
mod lookup;
mod map;

pub use error::{Error, ErrorKind};
pub use factor::shadow_factor;
pub use file::{ATTR_HALF_SIZE, ATTR_PROJECTION, ATTR_SHEAR, ATTR_WORLD_FROM_FRAME, CHANNEL};
pub use lanes::{shadow_factor_lanes, LANES};
pub use limits::MAX_SIZE;
pub use lookup::{ShadowFilter, MAX_SAMPLES};
pub use map::{depth_from_hit, DepthMap};
