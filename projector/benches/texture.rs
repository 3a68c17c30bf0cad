//! Cost per lookup of the light textures: cookies and slides on a 512²
//! image, sharp and heavily blurred (the mip pyramid makes the cost the
//! same at any blur), and projected noise. Each measured iteration is one
//! call at one of 4096 world points from a fixed-seed xorshift generator,
//! spread over the light's window and beyond, in random order (the worst
//! case for the cache: the 512² RGBA pyramid is 5.6 MB); criterion's time
//! is nanoseconds per call.
//!
//! `cargo bench -p projector -- --warm-up-time 1 --measurement-time 2`

use criterion::{criterion_group, criterion_main, Criterion};
use glam::{Vec2, Vec3};
use lightrig_projector::{
    Blur, Channel, Cookie, Frame, MipImage, Noise, NoiseMode, Projection, Slide, Wrap,
};
use std::hint::black_box;
use std::sync::Arc;

/// How many points each benchmark cycles through (a power of two).
const N: usize = 4096;

/// The image size.
const SIZE: usize = 512;

/// Marsaglia's xorshift32, fixed seed: no `rand` dependency.
struct XorShift(u32);

impl XorShift {
    fn next_u32(&mut self) -> u32 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        self.0 = x;
        x
    }

    /// Uniform in [lo, hi).
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        let unit = (self.next_u32() >> 8) as f32 / (1u32 << 24) as f32;
        lo + (hi - lo) * unit
    }
}

/// A light at the origin looking down −Z with a 90-degree window, and
/// points in front of it at depths 1 to 20, over (s, t) in [−0.1, 1.1]².
fn scene() -> (Frame, Vec<Vec3>) {
    let light = Frame::look_at(Vec3::ZERO, -Vec3::Z, Vec3::Y)
        .unwrap()
        .with_window(Projection::Perspective, Vec2::ONE)
        .unwrap();
    let mut rng = XorShift(0x2468_ace1);
    let points = (0..N)
        .map(|_| {
            let st = Vec2::new(rng.range(-0.1, 1.1), rng.range(-0.1, 1.1));
            light.unproject(st, rng.range(1.0, 20.0))
        })
        .collect();
    (light, points)
}

/// A 512² RGBA image: a leafy pattern of overlapping sines.
fn image() -> Arc<MipImage> {
    let mut data = Vec::with_capacity(SIZE * SIZE * 4);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (u, v) = (x as f32 / SIZE as f32, y as f32 / SIZE as f32);
            let leaf = (0.5 + 0.5 * (u * 37.0).sin() * (v * 23.0 + u * 5.0).cos()).clamp(0.0, 1.0);
            data.extend([leaf, u, v, 1.0 - leaf]);
        }
    }
    Arc::new(MipImage::from_pixels(SIZE, SIZE, &["R", "G", "B", "A"], data).unwrap())
}

/// Measures `f` on each point in turn, one call per iteration.
fn per_call<T>(c: &mut Criterion, name: &str, points: &[Vec3], f: impl Fn(Vec3) -> T) {
    c.bench_function(name, |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & (N - 1);
            f(black_box(points[i]))
        });
    });
}

fn textures(c: &mut Criterion) {
    let (light, points) = scene();
    let img = image();
    // Sharp: bilinear at level 0. Large: a quarter of the window (128
    // texels, level 7) at every depth. Growing: sharp at depth 1 to a
    // quarter of the window at depth 20, the television-set case.
    let blurs = [
        ("sharp", Blur::NONE),
        ("large_blur", Blur::constant(0.25).unwrap()),
        ("growing_blur", Blur::new(0.0, 1.0, 0.25, 20.0).unwrap()),
    ];
    for (name, blur) in blurs {
        let cookie = Cookie::new(img.clone(), Channel::A)
            .unwrap()
            .with_blur(blur)
            .with_wrap(Wrap::Black);
        per_call(c, &format!("cookie/{name}"), &points, |p| {
            cookie.factor(p, &light)
        });
        let luma = Cookie::new(img.clone(), Channel::Luminance)
            .unwrap()
            .with_blur(blur);
        per_call(c, &format!("cookie_luminance/{name}"), &points, |p| {
            luma.factor(p, &light)
        });
        let slide = Slide::new(img.clone()).unwrap().with_blur(blur);
        per_call(c, &format!("slide/{name}"), &points, |p| {
            slide.filter(p, &light)
        });
    }
    // Cost against blur width: from 2 texels to the whole image, every
    // lookup is two bilinear reads, whatever the width.
    for width in [0.004, 0.03, 0.25, 1.0] {
        let cookie = Cookie::new(img.clone(), Channel::A)
            .unwrap()
            .with_blur(Blur::constant(width).unwrap());
        per_call(c, &format!("cookie/width_{width}"), &points, |p| {
            cookie.factor(p, &light)
        });
    }

    // The same sharp cookie over points in raster order (a 64 × 64 grid
    // scanned row by row at one depth), as a renderer's tiles visit them:
    // neighbouring lookups share cache lines.
    let raster: Vec<Vec3> = (0..N)
        .map(|i| {
            let st = Vec2::new((i % 64) as f32 + 0.5, (i / 64) as f32 + 0.5) / 64.0;
            light.unproject(st, 5.0)
        })
        .collect();
    let cookie = Cookie::new(img.clone(), Channel::A)
        .unwrap()
        .with_wrap(Wrap::Black);
    per_call(c, "cookie/sharp_raster_order", &raster, |p| {
        cookie.factor(p, &light)
    });

    for (name, mode) in [
        ("intensity", NoiseMode::Intensity),
        ("color", NoiseMode::Color),
    ] {
        for octaves in [1, 4] {
            let noise = Noise::new(mode, 17).with_octaves(octaves).unwrap();
            per_call(
                c,
                &format!("noise/{name}/{octaves}_octaves"),
                &points,
                |p| noise.factor(p, &light),
            );
        }
    }
}

criterion_group!(benches, textures);
criterion_main!(benches);
