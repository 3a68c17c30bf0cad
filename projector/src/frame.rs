//! [`Frame`]: a placeable projection, the one idea every projected feature
//! of the model shares.

use glam::{Affine3A, Mat4, Vec2, Vec3, Vec3A};
use std::fmt;

/// How a frame projects space onto its window.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Projection {
    /// Rays through the origin: the window coordinate of a point at depth
    /// z is its (x, y) divided by z. Nothing at z <= 0 projects.
    #[default]
    Perspective,
    /// Rays parallel to +Z: the window coordinate is (x, y) itself, at any
    /// depth.
    Parallel,
}

/// Why a frame could not be built.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum FrameError {
    /// `from` and `to` coincide (or are not finite): there is no axis.
    NoAxis,
    /// `up` is zero or parallel to the axis: the roll is undefined.
    DegenerateUp,
    /// The matrix is not affine, not finite, or not invertible.
    Singular,
    /// A window half-size is not finite and positive.
    BadWindow,
}

impl fmt::Display for FrameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FrameError::NoAxis => "`from` and `to` must be distinct finite points",
            FrameError::DegenerateUp => "`up` must be non-zero and not parallel to the axis",
            FrameError::Singular => "the transform must be a finite, invertible affine matrix",
            FrameError::BadWindow => "the window half-size must be finite and positive",
        })
    }
}

impl std::error::Error for FrameError {}

/// A point projected through a [`Frame`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projected {
    /// Texture coordinates over the window: (0, 0) at the light's lower
    /// left (+x, −y), (1, 1) at its upper right; s runs toward the frame's right
    /// (−x), t toward its top (+y). In [0, 1] inside the window, outside it
    /// beyond. Image row 0 is at t = 1.
    pub st: Vec2,
    /// The sheared window coordinate before normalization (frame units; for
    /// perspective frames, on the plane z = 1).
    pub window: Vec2,
    /// Depth along the frame's +Z axis, frame units (> 0 for perspective
    /// frames).
    pub depth: f32,
}

/// A placeable projection frame: an origin, an orientation (and optionally
/// scale), a perspective or parallel projection, a window and a shear.
///
/// Frame space has the origin at the apex and looks down **+Z**; +y is the
/// frame's up and x = y × z, so seen from behind the frame +x is to the
/// left. The window is the rectangle `[-half_size, half_size]` on the plane
/// z = 1 (perspective: half-sizes are tangents of the half-angles) or at
/// every depth (parallel), centred on the sheared centre line
/// `(x, y) = z · shear`.
///
/// Invariant: `world_from_frame` is finite and invertible, and
/// `frame_from_world` is its inverse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    world_from_frame: Affine3A,
    frame_from_world: Affine3A,
    projection: Projection,
    half_size: Vec2,
    shear: Vec2,
}

impl Frame {
    /// A perspective frame at `from` looking toward `to`, rolled so that
    /// its +y is `up` made orthogonal to the axis (Gram-Schmidt). The
    /// window is 1 × 1 half-size (90 degrees), with no shear.
    ///
    /// # Errors
    /// [`FrameError::NoAxis`] when `to - from` is zero or not finite,
    /// [`FrameError::DegenerateUp`] when `up` is zero or parallel to it.
    pub fn look_at(from: Vec3, to: Vec3, up: Vec3) -> Result<Self, FrameError> {
        let axis = to - from;
        if !axis.is_finite() || !from.is_finite() || axis.length_squared() <= 0.0 {
            return Err(FrameError::NoAxis);
        }
        let z = axis.normalize();
        if !up.is_finite() {
            return Err(FrameError::DegenerateUp);
        }
        let y = up - z * up.dot(z);
        if y.length_squared() <= 1e-12 * up.length_squared().max(f32::MIN_POSITIVE) {
            return Err(FrameError::DegenerateUp);
        }
        let y = y.normalize();
        let x = y.cross(z);
        let m = Mat4::from_cols(
            x.extend(0.0),
            y.extend(0.0),
            z.extend(0.0),
            from.extend(1.0),
        );
        Self::from_matrix(m)
    }

    /// A perspective frame from a full `world_from_frame` matrix (column
    /// major; rotation, scale, shear and translation allowed).
    ///
    /// # Errors
    /// [`FrameError::Singular`] when the matrix is not finite, its last row
    /// is not (0, 0, 0, 1), or it is not invertible.
    pub fn from_matrix(world_from_frame: Mat4) -> Result<Self, FrameError> {
        let row3 = world_from_frame.row(3);
        if !world_from_frame.is_finite() || (row3 - glam::Vec4::W).abs().max_element() > 1e-6 {
            return Err(FrameError::Singular);
        }
        let affine = Affine3A::from_mat4(world_from_frame);
        let det = affine.matrix3.determinant();
        if !det.is_finite() || det.abs() < 1e-12 {
            return Err(FrameError::Singular);
        }
        let inverse = affine.inverse();
        if !inverse.is_finite() {
            return Err(FrameError::Singular);
        }
        Ok(Self {
            world_from_frame: affine,
            frame_from_world: inverse,
            projection: Projection::Perspective,
            half_size: Vec2::ONE,
            shear: Vec2::ZERO,
        })
    }

    /// This frame with another projection and window half-size (tangents
    /// of the half-angles for perspective, frame units for parallel).
    ///
    /// # Errors
    /// [`FrameError::BadWindow`] unless both half-sizes are finite and > 0.
    pub fn with_window(
        mut self,
        projection: Projection,
        half_size: Vec2,
    ) -> Result<Self, FrameError> {
        if !(half_size.is_finite() && half_size.x > 0.0 && half_size.y > 0.0) {
            return Err(FrameError::BadWindow);
        }
        self.projection = projection;
        self.half_size = half_size;
        Ok(self)
    }

    /// This frame with its centre line sheared to `(x, y) = z · shear`
    /// (dimensionless; non-finite values are replaced by 0).
    #[must_use]
    pub fn with_shear(mut self, shear: Vec2) -> Self {
        self.shear = if shear.is_finite() { shear } else { Vec2::ZERO };
        self
    }

    /// The projection.
    #[must_use]
    pub fn projection(&self) -> Projection {
        self.projection
    }

    /// The window half-size (see [`Frame::with_window`]).
    #[must_use]
    pub fn half_size(&self) -> Vec2 {
        self.half_size
    }

    /// The shear of the centre line.
    #[must_use]
    pub fn shear(&self) -> Vec2 {
        self.shear
    }

    /// `world_from_frame`.
    #[must_use]
    pub fn world_from_frame(&self) -> Affine3A {
        self.world_from_frame
    }

    /// `frame_from_world`.
    #[must_use]
    pub fn frame_from_world(&self) -> Affine3A {
        self.frame_from_world
    }

    /// The apex, world space.
    #[must_use]
    pub fn origin(&self) -> Vec3 {
        self.world_from_frame.translation.into()
    }

    /// The unit world direction of the frame's +Z axis.
    #[must_use]
    pub fn axis(&self) -> Vec3 {
        Vec3::from(self.world_from_frame.matrix3.z_axis).normalize_or_zero()
    }

    /// A world point in frame space.
    #[inline]
    #[must_use]
    pub fn to_local(&self, p_world: Vec3) -> Vec3 {
        self.frame_from_world.transform_point3(p_world)
    }

    /// A world point in frame space, SIMD layout.
    #[inline]
    #[must_use]
    pub fn to_local_a(&self, p_world: Vec3A) -> Vec3A {
        self.frame_from_world.transform_point3a(p_world)
    }

    /// A frame-space point in world space.
    #[inline]
    #[must_use]
    pub fn to_world(&self, p_local: Vec3) -> Vec3 {
        self.world_from_frame.transform_point3(p_local)
    }

    /// A frame-space direction in world space (not normalized).
    #[inline]
    #[must_use]
    pub fn dir_to_world(&self, d_local: Vec3) -> Vec3 {
        self.world_from_frame.transform_vector3(d_local)
    }

    /// A world direction in frame space (not normalized).
    #[inline]
    #[must_use]
    pub fn dir_to_local(&self, d_world: Vec3) -> Vec3 {
        self.frame_from_world.transform_vector3(d_world)
    }

    /// The sheared window coordinate of a frame-space point: `(x/z, y/z) −
    /// shear` for perspective frames (`None` when z <= 0), `(x, y) − z ·
    /// shear` for parallel ones.
    #[inline]
    #[must_use]
    pub fn window_of_local(&self, p: Vec3) -> Option<Vec2> {
        match self.projection {
            Projection::Perspective => {
                if p.z > 0.0 {
                    Some(Vec2::new(p.x, p.y) / p.z - self.shear)
                } else {
                    None
                }
            }
            Projection::Parallel => Some(Vec2::new(p.x, p.y) - p.z * self.shear),
        }
    }

    /// Projects a world point: its (s, t) over the window and its depth.
    /// `None` for a perspective frame when the point is at or behind the
    /// apex.
    #[inline]
    #[must_use]
    pub fn project(&self, p_world: Vec3) -> Option<Projected> {
        let p = self.to_local(p_world);
        let window = self.window_of_local(p)?;
        let n = window / self.half_size;
        Some(Projected {
            st: Vec2::new(0.5 - 0.5 * n.x, 0.5 + 0.5 * n.y),
            window,
            depth: p.z,
        })
    }

    /// The world point at texture coordinates `st` and `depth` (> 0 for
    /// perspective frames): the inverse of [`Frame::project`].
    #[must_use]
    pub fn unproject(&self, st: Vec2, depth: f32) -> Vec3 {
        let n = Vec2::new(1.0 - 2.0 * st.x, 2.0 * st.y - 1.0);
        let window = n * self.half_size + self.shear;
        let xy = match self.projection {
            Projection::Perspective => window * depth,
            Projection::Parallel => window - self.shear + depth * self.shear,
        };
        self.to_world(Vec3::new(xy.x, xy.y, depth))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_axes_follow_the_conventions() {
        // Looking down world +Z with Y up: x = y × z = +X (the light's left).
        let f = Frame::look_at(Vec3::ZERO, Vec3::Z, Vec3::Y).unwrap();
        assert!((f.to_local(Vec3::X) - Vec3::X).length() < 1e-6);
        assert!((f.to_local(Vec3::Y) - Vec3::Y).length() < 1e-6);
        assert!((f.axis() - Vec3::Z).length() < 1e-6);
        // Looking down −Y with up −Z: +y local is world −Z.
        let f = Frame::look_at(Vec3::new(0.0, 5.0, 0.0), Vec3::ZERO, -Vec3::Z).unwrap();
        let p = f.to_local(Vec3::new(0.0, 0.0, -1.0));
        assert!((p - Vec3::new(0.0, 1.0, 5.0)).length() < 1e-5, "{p}");
    }

    #[test]
    fn degenerate_placements_are_errors() {
        assert_eq!(
            Frame::look_at(Vec3::ONE, Vec3::ONE, Vec3::Y),
            Err(FrameError::NoAxis)
        );
        assert_eq!(
            Frame::look_at(Vec3::ZERO, Vec3::Y, Vec3::Y * 3.0),
            Err(FrameError::DegenerateUp)
        );
        assert_eq!(
            Frame::from_matrix(Mat4::from_scale(Vec3::new(1.0, 0.0, 1.0))),
            Err(FrameError::Singular)
        );
        let nan = Vec3::new(f32::NAN, 0.0, 0.0);
        assert!(Frame::look_at(nan, Vec3::Y, Vec3::Z).is_err());
    }

    #[test]
    fn slide_is_unmirrored_seen_from_behind_the_light() {
        // Light at the origin looking down world −Z onto a wall; a person
        // behind it (also looking down −Z) has world +X on their right.
        let f = Frame::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y).unwrap();
        let right = f.project(Vec3::new(0.5, 0.0, -1.0)).unwrap();
        let left = f.project(Vec3::new(-0.5, 0.0, -1.0)).unwrap();
        assert!(right.st.x > 0.5 && left.st.x < 0.5);
        let top = f.project(Vec3::new(0.0, 0.5, -1.0)).unwrap();
        assert!(top.st.y > 0.5);
    }

    #[test]
    fn parallel_frames_project_behind_the_origin_too() {
        let f = Frame::look_at(Vec3::ZERO, Vec3::Z, Vec3::Y)
            .unwrap()
            .with_window(Projection::Parallel, Vec2::splat(2.0))
            .unwrap();
        let p = f.project(Vec3::new(-2.0, 2.0, -3.0)).unwrap();
        assert!((p.st - Vec2::new(1.0, 1.0)).length() < 1e-6);
        assert_eq!(p.depth, -3.0);
    }
}
