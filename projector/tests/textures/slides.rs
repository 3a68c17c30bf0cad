//! Slides: a white slide changes nothing, intensity mixes from white, the
//! image appears unmirrored.

use super::*;
use lightrig_projector::{Blur, Slide, TextureErrorKind};

fn rgb(w: usize, h: usize, f: impl Fn(usize, usize) -> [f32; 3]) -> Arc<MipImage> {
    let mut data = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        for x in 0..w {
            data.extend(f(x, y));
        }
    }
    Arc::new(MipImage::from_pixels(w, h, &["R", "G", "B"], data).unwrap())
}

proptest! {
    #[test]
    fn a_white_slide_changes_nothing(f in frame(), p in v3(30.0), intensity in 0.0f32..=1.0, width in 0.0f32..3.0, repeat in prop::bool::ANY) {
        let wrap = if repeat { Wrap::Repeat } else { Wrap::Clamp };
        let slide = Slide::new(rgb(5, 3, |_, _| [1.0; 3])).unwrap()
            .with_intensity(intensity).unwrap().with_wrap(wrap)
            .with_blur(Blur::constant(width).unwrap());
        prop_assert_eq!(slide.filter(p, &f), Vec3::ONE);
    }

    #[test]
    fn filters_mix_from_white_and_stay_non_negative(img in image(), f in frame(), p in v3(30.0), intensity in 0.0f32..=1.0, wrap in wrap()) {
        let slide = Slide::new(img).unwrap().with_wrap(wrap).with_intensity(intensity).unwrap();
        let got = slide.filter(p, &f);
        prop_assert!(got.min_element() >= 0.0);
        let c = match f.project(p) {
            Some(q) => slide.color(q.st, 0.0),
            None => slide.outside_color(),
        };
        prop_assert!((got - (Vec3::ONE + (c - Vec3::ONE) * intensity)).abs().max_element() < 1e-6);
    }
}

#[test]
fn a_slide_appears_unmirrored_from_behind_the_light() {
    // Red top left, green top right, blue bottom left, white bottom right.
    let img = rgb(2, 2, |x, y| match (x, y) {
        (0, 0) => [1.0, 0.0, 0.0],
        (1, 0) => [0.0, 1.0, 0.0],
        (0, 1) => [0.0, 0.0, 1.0],
        _ => [1.0, 1.0, 1.0],
    });
    let light = wall_frame(Vec2::splat(1.0));
    let slide = Slide::new(img).unwrap();
    // Seen from behind the light (looking down −Z), world −X is left.
    let at = |x: f32, y: f32| slide.filter(Vec3::new(x, y, -4.0), &light);
    assert_eq!(at(-3.0, 3.0), Vec3::new(1.0, 0.0, 0.0));
    assert_eq!(at(3.0, 3.0), Vec3::new(0.0, 1.0, 0.0));
    assert_eq!(at(-3.0, -3.0), Vec3::new(0.0, 0.0, 1.0));
    assert_eq!(at(3.0, -3.0), Vec3::ONE);
    // Half strength: halfway to white.
    let half = slide.clone().with_intensity(0.5).unwrap();
    assert_eq!(
        half.filter(Vec3::new(-3.0, 3.0, -4.0), &light),
        Vec3::new(1.0, 0.5, 0.5)
    );
    // Black outside the window: the light is cut there.
    let black = slide.with_wrap(Wrap::Black);
    assert_eq!(
        black.filter(Vec3::new(-30.0, 0.0, -4.0), &light),
        Vec3::ZERO
    );
    assert_eq!(black.filter(Vec3::new(0.0, 0.0, 4.0), &light), Vec3::ZERO);
}

#[test]
fn slides_keep_bright_values_and_read_gray_images() {
    let img =
        Arc::new(MipImage::from_pixels(1, 1, &["R", "G", "B"], vec![4.0, -1.0, 0.5]).unwrap());
    let slide = Slide::new(img).unwrap();
    assert_eq!(slide.color(Vec2::splat(0.5), 0.0), Vec3::new(4.0, 0.0, 0.5));
    let slide = Slide::new(gray(1, 1, |_, _| 0.25)).unwrap();
    assert_eq!(slide.color(Vec2::splat(0.5), 0.0), Vec3::splat(0.25));
    let ya = Arc::new(MipImage::from_pixels(1, 1, &["Y", "A"], vec![0.25, 0.5]).unwrap());
    assert_eq!(
        Slide::new(ya).unwrap().color(Vec2::ZERO, 0.0),
        Vec3::splat(0.25)
    );
    // Two unnamed channels: which is the color is unclear, an error.
    let two = Arc::new(
        MipImage::from_pixels(1, 1, &["mask", "depth"], vec![0.0, 1.0])
            .unwrap()
            .with_path("m.exr"),
    );
    let e = Slide::new(two).unwrap_err();
    assert!(matches!(e.kind(), TextureErrorKind::MissingChannel { .. }));
    assert!(
        e.to_string().starts_with("m.exr: no channel `R, G, B`"),
        "{e}"
    );
}
