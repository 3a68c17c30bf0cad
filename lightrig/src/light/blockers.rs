//! Blockers (Fig. 24: "Apply blockers"; section 2.3, "fake shadows"): soft
//! superellipse cards placed anywhere in space. A point is blocked when the
//! segment from it to the card's source crosses the card's plane inside the
//! card (DECISIONS.md).

use super::placement::{transform_row, Source};
use crate::params::{BlockerParams, BlockerSource};
use glam::{Vec2, Vec3};
use projector::Frame;
use superellipse::Superellipse;
use wide::{f32x8, CmpGt, CmpLe, CmpLt, CmpNe};

/// A compiled blocker card.
#[derive(Clone, Debug)]
pub(super) struct Blocker {
    center: Vec3,
    normal: Vec3,
    card: Frame,
    shape: Superellipse,
    density: f32,
    /// `1 − color`, so the factor is `1 − density · clip · one_minus_color`.
    one_minus_color: Vec3,
    source: Source,
}

impl Blocker {
    /// The card `p` describes, casting from `light_source` unless it has a
    /// source of its own.
    pub(super) fn new(p: &BlockerParams, light_source: Source) -> Result<Self, String> {
        let normal = p.normal.normalize_or_zero();
        if normal == Vec3::ZERO || !normal.is_finite() {
            return Err("the blocker's normal must be non-zero".into());
        }
        let card = Frame::look_at(p.center, p.center + normal, p.up).map_err(|e| e.to_string())?;
        let shape = Superellipse::new(p.width, p.height, p.edges, p.roundness, p.edge_curve)
            .map_err(|e| e.to_string())?;
        let source = match p.source {
            BlockerSource::Light => light_source,
            BlockerSource::Point(o) => Source::Point(o),
            BlockerSource::Direction(d) => {
                let d = d.normalize_or_zero();
                if d == Vec3::ZERO || !d.is_finite() {
                    return Err("the blocker's direction must be non-zero".into());
                }
                Source::Direction(d)
            }
        };
        Ok(Self {
            center: p.center,
            normal,
            card,
            shape,
            density: p.density,
            one_minus_color: Vec3::ONE - p.color,
            source,
        })
    }

    /// The blocker's RGB factor at world point `p`: the segment from `p`
    /// toward the source crosses the card's plane inside the card.
    #[inline]
    pub(super) fn factor(&self, p: Vec3) -> Vec3 {
        let (dir, t_max) = match self.source {
            Source::Point(o) => (o - p, 1.0),
            Source::Direction(d) => (-d, f32::INFINITY),
        };
        let denom = self.normal.dot(dir);
        if denom == 0.0 {
            return Vec3::ONE;
        }
        let t = self.normal.dot(self.center - p) / denom;
        if !(t > 0.0 && t < t_max) {
            return Vec3::ONE;
        }
        let hit = self.card.to_local(p + t * dir);
        let clip = self.shape.clip(Vec2::new(hit.x, hit.y));
        if clip <= 0.0 {
            return Vec3::ONE;
        }
        Vec3::ONE - (self.density * clip) * self.one_minus_color
    }

    /// [`Blocker::factor`] at 8 world points `(px[i], py[i], pz[i])`, the
    /// same arithmetic lane by lane: the RGB factor as three channels.
    #[inline(always)]
    pub(super) fn factor_lanes(&self, px: f32x8, py: f32x8, pz: f32x8) -> [f32x8; 3] {
        let splat = f32x8::splat;
        let (dx, dy, dz, t_max) = match self.source {
            Source::Point(o) => (splat(o.x) - px, splat(o.y) - py, splat(o.z) - pz, 1.0),
            Source::Direction(d) => (splat(-d.x), splat(-d.y), splat(-d.z), f32::INFINITY),
        };
        let n = self.normal;
        let denom = splat(n.x) * dx + splat(n.y) * dy + splat(n.z) * dz;
        let (cx, cy, cz) = (
            splat(self.center.x) - px,
            splat(self.center.y) - py,
            splat(self.center.z) - pz,
        );
        let t = (splat(n.x) * cx + splat(n.y) * cy + splat(n.z) * cz) / denom;
        let crosses = denom.cmp_ne(f32x8::ZERO) & t.cmp_gt(f32x8::ZERO) & t.cmp_lt(splat(t_max));
        // The crossing in the card's frame (`Frame::to_local`'s sums);
        // lanes that do not cross are sent beyond the card.
        let (hx, hy, hz) = (px + t * dx, py + t * dy, pz + t * dz);
        let m = self.card.frame_from_world();
        let far = splat(f32::INFINITY);
        let u = transform_row(&m, 0, hx, hy, hz);
        let v = transform_row(&m, 1, hx, hy, hz);
        let (u, v) = (crosses.blend(u, far), crosses.blend(v, far));
        let clip = f32x8::new(self.shape.clip_lanes(&u.to_array(), &v.to_array()));
        // `Vec3::ONE` unless it crosses with a clip that is not <= 0.
        let applies = crosses & !clip.cmp_le(f32x8::ZERO);
        let dc = splat(self.density) * clip;
        let c = self.one_minus_color;
        [c.x, c.y, c.z].map(|c| applies.blend(f32x8::ONE - dc * splat(c), f32x8::ONE))
    }
}
