//! A placeable projection frame and the light textures projected through
//! it: cookies, slides and noise (Barzel 1997, sections 2.3 and 2.4).
//!
//! Almost every feature of the paper's light takes the shaded point, puts
//! it in some frame placed in space, and asks a 2D question there: the
//! light's shape, a blocker card, a cookie or slide, a shadow camera.
//! "Cheating" a projection only means placing its frame somewhere other
//! than the light. [`Frame`] is that frame: an origin and orientation
//! (`world_from_frame` and its inverse), a perspective or parallel
//! projection, a window, and a shear of the centre line (for windows and
//! doorways). The textures of section 2.4 are lookups at a point's (s, t)
//! in such a frame — the light's own, or one of their own: a [`Cookie`]
//! multiplies the light's attenuation by one channel of an image (other
//! light shapes, fake shadows of offscreen objects), a [`Slide`] filters
//! its color by a full-color image, a [`Noise`] modulates intensity or
//! color ("dirty" lights). Each has an intensity, a wrap mode, a scale and
//! offset over (s, t), and the image textures a [`Blur`] that grows with
//! projection distance, for an unfocused projection.
//!
//! Images are linear floats in a mip pyramid ([`MipImage`]), so a lookup
//! costs the same at any blur (the type's documentation says why mipmaps
//! rather than summed-area tables); an [`ImageCache`] reads each PNG, JPEG
//! or EXR file once and shares it between lights, decoding sRGB files to
//! linear unless told otherwise ([`ColorSpace`]). Bad files are errors that
//! name the file, never panics.
//!
//! # Conventions
//! - Frame space looks down **+Z** from the apex; +y is `up` made
//!   orthogonal to the axis; x = y × z, so +x is to the frame's *left*.
//! - Texture coordinates: s runs toward the frame's right (−x), t toward
//!   its top (+y); image row 0 is at the top. A slide so projected appears
//!   unmirrored on a wall to someone standing behind the light.
//! - Perspective windows are measured on the plane z = 1 (half-sizes are
//!   tangents of half-angles); angles are radians in code.
//! - A texture reads its image at `uv = st · scale + offset`; filter widths
//!   are in (s, t) units (fractions of the window), depths along the
//!   frame's +Z axis in frame units. Colors are linear RGB.
//!
//! # Example
//! ```
//! use glam::{Vec2, Vec3};
//! use lightrig_projector::{Blur, Channel, Cookie, Frame, MipImage, Projection};
//! use std::sync::Arc;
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
//!
//! // A constant white cookie changes nothing, however blurred.
//! let white = Arc::new(MipImage::from_pixels(4, 4, &["Y"], vec![1.0; 16]).unwrap());
//! let cookie = Cookie::new(white, Channel::Luminance)
//!     .unwrap()
//!     .with_blur(Blur::new(0.0, 1.0, 0.3, 10.0).unwrap());
//! assert_eq!(cookie.factor(Vec3::new(0.3, 0.0, -0.2), &frame), 1.0);
//!
//! // A black-and-white cookie: the left half of the image (s < 0.5) is dark.
//! let half = Arc::new(MipImage::from_pixels(2, 1, &["Y"], vec![0.0, 1.0]).unwrap());
//! let cookie = Cookie::new(half, Channel::Luminance).unwrap();
//! let dark = frame.unproject(Vec2::new(0.1, 0.5), 5.0);
//! assert_eq!(cookie.factor(dark, &frame), 0.0);
//! ```
#![deny(missing_docs)]

mod error;
mod frame;
mod limits;
mod load;
mod mip;
mod noise_texture;
mod sealed;
mod texture;

pub use error::{TextureError, TextureErrorKind};
pub use frame::{Frame, FrameError, Projected, Projection};
pub use limits::MAX_SAMPLES;
pub use load::{srgb_to_linear, ColorSpace, ImageCache};
pub use mip::{Channel, MipImage, Wrap};
pub use noise_texture::{Noise, NoiseMode, MAX_OCTAVES};
pub use texture::{Blur, ColorFilter, Cookie, ImageUse, Matte, ProjectedImage, Slide, Texture};
