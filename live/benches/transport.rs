//! What it costs to get a 1920×1080 frame onto the page: composing the
//! view (linear to 8-bit sRGB RGBA, what the server sends raw), against
//! encoding it as PNG or JPEG instead.

use criterion::{criterion_group, criterion_main, Criterion};
use image::ImageEncoder;
use lightrig_live::view::{compose, View};
use std::hint::black_box;
use std::path::Path;

fn frame() -> (render::Frame, glam::Vec3) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/fig02.rig");
    let mut doc = rig::load(&path).expect("examples/fig02.rig reads");
    doc.render.width = 1920;
    doc.render.height = 1080;
    doc.render.spp = 1;
    let scene = render::Scene::from_document(&doc).expect("scene");
    let frame = render::render(&scene, &render::RenderOptions::default()).expect("render");
    (frame, doc.render.background)
}

fn transport(c: &mut Criterion) {
    let (frame, bg) = frame();
    let view = View::default();
    let rgba = compose(&frame, bg, &view, None);
    let (w, h) = (frame.width, frame.height);
    let mut g = c.benchmark_group("frame_1920x1080");
    g.sample_size(10);
    g.bench_function("compose_rgba8", |b| {
        b.iter(|| black_box(compose(black_box(&frame), bg, &view, None)))
    });
    g.bench_function("encode_png_fast", |b| {
        b.iter(|| {
            let mut out = Vec::with_capacity(rgba.len() / 2);
            image::codecs::png::PngEncoder::new_with_quality(
                &mut out,
                image::codecs::png::CompressionType::Fast,
                image::codecs::png::FilterType::Sub,
            )
            .write_image(&rgba, w, h, image::ExtendedColorType::Rgba8)
            .unwrap();
            black_box(out)
        })
    });
    let rgb: Vec<u8> = rgba
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    g.bench_function("encode_jpeg_q90", |b| {
        b.iter(|| {
            let mut out = Vec::with_capacity(rgba.len() / 8);
            image::codecs::jpeg::JpegEncoder::new_with_quality(&mut out, 90)
                .write_image(&rgb, w, h, image::ExtendedColorType::Rgb8)
                .unwrap();
            black_box(out)
        })
    });
    g.finish();
}

criterion_group!(benches, transport);
criterion_main!(benches);
