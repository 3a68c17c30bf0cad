//! A placeable projection frame for light textures, shadows and blockers
//! (Barzel 1997, sections 2.3 and 2.4).
//!
//! Almost every feature of the paper's light takes the shaded point, puts
//! it in some frame placed in space, and asks a 2D question there: the
//! light's shape, a blocker card, a cookie or slide, a shadow camera.
//! "Cheating" a projection only means placing its frame somewhere other
//! than the light. [`Frame`] is that frame: an origin and orientation
//! (`world_from_frame` and its inverse), a perspective or parallel
//! projection, a window, and a shear of the centre line (for windows and
//! doorways).
//!
//! # Conventions
//! - Frame space looks down **+Z** from the apex; +y is `up` made
//!   orthogonal to the axis; x = y × z, so +x is to the frame's *left*.
//! - Texture coordinates: s runs toward the frame's right (−x), t toward
//!   its top (+y); image row 0 is at the top. A slide so projected appears
//!   unmirrored on a wall to someone standing behind the light.
//! - Perspective windows are measured on the plane z = 1 (half-sizes are
//!   tangents of half-angles); angles are radians in code.
//!
//! # Example
//! ```
//! use glam::{Vec2, Vec3};
//! use projector::{Frame, Projection};
//!
//! // A projector 5 units above the floor, looking straight down, +y toward −Z.
//! let frame = Frame::look_at(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO, -Vec3::Z)
//!     .unwrap()
//!     .with_window(Projection::Perspective, Vec2::splat(0.5))
//!     .unwrap();
//! let hit = frame.project(Vec3::ZERO).unwrap();
//! assert!((hit.st - Vec2::splat(0.5)).length() < 1e-6); // the centre of the image
//! assert!((hit.depth - 5.0).abs() < 1e-6);
//! let corner = frame.unproject(Vec2::new(1.0, 1.0), 5.0);
//! assert!((frame.project(corner).unwrap().st - Vec2::ONE).length() < 1e-5);
//! ```
#![deny(missing_docs)]

mod frame;

pub use frame::{Frame, FrameError, Projected, Projection};
