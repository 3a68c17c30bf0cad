//! Rasterized primary visibility: which triangle each camera sample sees,
//! found per tile with a z-buffer instead of a ray through the BVH.
//!
//! RenderMan's REYES renderer, which the paper's lights ran in, found
//! camera visibility by projecting geometry into the image; a ray tracer
//! spends most of its time (here about 55 % of a camera sample, see
//! `docs/performance.md`) walking the BVH for rays that all leave one point
//! in neat rows. This module projects every triangle into the image once
//! per render, bins it into the render's 32 × 32 tiles, and for each tile
//! keeps, at each camera sample's exact image position, the nearest
//! triangle that covers it.
//!
//! The raster only **proposes** a triangle; the renderer confirms it with
//! the tracer's own ray/triangle test ([`Geometry::intersect_triangle`](crate::Geometry::intersect_triangle)), so a
//! confirmed sample has the very hit (`t`, triangle, and from them every
//! shading input) the BVH would have returned. Coverage is conservative:
//! each edge is pushed out by [`EDGE_SLACK`] pixels, far more than the f32
//! error of projecting a vertex, so no triangle the tracer would hit is
//! missed and no crack opens between triangles that share an edge. A
//! proposal the exact test rejects (a sample within the slack of an edge)
//! is traced through the BVH instead. What can still differ from a traced
//! image is the choice between two surfaces at (nearly) the same depth —
//! where objects touch or interpenetrate — and the grazing hits on
//! triangles seen exactly edge-on (their plane passes through the eye, so
//! they cover no area); `render/tests/visibility.rs` measures it (60 dB
//! PSNR or better, differences only at silhouettes and contacts, as
//! DECISIONS.md asks).
//!
//! Depth is compared by a key linear in image position, exact for planar
//! triangles: for a perspective camera the reciprocal of the distance along
//! the sample's (unnormalized) view direction, for an orthographic one the
//! negated distance from the image plane. Triangles are clipped to the
//! region camera rays reach (in front of the eye, or beyond the
//! orthographic image plane) and to the image grown by a margin, so
//! projected coordinates stay small enough for f32 edge functions.

use crate::camera::Camera;
use crate::raster::{ceil2_floor2, clip, clip_test, par_bin, transpose, BinSink, Binned};
use crate::scene::Scene;
use crate::window::{Window, TILE};
use glam::{Vec2, Vec3, Vec3A};

/// The scene's choice (`[render] visibility`) between this module's path
/// and tracing every camera ray.
pub use rig::Visibility;

/// How far (pixels) each triangle edge is pushed out before the coverage
/// test: the raster must never miss a sample the tracer's test would hit.
/// Projection error is about 1e-7 of the coordinates (~1e-3 px for a
/// 4k-wide image); samples inside the slack but outside the triangle are
/// rejected by the exact test and traced.
pub const EDGE_SLACK: f32 = 0.01;

/// A triangle (or a piece of one, after clipping) in image space.
#[derive(Clone, Copy)]
struct ScreenTri {
    /// Vertices in continuous pixel coordinates.
    p: [Vec2; 3],
    /// The depth key `k[0]·x + k[1]·y + k[2]` (larger is nearer).
    k: [f32; 3],
    /// The scene triangle (BVH order).
    triangle: u32,
}

/// Every triangle binned to the tiles of one render window.
pub(crate) struct Primary {
    /// Bin `i` holds the triangles of tile `i`, in scene order.
    tris: Binned<ScreenTri>,
    /// The value of an empty key slot (nothing nearer can be farther).
    empty: f32,
    /// The pixel filter's half-width, pixels.
    radius: f32,
}

/// What the raster proposes for one sample.
pub(crate) const NO_TRIANGLE: u32 = u32::MAX;

impl Primary {
    /// Projects and bins every triangle of `scene` for the tiles of
    /// `window` (bin `i` is tile `i` of [`Window::tiles`], as the renderer
    /// lays them out); `radius` is the pixel filter's half-width (samples of pixel
    /// `x` lie in `[x + 0.5 − radius, x + 0.5 + radius)`).
    pub(crate) fn new(scene: &Scene, camera: &Camera, window: Window, radius: f32) -> Self {
        let ortho = camera.is_orthographic();
        let (hw, hh) = camera.half_extent();
        let (w, h) = camera.size();
        // Clip to the image grown by the filter radius plus a margin.
        let margin = radius + 4.0;
        let (gx, gy) = (hw * (1.0 + 2.0 * margin / w), hh * (1.0 + 2.0 * margin / h));
        let planes: [(Vec3, f32); 5] = if ortho {
            [
                (Vec3::new(0.0, 0.0, -1.0), 0.0),
                (Vec3::new(1.0, 0.0, 0.0), -gx),
                (Vec3::new(-1.0, 0.0, 0.0), -gx),
                (Vec3::new(0.0, 1.0, 0.0), -gy),
                (Vec3::new(0.0, -1.0, 0.0), -gy),
            ]
        } else {
            [
                (Vec3::new(0.0, 0.0, -1.0), 1e-7),
                (Vec3::new(1.0, 0.0, -gx), 0.0),
                (Vec3::new(-1.0, 0.0, -gx), 0.0),
                (Vec3::new(0.0, 1.0, -gy), 0.0),
                (Vec3::new(0.0, -1.0, -gy), 0.0),
            ]
        };
        // Image position from view space, and the view-plane coordinates
        // of an image position: sx = ax·px + bx, sy = ay·py + by.
        let (ax, bx, ay, by) = (2.0 * hw / w, -hw, -2.0 * hh / h, hh);
        let (inv_ax, inv_ay) = (1.0 / ax, 1.0 / ay);
        let tiles_x = window.width().div_ceil(TILE) as usize;
        let tiles_y = window.height().div_ceil(TILE) as usize;
        // Each piece, its vertices in lanes (x, y, z of the three, the same
        // arithmetic as one at a time), into every tile its samples'
        // footprint can reach.
        let keep =
            |[xs, ys, zs]: [Vec3A; 3], k: [f32; 3], i: usize, out: &mut BinSink<'_, ScreenTri>| {
                let (sx, sy) = if ortho { (xs, ys) } else { (xs / zs, ys / zs) };
                let (px, py) = ((sx - bx) * inv_ax, (sy - by) * inv_ay);
                if !(px.is_finite() && py.is_finite()) {
                    return;
                }
                let lo = Vec2::new(px.min_element(), py.min_element());
                let hi = Vec2::new(px.max_element(), py.max_element());
                if let Some([x0, y0, x1, y1]) = pixels_between(lo, hi, window, radius) {
                    let tiles = [
                        ((x0 - window.x0) / TILE) as u16,
                        ((y0 - window.y0) / TILE) as u16,
                        ((x1 - window.x0) / TILE) as u16,
                        ((y1 - window.y0) / TILE) as u16,
                    ];
                    let p = [
                        Vec2::new(px.x, py.x),
                        Vec2::new(px.y, py.y),
                        Vec2::new(px.z, py.z),
                    ];
                    let triangle = i as u32;
                    out.push(ScreenTri { p, k, triangle }, tiles);
                }
            };
        let tris: Binned<ScreenTri> = par_bin(
            scene.geometry().triangle_count(),
            tiles_x,
            tiles_y,
            |i, out| {
                let (v, _) = scene.geometry().triangle(i);
                let q = [
                    camera.view_of(v[0]),
                    camera.view_of(v[1]),
                    camera.view_of(v[2]),
                ];
                let lanes = transpose(&q, 0, 1, 2);
                let (outside, inside) = clip_test(lanes, &planes);
                if outside {
                    // Wholly beyond one clip plane.
                    return;
                }
                let n = (q[1] - q[0]).cross(q[2] - q[0]);
                // The depth key's plane: perspective 1/s with
                // s = c / (n · (sx, sy, 1)); orthographic −s with
                // s = (c − n.x sx − n.y sy) / n.z.
                let c = n.dot(q[0]);
                let (num, den) = if ortho {
                    ([n.x, n.y, -c], n.z)
                } else {
                    ([n.x, n.y, n.z], c)
                };
                let inv = 1.0 / den;
                let k = [
                    num[0] * ax * inv,
                    num[1] * ay * inv,
                    (num[0] * bx + num[1] * by + num[2]) * inv,
                ];
                // Edge-on (the plane holds the eye, or is parallel to
                // orthographic rays): it covers no area.
                if !(k[0].is_finite() && k[1].is_finite() && k[2].is_finite() && den != 0.0) {
                    return;
                }
                if inside {
                    keep(lanes, k, i, out);
                } else {
                    let poly = clip(&q, &planes);
                    for j in 1..poly.len().saturating_sub(1) {
                        keep(transpose(&poly, 0, j, j + 1), k, i, out);
                    }
                }
            },
        );
        Self {
            tris,
            empty: if ortho { f32::NEG_INFINITY } else { 0.0 },
            radius,
        }
    }

    /// For tile `index` (covering `win`, with `spp` samples per pixel at
    /// image positions `xs[k], ys[k]`, `k = (row · width + column) · spp +
    /// s` within the tile), writes into `ids[k]` the nearest triangle that
    /// (conservatively) covers each sample, or [`NO_TRIANGLE`].
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn rasterize(
        &self,
        index: usize,
        win: Window,
        spp: u32,
        xs: &[f32],
        ys: &[f32],
        ids: &mut [u32],
        keys: &mut Vec<f32>,
    ) {
        let n = xs.len();
        ids[..n].fill(NO_TRIANGLE);
        keys.clear();
        keys.resize(n, self.empty);
        let tw = win.width() as usize;
        let spp = spp as usize;
        for t in self.tris.bin(index) {
            let Some(edges) = edges(t) else { continue };
            let Some([x0, y0, x1, y1]) = pixel_range(&t.p, win, self.radius) else {
                continue;
            };
            for y in y0..=y1 {
                let row = (y - win.y0) as usize * tw;
                let first = (row + (x0 - win.x0) as usize) * spp;
                let last = (row + (x1 - win.x0) as usize + 1) * spp;
                // Branch-free, so the compiler vectorizes the row.
                let samples = xs[first..last]
                    .iter()
                    .zip(&ys[first..last])
                    .zip(keys[first..last].iter_mut().zip(&mut ids[first..last]));
                for ((&qx, &qy), (slot, id)) in samples {
                    let e0 = edges[0][0] * qx + edges[0][1] * qy + edges[0][2];
                    let e1 = edges[1][0] * qx + edges[1][1] * qy + edges[1][2];
                    let e2 = edges[2][0] * qx + edges[2][1] * qy + edges[2][2];
                    let key = t.k[0] * qx + t.k[1] * qy + t.k[2];
                    let take = (e0.min(e1).min(e2) >= -EDGE_SLACK) & (key > *slot);
                    *slot = if take { key } else { *slot };
                    *id = if take { t.triangle } else { *id };
                }
            }
        }
    }
}

/// The three edge functions of a projected triangle, each normalized to
/// pixels and signed positive inside: `e[0]·x + e[1]·y + e[2]` is the
/// distance of `(x, y)` inside that edge. `None` for a triangle of no area.
#[inline]
fn edges(t: &ScreenTri) -> Option<[[f32; 3]; 3]> {
    let [a, b, c] = t.p;
    let area = (b - a).perp_dot(c - a);
    if area == 0.0 || !area.is_finite() {
        return None;
    }
    let sign = area.signum();
    let mut out = [[0.0f32; 3]; 3];
    for (e, (p, q)) in out.iter_mut().zip([(a, b), (b, c), (c, a)]) {
        let d = q - p;
        let len = d.length();
        if len == 0.0 {
            return None;
        }
        let s = sign / len;
        // (q − p) ⊥· (x − p) = d.x (y − p.y) − d.y (x − p.x).
        *e = [-d.y * s, d.x * s, (d.y * p.x - d.x * p.y) * s];
    }
    Some(out)
}

/// The pixels of `win` (inclusive `[x0, y0, x1, y1]`) whose samples can
/// fall within [`EDGE_SLACK`] of the triangle with image-space vertices `p`.
#[inline]
fn pixel_range(p: &[Vec2; 3], win: Window, radius: f32) -> Option<[u32; 4]> {
    pixels_between(
        p[0].min(p[1]).min(p[2]),
        p[0].max(p[1]).max(p[2]),
        win,
        radius,
    )
}

/// [`pixel_range`] of a triangle whose vertices span `lo ..= hi` (image
/// pixels, finite).
#[inline]
fn pixels_between(lo: Vec2, hi: Vec2, win: Window, radius: f32) -> Option<[u32; 4]> {
    let lo = lo - Vec2::splat(EDGE_SLACK + radius + 0.5);
    let hi = hi + Vec2::splat(EDGE_SLACK + radius - 0.5);
    let [x0, y0, x1, y1] = ceil2_floor2([lo.x, lo.y, hi.x, hi.y]);
    let (x0, y0) = (x0.max(win.x0 as f32), y0.max(win.y0 as f32));
    let (x1, y1) = (x1.min((win.x1 - 1) as f32), y1.min((win.y1 - 1) as f32));
    if !(x0 <= x1 && y0 <= y1) {
        return None;
    }
    Some([x0 as u32, y0 as u32, x1 as u32, y1 as u32])
}
