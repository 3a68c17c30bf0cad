//! BVH build and camera rays per second on the Fig. 2 scene.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

#[path = "../tests/common/fig02.rs"]
mod fig02;

fn bvh_build(c: &mut Criterion) {
    let doc = fig02::fig02(160, 120, 1);
    c.bench_function("fig02 scene + BVH build", |b| {
        b.iter(|| black_box(render::Scene::from_document(black_box(&doc)).unwrap()))
    });
}

fn camera_rays(c: &mut Criterion) {
    let scene = render::Scene::from_document(&fig02::fig02(160, 120, 1)).unwrap();
    let options = render::RenderOptions {
        threads: 0,
        crop: None,
        progress: false,
    };
    let mut group = c.benchmark_group("fig02 160x120 1spp");
    group.throughput(criterion::Throughput::Elements(160 * 120));
    group.bench_function("render (camera rays)", |b| {
        b.iter(|| black_box(render::render(&scene, &options).unwrap()))
    });
    group.finish();
}

criterion_group!(benches, bvh_build, camera_rays);
criterion_main!(benches);
