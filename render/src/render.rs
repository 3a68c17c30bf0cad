//! The tile renderer: primary rays, shading per selected light, AOVs.

use crate::camera::Camera;
use crate::error::RenderError;
use crate::geometry::Geometry;
use crate::packet::PacketRay;
use crate::points::{PointLight, SampleSurface, ShadingPoints, NO_POINT};
use crate::sample::{pixel_seed, Filter, Pattern};
use crate::scene::{Hit, Scene};
use crate::shadow::SceneOccluder;
use crate::visible::{Primary, Visibility, NO_TRIANGLE};
use crate::window::Window;
use glam::Vec3;
use rayon::prelude::*;
use rig::Shading;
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
    /// Shading points the lights ran over ([`crate::ShadingPoints`]): one
    /// per hit sample with [`rig::Shading::Sample`], about one per surface
    /// per pixel with [`rig::Shading::Pixel`].
    pub shading_points: u64,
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
    /// Shading points of this tile.
    points: u64,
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
            shading: settings.shading,
            lit_by: scene
                .objects()
                .iter()
                .map(|o| {
                    let mut lit = vec![false; scene.lights().len()];
                    for &l in &o.lights {
                        lit[l as usize] = true;
                    }
                    lit
                })
                .collect(),
        };
        tiles
            .par_iter()
            .enumerate()
            .map_init(
                || ctx.buffers(),
                |buffers, (i, t)| {
                    let tile = ctx.render_tile(i, *t, buffers);
                    bar.inc(1);
                    tile
                },
            )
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
            shading_points: rendered.iter().map(|t| t.points).sum(),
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
    /// Where the lights are evaluated.
    shading: Shading,
    /// Per object (document order), per light: whether the light lights it.
    lit_by: Vec<Vec<bool>>,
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

/// A strip's buffers, reused from strip to strip of a tile.
#[derive(Default)]
struct Buffers {
    /// Each sample's offset from its pixel's centre, pixels.
    offsets: Vec<(f32, f32)>,
    /// Each sample's filter weight.
    weights: Vec<f32>,
    /// Raster: sample positions, proposed triangles, depth keys.
    xs: Vec<f32>,
    ys: Vec<f32>,
    ids: Vec<u32>,
    keys: Vec<f32>,
    /// Traced: the camera rays of the strip.
    rays: Vec<PacketRay>,
    /// Each sample's hit.
    hits: Vec<Option<Hit>>,
    /// Each sample's surface.
    surfaces: Vec<SampleSurface>,
    /// Each sample's shading point, or [`NO_POINT`].
    point_of: Vec<u32>,
    points: ShadingPoints,
    /// Each point's light per light (light-major).
    lit: Vec<PointLight>,
    /// Pixel shading: the samples of merged points that split.
    refined: ShadingPoints,
    /// Their light per light.
    lit_refined: Vec<PointLight>,
    /// One sample's share per light.
    shares: Vec<Vec3>,
    /// One pixel's sums per light.
    sums: Vec<Vec3>,
}

impl Context<'_> {
    /// A worker's buffers, reused from tile to tile.
    fn buffers(&self) -> Buffers {
        let nl = self.scene.lights().len();
        Buffers {
            shares: vec![Vec3::ZERO; nl],
            sums: vec![Vec3::ZERO; nl],
            ..Buffers::default()
        }
    }

    // Out of line: profiles collect from it (`--toggle-collect`).
    #[inline(never)]
    fn render_tile(&self, index: usize, window: Window, buffers: &mut Buffers) -> Tile {
        let n = window.pixels();
        let nl = self.scene.lights().len();
        let mut tile = Tile {
            window,
            bvh_rays: 0,
            points: 0,
            beauty: Vec::with_capacity(n),
            lights: vec![Vec::with_capacity(n); nl],
            depth: Vec::with_capacity(n),
            normal: Vec::with_capacity(n),
            id: Vec::with_capacity(n),
            ultraviolet: Vec::with_capacity(n),
            fog: Vec::with_capacity(n),
        };
        // The tile in strips of whole rows holding at most STRIP_SAMPLES
        // samples (the whole tile up to 64 spp), so that the per-sample
        // buffers and the shading points stay small at any spp; each strip
        // is rasterized against the tile's triangles, which gives the same
        // proposals as the whole tile would.
        let spp = self.spp as usize;
        let rows = (STRIP_SAMPLES / (window.width() as usize * spp)).max(1) as u32;
        for y0 in (window.y0..window.y1).step_by(rows as usize) {
            let strip = Window {
                y0,
                y1: (y0 + rows).min(window.y1),
                ..window
            };
            self.render_strip(index, strip, buffers, &mut tile);
        }
        tile
    }

    /// Renders the rows of `strip` (part of tile `index`) into `tile` in
    /// the four passes: visibility, shading points, lights, resolve.
    fn render_strip(&self, index: usize, strip: Window, b: &mut Buffers, tile: &mut Tile) {
        // Every sample's offset from its pixel's centre, laid out pixel by
        // pixel (row-major) and sample by sample: the same positions feed
        // the raster, the shading and the filter, in either visibility
        // mode.
        let spp = self.spp as usize;
        let r = self.filter.radius();
        b.offsets.clear();
        for y in strip.y0..strip.y1 {
            for x in strip.x0..strip.x1 {
                let pattern = Pattern::new(self.spp, pixel_seed(x, y));
                for s in 0..self.spp {
                    let (u, v) = pattern.sample(s);
                    b.offsets.push(((2.0 * u - 1.0) * r, (2.0 * v - 1.0) * r));
                }
            }
        }
        b.weights.clear();
        b.weights
            .extend(b.offsets.iter().map(|&(dx, dy)| self.filter.weight(dx, dy)));

        // 1. Visibility: each sample's hit.
        self.visibility(index, strip, b, &mut tile.bvh_rays);

        // Each sample's surface: position, face-forwarded normals, object
        // and material.
        b.surfaces.clear();
        let geometry = self.scene.geometry();
        let mut k = 0;
        each_position(strip, spp, &b.offsets, |px, py| {
            let surface = match b.hits[k] {
                None => SampleSurface::MISS,
                Some(hit) => {
                    let ray = self.camera.ray(px, py);
                    surface_at(geometry, &hit, ray.origin, ray.direction)
                }
            };
            b.surfaces.push(surface);
            k += 1;
        });

        // 2. Shading points.
        b.points.build(
            self.shading,
            spp,
            &b.surfaces,
            &b.weights,
            &b.offsets,
            &mut b.point_of,
        );

        tile.points += b.points.len() as u64;

        // 3. Lights, over the points.
        let scene = self.scene;
        let occ = SceneOccluder::new(scene, scene.shadows());
        let lit = |object: u32, l: usize| self.lit_by[object as usize][l];
        b.points
            .light(scene.lights(), geometry, &occ, lit, &mut b.lit);
        // Pixel shading: merged points whose light varies across the pixel
        // split into their samples, lit in turn.
        b.refined.clear();
        if self.shading == Shading::Pixel {
            b.points.refine(
                scene.lights().len(),
                &b.lit,
                &b.surfaces,
                &mut b.point_of,
                &mut b.refined,
            );
            b.refined
                .light(scene.lights(), geometry, &occ, lit, &mut b.lit_refined);
            tile.points += b.refined.len() as u64;
        }

        // 4. Resolve, pixel by pixel.
        let mut k = 0;
        for y in strip.y0..strip.y1 {
            for x in strip.x0..strip.x1 {
                self.resolve_pixel(x, y, k, b, tile);
                k += spp;
            }
        }
    }

    /// Pass 1: each sample's hit into `b.hits`. Rasterized: the raster's
    /// proposed triangle ([`NO_TRIANGLE`] is a miss), confirmed by the
    /// exact ray/triangle test, or, where that rejects it, the BVH's hit
    /// (counted in `bvh_rays`). Traced: every camera ray of the strip
    /// through the BVH in packets of consecutive samples (a pixel's
    /// samples, or neighbouring pixels of a row), which give each ray the
    /// hit `Geometry::intersect` gives it.
    fn visibility(&self, index: usize, strip: Window, b: &mut Buffers, bvh_rays: &mut u64) {
        let spp = self.spp as usize;
        let geometry = self.scene.geometry();
        b.hits.clear();
        if let Some(primary) = &self.primary {
            b.xs.clear();
            b.ys.clear();
            each_position(strip, spp, &b.offsets, |px, py| {
                b.xs.push(px);
                b.ys.push(py);
            });
            b.ids.clear();
            b.ids.resize(b.xs.len(), NO_TRIANGLE);
            primary.rasterize(
                index,
                strip,
                self.spp,
                &b.xs,
                &b.ys,
                &mut b.ids,
                &mut b.keys,
            );
            for ((&px, &py), &triangle) in b.xs.iter().zip(&b.ys).zip(&b.ids) {
                let hit = if triangle == NO_TRIANGLE {
                    None
                } else {
                    let ray = self.camera.ray(px, py);
                    match geometry.intersect_triangle(
                        triangle,
                        ray.origin,
                        ray.direction,
                        0.0,
                        f32::INFINITY,
                    ) {
                        Some(t) => Some(Hit { t, triangle }),
                        None => {
                            *bvh_rays += 1;
                            geometry.intersect(ray.origin, ray.direction, 0.0, f32::INFINITY)
                        }
                    }
                };
                b.hits.push(hit);
            }
        } else {
            b.rays.clear();
            each_position(strip, spp, &b.offsets, |px, py| {
                let ray = self.camera.ray(px, py);
                b.rays.push(PacketRay {
                    origin: ray.origin,
                    direction: ray.direction,
                    t_min: 0.0,
                    t_max: f32::INFINITY,
                });
            });
            b.hits.resize(b.rays.len(), None);
            self.scene.intersect_packet(&b.rays, &mut b.hits);
            *bvh_rays += b.rays.len() as u64;
        }
    }

    /// Pass 4 for pixel `(x, y)`, whose samples start at `first` in the
    /// strip's buffers: each sample takes its point's share per light
    /// (dimmed by the fog's extinction along its ray, plus each light's
    /// fog along it) through the filter into the beauty, the light layers
    /// and the AOVs.
    fn resolve_pixel(&self, x: u32, y: u32, first: usize, b: &mut Buffers, tile: &mut Tile) {
        let scene = self.scene;
        let lights = scene.lights();
        let np = b.points.len();
        let seed = pixel_seed(x, y);
        let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
        let shares = &mut b.shares;
        let sums = &mut b.sums;
        sums.fill(Vec3::ZERO);
        let mut beauty = Vec3::ZERO;
        let mut fog_sum = Vec3::ZERO;
        let (mut alpha, mut weights, mut ultraviolet) = (0.0f32, 0.0f32, 0.0f32);
        // The sample nearest the centre supplies depth, normal and id.
        let mut nearest = f32::INFINITY;
        let (mut depth, mut normal, mut id) = (f32::INFINITY, Vec3::ZERO, -1.0f32);
        let fog_pattern = scene
            .fog()
            .map(|_| Pattern::new(self.spp, seed ^ 0x5bd1_e995));
        let occ = SceneOccluder::new(scene, scene.shadows());
        for s in 0..self.spp as usize {
            let k = first + s;
            let (dx, dy) = b.offsets[k];
            let w = b.weights[k];
            let surface = &b.surfaces[k];
            let point = b.point_of[k];
            // The point's share of each light (zero on a miss), and its
            // ultraviolet summed over the lights in light order.
            let mut sample_uv = 0.0;
            if point == NO_POINT {
                shares.fill(Vec3::ZERO);
            } else {
                let p = point as usize;
                // Points from `np` on are refined ones.
                let (lit, n, p) = if p < np {
                    (&b.lit, np, p)
                } else {
                    (&b.lit_refined, b.refined.len(), p - np)
                };
                for (l, share) in shares.iter_mut().enumerate() {
                    let lit = &lit[l * n + p];
                    *share = lit.share;
                    sample_uv += lit.ultraviolet;
                }
            }
            let fog = match scene.fog() {
                Some(f) => {
                    // The fog march's offset: a second, decorrelated
                    // stratified coordinate of the same deterministic
                    // pattern (only drawn when there is fog to march).
                    let jitter = fog_pattern.as_ref().map_or(0.0, |p| p.sample(s as u32).0);
                    let ray = self.camera.ray(cx + dx, cy + dy);
                    let t_end = if surface.is_hit() {
                        let tr = f.transmittance(ray.origin, ray.direction, surface.t);
                        if tr < 1.0 {
                            shares.iter_mut().for_each(|s| *s *= tr);
                        }
                        surface.t
                    } else {
                        scene.geometry().exit_distance(ray.origin, ray.direction)
                    };
                    f.inscatter(
                        lights,
                        &occ,
                        (ray.origin, ray.direction),
                        t_end,
                        jitter,
                        shares,
                    )
                }
                None => Vec3::ZERO,
            };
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
            if surface.is_hit() {
                alpha += w;
                ultraviolet += w * sample_uv;
                if d2 < nearest {
                    nearest = d2;
                    depth = surface.t;
                    normal = surface.n;
                    id = surface.object as f32;
                }
            } else {
                beauty += w * self.background;
                if d2 < nearest {
                    nearest = d2;
                    depth = f32::INFINITY;
                    normal = Vec3::ZERO;
                    id = -1.0;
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
}

/// What a camera ray `origin + t · direction` sees at `hit`: the shading
/// normal face-forwarded toward the viewer (flipped to the geometric
/// normal's side; a smooth normal bent away from the viewer gives way to
/// the facing geometric normal, rather than shading from behind).
#[inline]
fn surface_at(geometry: &Geometry, hit: &Hit, origin: Vec3, direction: Vec3) -> SampleSurface {
    let p = origin + direction * hit.t;
    let v = -direction;
    let (ng, mut n) = geometry.normals(hit, origin, direction);
    if ng.dot(v) < 0.0 {
        n = -n;
    }
    if n.dot(v) < 0.0 {
        n = if ng.dot(v) < 0.0 { -ng } else { ng };
    }
    SampleSurface {
        p,
        n,
        v,
        ng,
        t: hit.t,
        object: geometry.object_of(hit.triangle),
        material: geometry.material_index_of(hit.triangle),
    }
}
