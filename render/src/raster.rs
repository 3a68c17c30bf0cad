//! Depth maps by rasterization: the shadow pass's fast path.
//!
//! A shadow map stores, per texel, the frame-space depth of the nearest
//! caster on the ray through the texel's centre. Projecting every caster's
//! triangles into the map and keeping the nearest depth at each texel
//! centre (a z-buffer, as the paper's renderer made its maps) finds the same
//! surfaces as tracing those rays, in a fraction of the time: depth is
//! interpolated exactly (1/z is linear in the image of a perspective
//! frame, z in a parallel one), coverage is tested at the texel centre with
//! inclusive edges (a texel on an edge shared by two triangles sees both, so
//! no cracks), and triangles are clipped to the region the rays cover (in
//! front of a perspective apex; beyond 10⁴ units behind a parallel frame's
//! origin, where the traced rays start). Only texels whose centre lies
//! exactly on a silhouette edge can differ from the traced map.

use crate::scene::Scene;
use glam::{Vec2, Vec3};
use projector::{Frame, Projection};
use rayon::prelude::*;

/// Rows per band of the parallel pass.
const BAND: u32 = 16;

/// How far behind a parallel frame's origin the map sees (as the traced
/// rays of the shadow pass).
pub(crate) const PARALLEL_NEAR: f32 = -1e4;

/// A triangle in map space: pixel coordinates (x right, y down, texel
/// centres at integers) for the coverage test, and its plane in frame
/// space (`n · p = c`) for an exact depth at each texel centre.
#[derive(Clone, Copy)]
struct Projected {
    p: [Vec2; 3],
    n: Vec3,
    c: f32,
}

/// Triangles per chunk of [`par_collect`].
const CHUNK: usize = 8192;

/// Outputs gathered in chunks (see [`par_collect`]), addressed by a packed
/// id: chunk index in the high 32 bits, position in the chunk in the low.
/// Kept in chunks rather than concatenated: with a million triangles the
/// copy, and the fresh pages it touches, cost more than the projection.
pub(crate) struct Chunked<T> {
    chunks: Vec<Vec<T>>,
}

impl<T> Chunked<T> {
    /// The item with packed id `id`.
    #[inline]
    pub(crate) fn get(&self, id: u64) -> &T {
        &self.chunks[(id >> 32) as usize][(id & 0xffff_ffff) as usize]
    }

    /// Every item with its packed id, in order.
    pub(crate) fn iter(&self) -> impl Iterator<Item = (u64, &T)> {
        self.chunks.iter().enumerate().flat_map(|(c, chunk)| {
            chunk
                .iter()
                .enumerate()
                .map(move |(j, t)| ((c as u64) << 32 | j as u64, t))
        })
    }
}

/// `f(i, out)` for every `i` in `0..n`, in parallel chunks, each pushing its
/// outputs (any number) to `out`; the outputs in `i` order, so the result
/// does not depend on the thread count. One vector per chunk, not per item.
pub(crate) fn par_collect<T: Send>(n: usize, f: impl Fn(usize, &mut Vec<T>) + Sync) -> Chunked<T> {
    let chunks: Vec<Vec<T>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut out = Vec::with_capacity(CHUNK);
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                f(i, &mut out);
            }
            out
        })
        .collect();
    Chunked { chunks }
}

/// The depths (row-major, `size` × `size`, +inf where nothing is hit) of
/// the objects marked in `casters` seen from `frame`.
pub(crate) fn depth_map(scene: &Scene, frame: &Frame, size: u32, casters: &[bool]) -> Vec<f32> {
    let perspective = frame.projection() == Projection::Perspective;
    let planes = clip_planes(frame, size, perspective);
    // Project every caster triangle, clipped to the region the texels' rays
    // cover (so projected coordinates stay within a few texels of the map).
    let tris: Chunked<Projected> = par_collect(scene.triangle_count(), |i, out| {
        let (v, object) = scene.triangle(i);
        if casters.get(object as usize).copied().unwrap_or(false) {
            let l = [
                frame.to_local(v[0]),
                frame.to_local(v[1]),
                frame.to_local(v[2]),
            ];
            let n = (l[1] - l[0]).cross(l[2] - l[0]);
            let codes = l.map(|p| outcode(p, &planes));
            if n.length_squared() > 0.0 && n.is_finite() && codes[0] & codes[1] & codes[2] == 0 {
                let c = n.dot(l[0]);
                if codes[0] | codes[1] | codes[2] == 0 {
                    // The common case: no clipping.
                    if let Some(p) = project(frame, size, l) {
                        out.push(Projected { p, n, c });
                    }
                } else {
                    let poly = clip(&l, &planes);
                    for k in 1..poly.len().saturating_sub(1) {
                        let tri = [poly[0], poly[k], poly[k + 1]];
                        if let Some(p) = project(frame, size, tri) {
                            out.push(Projected { p, n, c });
                        }
                    }
                }
            }
        }
    });
    // Bin by bands of rows, then rasterize the bands in parallel.
    let bands = size.div_ceil(BAND) as usize;
    let mut bins: Vec<Vec<u64>> = vec![Vec::new(); bands];
    for (i, t) in tris.iter() {
        let (y0, y1) = y_range(t, size);
        if y0 > y1 {
            continue;
        }
        for band in bins
            .iter_mut()
            .take((y1 / BAND) as usize + 1)
            .skip((y0 / BAND) as usize)
        {
            band.push(i);
        }
    }
    let n = size as usize;
    let mut depths = vec![f32::INFINITY; n * n];
    depths
        .par_chunks_mut(n * BAND as usize)
        .zip(bins.par_iter())
        .enumerate()
        .for_each(|(b, (rows, bin))| {
            let row0 = b as u32 * BAND;
            let rows_here = (rows.len() / n) as u32;
            for &i in bin {
                raster(tris.get(i), frame, size, row0, rows_here, rows, perspective);
            }
        });
    depths
}

/// Bit `j` set when `p` lies outside half-space `j` (`a · p + d > 0`) of
/// `planes` (at most 8): a triangle whose three codes share a bit is wholly
/// outside that plane; one whose codes are all 0 needs no clipping.
#[inline]
pub(crate) fn outcode<const N: usize>(p: Vec3, planes: &[(Vec3, f32); N]) -> u8 {
    let mut code = 0;
    for (j, &(a, d)) in planes.iter().enumerate() {
        code |= u8::from(a.dot(p) + d > 0.0) << j;
    }
    code
}

/// `⌊v⌋`, without a libm call (the portable x86-64 baseline has no SSE4.1
/// rounding instruction); exact for |v| < 2³¹, saturating beyond (callers
/// clamp to an image), 0 for NaN.
#[inline]
pub(crate) fn floor(v: f32) -> f32 {
    let t = v as i32 as f32;
    if t > v {
        t - 1.0
    } else {
        t
    }
}

/// `⌈v⌉`, as [`floor`].
#[inline]
pub(crate) fn ceil(v: f32) -> f32 {
    let t = v as i32 as f32;
    if t < v {
        t + 1.0
    } else {
        t
    }
}

/// The rows a projected triangle can cover, clamped to the map.
fn y_range(t: &Projected, size: u32) -> (u32, u32) {
    let lo = t.p[0].y.min(t.p[1].y).min(t.p[2].y);
    let hi = t.p[0].y.max(t.p[1].y).max(t.p[2].y);
    if !(lo.is_finite() && hi.is_finite()) || hi < 0.0 || lo > (size - 1) as f32 {
        return (1, 0);
    }
    (
        ceil(lo).max(0.0) as u32,
        floor(hi).min((size - 1) as f32) as u32,
    )
}

/// The half-spaces `a · p + d <= 0` (frame space) the texels' rays cover:
/// in front of a perspective apex (beyond [`PARALLEL_NEAR`] for a parallel
/// frame), and inside the window grown by a few texels.
fn clip_planes(frame: &Frame, size: u32, perspective: bool) -> [(Vec3, f32); 5] {
    let grow = 1.0 + 8.0 / size as f32;
    let h = frame.half_size() * grow;
    let sh = frame.shear();
    if perspective {
        // x/z − sh.x <= h.x  ⇔  x − (sh.x + h.x) z <= 0, etc.; z >= 1e-7.
        [
            (Vec3::new(0.0, 0.0, -1.0), 1e-7),
            (Vec3::new(1.0, 0.0, -(sh.x + h.x)), 0.0),
            (Vec3::new(-1.0, 0.0, sh.x - h.x), 0.0),
            (Vec3::new(0.0, 1.0, -(sh.y + h.y)), 0.0),
            (Vec3::new(0.0, -1.0, sh.y - h.y), 0.0),
        ]
    } else {
        // x − sh.x z − h.x <= 0, etc.; z >= PARALLEL_NEAR.
        [
            (Vec3::new(0.0, 0.0, -1.0), PARALLEL_NEAR),
            (Vec3::new(1.0, 0.0, -sh.x), -h.x),
            (Vec3::new(-1.0, 0.0, sh.x), -h.x),
            (Vec3::new(0.0, 1.0, -sh.y), -h.y),
            (Vec3::new(0.0, -1.0, sh.y), -h.y),
        ]
    }
}

/// Sutherland-Hodgman: the part of a triangle inside every half-space.
pub(crate) fn clip(tri: &[Vec3; 3], planes: &[(Vec3, f32)]) -> Vec<Vec3> {
    let mut poly: Vec<Vec3> = tri.to_vec();
    for &(a, d) in planes {
        if poly.is_empty() {
            break;
        }
        let dist: Vec<f32> = poly.iter().map(|p| a.dot(*p) + d).collect();
        if dist.iter().all(|&x| x <= 0.0) {
            continue;
        }
        let mut next = Vec::with_capacity(poly.len() + 1);
        for k in 0..poly.len() {
            let j = (k + 1) % poly.len();
            let (pa, pb, da, db) = (poly[k], poly[j], dist[k], dist[j]);
            if da <= 0.0 {
                next.push(pa);
            }
            if (da <= 0.0) != (db <= 0.0) {
                let t = da / (da - db);
                next.push(pa + (pb - pa) * t);
            }
        }
        poly = next;
    }
    poly
}

/// Map-space pixel coordinates of frame-space points (see
/// `shadowmap::DepthMap::pixel_st`: s = (x + 0.5) / size, t = 1 − (y +
/// 0.5) / size).
fn project(frame: &Frame, size: u32, l: [Vec3; 3]) -> Option<[Vec2; 3]> {
    let half = frame.half_size();
    let sz = size as f32;
    let mut p = [Vec2::ZERO; 3];
    for k in 0..3 {
        let window = frame.window_of_local(l[k])?;
        let n = window / half;
        let s = 0.5 - 0.5 * n.x;
        let t = 0.5 + 0.5 * n.y;
        p[k] = Vec2::new(s * sz - 0.5, (1.0 - t) * sz - 0.5);
        if !p[k].is_finite() {
            return None;
        }
    }
    Some(p)
}

/// Writes the triangle's nearer depths into `rows` (rows `row0 ..
/// row0 + rows_here` of the map): coverage at the texel centre from the
/// projected triangle (inclusive edges), depth from the ray through the
/// texel centre meeting the triangle's plane.
fn raster(
    t: &Projected,
    frame: &Frame,
    size: u32,
    row0: u32,
    rows_here: u32,
    rows: &mut [f32],
    perspective: bool,
) {
    let [a, b, c] = t.p;
    let area = (b - a).perp_dot(c - a);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    let inv = 1.0 / area;
    let (y0, y1) = y_range(t, size);
    let y0 = y0.max(row0);
    let y1 = y1.min(row0 + rows_here - 1);
    let lo_x = ceil(a.x.min(b.x).min(c.x)).max(0.0);
    let hi_x = floor(a.x.max(b.x).max(c.x)).min((size - 1) as f32);
    if y0 > y1 || lo_x > hi_x {
        return;
    }
    let half = frame.half_size();
    let shear = frame.shear();
    let n = size as usize;
    let sz = size as f32;
    for y in y0..=y1 {
        let row = &mut rows[(y - row0) as usize * n..][..n];
        let tt = 1.0 - (y as f32 + 0.5) / sz;
        for x in lo_x as u32..=hi_x as u32 {
            let q = Vec2::new(x as f32, y as f32);
            // Barycentric weights, inclusive edges (orientation-free).
            let wa = (b - q).perp_dot(c - q) * inv;
            let wb = (c - q).perp_dot(a - q) * inv;
            let wc = 1.0 - wa - wb;
            if wa < 0.0 || wb < 0.0 || wc < 0.0 {
                continue;
            }
            // The texel centre's ray, as in `DepthMap::pixel_ray_from_depth`.
            let s = (x as f32 + 0.5) / sz;
            let ndc = Vec2::new(1.0 - 2.0 * s, 2.0 * tt - 1.0) * half;
            let depth = if perspective {
                // p = z · (ndc + shear, 1):  n · p = c.
                let den = t.n.dot((ndc + shear).extend(1.0));
                t.c / den
            } else {
                // p = (ndc + shear · z, z).
                let den = t.n.dot(shear.extend(1.0));
                (t.c - t.n.x * ndc.x - t.n.y * ndc.y) / den
            };
            let slot = &mut row[x as usize];
            if depth < *slot && depth.is_finite() {
                *slot = depth;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn floor_and_ceil_match_std(v in -3.0e9f32..3.0e9f32, small in -70_000.0f32..70_000.0f32) {
            for x in [v, small, small.trunc(), small + 0.5] {
                if x.abs() < 2.0e9 {
                    prop_assert_eq!(floor(x), x.floor());
                    prop_assert_eq!(ceil(x), x.ceil());
                } else {
                    // Saturated, but on the right side of every image.
                    prop_assert!(floor(x).signum() == x.signum() && floor(x).abs() >= 2.0e9);
                }
            }
        }

        #[test]
        fn outcodes_mark_the_planes_a_point_is_beyond(x in -5.0f32..5.0, y in -5.0f32..5.0, z in -5.0f32..5.0) {
            let planes = [(Vec3::X, -1.0), (Vec3::NEG_X, -1.0), (Vec3::Z, 0.0)];
            let code = outcode(Vec3::new(x, y, z), &planes);
            prop_assert_eq!(code & 1 != 0, x > 1.0);
            prop_assert_eq!(code & 2 != 0, x < -1.0);
            prop_assert_eq!(code & 4 != 0, z > 0.0);
        }
    }
}
