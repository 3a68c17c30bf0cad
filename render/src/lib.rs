//! `render` turns a validated `.rig` [`Document`](rig::Document) into
//! images: it tessellates the built-in primitives, loads OBJ and glTF meshes,
//! builds one obvhs BVH over every triangle (the [`Geometry`], built first:
//! the shadow pass borrows it, the [`Scene`] owns it), renders parallel
//! 32 × 32 tiles in four passes — visibility (each camera sample's
//! surface), shading points ([`ShadingPoints`]: every hit sample, or one
//! per surface per pixel), lights (each light over the points it lights,
//! in SIMD lanes, then RenderMan's `plastic`; Barzel 1997, section 2.1 for
//! the selection, 2.7 for the effect scales and the ultraviolet channel)
//! and resolve (the samples through the pixel filter) — and
//! writes a multi-layer OpenEXR (the beauty plus one layer per light, so a
//! compositor can rebalance the lights) and an sRGB PNG. Before the tiles,
//! the [`shadow`] pass renders every referenced depth map from its own
//! camera; during them, [`fogpass`] adds each fog-enabled light's scattering
//! along the camera ray to that light's layer.
//!
//! The key design decision is that **every term of the shading belongs to
//! exactly one light**: a light's ambient, diffuse and specular share and the
//! fluorescence its ultraviolet causes all go to that light's layer, so the
//! beauty is the sum of the light layers (plus the background), and
//! excluding a light from an object leaves that object exactly as if the
//! light did not exist (fog aside: a light's fog lies along the ray, in front
//! of every object). The second is **determinism**: a pixel's samples are
//! drawn from a pattern seeded by its coordinates, so the image is the same
//! at any thread count and a crop renders the same pixels as the full frame.
//!
//! # Conventions
//! - World: right-handed, Y up, world units; camera `fov` vertical.
//! - Image: pixel (x, y) covers `[x, x+1) × [y, y+1)`, row 0 at the top.
//! - Radiometry: RenderMan's. A white `Kd = 1` surface facing a light that
//!   delivers 1 (intensity 1 at the canonical distance) shades to 1.0; no
//!   1/π. See [`shade`] for the exact formula.
//! - Colors are linear RGB; the PNG is sRGB-encoded, the EXR stays linear.
//! - AOVs (see [`Frame`]): `Z` is the distance along the camera ray
//!   (infinite on a miss), `N` the world-space normal face-forwarded to the
//!   camera, `id` the object's index in the document (−1 on a miss),
//!   `ultraviolet` the incident ultraviolet.
//! - Shadows and fog belong to the light like everything else: a light's
//!   layer is its surface light, shadowed, plus its fog; the EXR's `fog.*`
//!   layer is the fog alone, for compositing, and is not added again.
//!
//! # Example
//! ```
//! use glam::Vec3;
//! use lightrig::*;
//! use rig::*;
//!
//! let light = LightDesc {
//!     name: "key".into(),
//!     enabled: true,
//!     params: LightParams {
//!         placement: Placement::LookAt { from: Vec3::new(0.0, 3.0, 0.0), to: Vec3::ZERO, up: Vec3::Z },
//!         shape: None,
//!         ..LightParams::default()
//!     },
//!     blockers: vec![],
//!     include: vec!["*".into()],
//!     exclude: vec![],
//!     ..LightDesc::default()
//! };
//! let floor = ObjectDesc {
//!     name: "floor".into(),
//!     geometry: Geometry::Primitive(Primitive::Plane { size: 10.0 }),
//!     transform: ObjectTransform::default(),
//!     material: None,
//!     casts_shadows: true,
//!     ignore_lights: vec![],
//! };
//! let doc = Document {
//!     render: RenderSettings { width: 8, height: 8, spp: 1, ..RenderSettings::default() },
//!     camera: CameraDesc { from: Vec3::new(0.0, 2.0, 2.0), to: Vec3::ZERO, ..CameraDesc::default() },
//!     lights: vec![light],
//!     objects: vec![floor],
//!     ..Document::default()
//! };
//! let scene = lightrig_render::Scene::from_document(&doc)?;
//! let frame = lightrig_render::render(&scene, &lightrig_render::RenderOptions::default())?;
//! // The floor fills the view; the key lights it (default material: 0.8 grey).
//! let centre = frame.beauty[4 * 8 + 4];
//! assert_eq!(centre[3], 1.0);
//! assert!(centre[0] > 0.5 && centre[0] <= 0.8);
//! assert_eq!(frame.lights[0].name, "key");
//! # Ok::<(), lightrig_render::RenderError>(())
//! ```
#![deny(missing_docs)]

pub mod camera;
mod error;
pub mod fogpass;
pub mod geometry;
pub mod mesh;
pub mod output;
pub mod packet;
pub mod points;
pub mod primitive;
mod raster;
pub mod relight;
mod render;
pub mod sample;
pub mod scene;
pub mod shade;
pub mod shadow;
pub mod visible;
mod window;

pub use camera::Camera;
pub use error::{ErrorKind, RenderError, MAX_PIXELS, MAX_SIDE, MAX_SPP};
pub use geometry::Geometry;
pub use output::{write_exr, write_exr_with, write_png, ExrCompression, ExrOptions};
pub use packet::{PacketRay, PACKET_SIZE};
pub use points::ShadingPoints;
pub use relight::{Change, RelightOptions, Relighter, Update};
pub use render::{render, Frame, LightLayer, RenderOptions, RenderStats, MAX_THREADS};
pub use rig::Shading;
pub use scene::{Scene, SceneStats};
pub use visible::Visibility;
pub use window::{Window, TILE};
