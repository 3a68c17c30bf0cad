//! [`Light::probe`]: every factor of Fig. 24 at one point, each on its own,
//! read from the compiled stages: a light meter for the lighting artist
//! (`lightrig probe`).

use super::compile::{Light, Stage};
use super::evaluate::At;
use crate::resources::{NoOcclusion, Occluder};
use glam::Vec3;

/// Every factor of Fig. 24 at one point, each computed on its own (no early
/// exit), for `lightrig probe`. A factor whose stage the light does not use
/// is exactly 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Factors {
    /// Cuton factor in [0, 1].
    pub cuton: f32,
    /// Cutoff factor in [0, 1].
    pub cutoff: f32,
    /// Shape (superellipse clip) factor in [0, 1].
    pub shape: f32,
    /// Product of all blockers' RGB factors, each channel in [0, 1]
    /// (when blocker colors are <= 1).
    pub blockers: Vec3,
    /// Product of all cookies' factors, in [0, 1].
    pub cookies: f32,
    /// Product of all slides' RGB filters.
    pub slides: Vec3,
    /// Product of all noise factors (RGB; equal channels in intensity
    /// mode), >= 0.
    pub noise: Vec3,
    /// Product of all shadows' RGB factors (translucent and colored
    /// shadows), each channel in [0, 1] for colors <= 1.
    pub shadow: Vec3,
    /// Distance falloff relative to the nominal intensity, I(d)/K, in
    /// [0, max(M/K, 1)].
    pub falloff: f32,
    /// Beam distribution in [0, 1].
    pub beam: f32,
}

/// The probe's answer for one light at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probe {
    /// What arrives: equal to [`Light::illuminate`]'s color (zero when
    /// nothing arrives).
    pub color: Vec3,
    /// Ultraviolet arriving.
    pub ultraviolet: f32,
    /// Unit direction toward the light (zero at the apex itself).
    pub to_light: Vec3,
    /// World distance to the apex (infinite for parallel rays).
    pub distance: f32,
    /// The point in light space (apex at the origin, looking down +Z).
    pub light_space: Vec3,
    /// Each factor.
    pub factors: Factors,
}

impl Light {
    /// Every factor at world point `p`, each computed on its own, and what
    /// arrives (the same color as [`Light::illuminate`]).
    #[must_use]
    pub fn probe(&self, p: Vec3) -> Probe {
        self.probe_with(p, &NoOcclusion)
    }

    /// [`Light::probe`], with ray-traced shadows answered by `occ`.
    #[must_use]
    pub fn probe_with<O: Occluder + ?Sized>(&self, p: Vec3, occ: &O) -> Probe {
        let l = self.frame.to_local(p);
        let at = At { world: p, light: l };
        let mut f = Factors {
            cuton: 1.0,
            cutoff: 1.0,
            shape: 1.0,
            blockers: Vec3::ONE,
            cookies: 1.0,
            slides: Vec3::ONE,
            noise: Vec3::ONE,
            shadow: Vec3::ONE,
            falloff: 1.0,
            beam: 1.0,
        };
        for stage in &self.stages {
            let x = stage.factor::<false, O>(&at, &self.frame, occ);
            match stage {
                // Cuton and cutoff apart (`x` is their product).
                Stage::Cut(c) => (f.cuton, f.cutoff) = (c.cuton_factor(l.z), c.cutoff_factor(l.z)),
                Stage::Shape(_) => f.shape = x.atten(),
                Stage::Blocker(_) => f.blockers *= x.color(),
                Stage::Cookie(_) => f.cookies *= x.atten(),
                Stage::Slide(_) => f.slides *= x.color(),
                Stage::Noise(..) => f.noise *= x.color(),
                Stage::Shadow(_) => f.shadow *= x.color(),
                Stage::Falloff(_) => f.falloff = x.atten(),
                Stage::Beam(_) => f.beam = x.atten(),
            }
        }
        let (to_light, distance) = self.rays.toward(p).unwrap_or((Vec3::ZERO, 0.0));
        let atten = f.cuton * f.cutoff * f.shape * f.cookies * f.falloff * f.beam;
        let filter = f.blockers * f.slides * f.noise * f.shadow;
        let lit = self.enabled && distance > 0.0;
        let (color, ultraviolet) = if lit && atten > 0.0 && filter.max_element() > 0.0 {
            (
                self.emission.color(atten, filter),
                self.emission.ultraviolet(atten, filter),
            )
        } else {
            (Vec3::ZERO, 0.0)
        };
        Probe {
            color,
            ultraviolet,
            to_light,
            distance,
            light_space: l,
            factors: f,
        }
    }
}
