//! lightrig: one cinematographic light of Barzel's "Lighting Controls for
//! Computer Cinematography" (JGT 1997), the light model Pixar lit *Toy
//! Story* with, alone, for any renderer. A light answers one question, as a
//! RenderMan light shader does (section 3): given a point anywhere in
//! space, what color arrives there and from which direction. The answer is
//! Fig. 24 of the paper: the point is taken into the light's own frame
//! (apex at the origin, looking down +Z) and each feature the light uses
//! multiplies in its factor — cuton and cutoff, the soft superellipse
//! shape, blockers, cookies, slides, noise, shadows, distance falloff and
//! beam distribution — before intensity and color. The crate knows nothing
//! of files: a renderer fills in a [`LightDesc`] from its own scene (the
//! `.rig` format is the document crate, `lightrig-rig`), and brings its own
//! occlusion rays ([`Occluder`]) and images ([`ImageCache`]).
//!
//! The key design decision is the paper's own (section 3, specialized
//! shaders): a light is *compiled* once ([`Light::compile`],
//! [`Light::compile_with`]) into the list of stages it actually uses, in
//! the order of Fig. 24, so that a feature that is off costs nothing, and
//! everything that evaluates the light reads that one list:
//! [`Light::illuminate`] multiplies in each stage's factor and stops as
//! soon as nothing gets through; [`Light::illuminate_lanes`] runs the same
//! stages at 8 points at once ([`PointLanes`] in, [`IlluminationLanes`]
//! out), in SIMD lanes where a stage has a lane form, with the same values
//! bit for bit; [`Light::probe`] reports every factor on its own (a light
//! meter for the artist, `lightrig probe`); [`Light::ray_span`] bounds
//! where along a ray the light can be non-zero (where fog integrates). The
//! source follows the figure: a file per box (placement and light space,
//! cuton/cutoff, shape, blockers, textures, shadows, falloff and beam, the
//! light's properties), the stage list built in `light/compile.rs`, its
//! evaluation in `light/evaluate.rs`.
//!
//! The features come from the workspace's math crates: the soft
//! superellipse of appendix A (`superellipse`), the edge curves, cuton and
//! cutoff, beam and the distance falloff of appendix B (`falloff`), the
//! placeable projection [`projector::Frame`] shared by blockers, textures
//! and shadow cameras, and depth-map lookups (`shadowmap`).
//!
//! # Conventions
//! - World space is right-handed, Y up. Light space: apex at the origin,
//!   looking down +Z; +y is `up` made orthogonal to the axis and x = y × z,
//!   so +x is the light's *left*. Per-side edges are named from the light's
//!   point of view (`left` is +x).
//! - `width`/`height` are half-extents on the plane z = 1 (tangents of the
//!   half-angles); distances are world (light-space) units; angles are
//!   radians in code and degrees in `.rig` files.
//! - Colors are linear RGB, plus a fourth "ultraviolet" channel.
//! - `docs/light-model.md` states each stage exactly.
//!
//! # Example
//! ```
//! use glam::Vec3;
//! use lightrig::{Light, LightDesc, LightParams, Placement, ShapeParams, SideEdges};
//!
//! // A round spot 4 units above the floor, looking straight down: full
//! // intensity inside tan(θ) = 0.5, fading to zero at 0.6.
//! let desc = LightDesc {
//!     name: "key".into(),
//!     params: LightParams {
//!         placement: Placement::LookAt { from: Vec3::new(0.0, 4.0, 0.0), to: Vec3::ZERO, up: Vec3::Z },
//!         shape: Some(ShapeParams {
//!             width: 0.5,
//!             height: 0.5,
//!             edges: SideEdges::symmetric(0.1, 0.1),
//!             ..ShapeParams::default()
//!         }),
//!         ..LightParams::default()
//!     },
//!     ..LightDesc::default()
//! };
//! let light = Light::compile(&desc, &[]).unwrap();
//!
//! // Under the light: all of it, arriving from straight above.
//! let centre = light.illuminate(Vec3::ZERO).unwrap();
//! assert_eq!(centre.color, Vec3::ONE);
//! assert!((centre.to_light - Vec3::Y).length() < 1e-6);
//! // Halfway through the soft edge (window 0.55 = 2.2 / 4): smoothstep's 0.5.
//! let edge = light.probe(Vec3::new(2.2, 0.0, 0.0));
//! assert!((edge.factors.shape - 0.5).abs() < 1e-4);
//! // Outside the outer pyramid: nothing.
//! assert!(light.illuminate(Vec3::new(3.0, 0.0, 0.0)).is_none());
//! ```
#![deny(missing_docs)]

mod light;
mod params;
mod resources;

pub use light::{
    shadow_camera, window_frame, Factors, Illumination, IlluminationLanes, Light, LightError,
    LightErrorKind, PointLanes, Probe, LANES,
};
pub use params::*;
pub use projector::ImageCache;
pub use resources::{NoOcclusion, Occluder, Resources, ShadowTarget};
