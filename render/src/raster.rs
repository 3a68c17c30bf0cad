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

use crate::geometry::Geometry;
use glam::{Vec2, Vec3, Vec3A};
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

/// Inputs per chunk of [`par_bin`], at least (more to make about four
/// chunks per thread, or when the bins are many).
const CHUNK: usize = 8192;

/// Bin-table entries (`u32`) that [`par_bin`] allows over all chunks
/// before it makes its chunks longer: 16 MiB.
const MAX_TABLE: usize = 1 << 22;

/// An inclusive rectangle `[x0, y0, x1, y1]` of bins in a row-major grid:
/// the bins an item goes into.
pub(crate) type BinRect = [u16; 4];

/// Items made from consecutive inputs in parallel chunks and binned within
/// each chunk (see [`par_bin`]). Kept in chunks rather than concatenated
/// and binned again: with a million triangles a serial binning pass, the
/// copy and the fresh pages they touch cost more than the projection.
pub(crate) struct Binned<T> {
    chunks: Vec<BinnedChunk<T>>,
}

/// One chunk's items and its own bin table.
struct BinnedChunk<T> {
    items: Vec<T>,
    /// Bin `b`'s items are `items[ids[k]]` for `k` in `offsets[b] ..
    /// offsets[b + 1]`; empty when the chunk has no items.
    offsets: Vec<u32>,
    ids: Vec<u32>,
}

impl<T> Binned<T> {
    /// The items in bin `b`, in input order (chunk by chunk, each in the
    /// order its inputs pushed them).
    #[inline]
    pub(crate) fn bin(&self, b: usize) -> impl Iterator<Item = &T> + '_ {
        self.chunks.iter().flat_map(move |c| {
            let ids = if c.offsets.is_empty() {
                &[][..]
            } else {
                &c.ids[c.offsets[b] as usize..c.offsets[b + 1] as usize]
            };
            ids.iter().map(move |&i| &c.items[i as usize])
        })
    }
}

/// Where the inputs of [`par_bin`] push their items.
pub(crate) struct BinSink<'a, T> {
    items: &'a mut Vec<T>,
    rects: &'a mut Vec<BinRect>,
}

impl<T> BinSink<'_, T> {
    /// Adds `item` to every bin of `rect` (which must lie in the grid).
    #[inline]
    pub(crate) fn push(&mut self, item: T, rect: BinRect) {
        self.items.push(item);
        self.rects.push(rect);
    }
}

/// `f(i, sink)` for every `i` in `0..n`, in parallel chunks, each pushing
/// its outputs (any number, each with the rectangle of bins it belongs to,
/// in a grid of `cols` × `rows` bins) to `sink`; each chunk then bins its
/// own outputs. A bin's items come out in `i` order (and, for one `i`, in
/// push order), so nothing depends on the thread count. One vector per
/// chunk, not per item, and no serial pass.
pub(crate) fn par_bin<T: Send>(
    n: usize,
    cols: usize,
    rows: usize,
    f: impl Fn(usize, &mut BinSink<'_, T>) + Sync,
) -> Binned<T> {
    let bins = cols * rows;
    // A few chunks per thread: a bin's items are then in a few runs (a
    // reader of one bin visits every chunk's table), and the chunks' bin
    // tables stay small.
    let per_thread = n.div_ceil(4 * rayon::current_num_threads().max(1));
    let chunk = CHUNK
        .max(per_thread)
        .max((n as u64 * (bins as u64 + 1) / MAX_TABLE as u64) as usize);
    let chunks: Vec<BinnedChunk<T>> = (0..n.div_ceil(chunk))
        .into_par_iter()
        .map(|c| {
            let mut items = Vec::with_capacity(chunk);
            let mut rects = Vec::with_capacity(chunk);
            let mut sink = BinSink {
                items: &mut items,
                rects: &mut rects,
            };
            for i in c * chunk..((c + 1) * chunk).min(n) {
                f(i, &mut sink);
            }
            if items.is_empty() {
                return BinnedChunk {
                    items,
                    offsets: Vec::new(),
                    ids: Vec::new(),
                };
            }
            // Count, prefix-sum, fill; most items fall in one bin.
            let mut offsets = vec![0u32; bins + 1];
            for r in &rects {
                let [x0, y0, x1, y1] = r.map(usize::from);
                debug_assert!(x1 < cols && y1 < rows);
                if x0 == x1 && y0 == y1 {
                    offsets[y0 * cols + x0 + 1] += 1;
                } else {
                    for y in y0..=y1 {
                        for slot in &mut offsets[y * cols + x0 + 1..=y * cols + x1 + 1] {
                            *slot += 1;
                        }
                    }
                }
            }
            for b in 1..offsets.len() {
                offsets[b] += offsets[b - 1];
            }
            let mut cursor = offsets[..bins].to_vec();
            let mut ids = vec![0u32; offsets[bins] as usize];
            for (j, r) in rects.iter().enumerate() {
                let [x0, y0, x1, y1] = r.map(usize::from);
                for y in y0..=y1 {
                    for slot in &mut cursor[y * cols + x0..=y * cols + x1] {
                        ids[*slot as usize] = j as u32;
                        *slot += 1;
                    }
                }
            }
            BinnedChunk {
                items,
                offsets,
                ids,
            }
        })
        .collect();
    Binned { chunks }
}

/// The depths (row-major, `size` × `size`, +inf where nothing is hit) of
/// the objects marked in `casters` seen from `frame`.
pub(crate) fn depth_map(
    geometry: &Geometry,
    frame: &Frame,
    size: u32,
    casters: &[bool],
) -> Vec<f32> {
    let perspective = frame.projection() == Projection::Perspective;
    let planes = clip_planes(frame, size, perspective);
    // Project every caster triangle, clipped to the region the texels' rays
    // cover (so projected coordinates stay within a few texels of the map).
    let bands = size.div_ceil(BAND) as usize;
    // Only triangles that have some texel centre inside their bounding box
    // (and an area) are kept, as the others would draw nothing, each binned
    // into the bands of rows it reaches. Vertices go in lanes (x, y, z of
    // the three), with the same arithmetic as one at a time.
    let keep = |[xs, ys, zs]: [Vec3A; 3], n: Vec3, c: f32, out: &mut BinSink<'_, Projected>| {
        let Some([px, py]) = project(frame, size, perspective, xs, ys, zs) else {
            return;
        };
        let t = Projected {
            p: [
                Vec2::new(px.x, py.x),
                Vec2::new(px.y, py.y),
                Vec2::new(px.z, py.z),
            ],
            n,
            c,
        };
        let lo = Vec2::new(px.min_element(), py.min_element());
        let hi = Vec2::new(px.max_element(), py.max_element());
        let [a, b, c] = t.p;
        let area = (b - a).perp_dot(c - a);
        if area != 0.0 && area.is_finite() {
            if let Some([_, y0, _, y1]) = texel_box(lo, hi, size) {
                out.push(t, [0, (y0 / BAND) as u16, 0, (y1 / BAND) as u16]);
            }
        }
    };
    let tris: Binned<Projected> = par_bin(geometry.triangle_count(), 1, bands, |i, out| {
        let (v, object) = geometry.triangle(i);
        if !casters.get(object as usize).copied().unwrap_or(false) {
            return;
        }
        let l = [
            frame.to_local(v[0]),
            frame.to_local(v[1]),
            frame.to_local(v[2]),
        ];
        let n = (l[1] - l[0]).cross(l[2] - l[0]);
        if !(n.length_squared() > 0.0 && n.is_finite()) {
            return;
        }
        let lanes = transpose(&l, 0, 1, 2);
        let (outside, inside) = clip_test(lanes, &planes);
        if outside {
            return;
        }
        let c = n.dot(l[0]);
        if inside {
            // The common case: no clipping.
            keep(lanes, n, c, out);
        } else {
            let poly = clip(&l, &planes);
            for k in 1..poly.len().saturating_sub(1) {
                keep(transpose(&poly, 0, k, k + 1), n, c, out);
            }
        }
    });
    // Rasterize the bands in parallel.
    let n = size as usize;
    let mut depths = vec![f32::INFINITY; n * n];
    depths
        .par_chunks_mut(n * BAND as usize)
        .enumerate()
        .for_each(|(b, rows)| {
            let row0 = b as u32 * BAND;
            let rows_here = (rows.len() / n) as u32;
            for t in tris.bin(b) {
                raster(t, frame, size, row0, rows_here, rows, perspective);
            }
        });
    depths
}

/// Bit `j` set when `p` lies outside half-space `j` (`a · p + d > 0`) of
/// `planes` (at most 8): a triangle whose three codes share a bit is wholly
/// outside that plane; one whose codes are all 0 needs no clipping.
#[cfg(test)]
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

/// `[⌈a⌉, ⌈b⌉, ⌊c⌋, ⌊d⌋]`: [`ceil`] and [`floor`] (the same values) of
/// four numbers at once, in SSE2 lanes; one at a time when a lane is out
/// of the exact range of the lanes' conversion (|v| ≥ 2³¹, or NaN).
#[inline]
pub(crate) fn ceil2_floor2([a, b, c, d]: [f32; 4]) -> [f32; 4] {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    {
        use std::arch::x86_64::{
            _mm_add_ps, _mm_and_ps, _mm_cmpeq_epi32, _mm_cmpgt_ps, _mm_cmplt_ps, _mm_cvtepi32_ps,
            _mm_cvttps_epi32, _mm_movemask_epi8, _mm_set1_epi32, _mm_sub_ps,
        };
        let v: std::arch::x86_64::__m128 = glam::Vec4::new(a, b, c, d).into();
        let up: std::arch::x86_64::__m128 = glam::Vec4::new(1.0, 1.0, 0.0, 0.0).into();
        let down: std::arch::x86_64::__m128 = glam::Vec4::new(0.0, 0.0, 1.0, 1.0).into();
        // SAFETY: register-only SSE2 intrinsics, and this build has SSE2
        // (the cfg above; it is part of the x86-64 baseline).
        let r = unsafe {
            let i = _mm_cvttps_epi32(v);
            // The lanes' out-of-range answer is i32::MIN (also the exact
            // answer for −2³¹, which the scalar path gives as well).
            if _mm_movemask_epi8(_mm_cmpeq_epi32(i, _mm_set1_epi32(i32::MIN))) != 0 {
                None
            } else {
                let t = _mm_cvtepi32_ps(i);
                let up = _mm_and_ps(_mm_cmplt_ps(t, v), up);
                let down = _mm_and_ps(_mm_cmpgt_ps(t, v), down);
                Some(_mm_sub_ps(_mm_add_ps(t, up), down))
            }
        };
        if let Some(r) = r {
            return glam::Vec4::from(r).to_array();
        }
    }
    [ceil(a), ceil(b), floor(c), floor(d)]
}

/// The texels (inclusive `[x0, y0, x1, y1]`, clamped to the `size` ×
/// `size` map) whose centres lie in the box `lo ..= hi` (map pixels,
/// finite: [`project`] keeps only finite points), or `None` when there are
/// none.
#[inline]
fn texel_box(lo: Vec2, hi: Vec2, size: u32) -> Option<[u32; 4]> {
    debug_assert!(lo.is_finite() && hi.is_finite());
    let last = (size - 1) as f32;
    if hi.y < 0.0 || lo.y > last {
        return None;
    }
    let [x0, y0, x1, y1] = ceil2_floor2([lo.x, lo.y, hi.x, hi.y]);
    let (x0, x1) = (x0.max(0.0), x1.min(last));
    let (y0, y1) = (y0.max(0.0) as u32, y1.min(last) as u32);
    (x0 <= x1 && y0 <= y1).then_some([x0 as u32, y0, x1 as u32, y1])
}

/// The x, y and z coordinates of `points[a]`, `points[b]`, `points[c]`,
/// each in the lanes of one vector.
#[inline]
pub(crate) fn transpose(points: &[Vec3], a: usize, b: usize, c: usize) -> [Vec3A; 3] {
    let (p, q, r) = (points[a], points[b], points[c]);
    [
        Vec3A::new(p.x, q.x, r.x),
        Vec3A::new(p.y, q.y, r.y),
        Vec3A::new(p.z, q.z, r.z),
    ]
}

/// Whether the triangle with vertex coordinates in lanes `[xs, ys, zs]`
/// (see [`transpose`]) lies wholly outside one of `planes`, and whether it
/// lies inside all of them: for finite points, the same comparisons as
/// [`outcode`] without its zero terms, three vertices at once. `planes`
/// must be laid out as the clip planes of this module and of the camera
/// raster: plane 0 `(0, 0, −1)`, planes 1 and 2 `(±1, 0, a)`, planes 3 and
/// 4 `(0, ±1, a)`.
#[inline]
pub(crate) fn clip_test([xs, ys, zs]: [Vec3A; 3], planes: &[(Vec3, f32); 5]) -> (bool, bool) {
    debug_assert!(planes[0].0.x == 0.0 && planes[0].0.y == 0.0);
    debug_assert!(planes[1].0.y == 0.0 && planes[2].0.y == 0.0);
    debug_assert!(planes[3].0.x == 0.0 && planes[4].0.x == 0.0);
    let [(a0, d0), (a1, d1), (a2, d2), (a3, d3), (a4, d4)] = *planes;
    let zero = Vec3A::ZERO;
    let masks = [
        (zs * a0.z + d0).cmpgt(zero).bitmask(),
        (xs * a1.x + zs * a1.z + d1).cmpgt(zero).bitmask(),
        (xs * a2.x + zs * a2.z + d2).cmpgt(zero).bitmask(),
        (ys * a3.y + zs * a3.z + d3).cmpgt(zero).bitmask(),
        (ys * a4.y + zs * a4.z + d4).cmpgt(zero).bitmask(),
    ];
    (masks.contains(&0b111), masks.iter().all(|&m| m == 0))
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

/// Map-space pixel coordinates (x and y lanes) of three frame-space
/// points given in lanes (see `shadowmap::DepthMap::pixel_st`: s = (x +
/// 0.5) / size, t = 1 − (y + 0.5) / size, and `Frame::window_of_local`);
/// `None` when one is at or behind a perspective apex or not finite.
#[inline]
fn project(
    frame: &Frame,
    size: u32,
    perspective: bool,
    xs: Vec3A,
    ys: Vec3A,
    zs: Vec3A,
) -> Option<[Vec3A; 2]> {
    let half = frame.half_size();
    let shear = frame.shear();
    let sz = size as f32;
    let (wx, wy) = if perspective {
        if zs.cmpgt(Vec3A::ZERO).bitmask() != 0b111 {
            return None;
        }
        (xs / zs - shear.x, ys / zs - shear.y)
    } else {
        (xs - zs * shear.x, ys - zs * shear.y)
    };
    let (nx, ny) = (wx / half.x, wy / half.y);
    let s = 0.5 - 0.5 * nx;
    let t = 0.5 + 0.5 * ny;
    let px = s * sz - 0.5;
    let py = (1.0 - t) * sz - 0.5;
    (px.is_finite() && py.is_finite()).then_some([px, py])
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
    let Some([lo_x, y0, hi_x, y1]) = texel_box(a.min(b).min(c), a.max(b).max(c), size) else {
        return;
    };
    let y0 = y0.max(row0);
    let y1 = y1.min(row0 + rows_here - 1);
    if y0 > y1 {
        return;
    }
    let half = frame.half_size();
    let shear = frame.shear();
    let n = size as usize;
    let sz = size as f32;
    for y in y0..=y1 {
        let row = &mut rows[(y - row0) as usize * n..][..n];
        let tt = 1.0 - (y as f32 + 0.5) / sz;
        for x in lo_x..=hi_x {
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
        fn lanes_round_as_one_at_a_time(a in -3.0e9f32..3.0e9f32, b in -70_000.0f32..70_000.0f32, c in -70_000.0f32..70_000.0f32, d in -3.0e9f32..3.0e9f32) {
            for v in [[a, b, c, d], [b, c.trunc(), b + 0.5, c.trunc()], [-0.5, 0.5, -0.5, 0.5], [f32::NAN, b, c, f32::INFINITY]] {
                let got = ceil2_floor2(v);
                let want = [ceil(v[0]), ceil(v[1]), floor(v[2]), floor(v[3])];
                prop_assert_eq!(got.map(f32::to_bits), want.map(f32::to_bits));
            }
        }

        #[test]
        fn the_lane_clip_test_is_the_outcodes(p in proptest::array::uniform9(-5.0f32..5.0), g in 0.1f32..3.0, s in -1.0f32..1.0) {
            let tri = [Vec3::new(p[0], p[1], p[2]), Vec3::new(p[3], p[4], p[5]), Vec3::new(p[6], p[7], p[8])];
            // The camera raster's planes (perspective and orthographic) and
            // the shadow maps' (perspective and parallel, sheared).
            let sets = [
                [(Vec3::NEG_Z, 1e-7), (Vec3::new(1.0, 0.0, -g), 0.0), (Vec3::new(-1.0, 0.0, -g), 0.0), (Vec3::new(0.0, 1.0, -g), 0.0), (Vec3::new(0.0, -1.0, -g), 0.0)],
                [(Vec3::NEG_Z, 0.0), (Vec3::X, -g), (Vec3::NEG_X, -g), (Vec3::Y, -g), (Vec3::NEG_Y, -g)],
                [(Vec3::NEG_Z, 1e-7), (Vec3::new(1.0, 0.0, -(s + g)), 0.0), (Vec3::new(-1.0, 0.0, s - g), 0.0), (Vec3::new(0.0, 1.0, -(s + g)), 0.0), (Vec3::new(0.0, -1.0, s - g), 0.0)],
                [(Vec3::NEG_Z, PARALLEL_NEAR), (Vec3::new(1.0, 0.0, -s), -g), (Vec3::new(-1.0, 0.0, s), -g), (Vec3::new(0.0, 1.0, -s), -g), (Vec3::new(0.0, -1.0, s), -g)],
            ];
            for planes in &sets {
                let codes = tri.map(|q| outcode(q, planes));
                let want = (codes[0] & codes[1] & codes[2] != 0, codes[0] | codes[1] | codes[2] == 0);
                prop_assert_eq!(clip_test(transpose(&tri, 0, 1, 2), planes), want);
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
