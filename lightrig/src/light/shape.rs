//! The light's shape (Fig. 24: "Clip to shape boundary"; section 2.2,
//! appendix A): a soft superellipse on the plane z = 1 of light space,
//! swept into a pyramid, or into a truncated pyramid from a lamp face.

use crate::params::{ShapeParams, SideEdges};
use falloff::EdgeCurve;
use glam::{Vec2, Vec3};
use superellipse::Superellipse;
use wide::{f32x8, CmpLe};

/// The light's section swept into a (possibly truncated) pyramid.
#[derive(Clone, Debug)]
pub(super) struct Shape {
    /// The section on the plane z = 1 (used when there is no lamp face).
    unit: Superellipse,
    /// Lamp face half-sizes (z = 0), light-space units.
    lamp: Vec2,
    lamp_edges: SideEdges,
    slope: Vec2,
    edges: SideEdges,
    shear: Vec2,
    roundness: f32,
    curve: EdgeCurve,
    /// Whether there is a lamp face, so that the radii depend on z.
    pub(super) truncated: bool,
}

impl Shape {
    pub(super) fn new(s: &ShapeParams) -> Result<Self, String> {
        let unit = Superellipse::new(s.width, s.height, s.edges, s.roundness, s.edge_curve)
            .or_else(|e| {
                // A truncated light may have a zero slope (parallel sides);
                // the unit section is then unused.
                if s.lamp_width > 0.0 || s.lamp_height > 0.0 {
                    Superellipse::new(1.0, 1.0, SideEdges::NONE, s.roundness, s.edge_curve)
                } else {
                    Err(e)
                }
            })
            .map_err(|e| e.to_string())?;
        let truncated =
            s.lamp_width > 0.0 || s.lamp_height > 0.0 || s.lamp_edges != SideEdges::default();
        if truncated {
            let outer = |lamp: f32, edge_a: f32, edge_b: f32, slope: f32, e_a: f32, e_b: f32| {
                lamp + edge_a.min(edge_b) > 0.0 || slope + e_a.min(e_b) > 0.0
            };
            let ok_x = outer(
                s.lamp_width,
                s.lamp_edges.left,
                s.lamp_edges.right,
                s.width,
                s.edges.left,
                s.edges.right,
            );
            let ok_y = outer(
                s.lamp_height,
                s.lamp_edges.top,
                s.lamp_edges.bottom,
                s.height,
                s.edges.top,
                s.edges.bottom,
            );
            if !(ok_x && ok_y) {
                return Err("the light's outer shape has zero size".into());
            }
        }
        Ok(Self {
            unit,
            lamp: Vec2::new(s.lamp_width, s.lamp_height),
            lamp_edges: s.lamp_edges,
            slope: Vec2::new(s.width, s.height),
            edges: s.edges,
            shear: s.shear,
            roundness: s.roundness,
            curve: s.edge_curve,
            truncated,
        })
    }

    /// Inner and outer radii at depth `z` in the quadrant of `offset`.
    #[inline]
    fn radii_at(&self, z: f32, offset: Vec2) -> (Vec2, Vec2) {
        let inner = self.lamp + z * self.slope;
        let (lamp_x, slope_x) = if offset.x >= 0.0 {
            (self.lamp_edges.left, self.edges.left)
        } else {
            (self.lamp_edges.right, self.edges.right)
        };
        let (lamp_y, slope_y) = if offset.y >= 0.0 {
            (self.lamp_edges.top, self.edges.top)
        } else {
            (self.lamp_edges.bottom, self.edges.bottom)
        };
        let outer = inner + Vec2::new(lamp_x + z * slope_x, lamp_y + z * slope_y);
        (inner, outer)
    }

    /// The clip factor at light-space point `l`: 0 at or behind the apex.
    #[inline]
    pub(super) fn clip(&self, l: Vec3) -> f32 {
        if l.z <= 0.0 {
            return 0.0;
        }
        if self.truncated {
            self.truncated_clip(l.x, l.y, l.z)
        } else {
            self.unit.clip(Vec2::new(l.x, l.y) / l.z - self.shear)
        }
    }

    /// [`Shape::clip`] at 8 light-space points `(x[i], y[i], z[i])` of a
    /// plain pyramid (not `truncated`), lane by lane the same bits: 0 at or
    /// behind the apex, else the unit section's clip of (x, y) / z − shear.
    /// Lanes behind the apex are sent beyond the outer curve, where the
    /// quick test answers 0 at once.
    #[inline(always)]
    pub(super) fn clip_lanes(&self, x: f32x8, y: f32x8, z: f32x8) -> f32x8 {
        let behind = z.cmp_le(f32x8::ZERO);
        let far = f32x8::splat(f32::INFINITY);
        let wx = behind.blend(far, x / z - f32x8::splat(self.shear.x));
        let wy = behind.blend(far, y / z - f32x8::splat(self.shear.y));
        let clip = f32x8::new(self.unit.clip_lanes(&wx.to_array(), &wy.to_array()));
        behind.blend(f32x8::ZERO, clip)
    }

    /// The clip of a truncated pyramid (a lamp face), whose radii depend on
    /// z, at light-space point `(x, y, z)` (out of line: the common shape
    /// is the plain pyramid; the coordinates apart, so that they travel in
    /// registers).
    #[inline(never)]
    fn truncated_clip(&self, x: f32, y: f32, z: f32) -> f32 {
        let l = Vec3::new(x, y, z);
        let offset = Vec2::new(l.x, l.y) - l.z * self.shear;
        let (inner, outer) = self.radii_at(l.z, offset);
        superellipse::soft_clip(offset.abs(), inner, outer, self.roundness, self.curve)
    }

    /// `(rho, r)` at light-space point `l` (z > 0): rho the distance from
    /// the sheared centre on the plane z = 1 and r the ray parameter of the
    /// outer curve, so that `rho · r` is the centre-to-edge distance in the
    /// same direction and `1 / r` the point's fraction of it.
    #[inline]
    pub(super) fn edge_ratio(&self, l: Vec3) -> (f32, f32) {
        if self.truncated {
            let offset = Vec2::new(l.x, l.y) - l.z * self.shear;
            let (_, outer) = self.radii_at(l.z, offset);
            let a = offset.abs();
            let r = superellipse::ray_param(a.x, a.y, outer.x, outer.y, self.roundness);
            (offset.length() / l.z, r)
        } else {
            let w = Vec2::new(l.x, l.y) / l.z - self.shear;
            (w.length(), self.unit.outer_ray_param(w))
        }
    }

    /// The half-spaces `a · l + c <= 0` of light space that hold the outer
    /// pyramid, outside which the clip is 0: z >= 0, and per side |offset|
    /// within the outer rectangle, `x − z·shear_x <= lamp_out_left +
    /// z·slope_out_left` and so on (the rectangle contains the
    /// superellipse for every roundness).
    pub(super) fn bounds(&self) -> [(Vec3, f32); 5] {
        // Per side: (lamp face, slope) of the outer rectangle.
        let side =
            |lamp: f32, lamp_edge: f32, slope: f32, edge: f32| (lamp + lamp_edge, slope + edge);
        let (lamp, slope) = (self.lamp, self.slope);
        let (le, e) = (self.lamp_edges, self.edges);
        let left = side(lamp.x, le.left, slope.x, e.left);
        let right = side(lamp.x, le.right, slope.x, e.right);
        let top = side(lamp.y, le.top, slope.y, e.top);
        let bottom = side(lamp.y, le.bottom, slope.y, e.bottom);
        let sh = self.shear;
        [
            (-Vec3::Z, 0.0),
            (Vec3::new(1.0, 0.0, -sh.x - left.1), -left.0),
            (Vec3::new(-1.0, 0.0, sh.x - right.1), -right.0),
            (Vec3::new(0.0, 1.0, -sh.y - top.1), -top.0),
            (Vec3::new(0.0, -1.0, sh.y - bottom.1), -bottom.0),
        ]
    }
}
