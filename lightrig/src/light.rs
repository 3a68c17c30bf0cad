//! The light model: a compiled light evaluated at world points (Fig. 24).
//! (Skeleton: the API is fixed, the body is being written.)

use crate::params::{BlockerDesc, LightDesc};
use glam::Vec3;

/// What a light delivers at a point: Fig. 24's "color and direction of the
/// incident ray", plus the extra channels of section 2.7.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Illumination {
    /// Linear RGB arriving at the point: intensity · color · attenuation.
    pub color: Vec3,
    /// The ultraviolet channel arriving (intensity · ultraviolet ·
    /// attenuation).
    pub ultraviolet: f32,
    /// Unit vector from the point toward where the light comes from
    /// (toward the apex for radial rays, against the ray direction for
    /// parallel rays). RenderMan's `-L`, normalized.
    pub to_light: Vec3,
    /// Distance to the light along `to_light` (world units) for radial
    /// rays, `f32::INFINITY` for parallel rays: how far a shadow ray goes.
    pub distance: f32,
}

/// Why a light could not be compiled.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LightError {
    /// The placement is degenerate (from == to, up parallel to the axis,
    /// a singular matrix).
    #[error("light `{light}`: {what}")]
    Placement {
        /// The light's name.
        light: String,
        /// What is wrong.
        what: String,
    },
    /// A referenced blocker is not defined.
    #[error("light `{light}`: no blocker named `{blocker}`")]
    UnknownBlocker {
        /// The light's name.
        light: String,
        /// The missing blocker.
        blocker: String,
    },
    /// Anything else that makes the light unusable.
    #[error("light `{light}`: {what}")]
    Invalid {
        /// The light's name.
        light: String,
        /// What is wrong.
        what: String,
    },
}

/// A light compiled into the stages it uses, ready to evaluate.
#[derive(Clone, Debug)]
pub struct Light {
    /// The light's name.
    pub name: String,
    /// Ambient effect scale.
    pub ambient: f32,
    /// Diffuse effect scale.
    pub diffuse: f32,
    /// Specular effect scale.
    pub specular: f32,
    /// Integer light id.
    pub id: i64,
    apex: Vec3,
    intensity: Vec3,
}

impl Light {
    /// Compiles a light from its description and the document's blockers.
    pub fn compile(desc: &LightDesc, blockers: &[BlockerDesc]) -> Result<Self, LightError> {
        for b in &desc.blockers {
            if !blockers.iter().any(|x| &x.name == b) {
                return Err(LightError::UnknownBlocker {
                    light: desc.name.clone(),
                    blocker: b.clone(),
                });
            }
        }
        let apex = match desc.params.placement {
            crate::params::Placement::LookAt { from, .. } => from,
            crate::params::Placement::Matrix(m) => m.w_axis.truncate(),
        };
        Ok(Self {
            name: desc.name.clone(),
            ambient: desc.params.ambient,
            diffuse: desc.params.diffuse,
            specular: desc.params.specular,
            id: desc.params.id,
            apex,
            intensity: desc.params.color * desc.params.intensity,
        })
    }

    /// The light arriving at world point `p`, or `None` when nothing
    /// arrives (attenuation 0). Skeleton: a shapeless point light for now.
    #[must_use]
    pub fn illuminate(&self, p: Vec3) -> Option<Illumination> {
        let d = self.apex - p;
        let distance = d.length();
        if distance <= 0.0 {
            return None;
        }
        Some(Illumination {
            color: self.intensity,
            ultraviolet: 0.0,
            to_light: d / distance,
            distance,
        })
    }
}
