//! [`DepthMap::visibility_lanes`]: [`DepthMap::visibility_clamped`] at
//! [`LANES`] points at once, in SIMD lanes (`wide::f32x8`), with the depth
//! texels read per lane; and [`shadow_factor_lanes`].

use crate::lookup::{taps, ShadowFilter};
use crate::map::DepthMap;
use glam::{Affine3A, Vec3};
use projector::Projection;
use wide::{f32x8, i32x8, CmpGe, CmpGt, CmpLe, CmpLt};

/// The number of points [`DepthMap::visibility_lanes`] looks up at once:
/// 8, one AVX register of `f32`s (two SSE registers in the portable
/// build).
pub const LANES: usize = 8;

/// A bit per lane, lane `i` at bit `i`.
const ALL: u32 = (1 << LANES) - 1;

impl DepthMap {
    /// [`DepthMap::visibility_clamped`] at the [`LANES`] world points
    /// `(x[i], y[i], z[i])` (world units) with the clamped filter `f`
    /// ([`ShadowFilter::clamped`], or one that passes
    /// [`ShadowFilter::validate`]): lane `i` of the result is, bit for bit,
    /// `visibility_clamped` of point `i`, for every lane whose bit `i` is
    /// set in `live` (property-tested over maps with holes, edges and
    /// random depths, every filter, both projections, points outside the
    /// window, behind the apex and not finite). The other lanes' values
    /// are unspecified (but every lane is computed safely, whatever its
    /// coordinates).
    ///
    /// The projection into the map's frame, the tests that send a point
    /// out as lit, the slope-scaled bias and the filter's taps (their
    /// positions, the texel addresses, the comparisons and the bilinear
    /// weights) run in SIMD lanes, the depth texels being read per lane.
    /// That is for the points whose footprint, with a texel of slack, lies
    /// inside the map (the scalar code's own fast case, where no texel is
    /// missing); a live point whose footprint reaches over the map's edge
    /// is looked up alone with `visibility_clamped`.
    ///
    /// An unclamped filter gives unspecified values, as it does to
    /// `visibility_clamped`.
    #[inline]
    #[must_use]
    pub fn visibility_lanes(
        &self,
        x: &[f32; LANES],
        y: &[f32; LANES],
        z: &[f32; LANES],
        live: u32,
        f: &ShadowFilter,
    ) -> [f32; LANES] {
        let live = live & ALL;
        if live == 0 {
            return [1.0; LANES];
        }
        let splat = f32x8::splat;
        let (px, py, pz) = (f32x8::new(*x), f32x8::new(*y), f32x8::new(*z));
        let inf = splat(f32::INFINITY);
        // `!p_world.is_finite()` is lit.
        let finite = px.abs().cmp_lt(inf) & py.abs().cmp_lt(inf) & pz.abs().cmp_lt(inf);
        // The point in frame space (`Frame::to_local`), and its window
        // coordinate (`Frame::window_of_local`; none behind a perspective
        // apex, which is lit).
        let frame = self.frame();
        let m = frame.frame_from_world();
        let (lx, ly, lz) = (
            transform_row(&m, 0, px, py, pz),
            transform_row(&m, 1, px, py, pz),
            transform_row(&m, 2, px, py, pz),
        );
        let shear = frame.shear();
        let (wx, wy, windowed) = match frame.projection() {
            Projection::Perspective => (
                lx / lz - splat(shear.x),
                ly / lz - splat(shear.y),
                finite & lz.cmp_gt(f32x8::ZERO),
            ),
            Projection::Parallel => (lx - lz * splat(shear.x), ly - lz * splat(shear.y), finite),
        };
        // Continuous texel coordinates: texel (x, y)'s centre is at (x, y).
        let (w, h) = (self.width() as f32, self.height() as f32);
        let half_size = frame.half_size();
        let (nx, ny) = (wx / splat(half_size.x), wy / splat(half_size.y));
        let u = (splat(0.5) - splat(0.5) * nx) * splat(w) - splat(0.5);
        let v = (splat(0.5) - splat(0.5) * ny) * splat(h) - splat(0.5);
        let side = f.blur * w;
        let half = (0.5 * side).max(0.0);
        // Not wholly outside: some tap reads a texel of the map.
        let reaches = (u + splat(half)).cmp_gt(splat(-1.0))
            & (u - splat(half)).cmp_lt(splat(w))
            & (v + splat(half)).cmp_gt(splat(-1.0))
            & (v - splat(half)).cmp_lt(splat(h));
        // Every tap's 4 texels are inside the map.
        let inside = (u - splat(half)).cmp_ge(splat(1.0))
            & (u + splat(half)).cmp_le(splat(w - 2.0))
            & (v - splat(half)).cmp_ge(splat(1.0))
            & (v + splat(half)).cmp_le(splat(h - 2.0));
        let looked = (windowed & reaches).move_mask() as u32 & live;
        let fast = looked & inside.move_mask() as u32;
        let mut out = if fast == 0 {
            [1.0; LANES]
        } else {
            // A lane inside means a map of at least 3 x 3 texels, which
            // `Texels` needs to clamp its addresses.
            let texels = Texels::new(self);
            let mut bias = splat(f.bias);
            if f.slope_bias > 0.0 {
                // `slope_near`: the nearest texel, which is inside (so
                // `u.clamp(0, w - 1)` is `u`, and all its neighbours exist).
                let g = texels.slope(
                    (u + splat(0.5)).fast_trunc_int(),
                    (v + splat(0.5)).fast_trunc_int(),
                );
                bias += splat(f.slope_bias) * g * splat(half + 1.0);
            }
            let z = lz - bias;
            let value = if half == 0.0 || f.samples == 1 {
                texels.tap(u, v, z)
            } else {
                // `Iterator::sum`'s fold from zero, tap by tap (a tap is
                // never -0, so the first sum is the first tap whatever the
                // zero).
                let mut sum = f32x8::ZERO;
                for o in taps(f.samples) {
                    sum += texels.tap(u + splat(o.x * side), v + splat(o.y * side), z);
                }
                sum / splat(f.samples as f32)
            };
            // The lanes sent out early are lit.
            (windowed & reaches & inside)
                .blend(clamp_unit(value), f32x8::ONE)
                .to_array()
        };
        // The footprints over the edge, alone.
        for i in bits(looked & !fast) {
            out[i] = self.visibility_clamped(Vec3::new(x[i], y[i], z[i]), f);
        }
        out
    }
}

/// The depths of a map of at least 3 × 3 texels, read per lane at
/// addresses clamped so that every texel read (a texel and its right,
/// lower and lower-right neighbours for a tap, its 4 neighbours for the
/// slope) is in the map whatever the coordinates: in-range coordinates
/// are left alone, and nothing else is read.
struct Texels<'a> {
    depths: &'a [f32],
    width: usize,
}

impl<'a> Texels<'a> {
    /// The map's texels.
    ///
    /// # Panics
    /// When the map is smaller than 3 × 3 (which a point inside it, as
    /// `visibility_lanes` tests it, rules out).
    #[inline(always)]
    fn new(map: &'a DepthMap) -> Self {
        assert!(map.width() >= 3 && map.height() >= 3);
        Self {
            depths: map.depths(),
            width: map.width() as usize,
        }
    }

    /// The row-major address `y · width + x` of texel `(x[i], y[i])` in
    /// each lane, clamped into `[lo, hi]` (wrapping arithmetic: a
    /// coordinate out of the map gives some address, which the clamp
    /// keeps in range).
    #[inline(always)]
    fn addresses(&self, x: i32x8, y: i32x8, lo: usize, hi: usize) -> [usize; LANES] {
        // The width is at most MAX_SIZE, so it is an i32.
        let a = (y * i32x8::splat(self.width as i32) + x).to_array();
        a.map(|a| (a as u32 as usize).clamp(lo, hi))
    }

    /// The depths at `a` and `a + 1`.
    ///
    /// # Safety
    /// `a + 1 < depths.len()`.
    #[inline(always)]
    unsafe fn pair(&self, a: usize) -> [f32; 2] {
        debug_assert!(a + 1 < self.depths.len());
        // SAFETY: the caller's.
        unsafe {
            [
                *self.depths.get_unchecked(a),
                *self.depths.get_unchecked(a + 1),
            ]
        }
    }

    /// The depth at `a`.
    ///
    /// # Safety
    /// `a < depths.len()`.
    #[inline(always)]
    unsafe fn at(&self, a: usize) -> f32 {
        debug_assert!(a < self.depths.len());
        // SAFETY: the caller's.
        unsafe { *self.depths.get_unchecked(a) }
    }

    /// `tap_inside` in each lane at continuous texel coordinates `(u, v)`
    /// (at least one texel inside the map's texel centres on every side in
    /// the lanes whose values are used) and depth `z`.
    #[inline(always)]
    fn tap(&self, u: f32x8, v: f32x8, z: f32x8) -> f32x8 {
        // u, v >= 0: truncation is the floor, as in `tap_inside`.
        let (x, y) = (u.fast_trunc_int(), v.fast_trunc_int());
        let (ax, ay) = (u - x.round_float(), v - y.round_float());
        let w = self.width;
        // The map has at least 3 rows, so this does not underflow.
        let hi = self.depths.len() - w - 2;
        let mut top = [[0.0f32; 2]; LANES];
        let mut bottom = [[0.0f32; 2]; LANES];
        for (i, a) in self.addresses(x, y, 0, hi).into_iter().enumerate() {
            // SAFETY: a <= len - w - 2, so a + w + 1 < len.
            unsafe {
                top[i] = self.pair(a);
                bottom[i] = self.pair(a + w);
            }
        }
        let one = f32x8::ONE;
        let lit = |d: &[[f32; 2]; LANES], k: usize| {
            z.cmp_le(f32x8::new(std::array::from_fn(|i| d[i][k]))) & one
        };
        let lerp = |a: f32x8, b: f32x8, t: f32x8| a + (b - a) * t;
        let top = lerp(lit(&top, 0), lit(&top, 1), ax);
        let bottom = lerp(lit(&bottom, 0), lit(&bottom, 1), ax);
        lerp(top, bottom, ay)
    }

    /// `slope_texel` in each lane at texel `(x[i], y[i])` (with all 4
    /// neighbours in the map, in the lanes whose values are used).
    #[inline(always)]
    fn slope(&self, x: i32x8, y: i32x8) -> f32x8 {
        let w = self.width;
        // The map has at least 3 rows and columns, so lo <= hi.
        let (lo, hi) = (w + 1, self.depths.len() - w - 2);
        let mut d = [[0.0f32; LANES]; 5];
        for (i, a) in self.addresses(x, y, lo, hi).into_iter().enumerate() {
            // SAFETY: w + 1 <= a <= len - w - 2, so a - w >= 1 and
            // a + w < len.
            unsafe {
                d[0][i] = self.at(a);
                d[1][i] = self.at(a - 1);
                d[2][i] = self.at(a + 1);
                d[3][i] = self.at(a - w);
                d[4][i] = self.at(a + w);
            }
        }
        let inf = f32x8::splat(f32::INFINITY);
        let z0 = f32x8::new(d[0]);
        // A neighbour's difference, +inf for none (seeing nothing).
        let diff = |n: [f32; LANES]| {
            let v = (f32x8::new(n) - z0).abs();
            v.cmp_lt(inf).blend(v, inf)
        };
        // The smaller difference along an axis, 0 when neither exists.
        let axis = |a: f32x8, b: f32x8| {
            let m = a.fast_min(b);
            m.cmp_lt(inf) & m
        };
        let g = axis(diff(d[1]), diff(d[2])) + axis(diff(d[3]), diff(d[4]));
        // 0 where the texel itself sees nothing.
        z0.abs().cmp_lt(inf) & g
    }
}

/// `f32::clamp(x, 0, 1)` in each lane, NaN kept.
#[inline(always)]
fn clamp_unit(x: f32x8) -> f32x8 {
    let x = x.cmp_lt(f32x8::ZERO).blend(f32x8::ZERO, x);
    x.cmp_gt(f32x8::ONE).blend(f32x8::ONE, x)
}

/// Row `row` (0, 1, 2: x, y, z) of `m.transform_point3(p)` at the lanes'
/// points: glam's sums in glam's order, so the same bits.
#[inline(always)]
fn transform_row(m: &Affine3A, row: usize, x: f32x8, y: f32x8, z: f32x8) -> f32x8 {
    let c = m.matrix3;
    let splat = f32x8::splat;
    splat(c.x_axis[row]) * x
        + splat(c.y_axis[row]) * y
        + splat(c.z_axis[row]) * z
        + splat(m.translation[row])
}

/// The lanes whose bit is set in `mask`, in order.
#[inline(always)]
fn bits(mut mask: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let i = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            i
        })
    })
}

/// [`shadow_factor`](crate::shadow_factor) in each lane: the factor, per
/// channel then lane, that the light's color is multiplied by for one
/// shadow of density `density` and color `color` at the visibilities
/// `visibility` (bit for bit the scalar function's, NaN and out-of-range
/// arguments included).
#[inline]
#[must_use]
pub fn shadow_factor_lanes(
    visibility: &[f32; LANES],
    density: f32,
    color: Vec3,
) -> [[f32; LANES]; 3] {
    let v = f32x8::new(*visibility);
    let v = v.is_nan().blend(f32x8::ONE, clamp_unit(v));
    let density = if density.is_nan() {
        0.0
    } else {
        density.clamp(0.0, 1.0)
    };
    let k = f32x8::splat(density) * (f32x8::ONE - v);
    let through = Vec3::ONE - color;
    [through.x, through.y, through.z].map(|c| (f32x8::ONE - k * f32x8::splat(c)).to_array())
}
