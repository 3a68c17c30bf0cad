//! Nanoseconds per shadow-map lookup ([`DepthMap::visibility`]) with 1, 16
//! and 64 percentage-closer taps, on a 1024 x 1024 perspective map of a
//! bumpy occluder, over 4096 pre-made points from a fixed-seed xorshift
//! generator (spread through the frustum, in front of, on and behind the
//! occluder, so the mix of lit, dark and penumbra lookups is the same every
//! run). Each measured iteration is one lookup.
//!
//! `cargo bench -p shadowmap -- --warm-up-time 1 --measurement-time 2`

use criterion::{criterion_group, criterion_main, Criterion};
use glam::{Vec2, Vec3};
use projector::{Frame, Projection};
use shadowmap::{DepthMap, ShadowFilter};
use std::hint::black_box;

/// How many points each benchmark cycles through (a power of two).
const N: usize = 4096;
/// The map's side, pixels.
const SIZE: u32 = 1024;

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

/// The occluder's depth seen through window coordinate `w` (on z = 1): a
/// rippled surface around depth 8.
fn occluder_depth(w: Vec2) -> f32 {
    8.0 + 0.5 * (w.x * 23.0).sin() * (w.y * 17.0).cos()
}

fn lookups(c: &mut Criterion) {
    let frame = Frame::look_at(Vec3::new(0.0, 10.0, 0.0), Vec3::ZERO, -Vec3::Z)
        .unwrap()
        .with_window(Projection::Perspective, Vec2::splat(0.6))
        .unwrap();
    let map = DepthMap::from_fn(frame, SIZE, SIZE, |x, y| {
        let (_, dir) = DepthMap::pixel_ray(&frame, SIZE, SIZE, x, y);
        let local = frame.dir_to_local(dir);
        occluder_depth(Vec2::new(local.x, local.y))
    })
    .unwrap();
    let mut rng = XorShift(0x9e37_79b9);
    let points: Vec<Vec3> = (0..N)
        .map(|_| {
            let st = Vec2::new(rng.range(0.0, 1.0), rng.range(0.0, 1.0));
            frame.unproject(st, rng.range(6.5, 10.0))
        })
        .collect();

    let mut group = c.benchmark_group("visibility_1024");
    for samples in [1, 16, 64] {
        let filter = ShadowFilter {
            blur: 0.004,
            samples,
            bias: 1e-3,
            ..ShadowFilter::default()
        };
        group.bench_function(format!("{samples}_samples"), |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) & (N - 1);
                map.visibility(black_box(points[i]), black_box(&filter))
            });
        });
    }
    group.finish();
}

criterion_group!(benches, lookups);
criterion_main!(benches);
