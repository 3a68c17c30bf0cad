//! Ray packets (`Scene::intersect_packet`, `Scene::occluded_packet`) give
//! every ray exactly what the single-ray queries give it: the same `t` bit
//! for bit and the same triangle, the same occlusion; over coherent camera
//! blocks, divergent rays, misses, partial packets, per-ray `t_min` /
//! `t_max`, object masks and exact ties between coincident triangles.

mod common;

use glam::Vec3;
use lightrig_render::scene::Hit;
use lightrig_render::{PacketRay, Scene, PACKET_SIZE};
use rig::*;

/// A small deterministic generator (xorshift64*), floats in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 40) as f32) / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next()
    }
    fn unit(&mut self) -> Vec3 {
        loop {
            let v = Vec3::new(
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
                self.range(-1.0, 1.0),
            );
            let l = v.length();
            if l > 0.1 && l <= 1.0 {
                return v / l;
            }
        }
    }
}

fn key(h: Option<Hit>) -> Option<(u32, u32)> {
    h.map(|h| (h.t.to_bits(), h.triangle))
}

/// Traces `rays` as one call (packets of `PACKET_SIZE` consecutive rays)
/// and compares each with `Geometry::intersect`; returns (hits, misses).
fn check_closest(scene: &Scene, rays: &[PacketRay]) -> (usize, usize) {
    let mut hits = vec![None; rays.len()];
    scene.intersect_packet(rays, &mut hits);
    let mut n = (0, 0);
    for (i, (r, &h)) in rays.iter().zip(&hits).enumerate() {
        let single = scene
            .geometry()
            .intersect(r.origin, r.direction, r.t_min, r.t_max);
        assert_eq!(
            key(single),
            key(h),
            "ray {i} {r:?}: single {single:?}, packet {h:?}"
        );
        if h.is_some() {
            n.0 += 1;
        } else {
            n.1 += 1;
        }
    }
    n
}

/// As [`check_closest`] for occlusion under `mask`; returns the occluded count.
fn check_occluded(scene: &Scene, rays: &[PacketRay], mask: &[bool]) -> usize {
    let mut occl = vec![false; rays.len()];
    scene.occluded_packet(rays, mask, &mut occl);
    for (i, (r, &o)) in rays.iter().zip(&occl).enumerate() {
        let single = scene
            .geometry()
            .occluded_masked(r.origin, r.direction, r.t_max, mask);
        assert_eq!(
            single, o,
            "shadow ray {i} {r:?}: single {single}, packet {o}"
        );
    }
    occl.iter().filter(|&&o| o).count()
}

fn fig02() -> Scene {
    Scene::from_document(&common::fig02::fig02(64, 48, 1)).expect("fig02 scene")
}

fn ray(origin: Vec3, direction: Vec3) -> PacketRay {
    PacketRay {
        origin,
        direction,
        t_min: 0.0,
        t_max: f32::INFINITY,
    }
}

/// Camera rays of a `w` x `h` image in blocks of `bw` x `bh` pixels (block
/// order), looking from `from` at `to` with a 50 degree vertical field.
fn camera_blocks(from: Vec3, to: Vec3, w: u32, h: u32, bw: u32, bh: u32) -> Vec<PacketRay> {
    let f = (to - from).normalize();
    let r = f.cross(Vec3::Y).normalize();
    let u = r.cross(f);
    let ty = 25f32.to_radians().tan();
    let tx = ty * w as f32 / h as f32;
    let mut out = Vec::new();
    for by in (0..h).step_by(bh as usize) {
        for bx in (0..w).step_by(bw as usize) {
            for y in by..(by + bh).min(h) {
                for x in bx..(bx + bw).min(w) {
                    let sx = (2.0 * (x as f32 + 0.5) / w as f32 - 1.0) * tx;
                    let sy = (1.0 - 2.0 * (y as f32 + 0.5) / h as f32) * ty;
                    out.push(ray(from, (f + sx * r + sy * u).normalize()));
                }
            }
        }
    }
    out
}

#[test]
fn camera_blocks_match_single_rays() {
    let scene = fig02();
    let cam = scene.camera();
    for (bw, bh) in [(4, 4), (4, 2), (2, 4), (8, 2)] {
        // 150 x 100 is no multiple of the blocks: the edges give partial
        // packets; the camera sees floor, wall, objects and some sky.
        let rays = camera_blocks(cam.from, cam.to, 150, 100, bw, bh);
        let mut start = 0;
        while start < rays.len() {
            // One block per call, as a renderer would.
            let end = (start + (bw * bh) as usize).min(rays.len());
            check_closest(&scene, &rays[start..end]);
            start = end;
        }
        let (hits, _) = check_closest(&scene, &rays);
        assert_eq!(hits, 150 * 100, "the floor and the wall fill the view");
    }
    // From below the floor, above the scene and beside it: far hits and
    // misses in the same packets.
    let mut misses = 0;
    for (from, to) in [
        (Vec3::new(0.0, -3.0, 2.0), Vec3::ZERO),
        (Vec3::new(0.3, 12.0, 0.1), Vec3::ZERO),
        (Vec3::new(9.0, 1.0, 0.0), Vec3::new(0.0, 1.0, -2.0)),
    ] {
        misses += check_closest(&scene, &camera_blocks(from, to, 64, 48, 4, 4)).1;
    }
    assert!(misses > 100, "{misses} misses");
}

#[test]
fn divergent_rays_partial_packets_and_intervals() {
    let scene = fig02();
    let (lo, hi) = scene.geometry().bounds();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut rays = Vec::new();
    for _ in 0..6000 {
        // Origins inside the scene's box and around it, directions anywhere.
        let o = Vec3::new(
            rng.range(lo.x - 2.0, hi.x + 2.0),
            rng.range(lo.y - 1.0, hi.y + 2.0),
            rng.range(lo.z - 2.0, hi.z + 2.0),
        );
        let d = rng.unit();
        let mut r = ray(o, d);
        let single = scene.geometry().intersect(o, d, 0.0, f32::INFINITY);
        // Intervals: open, cut before / at / after the hit, t_min past the
        // hit, an empty interval, a finite far limit.
        match rng.next() {
            x if x < 0.3 => {}
            x if x < 0.45 => r.t_max = single.map_or(3.0, |h| h.t * rng.range(0.2, 0.999)),
            x if x < 0.55 => r.t_max = single.map_or(1.0, |h| h.t),
            x if x < 0.65 => r.t_max = single.map_or(5.0, |h| h.t * 1.0001),
            x if x < 0.75 => r.t_min = single.map_or(0.5, |h| h.t),
            x if x < 0.8 => r.t_min = single.map_or(0.5, |h| h.t * 1.01),
            x if x < 0.85 => (r.t_min, r.t_max) = (2.0, 1.0),
            _ => r.t_max = rng.range(0.01, 4.0),
        }
        rays.push(r);
    }
    let (hits, misses) = check_closest(&scene, &rays);
    assert!(hits > 500 && misses > 1000, "{hits} hits, {misses} misses");
    // Partial packets of every length, and slices longer than a packet.
    let mut start = 0;
    let mut len = 1;
    while start < rays.len() {
        let end = (start + len).min(rays.len());
        check_closest(&scene, &rays[start..end]);
        start = end;
        len = len % (2 * PACKET_SIZE + 3) + 1;
    }
    // Coherent packets whose rays part ways: one origin, directions in a
    // narrow cone with a few rays pointing elsewhere.
    let mut mixed = Vec::new();
    for _ in 0..300 {
        let o = scene.camera().from;
        let axis = (Vec3::new(rng.range(-2.0, 2.0), rng.range(0.0, 1.5), 0.0) - o).normalize();
        for k in 0..PACKET_SIZE {
            let d = if k % 5 == 3 {
                rng.unit()
            } else {
                (axis + 0.02 * rng.unit()).normalize()
            };
            mixed.push(ray(o, d));
        }
    }
    check_closest(&scene, &mixed);
}

/// Coincident copies of a floor and of a box: every ray that hits them
/// meets two triangles at exactly the same `t`; rays through the floor's
/// diagonal and corners meet its two triangles' shared edge.
#[test]
fn exact_ties_resolve_as_single_rays() {
    let object = |name: &str, p: Primitive, y: f32| ObjectDesc {
        name: name.into(),
        geometry: Geometry::Primitive(p),
        // Tilted: boxes that are not flat, whose entry distances differ
        // from ray to ray.
        transform: ObjectTransform {
            translate: Vec3::new(0.0, y, 0.0),
            rotate: Vec3::new(0.3, 0.2, 0.1),
            ..ObjectTransform::default()
        },
        material: None,
        casts_shadows: true,
        ignore_lights: vec![],
    };
    let doc = Document {
        render: RenderSettings {
            width: 8,
            height: 8,
            spp: 1,
            ..RenderSettings::default()
        },
        camera: CameraDesc {
            from: Vec3::new(0.0, 3.0, 3.0),
            to: Vec3::ZERO,
            ..CameraDesc::default()
        },
        // Ten copies of each: more coincident triangles than a leaf holds,
        // so ties also fall between leaves that the packet and the single
        // ray reach in different orders.
        objects: (0..10)
            .flat_map(|k| {
                [
                    object(&format!("floor{k}"), Primitive::Plane { size: 4.0 }, 0.0),
                    object(&format!("box{k}"), Primitive::Box { size: Vec3::ONE }, 0.5),
                ]
            })
            .collect(),
        ..Document::default()
    };
    let scene = Scene::from_document(&doc).expect("tie scene");
    let cam = scene.camera();
    let rays = camera_blocks(cam.from, cam.to, 96, 64, 4, 4);
    let (hits, _) = check_closest(&scene, &rays);
    assert!(hits > 3000);
    // The ties are there: rays whose hit `t` another triangle gives too.
    let ties = rays
        .iter()
        .filter(|r| {
            scene
                .geometry()
                .intersect(r.origin, r.direction, r.t_min, r.t_max)
                .is_some_and(|h| {
                    (0..scene.geometry().triangle_count() as u32).any(|i| {
                        i != h.triangle
                            && scene.geometry().intersect_triangle(
                                i,
                                r.origin,
                                r.direction,
                                0.0,
                                h.t,
                            ) == Some(h.t)
                    })
                })
        })
        .count();
    assert!(ties > 3000, "{ties} ties");
    // Toward the diagonal x = z of the floor and its corners, from above.
    let mut rng = Rng(7);
    let mut edge = Vec::new();
    for k in 0..64 {
        let s = -1.9 + 3.8 * k as f32 / 63.0;
        for target in [
            Vec3::new(s, 0.0, s),
            Vec3::new(s, 0.0, -s),
            Vec3::new(2.0 * s.signum(), 0.0, 2.0),
        ] {
            let o = Vec3::new(
                rng.range(-3.0, 3.0),
                rng.range(1.0, 4.0),
                rng.range(2.0, 5.0),
            );
            edge.push(ray(o, (target - o).normalize()));
        }
    }
    check_closest(&scene, &edge);
    // Shadow rays from the floor toward a light, some blocked by the boxes,
    // with every object mask.
    let light = Vec3::new(0.7, 4.0, 0.4);
    let shadow: Vec<PacketRay> = (0..400)
        .map(|i| {
            let p = Vec3::new(
                -1.9 + 3.8 * (i % 20) as f32 / 19.0,
                1e-4,
                -1.9 + 3.8 * (i / 20) as f32 / 19.0,
            );
            let l = light - p;
            PacketRay {
                origin: p,
                direction: l.normalize(),
                t_min: 0.0,
                t_max: l.length() * (1.0 - 1e-4),
            }
        })
        .collect();
    let boxes: Vec<bool> = (0..20).map(|i| i % 2 == 1).collect();
    for mask in [vec![true; 20], boxes.clone(), vec![true, true], vec![]] {
        check_occluded(&scene, &shadow, &mask);
    }
    assert!(check_occluded(&scene, &shadow, &boxes) > 10);
}

#[test]
fn occlusion_packets_match_single_rays() {
    let scene = fig02();
    let n = scene.objects().len();
    let light = Vec3::new(2.8, 5.0, 3.2);
    let cam = scene.camera();
    // Shadow rays from the camera's hits toward the key, in camera blocks.
    let mut shadow = Vec::new();
    for r in camera_blocks(cam.from, cam.to, 120, 90, 4, 4) {
        if let Some(h) = scene
            .geometry()
            .intersect(r.origin, r.direction, 0.0, f32::INFINITY)
        {
            let mut ng = scene.geometry().geometric_normal(h.triangle);
            if ng.dot(r.direction) > 0.0 {
                ng = -ng;
            }
            let p = r.origin + r.direction * h.t + 1e-4 * ng;
            let l = light - p;
            shadow.push(PacketRay {
                origin: p,
                direction: l.normalize(),
                t_min: 0.0,
                t_max: l.length() * (1.0 - 1e-4),
            });
        }
    }
    let all = vec![true; n];
    let blocked = check_occluded(&scene, &shadow, &all);
    assert!(blocked > 100 && blocked < shadow.len() - 100, "{blocked}");
    let mut some = vec![false; n];
    some[n / 2] = true;
    check_occluded(&scene, &shadow, &some);
    // Divergent rays with random lengths, in packets of every size.
    let mut rng = Rng(42);
    let (lo, hi) = scene.geometry().bounds();
    let rays: Vec<PacketRay> = (0..5000)
        .map(|_| PacketRay {
            origin: Vec3::new(
                rng.range(lo.x, hi.x),
                rng.range(lo.y, hi.y),
                rng.range(lo.z, hi.z),
            ),
            direction: rng.unit(),
            t_min: 0.0,
            t_max: if rng.next() < 0.2 {
                f32::INFINITY
            } else {
                rng.range(0.0, 3.0)
            },
        })
        .collect();
    let blocked = check_occluded(&scene, &rays, &all);
    assert!(blocked > 500 && blocked < 4500, "{blocked}");
    let mut start = 0;
    for len in (1..=PACKET_SIZE + 5).cycle() {
        if start >= rays.len() {
            break;
        }
        let end = (start + len).min(rays.len());
        check_occluded(&scene, &rays[start..end], &all);
        start = end;
    }
}

#[test]
fn empty_scene_and_empty_slices() {
    let scene = Scene::from_document(&Document::default()).expect("empty scene");
    let rays = vec![ray(Vec3::ZERO, Vec3::Z); 20];
    let mut hits = vec![
        Some(Hit {
            t: 1.0,
            triangle: 0
        });
        20
    ];
    scene.intersect_packet(&rays, &mut hits);
    assert!(hits.iter().all(Option::is_none));
    let mut occl = vec![true; 20];
    scene.occluded_packet(&rays, &[true], &mut occl);
    assert!(occl.iter().all(|&o| !o));
    let full = fig02();
    full.intersect_packet(&[], &mut []);
    full.occluded_packet(&[], &[true], &mut []);
}
