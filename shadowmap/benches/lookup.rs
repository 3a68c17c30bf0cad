//! Nanoseconds per shadow-map lookup ([`DepthMap::visibility`]) with 1, 16
//! and 64 percentage-closer taps, on a 1024 x 1024 perspective map of a
//! bumpy occluder, over 4096 pre-made points from a fixed-seed xorshift
//! generator (spread through the frustum, in front of, on and behind the
//! occluder, so the mix of lit, dark and penumbra lookups is the same every
//! run). Each measured iteration of `visibility_1024` is one lookup; each
//! of `all_4096` is all 4096 points, one at a time
//! ([`DepthMap::visibility_clamped`]) or 8 at a time
//! ([`DepthMap::visibility_lanes`], `_lanes`), with the filter of the peer
//! scene's key light (`peers_key`: a footprint half a texel wide, 4 taps,
//! the constant and the default slope-scaled bias) and others.
//!
//! `cargo bench -p shadowmap -- --warm-up-time 1 --measurement-time 2`

use criterion::{criterion_group, criterion_main, Criterion};
use glam::{Vec2, Vec3};
use projector::{Frame, Projection};
use shadowmap::{DepthMap, ShadowFilter, LANES};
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

    let lanes: Vec<[[f32; LANES]; 3]> = points
        .chunks(LANES)
        .map(|c| {
            let axis = |a: fn(&Vec3) -> f32| std::array::from_fn(|i| a(&c[i]));
            [axis(|p| p.x), axis(|p| p.y), axis(|p| p.z)]
        })
        .collect();
    let mut group = c.benchmark_group("all_4096");
    group.throughput(criterion::Throughput::Elements(N as u64));
    for (name, filter) in [
        (
            "peers_key",
            ShadowFilter {
                blur: 0.0005,
                samples: 4,
                bias: 0.01,
                ..ShadowFilter::default()
            },
        ),
        (
            "1_sample",
            ShadowFilter {
                blur: 0.0,
                samples: 1,
                bias: 0.01,
                slope_bias: 0.0,
            },
        ),
        (
            "16_samples",
            ShadowFilter {
                blur: 0.004,
                samples: 16,
                bias: 1e-3,
                ..ShadowFilter::default()
            },
        ),
    ] {
        let filter = filter.clamped();
        group.bench_function(name, |b| {
            b.iter(|| black_box(run(&map, &points, &filter)));
        });
        group.bench_function(format!("{name}_lanes"), |b| {
            b.iter(|| black_box(run_lanes(&map, &lanes, &filter)));
        });
    }
    group.finish();
}

/// Every point looked up one at a time. Out of line, so that a profiler
/// (`valgrind --tool=callgrind`) can count its instructions per call and
/// so per lookup.
#[inline(never)]
fn run(map: &DepthMap, points: &[Vec3], filter: &ShadowFilter) -> f32 {
    points
        .iter()
        .map(|&p| map.visibility_clamped(black_box(p), filter))
        .sum()
}

/// [`run`] 8 points at a time, from the same points laid out in lanes.
#[inline(never)]
fn run_lanes(map: &DepthMap, lanes: &[[[f32; LANES]; 3]], filter: &ShadowFilter) -> f32 {
    let mut sum = 0.0;
    for [x, y, z] in lanes {
        let v = map.visibility_lanes(black_box(x), y, z, u32::MAX, filter);
        sum += v.iter().sum::<f32>();
    }
    sum
}

criterion_group!(benches, lookups);
criterion_main!(benches);
