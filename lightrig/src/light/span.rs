//! [`Light::ray_span`]: where along a ray the light can be non-zero, from
//! the bounds of its compiled stages (for fog: DECISIONS.md, "the light
//! answers on which span of this ray it can be non-zero").

use super::compile::{Light, Stage};
use super::cut;
use glam::Vec3;

impl Light {
    /// A conservative bound of where along a ray this light can be
    /// non-zero: the sub-interval of `[0, t_max]` of the ray `origin + t ·
    /// dir` (world space, `dir` need not be unit; t in units of `dir`)
    /// inside the light's outer pyramid (its bounding rectangle, which
    /// contains the superellipse for every roundness) and between cuton −
    /// cuton_edge and cutoff + cutoff_edge. `None` when the ray misses the
    /// light entirely. Fog integrates only there.
    #[must_use]
    pub fn ray_span(&self, origin: Vec3, dir: Vec3, t_max: f32) -> Option<(f32, f32)> {
        if !self.enabled || t_max.is_nan() || t_max <= 0.0 {
            return None;
        }
        let o = self.frame.to_local(origin);
        let d = self.frame.dir_to_local(dir);
        let mut t0 = 0.0f32;
        let mut t1 = t_max;
        // Keep the part of the ray where a·p + c <= 0 (p on the ray).
        let mut clip = |(a, c): (Vec3, f32)| -> bool {
            let num = a.dot(o) + c;
            let den = a.dot(d);
            if den == 0.0 {
                return num <= 0.0;
            }
            let t = -num / den;
            if den > 0.0 {
                t1 = t1.min(t);
            } else {
                t0 = t0.max(t);
            }
            t0 <= t1
        };
        // The half-spaces outside which a stage is 0: the cut's and the
        // shape's (the other stages can be 0 anywhere, or nowhere).
        for stage in &self.stages {
            let inside = match stage {
                Stage::Cut(c) => cut::bounds(c).all(&mut clip),
                Stage::Shape(s) => s.bounds().into_iter().all(&mut clip),
                _ => true,
            };
            if !inside {
                return None;
            }
        }
        (t0 < t1).then_some((t0, t1))
    }
}
