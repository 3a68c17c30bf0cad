//! Coherent ray packets through the scene's obvhs BVH2: up to
//! [`PACKET_SIZE`] rays (best: from a small block of neighbouring pixels, or
//! shadow rays from neighbouring points toward one light) traverse the tree
//! together. Each node's box is tested against every ray of the packet at
//! once (the lanes of an `[f32; N]` that the compiler turns into SSE2, or
//! AVX in the copy chosen at run time, as [`Geometry::intersect`](crate::Geometry::intersect) does), the
//! packet descends while any of its active rays hits, and each leaf's
//! triangles are tested against the active rays in the same lanes. Where
//! only a few rays of a packet are left in a subtree (deep in a fine mesh,
//! where neighbouring rays part), each finishes it alone by the same rules,
//! which costs fewer instructions than mostly idle lanes.
//!
//! **Same hits as single rays.** The triangle test is obvhs's
//! `RtTriangle::intersect` written out lane by lane with the same operations
//! in the same order (glam's `cross` and `dot` as glam computes them, no
//! fused multiply-add), so every ray gets the same `t`, bit for bit, for
//! every triangle; the box test is obvhs's `Aabb::intersect_ray`, lane by
//! lane. Closest hit: the packet keeps, per ray, the smallest `t` found
//! (over `[t_min, t_max]`, as `Geometry::intersect`), and enters a box when the
//! ray's entry distance is at most that `t` plus 1/1024 of it (obvhs: when
//! it is strictly less than `t`), so it finds the smallest `t` over every
//! triangle the single ray could reach, and more. Two cases are then traced
//! again alone by [`Geometry::intersect`](crate::Geometry::intersect), which gives exactly its answer:
//! - a tie, where a ray meets two triangles at exactly the same `t` (a
//!   shared edge, coincident faces): the single ray keeps whichever its
//!   traversal order reaches first, and the packet's order differs;
//! - an early hit, whose `t` lies (by rounding) before the entry distance of
//!   its own leaf's box (a hit on a box face: floors, walls), when another
//!   triangle's `t` lies between the two: the single ray may have found that
//!   one first and then passed the box by, depending on its order too.
//!
//! Otherwise the single ray finds the same triangle: every box on the way
//! to it starts no later than its `t`, or nothing the single ray could have
//! found first lies before the box. Occlusion: a ray is occluded when
//! some kept triangle gives `t < t_max`; the packet searches the same boxes
//! (entry `< t_max`) as the single ray, so the answer is the same.
//!
//! What is left is a triangle whose `t` lies before its box's entry by more
//! than 1/1024 of `t`, which rounding does not produce on any hit that is
//! not almost parallel to the triangle. `render/tests/packet.rs` and the
//! rays example (every one of the 2,073,600 camera and shadow rays of the
//! peers' scene, both meshes) found no ray where a packet differs.

use crate::scene::{Hit, Scene};
use glam::Vec3;
use obvhs::bvh2::node::Bvh2Node;
use obvhs::bvh2::Bvh2;
use obvhs::ray::Ray;
use obvhs::rt_triangle::RtTriangle;
use std::mem::MaybeUninit;

/// Rays per packet (lanes) of [`Scene::intersect_packet`] and
/// [`Scene::occluded_packet`]: longer slices are traced in consecutive
/// packets of this many rays.
pub const PACKET_SIZE: usize = 16;

/// One ray of a packet: `origin + t · direction`, `t` in `[t_min, t_max]`
/// (world units; `direction` unit length and finite, `origin` finite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PacketRay {
    /// Ray origin, world space.
    pub origin: Vec3,
    /// Unit direction, world space.
    pub direction: Vec3,
    /// Smallest accepted distance (world units, usually 0). Ignored by
    /// [`Scene::occluded_packet`], which uses 0 as `occluded_masked` does.
    pub t_min: f32,
    /// Largest distance (world units, may be infinite); a ray with
    /// `t_max <= t_min` hits nothing.
    pub t_max: f32,
}

/// Deepest tree the packet stack covers; a deeper tree (not built by
/// obvhs's presets on any mesh seen) is traced by single rays, as is a
/// packet that would overflow the stack after all.
const STACK: usize = 256;

/// A traversal stack of at most [`STACK`] entries, without initializing
/// the array up front.
struct Stack<T: Copy> {
    items: [MaybeUninit<T>; STACK],
    len: usize,
}

impl<T: Copy> Stack<T> {
    #[inline(always)]
    fn new() -> Self {
        Self {
            items: [MaybeUninit::uninit(); STACK],
            len: 0,
        }
    }

    /// Pushes `item`; false (and nothing pushed) when full.
    #[inline(always)]
    fn push(&mut self, item: T) -> bool {
        if self.len == STACK {
            return false;
        }
        self.items[self.len].write(item);
        self.len += 1;
        true
    }

    /// The last pushed entry, or `None` when empty.
    #[inline(always)]
    fn pop(&mut self) -> Option<T> {
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        // SAFETY: every entry below `len` was written by `push`.
        Some(unsafe { self.items[self.len].assume_init() })
    }
}

/// The rays of a packet, one lane each (structure of arrays).
struct Lanes<const N: usize> {
    ox: [f32; N],
    oy: [f32; N],
    oz: [f32; N],
    dx: [f32; N],
    dy: [f32; N],
    dz: [f32; N],
    ix: [f32; N],
    iy: [f32; N],
    iz: [f32; N],
    t_min: [f32; N],
}

impl<const N: usize> Lanes<N> {
    /// Lanes from up to `N` rays; lanes past the end repeat ray 0 (their
    /// results are never read). Inverse directions are obvhs's
    /// (`Ray::new`, `safe_inverse`), so the box tests are its own.
    #[inline(always)]
    fn new(rays: &[PacketRay], t_min_zero: bool) -> Self {
        let mut l = Lanes {
            ox: [0.0; N],
            oy: [0.0; N],
            oz: [0.0; N],
            dx: [0.0; N],
            dy: [0.0; N],
            dz: [0.0; N],
            ix: [0.0; N],
            iy: [0.0; N],
            iz: [0.0; N],
            t_min: [0.0; N],
        };
        for i in 0..N {
            let r = rays.get(i).unwrap_or(&rays[0]);
            let t_min = if t_min_zero { 0.0 } else { r.t_min };
            let ray = Ray::new(r.origin.into(), r.direction.into(), t_min, r.t_max);
            l.ox[i] = ray.origin.x;
            l.oy[i] = ray.origin.y;
            l.oz[i] = ray.origin.z;
            l.dx[i] = ray.direction.x;
            l.dy[i] = ray.direction.y;
            l.dz[i] = ray.direction.z;
            l.ix[i] = ray.inv_direction.x;
            l.iy[i] = ray.inv_direction.y;
            l.iz[i] = ray.inv_direction.z;
            l.t_min[i] = t_min;
        }
        l
    }
}

/// obvhs's `Aabb::intersect_ray` in every lane: the entry distance (or
/// infinity on a miss), and the mask of lanes whose entry is `<= t_max`
/// (`INCLUSIVE`) or `< t_max`.
#[inline(always)]
fn boxes<const N: usize, const INCLUSIVE: bool>(
    node: &Bvh2Node,
    l: &Lanes<N>,
    t_max: &[f32; N],
) -> ([f32; N], u32) {
    let (lo, hi) = (node.aabb.min, node.aabb.max);
    let mut near = [0.0f32; N];
    let mut hit = [false; N];
    for i in 0..N {
        let x1 = (lo.x - l.ox[i]) * l.ix[i];
        let x2 = (hi.x - l.ox[i]) * l.ix[i];
        let y1 = (lo.y - l.oy[i]) * l.iy[i];
        let y2 = (hi.y - l.oy[i]) * l.iy[i];
        let z1 = (lo.z - l.oz[i]) * l.iz[i];
        let z2 = (hi.z - l.oz[i]) * l.iz[i];
        let n = max_f(max_f(min_f(x1, x2), min_f(y1, y2)), min_f(z1, z2));
        let f = min_f(min_f(max_f(x1, x2), max_f(y1, y2)), max_f(z1, z2));
        let within = if INCLUSIVE {
            n <= t_max[i]
        } else {
            n < t_max[i]
        };
        hit[i] = (f >= n) & (f >= 0.0) & within;
        near[i] = if (f >= n) & (f >= 0.0) {
            n
        } else {
            f32::INFINITY
        };
    }
    (near, bits(&hit))
}

/// `a.min(b)` without NaN handling (none can occur in the slab test: the
/// inverse direction is finite): one `minps`.
#[inline(always)]
fn min_f(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// `a.max(b)` without NaN handling (as [`min_f`]).
#[inline(always)]
fn max_f(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

/// The lanes that are `true`, as bits (`N` a multiple of 4).
#[inline(always)]
fn bits<const N: usize>(b: &[bool; N]) -> u32 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{__m128i, _mm_castsi128_ps, _mm_loadu_si128, _mm_movemask_ps};
        // All ones or zeros per lane, then the sign bits four at a time
        // (the compiler keeps the comparisons' masks and drops the bools).
        let mut wide = [0i32; N];
        for i in 0..N {
            wide[i] = -i32::from(b[i]);
        }
        let mut m = 0u32;
        for k in 0..N / 4 {
            // SAFETY: lanes 4k..4k+4 lie inside `wide`; SSE2 is part of
            // x86_64.
            let v = unsafe { _mm_loadu_si128(wide.as_ptr().add(4 * k).cast::<__m128i>()) };
            m |= (unsafe { _mm_movemask_ps(_mm_castsi128_ps(v)) } as u32) << (4 * k);
        }
        m
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let mut m = 0u32;
        for (i, &x) in b.iter().enumerate() {
            m |= u32::from(x) << i;
        }
        m
    }
}

/// obvhs's `RtTriangle::intersect` in every lane, operation for operation
/// (glam's cross: `a.y·b.z − b.y·a.z`, ...; dot: `(x·x' + y·y') + z·z'`):
/// `t` where the lane's ray meets the triangle within `[t_min, t_max]`,
/// infinity elsewhere.
#[inline(always)]
fn triangle<const N: usize>(tri: &RtTriangle, l: &Lanes<N>, t_max: &[f32; N]) -> [f32; N] {
    let mut out = [f32::INFINITY; N];
    for i in 0..N {
        let cx = tri.v0.x - l.ox[i];
        let cy = tri.v0.y - l.oy[i];
        let cz = tri.v0.z - l.oz[i];
        let (dx, dy, dz) = (l.dx[i], l.dy[i], l.dz[i]);
        // r = d × c
        let rx = dy * cz - cy * dz;
        let ry = dz * cx - cz * dx;
        let rz = dx * cy - cx * dy;
        let inv_det = 1.0 / (tri.ng.x * dx + tri.ng.y * dy + tri.ng.z * dz);
        let u = (rx * tri.e2.x + ry * tri.e2.y + rz * tri.e2.z) * inv_det;
        let v = (rx * tri.e1.x + ry * tri.e1.y + rz * tri.e1.z) * inv_det;
        let w = 1.0 - u - v;
        let signs = u.to_bits() | v.to_bits() | w.to_bits();
        let valid = (inv_det != 0.0) & (signs & 0x8000_0000 == 0);
        let t = (tri.ng.x * cx + tri.ng.y * cy + tri.ng.z * cz) * inv_det;
        out[i] = if valid & (t >= l.t_min[i]) & (t <= t_max[i]) {
            t
        } else {
            f32::INFINITY
        };
    }
    out
}

/// The same test through obvhs's own code, ray by ray: used when glam is
/// compiled with fused multiply-add (`target-feature=+fma`), whose fused
/// `cross` the lane code above does not reproduce.
#[cfg(target_feature = "fma")]
#[inline(always)]
fn triangle_obvhs<const N: usize>(tri: &RtTriangle, l: &Lanes<N>, t_max: &[f32; N]) -> [f32; N] {
    let mut out = [f32::INFINITY; N];
    for i in 0..N {
        let ray = Ray {
            origin: glam::Vec3A::new(l.ox[i], l.oy[i], l.oz[i]),
            direction: glam::Vec3A::new(l.dx[i], l.dy[i], l.dz[i]),
            inv_direction: glam::Vec3A::new(l.ix[i], l.iy[i], l.iz[i]),
            tmin: l.t_min[i],
            tmax: t_max[i],
        };
        out[i] = tri.intersect(&ray);
    }
    out
}

#[inline(always)]
fn tri_test<const N: usize>(tri: &RtTriangle, l: &Lanes<N>, t_max: &[f32; N]) -> [f32; N] {
    #[cfg(target_feature = "fma")]
    {
        triangle_obvhs(tri, l, t_max)
    }
    #[cfg(not(target_feature = "fma"))]
    {
        triangle(tri, l, t_max)
    }
}

/// Per-lane closest-hit state.
struct Best<const N: usize> {
    t: [f32; N],
    id: [u32; N],
    /// How far a box may start and still be entered: `t` plus
    /// [`MARGIN`] of it.
    limit: [f32; N],
    /// The entry distance of the best triangle's leaf box.
    entry: [f32; N],
    /// The smallest `t` of the other triangles met (up to `limit`).
    second: [f32; N],
    /// Lanes whose best `t` was met by a second triangle.
    tie: u32,
}

/// The relative margin past a lane's best `t` within which boxes are still
/// entered (1/1024): rounding puts a triangle's `t` a few ulps before its
/// box's entry distance at worst (where the hit lies on the box's face), and
/// such a triangle must still be found to see whether the single ray would
/// have missed it.
const MARGIN: f32 = 1.0 / 1024.0;

/// `t` grown by [`MARGIN`] (infinity stays infinite).
#[inline(always)]
fn limit_of(t: f32) -> f32 {
    t + t.abs() * MARGIN
}

/// Tests a leaf's triangles against the lanes in `mask`; `entry` is each
/// lane's entry distance into the leaf's box.
#[inline(always)]
fn leaf_closest<const N: usize>(
    node: &Bvh2Node,
    entry: &[f32; N],
    tris: &[RtTriangle],
    l: &Lanes<N>,
    mask: u32,
    best: &mut Best<N>,
) {
    let first = node.first_index as usize;
    let count = node.prim_count as usize;
    let mut any = false;
    for (k, tri) in tris[first..first + count].iter().enumerate() {
        let id = (first + k) as u32;
        // Up to the limit, to see the runners-up too (a triangle's `t`
        // does not depend on the interval).
        let t = tri_test(tri, l, &best.limit);
        let mut closer = [false; N];
        let mut equal = [false; N];
        for i in 0..N {
            let on = (mask >> i) & 1 != 0;
            let found = best.id[i] != u32::MAX;
            closer[i] = on & (t[i] < best.t[i]);
            equal[i] = on & (t[i] == best.t[i]) & found;
            let runner_up = if closer[i] {
                if found {
                    best.t[i]
                } else {
                    f32::INFINITY
                }
            } else if on {
                t[i]
            } else {
                f32::INFINITY
            };
            best.second[i] = min_f(best.second[i], runner_up);
            if closer[i] {
                best.t[i] = t[i];
                best.id[i] = id;
                best.entry[i] = entry[i];
            }
        }
        let closer = bits(&closer);
        any |= closer != 0;
        best.tie = (best.tie & !closer) | bits(&equal);
    }
    if any {
        for i in 0..N {
            best.limit[i] = limit_of(best.t[i]);
        }
    }
}

/// How many active lanes a packet keeps at least; below, each lane
/// finishes the subtree on its own ([`lane_closest`]), which costs fewer
/// instructions than a packet of mostly idle lanes.
const MIN_LANES: u32 = 4;

/// Lane `k` of `l` as an obvhs ray (its `tmax` set per use).
#[inline(always)]
fn lane_ray<const N: usize>(l: &Lanes<N>, k: usize) -> Ray {
    Ray {
        origin: glam::Vec3A::new(l.ox[k], l.oy[k], l.oz[k]),
        direction: glam::Vec3A::new(l.dx[k], l.dy[k], l.dz[k]),
        inv_direction: glam::Vec3A::new(l.ix[k], l.iy[k], l.iz[k]),
        tmin: l.t_min[k],
        tmax: f32::INFINITY,
    }
}

/// [`boxes`] for one ray (inclusive): the entry distance and whether it is
/// entered, by the same arithmetic.
#[inline(always)]
fn box_one(node: &Bvh2Node, r: &Ray, limit: f32) -> (f32, bool) {
    let (lo, hi) = (node.aabb.min, node.aabb.max);
    let (o, inv) = (r.origin, r.inv_direction);
    let x1 = (lo.x - o.x) * inv.x;
    let x2 = (hi.x - o.x) * inv.x;
    let y1 = (lo.y - o.y) * inv.y;
    let y2 = (hi.y - o.y) * inv.y;
    let z1 = (lo.z - o.z) * inv.z;
    let z2 = (hi.z - o.z) * inv.z;
    let n = max_f(max_f(min_f(x1, x2), min_f(y1, y2)), min_f(z1, z2));
    let f = min_f(min_f(max_f(x1, x2), max_f(y1, y2)), max_f(z1, z2));
    (n, (f >= n) & (f >= 0.0) & (n <= limit))
}

/// [`leaf_closest`] for lane `k` alone, by obvhs's own triangle test.
#[inline(always)]
fn leaf_one<const N: usize>(
    node: &Bvh2Node,
    entry: f32,
    tris: &[RtTriangle],
    ray: &mut Ray,
    k: usize,
    best: &mut Best<N>,
) {
    let first = node.first_index as usize;
    let count = node.prim_count as usize;
    for (j, tri) in tris[first..first + count].iter().enumerate() {
        ray.tmax = best.limit[k];
        let t = tri.intersect(ray);
        let found = best.id[k] != u32::MAX;
        if t < best.t[k] {
            if found {
                best.second[k] = min_f(best.second[k], best.t[k]);
            }
            best.t[k] = t;
            best.id[k] = (first + j) as u32;
            best.entry[k] = entry;
            best.limit[k] = limit_of(t);
            best.tie &= !(1 << k);
        } else {
            best.second[k] = min_f(best.second[k], t);
            if (t == best.t[k]) & found {
                best.tie |= 1 << k;
            }
        }
    }
}

/// Lane `k` alone through the subtree whose children are
/// `nodes[index..index + 2]`, with the packet's rules (boxes entered up to
/// the limit, the same bookkeeping); false if the stack overflowed.
#[inline(always)]
fn lane_closest<const N: usize>(
    nodes: &[Bvh2Node],
    tris: &[RtTriangle],
    l: &Lanes<N>,
    k: usize,
    index: u32,
    best: &mut Best<N>,
) -> bool {
    let mut ray = lane_ray(l, k);
    let mut stack = Stack::<u32>::new();
    let mut current = index as usize;
    loop {
        let a = &nodes[current];
        let b = &nodes[current + 1];
        let (ea, ha) = box_one(a, &ray, best.limit[k]);
        let (eb, hb) = box_one(b, &ray, best.limit[k]);
        let (n1, e1, h1, n2, e2, mut h2) = if ha & hb & (ea > eb) {
            (b, eb, hb, a, ea, ha)
        } else {
            (a, ea, ha, b, eb, hb)
        };
        let mut go1 = false;
        if h1 {
            if n1.prim_count > 0 {
                leaf_one(n1, e1, tris, &mut ray, k, best);
                h2 &= e2 <= best.limit[k];
            } else {
                go1 = true;
            }
        }
        let mut go2 = false;
        if h2 {
            if n2.prim_count > 0 {
                leaf_one(n2, e2, tris, &mut ray, k, best);
            } else {
                go2 = true;
            }
        }
        current = match (go1, go2) {
            (true, true) => {
                if !stack.push(n2.first_index) {
                    return false;
                }
                n1.first_index as usize
            }
            (true, false) => n1.first_index as usize,
            (false, true) => n2.first_index as usize,
            (false, false) => match stack.pop() {
                Some(next) => next as usize,
                None => return true,
            },
        };
    }
}

/// Closest hits of the lanes in `active`; false if the tree was deeper
/// than the stack (then nothing is known).
#[inline(always)]
fn closest<const N: usize>(
    bvh: &Bvh2,
    tris: &[RtTriangle],
    l: &Lanes<N>,
    active: u32,
    best: &mut Best<N>,
) -> bool {
    let nodes = &bvh.nodes;
    let Some(root) = nodes.first() else {
        return true;
    };
    let (t_root, m) = boxes::<N, true>(root, l, &best.limit);
    let m = m & active;
    if m == 0 {
        return true;
    }
    if root.prim_count > 0 {
        leaf_closest(root, &t_root, tris, l, m, best);
        return true;
    }
    let mut stack = Stack::<(u32, u32)>::new();
    let mut current = (root.first_index, m);
    loop {
        let (index, mask) = current;
        if mask.count_ones() < MIN_LANES {
            let mut rest = mask;
            while rest != 0 {
                let k = rest.trailing_zeros() as usize;
                rest &= rest - 1;
                if !lane_closest(nodes, tris, l, k, index, best) {
                    return false;
                }
            }
            match stack.pop() {
                Some(next) => current = next,
                None => return true,
            }
            continue;
        }
        let a = &nodes[index as usize];
        let b = &nodes[index as usize + 1];
        let (ta, ma) = boxes::<N, true>(a, l, &best.limit);
        let (tb, mb) = boxes::<N, true>(b, l, &best.limit);
        let (ma, mb) = (ma & mask, mb & mask);
        // Nearer child first, as the first lane that hits both sees them.
        let both = ma & mb;
        let swap = both != 0 && {
            let k = both.trailing_zeros() as usize;
            ta[k] > tb[k]
        };
        let (n1, t1, m1, n2, t2, mut m2) = if swap {
            (b, tb, mb, a, ta, ma)
        } else {
            (a, ta, ma, b, tb, mb)
        };
        let mut go1 = 0;
        if m1 != 0 {
            if n1.prim_count > 0 {
                leaf_closest(n1, &t1, tris, l, m1, best);
                // The far child again, against the nearer hits.
                let mut within = [false; N];
                for i in 0..N {
                    within[i] = t2[i] <= best.limit[i];
                }
                m2 &= bits(&within);
            } else {
                go1 = m1;
            }
        }
        let mut go2 = 0;
        if m2 != 0 {
            if n2.prim_count > 0 {
                leaf_closest(n2, &t2, tris, l, m2, best);
            } else {
                go2 = m2;
            }
        }
        current = match (go1 != 0, go2 != 0) {
            (true, true) => {
                if !stack.push((n2.first_index, go2)) {
                    return false;
                }
                (n1.first_index, go1)
            }
            (true, false) => (n1.first_index, go1),
            (false, true) => (n2.first_index, go2),
            (false, false) => match stack.pop() {
                Some(next) => next,
                None => return true,
            },
        };
    }
}

/// Lane `k` alone through the subtree whose children are
/// `nodes[index..index + 2]`, as obvhs's `ray_traverse_miss` searches it
/// (boxes entered when they start before `t_max`): whether a kept triangle
/// lies before `t_max`, `None` if the stack overflowed.
#[inline(always)]
fn lane_occluded<const N: usize>(
    nodes: &[Bvh2Node],
    tris: &[RtTriangle],
    keep: &impl Fn(usize) -> bool,
    l: &Lanes<N>,
    k: usize,
    index: u32,
    t_max: f32,
) -> Option<bool> {
    let mut ray = lane_ray(l, k);
    ray.tmax = t_max;
    let leaf = |node: &Bvh2Node| {
        let first = node.first_index as usize;
        (first..first + node.prim_count as usize)
            .any(|id| keep(id) && tris[id].intersect(&ray) < t_max)
    };
    let entered = |node: &Bvh2Node| {
        let (n, hit) = box_one(node, &ray, t_max);
        (n, hit & (n < t_max))
    };
    let mut stack = Stack::<u32>::new();
    let mut current = index as usize;
    loop {
        let a = &nodes[current];
        let b = &nodes[current + 1];
        let (ea, ha) = entered(a);
        let (eb, hb) = entered(b);
        let (n1, h1, n2, h2) = if ha & hb & (ea > eb) {
            (b, hb, a, ha)
        } else {
            (a, ha, b, hb)
        };
        let mut go1 = false;
        if h1 {
            if n1.prim_count > 0 {
                if leaf(n1) {
                    return Some(true);
                }
            } else {
                go1 = true;
            }
        }
        let mut go2 = false;
        if h2 {
            if n2.prim_count > 0 {
                if leaf(n2) {
                    return Some(true);
                }
            } else {
                go2 = true;
            }
        }
        current = match (go1, go2) {
            (true, true) => {
                if !stack.push(n2.first_index) {
                    return None;
                }
                n1.first_index as usize
            }
            (true, false) => n1.first_index as usize,
            (false, true) => n2.first_index as usize,
            (false, false) => match stack.pop() {
                Some(next) => next as usize,
                None => return Some(false),
            },
        };
    }
}

/// Occlusion of the lanes in `active` against the triangles `keep` accepts:
/// the occluded lanes, or `None` if the tree was deeper than the stack.
#[inline(always)]
fn occluded<const N: usize>(
    bvh: &Bvh2,
    tris: &[RtTriangle],
    keep: impl Fn(usize) -> bool,
    l: &Lanes<N>,
    t_max: &[f32; N],
    active: u32,
) -> Option<u32> {
    let nodes = &bvh.nodes;
    let Some(root) = nodes.first() else {
        return Some(0);
    };
    let mut alive = boxes::<N, false>(root, l, t_max).1 & active;
    if alive == 0 {
        return Some(0);
    }
    let mut occl = 0u32;
    // Tests a leaf; false when every lane is done.
    let leaf = |node: &Bvh2Node, mask: u32, alive: &mut u32, occl: &mut u32| -> bool {
        let first = node.first_index as usize;
        let count = node.prim_count as usize;
        let mut mask = mask & *alive;
        for (k, tri) in tris[first..first + count].iter().enumerate() {
            if mask == 0 {
                break;
            }
            if !keep(first + k) {
                continue;
            }
            let t = tri_test(tri, l, t_max);
            let mut hit = [false; N];
            for i in 0..N {
                hit[i] = t[i] < t_max[i];
            }
            let hit = bits(&hit) & mask;
            *occl |= hit;
            mask &= !hit;
            *alive &= !hit;
        }
        *alive != 0
    };
    if root.prim_count > 0 {
        leaf(root, alive, &mut alive, &mut occl);
        return Some(occl);
    }
    let mut stack = Stack::<(u32, u32)>::new();
    let mut current = (root.first_index, alive);
    loop {
        let (index, mask) = current;
        let mask = mask & alive;
        if mask.count_ones() < MIN_LANES {
            let mut rest = mask;
            while rest != 0 {
                let k = rest.trailing_zeros() as usize;
                rest &= rest - 1;
                match lane_occluded(nodes, tris, &keep, l, k, index, t_max[k]) {
                    Some(true) => {
                        occl |= 1 << k;
                        alive &= !(1 << k);
                    }
                    Some(false) => {}
                    None => return None,
                }
            }
            current = loop {
                if alive == 0 {
                    return Some(occl);
                }
                match stack.pop() {
                    Some(next) if next.1 & alive != 0 => break next,
                    Some(_) => {}
                    None => return Some(occl),
                }
            };
            continue;
        }
        let a = &nodes[index as usize];
        let b = &nodes[index as usize + 1];
        let (ta, ma) = boxes::<N, false>(a, l, t_max);
        let (tb, mb) = boxes::<N, false>(b, l, t_max);
        let (ma, mb) = (ma & mask, mb & mask);
        let both = ma & mb;
        let swap = both != 0 && {
            let k = both.trailing_zeros() as usize;
            ta[k] > tb[k]
        };
        let (n1, m1, n2, mut m2) = if swap { (b, mb, a, ma) } else { (a, ma, b, mb) };
        let mut go1 = 0;
        if m1 != 0 {
            if n1.prim_count > 0 {
                if !leaf(n1, m1, &mut alive, &mut occl) {
                    return Some(occl);
                }
                m2 &= alive;
            } else {
                go1 = m1;
            }
        }
        let mut go2 = 0;
        if m2 != 0 {
            if n2.prim_count > 0 {
                if !leaf(n2, m2, &mut alive, &mut occl) {
                    return Some(occl);
                }
                go1 &= alive;
            } else {
                go2 = m2;
            }
        }
        current = match (go1 != 0, go2 != 0) {
            (true, true) => {
                if !stack.push((n2.first_index, go2)) {
                    return None;
                }
                (n1.first_index, go1)
            }
            (true, false) => (n1.first_index, go1),
            (false, true) => (n2.first_index, go2),
            (false, false) => loop {
                match stack.pop() {
                    Some(next) if next.1 & alive != 0 => break next,
                    Some(_) => {}
                    None => return Some(occl),
                }
            },
        };
    }
}

/// One packet of closest hits (`rays.len() <= N`), written to `hits`.
#[inline(always)]
fn closest_packet<const N: usize>(scene: &Scene, rays: &[PacketRay], hits: &mut [Option<Hit>]) {
    let Some((bvh, tris, _)) = scene.geometry().bvh_parts() else {
        hits.fill(None);
        return;
    };
    let l = Lanes::<N>::new(rays, false);
    let mut best = Best {
        t: [0.0; N],
        id: [u32::MAX; N],
        limit: [0.0; N],
        entry: [0.0; N],
        second: [f32::INFINITY; N],
        tie: 0,
    };
    for i in 0..N {
        best.t[i] = rays.get(i).map_or(f32::NEG_INFINITY, |r| r.t_max);
        best.limit[i] = limit_of(best.t[i]);
    }
    let active = if rays.len() >= 32 {
        u32::MAX
    } else {
        (1u32 << rays.len()) - 1
    };
    if !closest(bvh, tris, &l, active, &mut best) {
        best.tie = active;
    }
    // Early hits that the single ray could have passed by: before their
    // leaf's entry, with another triangle met by then.
    let early: [bool; N] =
        std::array::from_fn(|i| (best.t[i] < best.entry[i]) & (best.second[i] <= best.entry[i]));
    let redo = best.tie | bits(&early);
    for (i, (r, h)) in rays.iter().zip(hits.iter_mut()).enumerate() {
        *h = if (redo >> i) & 1 != 0 {
            scene
                .geometry()
                .intersect(r.origin, r.direction, r.t_min, r.t_max)
        } else if best.id[i] == u32::MAX {
            None
        } else {
            Some(Hit {
                t: best.t[i],
                triangle: best.id[i],
            })
        };
    }
}

/// One packet of occlusion queries (`rays.len() <= N`).
#[inline(always)]
fn occluded_packet<const N: usize>(
    scene: &Scene,
    rays: &[PacketRay],
    mask: &[bool],
    out: &mut [bool],
) {
    let Some((bvh, tris, objects)) = scene.geometry().bvh_parts() else {
        out.fill(false);
        return;
    };
    let l = Lanes::<N>::new(rays, true);
    let mut t_max = [f32::NEG_INFINITY; N];
    for (t, r) in t_max.iter_mut().zip(rays) {
        *t = r.t_max;
    }
    let active = (1u32 << rays.len()) - 1;
    let keep = |id: usize| mask.get(objects[id] as usize).copied().unwrap_or(false);
    match occluded(bvh, tris, keep, &l, &t_max, active) {
        Some(occl) => {
            for (i, o) in out.iter_mut().enumerate() {
                *o = (occl >> i) & 1 != 0;
            }
        }
        None => {
            for (r, o) in rays.iter().zip(out) {
                *o = scene
                    .geometry()
                    .occluded_masked(r.origin, r.direction, r.t_max, mask);
            }
        }
    }
}

/// Every packet of `rays` (`PACKET_SIZE` at a time, 8 for a short tail).
#[inline(always)]
fn all_closest(scene: &Scene, rays: &[PacketRay], hits: &mut [Option<Hit>]) {
    for (r, h) in rays.chunks(PACKET_SIZE).zip(hits.chunks_mut(PACKET_SIZE)) {
        if r.len() <= 8 {
            closest_packet::<8>(scene, r, h);
        } else {
            closest_packet::<PACKET_SIZE>(scene, r, h);
        }
    }
}

#[inline(always)]
fn all_occluded(scene: &Scene, rays: &[PacketRay], mask: &[bool], out: &mut [bool]) {
    for (r, o) in rays.chunks(PACKET_SIZE).zip(out.chunks_mut(PACKET_SIZE)) {
        if r.len() <= 8 {
            occluded_packet::<8>(scene, r, mask, o);
        } else {
            occluded_packet::<PACKET_SIZE>(scene, r, mask, o);
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn all_closest_avx(scene: &Scene, rays: &[PacketRay], hits: &mut [Option<Hit>]) {
    all_closest(scene, rays, hits);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn all_occluded_avx(scene: &Scene, rays: &[PacketRay], mask: &[bool], out: &mut [bool]) {
    all_occluded(scene, rays, mask, out);
}

impl Scene {
    /// The closest hit of every ray in `rays`, as [`Geometry::intersect`](crate::Geometry::intersect)
    /// would return it (same `t` bit for bit, same triangle), written to
    /// `hits[i]` (`None` on a miss). The rays are traced in packets of
    /// [`PACKET_SIZE`] consecutive rays, so neighbours should be coherent
    /// (a 4 × 4 block of pixels of one camera): that is where it is faster
    /// than single rays. Each ray: `direction` unit and finite, `t` in
    /// `[t_min, t_max]` (world units).
    ///
    /// # Panics
    /// If `hits` is shorter than `rays`.
    pub fn intersect_packet(&self, rays: &[PacketRay], hits: &mut [Option<Hit>]) {
        assert!(hits.len() >= rays.len(), "one hit per ray");
        let hits = &mut hits[..rays.len()];
        if rays.is_empty() {
            return;
        }
        if self
            .bvh_parts()
            .is_some_and(|(b, _, _)| b.max_depth > STACK)
        {
            for (r, h) in rays.iter().zip(hits) {
                *h = self
                    .geometry()
                    .intersect(r.origin, r.direction, r.t_min, r.t_max);
            }
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX (checked at run time).
            return unsafe { all_closest_avx(self, rays, hits) };
        }
        all_closest(self, rays, hits);
    }

    /// Whether each ray of `rays` is blocked by one of the objects marked
    /// in `mask` (indexed by object, as [`Geometry::occluded_masked`](crate::Geometry::occluded_masked)) within
    /// `t` in `(0, t_max)` (world units; `t_min` is not used), as
    /// `occluded_masked` answers it, written to `occluded[i]`. Traced in
    /// packets of [`PACKET_SIZE`] consecutive rays (coherent neighbours,
    /// e.g. shadow rays from a block of pixels toward one light).
    ///
    /// # Panics
    /// If `occluded` is shorter than `rays`.
    pub fn occluded_packet(&self, rays: &[PacketRay], mask: &[bool], occluded: &mut [bool]) {
        assert!(occluded.len() >= rays.len(), "one answer per ray");
        let occluded = &mut occluded[..rays.len()];
        if rays.is_empty() {
            return;
        }
        if self
            .bvh_parts()
            .is_some_and(|(b, _, _)| b.max_depth > STACK)
        {
            for (r, o) in rays.iter().zip(occluded) {
                *o = self
                    .geometry()
                    .occluded_masked(r.origin, r.direction, r.t_max, mask);
            }
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX (checked at run time).
            return unsafe { all_occluded_avx(self, rays, mask, occluded) };
        }
        all_occluded(self, rays, mask, occluded);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rig::{
        CameraDesc, Document, Geometry, ObjectDesc, ObjectTransform, Primitive, RenderSettings,
    };

    /// Both builds (portable and, where the CPU has it, AVX) give the
    /// single rays' answers; `render/tests/packet.rs` tests the public
    /// calls (which take the AVX build here) more widely.
    #[test]
    fn portable_and_avx_builds_match_single_rays() {
        let object = |name: &str, geometry: Primitive, x: f32| ObjectDesc {
            name: name.into(),
            geometry: Geometry::Primitive(geometry),
            transform: ObjectTransform {
                translate: Vec3::new(x, 0.5, 0.0),
                rotate: Vec3::new(0.3, 0.2, 0.1),
                ..ObjectTransform::default()
            },
            material: None,
            casts_shadows: true,
            ignore_lights: vec![],
        };
        let doc = Document {
            render: RenderSettings {
                width: 8,
                height: 8,
                spp: 1,
                ..RenderSettings::default()
            },
            camera: CameraDesc::default(),
            objects: vec![
                object("floor", Primitive::Plane { size: 6.0 }, 0.0),
                object("sphere", Primitive::Sphere { radius: 0.7 }, -1.0),
                object(
                    "torus",
                    Primitive::Torus {
                        major_radius: 0.6,
                        minor_radius: 0.2,
                    },
                    1.0,
                ),
                object("box", Primitive::Box { size: Vec3::ONE }, 1.0),
            ],
            ..Document::default()
        };
        let scene = Scene::from_document(&doc).expect("scene");
        let mut rays = Vec::new();
        let mut seed = 1u32;
        let mut next = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1u32 << 24) as f32 * 2.0 - 1.0
        };
        for k in 0..4000 {
            // Blocks of coherent rays from one point, then divergent ones.
            let o = Vec3::new(3.0 * next(), 1.5 + next(), 4.0 + next());
            let d = if k < 2000 {
                let base = (Vec3::new(next(), 0.5 * next(), 0.0) - o).normalize();
                (base + 0.03 * Vec3::new(next(), next(), next())).normalize()
            } else {
                Vec3::new(next(), next(), next()).normalize_or(Vec3::Y)
            };
            let t_max = if k % 3 == 0 {
                2.0 + 3.0 * next()
            } else {
                f32::INFINITY
            };
            rays.push(PacketRay {
                origin: o,
                direction: d,
                t_min: if k % 7 == 0 { 0.5 } else { 0.0 },
                t_max,
            });
        }
        let single: Vec<_> = rays
            .iter()
            .map(|r| {
                scene
                    .geometry()
                    .intersect(r.origin, r.direction, r.t_min, r.t_max)
            })
            .collect();
        let occl: Vec<_> = rays
            .iter()
            .map(|r| {
                scene.geometry().occluded_masked(
                    r.origin,
                    r.direction,
                    r.t_max,
                    &[true, false, true, true],
                )
            })
            .collect();
        assert!(single.iter().filter(|h| h.is_some()).count() > 1000);
        assert!(occl.iter().filter(|&&o| o).count() > 500);
        let check = |hits: &[Option<Hit>], o: &[bool]| {
            for i in 0..rays.len() {
                let key = |h: Option<Hit>| h.map(|h| (h.t.to_bits(), h.triangle));
                assert_eq!(key(hits[i]), key(single[i]), "ray {i}: {:?}", rays[i]);
                assert_eq!(o[i], occl[i], "shadow ray {i}: {:?}", rays[i]);
            }
        };
        let mask = [true, false, true, true];
        let (mut hits, mut o) = (vec![None; rays.len()], vec![false; rays.len()]);
        all_closest(&scene, &rays[..3999], &mut hits[..3999]);
        all_closest(&scene, &rays[3999..], &mut hits[3999..]);
        all_occluded(&scene, &rays, &mask, &mut o);
        check(&hits, &o);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            let (mut hits, mut o) = (vec![None; rays.len()], vec![false; rays.len()]);
            // SAFETY: the CPU has AVX.
            unsafe {
                all_closest_avx(&scene, &rays, &mut hits);
                all_occluded_avx(&scene, &rays, &mask, &mut o);
            }
            check(&hits, &o);
        }
    }
}
