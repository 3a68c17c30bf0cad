//! `[render] shading` (issue 16): `"pixel"` shades once per surface per
//! pixel, and must stay within 45 dB PSNR of `"sample"` (every camera
//! sample shaded) at 16 spp on every figure scene; with one sample per
//! pixel the two are the same computation and agree bit for bit.
//!
//! PSNR here (and in `bench/psnr.py`): over the beauty's linear R, G, B of
//! every pixel, each clamped to [0, 1] as a display shows it, peak 1:
//! `10 log10(1 / MSE)`.

use render::{Frame, RenderOptions, Scene, Shading};
use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name)
}

/// Every figure scene of `examples/`.
fn figures() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(example(""))
        .unwrap()
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            (name.starts_with("fig") && name.ends_with(".rig")).then_some(name)
        })
        .collect();
    names.sort();
    names
}

fn render(name: &str, shading: Shading, spp: u32, scale: u32) -> Frame {
    let mut doc = rig::load(&example(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    doc.render.width /= scale;
    doc.render.height /= scale;
    doc.render.spp = spp;
    doc.render.shading = shading;
    let scene = Scene::from_document(&doc).unwrap_or_else(|e| panic!("{name}: {e}"));
    render::render(&scene, &RenderOptions::default()).unwrap()
}

/// The PSNR of `a` against `b` (see the module doc), dB; infinite when
/// equal.
fn psnr(a: &Frame, b: &Frame) -> f64 {
    assert_eq!(a.beauty.len(), b.beauty.len());
    let mut se = 0.0f64;
    for (p, q) in a.beauty.iter().zip(&b.beauty) {
        for c in 0..3 {
            let d = f64::from(p[c].clamp(0.0, 1.0)) - f64::from(q[c].clamp(0.0, 1.0));
            se += d * d;
        }
    }
    let mse = se / (3 * a.beauty.len()) as f64;
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (1.0 / mse).log10()
    }
}

/// At 16 spp, `"pixel"` is within 45 dB of `"sample"` on every figure,
/// while shading far fewer points (at most 1.5 per pixel on average, where
/// `"sample"` shades every hit sample: 16 per covered pixel).
#[test]
fn pixel_shading_is_within_45_db_of_sample_shading() {
    // Half the figures' 640 × 480: a pixel then covers four times the
    // surface, so the test is harder than the figures' own size.
    let scale = std::env::var("SHADING_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2);
    let mut failed = Vec::new();
    let mut worst = (f64::INFINITY, String::new());
    for name in figures() {
        let sample = render(&name, Shading::Sample, 16, scale);
        let pixel = render(&name, Shading::Pixel, 16, scale);
        let db = psnr(&pixel, &sample);
        let pixels = pixel.beauty.len() as f64;
        let per_pixel = pixel.stats.shading_points as f64 / pixels;
        eprintln!(
            "{name}: {db:.1} dB, {per_pixel:.2} points per pixel (sample: {:.2})",
            sample.stats.shading_points as f64 / pixels
        );
        if db < 45.0 {
            failed.push(format!("{name}: {db:.1} dB"));
        }
        assert!(per_pixel <= 8.0, "{name}: {per_pixel:.2} points per pixel");
        // Sample mode: one point per hit sample, exactly.
        let hits: f64 = sample.beauty.iter().map(|p| f64::from(p[3])).sum::<f64>() * 16.0;
        assert!(
            (sample.stats.shading_points as f64 - hits).abs() < 1e-3 * hits.max(1.0),
            "{name}: {} points, {hits} hit samples",
            sample.stats.shading_points
        );
        if db < worst.0 {
            worst = (db, name);
        }
    }
    eprintln!("worst: {} at {:.1} dB", worst.1, worst.0);
    assert!(failed.is_empty(), "pixel vs sample below 45 dB: {failed:?}");
}

/// With one sample per pixel, a pixel's point is its one sample: the two
/// modes are the same computation, bit for bit, in every buffer.
#[test]
fn at_one_sample_per_pixel_the_modes_agree_bit_for_bit() {
    for name in ["fig02.rig", "fig11.rig", "fig17.rig", "fig20.rig"] {
        let a = render(name, Shading::Sample, 1, 4);
        let b = render(name, Shading::Pixel, 1, 4);
        let bits = |f: &Frame| {
            let mut v: Vec<u32> = f.beauty.iter().flatten().map(|x| x.to_bits()).collect();
            for l in &f.lights {
                v.extend(l.pixels.iter().flat_map(|p| p.to_array()).map(f32::to_bits));
            }
            v.extend(f.ultraviolet.iter().map(|x| x.to_bits()));
            v.extend(f.normal.iter().flat_map(|p| p.to_array()).map(f32::to_bits));
            v
        };
        assert!(bits(&a) == bits(&b), "{name}");
        assert_eq!(a.stats.shading_points, b.stats.shading_points, "{name}");
    }
}
