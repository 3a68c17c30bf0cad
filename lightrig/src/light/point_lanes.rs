//! [`PointLanes`]: the [`LANES`] points the lane kernels take, in a module
//! of their own below every stage that has a lane kernel (shadows, falloff)
//! and [`Light::illuminate_lanes`](super::Light::illuminate_lanes) itself.

use glam::Vec3;

/// The number of points [`Light::illuminate_lanes`](super::Light::illuminate_lanes) evaluates together (the
/// lanes of [`superellipse::Superellipse::clip_lanes`]).
pub const LANES: usize = superellipse::LANES;

// The shadow maps' lanes are the same.
const _: () = assert!(shadowmap::LANES == LANES);

/// [`LANES`] world points, structure of arrays: point `i` is `(x[i], y[i],
/// z[i])`, world units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointLanes {
    /// World x of each point.
    pub x: [f32; LANES],
    /// World y of each point.
    pub y: [f32; LANES],
    /// World z of each point.
    pub z: [f32; LANES],
}

impl PointLanes {
    /// Up to [`LANES`] points; missing lanes repeat the first point (so
    /// they cost nothing unusual), and an empty slice gives the origin.
    #[must_use]
    pub fn from_points(points: &[Vec3]) -> Self {
        let first = points.first().copied().unwrap_or(Vec3::ZERO);
        let at = |i: usize| points.get(i).copied().unwrap_or(first);
        Self {
            x: std::array::from_fn(|i| at(i).x),
            y: std::array::from_fn(|i| at(i).y),
            z: std::array::from_fn(|i| at(i).z),
        }
    }

    /// Point `i` (`i < LANES`).
    #[inline]
    #[must_use]
    pub fn point(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }
}
