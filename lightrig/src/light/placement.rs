//! Placement and light space (Fig. 24: "P1 = transform P to light's
//! coords"; the final "rayDirection"): the light's frame and window, and
//! which way its rays go (section 2.6).

use super::error::{LightError, LightErrorKind};
use crate::params::{LightDesc, Placement, Rays};
use glam::{Affine3A, Vec2, Vec3};
use projector::{Frame, Projection};
use wide::f32x8;

/// Where light is cast from, for blockers and directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Source {
    /// From this world point.
    Point(Vec3),
    /// Along this unit world direction (the direction light travels).
    Direction(Vec3),
}

impl Source {
    /// The light's rays in `frame` (its light space): from the apex, along
    /// the axis, or along a cheated direction; and whether they are
    /// parallel.
    ///
    /// # Errors
    /// A message when a cheated direction is zero or not finite.
    pub(super) fn of_rays(rays: Rays, frame: &Frame) -> Result<(Self, bool), String> {
        Ok(match rays {
            Rays::Radial => (Source::Point(frame.origin()), false),
            Rays::Parallel => (Source::Direction(frame.axis()), true),
            Rays::ParallelTo(d) => {
                let d = d.normalize_or_zero();
                if d == Vec3::ZERO || !d.is_finite() {
                    return Err("`ray_direction` must be non-zero".into());
                }
                (Source::Direction(d), true)
            }
        })
    }

    /// Unit direction from world point `p` toward where the light comes
    /// from, and the world distance to go there (infinite for parallel
    /// rays); `None` at the apex itself (or for a NaN distance).
    #[inline]
    pub(super) fn toward(&self, p: Vec3) -> Option<(Vec3, f32)> {
        match *self {
            Source::Point(apex) => {
                let d = apex - p;
                let distance = d.length();
                (distance > 0.0).then(|| (d / distance, distance))
            }
            Source::Direction(dir) => Some((-dir, f32::INFINITY)),
        }
    }
}

/// The light's frame with its window: the frame textures project through
/// by default and the default shadow camera of the shadows it references
/// first. Perspective with the outer extents of the shape's section on
/// z = 1 and its shear; parallel with the lamp face's outer extents for a
/// parallel-sided shape; perspective 1 × 1 (90 degrees) for a shapeless
/// light.
///
/// # Errors
/// [`LightErrorKind::Placement`] when the placement is degenerate.
pub fn window_frame(desc: &LightDesc) -> Result<Frame, LightError> {
    let p = &desc.params;
    let placement_error = |e: projector::FrameError| {
        let what = e.to_string();
        LightError::new(&desc.name, LightErrorKind::Placement { what })
    };
    let frame = match p.placement {
        Placement::LookAt { from, to, up } => Frame::look_at(from, to, up),
        Placement::Matrix(m) => Frame::from_matrix(m),
    }
    .map_err(placement_error)?;
    let (projection, half, shear) = match &p.shape {
        None => (Projection::Perspective, Vec2::ONE, Vec2::ZERO),
        Some(s) => {
            let slope = Vec2::new(
                s.width + s.edges.left.max(s.edges.right),
                s.height + s.edges.top.max(s.edges.bottom),
            );
            let lamp = Vec2::new(
                s.lamp_width + s.lamp_edges.left.max(s.lamp_edges.right),
                s.lamp_height + s.lamp_edges.top.max(s.lamp_edges.bottom),
            );
            if slope.min_element() <= 0.0 && lamp.min_element() > 0.0 {
                (Projection::Parallel, lamp, s.shear)
            } else {
                (Projection::Perspective, slope, s.shear)
            }
        }
    };
    frame
        .with_window(projection, half.max(Vec2::splat(1e-6)))
        .map(|f| f.with_shear(shear))
        .map_err(placement_error)
}

/// Row `row` (0, 1, 2: x, y, z) of `m.transform_point3(p)` at 8 points
/// `(x[i], y[i], z[i])`: glam's sums in glam's order, so the same bits (the
/// lanes' transform into light space, and into a blocker's card).
#[inline(always)]
pub(super) fn transform_row(m: &Affine3A, row: usize, x: f32x8, y: f32x8, z: f32x8) -> f32x8 {
    let c = m.matrix3;
    let splat = f32x8::splat;
    splat(c.x_axis[row]) * x
        + splat(c.y_axis[row]) * y
        + splat(c.z_axis[row]) * z
        + splat(m.translation[row])
}
