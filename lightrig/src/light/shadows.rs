//! Shadows (Fig. 24: "Apply shadows"; section 2.3): each volume of darkness
//! a light references, looked up in a depth map rendered beforehand or
//! answered by ray tracing through the caller's [`Occluder`]; translucent
//! (density below 1) and colored.

use super::placement::Source;
use crate::params::{ShadowDesc, ShadowMethod};
use crate::resources::{frame_of, Occluder, Resources, ShadowTarget};
use glam::Vec3;
use projector::{Frame, Projection};
use shadowmap::{DepthMap, ShadowFilter, LANES};
use std::sync::Arc;

/// One compiled shadow.
#[derive(Clone, Debug)]
pub(super) enum Shadow {
    /// A shadow-map lookup.
    Map(Box<MapShadow>),
    /// A ray-traced shadow, answered by the caller's [`Occluder`].
    Ray(RayShadow),
}

impl Shadow {
    /// The shadow's RGB factor at world point `p`; for fog (`FOG`), a map
    /// is read with one bilinear tap instead of its filter.
    #[inline]
    pub(super) fn factor<const FOG: bool, O: Occluder + ?Sized>(&self, p: Vec3, occ: &O) -> Vec3 {
        match self {
            Shadow::Map(m) if FOG => m.fog_factor(p),
            Shadow::Map(m) => m.factor(p),
            Shadow::Ray(r) => r.factor(p, occ),
        }
    }
}

/// A compiled shadow-map stage.
#[derive(Clone, Debug)]
pub(super) struct MapShadow {
    map: Arc<DepthMap>,
    /// The shadow's filter, validated (so its own clamp).
    filter: ShadowFilter,
    /// The one-tap filter of fog lookups, with the same biases.
    fog_filter: ShadowFilter,
    density: f32,
    color: Vec3,
}

impl MapShadow {
    /// Its filter for fog: one bilinear tap, same biases.
    fn fog_filter(filter: &ShadowFilter) -> ShadowFilter {
        ShadowFilter {
            blur: 0.0,
            samples: 1,
            ..*filter
        }
        .clamped()
    }

    /// The shadow's RGB factor at world point `p`.
    #[inline]
    fn factor(&self, p: Vec3) -> Vec3 {
        let v = self.map.visibility_clamped(p, &self.filter);
        shadowmap::shadow_factor(v, self.density, self.color)
    }

    /// [`MapShadow::factor`] at the world points `(x[i], y[i], z[i])`, per
    /// channel then lane, for the lanes whose bit is set in `live` (the
    /// others are unspecified): the same bits per lane
    /// ([`DepthMap::visibility_lanes`], [`shadowmap::shadow_factor_lanes`]).
    /// Out of line, so that the lanes' stage loop carries none of its code
    /// (which would cost the lights without a map).
    #[inline(never)]
    pub(super) fn factor_lanes(
        &self,
        x: &[f32; LANES],
        y: &[f32; LANES],
        z: &[f32; LANES],
        live: u32,
    ) -> [[f32; LANES]; 3] {
        let v = self.map.visibility_lanes(x, y, z, live, &self.filter);
        shadowmap::shadow_factor_lanes(&v, self.density, self.color)
    }

    /// One bilinear tap, same biases (for fog).
    #[inline]
    fn fog_factor(&self, p: Vec3) -> Vec3 {
        let v = self.map.visibility_clamped(p, &self.fog_filter);
        shadowmap::shadow_factor(v, self.density, self.color)
    }
}

/// A compiled ray-traced shadow stage.
#[derive(Clone, Copy, Debug)]
pub(super) struct RayShadow {
    index: usize,
    target: Source,
    density: f32,
    color: Vec3,
}

impl RayShadow {
    #[inline]
    fn factor<O: Occluder + ?Sized>(&self, p: Vec3, occ: &O) -> Vec3 {
        let target = match self.target {
            Source::Point(o) => ShadowTarget::Point(o),
            Source::Direction(d) => ShadowTarget::Direction(d),
        };
        let v = occ.visibility(self.index, p, target).clamp(0.0, 1.0);
        shadowmap::shadow_factor(v, self.density, self.color)
    }
}

/// The camera of a shadow: its own frame when it has one (a cheated
/// shadow), else `light_window` — the [`window_frame`](crate::window_frame)
/// of the first light that references it. A map seen from a shapeless
/// light needs a camera of its own (a single map cannot see all of space).
///
/// # Errors
/// A message when the camera is degenerate or missing.
pub fn shadow_camera(shadow: &ShadowDesc, light_window: &Frame) -> Result<Frame, String> {
    match &shadow.camera {
        Some(c) => frame_of(c, light_window),
        None => Ok(*light_window),
    }
}

/// The shadow `sd` (number `index` of the document's shadows) of a light
/// with window frame `light` and rays `rays`.
pub(super) fn shadow_stage(
    sd: &ShadowDesc,
    index: usize,
    light: &Frame,
    rays: Source,
    res: &Resources<'_>,
) -> Result<Shadow, String> {
    match &sd.method {
        ShadowMethod::Map {
            blur,
            samples,
            bias,
            slope_bias,
            ..
        } => {
            let map = res
                .maps
                .get(index)
                .and_then(Option::as_ref)
                .ok_or_else(|| "its depth map has not been built".to_string())?;
            let filter = ShadowFilter {
                blur: *blur,
                samples: *samples,
                bias: *bias,
                slope_bias: *slope_bias,
            };
            filter.validate().map_err(|e| e.to_string())?;
            // A valid filter is its own clamp; clamped anyway, so that the
            // lookups' `visibility_clamped` is `visibility` for certain.
            let filter = filter.clamped();
            Ok(Shadow::Map(Box::new(MapShadow {
                map: Arc::clone(map),
                fog_filter: MapShadow::fog_filter(&filter),
                filter,
                density: sd.density,
                color: sd.color,
            })))
        }
        ShadowMethod::Raytraced { .. } => {
            // One volume of darkness: a shadow shared by several lights is
            // traced toward the origin the renderer gave it (its owner's),
            // else toward its own camera, else toward this light.
            let target = match (res.shadow_origins.get(index).copied().flatten(), &sd.camera) {
                (Some(ShadowTarget::Point(o)), _) => Source::Point(o),
                (Some(ShadowTarget::Direction(d)), _) => Source::Direction(d),
                (None, None) => rays,
                (None, Some(c)) => {
                    let f = frame_of(c, light)?;
                    match f.projection() {
                        Projection::Perspective => Source::Point(f.origin()),
                        Projection::Parallel => Source::Direction(f.axis()),
                    }
                }
            };
            Ok(Shadow::Ray(RayShadow {
                index,
                target,
                density: sd.density,
                color: sd.color,
            }))
        }
    }
}
