//! The light's properties (sections 2.6 and 2.7): its intensity K, color
//! and ultraviolet channel — Fig. 24's final "output(color) =
//! intensity*color*atten" — and the range checks of its numbers. The
//! effect scales (ambient, diffuse, specular) and the light id are for the
//! surface to read: [`Light`](crate::Light)'s public fields.

use super::error::LightError;
use crate::params::LightParams;
use glam::Vec3;

/// What the light emits: intensity · color and intensity · ultraviolet
/// (after the `intensity_at` scaling), linear RGB and the fourth channel.
#[derive(Clone, Copy, Debug)]
pub(super) struct Emission {
    color: Vec3,
    ultraviolet: f32,
}

impl Emission {
    /// The emission of `p` (whose numbers are checked: see [`check`]).
    pub(super) fn new(p: &LightParams) -> Self {
        Self {
            color: p.color * p.intensity,
            ultraviolet: p.ultraviolet * p.intensity,
        }
    }

    /// This emission divided by `atten` (for `intensity_at`: the target
    /// point then receives exactly K).
    pub(super) fn divided(self, atten: f32) -> Self {
        Self {
            color: self.color / atten,
            ultraviolet: self.ultraviolet / atten,
        }
    }

    /// The color arriving through attenuation `atten` and color filter
    /// `filter`: intensity · color · filter · atten.
    #[inline]
    pub(super) fn color(&self, atten: f32, filter: Vec3) -> Vec3 {
        self.color * filter * atten
    }

    /// The ultraviolet arriving through `atten` and `filter` (the filter's
    /// channels averaged).
    #[inline]
    pub(super) fn ultraviolet(&self, atten: f32, filter: Vec3) -> f32 {
        self.ultraviolet * atten * filter.element_sum() / 3.0
    }

    /// Whether a light of this emission whose color arrives as `color`
    /// delivers nothing: no color channel above 0 and no ultraviolet.
    #[inline]
    pub(super) fn is_dark(&self, color: Vec3) -> bool {
        color.max_element() <= 0.0 && self.ultraviolet <= 0.0
    }

    /// intensity · ultraviolet, for the lanes.
    #[inline]
    pub(super) fn base_ultraviolet(&self) -> f32 {
        self.ultraviolet
    }

    /// intensity · color, for the lanes.
    #[inline]
    pub(super) fn base_color(&self) -> Vec3 {
        self.color
    }
}

/// Checks the numbers of light `light` that must be finite and >= 0:
/// intensity, ultraviolet, beam exponent, falloff exponent, color.
///
/// # Errors
/// [`LightErrorKind::Invalid`](super::error::LightErrorKind::Invalid)
/// naming the first key out of range.
pub(super) fn check(light: &str, p: &LightParams) -> Result<(), LightError> {
    for (key, v) in [
        ("intensity", p.intensity),
        ("ultraviolet", p.ultraviolet),
        ("beam_distribution", p.beam_distribution),
        ("falloff", p.falloff),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            let what = format!("`{key}` must be finite and >= 0, got {v}");
            return Err(LightError::invalid(light, what));
        }
    }
    if !(p.color.is_finite() && p.color.min_element() >= 0.0) {
        return Err(LightError::invalid(
            light,
            "`color` must be finite and >= 0",
        ));
    }
    Ok(())
}
