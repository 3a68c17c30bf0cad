//! [`Light::illuminate_lanes`]: the compiled stages at [`LANES`] points at
//! once, stage by stage, with the arithmetic of [`Light::illuminate_with`]
//! (so the same bits per point), in SIMD registers (`wide::f32x8`: one AVX
//! register, or two SSE2 registers in the portable build): the transform
//! into light space, the superellipse's quick tests, the color, the
//! ultraviolet and the direction run for 8 points per instruction. The
//! rare or table-driven stages (the clip's soft edge, blockers, textures,
//! shadows, cuton/cutoff, falloff, beam) run per live lane with the scalar
//! code. On x86-64 a copy compiled for AVX2 is chosen at run time when the
//! processor has it; the default build stays portable.

use super::{falloff_factor, Blocker, Illumination, Light, Source};
use crate::resources::Occluder;
use glam::Vec3;
use wide::{f32x8, CmpGt, CmpLe, CmpLt, CmpNe};

/// The number of points [`Light::illuminate_lanes`] evaluates together (the
/// lanes of [`superellipse::Superellipse::clip_lanes`]).
pub const LANES: usize = superellipse::LANES;

/// A bit per lane, lane `i` at bit `i`.
const ALL: u32 = (1 << LANES) - 1;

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

/// What a light delivers at [`LANES`] points ([`Light::illuminate_lanes`]),
/// structure of arrays: lane `i` is lit when bit `i` of `lit` is set, and
/// then its fields are [`Illumination`]'s; an unlit lane's fields are
/// unspecified.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct IlluminationLanes {
    /// Bit `i` set when lane `i` receives light (where
    /// [`Light::illuminate_with`] gives `Some`).
    pub lit: u32,
    /// Linear RGB arriving, per channel then lane (`color[c][i]`).
    pub color: [[f32; LANES]; 3],
    /// The ultraviolet channel arriving, per lane.
    pub ultraviolet: [f32; LANES],
    /// Unit vector toward the light, per axis then lane.
    pub to_light: [[f32; LANES]; 3],
    /// World distance to the light (`f32::INFINITY` for parallel rays).
    pub distance: [f32; LANES],
}

impl IlluminationLanes {
    /// Lane `i` as [`Light::illuminate_with`] gives it: `None` when unlit.
    #[inline]
    #[must_use]
    pub fn get(&self, i: usize) -> Option<Illumination> {
        (self.lit >> i & 1 == 1).then(|| Illumination {
            color: Vec3::new(self.color[0][i], self.color[1][i], self.color[2][i]),
            ultraviolet: self.ultraviolet[i],
            to_light: Vec3::new(
                self.to_light[0][i],
                self.to_light[1][i],
                self.to_light[2][i],
            ),
            distance: self.distance[i],
        })
    }
}

impl Light {
    /// [`Light::illuminate_with`] at the [`LANES`] points of `p` at once:
    /// the same value per lane, bit for bit (property-tested in
    /// `tests/lanes.rs`, in both builds), at a fraction of the cost per
    /// point for the stages that run in SIMD lanes.
    #[must_use]
    pub fn illuminate_lanes<O: Occluder + ?Sized>(
        &self,
        p: &PointLanes,
        occ: &O,
    ) -> IlluminationLanes {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2 (checked just above).
            return unsafe { self.lanes_avx2(p, occ) };
        }
        self.lanes(p, occ)
    }

    /// [`Light::illuminate_with`] at every point of `points`, into `out`
    /// (`out[i]` for `points[i]`; the rest of `out` is left alone), through
    /// [`Light::illuminate_lanes`]: the same values.
    ///
    /// # Panics
    /// When `out` is shorter than `points`.
    pub fn illuminate_many<O: Occluder + ?Sized>(
        &self,
        points: &[Vec3],
        occ: &O,
        out: &mut [Option<Illumination>],
    ) {
        assert!(
            out.len() >= points.len(),
            "illuminate_many: `out` is too short"
        );
        for (chunk, out) in points.chunks(LANES).zip(out.chunks_mut(LANES)) {
            let lit = self.illuminate_lanes(&PointLanes::from_points(chunk), occ);
            for (i, o) in out[..chunk.len()].iter_mut().enumerate() {
                *o = lit.get(i);
            }
        }
    }

    /// [`Light::illuminate_lanes`] compiled for the baseline instruction
    /// set only, whatever the processor (for tests of that build).
    #[doc(hidden)]
    #[must_use]
    pub fn illuminate_lanes_portable<O: Occluder + ?Sized>(
        &self,
        p: &PointLanes,
        occ: &O,
    ) -> IlluminationLanes {
        self.lanes(p, occ)
    }

    /// [`Light::lanes`] compiled for AVX2.
    ///
    /// # Safety
    /// The processor must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn lanes_avx2<O: Occluder + ?Sized>(
        &self,
        p: &PointLanes,
        occ: &O,
    ) -> IlluminationLanes {
        self.lanes(p, occ)
    }

    /// The stages of [`Light::evaluate`] (without fog) at `LANES` points.
    /// Each lane does exactly the scalar code's arithmetic; a lane is dead
    /// once the scalar code would have returned `None` (and its values are
    /// then garbage that nothing reads).
    #[inline(always)]
    fn lanes<O: Occluder + ?Sized>(&self, p: &PointLanes, occ: &O) -> IlluminationLanes {
        let mut out = IlluminationLanes::default();
        if !self.enabled {
            return out;
        }
        let k = &self.kernel;
        let (px, py, pz) = (f32x8::new(p.x), f32x8::new(p.y), f32x8::new(p.z));
        let m = self.frame.frame_from_world();
        let (lxv, lyv, lzv) = (
            transform_row(&m, 0, px, py, pz),
            transform_row(&m, 1, px, py, pz),
            transform_row(&m, 2, px, py, pz),
        );
        let (lx, ly, lz) = (lxv.to_array(), lyv.to_array(), lzv.to_array());
        let local = |i: usize| Vec3::new(lx[i], ly[i], lz[i]);
        let mut atten = f32x8::ONE;
        // Dead lanes, a bit each.
        let mut dead = 0u32;
        let dead_where = |a: f32x8| a.cmp_le(f32x8::ZERO).move_mask() as u32;
        if let Some(c) = &k.cut {
            atten = f32x8::new(std::array::from_fn(|i| c.eval(lz[i])));
            dead = dead_where(atten);
            if dead == ALL {
                return out;
            }
        }
        if let Some(s) = &self.shape {
            let clip = if s.truncated {
                let mut a = atten.to_array();
                for i in live(dead) {
                    a[i] = s.clip(local(i));
                }
                f32x8::new(a)
            } else {
                // `Shape::clip`: 0 at or behind the apex, else the unit
                // section's clip of (x, y) / z − shear. Lanes behind the
                // apex are sent beyond the outer curve, where the quick
                // test answers 0 at once.
                let behind = lzv.cmp_le(f32x8::ZERO);
                let far = f32x8::splat(f32::INFINITY);
                let wx = behind.blend(far, lxv / lzv - f32x8::splat(s.shear.x));
                let wy = behind.blend(far, lyv / lzv - f32x8::splat(s.shear.y));
                let clip = f32x8::new(s.unit.clip_lanes(&wx.to_array(), &wy.to_array()));
                behind.blend(f32x8::ZERO, clip)
            };
            atten *= clip;
            dead |= dead_where(atten);
            if dead == ALL {
                return out;
            }
        }
        let mut filter = [f32x8::ONE; 3];
        for b in &self.blockers {
            let f = b.factor_lanes(px, py, pz);
            for (c, f) in filter.iter_mut().zip(f) {
                *c *= f;
            }
            dead |= max_element(filter[0], filter[1], filter[2])
                .cmp_le(f32x8::ZERO)
                .move_mask() as u32;
            if dead == ALL {
                return out;
            }
        }
        let mut filter = filter.map(f32x8::to_array);
        if !k.middle.is_empty() {
            let mut a = atten.to_array();
            for i in live(dead) {
                let f = Vec3::new(filter[0][i], filter[1][i], filter[2][i]);
                match self.middle_outlined(p.point(i), occ, a[i], f) {
                    Some((ai, f)) => {
                        a[i] = ai;
                        (filter[0][i], filter[1][i], filter[2][i]) = (f.x, f.y, f.z);
                    }
                    None => dead |= 1 << i,
                }
            }
            atten = f32x8::new(a);
        }
        if k.falloff.is_some() || k.beam.is_some() {
            let mut a = atten.to_array();
            for i in live(dead) {
                if let Some(f) = &k.falloff {
                    a[i] *= falloff_factor(f, self.falloff_distance(local(i)));
                    if a[i] <= 0.0 {
                        dead |= 1 << i;
                        continue;
                    }
                }
                if let Some(n) = k.beam {
                    a[i] *= self.beam_factor_outlined(local(i), n);
                    if a[i] <= 0.0 {
                        dead |= 1 << i;
                    }
                }
            }
            atten = f32x8::new(a);
        }
        if dead == ALL {
            return out;
        }
        // The color, the ultraviolet and the direction, in every lane.
        let a = atten;
        let [fr, fg, fb] = filter.map(f32x8::new);
        let i = self.intensity;
        let (r, g, b) = (
            f32x8::splat(i.x) * fr * a,
            f32x8::splat(i.y) * fg * a,
            f32x8::splat(i.z) * fb * a,
        );
        out.ultraviolet =
            (f32x8::splat(self.ultraviolet) * a * (fr + fg + fb) / f32x8::splat(3.0)).to_array();
        // `color.max_element() <= 0` (glam's `max_element`, NaN included).
        let mut dark = max_element(r, g, b).cmp_le(f32x8::ZERO).move_mask() as u32;
        let no_ultraviolet = self.ultraviolet <= 0.0;
        if !no_ultraviolet {
            dark = 0;
        }
        out.color = [r.to_array(), g.to_array(), b.to_array()];
        let reached = match self.rays {
            Source::Point(apex) => {
                let dx = f32x8::splat(apex.x) - px;
                let dy = f32x8::splat(apex.y) - py;
                let dz = f32x8::splat(apex.z) - pz;
                let d = (dx * dx + dy * dy + dz * dz).sqrt();
                out.to_light = [
                    (dx / d).to_array(),
                    (dy / d).to_array(),
                    (dz / d).to_array(),
                ];
                out.distance = d.to_array();
                // `Light::direction`'s `None` at the apex (or NaN).
                d.cmp_gt(f32x8::ZERO).move_mask() as u32
            }
            Source::Direction(dir) => {
                out.to_light = [[-dir.x; LANES], [-dir.y; LANES], [-dir.z; LANES]];
                out.distance = [f32::INFINITY; LANES];
                ALL
            }
        };
        out.lit = !dead & !dark & reached & ALL;
        out
    }
}

impl Light {
    /// [`Light::middle_stages`] out of line, for the lanes that reach them.
    #[inline(never)]
    fn middle_outlined<O: Occluder + ?Sized>(
        &self,
        p: Vec3,
        occ: &O,
        atten: f32,
        filter: Vec3,
    ) -> Option<(f32, Vec3)> {
        self.middle_stages::<false, O>(p, occ, atten, filter)
    }
}

impl Blocker {
    /// [`Blocker::factor`] at 8 world points `(px[i], py[i], pz[i])`, the
    /// same arithmetic lane by lane: the RGB factor as three channels.
    #[inline(always)]
    fn factor_lanes(&self, px: f32x8, py: f32x8, pz: f32x8) -> [f32x8; 3] {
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

/// Row `row` (0, 1, 2: x, y, z) of `m.transform_point3(p)` at 8 points
/// `(x[i], y[i], z[i])`: glam's sums in glam's order, so the same bits.
#[inline(always)]
fn transform_row(m: &glam::Affine3A, row: usize, x: f32x8, y: f32x8, z: f32x8) -> f32x8 {
    let c = m.matrix3;
    let splat = f32x8::splat;
    splat(c.x_axis[row]) * x
        + splat(c.y_axis[row]) * y
        + splat(c.z_axis[row]) * z
        + splat(m.translation[row])
}

/// `Vec3::max_element` of `(r[i], g[i], b[i])` in each lane, with its
/// exact treatment of NaN: `max(max(r, g), b)` where `max(a, b)` is `a`
/// when `a > b`, else `b`.
#[inline(always)]
fn max_element(r: f32x8, g: f32x8, b: f32x8) -> f32x8 {
    let m = r.cmp_gt(g).blend(r, g);
    m.cmp_gt(b).blend(m, b)
}

/// The lanes whose bit is clear in `dead`, in order.
#[inline(always)]
fn live(dead: u32) -> impl Iterator<Item = usize> {
    let mut bits = !dead & ALL;
    std::iter::from_fn(move || {
        (bits != 0).then(|| {
            let i = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            i
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lanes' `max_element` is glam's, NaN and signed zeros included.
    #[test]
    fn max_element_is_glams() {
        let values = [
            f32::NAN,
            -1.0,
            -0.0,
            0.0,
            1.0,
            2.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ];
        let mut triples = Vec::new();
        for &a in &values {
            for &b in &values {
                for &c in &values {
                    triples.push(Vec3::new(a, b, c));
                }
            }
        }
        for chunk in triples.chunks(LANES) {
            let lanes = |f: fn(&Vec3) -> f32| f32x8::new(std::array::from_fn(|i| f(&chunk[i])));
            let m = max_element(lanes(|v| v.x), lanes(|v| v.y), lanes(|v| v.z)).to_array();
            for (v, m) in chunk.iter().zip(m) {
                assert_eq!(v.max_element().to_bits(), m.to_bits(), "{v}");
            }
        }
    }
}
