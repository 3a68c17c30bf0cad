//! Cookies: a white cookie changes nothing, factors stay in [0, 1],
//! channels and invert, and a checker's edges land where the frame says.

use super::*;
use lightrig_projector::{Blur, Channel, Cookie, TextureErrorKind};

fn blur() -> impl Strategy<Value = Blur> {
    (0.0f32..2.0, -5.0f32..5.0, 0.0f32..2.0, 0.0f32..20.0)
        .prop_map(|(nb, nd, fb, extra)| Blur::new(nb, nd, fb, nd + extra).unwrap())
}

proptest! {
    #[test]
    fn a_constant_white_cookie_changes_nothing(
        f in frame(), own in prop::option::of(frame()), p in v3(30.0), b in blur(),
        repeat in prop::bool::ANY, intensity in 0.0f32..=1.0,
        scale in v2(0.2, 5.0), offset in v2(-3.0, 3.0), (w, h) in (1usize..20, 1usize..20),
    ) {
        let wrap = if repeat { Wrap::Repeat } else { Wrap::Clamp };
        let mut cookie = Cookie::new(gray(w, h, |_, _| 1.0), Channel::Luminance).unwrap()
            .with_blur(b).with_wrap(wrap).with_intensity(intensity).unwrap()
            .with_scale(scale).unwrap().with_offset(offset).unwrap();
        if let Some(own) = own {
            cookie = cookie.with_frame(own);
        }
        prop_assert_eq!(cookie.factor(p, &f), 1.0);
        // A black matte inverted is white too.
        let inverted = Cookie::new(gray(w, h, |_, _| 0.0), Channel::R).unwrap()
            .with_invert(true).with_blur(b).with_wrap(wrap);
        prop_assert_eq!(inverted.factor(p, &f), 1.0);
    }

    #[test]
    fn factors_stay_in_zero_one(
        img in image(), f in frame(), p in v3(30.0), b in blur(), wrap in wrap(),
        invert in prop::bool::ANY, intensity in 0.0f32..=1.0,
    ) {
        let cookie = Cookie::new(img, Channel::R).unwrap()
            .with_blur(b).with_wrap(wrap).with_invert(invert).with_intensity(intensity).unwrap();
        let k = cookie.factor(p, &f);
        prop_assert!((0.0..=1.0).contains(&k), "{k}");
        // The factor is 1 − intensity · (1 − v) of the matte value.
        if let Some(q) = f.project(p) {
            let v = cookie.value(q.st, b.width(q.depth));
            prop_assert!((0.0..=1.0).contains(&v));
            prop_assert_eq!(k, 1.0 - intensity * (1.0 - v));
        }
    }
}

#[test]
fn channel_selection_and_invert() {
    let img = Arc::new(
        MipImage::from_pixels(
            1,
            1,
            &["R", "G", "B", "A", "leaf.mask"],
            vec![0.1, 0.2, 0.3, 0.4, 0.9],
        )
        .unwrap(),
    );
    let value = |ch: Channel, invert: bool| {
        Cookie::new(img.clone(), ch)
            .unwrap()
            .with_invert(invert)
            .value(Vec2::splat(0.5), 0.0)
    };
    assert_eq!(value(Channel::R, false), 0.1);
    assert_eq!(value(Channel::G, false), 0.2);
    assert_eq!(value(Channel::B, false), 0.3);
    assert_eq!(value(Channel::A, false), 0.4);
    assert_eq!(value(Channel::Named("leaf.mask".into()), false), 0.9);
    let luma = 0.2126 * 0.1 + 0.7152 * 0.2 + 0.0722 * 0.3;
    assert!((value(Channel::Luminance, false) - luma).abs() < 1e-6);
    assert!((value(Channel::A, true) - 0.6).abs() < 1e-6);
    assert!((value(Channel::Named("leaf.mask".into()), true) - 0.1).abs() < 1e-6);
    // Names parse as the built-in selections or as named channels.
    assert_eq!("a".parse::<Channel>().unwrap(), Channel::A);
    assert_eq!("luminance".parse::<Channel>().unwrap(), Channel::Luminance);
    assert_eq!(
        "leaf.mask".parse::<Channel>().unwrap(),
        Channel::Named("leaf.mask".into())
    );
    // A channel the image lacks is an error naming the file and the channels it has.
    let gray_img = Arc::new(
        MipImage::from_pixels(1, 1, &["Y"], vec![0.5])
            .unwrap()
            .with_path("dapple.png"),
    );
    let e = Cookie::new(gray_img.clone(), Channel::A).unwrap_err();
    assert!(matches!(e.kind(), TextureErrorKind::MissingChannel { .. }));
    assert_eq!(e.path(), Some(std::path::Path::new("dapple.png")));
    assert_eq!(
        e.to_string(),
        "dapple.png: no channel `A` (the image has Y)"
    );
    assert!(Cookie::new(gray_img.clone(), Channel::Named("mask".into())).is_err());
    // A gray image serves R, G, B and luminance.
    assert_eq!(
        Cookie::new(gray_img, Channel::B)
            .unwrap()
            .value(Vec2::ZERO, 0.0),
        0.5
    );
}

#[test]
fn values_outside_zero_one_are_clamped_before_invert() {
    let img = gray(1, 2, |_, y| [2.0, -1.0][y]);
    let c = Cookie::new(img.clone(), Channel::Luminance).unwrap();
    assert_eq!(c.value(Vec2::new(0.5, 0.9), 0.0), 1.0);
    assert_eq!(c.value(Vec2::new(0.5, 0.1), 0.0), 0.0);
    let c = c.with_invert(true);
    assert_eq!(c.value(Vec2::new(0.5, 0.9), 0.0), 0.0);
    assert!(Cookie::new(img.clone(), Channel::A).is_err());
    assert!(Cookie::new(img.clone(), Channel::R)
        .unwrap()
        .with_intensity(1.5)
        .is_err());
    assert!(Cookie::new(img, Channel::R)
        .unwrap()
        .with_intensity(f32::NAN)
        .is_err());
}

/// A checker matte of 4 × 4 cells of 16 × 16 texels, cell (0, 0) (top
/// left) white.
fn checker() -> Cookie {
    let img = gray(64, 64, |x, y| ((x / 16 + y / 16 + 1) % 2) as f32);
    Cookie::new(img, Channel::Luminance).unwrap()
}

/// Where a cookie's factor crosses 0.5 on the segment a..b (bisection).
fn crossing(cookie: &Cookie, frame: &Frame, a: Vec3, b: Vec3) -> Vec3 {
    let fa = cookie.factor(a, frame);
    assert!((fa - 0.5).abs() > 0.4 && (cookie.factor(b, frame) - fa).abs() > 0.8);
    let (mut lo, mut hi) = (0.0f32, 1.0f32);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if (cookie.factor(a.lerp(b, mid), frame) > 0.5) == (fa > 0.5) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    a.lerp(b, 0.5 * (lo + hi))
}

#[test]
fn a_checker_cookie_lands_where_the_frame_says() {
    // The light at the origin looks down −Z at a wall at z = −5 through a
    // window of half-size (0.8, 0.6): on the wall, s = k/4 is at
    // X = (2k/4 − 1) · 5 · 0.8 and t = k/4 at Y = (2k/4 − 1) · 5 · 0.6.
    let light = wall_frame(Vec2::new(0.8, 0.6));
    let cookie = checker();
    let d = 5.0;
    let x_of = |s: f32| (2.0 * s - 1.0) * d * 0.8;
    let y_of = |t: f32| (2.0 * t - 1.0) * d * 0.6;
    // Cell centres: white where (column + row) is even, row 0 at the top,
    // column 0 on the left as seen from behind the light (world −X).
    for row in 0..4 {
        for col in 0..4 {
            let s = (col as f32 + 0.5) / 4.0;
            let t = 1.0 - (row as f32 + 0.5) / 4.0;
            let p = Vec3::new(x_of(s), y_of(t), -d);
            let want = if (row + col) % 2 == 0 { 1.0 } else { 0.0 };
            assert_eq!(cookie.factor(p, &light), want, "cell ({col}, {row})");
        }
    }
    // The edges between cells, found by bisection along the wall.
    for k in 1..4 {
        let s = k as f32 / 4.0;
        let y = y_of(0.125 + 0.25 * (k % 2) as f32);
        let hit = crossing(
            &cookie,
            &light,
            Vec3::new(x_of(s - 0.1), y, -d),
            Vec3::new(x_of(s + 0.1), y, -d),
        );
        assert!(
            (hit.x - x_of(s)).abs() < 1e-3,
            "s = {s}: X {} vs {}",
            hit.x,
            x_of(s)
        );
        let t = k as f32 / 4.0;
        let x = x_of(0.125);
        let hit = crossing(
            &cookie,
            &light,
            Vec3::new(x, y_of(t - 0.1), -d),
            Vec3::new(x, y_of(t + 0.1), -d),
        );
        assert!(
            (hit.y - y_of(t)).abs() < 1e-3,
            "t = {t}: Y {} vs {}",
            hit.y,
            y_of(t)
        );
    }
    // Behind the light nothing projects: the clamp rule gives the border
    // mean (half the border cells are white).
    assert_eq!(cookie.factor(Vec3::new(0.0, 0.0, 3.0), &light), 0.5);
    assert_eq!(
        cookie
            .clone()
            .with_wrap(Wrap::Black)
            .factor(Vec3::new(0.0, 0.0, 3.0), &light),
        0.0
    );
    let half = cookie
        .clone()
        .with_wrap(Wrap::Black)
        .with_intensity(0.25)
        .unwrap();
    assert_eq!(half.factor(Vec3::new(0.0, 0.0, 3.0), &light), 0.75);
}

#[test]
fn a_cheated_frame_moves_the_pattern() {
    let light = wall_frame(Vec2::new(0.8, 0.6));
    // The same projection from 1.5 units to the right (+X) and 0.5 up: the
    // pattern on the wall moves with it.
    let cheat = Frame::look_at(Vec3::new(1.5, 0.5, 0.0), Vec3::new(1.5, 0.5, -1.0), Vec3::Y)
        .unwrap()
        .with_window(
            lightrig_projector::Projection::Perspective,
            Vec2::new(0.8, 0.6),
        )
        .unwrap();
    let plain = checker();
    let cheated = checker().with_frame(cheat);
    let d = 5.0;
    let x_of = |s: f32| (2.0 * s - 1.0) * d * 0.8;
    let y_of = |t: f32| (2.0 * t - 1.0) * d * 0.6;
    let y = y_of(0.625);
    let edge = |c: &Cookie, x0: f32| {
        crossing(
            c,
            &light,
            Vec3::new(x0 - 0.8, y, -d),
            Vec3::new(x0 + 0.8, y, -d),
        )
    };
    let a = edge(&plain, x_of(0.5));
    assert!((a.x - x_of(0.5)).abs() < 1e-3);
    let b = edge(&cheated, x_of(0.5) + 1.5);
    assert!((b.x - (x_of(0.5) + 1.5)).abs() < 1e-3, "{}", b.x);
    // Vertically too, and a point the light's own cookie leaves dark is lit
    // by the cheated one.
    let x = x_of(0.625);
    let c = crossing(
        &cheated,
        &light,
        Vec3::new(x + 1.5, y_of(0.4), -d),
        Vec3::new(x + 1.5, y_of(0.6), -d),
    );
    assert!((c.y - (y_of(0.5) + 0.5)).abs() < 1e-3, "{}", c.y);
    let p = Vec3::new(x_of(0.375), y_of(0.625), -d);
    assert_eq!(plain.factor(p, &light), 1.0);
    assert_eq!(cheated.factor(p, &light), 0.0);
}

#[test]
fn blur_grows_with_projection_distance() {
    // A checker of single-texel cells: sharp near the light, grey far away.
    let img = gray(32, 32, |x, y| ((x + y) % 2) as f32);
    let light = wall_frame(Vec2::splat(1.0));
    let cookie = Cookie::new(img, Channel::Luminance)
        .unwrap()
        .with_blur(Blur::new(0.0, 2.0, 0.5, 10.0).unwrap());
    // The centre of texel (16, 16) (value 0) at depth d.
    let st = Vec2::new(16.5 / 32.0, 1.0 - 16.5 / 32.0);
    let at = |d: f32| cookie.factor(light.unproject(st, d), &light);
    assert!(at(1.0).abs() < 1e-4);
    assert!(at(2.0).abs() < 1e-4);
    assert!((at(10.0) - 0.5).abs() < 1e-4);
    assert!((at(50.0) - 0.5).abs() < 1e-4);
    // In between, the blur and so the greyness grow with depth.
    let mut last = at(2.0);
    for k in 1..40 {
        let v = at(2.0 + 0.2 * k as f32);
        assert!(
            v >= last - 1e-4,
            "depth {}: {v} < {last}",
            2.0 + 0.2 * k as f32
        );
        last = v;
    }
}
