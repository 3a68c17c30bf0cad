//! Percentage-closer filtered lookups: [`ShadowFilter`] and
//! [`DepthMap::visibility`].

use crate::error::{Error, ErrorKind};
use crate::map::DepthMap;
use glam::{Vec2, Vec3};
use std::sync::OnceLock;

/// The largest [`ShadowFilter::samples`].
pub const MAX_SAMPLES: u32 = 256;

/// How a lookup filters the map: the blur of the boundary of the "volume of
/// darkness", the number of taps, and the depth bias.
///
/// # The bias rule
/// A tap's texel shadows the point when `z − bias_eff > stored`, where `z`
/// is the point's depth and
///
/// `bias_eff = bias + slope_bias · G · (h + 1)`
///
/// - `G` (frame units per texel) is the map's own depth slope at the
///   texel nearest the point: `|gx| + |gy|`, where `gx` is the smaller of
///   the forward and backward differences to the horizontal neighbours
///   (the smaller, so that a silhouette next to the texel does not count),
///   `gy` likewise vertically; 0 where the texel sees nothing. This is the
///   classic slope-scaled bias, measured on the occluder that was stored.
/// - `h + 1` (texels) is how far the filter reaches from the point: `h =
///   blur · width / 2` is half the footprint, and the bilinear
///   interpolation reads texels up to one more texel away.
///
/// For a flat surface seen by a **parallel** map, stored depths within the
/// reach differ from the point's by at most `G · (h + 1)`, so `slope_bias
/// = 1` is exactly enough to remove its self-shadowing at any angle; a
/// **perspective** map's depths are not linear across a tilted plane, but
/// the bound is loose enough (the taps reach `h` only at the corners of the
/// footprint, the bilinear weights vanish one texel away) that 1 suffices
/// there too. Tested range: with `bias = 1e-4 ·` the depths (float noise)
/// and `slope_bias` 1 or the default 1.5, a plane seen by a parallel or
/// perspective map at **0 to 85 degrees** between the ray and its normal,
/// sharp or blurred, has visibility exactly 1; `slope_bias = 0.75` already
/// leaves acne. Larger biases move the start of the shadow away from the
/// occluder ("peter-panning"), by about the bias itself: at grazing angles
/// `G` is large, so shadows start late; a slope measured on a steep
/// occluder can also let light leak just behind it.
///
/// # Ranges
/// [`ShadowFilter::validate`] reports fields out of range; a lookup clamps
/// them instead (NaN blur and biases count as 0), so a lookup never fails.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowFilter {
    /// The filter width, as a fraction of the map's width: `0.01` is a
    /// footprint 1% of the map wide (`0.01 · width` texels), and as many
    /// texels high. In `[0, 1]`; `0` (the default) is a single tap, a hard
    /// shadow edge (still bilinearly filtered across one texel).
    pub blur: f32,
    /// The number of taps over the footprint, in `1..=`[`MAX_SAMPLES`]
    /// (default 16). The taps follow a fixed stratified pattern (a
    /// Hammersley set made a Latin hypercube, centred on the point; powers
    /// of two stratify best), so lookups are deterministic and need no
    /// random state.
    /// Ignored when `blur` is 0.
    pub samples: u32,
    /// The constant depth bias, frame units, `>= 0` (default 0): points
    /// are compared as if this much nearer to the frame.
    pub bias: f32,
    /// The slope-scaled bias, dimensionless, `>= 0` (default 1.5): the
    /// multiple of the map's local depth slope times the filter's reach
    /// added to the bias (see the bias rule above). 0 turns it off.
    pub slope_bias: f32,
}

impl Default for ShadowFilter {
    fn default() -> Self {
        Self {
            blur: 0.0,
            samples: 16,
            bias: 0.0,
            slope_bias: 1.5,
        }
    }
}

impl ShadowFilter {
    /// Checks every field against its documented range.
    ///
    /// # Errors
    /// [`ErrorKind::BadFilter`] naming the first field out of range.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |field, expected| Err(Error::new(ErrorKind::BadFilter { field, expected }));
        if !(0.0..=1.0).contains(&self.blur) {
            return bad("blur", "in [0, 1] (a fraction of the map's width)");
        }
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            return bad("samples", "in 1..=256");
        }
        if !(self.bias >= 0.0 && self.bias.is_finite()) {
            return bad("bias", "finite and >= 0 (frame units)");
        }
        if !(self.slope_bias >= 0.0 && self.slope_bias.is_finite()) {
            return bad("slope_bias", "finite and >= 0");
        }
        Ok(())
    }

    /// The fields clamped into range, as a lookup uses them: blur into
    /// `[0, 1]` and the biases to `>= 0` (NaN counts as 0), samples into
    /// `1..=`[`MAX_SAMPLES`]. A filter that passes
    /// [`ShadowFilter::validate`] is its own clamp. See
    /// [`DepthMap::visibility_clamped`].
    #[inline]
    #[must_use]
    pub fn clamped(&self) -> Self {
        let non_negative = |v: f32| if v > 0.0 && v.is_finite() { v } else { 0.0 };
        Self {
            blur: non_negative(self.blur).min(1.0),
            samples: self.samples.clamp(1, MAX_SAMPLES),
            bias: non_negative(self.bias),
            slope_bias: non_negative(self.slope_bias),
        }
    }
}

/// The tap patterns for every count `n` in `1..=MAX_SAMPLES`, pattern `n`
/// at `n (n − 1) / 2`: offsets in `(-0.5, 0.5)²` (see [`taps`]).
static PATTERNS: OnceLock<Vec<Vec2>> = OnceLock::new();

/// The fixed pattern of `n` taps (`n` in `1..=MAX_SAMPLES`), offsets in
/// `(-0.5, 0.5)²` of the footprint: a Hammersley set made a Latin
/// hypercube. Tap `i` has `x = (i + 0.5) / n` and `y = (r + 0.5) / n`,
/// where `r` is the rank of `φ₂(i)` (the base-2 radical inverse) among
/// `φ₂(0..n)`; so every column and every row of an `n`-strata grid holds
/// one tap, the mean offset is exactly 0, a single tap is the centre, and
/// for `n` a power of two this is the Hammersley set itself, with one tap
/// in every elementary box of area `1 / n`.
pub(crate) fn taps(n: u32) -> &'static [Vec2] {
    let all = PATTERNS.get_or_init(|| {
        let mut all = Vec::with_capacity((MAX_SAMPLES * (MAX_SAMPLES + 1) / 2) as usize);
        for n in 1..=MAX_SAMPLES {
            let mut by_inverse: Vec<u32> = (0..n).collect();
            by_inverse.sort_by_key(|i| i.reverse_bits());
            let mut rank = vec![0u32; n as usize];
            for (r, &i) in by_inverse.iter().enumerate() {
                rank[i as usize] = r as u32;
            }
            all.extend((0..n).map(|i| {
                let cell = Vec2::new(i as f32, rank[i as usize] as f32);
                (cell + 0.5) / n as f32 - 0.5
            }));
        }
        all
    });
    let n = n.clamp(1, MAX_SAMPLES) as usize;
    &all[n * (n - 1) / 2..n * (n + 1) / 2]
}

impl DepthMap {
    /// The fraction of light reaching the world point `p_world` past the
    /// map's occluders, in `[0, 1]`: 1 lit, 0 in full shadow, between in
    /// the blurred boundary of the volume of darkness.
    ///
    /// Percentage-closer filtering (Reeves, Salesin and Cook 1987): the
    /// point is projected into the frame; `filter.samples` taps in the
    /// square footprint `filter.blur · width` texels wide, centred on it,
    /// each compare the point's depth minus the bias ([`ShadowFilter`]'s
    /// bias rule) with the stored depths of the 4 nearest texels and
    /// interpolate the 0/1 *results* bilinearly; the taps are averaged. So
    /// while the comparisons do not change, the result is continuous in the
    /// point's position, changing by at most 1 per texel moved along each
    /// map axis, across texel boundaries and the window's edges. The
    /// comparisons themselves are steps in the point's depth, and the slope
    /// term of the bias is measured at the nearest texel, so it can step
    /// when that texel changes; both matter only for points within the bias
    /// of a stored surface.
    ///
    /// Points behind a perspective frame's apex (z <= 0), and points whose
    /// footprint lies wholly outside the window, are lit (1): texels beyond
    /// the map's edges count as seeing nothing, so near the edge of the
    /// window visibility fades continuously to 1. Non-finite points are
    /// lit.
    #[must_use]
    pub fn visibility(&self, p_world: Vec3, filter: &ShadowFilter) -> f32 {
        self.visibility_clamped(p_world, &filter.clamped())
    }

    /// [`DepthMap::visibility`] with a filter that is already clamped
    /// ([`ShadowFilter::clamped`], or one that passes
    /// [`ShadowFilter::validate`]), for a caller that looks up many points
    /// with the same filter: the same result, without clamping it again.
    /// An unclamped filter gives an unspecified visibility (still finite
    /// for finite fields, but not necessarily in `[0, 1]`).
    #[must_use]
    pub fn visibility_clamped(&self, p_world: Vec3, f: &ShadowFilter) -> f32 {
        if !p_world.is_finite() {
            return 1.0;
        }
        let frame = self.frame();
        let local = frame.to_local(p_world);
        let Some(window) = frame.window_of_local(local) else {
            return 1.0;
        };
        let (w, h) = (self.width() as f32, self.height() as f32);
        // Continuous texel coordinates: texel (x, y)'s centre is at (x, y).
        let n = window / frame.half_size();
        let u = (0.5 - 0.5 * n.x) * w - 0.5;
        let v = (0.5 - 0.5 * n.y) * h - 0.5;
        let side = f.blur * w;
        // (At least 0: an unclamped negative blur is a single tap, so that
        // the inside test below holds for every tap.)
        let half = (0.5 * side).max(0.0);
        // Wholly outside: every tap reads only texels beyond the edges.
        if !(u + half > -1.0 && u - half < w && v + half > -1.0 && v - half < h) {
            return 1.0;
        }
        let mut bias = f.bias;
        if f.slope_bias > 0.0 {
            bias += f.slope_bias * self.slope_near(u, v) * (half + 1.0);
        }
        let z = local.z - bias;
        // With a texel of slack around the footprint's reach, every tap's
        // 4 texels are inside the map: no edge tests.
        let inside =
            u - half >= 1.0 && u + half <= w - 2.0 && v - half >= 1.0 && v + half <= h - 2.0;
        if half == 0.0 || f.samples == 1 {
            let t = if inside {
                self.tap_inside(u, v, z)
            } else {
                self.tap(u, v, z)
            };
            return t.clamp(0.0, 1.0);
        }
        let pattern = taps(f.samples);
        let sum: f32 = if inside {
            pattern
                .iter()
                .map(|&o| self.tap_inside(u + o.x * side, v + o.y * side, z))
                .sum()
        } else {
            pattern
                .iter()
                .map(|&o| self.tap(u + o.x * side, v + o.y * side, z))
                .sum()
        };
        (sum / f.samples as f32).clamp(0.0, 1.0)
    }

    /// [`DepthMap::tap`] for `(u, v)` at least 1 texel inside the map's
    /// texel centres on every side, so that all 4 texels exist.
    #[inline]
    fn tap_inside(&self, u: f32, v: f32, z: f32) -> f32 {
        // u, v >= 0: truncation is the floor (and avoids a libm call); the
        // coordinates are below MAX_SIZE, so i32 holds them (a cheaper
        // conversion than to usize on x86-64).
        let (x, y) = (u as i32 as usize, v as i32 as usize);
        let (ax, ay) = (u - x as f32, v - y as f32);
        let w = self.width() as usize;
        let i = y * w + x;
        let (top, bottom) = (&self.depths()[i..i + 2], &self.depths()[i + w..i + w + 2]);
        let lit = |d: f32| f32::from(u8::from(z <= d));
        let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
        let top = lerp(lit(top[0]), lit(top[1]), ax);
        let bottom = lerp(lit(bottom[0]), lit(bottom[1]), ax);
        lerp(top, bottom, ay)
    }

    /// 1 when texel `(x, y)` does not shadow depth `z` (or lies outside the
    /// map), else 0.
    #[inline]
    fn lit(&self, x: i64, y: i64, z: f32) -> f32 {
        let (w, h) = (i64::from(self.width()), i64::from(self.height()));
        if x < 0 || y < 0 || x >= w || y >= h {
            return 1.0;
        }
        if z > self.depths()[(y * w + x) as usize] {
            0.0
        } else {
            1.0
        }
    }

    /// One percentage-closer tap at continuous texel coordinates `(u, v)`:
    /// the bilinear interpolation of the 4 nearest texels' comparisons.
    #[inline]
    fn tap(&self, u: f32, v: f32, z: f32) -> f32 {
        let (fu, fv) = (u.floor(), v.floor());
        let (ax, ay) = (u - fu, v - fv);
        // Saturating casts; far-away coordinates read only outside texels.
        let (x, y) = (fu as i64, fv as i64);
        let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
        let top = lerp(self.lit(x, y, z), self.lit(x + 1, y, z), ax);
        let bottom = lerp(self.lit(x, y + 1, z), self.lit(x + 1, y + 1, z), ax);
        lerp(top, bottom, ay)
    }

    /// The stored depth slope `G` (frame units per texel) at the texel
    /// nearest `(u, v)`, clamped into the map (see [`ShadowFilter`]).
    #[inline]
    fn slope_near(&self, u: f32, v: f32) -> f32 {
        let (w, h) = (self.width() as usize, self.height() as usize);
        // Clamped to the map first, so truncation rounds (no libm call).
        // (Below MAX_SIZE: i32 holds them, a cheaper conversion.)
        let x = ((u.clamp(0.0, (w - 1) as f32) + 0.5) as i32 as usize).min(w - 1);
        let y = ((v.clamp(0.0, (h - 1) as f32) + 0.5) as i32 as usize).min(h - 1);
        self.slope_texel(x, y)
    }

    /// `G` at texel `(x, y)` (inside the map): [`DepthMap::slope_at`]'s
    /// value (tested at every texel), with a neighbour's difference read
    /// directly, +inf standing for "none" (beyond the edge, or seeing
    /// nothing).
    #[inline]
    fn slope_texel(&self, x: usize, y: usize) -> f32 {
        let (w, h) = (self.width() as usize, self.height() as usize);
        let d = self.depths();
        let i = y * w + x;
        let z0 = d[i];
        if !z0.is_finite() {
            return 0.0;
        }
        let diff = |n: f32| {
            let v = (n - z0).abs();
            if v.is_finite() {
                v
            } else {
                f32::INFINITY
            }
        };
        // The smaller difference along an axis, 0 when neither exists.
        let axis = |a: f32, b: f32| {
            let m = a.min(b);
            if m.is_finite() {
                m
            } else {
                0.0
            }
        };
        let none = f32::INFINITY;
        let left = if x > 0 { diff(d[i - 1]) } else { none };
        let right = if x + 1 < w { diff(d[i + 1]) } else { none };
        let top = if y > 0 { diff(d[i - w]) } else { none };
        let bottom = if y + 1 < h { diff(d[i + w]) } else { none };
        axis(left, right) + axis(top, bottom)
    }

    /// The stored depth slope `G` (frame units per texel) at texel `(x,
    /// y)` (inside the map), the straightforward way (the reference for
    /// [`DepthMap::slope_texel`]'s test): `|gx| + |gy|`, each the smaller finite
    /// difference to a neighbour along its axis (see [`ShadowFilter`]); 0
    /// where the texel sees nothing.
    #[cfg(test)]
    fn slope_at(&self, x: i64, y: i64) -> f32 {
        let (w, h) = (i64::from(self.width()), i64::from(self.height()));
        let at = |x: i64, y: i64| -> Option<f32> {
            (x >= 0 && y >= 0 && x < w && y < h).then(|| self.depths()[(y * w + x) as usize])
        };
        let z0 = self.depths()[(y * w + x) as usize];
        if !z0.is_finite() {
            return 0.0;
        }
        // The smaller finite difference to either neighbour along an axis.
        let axis = |a: Option<f32>, b: Option<f32>| -> f32 {
            let d = |n: Option<f32>| n.map(|n| (n - z0).abs()).filter(|d| d.is_finite());
            match (d(a), d(b)) {
                (Some(a), Some(b)) => a.min(b),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => 0.0,
            }
        };
        axis(at(x - 1, y), at(x + 1, y)) + axis(at(x, y - 1), at(x, y + 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `slope_texel` is `slope_at` at every texel: maps with holes (texels
    /// seeing nothing), edges, steps, one row and one column.
    #[test]
    fn slope_texel_is_slope_at() {
        let frame = projector::Frame::look_at(Vec3::ZERO, Vec3::Z, Vec3::Y)
            .unwrap()
            .with_window(projector::Projection::Perspective, Vec2::ONE)
            .unwrap();
        let mut state = 7u32;
        let mut next = move || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) as f32 / (1u32 << 24) as f32
        };
        for (w, h) in [(1, 1), (1, 9), (9, 1), (2, 2), (13, 7), (64, 33)] {
            let map = DepthMap::from_fn(frame, w, h, |x, y| {
                let r = next();
                if r < 0.15 {
                    f32::INFINITY
                } else if r < 0.3 {
                    5.0 + (x + y) as f32
                } else {
                    1.0 + r * 3.0
                }
            })
            .unwrap();
            for y in 0..h {
                for x in 0..w {
                    let fast = map.slope_texel(x as usize, y as usize);
                    let slow = map.slope_at(i64::from(x), i64::from(y));
                    assert_eq!(fast.to_bits(), slow.to_bits(), "{w}x{h} at ({x}, {y})");
                }
            }
        }
    }

    #[test]
    fn the_patterns_are_centred_latin_hypercubes() {
        assert_eq!(taps(1), &[Vec2::ZERO]);
        for n in 1..=MAX_SAMPLES {
            let pattern = taps(n);
            assert_eq!(pattern.len(), n as usize);
            let (mut columns, mut rows) = (vec![0; n as usize], vec![0; n as usize]);
            let mut mean = Vec2::ZERO;
            for &o in pattern {
                assert!(o.abs().max_element() < 0.5, "{n}: {o}");
                let cell = ((o + 0.5) * n as f32).floor();
                columns[cell.x as usize] += 1;
                rows[cell.y as usize] += 1;
                mean += o;
            }
            assert!(columns.iter().chain(&rows).all(|&c| c == 1), "{n}");
            assert!((mean / n as f32).abs().max_element() < 1e-5, "{n}: {mean}");
        }
        // A power of two: each cell of the 2 x 8, 4 x 4 and 8 x 2 grids
        // holds exactly one of 16 taps too.
        for (cols, rows) in [(2, 8), (4, 4), (8, 2)] {
            let mut cells = vec![0u32; 16];
            for &o in taps(16) {
                let o = o + 0.5;
                let (c, r) = ((o.x * cols as f32) as usize, (o.y * rows as f32) as usize);
                cells[r * cols + c] += 1;
            }
            assert!(cells.iter().all(|&c| c == 1), "{cols}x{rows}: {cells:?}");
        }
    }

    #[test]
    fn the_inside_tap_agrees_with_the_general_one() {
        let frame = projector::Frame::look_at(Vec3::ZERO, Vec3::Z, Vec3::Y).unwrap();
        let mut state = 7u32;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            (state >> 8) as f32 / (1u32 << 24) as f32
        };
        let map = DepthMap::from_fn(frame, 13, 9, |_, _| {
            if next() < 0.3 {
                f32::INFINITY
            } else {
                2.0 + next()
            }
        })
        .unwrap();
        for _ in 0..10_000 {
            let (u, v, z) = (next() * 11.0, next() * 7.0, 2.0 + next());
            assert_eq!(map.tap_inside(u, v, z), map.tap(u, v, z), "{u} {v} {z}");
        }
    }

    #[test]
    fn validate_names_the_field() {
        assert!(ShadowFilter::default().validate().is_ok());
        let cases = [
            (
                ShadowFilter {
                    blur: -0.1,
                    ..Default::default()
                },
                "blur",
            ),
            (
                ShadowFilter {
                    blur: f32::NAN,
                    ..Default::default()
                },
                "blur",
            ),
            (
                ShadowFilter {
                    samples: 0,
                    ..Default::default()
                },
                "samples",
            ),
            (
                ShadowFilter {
                    samples: 257,
                    ..Default::default()
                },
                "samples",
            ),
            (
                ShadowFilter {
                    bias: -1.0,
                    ..Default::default()
                },
                "bias",
            ),
            (
                ShadowFilter {
                    slope_bias: f32::INFINITY,
                    ..Default::default()
                },
                "slope_bias",
            ),
        ];
        for (filter, name) in cases {
            let e = filter.validate().unwrap_err();
            assert!(
                matches!(e.kind(), ErrorKind::BadFilter { field, .. } if *field == name),
                "{e}"
            );
            assert!(e.to_string().contains(name));
        }
    }
}
