//! The renderer's hot paths on the Fig. 2 scene of primitives (no fog, no
//! shadows): building the scene and its BVH, closest-hit camera rays alone
//! (one thread, the BVH's speed; single rays and 4 x 4 packets), and whole renders at a small size (every
//! core: sampling, shading under three lights, AOVs), with camera
//! visibility rasterized (the default) and traced.
//!
//! ```text
//! cargo bench -p render --bench render
//! ```

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use std::hint::black_box;

#[path = "../tests/common/fig02.rs"]
mod fig02;

fn bvh_build(c: &mut Criterion) {
    let doc = fig02::fig02(160, 120, 1);
    c.bench_function("fig02 scene + BVH build", |b| {
        b.iter(|| black_box(lightrig_render::Scene::from_document(black_box(&doc)).unwrap()))
    });
}

fn primary_rays(c: &mut Criterion) {
    let (w, h) = (320u32, 240u32);
    let scene = lightrig_render::Scene::from_document(&fig02::fig02(w, h, 1)).unwrap();
    let camera = lightrig_render::Camera::new(scene.camera(), w, h).unwrap();
    let rays: Vec<_> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| camera.ray(x as f32 + 0.5, y as f32 + 0.5))
        .collect();
    let mut group = c.benchmark_group("fig02 camera rays, closest hit, 1 thread");
    group.throughput(Throughput::Elements(rays.len() as u64));
    group.bench_function("Geometry::intersect 320x240", |b| {
        b.iter(|| {
            let mut hits = 0u32;
            for r in &rays {
                hits += u32::from(
                    scene
                        .geometry()
                        .intersect(r.origin, r.direction, 0.0, f32::INFINITY)
                        .is_some(),
                );
            }
            black_box(hits)
        })
    });
    // The same rays in 4 x 4 pixel blocks, one packet per block.
    let packets: Vec<lightrig_render::PacketRay> = (0..h / 4)
        .flat_map(|by| (0..w / 4).map(move |bx| (bx, by)))
        .flat_map(|(bx, by)| (0..16).map(move |k| (4 * bx + k % 4, 4 * by + k / 4)))
        .map(|(x, y)| {
            let r = camera.ray(x as f32 + 0.5, y as f32 + 0.5);
            lightrig_render::PacketRay {
                origin: r.origin,
                direction: r.direction,
                t_min: 0.0,
                t_max: f32::INFINITY,
            }
        })
        .collect();
    let mut out = vec![None; packets.len()];
    group.bench_function("Scene::intersect_packet 320x240, 4x4 blocks", |b| {
        b.iter(|| {
            scene.intersect_packet(black_box(&packets), &mut out);
            black_box(out.iter().filter(|h| h.is_some()).count())
        })
    });
    group.finish();
}

fn renders(c: &mut Criterion) {
    let options = lightrig_render::RenderOptions {
        threads: 0,
        crop: None,
        progress: false,
    };
    let mut group = c.benchmark_group("fig02 render, all cores");
    for (w, h, spp) in [(160u32, 120u32, 1u32), (320, 240, 4)] {
        group.throughput(Throughput::Elements(u64::from(w * h * spp)));
        // The default (rasterized camera visibility) and the traced
        // reference, side by side.
        for (label, visibility) in [
            ("raster", lightrig_render::Visibility::Raster),
            ("trace", lightrig_render::Visibility::Trace),
        ] {
            let mut doc = fig02::fig02(w, h, spp);
            doc.render.visibility = visibility;
            let scene = lightrig_render::Scene::from_document(&doc).unwrap();
            group.bench_function(format!("{w}x{h} {spp} spp {label} (camera rays)"), |b| {
                b.iter(|| black_box(lightrig_render::render(&scene, &options).unwrap()))
            });
        }
    }
    group.finish();
}

/// Pre-made shading inputs from a fixed seed: `groups` groups of
/// [`lightrig_render::shade::LANES`] points (unit normal, face-forwarded
/// view vector, what a light delivers), every lane lit.
#[allow(clippy::type_complexity)]
fn shading_inputs(
    groups: usize,
) -> Vec<(
    lightrig::IlluminationLanes,
    [[f32; lightrig_render::shade::LANES]; 3],
    [[f32; lightrig_render::shade::LANES]; 3],
)> {
    use glam::Vec3;
    const LANES: usize = lightrig_render::shade::LANES;
    let mut seed = 0x9e37_79b9_u32;
    // xorshift32, in [0, 1).
    let mut uniform = move || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        (seed >> 8) as f32 / (1u32 << 24) as f32
    };
    let unit = |u: f32, w: f32| {
        let z = 2.0 * u - 1.0;
        let phi = std::f32::consts::TAU * w;
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    };
    (0..groups)
        .map(|_| {
            let mut il = lightrig::IlluminationLanes {
                lit: (1 << LANES) - 1,
                ..Default::default()
            };
            let (mut n, mut v) = ([[0.0; LANES]; 3], [[0.0; LANES]; 3]);
            for i in 0..LANES {
                let ni = unit(uniform(), uniform());
                let vi = unit(uniform(), uniform());
                let vi = if ni.dot(vi) < 0.0 { -vi } else { vi };
                let li = unit(uniform(), uniform());
                for k in 0..3 {
                    n[k][i] = ni[k];
                    v[k][i] = vi[k];
                    il.to_light[k][i] = li[k];
                    il.color[k][i] = 0.5 + 0.5 * uniform();
                }
                il.distance[i] = 1.0;
            }
            (il, n, v)
        })
        .collect()
}

/// One light's share at 8192 points: `Material::shade` point by point
/// against `Material::shade_lanes` 8 points a call (a plastic with a
/// highlight, about half the points facing the light).
fn shading(c: &mut Criterion) {
    use lightrig_render::shade::{Material, LANES};
    let inputs = shading_inputs(1024);
    let doc = fig02::fig02(16, 12, 1);
    let scene = lightrig_render::Scene::from_document(&doc).unwrap();
    let light = &scene.lights()[0];
    let material = Material {
        ks: 0.5,
        exponent: 20.0,
        ..Material::default_with_color(glam::Vec3::new(0.8, 0.6, 0.4))
    };
    let mut group = c.benchmark_group("shade one light, 1 thread");
    group.throughput(Throughput::Elements((inputs.len() * LANES) as u64));
    group.bench_function("Material::shade 8192 points", |b| {
        b.iter(|| {
            let mut sum = glam::Vec3::ZERO;
            for (il, n, v) in &inputs {
                for i in 0..LANES {
                    let ill = il.get(i).unwrap();
                    let ni = glam::Vec3::new(n[0][i], n[1][i], n[2][i]);
                    let vi = glam::Vec3::new(v[0][i], v[1][i], v[2][i]);
                    sum += material.shade(light, black_box(&ill), ni, vi);
                }
            }
            black_box(sum)
        })
    });
    group.bench_function("Material::shade_lanes 8192 points", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (il, n, v) in &inputs {
                let out = material.shade_lanes(light, black_box(il), !0, n, v);
                sum += out[0][0] + out[1][LANES - 1];
            }
            black_box(sum)
        })
    });
    group.finish();
}

criterion_group!(benches, bvh_build, primary_rays, renders, shading);
criterion_main!(benches);
