//! What the page shows of a frame: the beauty, one light's layer alone, or
//! the beauty of a soloed set of lights, with an exposure, as 8-bit sRGB
//! RGBA; the light's outline drawn over it on request.

use glam::Vec3;
use rayon::prelude::*;
use render::Frame;
use std::sync::OnceLock;

/// How one page looks at the frame (view only: the document is not
/// changed).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct View {
    /// Show only this light's layer (its EXR layer: what it alone adds).
    pub layer: Option<String>,
    /// Show the beauty of only these lights (the sum of their layers over
    /// the background); empty shows every light.
    pub solo: Vec<String>,
    /// Exposure in stops: the image is multiplied by 2^`exposure`.
    /// In [-16, 16]; default 0.
    pub exposure: f32,
}

/// The colors of the outline overlay (sRGB): where the light's outer
/// shape meets surfaces, and where its inner shape does.
pub const OUTER_COLOR: [u8; 3] = [255, 176, 0];
/// See [`OUTER_COLOR`].
pub const INNER_COLOR: [u8; 3] = [0, 220, 255];

/// The smallest linear value that encodes to each 8-bit sRGB code above
/// 0: `to_srgb8(x) >= k` exactly when `x >= THRESHOLDS[k - 1]`.
fn thresholds() -> &'static [f32; 255] {
    static T: OnceLock<[f32; 255]> = OnceLock::new();
    T.get_or_init(|| {
        let mut t = [0.0f32; 255];
        for (k, slot) in t.iter_mut().enumerate() {
            let code = k as u8 + 1;
            // Bisect on the bits of positive floats (ordered like the
            // values) in [0, 1].
            let (mut lo, mut hi) = (0u32, 1.0f32.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if render::output::to_srgb8(f32::from_bits(mid)) >= code {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            *slot = f32::from_bits(lo);
        }
        t
    })
}

/// Buckets of positive floats below 1 by their top bits (exponent and 8
/// bits of mantissa): each holds the code at its start and the one
/// threshold inside it, if any (the sRGB curve rises by less than one code
/// across a bucket, so there is at most one).
const BUCKET_SHIFT: u32 = 15;

fn buckets() -> &'static [(u8, f32)] {
    static B: OnceLock<Vec<(u8, f32)>> = OnceLock::new();
    B.get_or_init(|| {
        let t = thresholds();
        let n = (1.0f32.to_bits() >> BUCKET_SHIFT) as usize;
        (0..n)
            .map(|b| {
                let start = f32::from_bits((b as u32) << BUCKET_SHIFT);
                let end = f32::from_bits(((b as u32 + 1) << BUCKET_SHIFT) - 1);
                let code = t.partition_point(|&x| x <= start);
                let last = t.partition_point(|&x| x <= end);
                debug_assert!(last - code <= 1, "one threshold per bucket");
                let next = if last > code { t[code] } else { f32::INFINITY };
                (code as u8, next)
            })
            .collect()
    })
}

/// Linear to 8-bit sRGB, exactly [`render::output::to_srgb8`] (clamped to
/// [0, 1], NaN to 0), by a table lookup and one comparison instead of a
/// power.
#[inline]
#[must_use]
pub fn srgb8(linear: f32) -> u8 {
    // NaN and everything at or below 0 (-0.0 too) encode to 0.
    if linear.is_nan() || linear <= 0.0 {
        return 0;
    }
    if linear >= 1.0 {
        return 255;
    }
    let (code, next) = buckets()[(linear.to_bits() >> BUCKET_SHIFT) as usize];
    code + u8::from(linear >= next)
}

/// The linear RGB of every pixel of `frame` as `view` shows it (before
/// exposure): the beauty; the sum of the soloed lights' layers over the
/// background (`background` times 1 − alpha); or one layer alone. A light
/// `view` names that the frame has no layer for (a disabled light) adds
/// nothing.
fn pixel_rgb<'a>(
    frame: &'a Frame,
    background: Vec3,
    view: &'a View,
) -> impl Fn(usize) -> Vec3 + Sync + 'a {
    let layer = view
        .layer
        .as_ref()
        .map(|name| frame.lights.iter().find(|l| &l.name == name));
    let solo: Vec<_> = frame
        .lights
        .iter()
        .filter(|l| view.solo.contains(&l.name))
        .collect();
    let solo_on = !view.solo.is_empty();
    move |i| match layer {
        Some(Some(l)) => l.pixels[i],
        Some(None) => Vec3::ZERO,
        None if solo_on => {
            let sum: Vec3 = solo.iter().map(|l| l.pixels[i]).sum();
            sum + background * (1.0 - frame.beauty[i][3])
        }
        None => Vec3::from_slice(&frame.beauty[i][..3]),
    }
}

/// The frame as `view` shows it: 8-bit sRGB RGBA (alpha 255), row-major
/// over the frame's window, with `outline` (one byte per pixel: 1 outer,
/// 2 inner, see [`crate::outline`]) drawn over it when given.
#[must_use]
pub fn compose(frame: &Frame, background: Vec3, view: &View, outline: Option<&[u8]>) -> Vec<u8> {
    let n = frame.window.pixels();
    let mut out = vec![0u8; n * 4];
    let gain = 2f32.powf(view.exposure.clamp(-16.0, 16.0));
    let rgb = pixel_rgb(frame, background, view);
    out.par_chunks_mut(4 * 1024)
        .enumerate()
        .for_each(|(chunk, px)| {
            for (j, p) in px.chunks_exact_mut(4).enumerate() {
                let i = chunk * 1024 + j;
                let c = match outline.map(|o| o[i]) {
                    Some(1) => OUTER_COLOR,
                    Some(2) => INNER_COLOR,
                    _ => {
                        let c = rgb(i) * gain;
                        [srgb8(c.x), srgb8(c.y), srgb8(c.z)]
                    }
                };
                p[..3].copy_from_slice(&c);
                p[3] = 255;
            }
        });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb8_is_to_srgb8() {
        // Every code boundary and its neighbours, and a sweep.
        for &t in thresholds() {
            for x in [
                f32::from_bits(t.to_bits() - 1),
                t,
                f32::from_bits(t.to_bits() + 1),
            ] {
                assert_eq!(srgb8(x), render::output::to_srgb8(x), "{x}");
            }
        }
        for i in 0..=20_000 {
            let x = i as f32 / 10_000.0 - 0.5;
            assert_eq!(srgb8(x), render::output::to_srgb8(x), "{x}");
        }
        for x in [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            1e30,
            -0.0,
            0.0,
            1.0,
            f32::MIN_POSITIVE,
            1e-45,
        ] {
            assert_eq!(srgb8(x), render::output::to_srgb8(x), "{x}");
        }
        // Every float of [0, 1] whose bits are a multiple of 97 (about
        // 11 million of the 1.07 billion).
        let mut bits = 0u32;
        while bits <= 1.0f32.to_bits() {
            let x = f32::from_bits(bits);
            assert_eq!(srgb8(x), render::output::to_srgb8(x), "{x}");
            bits += 97;
        }
    }
}
