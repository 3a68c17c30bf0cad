//! The camera: primary rays for image positions.

use glam::Vec3;
use rig::{CameraDesc, CameraProjection};

/// A camera ready to generate rays for one image size.
///
/// Image coordinates are continuous pixels: `(0, 0)` is the top-left corner
/// of the top-left pixel, `(width, height)` the bottom-right corner; pixel
/// `(x, y)` covers `[x, x + 1) × [y, y + 1)`, row 0 at the top. The view
/// looks from `from` toward `to`; `up` (made orthogonal to the view) points
/// to the top of the image and the image's +x is `forward × up` (to the
/// right, world right-handed).
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    origin: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    /// Half the image height on the plane at distance 1 (perspective) or in
    /// world units (orthographic).
    half_height: f32,
    /// Half the image width, same units.
    half_width: f32,
    orthographic: bool,
    width: f32,
    height: f32,
}

/// A ray in world space: `origin + t * direction`, `direction` unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraRay {
    /// Where the ray starts (the eye for perspective, a point on the image
    /// plane through `from` for orthographic).
    pub origin: Vec3,
    /// Unit direction.
    pub direction: Vec3,
}

impl Camera {
    /// Builds the camera for an image of `width` × `height` pixels (square
    /// pixels: the horizontal extent follows from the vertical one and the
    /// aspect ratio).
    ///
    /// Errors (as a message naming the key) when `from == to`, `up` is
    /// parallel to the view, anything is not finite, the field of view is
    /// outside (0, π) or the orthographic height is not positive.
    pub fn new(desc: &CameraDesc, width: u32, height: u32) -> Result<Self, String> {
        let finite = desc.from.is_finite() && desc.to.is_finite() && desc.up.is_finite();
        if !finite {
            return Err("from/to/up must be finite".into());
        }
        let forward = (desc.to - desc.from).normalize_or_zero();
        if forward == Vec3::ZERO {
            return Err("from and to are the same point".into());
        }
        let right = forward.cross(desc.up).normalize_or_zero();
        if right == Vec3::ZERO || forward.cross(desc.up).length() < 1e-6 * desc.up.length() {
            return Err("up is parallel to the view direction (to - from)".into());
        }
        let up = right.cross(forward);
        let aspect = width as f32 / height as f32;
        let (half_height, orthographic) = match desc.projection {
            CameraProjection::Perspective { fov_y } => {
                if !(fov_y > 0.0 && fov_y < std::f32::consts::PI) {
                    return Err(format!(
                        "fov = {} degrees: must be in (0, 180)",
                        fov_y.to_degrees()
                    ));
                }
                ((0.5 * fov_y).tan(), false)
            }
            CameraProjection::Orthographic { height } => {
                if !(height > 0.0 && height.is_finite()) {
                    return Err(format!("orthographic height = {height}: must be > 0"));
                }
                (0.5 * height, true)
            }
        };
        Ok(Self {
            origin: desc.from,
            forward,
            right,
            up,
            half_height,
            half_width: half_height * aspect,
            orthographic,
            width: width as f32,
            height: height as f32,
        })
    }

    /// The ray through continuous image position `(px, py)` (see the type's
    /// doc for the coordinates).
    #[inline]
    #[must_use]
    pub fn ray(&self, px: f32, py: f32) -> CameraRay {
        let sx = (2.0 * px / self.width - 1.0) * self.half_width;
        let sy = (1.0 - 2.0 * py / self.height) * self.half_height;
        if self.orthographic {
            CameraRay {
                origin: self.origin + self.right * sx + self.up * sy,
                direction: self.forward,
            }
        } else {
            CameraRay {
                origin: self.origin,
                direction: (self.forward + self.right * sx + self.up * sy).normalize(),
            }
        }
    }

    /// Where world point `p` appears in the image, in continuous pixels
    /// (the inverse of [`Camera::ray`]); `None` behind a perspective camera.
    #[must_use]
    pub fn project(&self, p: Vec3) -> Option<(f32, f32)> {
        let d = p - self.origin;
        let z = d.dot(self.forward);
        let (sx, sy) = if self.orthographic {
            (d.dot(self.right), d.dot(self.up))
        } else {
            if z <= 0.0 {
                return None;
            }
            (d.dot(self.right) / z, d.dot(self.up) / z)
        };
        let px = (sx / self.half_width + 1.0) * 0.5 * self.width;
        let py = (1.0 - sy / self.half_height) * 0.5 * self.height;
        Some((px, py))
    }

    /// World point `p` in view space: its offsets from the camera's origin
    /// along image right, image up and the view direction (world units).
    #[inline]
    pub(crate) fn view_of(&self, p: Vec3) -> Vec3 {
        let d = p - self.origin;
        Vec3::new(d.dot(self.right), d.dot(self.up), d.dot(self.forward))
    }

    /// Whether rays are parallel (orthographic) rather than from one eye.
    pub(crate) fn is_orthographic(&self) -> bool {
        self.orthographic
    }

    /// Half the image width and height on the plane at distance 1
    /// (perspective) or in world units (orthographic).
    pub(crate) fn half_extent(&self) -> (f32, f32) {
        (self.half_width, self.half_height)
    }

    /// Image size in pixels, as floats.
    pub(crate) fn size(&self) -> (f32, f32) {
        (self.width, self.height)
    }

    /// The unit view direction (from `from` toward `to`).
    #[must_use]
    pub fn forward(&self) -> Vec3 {
        self.forward
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn desc(projection: CameraProjection) -> CameraDesc {
        CameraDesc {
            from: Vec3::new(0.0, 1.0, 5.0),
            to: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            projection,
        }
    }

    #[test]
    fn centre_ray_looks_at_the_aim_point_and_row_zero_is_the_top() {
        let fov = 60f32.to_radians();
        let cam = Camera::new(
            &desc(CameraProjection::Perspective { fov_y: fov }),
            200,
            100,
        )
        .unwrap();
        let c = cam.ray(100.0, 50.0);
        assert!((c.direction - Vec3::NEG_Z).length() < 1e-6);
        // Top edge centre: up by half the fov.
        let top = cam.ray(100.0, 0.0).direction;
        assert!((top.y.atan2(-top.z) - 0.5 * fov).abs() < 1e-5);
        // Right edge: image +x is world +x for a camera looking down -Z.
        let right = cam.ray(200.0, 50.0).direction;
        assert!(right.x > 0.0);
        let (px, py) = cam.project(Vec3::new(0.3, 1.2, -1.0)).unwrap();
        let back = cam.ray(px, py).direction;
        assert!(
            (back - (Vec3::new(0.3, 1.2, -1.0) - Vec3::new(0.0, 1.0, 5.0)).normalize()).length()
                < 1e-5
        );
    }

    #[test]
    fn orthographic_rays_are_parallel_and_span_the_height() {
        let cam = Camera::new(
            &desc(CameraProjection::Orthographic { height: 4.0 }),
            100,
            100,
        )
        .unwrap();
        let a = cam.ray(50.0, 0.0);
        let b = cam.ray(50.0, 100.0);
        assert_eq!(a.direction, b.direction);
        assert!((a.origin.y - b.origin.y - 4.0).abs() < 1e-5);
    }

    #[test]
    fn degenerate_cameras_are_errors() {
        let mut d = desc(CameraProjection::Perspective { fov_y: 1.0 });
        d.to = d.from;
        assert!(Camera::new(&d, 10, 10).is_err());
        let mut d = desc(CameraProjection::Perspective { fov_y: 1.0 });
        d.up = Vec3::Z;
        assert!(Camera::new(&d, 10, 10).is_err());
        let d = desc(CameraProjection::Perspective { fov_y: 4.0 });
        assert!(Camera::new(&d, 10, 10).is_err());
    }
}
