//! Rasterized primary visibility against the traced reference
//! (DECISIONS.md: a path that changes what is sampled must agree with the
//! ray-traced path to 60 dB PSNR, its differences confined to silhouettes).
//!
//! Each case renders one shipped scene both ways and checks: the beauty's
//! PSNR (peak = the reference's brightest channel) is at least 60 dB; every
//! pixel that differs at all lies on a silhouette or contact of the traced
//! image (its 3 × 3 neighbourhood holds another object id, a miss, or a
//! depth jump of more than 2 %); and nearly every pixel is bit-identical,
//! because the raster only proposes triangles and the tracer's own
//! ray/triangle test decides.

use lightrig_render::{render, Frame, RenderOptions, Scene, Visibility};
use rig::{CameraProjection, Document, PixelFilter};
use std::path::Path;

fn example(name: &str, width: u32, height: u32, spp: u32) -> Document {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name);
    let mut doc = rig::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    doc.render.width = width;
    doc.render.height = height;
    doc.render.spp = spp;
    doc
}

/// The document rendered with `[render] visibility` set to `visibility`.
fn render_with(doc: &Document, visibility: Visibility) -> Frame {
    let mut doc = doc.clone();
    doc.render.visibility = visibility;
    let scene = Scene::from_document(&doc).expect("scene");
    render(&scene, &RenderOptions::default()).expect("render")
}

/// Whether pixel `i` of the traced frame is at a silhouette or contact.
fn silhouette(f: &Frame, i: usize) -> bool {
    let w = f.window.width() as i64;
    let h = f.window.height() as i64;
    let (x, y) = (i as i64 % w, i as i64 / w);
    let (id, z) = (f.id[i], f.depth[i]);
    for dy in -1..=1 {
        for dx in -1..=1 {
            let (u, v) = (x + dx, y + dy);
            if u < 0 || v < 0 || u >= w || v >= h {
                continue;
            }
            let j = (v * w + u) as usize;
            let zj = f.depth[j];
            if f.id[j] != id || !zj.is_finite() || !z.is_finite() {
                return true;
            }
            if (zj - z).abs() > 0.02 * z.min(zj) {
                return true;
            }
        }
    }
    false
}

struct Agreement {
    /// Fraction of the raster render's camera rays that went through the
    /// BVH (the traced render's is checked to be 1).
    bvh_fraction: f64,
    psnr: f64,
    differing: usize,
    off_silhouette: usize,
    pixels: usize,
}

fn compare(doc: &Document) -> Agreement {
    let traced = render_with(doc, Visibility::Trace);
    let raster = render_with(doc, Visibility::Raster);
    assert_eq!(traced.stats.bvh_camera_rays, traced.stats.camera_rays);
    let peak = traced
        .beauty
        .iter()
        .flat_map(|p| p[..3].iter().copied())
        .fold(0.0f32, f32::max) as f64;
    assert!(peak > 0.0, "the scene renders black");
    let (mut se, mut differing, mut off_silhouette) = (0.0f64, 0, 0);
    for (i, (a, b)) in traced.beauty.iter().zip(&raster.beauty).enumerate() {
        if a != b {
            differing += 1;
            if !silhouette(&traced, i) {
                off_silhouette += 1;
            }
        }
        for c in 0..3 {
            se += f64::from(a[c] - b[c]).powi(2);
        }
    }
    let mse = se / (3 * traced.beauty.len()) as f64;
    let psnr = if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (peak * peak / mse).log10()
    };
    Agreement {
        bvh_fraction: raster.stats.bvh_camera_rays as f64 / raster.stats.camera_rays as f64,
        psnr,
        differing,
        off_silhouette,
        pixels: traced.beauty.len(),
    }
}

fn check(name: &str, doc: &Document) {
    let a = compare(doc);
    eprintln!(
        "{name}: PSNR {:.1} dB, {} of {} pixels differ, {} of them off silhouettes; {:.2} % of camera rays traced",
        a.psnr,
        a.differing,
        a.pixels,
        a.off_silhouette,
        100.0 * a.bvh_fraction
    );
    // The raster really decided: only samples at edges were traced.
    assert!(
        a.bvh_fraction < 0.05,
        "{name}: {:.1} % of camera rays went through the BVH",
        100.0 * a.bvh_fraction
    );
    assert!(a.psnr >= 60.0, "{name}: PSNR {:.1} dB < 60", a.psnr);
    assert_eq!(
        a.off_silhouette, 0,
        "{name}: {} differing pixels away from silhouettes",
        a.off_silhouette
    );
    assert!(
        a.differing * 100 <= a.pixels,
        "{name}: {} of {} pixels differ (more than 1 %)",
        a.differing,
        a.pixels
    );
}

#[test]
fn fig02_primitives_agree() {
    check("fig02", &example("fig02.rig", 192, 108, 4));
}

#[test]
fn shadowed_torus_and_cylinder_agree() {
    check("fig13", &example("fig13.rig", 160, 120, 2));
}

#[test]
fn obj_and_gltf_meshes_agree() {
    check("mesh", &example("mesh.rig", 160, 120, 2));
}

#[test]
fn wide_gaussian_filter_agrees() {
    // Samples reach 1.5 pixels beyond their pixel: tiles must bin
    // triangles by the filter's footprint.
    let mut doc = example("fig02.rig", 96, 64, 3);
    doc.render.filter = PixelFilter::Gaussian { radius: 1.5 };
    check("fig02, gaussian 1.5", &doc);
}

#[test]
fn orthographic_camera_agrees() {
    let mut doc = example("fig02.rig", 128, 96, 2);
    doc.camera.projection = CameraProjection::Orthographic { height: 6.0 };
    check("fig02, orthographic", &doc);
}

#[test]
fn camera_among_the_objects_agrees() {
    // The eye just above the floor and close to the objects: the floor's
    // triangles cross the eye's plane and must be clipped, not dropped.
    let mut doc = example("fig02.rig", 128, 96, 2);
    doc.camera.from = glam::Vec3::new(0.3, 0.15, 2.0);
    doc.camera.to = glam::Vec3::new(0.0, 0.5, 0.0);
    check("fig02, low camera", &doc);
}

#[test]
fn crops_see_the_same_pixels_as_the_full_frame() {
    let doc = example("fig02.rig", 100, 70, 2);
    let full = render_with(&doc, Visibility::Raster);
    let scene = Scene::from_document(&doc).expect("scene");
    let crop = lightrig_render::Window {
        x0: 13,
        y0: 7,
        x1: 81,
        y1: 52,
    };
    let part = render(
        &scene,
        &RenderOptions {
            crop: Some(crop),
            ..RenderOptions::default()
        },
    )
    .expect("render");
    for y in crop.y0..crop.y1 {
        for x in crop.x0..crop.x1 {
            let a = full.beauty[(y * 100 + x) as usize];
            let b = part.beauty[((y - crop.y0) * crop.width() + x - crop.x0) as usize];
            assert_eq!(a, b, "pixel {x},{y}");
        }
    }
}

#[test]
fn high_spp_tiles_render_in_strips_and_agree() {
    // 80 spp: a 32-pixel-wide tile holds 2,560 samples per row, so the
    // renderer splits each tile into strips of 25 rows (its per-tile sample
    // buffers are capped at 65,536 samples); every strip is rasterized
    // against the whole tile's triangles.
    check("fig02, 80 spp", &example("fig02.rig", 48, 40, 80));
}

#[test]
fn the_scene_file_chooses_the_visibility() {
    // `[render] visibility` reaches the renderer: "trace" sends every
    // camera ray through the BVH, the default only the few the raster
    // leaves; the images agree.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/fig02.rig");
    let text = std::fs::read_to_string(&path).expect("fig02.rig");
    let with = |extra: &str| {
        let include = "include = [\"base.rig\"]\n";
        let text = text.replacen(include, &format!("{include}{extra}"), 1);
        let mut doc = rig::parse_str(&text, Some(&path)).unwrap_or_else(|e| panic!("{e}"));
        doc.render.width = 64;
        doc.render.height = 36;
        doc.render.spp = 1;
        let scene = Scene::from_document(&doc).expect("scene");
        render(&scene, &RenderOptions::default()).expect("render")
    };
    let traced = with("[render]\nvisibility = \"trace\"\n");
    let raster = with("");
    assert_eq!(traced.stats.bvh_camera_rays, traced.stats.camera_rays);
    assert!(raster.stats.bvh_camera_rays * 20 < raster.stats.camera_rays);
    assert_eq!(traced.beauty, raster.beauty);
}
