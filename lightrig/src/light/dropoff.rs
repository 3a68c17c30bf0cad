//! Intensity dropoff (Fig. 24: "Intensity dropoff"; section 2.5, appendix
//! B): the distance falloff with its smooth clamp at the maximum intensity
//! M, and the beam distribution across the light's section.

use super::shape::Shape;
use crate::params::LightParams;
use falloff::DistanceFalloff;
use glam::{Vec2, Vec3};
use std::f32::consts::FRAC_PI_2;
use wide::{f32x8, CmpGt};

/// The distance falloff, `I(d) / K`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Falloff {
    curve: DistanceFalloff,
    parallel: bool,
}

impl Falloff {
    /// The falloff of `p`, or `None` when it has none (exponent 0, or a
    /// dark light); `parallel` for parallel rays.
    ///
    /// # Errors
    /// `falloff`'s message when K, M, L or the exponent is out of range.
    pub(super) fn new(p: &LightParams, parallel: bool) -> Result<Option<Self>, String> {
        if !(p.falloff > 0.0 && p.intensity > 0.0) {
            return Ok(None);
        }
        let m = p.max_intensity.unwrap_or(2.0 * p.intensity);
        let curve = DistanceFalloff::new(p.intensity, m, p.falloff_distance, p.falloff)
            .map_err(|e| e.to_string())?;
        Ok(Some(Self { curve, parallel }))
    }

    /// `I(d) / K` at light-space point `l`, with `d` the Euclidean distance
    /// from the apex for radial rays and the distance along the axis for
    /// parallel rays (DECISIONS.md).
    #[inline]
    pub(super) fn factor(&self, l: Vec3) -> f32 {
        let d = if self.parallel {
            l.z.max(0.0)
        } else {
            l.length()
        };
        self.curve.factor(d)
    }

    /// [`Falloff::factor`] at the light-space points `(x[i], y[i], z[i])`:
    /// the distances in lanes, then [`DistanceFalloff::factor_lanes`]. Bit
    /// for bit the scalar values.
    #[inline(always)]
    pub(super) fn factor_lanes(&self, x: f32x8, y: f32x8, z: f32x8) -> f32x8 {
        let d = if self.parallel {
            // `l.z.max(0.0)`: 0 for NaN too (the sign of a zero does not
            // matter to the curve).
            z.cmp_gt(f32x8::ZERO).blend(z, f32x8::ZERO)
        } else {
            // `Vec3::length`: glam's sum in glam's order.
            (x * x + y * y + z * z).sqrt()
        };
        f32x8::new(self.curve.factor_lanes(&d.to_array()))
    }
}

/// The beam distribution with exponent n > 0, measured against the outer
/// curve of the light's shape (none for a shapeless light).
#[derive(Clone, Debug)]
pub(super) struct Beam {
    n: f32,
    shape: Option<Shape>,
    parallel: bool,
}

impl Beam {
    /// The beam of `p` across `shape`, or `None` when its exponent is 0;
    /// `parallel` for parallel rays.
    pub(super) fn new(p: &LightParams, shape: Option<&Shape>, parallel: bool) -> Option<Self> {
        (p.beam_distribution > 0.0).then(|| Self {
            n: p.beam_distribution,
            shape: shape.cloned(),
            parallel,
        })
    }

    /// The beam distribution at light-space point `l` (DECISIONS.md):
    /// `cos(pi/2 · min(theta / theta_edge, 1))^n` with the angles measured
    /// on the plane z = 1 for radial rays, and `cos(pi/2 · min(rho /
    /// rho_edge, 1))^n` for parallel rays; a shapeless light has
    /// theta_edge = 90 degrees.
    #[inline]
    pub(super) fn factor(&self, l: Vec3) -> f32 {
        let n = self.n;
        match &self.shape {
            None => {
                let theta = Vec2::new(l.x, l.y).length().atan2(l.z);
                falloff::shapeless_beam(theta, n)
            }
            Some(shape) => {
                if l.z <= 0.0 {
                    return 0.0;
                }
                let (rho, r) = shape.edge_ratio(l);
                if rho <= 0.0 {
                    return 1.0;
                }
                if self.parallel {
                    falloff::beam_ratio(1.0 / r, n)
                } else {
                    let theta_edge = (rho * r).atan();
                    if theta_edge <= 0.0 {
                        return 0.0;
                    }
                    falloff::beam(rho.atan(), theta_edge.min(FRAC_PI_2), n)
                }
            }
        }
    }
}
