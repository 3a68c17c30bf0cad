//! Measures obvhs's builders on this project's scenes: build time and
//! single-threaded closest-hit camera rays per second, for BVH2 and CWBVH at
//! every build preset. The figures behind `lightrig_render::scene::BVH_PRESET`.
//!
//! ```text
//! cargo run --release -p render --example bvh_presets [-- path/to/scene.obj ...]
//! ```
//! Without arguments: the Fig. 2 scene of primitives and, when present,
//! `../shared/peers/scene.obj` (relative to the workspace).

use glam::{Vec3, Vec3A};
use obvhs::bvh2::builder::build_bvh2_from_tris;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ray::{Ray, RayHit};
use obvhs::rt_triangle::RtTriangle;
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use rig::{CameraDesc, CameraProjection};
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[path = "../tests/common/fig02.rs"]
mod fig02;

fn fig02_triangles() -> Vec<Triangle> {
    let doc = fig02::fig02(640, 480, 1);
    let mut out = Vec::new();
    for o in &doc.objects {
        let rig::Geometry::Primitive(p) = &o.geometry else {
            continue;
        };
        let t = lightrig_render::primitive::tessellate(p);
        let m = o.transform.matrix();
        for &[a, b, c] in &t.triangles {
            let v = |i: u32| Vec3A::from(m.transform_point3(t.positions[i as usize]));
            out.push(Triangle {
                v0: v(a),
                v1: v(b),
                v2: v(c),
            });
        }
    }
    out
}

fn mesh_triangles(path: &std::path::Path) -> Vec<Triangle> {
    let file = lightrig_render::mesh::load(path).expect("mesh");
    let mut out = Vec::new();
    for part in &file.parts {
        for &[a, b, c] in &part.triangles {
            let v = |i: u32| Vec3A::from(part.positions[i as usize]);
            out.push(Triangle {
                v0: v(a),
                v1: v(b),
                v2: v(c),
            });
        }
    }
    out
}

fn camera() -> lightrig_render::Camera {
    let desc = CameraDesc {
        from: Vec3::new(0.0, 1.7, 6.0),
        to: Vec3::new(0.0, 1.0, -0.3),
        up: Vec3::Y,
        projection: CameraProjection::Perspective {
            fov_y: 40f32.to_radians(),
        },
    };
    lightrig_render::Camera::new(&desc, 640, 480).unwrap()
}

fn main() {
    let mut scenes: Vec<(String, Vec<Triangle>)> =
        vec![("fig02 primitives".into(), fig02_triangles())];
    let args: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    let paths = if args.is_empty() {
        let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/peers/scene.obj");
        if p.exists() {
            vec![p]
        } else {
            vec![]
        }
    } else {
        args
    };
    for p in paths {
        scenes.push((p.display().to_string(), mesh_triangles(&p)));
    }
    let presets: [(&str, BvhBuildParams); 6] = [
        ("fastest", BvhBuildParams::fastest_build()),
        ("very_fast", BvhBuildParams::very_fast_build()),
        ("fast", BvhBuildParams::fast_build()),
        ("medium", BvhBuildParams::medium_build()),
        ("slow", BvhBuildParams::slow_build()),
        ("very_slow", BvhBuildParams::very_slow_build()),
    ];
    let cam = camera();
    let rays: Vec<(Vec3, Vec3)> = (0..480)
        .flat_map(|y| (0..640).map(move |x| (x, y)))
        .map(|(x, y)| {
            let r = cam.ray(x as f32 + 0.5, y as f32 + 0.5);
            (r.origin, r.direction)
        })
        .collect();
    for (name, tris) in &scenes {
        println!(
            "{name}: {} triangles, 640x480 camera rays, 1 thread, fastest of 7 interleaved rounds",
            tris.len()
        );
        // Build every variant (best of 3 build times), then trace them in
        // interleaved rounds so that load from other processes hits all
        // variants alike; report each one's fastest round.
        let mut variants: Vec<(String, f64, Tracer)> = Vec::new();
        for (preset, params) in presets {
            let (build, bvh) = best_of(3, || {
                build_bvh2_from_tris(tris, params, &mut Duration::default())
            });
            let rt = reorder(tris, &bvh.primitive_indices);
            variants.push((
                format!("bvh2  {preset:>9}"),
                build.as_secs_f64(),
                Tracer::Bvh2(bvh, rt),
            ));
            let (build, bvh) = best_of(3, || {
                build_cwbvh_from_tris(tris, params, &mut Duration::default())
            });
            let rt = reorder(tris, &bvh.primitive_indices);
            variants.push((
                format!("cwbvh {preset:>9}"),
                build.as_secs_f64(),
                Tracer::Cwbvh(bvh, rt),
            ));
        }
        let mut best = vec![f64::INFINITY; variants.len()];
        let mut hits = vec![0u32; variants.len()];
        for _round in 0..ROUNDS {
            for (k, (_, _, tracer)) in variants.iter().enumerate() {
                let t = Instant::now();
                hits[k] = tracer.trace(&rays);
                best[k] = best[k].min(t.elapsed().as_secs_f64());
            }
        }
        for (k, (name, build, _)) in variants.iter().enumerate() {
            println!(
                "  {name}: build {:>8.2} ms, {:>6.2} M rays/s ({} hits)",
                build * 1e3,
                rays.len() as f64 / best[k] / 1e6,
                hits[k]
            );
        }
    }
}

const ROUNDS: usize = 7;

enum Tracer {
    Bvh2(obvhs::bvh2::Bvh2, Vec<RtTriangle>),
    Cwbvh(obvhs::cwbvh::CwBvh, Vec<RtTriangle>),
}

impl Tracer {
    fn trace(&self, rays: &[(Vec3, Vec3)]) -> u32 {
        let mut hits = 0;
        for &(o, d) in rays {
            let ray = Ray::new_inf(o.into(), d.into());
            let mut hit = RayHit::none();
            let found = match self {
                Tracer::Bvh2(bvh, rt) => {
                    bvh.ray_traverse(ray, &mut hit, |r, id| rt[id].intersect(r))
                }
                Tracer::Cwbvh(bvh, rt) => {
                    bvh.ray_traverse(ray, &mut hit, |r, id| rt[id].intersect(r))
                }
            };
            hits += u32::from(found);
        }
        hits
    }
}

fn reorder(tris: &[Triangle], order: &[u32]) -> Vec<RtTriangle> {
    order
        .iter()
        .map(|&i| RtTriangle::from(&tris[i as usize]))
        .collect()
}

fn best_of<T>(n: usize, mut f: impl FnMut() -> T) -> (Duration, T) {
    let mut best = Duration::MAX;
    let mut out = None;
    for _ in 0..n {
        let t = Instant::now();
        let v = f();
        best = best.min(t.elapsed());
        out = Some(v);
    }
    (best, out.unwrap())
}
