//! Cost per call of each falloff function, over 4096 pre-made inputs from
//! a fixed-seed xorshift generator (so every run measures the same mix of
//! branches). Each measured iteration is one call; criterion's time is
//! nanoseconds per call.
//!
//! `cargo bench -p falloff -- --warm-up-time 1 --measurement-time 2`

use criterion::{criterion_group, criterion_main, Criterion};
use falloff::{beam, beam_ratio, CutOnOff, DistanceFalloff, EdgeCurve};
use std::hint::black_box;

/// How many inputs each benchmark cycles through (a power of two).
const N: usize = 4096;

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

    fn inputs(&mut self, lo: f32, hi: f32) -> Vec<f32> {
        (0..N).map(|_| self.range(lo, hi)).collect()
    }
}

/// Measures `f` on each input in turn, one call per iteration.
fn per_call(c: &mut Criterion, name: &str, inputs: &[f32], f: impl Fn(f32) -> f32) {
    assert!(inputs.len() == N);
    c.bench_function(name, |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) & (N - 1);
            f(black_box(inputs[i]))
        });
    });
}

fn edge_curves(c: &mut Criterion) {
    let mut rng = XorShift(0x1234_5678);
    // Around a soft zone [0, 1], so all three branches of `step` are taken.
    let xs = rng.inputs(-0.5, 1.5);
    for curve in EdgeCurve::ALL {
        let name = format!("edge/{}", curve.name());
        per_call(c, &name, &xs, |x| {
            curve.step(black_box(0.0), black_box(1.0), x)
        });
    }
}

fn cut(c: &mut Criterion) {
    let mut rng = XorShift(0x9e37_79b9);
    let zs = rng.inputs(0.0, 12.0);
    let both = CutOnOff::new(2.0, 1.0, 8.0, 2.0, EdgeCurve::Smoothstep).unwrap();
    per_call(c, "cut/cuton_and_cutoff", &zs, |z| black_box(&both).eval(z));
    let none = CutOnOff::NONE;
    per_call(c, "cut/none", &zs, |z| black_box(&none).eval(z));
}

fn distance(c: &mut Criterion) {
    let mut rng = XorShift(0xdead_beef);
    // Half inside L = 2, half beyond.
    let ds = rng.inputs(0.0, 4.0);
    let clamp = DistanceFalloff::new(1.0, 4.0, 2.0, 2.0).unwrap();
    per_call(c, "distance/intensity", &ds, |d| {
        black_box(&clamp).intensity(d)
    });
    per_call(c, "distance/factor", &ds, |d| black_box(&clamp).factor(d));
    per_call(c, "distance/slope", &ds, |d| black_box(&clamp).slope(d));
    let flat = DistanceFalloff::new(1.0, 1.0, 2.0, 2.0).unwrap();
    per_call(c, "distance/intensity_flat", &ds, |d| {
        black_box(&flat).intensity(d)
    });
}

fn beams(c: &mut Criterion) {
    let mut rng = XorShift(0x0bad_cafe);
    // Angles up to a little past an edge of 0.4 rad.
    let thetas = rng.inputs(0.0, 0.5);
    per_call(c, "beam/n2", &thetas, |t| {
        beam(t, black_box(0.4), black_box(2.0))
    });
    per_call(c, "beam/n1", &thetas, |t| {
        beam(t, black_box(0.4), black_box(1.0))
    });
    let ratios = rng.inputs(0.0, 1.2);
    per_call(c, "beam/ratio_n3.5", &ratios, |r| {
        beam_ratio(r, black_box(3.5))
    });
}

criterion_group!(benches, edge_curves, cut, distance, beams);
criterion_main!(benches);
