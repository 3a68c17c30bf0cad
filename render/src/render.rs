//! The tile renderer: primary rays, shading per selected light, AOVs.

use crate::camera::Camera;
use crate::error::RenderError;
use crate::geometry::Geometry;
use crate::packet::PacketRay;
use crate::points::{PointLight, SampleSurface, ShadingPoints, NO_POINT};
use crate::sample::{pixel_seed, Filter, Pattern};
use crate::scene::{Gain, Hit, Scene};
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

/// Renders the scene at its settings' size and samples.
///
/// Deterministic: a pixel's value depends only on the scene and the pixel's
/// coordinates in the full image, never on the thread count, the tile order
/// or the crop window.
pub fn render(scene: &Scene, options: &RenderOptions) -> Result<Frame, RenderError> {
    render_view(scene, options, false).map(|(frame, _)| frame)
}

/// The window a render covers: the crop, checked, or the whole image.
fn render_window(scene: &Scene, crop: Option<Window>) -> Result<Window, RenderError> {
    let settings = scene.settings();
    let (width, height) = (settings.width, settings.height);
    match crop {
        None => Ok(Window {
            x0: 0,
            y0: 0,
            x1: width,
            y1: height,
        }),
        Some(w) => {
            let what = if w.x0 >= w.x1 || w.y0 >= w.y1 {
                Some("the window is empty")
            } else if w.x1 > width || w.y1 > height {
                Some("the window leaves the image")
            } else {
                None
            };
            match what {
                Some(what) => Err(RenderError::Crop {
                    x0: w.x0,
                    y0: w.y0,
                    x1: w.x1,
                    y1: w.y1,
                    width,
                    height,
                    what: what.into(),
                }),
                None => Ok(w),
            }
        }
    }
}

/// A pool of its own for an explicit thread count; `None` (rayon's global
/// pool, one thread per core, already running) for 0.
pub(crate) fn thread_pool(threads: usize) -> Result<Option<rayon::ThreadPool>, RenderError> {
    match threads {
        0 => Ok(None),
        n if n > MAX_THREADS => Err(RenderError::Threads {
            threads: n,
            message: format!("at most {MAX_THREADS}"),
        }),
        n => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map(Some)
            .map_err(|e| RenderError::Threads {
                threads: n,
                message: e.to_string(),
            }),
    }
}

/// Runs `f` in `pool`, or in rayon's global pool.
pub(crate) fn in_pool<T: Send>(
    pool: Option<&rayon::ThreadPool>,
    f: impl FnOnce() -> T + Send,
) -> T {
    match pool {
        Some(pool) => pool.install(f),
        None => f(),
    }
}

/// One light's per-pixel sums over a window (row-major), each already
/// divided by its pixel's total filter weight: what the light's layer is
/// made of before its [`Gain`]. The renderer keeps them so that a change
/// of gain recombines them ([`compose`]) and a change of one light
/// re-lights only its own.
#[derive(Clone, Debug, Default)]
pub(crate) struct LightSums {
    /// Σ w · transmittance · share (the surface light at unit emission).
    pub color: Vec<Vec3>,
    /// Σ w · transmittance · glow; empty when no material fluoresces.
    pub glow: Vec<Vec3>,
    /// Σ w · the light's fog at unit emission; empty when the light does
    /// not scatter.
    pub fog: Vec<Vec3>,
    /// Σ w · ultraviolet arriving at the surface.
    pub uv: Vec<f32>,
}

impl LightSums {
    fn new(n: usize, glow: bool, fog: bool) -> Self {
        Self {
            color: vec![Vec3::ZERO; n],
            glow: if glow {
                vec![Vec3::ZERO; n]
            } else {
                Vec::new()
            },
            fog: if fog { vec![Vec3::ZERO; n] } else { Vec::new() },
            uv: vec![0.0; n],
        }
    }

    /// The layer at pixel `i` under `gain`, and its fog part.
    #[inline]
    fn layer(&self, i: usize, gain: &Gain) -> (Vec3, Vec3) {
        let mut surface = gain.color * self.color[i];
        if !self.glow.is_empty() {
            surface += gain.ultraviolet * self.glow[i];
        }
        if self.fog.is_empty() {
            (surface, Vec3::ZERO)
        } else {
            let fog = gain.color * self.fog[i];
            (surface + fog, fog)
        }
    }

    /// Copies `tile`'s sums (over `tile_window`) into these (over
    /// `window`).
    fn place(&mut self, window: Window, tile_window: Window, tile: &LightSums) {
        let tw = tile_window.width() as usize;
        for row in 0..tile_window.height() as usize {
            let src = row * tw..(row + 1) * tw;
            let start = (tile_window.y0 - window.y0) as usize * window.width() as usize
                + row * window.width() as usize
                + (tile_window.x0 - window.x0) as usize;
            let dst = start..start + tw;
            self.color[dst.clone()].copy_from_slice(&tile.color[src.clone()]);
            if !self.glow.is_empty() {
                self.glow[dst.clone()].copy_from_slice(&tile.glow[src.clone()]);
            }
            if !self.fog.is_empty() {
                self.fog[dst.clone()].copy_from_slice(&tile.fog[src.clone()]);
            }
            self.uv[dst].copy_from_slice(&tile.uv[src]);
        }
    }
}

/// What the camera alone decides per pixel, over a window (row-major).
#[derive(Clone, Debug, Default)]
pub(crate) struct ViewSums {
    /// The weighted fraction of samples that hit.
    alpha: Vec<f32>,
    /// Σ w · background over the samples that miss, divided by Σ w.
    background: Vec<Vec3>,
    depth: Vec<f32>,
    normal: Vec<Vec3>,
    id: Vec<f32>,
}

impl ViewSums {
    fn with_capacity(n: usize) -> Self {
        Self {
            alpha: Vec::with_capacity(n),
            background: Vec::with_capacity(n),
            depth: Vec::with_capacity(n),
            normal: Vec::with_capacity(n),
            id: Vec::with_capacity(n),
        }
    }
}

/// The frame's layers, beauty, fog and ultraviolet at pixel `i` from the
/// lights' sums and gains: each light's layer is its gain times its sums
/// (color, glow, fog: [`LightSums::layer`]); the beauty is the layers
/// summed in light order plus the background; the `fog` AOV the lights'
/// fog parts summed in order; the ultraviolet Σ gain · uv in order. The one
/// place a pixel is put together, for renders and relighting alike.
#[inline]
fn compose_pixel(
    i: usize,
    sums: &[LightSums],
    gains: &[Gain],
    view: &ViewSums,
) -> ([f32; 4], Vec3, f32) {
    let mut beauty = Vec3::ZERO;
    let mut fog = Vec3::ZERO;
    let mut uv = 0.0;
    for (s, g) in sums.iter().zip(gains) {
        let (layer, f) = s.layer(i, g);
        beauty += layer;
        if !s.fog.is_empty() {
            fog += f;
        }
        uv += g.ultraviolet * s.uv[i];
    }
    beauty += view.background[i];
    ([beauty.x, beauty.y, beauty.z, view.alpha[i]], fog, uv)
}

/// Fills `frame`'s beauty, layers (those in `layers`, by index; all with
/// `None`), fog and ultraviolet from the sums, rows in parallel.
pub(crate) fn compose(
    frame: &mut Frame,
    sums: &[LightSums],
    gains: &[Gain],
    view: &ViewSums,
    layers: Option<&[usize]>,
) {
    let width = frame.window.width() as usize;
    let all: Vec<usize> = (0..sums.len()).collect();
    let layers = layers.unwrap_or(&all);
    // The layers being rewritten, each split into rows.
    let mut rows: Vec<Vec<&mut [Vec3]>> = (0..frame.window.height() as usize)
        .map(|_| Vec::with_capacity(layers.len()))
        .collect();
    let mut chosen: Vec<&mut LightLayer> = frame
        .lights
        .iter_mut()
        .enumerate()
        .filter(|(l, _)| layers.contains(l))
        .map(|(_, layer)| layer)
        .collect();
    for layer in &mut chosen {
        for (row, chunk) in rows.iter_mut().zip(layer.pixels.chunks_mut(width)) {
            row.push(chunk);
        }
    }
    let has_fog = !frame.fog.is_empty();
    let mut fog_rows: Vec<Option<&mut [Vec3]>> = if has_fog {
        frame.fog.chunks_mut(width).map(Some).collect()
    } else {
        (0..frame.window.height()).map(|_| None).collect()
    };
    frame
        .beauty
        .par_chunks_mut(width)
        .zip(frame.ultraviolet.par_chunks_mut(width))
        .zip(rows.par_iter_mut())
        .zip(fog_rows.par_iter_mut())
        .enumerate()
        .for_each(|(y, (((beauty, uv), layer_rows), fog_row))| {
            for x in 0..width {
                let i = y * width + x;
                let (b, f, u) = compose_pixel(i, sums, gains, view);
                beauty[x] = b;
                uv[x] = u;
                if let Some(fog) = fog_row.as_deref_mut() {
                    fog[x] = f;
                }
                for (row, &l) in layer_rows.iter_mut().zip(layers) {
                    row[x] = sums[l].layer(i, &gains[l]).0;
                }
            }
        });
}

/// What a render keeps for relighting ([`crate::Relighter`]): each tile's
/// strips with their shading points, each light's sums and the camera's,
/// over the render window.
pub(crate) struct View {
    pub window: Window,
    pub tiles: Vec<Window>,
    /// Per tile, its strips.
    pub strips: Vec<Vec<Strip>>,
    /// Per light (scene order), its sums over the window.
    pub sums: Vec<LightSums>,
    pub view: ViewSums,
}

/// One strip of a tile as the lights see it: its samples' filter
/// offsets and weights, their shading points, and what the fog needs.
#[derive(Default)]
pub(crate) struct Strip {
    window: Window,
    /// Each sample's offset from its pixel's centre, pixels.
    offsets: Vec<(f32, f32)>,
    /// Each sample's filter weight.
    weights: Vec<f32>,
    /// Each sample's hit distance (NaN on a miss).
    t: Vec<f32>,
    /// With fog: each sample's transmittance to its hit (1 on a miss), and
    /// where its march ends.
    transmittance: Vec<f32>,
    t_end: Vec<f32>,
    /// Each sample's shading point, or [`NO_POINT`] (pixel shading: before
    /// refinement).
    point_of: Vec<u32>,
    points: ShadingPoints,
    /// Pixel shading: each sample's surface (the refinement needs it).
    surfaces: Vec<SampleSurface>,
}

impl Strip {
    /// Whether `f` holds at every surface the strip's lights are
    /// evaluated at (every shading point; with pixel shading, every
    /// sample's surface too, where a split point is lit).
    pub(crate) fn all_points(&self, f: &impl Fn(Vec3) -> bool) -> bool {
        (0..self.points.len()).all(|i| f(self.points.position(i)))
            && self.surfaces.iter().filter(|s| s.is_hit()).all(|s| f(s.p))
    }
}

/// Renders `scene` into a frame, and with `keep` also returns what
/// relighting needs.
pub(crate) fn render_view(
    scene: &Scene,
    options: &RenderOptions,
    keep: bool,
) -> Result<(Frame, Option<View>), RenderError> {
    let settings = scene.settings();
    crate::scene::check_settings(settings, scene.file())?;
    let (width, height) = (settings.width, settings.height);
    let window = render_window(scene, options.crop)?;
    let camera =
        Camera::new(scene.camera(), width, height).map_err(|what| RenderError::Camera {
            file: scene.file().to_string(),
            what,
        })?;
    let tiles = window.tiles();
    let pool = thread_pool(options.threads)?;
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
    let work = || -> Vec<Tile> {
        // Primary visibility is part of the render (and of its time).
        let primary = (settings.visibility == Visibility::Raster
            && scene.geometry().triangle_count() > 0)
            .then(|| Primary::new(scene, &camera, window, filter.radius()));
        visibility_setup = start.elapsed();
        let ctx = Context::new(scene, camera, filter, primary);
        tiles
            .par_iter()
            .enumerate()
            .map_init(
                || ctx.buffers(),
                |buffers, (i, t)| {
                    let tile = ctx.render_tile(i, *t, buffers, keep);
                    bar.inc(1);
                    tile
                },
            )
            .collect()
    };
    let rendered = in_pool(pool.as_ref(), work);
    let time = start.elapsed();
    bar.finish_and_clear();

    // Gather the tiles' sums into the window's, then put the frame
    // together.
    let n = window.pixels();
    let nl = scene.lights().len();
    let glow = scene
        .geometry()
        .materials()
        .iter()
        .any(|m| m.fluorescence != Vec3::ZERO);
    let fog_of = |l: usize| scene.fog().is_some_and(|f| f.scale_of(l).is_some());
    let mut sums: Vec<LightSums> = (0..nl)
        .map(|l| LightSums::new(n, glow, fog_of(l)))
        .collect();
    let mut view = ViewSums {
        alpha: vec![0.0; n],
        background: vec![Vec3::ZERO; n],
        depth: vec![f32::INFINITY; n],
        normal: vec![Vec3::ZERO; n],
        id: vec![-1.0; n],
    };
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
        depth: Vec::new(),
        normal: Vec::new(),
        id: Vec::new(),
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
    let mut strips = Vec::with_capacity(if keep { rendered.len() } else { 0 });
    for tile in rendered {
        for (l, s) in tile.sums.iter().enumerate() {
            sums[l].place(window, tile.window, s);
        }
        let tw = tile.window.width() as usize;
        for row in 0..tile.window.height() as usize {
            let src = row * tw..(row + 1) * tw;
            let start = (tile.window.y0 - window.y0) as usize * window.width() as usize
                + row * window.width() as usize
                + (tile.window.x0 - window.x0) as usize;
            let dst = start..start + tw;
            view.alpha[dst.clone()].copy_from_slice(&tile.view.alpha[src.clone()]);
            view.background[dst.clone()].copy_from_slice(&tile.view.background[src.clone()]);
            view.depth[dst.clone()].copy_from_slice(&tile.view.depth[src.clone()]);
            view.normal[dst.clone()].copy_from_slice(&tile.view.normal[src.clone()]);
            view.id[dst].copy_from_slice(&tile.view.id[src]);
        }
        if keep {
            strips.push(tile.strips);
        }
    }
    in_pool(pool.as_ref(), || {
        compose(&mut frame, &sums, scene.gains(), &view, None);
    });
    frame.depth.clone_from(&view.depth);
    frame.normal.clone_from(&view.normal);
    frame.id.clone_from(&view.id);
    let kept = keep.then_some(View {
        window,
        tiles,
        strips,
        sums,
        view,
    });
    Ok((frame, kept))
}

/// Lights `lights` (indices into the scene's lights) again over the kept
/// view and replaces their sums (with pixel shading too: a merged point
/// splits for a light by what that light does there).
pub(crate) fn relight_view(
    scene: &Scene,
    view: &mut View,
    lights: &[usize],
    pool: Option<&rayon::ThreadPool>,
) -> Result<(), RenderError> {
    let settings = scene.settings();
    let camera = Camera::new(scene.camera(), settings.width, settings.height).map_err(|what| {
        RenderError::Camera {
            file: scene.file().to_string(),
            what,
        }
    })?;
    let filter = Filter::new(settings.filter);
    let ctx = Context::new(scene, camera, filter, None);
    let window = view.window;
    let n = window.pixels();
    let glow = scene
        .geometry()
        .materials()
        .iter()
        .any(|m| m.fluorescence != Vec3::ZERO);
    let tiles = &view.tiles;
    let strips = &view.strips;
    let rendered: Vec<Vec<LightSums>> = in_pool(pool, || {
        tiles
            .par_iter()
            .zip(strips.par_iter())
            .map_init(
                || ctx.buffers(),
                |b, (tile, strips)| ctx.relight_tile(*tile, strips, lights, b),
            )
            .collect()
    });
    for (k, &l) in lights.iter().enumerate() {
        let fog = scene.fog().is_some_and(|f| f.scale_of(l).is_some());
        let mut sums = LightSums::new(n, glow, fog);
        for (tile, tile_sums) in view.tiles.iter().zip(&rendered) {
            sums.place(window, *tile, &tile_sums[k]);
        }
        if l < view.sums.len() {
            view.sums[l] = sums;
        }
    }
    Ok(())
}

/// One tile's output.
struct Tile {
    window: Window,
    /// Camera rays of this tile that went through the BVH.
    bvh_rays: u64,
    /// Shading points of this tile.
    points: u64,
    /// Per light, its sums over the tile.
    sums: Vec<LightSums>,
    view: ViewSums,
    /// The strips, when kept for relighting.
    strips: Vec<Strip>,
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
    /// Whether some material fluoresces (the sums keep the glow apart).
    glow: bool,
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

/// A worker's scratch buffers, reused from strip to strip.
#[derive(Default)]
struct Buffers {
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
    /// One light's light per point, sample shading.
    lit_one: Vec<PointLight>,
    /// Pixel shading: each sample's point after refinement, the samples of
    /// merged points that split, and their light per light.
    point_of: Vec<u32>,
    refined: ShadingPoints,
    lit_refined: Vec<PointLight>,
    /// Pixel shading: whether some light split each sample off its point.
    split: Vec<bool>,
    /// A strip being rendered (when strips are not kept).
    strip: Strip,
}

impl<'a> Context<'a> {
    fn new(scene: &'a Scene, camera: Camera, filter: Filter, primary: Option<Primary>) -> Self {
        let settings = scene.settings();
        Context {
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
            glow: scene
                .geometry()
                .materials()
                .iter()
                .any(|m| m.fluorescence != Vec3::ZERO),
        }
    }

    /// A worker's buffers, reused from tile to tile.
    fn buffers(&self) -> Buffers {
        Buffers::default()
    }

    /// Whether light `l` scatters in the fog.
    fn fogs(&self, l: usize) -> bool {
        self.scene.fog().is_some_and(|f| f.scale_of(l).is_some())
    }

    /// The tile in strips of whole rows holding at most STRIP_SAMPLES
    /// samples (the whole tile up to 64 spp), so that the per-sample
    /// buffers and the shading points stay small at any spp; each strip is
    /// rasterized against the tile's triangles, which gives the same
    /// proposals as the whole tile would.
    fn strips_of(&self, window: Window) -> impl Iterator<Item = Window> {
        let spp = self.spp as usize;
        let rows = (STRIP_SAMPLES / (window.width() as usize * spp)).max(1) as u32;
        (window.y0..window.y1)
            .step_by(rows as usize)
            .map(move |y0| Window {
                y0,
                y1: (y0 + rows).min(window.y1),
                ..window
            })
    }

    // Out of line: profiles collect from it (`--toggle-collect`).
    #[inline(never)]
    fn render_tile(&self, index: usize, window: Window, b: &mut Buffers, keep: bool) -> Tile {
        let n = window.pixels();
        let nl = self.scene.lights().len();
        let mut tile = Tile {
            window,
            bvh_rays: 0,
            points: 0,
            sums: (0..nl)
                .map(|l| LightSums {
                    color: Vec::with_capacity(n),
                    glow: Vec::with_capacity(if self.glow { n } else { 0 }),
                    fog: Vec::with_capacity(if self.fogs(l) { n } else { 0 }),
                    uv: Vec::with_capacity(n),
                })
                .collect(),
            view: ViewSums::with_capacity(n),
            strips: Vec::new(),
        };
        let all: Vec<usize> = (0..nl).collect();
        for strip_window in self.strips_of(window) {
            let mut strip = if keep {
                Strip::default()
            } else {
                std::mem::take(&mut b.strip)
            };
            self.prepare_strip(index, strip_window, &mut strip, b, &mut tile.bvh_rays);
            self.resolve_view(&strip, &b.surfaces, &mut tile.view);
            tile.points += self.light_strip(&strip, &all, b, &mut tile.sums);
            if keep {
                tile.strips.push(strip);
            } else {
                b.strip = strip;
            }
        }
        tile
    }

    /// [`Context::render_tile`]'s lights pass again, over kept strips, for
    /// `lights` only: their sums over the tile, in the order of `lights`.
    // Out of line: profiles collect from it (`--toggle-collect`).
    #[inline(never)]
    fn relight_tile(
        &self,
        window: Window,
        strips: &[Strip],
        lights: &[usize],
        b: &mut Buffers,
    ) -> Vec<LightSums> {
        let n = window.pixels();
        let mut sums: Vec<LightSums> = lights
            .iter()
            .map(|&l| LightSums {
                color: Vec::with_capacity(n),
                glow: Vec::with_capacity(if self.glow { n } else { 0 }),
                fog: Vec::with_capacity(if self.fogs(l) { n } else { 0 }),
                uv: Vec::with_capacity(n),
            })
            .collect();
        for strip in strips {
            self.light_strip(strip, lights, b, &mut sums);
        }
        sums
    }

    /// Passes 1 and 2 for the rows of `strip` (part of tile `index`):
    /// each sample's offset, weight and hit (visibility), its surface, and
    /// the shading points; with fog, each sample's transmittance and the
    /// end of its march.
    fn prepare_strip(
        &self,
        index: usize,
        window: Window,
        strip: &mut Strip,
        b: &mut Buffers,
        bvh_rays: &mut u64,
    ) {
        // Every sample's offset from its pixel's centre, laid out pixel by
        // pixel (row-major) and sample by sample: the same positions feed
        // the raster, the shading and the filter, in either visibility
        // mode.
        strip.window = window;
        let spp = self.spp as usize;
        let r = self.filter.radius();
        strip.offsets.clear();
        for y in window.y0..window.y1 {
            for x in window.x0..window.x1 {
                let pattern = Pattern::new(self.spp, pixel_seed(x, y));
                for s in 0..self.spp {
                    let (u, v) = pattern.sample(s);
                    strip
                        .offsets
                        .push(((2.0 * u - 1.0) * r, (2.0 * v - 1.0) * r));
                }
            }
        }
        strip.weights.clear();
        strip.weights.extend(
            strip
                .offsets
                .iter()
                .map(|&(dx, dy)| self.filter.weight(dx, dy)),
        );

        // 1. Visibility: each sample's hit.
        self.visibility(index, window, &strip.offsets, b, bvh_rays);

        // Each sample's surface: position, face-forwarded normals, object
        // and material; with fog, its transmittance and march end.
        b.surfaces.clear();
        strip.t.clear();
        strip.transmittance.clear();
        strip.t_end.clear();
        let geometry = self.scene.geometry();
        let fog = self.scene.fog();
        let mut k = 0;
        each_position(window, spp, &strip.offsets, |px, py| {
            let ray = self.camera.ray(px, py);
            let surface = match b.hits[k] {
                None => SampleSurface::MISS,
                Some(hit) => surface_at(geometry, &hit, ray.origin, ray.direction),
            };
            strip.t.push(if surface.is_hit() {
                surface.t
            } else {
                f32::NAN
            });
            if let Some(f) = fog {
                if surface.is_hit() {
                    strip
                        .transmittance
                        .push(f.transmittance(ray.origin, ray.direction, surface.t));
                    strip.t_end.push(surface.t);
                } else {
                    strip.transmittance.push(1.0);
                    strip
                        .t_end
                        .push(geometry.exit_distance(ray.origin, ray.direction));
                }
            }
            b.surfaces.push(surface);
            k += 1;
        });

        // 2. Shading points.
        strip.points.build(
            self.shading,
            spp,
            &b.surfaces,
            &strip.weights,
            &strip.offsets,
            &mut strip.point_of,
        );
        strip.surfaces.clear();
        if self.shading == Shading::Pixel {
            strip.surfaces.extend_from_slice(&b.surfaces);
        }
    }

    /// Pass 3 and the lights' part of pass 4 for `lights` over a prepared
    /// strip: each light over the points it lights, then each pixel's
    /// samples through the filter into that light's sums (`sums[k]` for
    /// `lights[k]`, appended row by row). Returns the points lit.
    fn light_strip(
        &self,
        strip: &Strip,
        lights: &[usize],
        b: &mut Buffers,
        sums: &mut [LightSums],
    ) -> u64 {
        let scene = self.scene;
        let geometry = scene.geometry();
        let occ = SceneOccluder::new(scene, scene.shadows());
        let units = scene.unit_lights();
        let np = strip.points.len();
        if self.shading == Shading::Pixel {
            // Pixel shading, light by light: the light over the merged
            // points (and their probes); those whose light from it varies
            // across the pixel split into their samples, lit in turn by it.
            // A light's split depends on that light alone, so one light's
            // edit re-runs only its own points.
            // The samples some light split off, each counted once.
            b.split.clear();
            b.split.resize(strip.point_of.len(), false);
            for (k, &l) in lights.iter().enumerate() {
                let light = &units[l];
                let lit = |object: u32| self.lit_by[object as usize][l];
                b.lit_one.clear();
                b.lit_one.resize(np, PointLight::default());
                strip
                    .points
                    .light_one(light, geometry, &occ, lit, &mut b.lit_one);
                b.point_of.clone_from(&strip.point_of);
                strip.points.refine(
                    1,
                    &b.lit_one,
                    &strip.surfaces,
                    &mut b.point_of,
                    &mut b.refined,
                );
                b.lit_refined.clear();
                b.lit_refined.resize(b.refined.len(), PointLight::default());
                b.refined
                    .light_one(light, geometry, &occ, lit, &mut b.lit_refined);
                for (split, &p) in b.split.iter_mut().zip(&b.point_of) {
                    *split |= p != NO_POINT && p as usize >= np;
                }
                self.resolve_light(
                    strip,
                    &b.point_of,
                    l,
                    &b.lit_one,
                    &b.lit_refined,
                    &mut sums[k],
                );
            }
            (np + b.split.iter().filter(|&&s| s).count()) as u64
        } else {
            for (k, &l) in lights.iter().enumerate() {
                b.lit_one.clear();
                b.lit_one.resize(np, PointLight::default());
                let lit = |object: u32| self.lit_by[object as usize][l];
                strip
                    .points
                    .light_one(&units[l], geometry, &occ, lit, &mut b.lit_one);
                self.resolve_light(strip, &strip.point_of, l, &b.lit_one, &[], &mut sums[k]);
            }
            np as u64
        }
    }

    /// Pass 4 for light `l` over a strip: each pixel's samples take their
    /// point's light (`merged[p]`, or `refined[p - merged.len()]`), dimmed
    /// by the fog's transmittance along their ray, plus the light's fog
    /// along it, through the filter into `sums` (one value per pixel,
    /// appended).
    fn resolve_light(
        &self,
        strip: &Strip,
        point_of: &[u32],
        l: usize,
        merged: &[PointLight],
        refined: &[PointLight],
        sums: &mut LightSums,
    ) {
        let scene = self.scene;
        let np = merged.len();
        let fog = scene.fog().filter(|f| f.scale_of(l).is_some());
        let occ = SceneOccluder::new(scene, scene.shadows());
        let light = &scene.unit_lights()[l];
        let spp = self.spp as usize;
        let mut k = 0;
        for y in strip.window.y0..strip.window.y1 {
            for x in strip.window.x0..strip.window.x1 {
                let (cx, cy) = (x as f32 + 0.5, y as f32 + 0.5);
                let fog_pattern =
                    fog.map(|_| Pattern::new(self.spp, pixel_seed(x, y) ^ 0x5bd1_e995));
                let (mut color, mut glow, mut fog_sum) = (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
                let (mut uv, mut weights) = (0.0f32, 0.0f32);
                for s in 0..spp {
                    let w = strip.weights[k];
                    let point = point_of[k];
                    let mut lit = if point == NO_POINT {
                        PointLight::default()
                    } else if (point as usize) < np {
                        merged[point as usize]
                    } else {
                        refined[point as usize - np]
                    };
                    if let Some(f) = fog {
                        let tr = strip.transmittance[k];
                        if tr < 1.0 {
                            lit.share *= tr;
                            lit.glow *= tr;
                        }
                        // The fog march's offset: a second, decorrelated
                        // stratified coordinate of the same deterministic
                        // pattern (only drawn when there is fog to march).
                        let jitter = fog_pattern.as_ref().map_or(0.0, |p| p.sample(s as u32).0);
                        let (dx, dy) = strip.offsets[k];
                        let ray = self.camera.ray(cx + dx, cy + dy);
                        fog_sum += w * f.inscatter_one(
                            l,
                            light,
                            &occ,
                            (ray.origin, ray.direction),
                            strip.t_end[k],
                            jitter,
                        );
                    }
                    color += w * lit.share;
                    glow += w * lit.glow;
                    uv += w * lit.ultraviolet;
                    weights += w;
                    k += 1;
                }
                let norm = if weights > 0.0 { 1.0 / weights } else { 0.0 };
                sums.color.push(color * norm);
                if self.glow {
                    sums.glow.push(glow * norm);
                }
                if fog.is_some() {
                    sums.fog.push(fog_sum * norm);
                }
                sums.uv.push(uv * norm);
            }
        }
    }

    /// The camera's part of pass 4 over a strip: each pixel's alpha and
    /// background, and the depth, normal and id of the sample nearest its
    /// centre (appended to `view`); `surfaces` are the strip's samples'.
    fn resolve_view(&self, strip: &Strip, surfaces: &[SampleSurface], view: &mut ViewSums) {
        let spp = self.spp as usize;
        let mut k = 0;
        for _ in strip.window.y0..strip.window.y1 {
            for _ in strip.window.x0..strip.window.x1 {
                let (mut alpha, mut weights, mut background) = (0.0f32, 0.0f32, Vec3::ZERO);
                let mut nearest = f32::INFINITY;
                let (mut depth, mut normal, mut id) = (f32::INFINITY, Vec3::ZERO, -1.0f32);
                for _ in 0..spp {
                    let (dx, dy) = strip.offsets[k];
                    let w = strip.weights[k];
                    let d2 = dx * dx + dy * dy;
                    let t = strip.t[k];
                    if t.is_nan() {
                        background += w * self.background;
                        if d2 < nearest {
                            nearest = d2;
                            depth = f32::INFINITY;
                            normal = Vec3::ZERO;
                            id = -1.0;
                        }
                    } else {
                        alpha += w;
                        if d2 < nearest {
                            nearest = d2;
                            depth = t;
                            normal = surfaces[k].n;
                            id = surfaces[k].object as f32;
                        }
                    }
                    weights += w;
                    k += 1;
                }
                let norm = if weights > 0.0 { 1.0 / weights } else { 0.0 };
                view.alpha.push(alpha * norm);
                view.background.push(background * norm);
                view.depth.push(depth);
                view.normal.push(normal);
                view.id.push(id);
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
    fn visibility(
        &self,
        index: usize,
        strip: Window,
        offsets: &[(f32, f32)],
        b: &mut Buffers,
        bvh_rays: &mut u64,
    ) {
        let spp = self.spp as usize;
        let geometry = self.scene.geometry();
        b.hits.clear();
        if let Some(primary) = &self.primary {
            b.xs.clear();
            b.ys.clear();
            each_position(strip, spp, offsets, |px, py| {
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
            each_position(strip, spp, offsets, |px, py| {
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
