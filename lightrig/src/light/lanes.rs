//! [`Light::illuminate_lanes`]: the compiled stages at [`LANES`] points at
//! once, stage by stage in the order of the light's stage list, with the
//! arithmetic of [`Light::illuminate_with`] (so the same bits per point),
//! in SIMD registers (`wide::f32x8`: one AVX register, or two SSE2
//! registers in the portable build): the transform into light space, the
//! plain pyramid's clip with the superellipse's quick tests, the blockers,
//! the color, the ultraviolet and the direction run for 8 points per
//! instruction, and so do shadow-map lookups
//! (`shadowmap::DepthMap::visibility_lanes`: the projection, the bias and
//! the filter's taps, the depths read per lane) and the distance falloff
//! (the distances, and beyond L the inverse-square or inverse law:
//! `falloff::DistanceFalloff::factor_lanes`; the clamp inside L and other
//! exponents per lane). The other stages (the truncated pyramid,
//! cuton/cutoff, textures, ray-traced shadows, beam) run per live lane with
//! the scalar code. On x86-64 a copy compiled for AVX2 is chosen at run
//! time when the processor has it; the default build stays portable.

use super::compile::{Light, Stage};
use super::evaluate::{at_point, At, Factor, Illumination};
use super::placement::{transform_row, Source};
pub use super::point_lanes::{PointLanes, LANES};
use super::shadows::Shadow;
use crate::resources::Occluder;
use glam::Vec3;
use std::hint::black_box;
use wide::{f32x8, CmpGt, CmpLe};

/// A bit per lane, lane `i` at bit `i`.
const ALL: u32 = (1 << LANES) - 1;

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
        self.illuminate_lanes_each(p, &[occ; LANES])
    }

    /// [`Light::illuminate_lanes`] with an occluder of its own for each
    /// lane (`occ[i]` answers lane `i`'s ray-traced shadows: e.g. one that
    /// knows the surface each point lies on): lane `i` is bit for bit
    /// `illuminate_with(p.point(i), occ[i])`.
    #[must_use]
    pub fn illuminate_lanes_each<O: Occluder + ?Sized>(
        &self,
        p: &PointLanes,
        occ: &[&O; LANES],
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
        self.lanes(p, &[occ; LANES])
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
        occ: &[&O; LANES],
    ) -> IlluminationLanes {
        self.lanes(p, occ)
    }

    /// [`Light::illuminate_with`] at `LANES` points: each lane does
    /// exactly the scalar code's arithmetic, stage by stage; a lane is dead
    /// once the scalar code would have returned `None` (and its values are
    /// then garbage that nothing reads).
    #[inline(always)]
    fn lanes<O: Occluder + ?Sized>(&self, p: &PointLanes, occ: &[&O; LANES]) -> IlluminationLanes {
        let mut out = IlluminationLanes::default();
        if !self.enabled {
            return out;
        }
        // P1 = transform P to light's coords, in every lane.
        let (px, py, pz) = (f32x8::new(p.x), f32x8::new(p.y), f32x8::new(p.z));
        let m = self.frame.frame_from_world();
        let (lx, ly, lz) = (
            transform_row(&m, 0, px, py, pz),
            transform_row(&m, 1, px, py, pz),
            transform_row(&m, 2, px, py, pz),
        );
        let local = [lx.to_array(), ly.to_array(), lz.to_array()];
        let mut atten = f32x8::ONE;
        let mut color = [f32x8::ONE; 3];
        // Dead lanes, a bit each.
        let mut dead = 0u32;
        for stage in &self.stages {
            match stage {
                Stage::Cut(c) => atten = each_live(atten, dead, &local, |l| c.eval(l.z)),
                Stage::Shape(s) if !s.truncated => atten *= s.clip_lanes(lx, ly, lz),
                Stage::Shape(s) => atten = each_live(atten, dead, &local, |l| s.clip(l)),
                Stage::Falloff(f) => {
                    // Through `black_box`, as in `Stage::factor`: else the
                    // compiler computes the distances before the loop, for
                    // every light, whether it has a falloff or not.
                    let (x, y, z) = black_box((lx, ly, lz));
                    atten *= f.factor_lanes(x, y, z);
                }
                Stage::Beam(b) => {
                    atten = each_live(atten, dead, &local, |l| at_point(l, |l| b.factor(l)));
                }
                Stage::Blocker(b) => {
                    let f = b.factor_lanes(px, py, pz);
                    for (c, f) in color.iter_mut().zip(f) {
                        *c *= f;
                    }
                }
                _ => {
                    let mut a = atten.to_array();
                    let mut c = color.map(f32x8::to_array);
                    if let Stage::Shadow(Shadow::Map(m)) = stage {
                        // A shadow map, looked up in lanes (out of line;
                        // handled here rather than in an arm of its own,
                        // which cost the plain cone 2 instructions per
                        // point in register moves).
                        let f = m.factor_lanes(&p.x, &p.y, &p.z, !dead & ALL);
                        for (c, f) in c.iter_mut().zip(f) {
                            for (c, f) in c.iter_mut().zip(f) {
                                *c *= f;
                            }
                        }
                    } else {
                        // The scalar stage in each live lane.
                        for i in live(dead) {
                            let at = At {
                                world: p.point(i),
                                light: Vec3::new(local[0][i], local[1][i], local[2][i]),
                            };
                            match stage.factor::<false, O>(&at, &self.frame, occ[i]) {
                                Factor::Atten(f) => a[i] *= f,
                                Factor::Color(f) => {
                                    c[0][i] *= f.x;
                                    c[1][i] *= f.y;
                                    c[2][i] *= f.z;
                                }
                            }
                        }
                    }
                    atten = f32x8::new(a);
                    color = c.map(f32x8::new);
                }
            }
            // `Through::stopped_by`'s test, in every lane.
            let [r, g, b] = color;
            dead |= (atten.cmp_le(f32x8::ZERO) | max_element(r, g, b).cmp_le(f32x8::ZERO))
                .move_mask() as u32;
            if dead == ALL {
                return out;
            }
        }
        // The color, the ultraviolet and the direction, in every lane.
        let a = atten;
        let [fr, fg, fb] = color;
        let i = self.emission.base_color();
        let (r, g, b) = (
            f32x8::splat(i.x) * fr * a,
            f32x8::splat(i.y) * fg * a,
            f32x8::splat(i.z) * fb * a,
        );
        let ultraviolet = self.emission.base_ultraviolet();
        out.ultraviolet =
            (f32x8::splat(ultraviolet) * a * (fr + fg + fb) / f32x8::splat(3.0)).to_array();
        // `Emission::is_dark`: `color.max_element() <= 0` (glam's
        // `max_element`, NaN included) and no ultraviolet.
        let mut dark = max_element(r, g, b).cmp_le(f32x8::ZERO).move_mask() as u32;
        if ultraviolet > 0.0 {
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
                // `Source::toward`'s `None` at the apex (or NaN).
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

/// `Vec3::max_element` of `(r[i], g[i], b[i])` in each lane, with its
/// exact treatment of NaN: `max(max(r, g), b)` where `max(a, b)` is `a`
/// when `a > b`, else `b`.
#[inline(always)]
fn max_element(r: f32x8, g: f32x8, b: f32x8) -> f32x8 {
    let m = r.cmp_gt(g).blend(r, g);
    m.cmp_gt(b).blend(m, b)
}

/// `atten` multiplied, in each lane whose bit is clear in `dead`, by
/// `factor` of the lane's light-space point (`local`, per axis then lane).
#[inline(always)]
fn each_live(
    atten: f32x8,
    dead: u32,
    local: &[[f32; LANES]; 3],
    factor: impl Fn(Vec3) -> f32,
) -> f32x8 {
    let mut a = atten.to_array();
    for i in live(dead) {
        a[i] *= factor(Vec3::new(local[0][i], local[1][i], local[2][i]));
    }
    f32x8::new(a)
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
