//! [`Light::compile`]: a light description made into the list of stages
//! the light actually uses, in the order of Fig. 24 ([`stages`]), so that
//! a feature that is off costs nothing (the paper's section 3: specialized
//! shaders).

use super::blockers::Blocker;
use super::cut::cut_on_off;
use super::dropoff::{Beam, Falloff};
use super::error::{LightError, LightErrorKind};
use super::placement::{window_frame, Source};
use super::properties::{self, Emission};
use super::shadows::{shadow_stage, Shadow};
use super::shape::Shape;
use super::textures::{texture, Texture};
use crate::params::{BlockerDesc, LightDesc};
use crate::resources::Resources;
use falloff::CutOnOff;
use projector::{Cookie, Frame, Noise, Slide};

/// One compiled stage of Fig. 24: a factor that multiplies the attenuation
/// or filters the color.
#[derive(Clone, Debug)]
#[repr(u8)]
pub(super) enum Stage {
    /// Cuton and cutoff along light-space z.
    Cut(CutOnOff),
    /// The superellipse pyramid.
    Shape(Shape),
    /// A blocker card.
    Blocker(Box<Blocker>),
    /// A cookie: multiplies the attenuation.
    Cookie(Box<Cookie>),
    /// A slide: filters the color.
    Slide(Box<Slide>),
    /// Noise, mixed in by its `intensity` in [0, 1].
    Noise(Box<Noise>, f32),
    /// A volume of darkness: a shadow map or ray-traced.
    Shadow(Shadow),
    /// Distance falloff.
    Falloff(Falloff),
    /// Beam distribution.
    Beam(Box<Beam>),
}

/// A light compiled into the stages it uses, ready to evaluate.
///
/// Build one with [`Light::compile`]; evaluate with [`Light::illuminate`]
/// (the renderer's hot path), [`Light::illuminate_lanes`] (8 points at
/// once) or [`Light::probe`] (every factor, for the light meter).
#[derive(Clone, Debug)]
pub struct Light {
    /// The light's name.
    pub name: String,
    /// Whether the light is on (`enabled` in the file); a disabled light
    /// delivers nothing.
    pub enabled: bool,
    /// Ambient effect scale, >= 0 (section 2.7).
    pub ambient: f32,
    /// Diffuse effect scale, >= 0.
    pub diffuse: f32,
    /// Specular effect scale, >= 0.
    pub specular: f32,
    /// Integer light id (section 2.7).
    pub id: i64,
    /// Light space: the light's placement and window.
    pub(super) frame: Frame,
    /// Where the light's rays come from.
    pub(super) rays: Source,
    pub(super) parallel: bool,
    pub(super) emission: Emission,
    /// Fig. 24's factors that the light uses, in its order.
    pub(super) stages: Vec<Stage>,
}

impl Light {
    /// Compiles a light from its description and the document's blockers
    /// (no textures or shadows: see [`Light::compile_with`]).
    ///
    /// # Errors
    /// As [`Light::compile_with`].
    pub fn compile(desc: &LightDesc, blockers: &[BlockerDesc]) -> Result<Self, LightError> {
        Self::compile_with(desc, &Resources::blockers(blockers))
    }

    /// Compiles a light with everything it may reference: blockers,
    /// textures (their images loaded through the resources' cache) and
    /// shadows (maps built beforehand, or ray-traced).
    ///
    /// # Errors
    /// [`LightError`] when the placement is degenerate, a referenced
    /// blocker, texture or shadow is missing or malformed, an image cannot
    /// be loaded (the message names the file), a map shadow has no map, a
    /// parameter is out of range, or the `intensity_at` point receives no
    /// light.
    pub fn compile_with(desc: &LightDesc, res: &Resources<'_>) -> Result<Self, LightError> {
        let name = &desc.name;
        let invalid = |what: String| LightError::invalid(name, what);
        let p = &desc.params;
        let frame = window_frame(desc)?;
        let (rays, parallel) = Source::of_rays(p.rays, &frame).map_err(invalid)?;
        properties::check(name, p)?;
        let mut light = Self {
            name: name.clone(),
            enabled: desc.enabled,
            ambient: p.ambient,
            diffuse: p.diffuse,
            specular: p.specular,
            id: p.id,
            frame,
            rays,
            parallel,
            emission: Emission::new(p),
            stages: stages(desc, res, &frame, rays, parallel)?,
        };

        // "The nominal intensity is specified at its origin or at a target
        // point within the shape": scale so the target gets exactly K.
        if let Some(target) = p.intensity_at {
            let f = light.probe(target).factors;
            let atten = f.cuton * f.cutoff * f.shape * f.falloff * f.beam;
            if !(atten > 0.0 && atten.is_finite()) {
                return Err(invalid(format!(
                    "`intensity_at` = [{}, {}, {}] receives no light from it",
                    target.x, target.y, target.z
                )));
            }
            light.emission = light.emission.divided(atten);
        }
        Ok(light)
    }

    /// The light's placement: light space is this frame's space.
    #[must_use]
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// Whether the rays are parallel (along the axis or a cheated
    /// direction) rather than radial from the apex.
    #[must_use]
    pub fn is_parallel(&self) -> bool {
        self.parallel
    }

    /// The number of compiled stages (features in use).
    #[must_use]
    pub fn stage_count(&self) -> usize {
        self.stages.len()
    }
}

/// The stages light `desc` uses, in the order of Fig. 24 — the one place
/// that order is written; every evaluation ([`Light::illuminate`], the
/// lanes, [`Light::probe`], [`Light::ray_span`]) reads this list. `frame`
/// is the light's window frame, `rays` and `parallel` its rays.
fn stages(
    desc: &LightDesc,
    res: &Resources<'_>,
    frame: &Frame,
    rays: Source,
    parallel: bool,
) -> Result<Vec<Stage>, LightError> {
    let name = &desc.name;
    let invalid = |what: String| LightError::invalid(name, what);
    let p = &desc.params;
    let shape = p
        .shape
        .as_ref()
        .map(Shape::new)
        .transpose()
        .map_err(invalid)?;
    let mut stages = Vec::new();

    // Clip to near/far planes (cuton/cutoff).
    stages.extend(cut_on_off(&p.cut).map_err(invalid)?.map(Stage::Cut));
    // Clip to shape boundary.
    stages.extend(shape.clone().map(Stage::Shape));
    // Apply blockers, in the light's order.
    for b in &desc.blockers {
        let Some(bd) = res.blockers.iter().find(|x| &x.name == b) else {
            let blocker = b.clone();
            return Err(LightError::new(
                name,
                LightErrorKind::UnknownBlocker { blocker },
            ));
        };
        let blocker =
            Blocker::new(&bd.params, rays).map_err(|e| invalid(format!("blocker `{b}`: {e}")))?;
        stages.push(Stage::Blocker(Box::new(blocker)));
    }
    // Apply cookies, then slide filters, then noise, each kind in the
    // light's order.
    let (mut cookies, mut slides, mut noises) = (Vec::new(), Vec::new(), Vec::new());
    for t in &desc.textures {
        let Some(td) = res.textures.iter().find(|x| &x.name == t) else {
            return Err(invalid(format!("no texture named `{t}`")));
        };
        match texture(td, frame, res).map_err(|e| invalid(format!("texture `{t}`: {e}")))? {
            Texture::Cookie(c) => cookies.push(Stage::Cookie(c)),
            Texture::Slide(s) => slides.push(Stage::Slide(s)),
            Texture::Noise(n, k) => noises.push(Stage::Noise(n, k)),
        }
    }
    stages.extend(cookies);
    stages.extend(slides);
    stages.extend(noises);
    // Apply shadows: each referenced volume of darkness.
    for sname in &desc.shadows {
        let Some(index) = res.shadows.iter().position(|x| &x.name == sname) else {
            return Err(invalid(format!("no shadow named `{sname}`")));
        };
        let sd = &res.shadows[index];
        let shadow = shadow_stage(sd, index, frame, rays, res)
            .map_err(|e| invalid(format!("shadow `{sname}`: {e}")))?;
        stages.push(Stage::Shadow(shadow));
    }
    // Intensity dropoff: distance falloff, then beam distribution.
    stages.extend(
        Falloff::new(p, parallel)
            .map_err(invalid)?
            .map(Stage::Falloff),
    );
    stages.extend(Beam::new(p, shape.as_ref(), parallel).map(|b| Stage::Beam(Box::new(b))));
    Ok(stages)
}
