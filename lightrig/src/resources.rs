//! What a light may reference beyond its own parameters: blockers,
//! textures (with the images they load), and shadows (depth maps rendered
//! beforehand, or ray-traced through an [`Occluder`]).

use crate::params::{BlockerDesc, FrameDesc, Placement, ShadowDesc, TextureDesc};
use glam::{Vec2, Vec3};
use projector::{Frame, ImageCache};
use shadowmap::DepthMap;
use std::sync::Arc;

/// Everything a light may reference by name, for [`crate::Light::compile_with`].
#[derive(Clone, Copy)]
pub struct Resources<'a> {
    /// `[[blocker]]` tables.
    pub blockers: &'a [BlockerDesc],
    /// `[[texture]]` tables.
    pub textures: &'a [TextureDesc],
    /// `[[shadow]]` tables.
    pub shadows: &'a [ShadowDesc],
    /// The depth map of each shadow, by index into `shadows` (`None`, or
    /// a shorter slice, where a map was not built: a map shadow without
    /// one is an error; ray-traced shadows need none).
    pub maps: &'a [Option<Arc<DepthMap>>],
    /// Where texture images are loaded from, once per file. `None`: a light
    /// that references an image texture is an error.
    pub images: Option<&'a ImageCache>,
    /// The origin of each ray-traced shadow, by index into `shadows`, as
    /// the caller resolved it once for every light that names the shadow
    /// (a shared shadow is one volume of darkness: its camera's origin, or
    /// against its axis when parallel; else the apex, or the ray
    /// direction, of the first light with a shape that names it). `None`,
    /// or a shorter slice: the shadow's camera if it has one, else the
    /// compiling light's own apex or ray direction.
    pub shadow_origins: &'a [Option<ShadowTarget>],
}

impl<'a> Resources<'a> {
    /// Only blockers: no textures, shadows or images.
    #[must_use]
    pub fn blockers(blockers: &'a [BlockerDesc]) -> Self {
        Self {
            blockers,
            textures: &[],
            shadows: &[],
            maps: &[],
            images: None,
            shadow_origins: &[],
        }
    }
}

/// Where a ray-traced shadow looks for its occluders from a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShadowTarget {
    /// Toward this world point (the shadow camera's origin, or the light's
    /// apex): occluders on the segment count.
    Point(Vec3),
    /// Against this unit world direction (the direction light travels):
    /// occluders anywhere back along it count.
    Direction(Vec3),
}

/// Answers ray-traced shadow queries for a light's shadow stages: the
/// renderer implements it with occlusion rays through its BVH.
pub trait Occluder {
    /// The fraction in [0, 1] of the light that reaches world point `p`
    /// unblocked by the objects that cast into shadow number `shadow`
    /// (an index into [`Resources::shadows`]), looking toward `target`.
    fn visibility(&self, shadow: usize, p: Vec3, target: ShadowTarget) -> f32;
}

/// An [`Occluder`] with no occluders: every ray-traced shadow is lit.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoOcclusion;

impl Occluder for NoOcclusion {
    #[inline]
    fn visibility(&self, _shadow: usize, _p: Vec3, _target: ShadowTarget) -> f32 {
        1.0
    }
}

/// Builds the frame a [`FrameDesc`] describes; a `None` half-size takes
/// `fallback`'s window (the light's).
pub(crate) fn frame_of(desc: &FrameDesc, fallback: &Frame) -> Result<Frame, String> {
    let frame = match desc.placement {
        Placement::LookAt { from, to, up } => Frame::look_at(from, to, up),
        Placement::Matrix(m) => Frame::from_matrix(m),
    }
    .map_err(|e| e.to_string())?;
    let half = desc.half_size.unwrap_or_else(|| fallback.half_size());
    Ok(frame
        .with_window(desc.projection, half.max(Vec2::splat(1e-6)))
        .map_err(|e| e.to_string())?
        .with_shear(desc.shear))
}
