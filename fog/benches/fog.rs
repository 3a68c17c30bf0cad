//! Cost per ray of [`Fog::integrate`] with a cheap, smooth analytic light
//! (a point light with a smooth inverse-square falloff), over 1024
//! pre-made rays and jitters from a fixed-seed xorshift generator. Each
//! measured iteration is one ray of length 20; criterion's time is
//! nanoseconds per ray.
//!
//! - `fog/steps{32,128}/{scatter,extinction,height}`: the whole ray lit;
//!   in-scatter only, with extinction, and with extinction and height
//!   falloff.
//! - `fog/spans/{whole,20pct}`: 128 steps over the ray, the whole ray vs a
//!   span covering 20% of it (the saving from span skipping).
//!
//! `cargo bench -p fog -- --warm-up-time 1 --measurement-time 2`

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec3;
use lightrig_fog::{Fog, HeightFalloff, Sampling, WHOLE_RAY};
use std::hint::black_box;

/// How many rays each benchmark cycles through (a power of two).
const N: usize = 1024;
/// The length of every ray, world units.
const T_MAX: f32 = 20.0;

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

/// A ray: origin, unit direction, jitter.
type Ray = (Vec3, Vec3, f32);

/// Rays from a camera near (0, 1, −10), looking roughly down +Z.
fn rays() -> Vec<Ray> {
    let mut rng = XorShift(0x2468_ace1);
    (0..N)
        .map(|_| {
            let origin = Vec3::new(rng.range(-0.5, 0.5), rng.range(0.5, 1.5), -10.0);
            let dir = Vec3::new(rng.range(-0.4, 0.4), rng.range(-0.3, 0.3), 1.0).normalize();
            (origin, dir, rng.range(0.0, 1.0))
        })
        .collect()
}

/// A point light at (0, 4, 0): intensity 10 with a smooth 1 / (1 + d²)
/// falloff, and the direction toward it.
#[inline]
fn light(p: Vec3) -> Option<(Vec3, Vec3)> {
    let d = Vec3::new(0.0, 4.0, 0.0) - p;
    let d2 = d.length_squared();
    Some((Vec3::splat(10.0 / (1.0 + d2)), d * d2.sqrt().recip()))
}

/// Measures one ray per iteration, cycling through `rays`.
fn per_ray(c: &mut Criterion, name: &str, fog: &Fog, spans: &[(f32, f32)], rays: &[Ray]) {
    c.bench_function(name, |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & (N - 1);
            let (origin, dir, jitter) = rays[i];
            black_box(fog).integrate(
                black_box(origin),
                black_box(dir),
                T_MAX,
                black_box(spans),
                jitter,
                light,
            )
        });
    });
}

fn fog_for(steps: u32) -> Fog {
    Fog::new(0.05, Vec3::new(0.9, 0.9, 1.0))
        .unwrap()
        .with_sampling(Sampling::Steps(steps))
        .unwrap()
}

fn steps(c: &mut Criterion) {
    let rays = rays();
    let height = HeightFalloff::new(0.0, 0.5).unwrap();
    for n in [32, 128] {
        let fog = fog_for(n);
        per_ray(c, &format!("fog/steps{n}/scatter"), &fog, WHOLE_RAY, &rays);
        let fog = fog.with_extinction(true);
        per_ray(
            c,
            &format!("fog/steps{n}/extinction"),
            &fog,
            WHOLE_RAY,
            &rays,
        );
        let fog = fog.with_height(Some(height));
        per_ray(c, &format!("fog/steps{n}/height"), &fog, WHOLE_RAY, &rays);
    }
}

fn spans(c: &mut Criterion) {
    let rays = rays();
    let fog = fog_for(128).with_extinction(true);
    per_ray(c, "fog/spans/whole", &fog, WHOLE_RAY, &rays);
    let span = [(0.4 * T_MAX, 0.6 * T_MAX)];
    per_ray(c, "fog/spans/20pct", &fog, &span, &rays);
}

criterion_group!(benches, steps, spans);
criterion_main!(benches);
