//! Deterministic, stratified sample positions and pixel filter weights.
//!
//! Each pixel draws its `spp` positions from Kensler's correlated
//! multi-jittered pattern ("Correlated Multi-Jittered Sampling", Pixar
//! technical memo 13-01, 2013): any count N is laid on a near-square grid of
//! m × n cells (m = round-down of √N, n = ⌈N / m⌉), jittered inside each
//! cell, stratified in both axes at once and in each axis alone (N-rooks).
//! The pattern is chosen by a hash of the pixel's coordinates, so a pixel's
//! samples never depend on which thread renders it, in what order, or on a
//! crop window.

use rig::PixelFilter;

/// The pattern seed of pixel `(x, y)` (full-image coordinates).
#[inline]
#[must_use]
pub fn pixel_seed(x: u32, y: u32) -> u32 {
    // splitmix64 finaliser of the packed coordinates.
    let mut z = (u64::from(x) << 32 | u64::from(y)).wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z ^ (z >> 32)) as u32
}

/// Sample `s` of `n` (0 <= s < n) of the pattern `seed`, in `[0, 1)^2`:
/// `Pattern::new(n, seed).sample(s)` (see [`Pattern`]).
#[inline]
#[must_use]
pub fn cmj(s: u32, n: u32, seed: u32) -> (f32, f32) {
    Pattern::new(n, seed).sample(s)
}

/// Most cells per row or column of a [`Pattern`]: m = ⌊√n⌋ <= 64 and
/// ⌈n / m⌉ <= m + 2 for n <= [`crate::MAX_SPP`] = 4096.
const MAX_CELLS: usize = 66;

/// One pixel's pattern of `n` correlated multi-jittered samples.
///
/// Kensler's construction without its first step, the hashed shuffle of
/// the sample index: that shuffle only reorders the samples (for renderers
/// that use a prefix of them), and every user here takes all `n`, so
/// skipping it keeps every stratification property. The column and row
/// permutations depend only on `s mod m` and `s div m`, so they are hashed
/// once per pixel here rather than once per sample; each sample then costs
/// two hashed jitters.
#[derive(Clone, Debug)]
pub struct Pattern {
    n: u32,
    m: u32,
    rows: u32,
    seed: u32,
    columns: [u8; MAX_CELLS],
    row_offsets: [u8; MAX_CELLS],
}

impl Pattern {
    /// The pattern of `n` samples (1..=4096; larger counts are clamped)
    /// chosen by `seed`.
    #[must_use]
    pub fn new(n: u32, seed: u32) -> Self {
        let n = n.clamp(1, crate::MAX_SPP);
        let m = ((n as f32).sqrt() as u32).clamp(1, 64);
        let rows = n.div_ceil(m);
        let mut columns = [0u8; MAX_CELLS];
        let mut row_offsets = [0u8; MAX_CELLS];
        let (px, py) = (seed.wrapping_mul(0x68bc21eb), seed.wrapping_mul(0x02e5be93));
        for (i, c) in columns.iter_mut().enumerate().take(m as usize) {
            *c = permute(i as u32, m, px) as u8;
        }
        for (i, r) in row_offsets.iter_mut().enumerate().take(rows as usize) {
            *r = permute(i as u32, rows, py) as u8;
        }
        Self {
            n,
            m,
            rows,
            seed,
            columns,
            row_offsets,
        }
    }

    /// Sample `s` (0 <= s < n), in `[0, 1)^2`: column `perm(s mod m)`, and
    /// within it the sub-column of the row's permuted index, jittered; the
    /// y stratum of height 1/n is `s` itself, jittered.
    #[inline]
    #[must_use]
    pub fn sample(&self, s: u32) -> (f32, f32) {
        let sx = u32::from(self.columns[(s % self.m) as usize]);
        let sy = u32::from(self.row_offsets[(s / self.m) as usize % MAX_CELLS]);
        // Jitters in [0, 0.999): with up to 4096 strata per axis, f32
        // rounding of a jitter just below 1 would otherwise push a sample
        // into the next stratum.
        let jx = JITTER_SPAN * randfloat(s, self.seed.wrapping_mul(0x967a889b));
        let jy = JITTER_SPAN * randfloat(s, self.seed.wrapping_mul(0x368cc8b7));
        let x = (sx as f32 + (sy as f32 + jx) / self.rows as f32) / self.m as f32;
        let y = (s as f32 + jy) / self.n as f32;
        (x.min(ONE_MINUS), y.min(ONE_MINUS))
    }
}

/// How much of its stratum a sample's jitter spans (see [`Pattern::sample`]).
const JITTER_SPAN: f32 = 0.999;

/// The largest f32 below 1.
const ONE_MINUS: f32 = 1.0 - f32::EPSILON / 2.0;

/// Kensler's hashed permutation of `0..l`: element `i` under permutation `p`.
#[inline]
fn permute(mut i: u32, l: u32, p: u32) -> u32 {
    if l <= 1 {
        return 0;
    }
    let mut w = l.wrapping_sub(1);
    w |= w >> 1;
    w |= w >> 2;
    w |= w >> 4;
    w |= w >> 8;
    w |= w >> 16;
    loop {
        i ^= p;
        i = i.wrapping_mul(0xe170893d);
        i ^= p >> 16;
        i ^= (i & w) >> 4;
        i ^= p >> 8;
        i = i.wrapping_mul(0x0929eb3f);
        i ^= p >> 23;
        i ^= (i & w) >> 1;
        i = i.wrapping_mul(1 | p >> 27);
        i = i.wrapping_mul(0x6935fa69);
        i ^= (i & w) >> 11;
        i = i.wrapping_mul(0x74dcb303);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0x9e501cc3);
        i ^= (i & w) >> 2;
        i = i.wrapping_mul(0xc860a3df);
        i &= w;
        i ^= i >> 5;
        if i < l {
            break;
        }
    }
    (i.wrapping_add(p)) % l
}

/// Kensler's hashed float in `[0, 1)`.
#[inline]
fn randfloat(mut i: u32, p: u32) -> f32 {
    i ^= p;
    i ^= i >> 17;
    i ^= i >> 10;
    i = i.wrapping_mul(0xb36534e5);
    i ^= i >> 12;
    i ^= i >> 21;
    i = i.wrapping_mul(0x93fc4795);
    i ^= 0xdf6e307f;
    i ^= i >> 17;
    i = i.wrapping_mul(1 | p >> 18);
    (i as f32 * (1.0 / 4_294_967_808.0)).min(ONE_MINUS)
}

/// A pixel filter as the renderer applies it: each pixel's samples are
/// spread uniformly (stratified) over the square of half-width
/// [`Filter::radius`] around the pixel's centre, weighted by
/// [`Filter::weight`], and the pixel is the weighted mean. A box filter has
/// radius 1/2 and weight 1 (the plain average over the pixel); wider filters
/// see farther, at the same number of samples per pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Filter {
    kind: PixelFilter,
    radius: f32,
}

impl Filter {
    /// From the `[render]` table's filter (radius already checked > 0).
    #[must_use]
    pub fn new(kind: PixelFilter) -> Self {
        let radius = match kind {
            PixelFilter::Box => 0.5,
            PixelFilter::Triangle { radius } | PixelFilter::Gaussian { radius } => radius,
        };
        Self { kind, radius }
    }

    /// Half-width of the footprint, pixels.
    #[must_use]
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// The weight of a sample at offset `(dx, dy)` pixels from the pixel's
    /// centre (`|dx|, |dy| <= radius`): 1 for the box; `(1 − |dx|/r)(1 −
    /// |dy|/r)` for the triangle; `g(dx) g(dy)` with `g(d) = exp(−2 d²) −
    /// exp(−2 r²)` for the Gaussian (alpha = 2, shifted to reach 0 at r).
    #[inline]
    #[must_use]
    pub fn weight(&self, dx: f32, dy: f32) -> f32 {
        let r = self.radius;
        match self.kind {
            PixelFilter::Box => 1.0,
            PixelFilter::Triangle { .. } => {
                (1.0 - dx.abs() / r).max(0.0) * (1.0 - dy.abs() / r).max(0.0)
            }
            PixelFilter::Gaussian { .. } => {
                let floor = (-2.0 * r * r).exp();
                let g = |d: f32| ((-2.0 * d * d).exp() - floor).max(0.0);
                g(dx) * g(dy)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cmj_is_stratified_in_each_axis_and_in_the_grid() {
        for n in [1u32, 2, 3, 4, 5, 7, 9, 16, 17, 64, 99, 4095, 4096] {
            for seed in [0u32, 1, 12345, pixel_seed(3, 7)] {
                let pts: Vec<(f32, f32)> = (0..n).map(|s| cmj(s, n, seed)).collect();
                // Every y-stratum of height 1/n holds exactly one sample.
                let mut rows = vec![0; n as usize];
                for &(x, y) in &pts {
                    assert!((0.0..1.0).contains(&x) && (0.0..1.0).contains(&y));
                    rows[(y * n as f32) as usize] += 1;
                }
                assert!(rows.iter().all(|&c| c == 1), "n={n} seed={seed}: {rows:?}");
                // With a square count, every cell of the sqrt(n) grid holds one.
                let m = (n as f32).sqrt() as u32;
                if m * m == n {
                    let mut cells = vec![0; n as usize];
                    for &(x, y) in &pts {
                        let cx = (x * m as f32) as u32;
                        let cy = (y * m as f32) as u32;
                        cells[(cy * m + cx) as usize] += 1;
                    }
                    assert!(cells.iter().all(|&c| c == 1), "n={n}: {cells:?}");
                }
            }
        }
    }

    #[test]
    fn seeds_differ_between_neighbours() {
        let a = pixel_seed(10, 10);
        assert_ne!(a, pixel_seed(11, 10));
        assert_ne!(a, pixel_seed(10, 11));
        assert_ne!(pixel_seed(1, 0), pixel_seed(0, 1));
        assert_ne!(cmj(0, 4, pixel_seed(0, 0)), cmj(0, 4, pixel_seed(1, 0)));
    }

    #[test]
    fn filter_weights() {
        let b = Filter::new(PixelFilter::Box);
        assert_eq!((b.radius(), b.weight(0.4, -0.4)), (0.5, 1.0));
        let t = Filter::new(PixelFilter::Triangle { radius: 1.0 });
        assert_eq!(t.weight(0.0, 0.0), 1.0);
        assert!((t.weight(0.5, 0.0) - 0.5).abs() < 1e-6);
        assert_eq!(t.weight(1.0, 0.0), 0.0);
        let g = Filter::new(PixelFilter::Gaussian { radius: 1.5 });
        assert!(g.weight(0.0, 0.0) > g.weight(0.5, 0.0));
        assert!(g.weight(1.5, 0.0).abs() < 1e-7);
    }
}
