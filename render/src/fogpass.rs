//! Fog (the paper's footnote 2): "the incident light on hypothetical fog
//! particles along each viewing ray, accumulating the total light scattered
//! back to the viewer. The fog has no effect on the light incident on the
//! objects."
//!
//! Each fog-enabled light is integrated on its own along the view ray, only
//! over the span where [`lightrig::Light::ray_span`] says it can be
//! non-zero, through the same light evaluation the surfaces use (so
//! shadows, blockers, cookies, slides and noise all shape the beam). Its
//! fog lands in its own light layer (scaled by `fog_scale`) and in the
//! `fog` layer; DECISIONS.md: a light's layer is its surface light plus its
//! fog, and the beauty is the sum of the light layers.

use crate::error::RenderError;
use glam::Vec3;
use lightrig::{Light, Occluder};
use rig::{Document, FogPhase};

/// The scene's fog and which lights scatter in it.
#[derive(Clone, Debug)]
pub struct SceneFog {
    fog: fog::Fog,
    /// (index into the scene's lights, fog scale) for each light that
    /// scatters.
    lights: Vec<(u32, f32)>,
}

impl SceneFog {
    /// The fog scale of light `light` (an index into the scene's lights),
    /// or `None` when it does not scatter.
    #[must_use]
    pub fn scale_of(&self, light: usize) -> Option<f32> {
        self.lights
            .iter()
            .find(|&&(i, _)| i as usize == light)
            .map(|&(_, s)| s)
    }

    /// One light's fog along the view ray `origin + t·dir` (`ray =
    /// (origin, unit dir)`), t in [0, t_end] (zero for a light that does
    /// not scatter): scattered light along the march, at the jittered
    /// offset `jitter` in [0, 1) of each step. `light` is light `index`.
    pub fn inscatter_one<O: Occluder + ?Sized>(
        &self,
        index: usize,
        light: &Light,
        occ: &O,
        (origin, dir): (Vec3, Vec3),
        t_end: f32,
        jitter: f32,
    ) -> Vec3 {
        if t_end.is_nan() || t_end <= 0.0 {
            return Vec3::ZERO;
        }
        let Some(scale) = self.scale_of(index) else {
            return Vec3::ZERO;
        };
        let Some(span) = light.ray_span(origin, dir, t_end) else {
            return Vec3::ZERO;
        };
        self.fog
            .integrate(origin, dir, t_end, &[span], jitter, |x| {
                light
                    .illuminate_fog(x, occ)
                    .map(|il| (il.color, il.to_light))
            })
            * scale
    }

    /// The document's `[fog]`, if any, with the lights that scatter in it
    /// (`fog = true` and `fog_scale > 0`, enabled). `light_names` are the
    /// scene's compiled lights in order (lights from mesh files scatter
    /// with scale 1).
    ///
    /// # Errors
    /// [`RenderError::Fog`] when a fog parameter is out of range.
    pub fn from_document(
        doc: &Document,
        light_names: &[String],
        file: &str,
    ) -> Result<Option<Self>, RenderError> {
        let Some(desc) = &doc.fog else {
            return Ok(None);
        };
        let err = |e: fog::Error| RenderError::Fog {
            file: file.to_string(),
            what: e.to_string(),
        };
        let phase = match desc.phase {
            FogPhase::Isotropic => fog::Phase::Isotropic,
            FogPhase::HenyeyGreenstein { g } => fog::Phase::henyey_greenstein(g).map_err(err)?,
        };
        let height = desc
            .height_falloff
            .map(|(base, rate)| fog::HeightFalloff::new(base, rate))
            .transpose()
            .map_err(err)?;
        let fog = fog::Fog::new(desc.density, desc.color)
            .map_err(err)?
            .with_phase(phase)
            .map_err(err)?
            .with_sampling(fog::Sampling::StepLength(desc.step_length))
            .map_err(err)?
            .with_extinction(desc.extinction)
            .with_height(height);
        let lights = light_names
            .iter()
            .enumerate()
            .filter_map(
                |(i, name)| match doc.lights.iter().find(|l| &l.name == name) {
                    Some(l) if !(l.enabled && l.fog && l.fog_scale > 0.0) => None,
                    Some(l) => Some((i as u32, l.fog_scale)),
                    None => Some((i as u32, 1.0)),
                },
            )
            .collect();
        Ok(Some(Self { fog, lights }))
    }

    /// The fog itself.
    #[must_use]
    pub fn fog(&self) -> &fog::Fog {
        &self.fog
    }

    /// Transmittance from the eye to distance `t` along the ray (1 without
    /// extinction).
    #[inline]
    #[must_use]
    pub fn transmittance(&self, origin: Vec3, dir: Vec3, t: f32) -> f32 {
        self.fog.transmittance(origin, dir, t)
    }
}
