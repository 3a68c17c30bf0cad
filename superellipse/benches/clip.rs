//! Nanoseconds per `Superellipse::clip` for the round, rounded-rectangle and
//! rectangle shapes, over pre-made points from a fixed-seed xorshift that
//! cover the inside, the edge zone and the outside.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec2;
use superellipse::{EdgeCurve, Edges, Superellipse};

/// Points per shape: a power of two, so the index wraps with a mask.
const POINTS: usize = 4096;

/// Marsaglia's xorshift32 with a fixed seed, mapped to `[-1, 1)`.
fn points() -> Vec<Vec2> {
    let mut state = 0x9E37_79B9u32;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        (state >> 8) as f32 / (1u32 << 23) as f32 - 1.0
    };
    // Over [-3.5, 3.5] x [-1.75, 1.75]: inside, in the edge zone and
    // outside the shapes below in the proportions that `clip` prints.
    (0..POINTS)
        .map(|_| Vec2::new(3.5 * next(), 1.75 * next()))
        .collect()
}

fn clip(c: &mut Criterion) {
    let pts = points();
    let edges = Edges {
        left: 1.0,
        right: 0.5,
        top: 0.5,
        bottom: 0.25,
    };
    let mut group = c.benchmark_group("clip");
    for (name, d) in [
        ("round_d1", 1.0),
        ("rounded_rect_d0.3", 0.3),
        ("rect_d0", 0.0),
    ] {
        let shape = Superellipse::new(2.5, 1.2, edges, d, EdgeCurve::Smoothstep).unwrap();
        let inside = pts.iter().filter(|&&p| shape.clip(p) == 1.0).count();
        let outside = pts.iter().filter(|&&p| shape.clip(p) == 0.0).count();
        let pct = |n: usize| 100 * n / POINTS;
        eprintln!(
            "{name}: {}% inside, {}% in the edge zone, {}% outside",
            pct(inside),
            pct(POINTS - inside - outside),
            pct(outside)
        );
        group.bench_function(name, |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) & (POINTS - 1);
                black_box(shape).clip(black_box(pts[i]))
            });
        });
        // The same shape over points of its edge zone only: the full
        // computation, with no early answer.
        let edge: Vec<Vec2> = pts
            .iter()
            .copied()
            .filter(|&p| {
                let c = shape.clip(p);
                c > 0.0 && c < 1.0
            })
            .collect();
        group.bench_function(format!("{name}_edge_zone"), |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % edge.len();
                black_box(shape).clip(black_box(edge[i]))
            });
        });
    }
    group.finish();
}

criterion_group!(benches, clip);
criterion_main!(benches);
