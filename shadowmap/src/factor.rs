//! [`shadow_factor`]: from visibility to light, for translucent and colored
//! shadows.

use glam::Vec3;

/// The factor a light's color is multiplied by for one shadow:
/// `1 − density · (1 − visibility) · (1 − color)`, per channel.
///
/// - `visibility` is a [`DepthMap::visibility`](crate::DepthMap::visibility)
///   result, in `[0, 1]` (clamped; NaN counts as 1, lit).
/// - `density`, in `[0, 1]` (clamped; NaN counts as 0), is how much the
///   shadow inhibits light: 1 an opaque shadow, below 1 a translucent one
///   that only partly inhibits it (section 2.3, "shadow softening").
/// - `color` is linear RGB, what the fully dense shadow lets through:
///   black (the usual shadow) goes to `visibility`; a color tints the
///   shadowed region toward it instead of toward black.
///
/// Lit points (`visibility` 1) and `density` 0 give exactly 1. This is the
/// same formula blockers use, with `1 − visibility` as the blocked amount.
#[inline]
#[must_use]
pub fn shadow_factor(visibility: f32, density: f32, color: Vec3) -> Vec3 {
    let visibility = if visibility.is_nan() {
        1.0
    } else {
        visibility.clamp(0.0, 1.0)
    };
    let density = if density.is_nan() {
        0.0
    } else {
        density.clamp(0.0, 1.0)
    };
    Vec3::ONE - (density * (1.0 - visibility)) * (Vec3::ONE - color)
}
