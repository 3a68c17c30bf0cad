//! The tile renderer: primary rays, shading per selected light, AOVs.

use crate::camera::Camera;
use crate::error::RenderError;
use crate::packet::PacketRay;
use crate::sample::{pixel_seed, Filter, Pattern};
use crate::scene::{Hit, Scene};
use crate::shadow::SceneOccluder;
use crate::visible::{Primary, Visibility, NO_TRIANGLE};
use crate::window::Window;
use glam::Vec3;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Most worker threads a render accepts ([`RenderOptions::threads`]).
pub const MAX_THREADS: usize = 1024;

/// Most camera samples a tile keeps buffers for at once (positions,
/// proposals, depth keys: 24 bytes each); a tile with more (above 64 spp)
/// is rendered in strips of rows.
const STRIP_SAMPLES: usize = 65_536;

/// How to run a render (what the scene file does not say).
#[derive(Clone, Debug, Default)]
pub struct RenderOptions {
    /// Worker threads, at most [`MAX_THREADS`]; 0 means rayon's global
    /// pool (one thread per core, or `RAYON_NUM_THREADS`).
    pub threads: usize,
    /// Render only this window of the full image (`--crop`); `None`, the
    /// whole image.
    pub crop: Option<Window>,
    /// Show a progress bar on stderr (indicatif hides it anyway when stderr
    /// is not a terminal).
    pub progress: bool,
}

/// One light's layer: its contribution to every pixel of the window.
#[derive(Clone, Debug)]
pub struct LightLayer {
    /// The light's name (the EXR layer name).
    pub name: String,
    /// Linear RGB per pixel, row-major over the window.
    pub pixels: Vec<Vec3>,
}

/// Counts and times of one render.
#[derive(Clone, Copy, Debug, Default)]
pub struct RenderStats {
    /// Samples per pixel.
    pub spp: u32,
    /// Camera rays (one per sample).
    pub camera_rays: u64,
    /// Camera rays that went through the BVH: all of them with
    /// [`Visibility::Trace`]; with [`Visibility::Raster`] only those whose
    /// proposed triangle the exact test rejected (samples within
    /// [`crate::visible::EDGE_SLACK`] of an edge).
    pub bvh_camera_rays: u64,
    /// Wall time from the first ray to the last pixel (the visibility
    /// set-up included).
    pub time: Duration,
    /// Wall time of projecting and binning the triangles for rasterized
    /// visibility (zero when traced).
    pub visibility_setup: Duration,
    /// Worker threads used.
    pub threads: usize,
}

impl RenderStats {
    /// Camera rays per second of wall time.
    #[must_use]
    pub fn rays_per_second(&self) -> f64 {
        self.camera_rays as f64 / self.time.as_secs_f64().max(1e-9)
    }
}

/// A rendered image: every AOV over the render window, row-major.
///
/// Conventions, per pixel (each pixel is a filter-weighted mean of its
/// samples, see [`crate::sample::Filter`]):
/// - `beauty`: linear RGB and alpha = the (weighted) fraction of samples
///   that hit a surface. RGB is exactly the sum of the light layers, plus the
///   background color times `1 − alpha` (black by default).
/// - `lights[i]`: light `i`'s share of the surface color (ambient, diffuse,
///   specular, and the fluorescence its ultraviolet causes).
/// - `ultraviolet`: the ultraviolet channel arriving at the surface, summed
///   over the lights selected for the object (not cosine-weighted; 0 on a
///   miss).
/// - `depth`, `normal`, `id` come from the one sample nearest the pixel's
///   centre, so the three agree: `depth` is the distance from the camera
///   along that ray (world units; `f32::INFINITY` on a miss), `normal` the
///   world-space shading normal face-forwarded toward the camera (zero on a
///   miss), `id` the object's index in the document as a float (`-1` on a
///   miss).
#[derive(Clone, Debug)]
pub struct Frame {
    /// Full image width (the EXR display window).
    pub width: u32,
    /// Full image height.
    pub height: u32,
    /// The rendered window (the EXR data window); every buffer holds
    /// `window.pixels()` values.
    pub window: Window,
    /// Linear RGBA.
    pub beauty: Vec<[f32; 4]>,
    /// One layer per light, in [`Scene::lights`] order.
    pub lights: Vec<LightLayer>,
    /// Distance along the camera ray.
    pub depth: Vec<f32>,
    /// World-space normal.
    pub normal: Vec<Vec3>,
    /// Object index, or −1.
    pub id: Vec<f32>,
    /// Incident ultraviolet.
    pub ultraviolet: Vec<f32>,
    /// The fog alone (already part of each light's layer and the beauty);
    /// empty when the scene has no fog.
    pub fog: Vec<Vec3>,
    /// Counts and times.
    pub stats: RenderStats,
}

/// One tile's output, row-major over the tile.
struct Tile {
    window: Window,
    /// Camera rays of this tile that went through the BVH.
    bvh_rays: u64,
    beauty: Vec<[f32; 4]>,
    lights: Vec<Vec<Vec3>>,
    depth: Vec<f32>,
    normal: Vec<Vec3>,
    id: Vec<f32>,
    ultraviolet: Vec<f32>,
    fog: Vec<Vec3>,
}

/// Renders the scene at its settings' size and samples.
///
/// Deterministic: a pixel's value depends only on the scene and the pixel's
/// coordinates in the full image, never on the thread count, the tile order
/// or the crop window.
pub fn render(scene: &Scene, options: &RenderOptions) -> Result<Frame, RenderError> {
    let settings = scene.settings();
    crate::scene::check_settings(settings, scene.file())?;
    let (width, height) = (settings.width, settings.height);
    let window = match options.crop {
        None => Window {
            x0: 0,
            y0: 0,
            x1: width,
            y1: height,
        },
        Some(w) => {
            let what = if w.x0 >= w.x1 || w.y0 >= w.y1 {
                Some("the window is empty")
            } else if w.x1 > width || w.y1 > height {
                Some("the window leaves the image")
            } else {
                None
            };
            if let Some(what) = what {
                return Err(RenderError::Crop {
                    x0: w.x0,
                    y0: w.y0,
                    x1: w.x1,
                    y1: w.y1,
                    width,
                    height,
                    what: what.into(),
                });
            }
            w
        }
    };
    let camera =
        Camera::new(scene.camera(), width, height).map_err(|what| RenderError::Camera {
            file: scene.file().to_string(),
            what,
        })?;

    let tiles = window.tiles();

    // A pool of its own for an explicit thread count; rayon's global pool
    // (one thread per core, already running) for 0.
    let pool = match options.threads {
        0 => None,
        n if n > MAX_THREADS => {
            return Err(RenderError::Threads {
                threads: n,
                message: format!("at most {MAX_THREADS}"),
            })
        }
        n => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| RenderError::Threads {
                    threads: n,
                    message: e.to_string(),
                })?,
        ),
    };
    let threads = pool
        .as_ref()
        .map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
    let bar = if options.progress {
        let bar = indicatif::ProgressBar::new(tiles.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} rendering [{bar:40}] {percent:>3}% {elapsed_precise} (eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar
    } else {
        indicatif::ProgressBar::hidden()
    };
    let filter = Filter::new(settings.filter);
    let start = Instant::now();
    let mut visibility_setup = Duration::ZERO;
    let mut work = || -> Vec<Tile> {
        // Primary visibility is part of the render (and of its time).
        let primary = (settings.visibility == Visibility::Raster
            && scene.geometry().triangle_count() > 0)
            .then(|| Primary::new(scene, &camera, window, filter.radius()));
        visibility_setup = start.elapsed();
        let ctx = Context {
            scene,
            camera,
            filter,
            spp: settings.spp,
            background: settings.background,
            primary,
        };
        tiles
            .par_iter()
            .enumerate()
            .map(|(i, t)| {
                let tile = ctx.render_tile(i, *t);
                bar.inc(1);
                tile
            })
            .collect()
    };
    let rendered = match &pool {
        Some(pool) => pool.install(work),
        None => work(),
    };
    let time = start.elapsed();
    bar.finish_and_clear();

    // Gather the tiles into the window's buffers.
    let n = window.pixels();
    let nl = scene.lights().len();
    let mut frame = Frame {
        width,
        height,
        window,
        beauty: vec![[0.0; 4]; n],
        lights: scene
            .lights()
            .iter()
            .map(|l| LightLayer {
                name: l.name.clone(),
                pixels: vec![Vec3::ZERO; n],
            })
            .collect(),
        depth: vec![f32::INFINITY; n],
        normal: vec![Vec3::ZERO; n],
        id: vec![-1.0; n],
        ultraviolet: vec![0.0; n],
        fog: if scene.fog().is_some() {
            vec![Vec3::ZERO; n]
        } else {
            Vec::new()
        },
        stats: RenderStats {
            spp: settings.spp,
            camera_rays: n as u64 * u64::from(settings.spp),
            bvh_camera_rays: rendered.iter().map(|t| t.bvh_rays).sum(),
            time,
            visibility_setup,
            threads,
        },
    };
    for tile in rendered {
        let tw = tile.window.width() as usize;
        for row in 0..tile.window.height() as usize {
            let src = row * tw..(row + 1) * tw;
            let dst_start = (tile.window.y0 - window.y0) as usize * window.width() as usize
                + row * window.width() as usize
                + (tile.window.x0 - window.x0) as usize;
            let dst = dst_start..dst_start + tw;
            frame.beauty[dst.clone()].copy_from_slice(&tile.beauty[src.clone()]);
            for l in 0..nl {
                frame.lights[l].pixels[dst.clone()].copy_from_slice(&tile.lights[l][src.clone()]);
            }
            frame.depth[dst.clone()].copy_from_slice(&tile.depth[src.clone()]);
            frame.normal[dst.clone()].copy_from_slice(&tile.normal[src.clone()]);
            frame.id[dst.clone()].copy_from_slice(&tile.id[src.clone()]);
            if !frame.fog.is_empty() {
                frame.fog[dst.clone()].copy_from_slice(&tile.fog[src.clone()]);
            }
            frame.ultraviolet[dst].copy_from_slice(&tile.ultraviolet[src]);
        }
    }
    Ok(frame)
}

/// Everything a worker needs, shared read-only.
struct Context<'a> {
    scene: &'a Scene,
    camera: Camera,
    filter: Filter,
    spp: u32,
    background: Vec3,
    /// Rasterized primary visibility, or `None` to trace every camera ray.
    primary: Option<Primary>,
}

/// Calls `f` with every sample's continuous image position in `strip`, in
/// the order of `offsets` (each sample's offset from its pixel's centre,
/// `spp` per pixel, pixels row-major).
#[inline(always)]
fn each_position(strip: Window, spp: usize, offsets: &[(f32, f32)], mut f: impl FnMut(f32, f32)) {
    let mut k = 0;
    for y in strip.y0..strip.y1 {
        for x in strip.x0..strip.x1 {
            let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
            for &(dx, dy) in &offsets[k..k + spp] {
                f(cx + dx, cy + dy);
            }
            k += spp;
        }
    }
}

/// What visibility found for the samples of a pixel.
#[derive(Clone, Copy)]
enum Found<'b> {
    /// Each sample's triangle proposed by the raster.
    Raster(&'b [u32]),
    /// Each sample's hit, traced in packets.
    Traced(&'b [Option<Hit>]),
}

impl Found<'_> {
    /// Sample `s`'s.
    #[inline]
    fn sample(self, s: usize) -> SampleHit {
        match self {
            Found::Raster(ids) => SampleHit::Proposed(ids[s]),
            Found::Traced(hits) => SampleHit::Traced(hits[s]),
        }
    }
}

/// What visibility found for one sample.
#[derive(Clone, Copy)]
enum SampleHit {
    /// The raster's proposed triangle, to confirm ([`NO_TRIANGLE`]: none).
    Proposed(u32),
    /// The traced hit.
    Traced(Option<Hit>),
}

/// What a camera sample that hits a surface sees (the light shares are
/// written to a caller's buffer).
struct SurfaceSample {
    t: f32,
    normal: Vec3,
    object: u32,
    ultraviolet: f32,
}

impl Context<'_> {
    fn render_tile(&self, index: usize, window: Window) -> Tile {
        let n = window.pixels();
        let nl = self.scene.lights().len();
        let mut tile = Tile {
            window,
            bvh_rays: 0,
            beauty: Vec::with_capacity(n),
            lights: vec![Vec::with_capacity(n); nl],
            depth: Vec::with_capacity(n),
            normal: Vec::with_capacity(n),
            id: Vec::with_capacity(n),
            ultraviolet: Vec::with_capacity(n),
            fog: Vec::with_capacity(n),
        };
        let mut shares = vec![Vec3::ZERO; nl];
        let mut sums = vec![Vec3::ZERO; nl];
        // The tile in strips of whole rows holding at most STRIP_SAMPLES
        // samples (the whole tile up to 64 spp), so that the per-sample
        // buffers stay small at any spp; each strip is rasterized against
        // the tile's triangles, which gives the same proposals as the
        // whole tile would.
        let spp = self.spp as usize;
        let rows = (STRIP_SAMPLES / (window.width() as usize * spp)).max(1) as u32;
        let mut offsets = Vec::new();
        let (mut xs, mut ys, mut ids, mut keys) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut packet = (Vec::new(), Vec::new());
        for y0 in (window.y0..window.y1).step_by(rows as usize) {
            let strip = Window {
                y0,
                y1: (y0 + rows).min(window.y1),
                ..window
            };
            self.render_strip(
                index,
                strip,
                &mut offsets,
                (&mut xs, &mut ys, &mut ids, &mut keys),
                (&mut packet.0, &mut packet.1),
                &mut tile,
                &mut shares,
                &mut sums,
            );
        }
        tile
    }

    /// Renders the rows of `strip` (part of tile `index`) into `tile`,
    /// reusing the caller's sample buffers.
    #[allow(clippy::too_many_arguments, clippy::type_complexity)]
    fn render_strip(
        &self,
        index: usize,
        strip: Window,
        offsets: &mut Vec<(f32, f32)>,
        (xs, ys, ids, keys): (&mut Vec<f32>, &mut Vec<f32>, &mut Vec<u32>, &mut Vec<f32>),
        (rays, hits): (&mut Vec<PacketRay>, &mut Vec<Option<Hit>>),
        tile: &mut Tile,
        shares: &mut [Vec3],
        sums: &mut [Vec3],
    ) {
        // Every sample's offset from its pixel's centre, laid out pixel by
        // pixel (row-major) and sample by sample: the same positions feed
        // the raster and the shading, in either visibility mode.
        let spp = self.spp as usize;
        let r = self.filter.radius();
        offsets.clear();
        for y in strip.y0..strip.y1 {
            for x in strip.x0..strip.x1 {
                let pattern = Pattern::new(self.spp, pixel_seed(x, y));
                for s in 0..self.spp {
                    let (u, v) = pattern.sample(s);
                    offsets.push(((2.0 * u - 1.0) * r, (2.0 * v - 1.0) * r));
                }
            }
        }
        let rasterized = if let Some(primary) = &self.primary {
            xs.clear();
            ys.clear();
            each_position(strip, spp, offsets, |px, py| {
                xs.push(px);
                ys.push(py);
            });
            ids.clear();
            ids.resize(xs.len(), NO_TRIANGLE);
            primary.rasterize(index, strip, self.spp, xs, ys, ids, keys);
            true
        } else {
            // Traced visibility: every camera ray of the strip through the
            // BVH in packets of consecutive samples (a pixel's samples, or
            // neighbouring pixels of a row), which give each ray the hit
            // `Geometry::intersect` gives it.
            rays.clear();
            each_position(strip, spp, offsets, |px, py| {
                let ray = self.camera.ray(px, py);
                rays.push(PacketRay {
                    origin: ray.origin,
                    direction: ray.direction,
                    t_min: 0.0,
                    t_max: f32::INFINITY,
                });
            });
            hits.clear();
            hits.resize(rays.len(), None);
            self.scene.intersect_packet(rays, hits);
            tile.bvh_rays += rays.len() as u64;
            false
        };
        let mut k = 0;
        for y in strip.y0..strip.y1 {
            for x in strip.x0..strip.x1 {
                let found = if rasterized {
                    Found::Raster(&ids[k..k + spp])
                } else {
                    Found::Traced(&hits[k..k + spp])
                };
                self.render_pixel(x, y, &offsets[k..k + spp], found, tile, shares, sums);
                k += spp;
            }
        }
    }

    /// Renders pixel `(x, y)` from its samples' `offsets` (pixels, from its
    /// centre) and what visibility found for each sample.
    #[allow(clippy::too_many_arguments)]
    fn render_pixel(
        &self,
        x: u32,
        y: u32,
        offsets: &[(f32, f32)],
        found: Found<'_>,
        tile: &mut Tile,
        shares: &mut [Vec3],
        sums: &mut [Vec3],
    ) {
        let seed = pixel_seed(x, y);
        let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
        sums.fill(Vec3::ZERO);
        let mut beauty = Vec3::ZERO;
        let mut fog_sum = Vec3::ZERO;
        let (mut alpha, mut weights, mut ultraviolet) = (0.0f32, 0.0f32, 0.0f32);
        // The sample nearest the centre supplies depth, normal and id.
        let mut nearest = f32::INFINITY;
        let (mut depth, mut normal, mut id) = (f32::INFINITY, Vec3::ZERO, -1.0f32);
        let fog_pattern = self
            .scene
            .fog()
            .map(|_| Pattern::new(self.spp, seed ^ 0x5bd1_e995));
        for (s, &(dx, dy)) in (0..self.spp).zip(offsets) {
            let w = self.filter.weight(dx, dy);
            // The fog march's offset: a second, decorrelated stratified
            // coordinate of the same deterministic pattern (only drawn when
            // there is fog to march).
            let jitter = fog_pattern.as_ref().map_or(0.0, |p| p.sample(s).0);
            let (sample, fog) = self.trace(
                cx + dx,
                cy + dy,
                jitter,
                found.sample(s as usize),
                shares,
                &mut tile.bvh_rays,
            );
            let d2 = dx * dx + dy * dy;
            fog_sum += w * fog;
            // Light shares (surface light plus each light's fog) add up
            // to the beauty, hit or miss.
            let mut color = Vec3::ZERO;
            for (sum, share) in sums.iter_mut().zip(shares.iter()) {
                *sum += w * *share;
                color += *share;
            }
            beauty += w * color;
            match sample {
                Some(hit) => {
                    alpha += w;
                    ultraviolet += w * hit.ultraviolet;
                    if d2 < nearest {
                        nearest = d2;
                        depth = hit.t;
                        normal = hit.normal;
                        id = hit.object as f32;
                    }
                }
                None => {
                    beauty += w * self.background;
                    if d2 < nearest {
                        nearest = d2;
                        depth = f32::INFINITY;
                        normal = Vec3::ZERO;
                        id = -1.0;
                    }
                }
            }
            weights += w;
        }
        let norm = if weights > 0.0 { 1.0 / weights } else { 0.0 };
        let b = beauty * norm;
        tile.beauty.push([b.x, b.y, b.z, alpha * norm]);
        for (layer, sum) in tile.lights.iter_mut().zip(sums.iter()) {
            layer.push(*sum * norm);
        }
        tile.depth.push(depth);
        tile.normal.push(normal);
        tile.id.push(id);
        tile.ultraviolet.push(ultraviolet * norm);
        tile.fog.push(fog_sum * norm);
    }

    /// Traces the camera ray through image position `(px, py)` and shades
    /// the hit, writing each light's share (its surface light, dimmed by
    /// fog extinction, plus its fog) into `shares`; returns the surface
    /// sample (`None` on a miss) and the ray's fog alone.
    ///
    /// `found` is what visibility found for the sample: the raster's
    /// proposed triangle ([`NO_TRIANGLE`] is a miss; a triangle the exact
    /// ray/triangle test confirms is the hit; one it rejects sends the ray
    /// through the BVH, counted in `bvh_rays`), or the hit the packet
    /// traversal already traced.
    #[inline]
    fn trace(
        &self,
        px: f32,
        py: f32,
        jitter: f32,
        found: SampleHit,
        shares: &mut [Vec3],
        bvh_rays: &mut u64,
    ) -> (Option<SurfaceSample>, Vec3) {
        let ray = self.camera.ray(px, py);
        let scene = self.scene;
        let occ = SceneOccluder::new(scene, scene.shadows());
        shares.fill(Vec3::ZERO);
        let found = match found {
            SampleHit::Traced(hit) => hit,
            SampleHit::Proposed(NO_TRIANGLE) => None,
            SampleHit::Proposed(triangle) => {
                match scene.geometry().intersect_triangle(
                    triangle,
                    ray.origin,
                    ray.direction,
                    0.0,
                    f32::INFINITY,
                ) {
                    Some(t) => Some(Hit { t, triangle }),
                    None => {
                        *bvh_rays += 1;
                        scene
                            .geometry()
                            .intersect(ray.origin, ray.direction, 0.0, f32::INFINITY)
                    }
                }
            }
        };
        let Some(hit) = found else {
            let fog = match scene.fog() {
                Some(f) => {
                    let t_end = scene.geometry().exit_distance(ray.origin, ray.direction);
                    f.inscatter(
                        scene.lights(),
                        &occ,
                        (ray.origin, ray.direction),
                        t_end,
                        jitter,
                        shares,
                    )
                }
                None => Vec3::ZERO,
            };
            return (None, fog);
        };
        let p = ray.origin + ray.direction * hit.t;
        let v = -ray.direction;
        // Face-forward toward the viewer; the shading normal is flipped to
        // the geometric normal's side.
        let (ng, mut n) = scene.geometry().normals(&hit, ray.origin, ray.direction);
        if ng.dot(v) < 0.0 {
            n = -n;
        }
        if n.dot(v) < 0.0 {
            // A smooth normal bent away from the viewer: shade with the
            // facing geometric normal rather than from behind.
            n = if ng.dot(v) < 0.0 { -ng } else { ng };
        }
        let object_index = scene.geometry().object_of(hit.triangle);
        let material = scene.geometry().material_of(hit.triangle);
        let lights = scene.lights();
        let mut ultraviolet = 0.0;
        // Shadow rays from the surface start off it along its normal.
        let surface = occ.with_normal(ng);
        for &l in &scene.objects()[object_index as usize].lights {
            let light = &lights[l as usize];
            let Some(illumination) = light.illuminate_with(p, &surface) else {
                continue;
            };
            ultraviolet += illumination.ultraviolet;
            shares[l as usize] = material.shade(light, &illumination, n, v);
        }
        let fog = match scene.fog() {
            Some(f) => {
                let tr = f.transmittance(ray.origin, ray.direction, hit.t);
                if tr < 1.0 {
                    shares.iter_mut().for_each(|s| *s *= tr);
                }
                f.inscatter(
                    lights,
                    &occ,
                    (ray.origin, ray.direction),
                    hit.t,
                    jitter,
                    shares,
                )
            }
            None => Vec3::ZERO,
        };
        (
            Some(SurfaceSample {
                t: hit.t,
                normal: n,
                object: object_index,
                ultraviolet,
            }),
            fog,
        )
    }
}
