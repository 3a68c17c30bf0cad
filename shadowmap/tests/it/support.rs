//! Frames and maps the tests share.

use glam::{Vec2, Vec3};
use projector::{Frame, Projection};
use shadowmap::DepthMap;

/// A shadow camera 10 units above the origin looking straight down (-Y),
/// its +y toward world -Z; `half` is the window half-size (tangents for
/// perspective, world units for parallel).
pub fn overhead(projection: Projection, half: f32) -> Frame {
    Frame::look_at(Vec3::new(0.0, 10.0, 0.0), Vec3::ZERO, -Vec3::Z)
        .unwrap()
        .with_window(projection, Vec2::splat(half))
        .unwrap()
}

/// The depth where pixel `(x, y)`'s ray, started at depth `near`, meets the
/// plane through `point` with normal `normal` (infinity when it misses or
/// meets it behind the ray's origin).
pub fn plane_depth(
    frame: &Frame,
    (width, height): (u32, u32),
    (x, y): (u32, u32),
    near: f32,
    (point, normal): (Vec3, Vec3),
) -> f32 {
    let (origin, dir) = DepthMap::pixel_ray_from_depth(frame, width, height, x, y, near);
    let t = (point - origin).dot(normal) / dir.dot(normal);
    if t.is_finite() && t > 0.0 {
        near + t
    } else {
        f32::INFINITY
    }
}

/// A `size × size` map of the plane through `point` with normal `normal`.
pub fn plane_map(frame: Frame, size: u32, near: f32, plane: (Vec3, Vec3)) -> DepthMap {
    DepthMap::from_fn(frame, size, size, |x, y| {
        plane_depth(&frame, (size, size), (x, y), near, plane)
    })
    .unwrap()
}
