//! Shadows (section 2.3): the shadow pass that renders each referenced
//! depth map once per frame from its own camera, with only the objects
//! that cast into it, and the ray-traced alternative through the same
//! controls.
//!
//! "With shadowmaps, the shadow trickery of Sec. 2.3 is straightforward:
//! objects can be selectively included in shadowmaps; shadow directions can
//! be cheated by adjusting the shadow camera before computing the map; and
//! shadows can be shared by referencing the same shadowmap file in several
//! lights." A `[[shadow]]` table is one volume of darkness: its camera (by
//! default the frame of the first light that references it), the objects
//! it includes, and how it is computed.

use crate::error::RenderError;
use crate::geometry::Geometry;
use glam::Vec3;
use lightrig::{LightDesc, Occluder, ShadowDesc, ShadowMethod, ShadowTarget};
use rayon::prelude::*;
use rig::select::any_matches;
use rig::Document;
use shadowmap::DepthMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Which objects (by index in document order) cast into a shadow:
/// `casts_shadows` and the shadow's include/exclude globs over object names.
#[must_use]
pub fn casters(geometry: &Geometry, shadow: &ShadowDesc) -> Vec<bool> {
    geometry
        .objects()
        .iter()
        .map(|o| {
            o.casts_shadows
                && any_matches(&shadow.include, &o.name)
                && !any_matches(&shadow.exclude, &o.name)
        })
        .collect()
}

/// The shadows of a scene, ready for the lights: one depth map per
/// referenced map shadow (by index into `Document::shadows`), and the
/// caster masks that ray-traced shadows use.
#[derive(Default)]
pub struct Shadows {
    /// Depth maps by shadow index (`None` for ray-traced or unreferenced
    /// shadows).
    pub maps: Vec<Option<Arc<DepthMap>>>,
    /// Per shadow, per object: whether it casts into the shadow.
    pub casters: Vec<Vec<bool>>,
    /// Per shadow: its method.
    pub methods: Vec<ShadowMethod>,
    /// Per shadow: the origin of a ray-traced shadow without a camera, the
    /// apex (or the ray direction, for parallel rays) of its [`owner`], so
    /// that every light naming it looks toward the same point (`None` for
    /// map shadows, shadows with a camera, which lightrig places from the
    /// camera, and unreferenced shadows). Handed to the lights as
    /// [`lightrig::Resources::shadow_origins`].
    pub origins: Vec<Option<ShadowTarget>>,
    /// Wall time of the shadow pass (map rendering and loading).
    pub pass_time: Duration,
    /// Per shadow: how its map was made (`None` for ray-traced or
    /// unreferenced shadows), so that a later pass can keep a map whose
    /// plan and casters did not change ([`shadow_pass_reusing`]).
    pub(crate) plans: Vec<Option<MapPlan>>,
}

/// How one map was made: rendered from `frame` at `resolution`, or read
/// from `file`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum MapPlan {
    Render {
        frame: projector::Frame,
        resolution: u32,
        save: Option<std::path::PathBuf>,
    },
    File {
        path: std::path::PathBuf,
        resolution: u32,
    },
}

/// The shadow pass: for every `[[shadow]]` that some enabled light of
/// `lights` references (the document's lights and those its mesh files
/// bring), render its map from its camera (by default the window frame of
/// its [`owner`]) with only its casters, by rasterization
/// ([`render_map`]); or read it from its `file`. Writes it to `save` when
/// asked. A ray-traced shadow without a camera gets its owner's apex (or
/// ray direction) as its origin ([`Shadows::origins`]), so that it is one
/// volume of darkness for every light that names it, as a shared map is.
///
/// # Errors
/// [`RenderError::Shadow`] naming the file and shadow when a camera is
/// degenerate, a shapeless light's map has no camera, or a map file is
/// missing, corrupt or of the wrong size.
pub fn shadow_pass(
    geometry: &Geometry,
    doc: &Document,
    lights: &[LightDesc],
    file: &str,
) -> Result<Shadows, RenderError> {
    shadow_pass_reusing(geometry, doc, lights, file, None).map(|(shadows, _)| shadows)
}

/// [`shadow_pass`], keeping each map of `previous` (a pass over the same
/// geometry) whose camera, resolution, file and casters are unchanged; the
/// second value says, per shadow, whether its map was rendered or read
/// anew (or is new).
///
/// # Errors
/// As [`shadow_pass`].
pub(crate) fn shadow_pass_reusing(
    geometry: &Geometry,
    doc: &Document,
    lights: &[LightDesc],
    file: &str,
    previous: Option<&Shadows>,
) -> Result<(Shadows, Vec<bool>), RenderError> {
    let start = Instant::now();
    let mut fresh = vec![false; doc.shadows.len()];
    let err = |shadow: &str, what: String| RenderError::Shadow {
        file: file.to_string(),
        shadow: shadow.to_string(),
        what,
    };
    let mut out = Shadows {
        maps: vec![None; doc.shadows.len()],
        casters: doc.shadows.iter().map(|s| casters(geometry, s)).collect(),
        methods: doc.shadows.iter().map(|s| s.method.clone()).collect(),
        origins: vec![None; doc.shadows.len()],
        pass_time: Duration::ZERO,
        plans: vec![None; doc.shadows.len()],
    };
    // The previous map of shadow `index`, if it was made by `plan` with
    // the same casters.
    let kept = |index: usize, plan: &MapPlan, casters: &[bool]| {
        let prev = previous?;
        (prev.plans.get(index)?.as_ref() == Some(plan)
            && prev.casters.get(index).map(Vec::as_slice) == Some(casters))
        .then(|| prev.maps.get(index).cloned().flatten())
        .flatten()
    };
    for (index, shadow) in doc.shadows.iter().enumerate() {
        let Some(first) = owner(shadow, lights) else {
            continue;
        };
        let ShadowMethod::Map {
            resolution,
            file: map_file,
            save,
            ..
        } = &shadow.method
        else {
            // Ray traced: one origin for every light that names it. A
            // placement lightrig rejects is left to the light's own error.
            if shadow.camera.is_none() {
                out.origins[index] =
                    lightrig::window_frame(first)
                        .ok()
                        .and_then(|window| match parallel_direction(first, &window) {
                            Some(dir) => Some(ShadowTarget::Direction(dir)),
                            None if first.params.rays == lightrig::Rays::Radial => {
                                Some(ShadowTarget::Point(window.origin()))
                            }
                            None => None,
                        });
            }
            continue;
        };
        let plan = match map_file {
            Some(path) => MapPlan::File {
                path: path.clone(),
                resolution: *resolution,
            },
            None => {
                if first.params.shape.is_none() && shadow.camera.is_none() {
                    return Err(err(
                        &shadow.name,
                        format!(
                            "light `{}` has no shape, so a single map cannot see all of its \
                             space: give the shadow a camera (`from`, `to`, `width`, \
                             `height`) or use method = \"raytraced\"",
                            first.name
                        ),
                    ));
                }
                let window =
                    lightrig::window_frame(first).map_err(|e| err(&shadow.name, e.to_string()))?;
                let frame = match (&shadow.camera, parallel_direction(first, &window)) {
                    // A light with parallel rays casts parallel shadows: its
                    // default camera is a parallel projection along the
                    // rays, covering the scene's bounds.
                    (None, Some(dir)) => parallel_camera(&window, dir, geometry.bounds())
                        .map_err(|e| err(&shadow.name, e))?,
                    _ => lightrig::shadow_camera(shadow, &window)
                        .map_err(|e| err(&shadow.name, e))?,
                };
                MapPlan::Render {
                    frame,
                    resolution: *resolution,
                    save: save.clone(),
                }
            }
        };
        if let Some(map) = kept(index, &plan, &out.casters[index]) {
            out.maps[index] = Some(map);
            out.plans[index] = Some(plan);
            continue;
        }
        fresh[index] = true;
        let map = match &plan {
            // The file must be the size the table says (`resolution`), so
            // a stale or wrong map is an error, not a silent mismatch.
            MapPlan::File { path, .. } => DepthMap::read_exr_sized(path, *resolution, *resolution)
                .map_err(|e| {
                    err(
                        &shadow.name,
                        format!("`file` (with `resolution` = {resolution}): {e}"),
                    )
                })?,
            MapPlan::Render { frame, .. } => {
                let map = render_map(geometry, *frame, *resolution, &out.casters[index])
                    .map_err(|e| err(&shadow.name, e.to_string()))?;
                if let Some(path) = save {
                    map.write_exr(path)
                        .map_err(|e| err(&shadow.name, format!("`save`: {e}")))?;
                }
                map
            }
        };
        out.plans[index] = Some(plan);
        out.maps[index] = Some(Arc::new(map));
    }
    out.pass_time = start.elapsed();
    Ok((out, fresh))
}

/// The light that places a `[[shadow]]` without a camera of its own: the
/// first enabled light of `lights` that names it and has a shape (a
/// shapeless light has no window a map could cover), else the first that
/// names it; `None` when no light names it. Its window frame is the map's
/// camera, its apex (or ray direction) a ray-traced shadow's origin: fills
/// that share a key's shadow do not take it over by coming first in the
/// file.
#[must_use]
pub fn owner<'a>(shadow: &ShadowDesc, lights: &'a [LightDesc]) -> Option<&'a LightDesc> {
    let naming = || {
        lights
            .iter()
            .filter(|l| l.enabled && l.shadows.iter().any(|s| s == &shadow.name))
    };
    naming()
        .find(|l| l.params.shape.is_some())
        .or_else(|| naming().next())
}

/// The world direction a light's parallel rays travel, `None` for radial
/// rays.
fn parallel_direction(light: &lightrig::LightDesc, window: &projector::Frame) -> Option<Vec3> {
    match light.params.rays {
        lightrig::Rays::Radial => None,
        lightrig::Rays::Parallel => Some(window.axis()),
        lightrig::Rays::ParallelTo(d) => d.try_normalize(),
    }
}

/// A parallel shadow camera along `dir` through the light's apex, its
/// window covering every corner of the scene's bounding box `(min, max)`
/// (grown by 1 %).
fn parallel_camera(
    window: &projector::Frame,
    dir: Vec3,
    (lo, hi): (Vec3, Vec3),
) -> Result<projector::Frame, String> {
    let origin = window.origin();
    let up = if dir.cross(Vec3::Y).length_squared() > 1e-6 {
        Vec3::Y
    } else {
        Vec3::Z
    };
    let frame = projector::Frame::look_at(origin, origin + dir, up).map_err(|e| e.to_string())?;
    let mut half = glam::Vec2::splat(1e-3);
    if lo.cmple(hi).all() {
        for i in 0..8 {
            let corner = Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            );
            let l = frame.to_local(corner);
            half = half.max(glam::Vec2::new(l.x.abs(), l.y.abs()));
        }
    }
    frame
        .with_window(projector::Projection::Parallel, half * 1.01)
        .map_err(|e| e.to_string())
}

/// Renders a `size` × `size` depth map from `frame` with only the objects
/// marked in `casters`, by rasterizing their triangles (a z-buffer at the
/// texel centres, bands of rows in parallel): the same surfaces as
/// [`trace_map`] finds, except for texels whose centre lies exactly on a
/// silhouette edge, many times faster. Parallel frames see occluders
/// behind their origin too (as far as 1e4 units back).
///
/// # Errors
/// The shadowmap crate's error for an absurd size.
pub fn render_map(
    geometry: &Geometry,
    frame: projector::Frame,
    size: u32,
    casters: &[bool],
) -> Result<DepthMap, shadowmap::Error> {
    if size == 0 || size > shadowmap::MAX_SIZE {
        return DepthMap::new(frame, size, size, Vec::new());
    }
    let depths = crate::raster::depth_map(geometry, &frame, size, casters);
    DepthMap::new(frame, size, size, depths)
}

/// [`render_map`] by tracing one ray per texel centre through the BVH
/// (rows in parallel): the reference the rasterized map is tested against.
///
/// # Errors
/// The shadowmap crate's error for an absurd size.
pub fn trace_map(
    geometry: &Geometry,
    frame: projector::Frame,
    size: u32,
    casters: &[bool],
) -> Result<DepthMap, shadowmap::Error> {
    if size == 0 || size > shadowmap::MAX_SIZE {
        // Let the crate report the size in its own words.
        return DepthMap::new(frame, size, size, Vec::new());
    }
    let parallel = frame.projection() == projector::Projection::Parallel;
    let rows: Vec<Vec<f32>> = (0..size)
        .into_par_iter()
        .map(|y| {
            (0..size)
                .map(|x| {
                    let (origin, dir) = if parallel {
                        DepthMap::pixel_ray_from_depth(
                            &frame,
                            size,
                            size,
                            x,
                            y,
                            crate::raster::PARALLEL_NEAR,
                        )
                    } else {
                        DepthMap::pixel_ray(&frame, size, size, x, y)
                    };
                    let len = dir.length();
                    if !(len > 0.0 && len.is_finite()) {
                        return f32::INFINITY;
                    }
                    let unit = dir / len;
                    match geometry.intersect_masked(origin, unit, 0.0, f32::INFINITY, casters) {
                        Some(hit) => shadowmap::depth_from_hit(&frame, origin + unit * hit.t),
                        None => f32::INFINITY,
                    }
                })
                .collect()
        })
        .collect();
    DepthMap::new(frame, size, size, rows.concat())
}

/// Ray-traced shadows through the geometry's BVH: the [`Occluder`] the
/// renderer hands to the lights.
///
/// A query from a point `p` toward a shadow's origin (the target the light
/// compiled: the shadow camera's origin, or its owner's apex; for parallel
/// rays, back along the ray direction) is one occlusion ray against the
/// shadow's casters, or `samples` rays toward points of a disk of
/// `soft_radius` around the origin. The ray starts `bias` away from `p`:
/// along the surface's geometric normal, on the side that faces the
/// origin, when the occluder knows the surface ([`SceneOccluder::with_normal`]),
/// as the `.rig` format documents; along the ray itself for a point with no
/// surface (fog samples, probe points).
#[derive(Clone, Copy)]
pub struct SceneOccluder<'a> {
    geometry: &'a Geometry,
    shadows: &'a Shadows,
    /// Decorrelates the soft-shadow pattern between shading points
    /// (deterministic: derived from the point itself).
    salt: u32,
    /// The unit geometric normal of the surface the queried points lie
    /// on (either side), `None` for points with no surface.
    normal: Option<Vec3>,
}

impl<'a> SceneOccluder<'a> {
    /// An occluder over `geometry` (a [`Geometry`], or a
    /// [`Scene`](crate::Scene), which is one) for `shadows`, for points
    /// with no surface (until [`SceneOccluder::with_normal`]).
    #[must_use]
    pub fn new<G: AsRef<Geometry> + ?Sized>(geometry: &'a G, shadows: &'a Shadows) -> Self {
        Self {
            geometry: geometry.as_ref(),
            shadows,
            salt: 0,
            normal: None,
        }
    }

    /// The same occluder with another soft-shadow pattern seed.
    #[must_use]
    pub fn with_salt(mut self, salt: u32) -> Self {
        self.salt = salt;
        self
    }

    /// The same occluder for points on a surface with geometric normal
    /// `normal` (world space, either side, need not be unit; a zero or
    /// non-finite one means no surface): shadow rays then start `bias`
    /// along it, on the side facing the shadow's origin.
    #[must_use]
    pub fn with_normal(mut self, normal: Vec3) -> Self {
        self.normal = normal.try_normalize();
        self
    }

    /// Whether the casters block the way from `p` to `to`. `lift` is the
    /// start's offset from `p` (`bias` along the normal, on the origin's
    /// side); `None` starts `bias` along the ray, as for a point with no
    /// surface.
    fn blocked(
        &self,
        p: Vec3,
        to: ShadowTarget,
        casters: &[bool],
        bias: f32,
        lift: Option<Vec3>,
    ) -> bool {
        let Some(lift) = lift else {
            let (dir, dist) = match to {
                ShadowTarget::Point(o) => {
                    let d = o - p;
                    let len = d.length();
                    if len.is_nan() || len <= bias {
                        return false;
                    }
                    (d / len, len - bias)
                }
                ShadowTarget::Direction(d) => (-d, f32::INFINITY),
            };
            return self
                .geometry
                .occluded_masked(p + dir * bias, dir, dist, casters);
        };
        let start = p + lift;
        let (dir, dist) = match to {
            ShadowTarget::Point(o) => {
                let d = o - start;
                let len = d.length();
                if len.is_nan() || len <= 0.0 {
                    return false;
                }
                (d / len, len)
            }
            ShadowTarget::Direction(d) => (-d, f32::INFINITY),
        };
        self.geometry.occluded_masked(start, dir, dist, casters)
    }
}

impl Occluder for SceneOccluder<'_> {
    fn visibility(&self, shadow: usize, p: Vec3, target: ShadowTarget) -> f32 {
        let Some(ShadowMethod::Raytraced {
            soft_radius,
            samples,
            bias,
        }) = self.shadows.methods.get(shadow)
        else {
            return 1.0;
        };
        let casters = &self.shadows.casters[shadow];
        // The unit direction toward the origin (its centre, for soft
        // shadows): the side of the surface the rays start on.
        let axis = match target {
            ShadowTarget::Point(o) => (o - p).normalize_or_zero(),
            ShadowTarget::Direction(d) => -d,
        };
        let lift = self.normal.map(|n| {
            if n.dot(axis) < 0.0 {
                -n * *bias
            } else {
                n * *bias
            }
        });
        if *soft_radius <= 0.0 || *samples <= 1 {
            return if self.blocked(p, target, casters, *bias, lift) {
                0.0
            } else {
                1.0
            };
        }
        // An area around the shadow origin: a disk of `soft_radius`
        // perpendicular to the direction toward it (for a direction, the
        // ray directions are spread by the angle it subtends at unit
        // distance). A fixed, point-seeded pattern keeps renders
        // deterministic.
        if axis == Vec3::ZERO {
            return 1.0;
        }
        let (u, v) = axis.any_orthonormal_pair();
        let seed = hash3(p) ^ self.salt;
        let n = *samples;
        let mut lit = 0u32;
        for i in 0..n {
            let (a, b) = crate::sample::cmj(i, n, seed);
            let r = soft_radius * a.sqrt();
            let phi = std::f32::consts::TAU * b;
            let offset = (u * phi.cos() + v * phi.sin()) * r;
            let t = match target {
                ShadowTarget::Point(o) => ShadowTarget::Point(o + offset),
                ShadowTarget::Direction(d) => {
                    ShadowTarget::Direction((d - offset).normalize_or_zero())
                }
            };
            if !self.blocked(p, t, casters, *bias, lift) {
                lit += 1;
            }
        }
        lit as f32 / n as f32
    }
}

/// A hash of a point's bits, for per-point sample patterns.
fn hash3(p: Vec3) -> u32 {
    let mut h = 0x811c_9dc5u32;
    for c in [p.x, p.y, p.z] {
        h = (h ^ c.to_bits()).wrapping_mul(0x0100_0193);
        h ^= h >> 15;
    }
    h
}
