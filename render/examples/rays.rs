//! Raw ray throughput of the renderer's own BVH against `peer_embree.py`:
//! the same workload as `../shared/peers/peer_embree.py`, through
//! [`lightrig_render::Geometry::intersect`] (closest hit) and
//! [`lightrig_render::Geometry::occluded_masked`] (shadow rays), and the same rays in
//! packets through [`lightrig_render::Scene::intersect_packet`] and
//! [`lightrig_render::Scene::occluded_packet`].
//!
//! ```text
//! cargo run --release -p render --example rays -- [bench/peers.rig] [--mesh small]
//!     [--res 1920x1080] [--runs 5] [--threads 2] [--chunks 64] [--block 4x4]
//!     [--variants] [--cpu]
//! ```
//!
//! Workload (as the peer's): one camera ray per pixel centre at 1920x1080
//! with the `scene.json` camera (origin (0, 1.7, 6), target (0, 1, -0.3), up
//! +Y, vertical fov 40 degrees, row 0 at the top; directions computed in f64
//! and rounded to f32 as numpy does), closest hit over `(0, inf)`; then one
//! shadow ray per hit from the hit point pushed 1e-4 along the geometric
//! normal facing the camera, toward the key light at (2.8, 5, 3.2), `t_max`
//! = distance · (1 − 1e-4), stopping at the first hit. Rays are generated
//! (and the shadow rays set up) outside the timed spans, the BVH build is
//! excluded (reported separately), and the rays are split into `--chunks`
//! equal chunks traced on a rayon pool of `--threads` threads. One
//! discarded warm-up run, then the median of `--runs`.
//!
//! Packet mode: the same camera rays grouped by `--block` pixel blocks (4 x 4
//! = [`lightrig_render::PACKET_SIZE`] rays, in block order, set up untimed like the
//! rays themselves), one packet per block; the shadow rays of those hits in
//! the same order, in packets of consecutive rays. Every run of the packet
//! mode is compared with the single rays: the same `t` (bit for bit) and
//! triangle for every camera ray, the same occlusion for every shadow ray;
//! any difference is printed and the example exits with status 1.
//!
//! Prints a `RESULT` line in the peer's format (the single rays), with the
//! packet mode's rates as `packet_primary_Mrays_s` / `packet_shadow_Mrays_s`
//! (timed in the same runs, alternating with the single rays). `--cpu` times the rays on
//! the main thread alone in its own CPU time (`/proc/thread-self/schedstat`)
//! instead, which other processes on a shared machine disturb less (for A/B
//! comparisons of our own builds, not for the Embree ratio). With `--variants` it also
//! rebuilds obvhs BVHs from the scene's triangles and times the same rays
//! through them: every build preset, BVH2 and CWBVH, leaf sizes, a
//! hand-written BVH2 traversal, and the obvhs traversal compiled for AVX2
//! (runtime-detected): the investigation behind `docs/performance.md`,
//! "Camera rays against Embree".

use glam::{DVec3, Vec3, Vec3A};
use obvhs::bvh2::builder::build_bvh2_from_tris;
use obvhs::bvh2::node::Bvh2Node;
use obvhs::bvh2::Bvh2;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::{Ray, RayHit};
use obvhs::rt_triangle::RtTriangle;
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use rayon::prelude::*;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// `scene.json`'s camera and key light.
const CAM_FROM: [f64; 3] = [0.0, 1.7, 6.0];
const CAM_TO: [f64; 3] = [0.0, 1.0, -0.3];
const FOV_Y_DEG: f64 = 40.0;
const KEY: Vec3 = Vec3::new(2.8, 5.0, 3.2);

struct Args {
    rig: PathBuf,
    mesh: String,
    width: u32,
    height: u32,
    runs: usize,
    threads: usize,
    chunks: usize,
    variants: bool,
    cpu: bool,
    block: (u32, u32),
}

fn args() -> Args {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut a = Args {
        rig: root.join("bench/peers.rig"),
        mesh: "small".into(),
        width: 1920,
        height: 1080,
        runs: 5,
        threads: 2,
        chunks: 64,
        variants: false,
        cpu: false,
        block: (4, 4),
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        let mut value = || it.next().unwrap_or_else(|| panic!("{arg} needs a value"));
        match arg.as_str() {
            "--mesh" => a.mesh = value(),
            "--res" => {
                let v = value();
                let (w, h) = v.split_once('x').expect("--res WxH");
                a.width = w.parse().expect("width");
                a.height = h.parse().expect("height");
            }
            "--runs" => a.runs = value().parse().expect("--runs N"),
            "--threads" => a.threads = value().parse().expect("--threads N"),
            "--chunks" => a.chunks = value().parse().expect("--chunks N"),
            "--block" => {
                let v = value();
                let (w, h) = v.split_once('x').expect("--block WxH");
                a.block = (
                    w.parse().expect("block width"),
                    h.parse().expect("block height"),
                );
                assert!(
                    a.block.0 * a.block.1 <= lightrig_render::PACKET_SIZE as u32,
                    "a block holds at most {} rays",
                    lightrig_render::PACKET_SIZE
                );
            }
            "--variants" => a.variants = true,
            "--cpu" => a.cpu = true,
            s if !s.starts_with('-') => a.rig = PathBuf::from(s),
            s => panic!("unknown argument {s}"),
        }
    }
    a
}

/// One ray per pixel centre, as `common.primary_rays` (f64, then f32).
fn camera_rays(w: u32, h: u32) -> Vec<(Vec3, Vec3)> {
    let o = DVec3::from(CAM_FROM);
    let f = (DVec3::from(CAM_TO) - o).normalize();
    let r = f.cross(DVec3::Y).normalize();
    let u = r.cross(f);
    let ty = (FOV_Y_DEG.to_radians() / 2.0).tan();
    let tx = ty * f64::from(w) / f64::from(h);
    let mut out = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let sx = (2.0 * (f64::from(x) + 0.5) / f64::from(w) - 1.0) * tx;
            let sy = (1.0 - 2.0 * (f64::from(y) + 0.5) / f64::from(h)) * ty;
            let d = (f + sx * r + sy * u).normalize();
            out.push((o.as_vec3(), d.as_vec3()));
        }
    }
    out
}

/// A closest-hit and an occlusion query.
trait Tracer: Sync {
    /// `(t, triangle)`, `t` infinite on a miss.
    fn closest(&self, o: Vec3, d: Vec3) -> (f32, u32);
    fn occluded(&self, o: Vec3, d: Vec3, t_max: f32) -> bool;
}

impl Tracer for lightrig_render::Scene {
    #[inline]
    fn closest(&self, o: Vec3, d: Vec3) -> (f32, u32) {
        match self.geometry().intersect(o, d, 0.0, f32::INFINITY) {
            Some(h) => (h.t, h.triangle),
            None => (f32::INFINITY, u32::MAX),
        }
    }
    #[inline]
    fn occluded(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        self.geometry().occluded_masked(o, d, t_max, &[true])
    }
}

/// Traces `rays` in `chunks` equal chunks on `pool`; returns the seconds.
fn pass<T: Send + Copy>(
    pool: &rayon::ThreadPool,
    chunks: usize,
    out: &mut [T],
    f: impl Fn(usize) -> T + Sync,
) -> f64 {
    let len = out.len().div_ceil(chunks.max(1)).max(1);
    let start = Instant::now();
    pool.install(|| {
        out.par_chunks_mut(len).enumerate().for_each(|(c, slice)| {
            for (k, o) in slice.iter_mut().enumerate() {
                *o = f(c * len + k);
            }
        });
    });
    start.elapsed().as_secs_f64()
}

struct Timing {
    primary: f64,
    shadow: f64,
    hits: usize,
    occluded: usize,
}

/// Camera rays, then shadow rays toward the key (set up untimed). When
/// `shadow_rays` is given, those are traced instead of the ones from this
/// tracer's hits (so every variant traces the same shadow rays).
fn workload(
    tracer: &dyn Tracer,
    pool: &rayon::ThreadPool,
    chunks: usize,
    rays: &[(Vec3, Vec3)],
    shadow_rays: &[(Vec3, Vec3, f32)],
) -> Timing {
    let mut hits = vec![(0f32, 0u32); rays.len()];
    let primary = pass(pool, chunks, &mut hits, |i| {
        let (o, d) = rays[i];
        tracer.closest(o, d)
    });
    let n_hits = hits.iter().filter(|h| h.0.is_finite()).count();
    let mut occl = vec![false; shadow_rays.len()];
    let shadow = pass(pool, chunks, &mut occl, |i| {
        let (o, d, t) = shadow_rays[i];
        tracer.occluded(o, d, t)
    });
    Timing {
        primary,
        shadow,
        hits: n_hits,
        occluded: occl.iter().filter(|&&b| b).count(),
    }
}

/// This thread's CPU time so far (`/proc/thread-self/schedstat`, ns), or
/// wall time where that is missing.
fn thread_cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or_else(
            || {
                static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
                START.get_or_init(Instant::now).elapsed().as_secs_f64()
            },
            |ns| ns * 1e-9,
        )
}

/// [`workload`] on the calling thread alone, timed in this thread's CPU
/// time (less sensitive to other processes on a shared machine).
fn workload_cpu(
    tracer: &dyn Tracer,
    rays: &[(Vec3, Vec3)],
    shadow_rays: &[(Vec3, Vec3, f32)],
) -> Timing {
    let start = thread_cpu();
    let mut hits = 0usize;
    for &(o, d) in rays {
        hits += usize::from(tracer.closest(o, d).0.is_finite());
    }
    let mid = thread_cpu();
    let mut occluded = 0usize;
    for &(o, d, t) in shadow_rays {
        occluded += usize::from(tracer.occluded(o, d, t));
    }
    let end = thread_cpu();
    Timing {
        primary: mid - start,
        shadow: end - mid,
        hits,
        occluded,
    }
}

fn shadow_rays_of(scene: &lightrig_render::Scene, rays: &[(Vec3, Vec3)]) -> Vec<(Vec3, Vec3, f32)> {
    rays.iter()
        .filter_map(|&(o, d)| {
            let h = scene.geometry().intersect(o, d, 0.0, f32::INFINITY)?;
            let p = o + d * h.t;
            let mut n = scene.geometry().geometric_normal(h.triangle);
            if n.dot(d) > 0.0 {
                n = -n;
            }
            let so = p + 1e-4 * n;
            let l = KEY - so;
            let dist = l.length();
            Some((so, l / dist, dist * (1.0 - 1e-4)))
        })
        .collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The camera rays of the packet mode: every `block` of pixels in block
/// order (blocks row by row, pixels row by row inside), and for each ray
/// its pixel index.
fn packet_rays(a: &Args, rays: &[(Vec3, Vec3)]) -> (Vec<lightrig_render::PacketRay>, Vec<usize>) {
    let (bw, bh) = a.block;
    assert!(
        a.width.is_multiple_of(bw) && a.height.is_multiple_of(bh),
        "--res must be a multiple of --block"
    );
    let mut out = Vec::with_capacity(rays.len());
    let mut pixel = Vec::with_capacity(rays.len());
    for by in (0..a.height).step_by(bh as usize) {
        for bx in (0..a.width).step_by(bw as usize) {
            for y in by..by + bh {
                for x in bx..bx + bw {
                    let i = (y * a.width + x) as usize;
                    let (origin, direction) = rays[i];
                    out.push(lightrig_render::PacketRay {
                        origin,
                        direction,
                        t_min: 0.0,
                        t_max: f32::INFINITY,
                    });
                    pixel.push(i);
                }
            }
        }
    }
    (out, pixel)
}

/// Shadow rays of the packet mode: those of the hits of `packet` (block
/// order), from `shadow` (pixel order of the hits, as `shadow_rays_of`).
fn packet_shadow_rays(
    rays: &[(Vec3, Vec3)],
    pixel: &[usize],
    shadow: &[(Vec3, Vec3, f32)],
    scene: &lightrig_render::Scene,
) -> Vec<lightrig_render::PacketRay> {
    // Index of each pixel's shadow ray (pixels in order, hits only).
    let mut of_pixel = vec![usize::MAX; rays.len()];
    let mut k = 0;
    for (i, &(o, d)) in rays.iter().enumerate() {
        if scene
            .geometry()
            .intersect(o, d, 0.0, f32::INFINITY)
            .is_some()
        {
            of_pixel[i] = k;
            k += 1;
        }
    }
    assert_eq!(k, shadow.len());
    pixel
        .iter()
        .filter(|&&p| of_pixel[p] != usize::MAX)
        .map(|&p| {
            let (origin, direction, t_max) = shadow[of_pixel[p]];
            lightrig_render::PacketRay {
                origin,
                direction,
                t_min: 0.0,
                t_max,
            }
        })
        .collect()
}

type PacketHits = Vec<Option<lightrig_render::scene::Hit>>;

/// The packet mode, on `pool` (`cpu` = false) or the calling thread in its
/// CPU time: seconds for the camera and the shadow rays, and the results.
fn workload_packet(
    scene: &lightrig_render::Scene,
    pool: &rayon::ThreadPool,
    a: &Args,
    rays: &[lightrig_render::PacketRay],
    shadow: &[lightrig_render::PacketRay],
) -> (f64, f64, PacketHits, Vec<bool>) {
    let per = (a.block.0 * a.block.1) as usize;
    let mut hits = vec![None; rays.len()];
    let mut occl = vec![false; shadow.len()];
    // Chunks of whole packets.
    let split = |n: usize, per: usize| (n.div_ceil(per).div_ceil(a.chunks.max(1)) * per).max(per);
    let (lp, ls) = (
        split(rays.len(), per),
        split(shadow.len(), lightrig_render::PACKET_SIZE),
    );
    if a.cpu {
        let t0 = thread_cpu();
        for (r, h) in rays.chunks(per).zip(hits.chunks_mut(per)) {
            scene.intersect_packet(r, h);
        }
        let t1 = thread_cpu();
        scene.occluded_packet(shadow, &[true], &mut occl);
        let t2 = thread_cpu();
        return (t1 - t0, t2 - t1, hits, occl);
    }
    let start = Instant::now();
    pool.install(|| {
        hits.par_chunks_mut(lp)
            .zip(rays.par_chunks(lp))
            .for_each(|(h, r)| {
                for (r, h) in r.chunks(per).zip(h.chunks_mut(per)) {
                    scene.intersect_packet(r, h);
                }
            });
    });
    let primary = start.elapsed().as_secs_f64();
    let start = Instant::now();
    pool.install(|| {
        occl.par_chunks_mut(ls)
            .zip(shadow.par_chunks(ls))
            .for_each(|(o, r)| scene.occluded_packet(r, &[true], o));
    });
    (primary, start.elapsed().as_secs_f64(), hits, occl)
}

/// Medians of `runs` runs (after a discarded one) of single rays and of
/// packets, alternating: (single camera, single shadow, packet camera,
/// packet shadow) seconds, the single rays' first timing and the packet
/// results of the first run.
struct Measured {
    single: (f64, f64),
    packet: (f64, f64),
    first: Timing,
    packet_hits: PacketHits,
    packet_occl: Vec<bool>,
}

fn measure(
    scene: &lightrig_render::Scene,
    pool: &rayon::ThreadPool,
    a: &Args,
    rays: &[(Vec3, Vec3)],
    shadow: &[(Vec3, Vec3, f32)],
    prays: &[lightrig_render::PacketRay],
    pshadow: &[lightrig_render::PacketRay],
) -> Measured {
    let run = || {
        if a.cpu {
            workload_cpu(scene, rays, shadow)
        } else {
            workload(scene, pool, a.chunks, rays, shadow)
        }
    };
    let first = run();
    let (_, _, packet_hits, packet_occl) = workload_packet(scene, pool, a, prays, pshadow);
    let (mut p, mut s, mut pp, mut ps) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..a.runs {
        let t = run();
        p.push(t.primary);
        s.push(t.shadow);
        let (tp, ts, _, _) = workload_packet(scene, pool, a, prays, pshadow);
        pp.push(tp);
        ps.push(ts);
    }
    Measured {
        single: (median(p), median(s)),
        packet: (median(pp), median(ps)),
        first,
        packet_hits,
        packet_occl,
    }
}

/// Packet results against single rays: mismatching camera rays (t bits or
/// triangle) and shadow rays; prints the first few.
fn check_packets(
    scene: &lightrig_render::Scene,
    prays: &[lightrig_render::PacketRay],
    hits: &[Option<lightrig_render::scene::Hit>],
    pshadow: &[lightrig_render::PacketRay],
    occl: &[bool],
) -> (usize, usize) {
    let key = |h: Option<lightrig_render::scene::Hit>| h.map(|h| (h.t.to_bits(), h.triangle));
    let mut bad = 0;
    for (r, &h) in prays.iter().zip(hits) {
        let single = scene
            .geometry()
            .intersect(r.origin, r.direction, r.t_min, r.t_max);
        if key(single) != key(h) {
            if bad < 5 {
                eprintln!("packet mismatch: {r:?}: single {single:?}, packet {h:?}");
            }
            bad += 1;
        }
    }
    let mut bad_shadow = 0;
    for (r, &o) in pshadow.iter().zip(occl) {
        let single = scene
            .geometry()
            .occluded_masked(r.origin, r.direction, r.t_max, &[true]);
        if single != o {
            if bad_shadow < 5 {
                eprintln!("packet shadow mismatch: {r:?}: single {single}, packet {o}");
            }
            bad_shadow += 1;
        }
    }
    (bad, bad_shadow)
}

fn main() {
    let a = args();
    let load_start = Instant::now();
    let doc = rig::load(&a.rig).unwrap_or_else(|e| panic!("{}: {e}", a.rig.display()));
    let scene = lightrig_render::Scene::from_document(&doc).unwrap_or_else(|e| panic!("{e}"));
    let load = load_start.elapsed().as_secs_f64();
    let stats = scene.stats();
    let rays = camera_rays(a.width, a.height);
    let shadow = shadow_rays_of(&scene, &rays);
    let (prays, pixel) = packet_rays(&a, &rays);
    let pshadow = packet_shadow_rays(&rays, &pixel, &shadow, &scene);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.threads)
        .build()
        .expect("rayon pool");
    let m = measure(&scene, &pool, &a, &rays, &shadow, &prays, &pshadow);
    let (tp, ts) = m.single;
    let (pp, ps) = m.packet;
    let t = &m.first;
    let (bad, bad_shadow) = check_packets(&scene, &prays, &m.packet_hits, &pshadow, &m.packet_occl);
    println!(
        "RESULT peer=lightrig-obvhs mesh={} tris={} res={}x{} threads={} load_s={load:.2} \
         bvh_build_s={:.3} primary_rays={} shadow_rays={} primary_s={tp:.3} shadow_s={ts:.3} \
         total_s={:.3} primary_Mrays_s={:.2} shadow_Mrays_s={:.2} combined_Mrays_s={:.2} \
         occluded_frac={:.3} block={}x{} packet_primary_s={pp:.3} packet_shadow_s={ps:.3} \
         packet_primary_Mrays_s={:.2} packet_shadow_Mrays_s={:.2} packet_mismatches={} \
         packet_shadow_mismatches={}",
        a.mesh,
        stats.triangles,
        a.width,
        a.height,
        a.threads,
        stats.bvh_build.as_secs_f64(),
        rays.len(),
        shadow.len(),
        tp + ts,
        rays.len() as f64 / tp / 1e6,
        shadow.len() as f64 / ts / 1e6,
        (rays.len() + shadow.len()) as f64 / (tp + ts) / 1e6,
        t.occluded as f64 / shadow.len().max(1) as f64,
        a.block.0,
        a.block.1,
        prays.len() as f64 / pp / 1e6,
        pshadow.len() as f64 / ps / 1e6,
        bad,
        bad_shadow,
    );
    assert_eq!(t.hits, shadow.len());
    if a.variants {
        variants(&scene, &a, &rays, &shadow);
    }
    if bad + bad_shadow > 0 {
        eprintln!("packets differ from single rays: {bad} camera, {bad_shadow} shadow rays");
        std::process::exit(1);
    }
}

// ---------------------------------------------------------------------------
// The investigation: the same rays through BVHs built here.

struct ObvhsBvh2 {
    bvh: Bvh2,
    tris: Vec<RtTriangle>,
}

struct ObvhsCwbvh {
    bvh: CwBvh,
    tris: Vec<RtTriangle>,
}

impl ObvhsBvh2 {
    #[inline(always)]
    fn closest_inline(&self, o: Vec3, d: Vec3) -> (f32, u32) {
        let ray = Ray::new(o.into(), d.into(), 0.0, f32::INFINITY);
        let mut hit = RayHit::none();
        if self
            .bvh
            .ray_traverse(ray, &mut hit, |r, id| self.tris[id].intersect(r))
        {
            (hit.t, hit.primitive_id)
        } else {
            (f32::INFINITY, u32::MAX)
        }
    }
    #[inline(always)]
    fn occluded_inline(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        let ray = Ray::new(o.into(), d.into(), 0.0, t_max);
        !self
            .bvh
            .ray_traverse_miss(ray, |r, id| self.tris[id].intersect(r))
    }
}

impl Tracer for ObvhsBvh2 {
    fn closest(&self, o: Vec3, d: Vec3) -> (f32, u32) {
        self.closest_inline(o, d)
    }
    fn occluded(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        self.occluded_inline(o, d, t_max)
    }
}

impl ObvhsCwbvh {
    #[inline(always)]
    fn closest_inline(&self, o: Vec3, d: Vec3) -> (f32, u32) {
        let ray = Ray::new(o.into(), d.into(), 0.0, f32::INFINITY);
        let mut hit = RayHit::none();
        if self
            .bvh
            .ray_traverse(ray, &mut hit, |r, id| self.tris[id].intersect(r))
        {
            (hit.t, hit.primitive_id)
        } else {
            (f32::INFINITY, u32::MAX)
        }
    }
    #[inline(always)]
    fn occluded_inline(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        let ray = Ray::new(o.into(), d.into(), 0.0, t_max);
        !self
            .bvh
            .ray_traverse_miss(ray, |r, id| self.tris[id].intersect(r))
    }
}

impl Tracer for ObvhsCwbvh {
    fn closest(&self, o: Vec3, d: Vec3) -> (f32, u32) {
        self.closest_inline(o, d)
    }
    fn occluded(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        self.occluded_inline(o, d, t_max)
    }
}

/// obvhs's own traversal compiled for a wider instruction set (the
/// portable binary checks the CPU at run time, as Embree does): 0 = AVX,
/// 1 = AVX2, 2 = AVX2 + FMA, 3 = AVX-512 (F, VL), 4 = SSE4.1 only. The same SSE intrinsics
/// come out VEX/EVEX-encoded (three operands, fewer register copies).
struct Isa(ObvhsBvh2, u8);

macro_rules! isa_fns {
    ($closest:ident, $occluded:ident, $features:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        fn $closest(b: &ObvhsBvh2, o: Vec3, d: Vec3) -> (f32, u32) {
            b.closest_inline(o, d)
        }
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        fn $occluded(b: &ObvhsBvh2, o: Vec3, d: Vec3, t_max: f32) -> bool {
            b.occluded_inline(o, d, t_max)
        }
    };
}
isa_fns!(closest_avx, occluded_avx, "avx");
isa_fns!(closest_avx2, occluded_avx2, "avx2");
isa_fns!(closest_fma, occluded_fma, "avx2,fma");
isa_fns!(closest_avx512, occluded_avx512, "avx512f,avx512vl");
isa_fns!(closest_sse41, occluded_sse41, "sse4.1");

#[cfg(target_arch = "x86_64")]
impl Tracer for Isa {
    fn closest(&self, o: Vec3, d: Vec3) -> (f32, u32) {
        // SAFETY: only constructed after `is_x86_feature_detected!`.
        unsafe {
            match self.1 {
                0 => closest_avx(&self.0, o, d),
                1 => closest_avx2(&self.0, o, d),
                2 => closest_fma(&self.0, o, d),
                3 => closest_avx512(&self.0, o, d),
                _ => closest_sse41(&self.0, o, d),
            }
        }
    }
    fn occluded(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        // SAFETY: as above.
        unsafe {
            match self.1 {
                0 => occluded_avx(&self.0, o, d, t_max),
                1 => occluded_avx2(&self.0, o, d, t_max),
                2 => occluded_fma(&self.0, o, d, t_max),
                3 => occluded_avx512(&self.0, o, d, t_max),
                _ => occluded_sse41(&self.0, o, d, t_max),
            }
        }
    }
}

/// CWBVH traversal compiled for AVX2.
struct CwAvx2(ObvhsCwbvh);

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn cw_closest_avx2(b: &ObvhsCwbvh, o: Vec3, d: Vec3) -> (f32, u32) {
    b.closest_inline(o, d)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn cw_occluded_avx2(b: &ObvhsCwbvh, o: Vec3, d: Vec3, t_max: f32) -> bool {
    b.occluded_inline(o, d, t_max)
}

#[cfg(target_arch = "x86_64")]
impl Tracer for CwAvx2 {
    fn closest(&self, o: Vec3, d: Vec3) -> (f32, u32) {
        // SAFETY: only constructed after `is_x86_feature_detected!`.
        unsafe { cw_closest_avx2(&self.0, o, d) }
    }
    fn occluded(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        // SAFETY: as above.
        unsafe { cw_occluded_avx2(&self.0, o, d, t_max) }
    }
}

/// A hand-written BVH2 traversal over obvhs's nodes: the same visiting
/// order as obvhs (nearer child first), an uninitialized fixed stack, no
/// bounds checks, and the slab test in the `min · inv − origin · inv` form
/// (precomputed per ray).
struct Hand(ObvhsBvh2);

#[derive(Clone, Copy)]
struct HandRay {
    inv: Vec3A,
    oinv: Vec3A,
}

#[inline(always)]
fn slab(n: &Bvh2Node, r: &HandRay, t_max: f32) -> f32 {
    let t1 = n.aabb.min * r.inv - r.oinv;
    let t2 = n.aabb.max * r.inv - r.oinv;
    let near = t1.min(t2).max_element().max(0.0);
    let far = t1.max(t2).min_element().min(t_max);
    if near <= far {
        near
    } else {
        f32::INFINITY
    }
}

impl Hand {
    /// Closest hit (`any = false`) or first hit (`any = true`).
    #[inline(always)]
    fn trace(&self, o: Vec3, d: Vec3, t_max: f32, any: bool) -> (f32, u32) {
        let nodes = &self.0.bvh.nodes;
        let tris = &self.0.tris;
        let ray0 = Ray::new(o.into(), d.into(), 0.0, t_max);
        let r = HandRay {
            inv: ray0.inv_direction,
            oinv: ray0.origin * ray0.inv_direction,
        };
        let mut ray = ray0;
        let mut best = u32::MAX;
        let mut stack = [std::mem::MaybeUninit::<u32>::uninit(); 64];
        let mut sp = 0usize;
        let Some(root) = nodes.first() else {
            return (f32::INFINITY, u32::MAX);
        };
        if slab(root, &r, ray.tmax) == f32::INFINITY {
            return (f32::INFINITY, u32::MAX);
        }
        let leaf = |n: &Bvh2Node, ray: &mut Ray, best: &mut u32| -> bool {
            for id in n.first_index..n.first_index + n.prim_count {
                // SAFETY: leaf ranges index the reordered triangles.
                let t = unsafe { tris.get_unchecked(id as usize) }.intersect(ray);
                if t < ray.tmax {
                    ray.tmax = t;
                    *best = id;
                    if any {
                        return true;
                    }
                }
            }
            false
        };
        if root.prim_count > 0 {
            leaf(root, &mut ray, &mut best);
            return if best == u32::MAX {
                (f32::INFINITY, u32::MAX)
            } else {
                (ray.tmax, best)
            };
        }
        let mut current = root.first_index as usize;
        loop {
            // SAFETY: inner nodes point at two children inside `nodes`.
            let (mut a, mut b) = unsafe {
                (
                    nodes.get_unchecked(current),
                    nodes.get_unchecked(current + 1),
                )
            };
            let mut ta = slab(a, &r, ray.tmax);
            let mut tb = slab(b, &r, ray.tmax);
            if ta > tb {
                std::mem::swap(&mut ta, &mut tb);
                std::mem::swap(&mut a, &mut b);
            }
            let mut go_a = false;
            if ta < ray.tmax {
                if a.prim_count > 0 {
                    if leaf(a, &mut ray, &mut best) {
                        break;
                    }
                } else {
                    go_a = true;
                }
            }
            let mut go_b = false;
            if tb < ray.tmax {
                if b.prim_count > 0 {
                    if leaf(b, &mut ray, &mut best) {
                        break;
                    }
                } else {
                    go_b = true;
                }
            }
            match (go_a, go_b) {
                (true, true) => {
                    current = a.first_index as usize;
                    if sp < stack.len() {
                        stack[sp].write(b.first_index);
                        sp += 1;
                    }
                }
                (true, false) => current = a.first_index as usize,
                (false, true) => current = b.first_index as usize,
                (false, false) => {
                    if sp == 0 {
                        break;
                    }
                    sp -= 1;
                    // SAFETY: written before `sp` was raised past it.
                    current = unsafe { stack[sp].assume_init() } as usize;
                }
            }
        }
        if best == u32::MAX {
            (f32::INFINITY, u32::MAX)
        } else {
            (ray.tmax, best)
        }
    }
}

impl Tracer for Hand {
    fn closest(&self, o: Vec3, d: Vec3) -> (f32, u32) {
        self.trace(o, d, f32::INFINITY, false)
    }
    fn occluded(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        self.trace(o, d, t_max, true).1 != u32::MAX
    }
}

fn reorder(tris: &[Triangle], order: &[u32]) -> Vec<RtTriangle> {
    order
        .iter()
        .map(|&i| RtTriangle::from(&tris[i as usize]))
        .collect()
}

fn bvh2_bytes(b: &Bvh2) -> usize {
    b.nodes.len() * std::mem::size_of::<Bvh2Node>()
}

fn variants(
    scene: &lightrig_render::Scene,
    a: &Args,
    rays: &[(Vec3, Vec3)],
    shadow: &[(Vec3, Vec3, f32)],
) {
    let tris: Vec<Triangle> = (0..scene.geometry().triangle_count())
        .map(|i| {
            let ([v0, v1, v2], _) = scene.geometry().triangle(i);
            Triangle {
                v0: v0.into(),
                v1: v1.into(),
                v2: v2.into(),
            }
        })
        .collect();
    println!(
        "variants: {} triangles, RtTriangle {} B each ({:.1} MiB)",
        tris.len(),
        std::mem::size_of::<RtTriangle>(),
        (tris.len() * std::mem::size_of::<RtTriangle>()) as f64 / 1048576.0
    );
    let with_leaf = |p: BvhBuildParams, leaf: u32| BvhBuildParams {
        max_prims_per_leaf: leaf,
        ..p
    };
    let presets: Vec<(String, BvhBuildParams)> = vec![
        ("very_fast".into(), BvhBuildParams::very_fast_build()),
        ("fast".into(), BvhBuildParams::fast_build()),
        ("medium".into(), BvhBuildParams::medium_build()),
        ("slow".into(), BvhBuildParams::slow_build()),
        (
            "fast leaf<=1".into(),
            with_leaf(BvhBuildParams::fast_build(), 1),
        ),
        (
            "fast leaf<=2".into(),
            with_leaf(BvhBuildParams::fast_build(), 2),
        ),
        (
            "fast leaf<=4".into(),
            with_leaf(BvhBuildParams::fast_build(), 4),
        ),
        (
            "medium leaf<=4".into(),
            with_leaf(BvhBuildParams::medium_build(), 4),
        ),
    ];
    let mut tracers: Vec<(String, f64, Box<dyn Tracer>)> = Vec::new();
    let build = |p: BvhBuildParams| {
        let t = Instant::now();
        let bvh = build_bvh2_from_tris(&tris, p, &mut Duration::default());
        let rt = reorder(&tris, &bvh.primitive_indices);
        (t.elapsed().as_secs_f64(), ObvhsBvh2 { bvh, tris: rt })
    };
    for (name, p) in &presets {
        let (s, b) = build(*p);
        let leaves = b.bvh.nodes.iter().filter(|n| n.prim_count > 0).count();
        println!(
            "  bvh2 {name:>13}: build {s:.3} s, {} nodes ({:.1} MiB), {:.2} tris/leaf, depth {}",
            b.bvh.nodes.len(),
            bvh2_bytes(&b.bvh) as f64 / 1048576.0,
            tris.len() as f64 / leaves as f64,
            b.bvh.max_depth
        );
        tracers.push((format!("bvh2 {name}"), s, Box::new(b)));
    }
    for (name, p) in [
        ("fast", BvhBuildParams::fast_build()),
        ("medium", BvhBuildParams::medium_build()),
    ] {
        let t = Instant::now();
        let bvh = build_cwbvh_from_tris(&tris, p, &mut Duration::default());
        let rt = reorder(&tris, &bvh.primitive_indices);
        let s = t.elapsed().as_secs_f64();
        println!(
            "  cwbvh {name:>12}: build {s:.3} s, {} nodes ({:.1} MiB)",
            bvh.nodes.len(),
            (bvh.nodes.len() * std::mem::size_of_val(&bvh.nodes[0])) as f64 / 1048576.0
        );
        tracers.push((
            format!("cwbvh {name}"),
            s,
            Box::new(ObvhsCwbvh { bvh, tris: rt }),
        ));
    }
    let (s, b) = build(BvhBuildParams::fast_build());
    tracers.push(("bvh2 fast, hand traversal".into(), s, Box::new(Hand(b))));
    #[cfg(target_arch = "x86_64")]
    {
        let isa = [
            ("avx", is_x86_feature_detected!("avx")),
            ("avx2", is_x86_feature_detected!("avx2")),
            (
                "avx2+fma",
                is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            ),
            (
                "avx512",
                is_x86_feature_detected!("avx512f") && is_x86_feature_detected!("avx512vl"),
            ),
            ("sse4.1", is_x86_feature_detected!("sse4.1")),
        ];
        for (k, (name, ok)) in isa.into_iter().enumerate() {
            if ok {
                let (s, b) = build(BvhBuildParams::fast_build());
                tracers.push((
                    format!("bvh2 fast, obvhs traversal in {name}"),
                    s,
                    Box::new(Isa(b, k as u8)),
                ));
            }
        }
        if isa[0].1 {
            // The wider instruction set must find bit-identical hits.
            let (_, b) = build(BvhBuildParams::fast_build());
            let wide = Isa(b, 0);
            let same_hits = rays.iter().all(|&(o, d)| {
                let (p, q) = (wide.0.closest(o, d), wide.closest(o, d));
                p.0.to_bits() == q.0.to_bits() && p.1 == q.1
            });
            let same_occl = shadow
                .iter()
                .all(|&(o, d, t)| wide.0.occluded(o, d, t) == wide.occluded(o, d, t));
            println!("  avx vs portable traversal, same BVH: identical hits {same_hits}, identical occlusion {same_occl}");
        }
        if isa[1].1 {
            let (s, b) = build(with_leaf(BvhBuildParams::fast_build(), 4));
            tracers.push(("bvh2 fast leaf<=4, avx2".into(), s, Box::new(Isa(b, 1))));
            let (s, b) = build(BvhBuildParams::medium_build());
            tracers.push(("bvh2 medium, avx2".into(), s, Box::new(Isa(b, 1))));
            let t = Instant::now();
            let bvh = build_cwbvh_from_tris(
                &tris,
                BvhBuildParams::fast_build(),
                &mut Duration::default(),
            );
            let rt = reorder(&tris, &bvh.primitive_indices);
            let s = t.elapsed().as_secs_f64();
            tracers.push((
                "cwbvh fast, avx2".into(),
                s,
                Box::new(CwAvx2(ObvhsCwbvh { bvh, tris: rt })),
            ));
        }
    }
    // Interleaved rounds so machine load hits every variant alike; the
    // Scene itself is in every round as the reference.
    let rounds = a.runs.max(3);
    let k = tracers.len() + 1;
    let mut prim = vec![Vec::new(); k];
    let mut shad = vec![Vec::new(); k];
    let mut hits = vec![0usize; k];
    for _ in 0..rounds {
        for i in 0..k {
            let tr: &dyn Tracer = if i == 0 {
                scene
            } else {
                tracers[i - 1].2.as_ref()
            };
            let t = workload_cpu(tr, rays, shadow);
            prim[i].push(t.primary);
            shad[i].push(t.shadow);
            hits[i] = t.hits * 1_000_000 + t.occluded;
        }
    }
    let base = (median(prim[0].clone()), median(shad[0].clone()));
    println!(
        "  variant (median of {rounds} interleaved rounds, 1 thread, CPU time)  camera Mrays/s  shadow Mrays/s  vs Scene  hits,occluded"
    );
    for i in 0..k {
        let name = if i == 0 {
            "lightrig_render::Scene (reference)"
        } else {
            &tracers[i - 1].0
        };
        let (p, s) = (median(prim[i].clone()), median(shad[i].clone()));
        println!(
            "  {name:<44} {:>8.2} {:>14.2}   {:>5.2} / {:.2}  {},{}",
            rays.len() as f64 / p / 1e6,
            shadow.len() as f64 / s / 1e6,
            base.0 / p,
            base.1 / s,
            hits[i] / 1_000_000,
            hits[i] % 1_000_000
        );
    }
}
