//! [`DepthMap`]: the depths of the nearest occluders seen from a [`Frame`],
//! and the rays that build it.

use crate::error::{Error, ErrorKind};
use crate::limits::MAX_SIZE;
use glam::{Vec2, Vec3};
use projector::{Frame, Projection};

/// A shadow map: the depth of the nearest occluder through each pixel of a
/// [`Frame`]'s window.
///
/// - Pixel `(x, y)` covers `s` in `[x, x + 1] / width` and `1 − t` in
///   `[y, y + 1] / height`: row 0 is at the top (t = 1), and the pixel
///   centre is at `s = (x + 0.5) / width`, `t = 1 − (y + 0.5) / height`
///   (see [`DepthMap::pixel_st`]). `s` and `t` are the frame's texture
///   coordinates ([`Frame::project`]).
/// - A depth is the frame-space z of the occluder (the distance along the
///   frame's +Z axis, in frame units; equal to world units unless
///   `world_from_frame` scales), **not** the distance along the ray. It is
///   [`f32::INFINITY`] where the pixel sees nothing. Perspective depths are
///   positive; parallel depths may be negative (occluders behind the
///   frame's origin).
///
/// Invariant: `1 <= width, height <=` [`MAX_SIZE`], `depths.len() == width
/// · height` (row-major, row 0 first), and no depth is NaN.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthMap {
    frame: Frame,
    width: u32,
    height: u32,
    depths: Vec<f32>,
}

/// Checks a map size and returns its pixel count.
fn checked_len(width: u32, height: u32) -> Result<usize, Error> {
    if width == 0 || height == 0 || width > MAX_SIZE || height > MAX_SIZE {
        return Err(Error::new(ErrorKind::BadSize {
            width: width.into(),
            height: height.into(),
        }));
    }
    Ok(width as usize * height as usize)
}

impl DepthMap {
    /// A map from its frame, size in pixels and `width · height` depths
    /// (row-major, row 0 at the top; frame-space z, `f32::INFINITY` where
    /// nothing is hit). This is how a renderer that traces
    /// [`DepthMap::pixel_ray`]s itself, in parallel, hands the result in.
    ///
    /// # Errors
    /// [`ErrorKind::BadSize`] unless both sides are in `1..=`[`MAX_SIZE`],
    /// [`ErrorKind::DepthCount`] when `depths.len() != width · height`,
    /// [`ErrorKind::NanDepth`] when a depth is NaN.
    pub fn new(frame: Frame, width: u32, height: u32, depths: Vec<f32>) -> Result<Self, Error> {
        let expected = checked_len(width, height)?;
        if depths.len() != expected {
            return Err(Error::new(ErrorKind::DepthCount {
                expected,
                found: depths.len(),
            }));
        }
        if let Some(index) = depths.iter().position(|d| d.is_nan()) {
            return Err(Error::new(ErrorKind::NanDepth { index }));
        }
        Ok(Self {
            frame,
            width,
            height,
            depths,
        })
    }

    /// A map whose depth at pixel `(x, y)` is `depth(x, y)`, called once
    /// per pixel in row-major order (row 0, the top, first). The size is
    /// checked before anything is allocated.
    ///
    /// # Errors
    /// As [`DepthMap::new`].
    pub fn from_fn(
        frame: Frame,
        width: u32,
        height: u32,
        mut depth: impl FnMut(u32, u32) -> f32,
    ) -> Result<Self, Error> {
        let len = checked_len(width, height)?;
        let mut depths = Vec::with_capacity(len);
        for y in 0..height {
            for x in 0..width {
                depths.push(depth(x, y));
            }
        }
        Self::new(frame, width, height, depths)
    }

    /// The texture coordinates `(s, t)` of the centre of pixel `(x, y)` of
    /// a `width × height` map: `((x + 0.5) / width, 1 − (y + 0.5) /
    /// height)`. Pixels outside the map extrapolate; a zero size gives
    /// non-finite coordinates.
    #[inline]
    #[must_use]
    pub fn pixel_st(width: u32, height: u32, x: u32, y: u32) -> Vec2 {
        Vec2::new(
            (x as f32 + 0.5) / width as f32,
            1.0 - (y as f32 + 0.5) / height as f32,
        )
    }

    /// The world-space ray through the centre of pixel `(x, y)` of a
    /// `width × height` map seen from `frame`, as `(origin, dir)`.
    ///
    /// - Perspective frames: `origin` is the apex.
    /// - Parallel frames: `origin` is on the window plane z = 0 of frame
    ///   space, so occluders behind the frame's origin are not seen; use
    ///   [`DepthMap::pixel_ray_from_depth`] with a negative `near` to see
    ///   them.
    ///
    /// `dir` is **not normalized**: it is the world image of the
    /// frame-space vector whose z is 1, so the point at ray parameter `t`
    /// is at depth `t` (the depth to store is the ray parameter of the
    /// nearest hit). A tracer that needs unit directions can normalize and
    /// use [`depth_from_hit`] instead.
    #[inline]
    #[must_use]
    pub fn pixel_ray(frame: &Frame, width: u32, height: u32, x: u32, y: u32) -> (Vec3, Vec3) {
        Self::pixel_ray_from_depth(frame, width, height, x, y, 0.0)
    }

    /// As [`DepthMap::pixel_ray`], with the ray's origin moved to depth
    /// `near` (frame units) along the ray: the point at ray parameter `t`
    /// is at depth `near + t`. For a parallel frame, a negative `near`
    /// (e.g. minus the scene's size) makes the map see occluders behind the
    /// frame's origin; for a perspective frame it is a near clipping plane,
    /// and negative values are taken as 0 (the apex).
    #[must_use]
    pub fn pixel_ray_from_depth(
        frame: &Frame,
        width: u32,
        height: u32,
        x: u32,
        y: u32,
        near: f32,
    ) -> (Vec3, Vec3) {
        let st = Self::pixel_st(width, height, x, y);
        // The sheared window coordinate of the pixel centre (the inverse of
        // `Frame::project`'s normalization).
        let n = Vec2::new(1.0 - 2.0 * st.x, 2.0 * st.y - 1.0);
        let window = n * frame.half_size() + frame.shear();
        match frame.projection() {
            Projection::Perspective => {
                let near = near.max(0.0);
                let d_local = window.extend(1.0);
                (frame.to_world(d_local * near), frame.dir_to_world(d_local))
            }
            Projection::Parallel => {
                // Rays of constant window coordinate run along (shear, 1).
                let d_local = frame.shear().extend(1.0);
                let o_local = (window - frame.shear()).extend(0.0) + d_local * near;
                (frame.to_world(o_local), frame.dir_to_world(d_local))
            }
        }
    }

    /// The frame.
    #[must_use]
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// Width in pixels, in `1..=`[`MAX_SIZE`].
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels, in `1..=`[`MAX_SIZE`].
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// All depths, row-major, row 0 (the top) first.
    #[must_use]
    pub fn depths(&self) -> &[f32] {
        &self.depths
    }

    /// The depth at pixel `(x, y)`, or `None` outside the map.
    #[inline]
    #[must_use]
    pub fn depth(&self, x: u32, y: u32) -> Option<f32> {
        (x < self.width && y < self.height)
            .then(|| self.depths[y as usize * self.width as usize + x as usize])
    }

    /// The frame, size and depths, taking the map apart.
    #[must_use]
    pub fn into_parts(self) -> (Frame, u32, u32, Vec<f32>) {
        (self.frame, self.width, self.height, self.depths)
    }
}

/// The depth to store for a hit at the world point `hit`: its frame-space
/// z (frame units along the frame's +Z axis).
#[inline]
#[must_use]
pub fn depth_from_hit(frame: &Frame, hit: Vec3) -> f32 {
    frame.to_local(hit).z
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(projection: Projection) -> Frame {
        Frame::look_at(Vec3::new(1.0, 4.0, 2.0), Vec3::ZERO, Vec3::Y)
            .unwrap()
            .with_window(projection, Vec2::new(0.7, 0.4))
            .unwrap()
            .with_shear(Vec2::new(0.2, -0.1))
    }

    #[test]
    fn sizes_and_lengths_are_checked() {
        let f = frame(Projection::Perspective);
        for (w, h) in [(0, 4), (4, 0), (MAX_SIZE + 1, 1), (1, u32::MAX)] {
            let e = DepthMap::from_fn(f, w, h, |_, _| 1.0).unwrap_err();
            assert!(matches!(e.kind(), ErrorKind::BadSize { .. }), "{e}");
        }
        let e = DepthMap::new(f, 2, 2, vec![1.0; 3]).unwrap_err();
        assert!(matches!(
            e.kind(),
            ErrorKind::DepthCount {
                expected: 4,
                found: 3
            }
        ));
        let e = DepthMap::new(f, 2, 1, vec![1.0, f32::NAN]).unwrap_err();
        assert!(matches!(e.kind(), ErrorKind::NanDepth { index: 1 }));
        assert!(e.to_string().contains("NaN"));
        let m = DepthMap::new(f, 2, 1, vec![1.0, f32::INFINITY]).unwrap();
        assert_eq!(m.depth(1, 0), Some(f32::INFINITY));
        assert_eq!(m.depth(2, 0), None);
    }

    #[test]
    fn from_fn_is_row_major_from_the_top() {
        let m = DepthMap::from_fn(frame(Projection::Parallel), 3, 2, |x, y| {
            (10 * y + x) as f32
        })
        .unwrap();
        assert_eq!(m.depths(), &[0.0, 1.0, 2.0, 10.0, 11.0, 12.0]);
        assert_eq!(m.depth(2, 1), Some(12.0));
    }

    #[test]
    fn pixel_rays_pass_through_their_pixel_centres_at_their_depth() {
        for projection in [Projection::Perspective, Projection::Parallel] {
            let f = frame(projection);
            for (x, y) in [(0, 0), (6, 2), (3, 4)] {
                let st = DepthMap::pixel_st(7, 5, x, y);
                for near in [0.0, -3.0, 0.5] {
                    let (o, d) = DepthMap::pixel_ray_from_depth(&f, 7, 5, x, y, near);
                    let t = 2.5;
                    let p = f.project(o + d * t).unwrap();
                    assert!((p.st - st).length() < 1e-5, "{projection:?} {p:?} {st}");
                    let near = if projection == Projection::Perspective {
                        near.max(0.0)
                    } else {
                        near
                    };
                    assert!((p.depth - (near + t)).abs() < 1e-4, "{projection:?} {p:?}");
                    assert!((depth_from_hit(&f, o + d * t) - p.depth).abs() < 1e-6);
                }
            }
        }
        // Row 0 is the top of the window (t near 1).
        assert!(DepthMap::pixel_st(4, 4, 0, 0).y > 0.8);
        assert!(DepthMap::pixel_st(4, 4, 0, 0).x < 0.2);
    }
}
