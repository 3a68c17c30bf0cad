//! Filtered lookups: constants stay constant, values stay in range, wrap
//! modes, mip levels, and the (s, t) placement of scale and offset.

use super::*;
use glam::Vec4;
use lightrig_projector::{Blur, Channel, Cookie, Texture};

proptest! {
    #[test]
    fn blur_of_a_constant_image_is_that_constant(
        w in 1usize..40, h in 1usize..40, c in -2.0f32..5.0,
        uv in v2(-3.0, 3.0), width in 0.0f32..10.0,
        repeat in prop::bool::ANY,
    ) {
        let img = MipImage::from_pixels(w, h, &["Y"], vec![c; w * h]).unwrap();
        // Every level holds the constant (to rounding) before any clamp...
        for l in 0..img.levels() {
            let (lw, lh) = img.level_size(l);
            for y in 0..lh {
                for x in 0..lw {
                    let t = img.texel(l, x, y, 0);
                    prop_assert!((t - c).abs() <= 1e-6 * c.abs().max(1.0), "level {l}: {t} vs {c}");
                }
            }
        }
        // ...and every lookup returns it exactly.
        let wrap = if repeat { Wrap::Repeat } else { Wrap::Clamp };
        prop_assert_eq!(img.sample(uv, width, wrap), Vec4::new(c, c, c, 1.0));
    }

    #[test]
    fn lookups_stay_in_range(img in image(), uv in v2(-4.0, 4.0), width in 0.0f32..4.0, wrap in wrap()) {
        let got = img.sample(uv, width, wrap).to_array();
        let c = img.channels().len();
        // The color view: R G B (or the first channel) and A (1 if absent).
        let source = |i: usize| match (c, i) {
            (4, _) | (3, 0..=2) => Some(i),
            (1 | 2, 0..=2) => Some(0),
            (2, 3) => Some(1),
            _ => None,
        };
        for (i, v) in got.iter().enumerate() {
            match source(i) {
                Some(k) => {
                    let (mut lo, mut hi) = img.range(k);
                    if wrap == Wrap::Black {
                        lo = lo.min(0.0);
                        hi = hi.max(0.0);
                    }
                    prop_assert!(*v >= lo && *v <= hi, "channel {i}: {v} not in [{lo}, {hi}]");
                }
                None => prop_assert_eq!(*v, 1.0),
            }
        }
    }

    #[test]
    fn every_level_keeps_the_mean(img in image()) {
        let c = img.channels().len();
        let mean = |l: usize, k: usize| {
            let (w, h) = img.level_size(l);
            let mut s = 0.0f64;
            for y in 0..h {
                for x in 0..w {
                    s += f64::from(img.texel(l, x, y, k));
                }
            }
            s / (w * h) as f64
        };
        for k in 0..c {
            let m0 = mean(0, k);
            for l in 1..img.levels() {
                prop_assert!((mean(l, k) - m0).abs() < 1e-5, "level {l} channel {k}");
            }
        }
    }

    #[test]
    fn repeat_has_period_one(img in image(), uv in v2(0.0, 1.0), k in (-3i32..3, -3i32..3), width in 0.0f32..0.5) {
        let shifted = uv + Vec2::new(k.0 as f32, k.1 as f32);
        let a = img.sample(uv, width, Wrap::Repeat);
        let b = img.sample(shifted, width, Wrap::Repeat);
        prop_assert!((a - b).abs().max_element() < 1e-4, "{a} vs {b}");
    }

    #[test]
    fn st_and_uv_are_inverse(scale in v2(0.1, 4.0), neg in (prop::bool::ANY, prop::bool::ANY), offset in v2(-3.0, 3.0), st in v2(-2.0, 3.0)) {
        let scale = Vec2::new(if neg.0 { -scale.x } else { scale.x }, if neg.1 { -scale.y } else { scale.y });
        let tex = Texture::new(gray(1, 1, |_, _| 0.0)).with_scale(scale).unwrap().with_offset(offset).unwrap();
        prop_assert!((tex.uv(st) - (st * scale + offset)).length() < 1e-6);
        prop_assert!((tex.st(tex.uv(st)) - st).length() < 1e-4);
    }

    /// Projection and its inverse agree through a texture's scale, offset
    /// and wrap: the world point unprojected from a texel's centre (in any
    /// repeat of the image) looks up that texel's value.
    #[test]
    fn a_texel_unprojected_looks_up_as_itself(
        f in frame(), (w, h) in (1usize..9, 1usize..9), (i, j) in (0usize..9, 0usize..9),
        tile in (-2i32..3, -2i32..3), scale in v2(0.5, 3.0), offset in v2(-2.0, 2.0),
        depth in 0.5f32..10.0, wrap in wrap(),
    ) {
        let (i, j) = (i % w, j % h);
        let value = |x: usize, y: usize| (y * w + x) as f32 / (w * h) as f32;
        let cookie = Cookie::new(gray(w, h, value), Channel::Luminance).unwrap()
            .with_wrap(wrap).with_scale(scale).unwrap().with_offset(offset).unwrap()
            .with_blur(Blur::NONE);
        // The centre of texel (i, j): row 0 at v = 1.
        let mut uv = Vec2::new((i as f32 + 0.5) / w as f32, 1.0 - (j as f32 + 0.5) / h as f32);
        if wrap == Wrap::Repeat {
            uv += Vec2::new(tile.0 as f32, tile.1 as f32);
        }
        let st = cookie.texture().st(uv);
        let p = f.unproject(st, depth);
        let got = cookie.factor(p, &f);
        // Round trip error of the frame (~1e-4 in st) moves the lookup a
        // fraction of a texel; neighbours differ by at most 1/h.
        prop_assert!((got - value(i, j)).abs() < 2e-3, "{got} vs {}", value(i, j));
    }
}

#[test]
fn texel_centres_look_up_exactly_and_row_zero_is_on_top() {
    let img = gray(4, 2, |x, y| (y * 4 + x) as f32);
    for y in 0..2 {
        for x in 0..4 {
            let uv = Vec2::new((x as f32 + 0.5) / 4.0, 1.0 - (y as f32 + 0.5) / 2.0);
            assert_eq!(img.sample(uv, 0.0, Wrap::Clamp).x, (y * 4 + x) as f32);
        }
    }
    // Halfway between two texels: their mean.
    assert_eq!(img.sample(Vec2::new(0.25, 0.75), 0.0, Wrap::Clamp).x, 0.5);
}

#[test]
fn wrap_modes_outside_the_image() {
    let img = gray(2, 2, |x, y| [[0.25, 0.5], [0.75, 1.0]][y][x]);
    let at = |u: f32, v: f32, wrap| img.sample(Vec2::new(u, v), 0.0, wrap).x;
    // Clamp: the nearest edge texel, however far out.
    assert_eq!(at(-5.0, 0.75, Wrap::Clamp), 0.25);
    assert_eq!(at(7.0, -0.3, Wrap::Clamp), 1.0);
    // Repeat: the image again; between the last and first column, their mean.
    assert_eq!(at(1.25, 0.75, Wrap::Repeat), 0.25);
    assert_eq!(at(-0.25, 0.25, Wrap::Repeat), 1.0);
    assert_eq!(at(1.0, 0.75, Wrap::Repeat), 0.375);
    // Black: 0 beyond half a texel, fading across the edge.
    assert_eq!(at(-0.5, 0.75, Wrap::Black), 0.0);
    assert_eq!(at(3.0, 0.75, Wrap::Black), 0.0);
    assert_eq!(at(0.0, 0.75, Wrap::Black), 0.125);
    // Black also at every blur.
    assert_eq!(img.sample(Vec2::new(2.5, 0.5), 5.0, Wrap::Black).x, 0.0);
}

#[test]
fn wide_blur_reaches_the_mean_and_grows_continuously() {
    // A fine checker: sharp at width 0, its mean when blurred.
    let img = gray(64, 64, |x, y| ((x + y) % 2) as f32);
    let uv = Vec2::new((10.0 + 0.5) / 64.0, 1.0 - (20.0 + 0.5) / 64.0);
    assert_eq!(img.sample(uv, 0.0, Wrap::Clamp).x, 0.0);
    assert!((img.sample(uv, 0.5, Wrap::Clamp).x - 0.5).abs() < 1e-6);
    assert!((img.sample(uv, f32::INFINITY, Wrap::Clamp).x - 0.5).abs() < 1e-6);
    // No jumps between levels: small width steps make small changes.
    let mut last = img.sample(uv, 0.0, Wrap::Clamp).x;
    for k in 1..=400 {
        let v = img.sample(uv, k as f32 * 0.0005, Wrap::Clamp).x;
        assert!(
            (v - last).abs() < 0.05,
            "width {}: {last} -> {v}",
            k as f32 * 0.0005
        );
        last = v;
    }
    // NaN and negative widths are sharp lookups.
    assert_eq!(img.sample(uv, f32::NAN, Wrap::Clamp).x, 0.0);
    assert_eq!(img.sample(uv, -1.0, Wrap::Clamp).x, 0.0);
}

#[test]
fn scale_tiles_and_offset_slides_the_image() {
    let img = gray(2, 1, |x, _| x as f32);
    let tex = Texture::new(img.clone())
        .with_wrap(Wrap::Repeat)
        .with_scale(Vec2::new(2.0, 1.0))
        .unwrap();
    // Two copies across the window: st.x = 0.125 and 0.625 both hit column 0.
    assert_eq!(tex.sample(Vec2::new(0.125, 0.5), 0.0).x, 0.0);
    assert_eq!(tex.sample(Vec2::new(0.625, 0.5), 0.0).x, 0.0);
    assert_eq!(tex.sample(Vec2::new(0.375, 0.5), 0.0).x, 1.0);
    let tex = Texture::new(img).with_offset(Vec2::new(0.5, 0.0)).unwrap();
    assert_eq!(tex.sample(Vec2::new(0.25, 0.5), 0.0).x, 1.0);
    assert!(Texture::new(gray(1, 1, |_, _| 0.0))
        .with_scale(Vec2::new(0.0, 1.0))
        .is_err());
    assert!(Texture::new(gray(1, 1, |_, _| 0.0))
        .with_offset(Vec2::new(f32::NAN, 1.0))
        .is_err());
}

#[test]
fn non_finite_coordinates_look_up_as_outside() {
    let img = gray(2, 2, |x, _| x as f32);
    let nan = Vec2::new(f32::NAN, 0.5);
    assert_eq!(img.sample(nan, 0.0, Wrap::Black).x, 0.0);
    // The border mean of a 2 × 2 image is its mean.
    assert_eq!(img.sample(nan, 0.0, Wrap::Clamp).x, 0.5);
}

#[test]
fn blur_grows_linearly_with_depth_and_is_clamped_outside() {
    let b = Blur::new(0.01, 2.0, 0.11, 12.0).unwrap();
    assert_eq!(b.width(0.0), 0.01);
    assert_eq!(b.width(2.0), 0.01);
    assert!((b.width(7.0) - 0.06).abs() < 1e-7);
    assert_eq!(b.width(12.0), 0.11);
    assert_eq!(b.width(1e9), 0.11);
    assert_eq!(b.width(f32::NAN), 0.01);
    assert_eq!(Blur::constant(0.2).unwrap().width(-3.0), 0.2);
    assert_eq!(Blur::constant(0.2).unwrap().width(3.0), 0.2);
    assert_eq!(Blur::default(), Blur::NONE);
    assert!(Blur::new(-0.1, 0.0, 0.0, 1.0).is_err());
    assert!(Blur::new(0.0, 2.0, 0.0, 1.0).is_err());
    assert!(Blur::new(0.0, 0.0, f32::INFINITY, 1.0).is_err());
    let e = Blur::new(0.0, f32::NAN, 0.0, 1.0).unwrap_err();
    assert_eq!(e.to_string(), "`near_depth` must be finite, got NaN");
}
