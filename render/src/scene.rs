//! A renderable scene: every object's triangles in world space under one
//! BVH, with per-triangle object and material, compiled lights and the light
//! selection of each object.

use crate::error::{file_label, RenderError, MAX_PIXELS, MAX_SIDE, MAX_SPP};
use crate::fogpass::SceneFog;
use crate::mesh;
use crate::primitive::tessellate;
use crate::shade::Material;
use crate::shadow::{shadow_pass, Shadows};
use glam::{Mat3, Mat4, Vec3, Vec3A};
use lightrig::{ImageCache, Light, LightDesc, Placement};
use obvhs::bvh2::builder::build_bvh2_from_tris;
use obvhs::bvh2::Bvh2;
use obvhs::ray::{Ray, RayHit};
use obvhs::rt_triangle::RtTriangle;
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use rig::{CameraDesc, Document, Geometry, PixelFilter, Primitive, RenderSettings};
use std::time::{Duration, Instant};

/// The BVH preset: obvhs's BVH2 with `BvhBuildParams::fast_build()`.
///
/// Chosen by measurement: `cargo run --release -p render --example
/// bvh_presets` builds BVH2 and CWBVH at every preset and traces 640 x 480
/// closest-hit camera rays on one thread (fastest of 7 interleaved rounds;
/// 2-core Xeon, December 2026, the quietest of several runs):
///
/// | preset | Fig. 2 primitives (9.5k tris): build, BVH2 / CWBVH rays/s | peers' `scene.obj` (20k): build, BVH2 / CWBVH rays/s |
/// |---|---|---|
/// | fastest   | 1.1 ms, 10.1 / 11.0 M | 2.5 ms, 5.5 / 5.0 M |
/// | very_fast | 1.0 ms, 13.3 / 12.7 M | 2.2 ms, 6.2 / 5.4 M |
/// | **fast**  | 1.6 ms, 13.5 / 12.7 M | 3.1 ms, 6.4 / 5.5 M |
/// | medium    | 2.4 ms, 13.7 / 12.7 M | 5.3 ms, 6.3 / 5.6 M |
/// | slow      | 6.6 ms, 13.6 / 12.7 M | 13.0 ms, 6.4 / 5.5 M |
/// | very_slow | 17.3 ms, 13.7 / 13.0 M | 30.8 ms, 6.9 / 5.6 M |
///
/// BVH2 traced faster than CWBVH from `fast` up (as `../shared/NOTES.md`
/// found too). From `very_fast` to `slow` the trace speed is flat within
/// 2 %, so a cheap build on that plateau wins: `fast` rather than
/// `very_fast` because its wider PLOC search was ahead (by 2-3 %) on the
/// finer peers' mesh, for under a millisecond more build time.
/// `very_slow` traced 8 % faster on the peers' mesh but builds 10 times
/// longer, which a 1.5M-triangle scene would feel for seconds. Timings on
/// this shared machine vary by tens of percent between runs; the ordering
/// above held in the quiet runs.
pub const BVH_PRESET: BvhBuildParams = BvhBuildParams::fast_build();

/// One `[[object]]` as the renderer sees it.
#[derive(Clone, Debug)]
pub struct SceneObject {
    /// The object's name.
    pub name: String,
    /// Indices into [`Scene::lights`] of the lights that light it, in
    /// light order.
    pub lights: Vec<u32>,
}

/// A triangle hit by a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the (unit) ray direction.
    pub t: f32,
    /// Index of the triangle, in the scene's (BVH) order.
    pub triangle: u32,
}

/// Counts and timings of scene construction.
#[derive(Clone, Copy, Debug, Default)]
pub struct SceneStats {
    /// Triangles in the BVH (degenerate ones dropped).
    pub triangles: usize,
    /// Wall time of the BVH build (including the reordering of triangles).
    pub bvh_build: Duration,
    /// Wall time of tessellation and mesh loading.
    pub geometry: Duration,
    /// Wall time of the shadow pass (rendering or loading depth maps).
    pub shadow_pass: Duration,
}

/// A document turned into something to trace. See [`Scene::from_document`].
pub struct Scene {
    bvh: Option<Bvh2>,
    /// Triangles in BVH leaf order: `bvh` leaf index `i` is `triangles[i]`.
    triangles: Vec<RtTriangle>,
    /// Per triangle (BVH order): index into `objects`.
    tri_object: Vec<u32>,
    /// Per triangle (BVH order): index into `materials`.
    tri_material: Vec<u32>,
    /// Per triangle (BVH order): index into `vertex_normals`, or `u32::MAX`
    /// for flat shading.
    tri_normals: Vec<u32>,
    /// World-space vertex normals of the triangles that have them.
    vertex_normals: Vec<[Vec3; 3]>,
    objects: Vec<SceneObject>,
    materials: Vec<Material>,
    lights: Vec<Light>,
    shadows: Shadows,
    fog: Option<SceneFog>,
    /// World-space bounding box of every triangle (min, max).
    bounds: (Vec3, Vec3),
    camera: CameraDesc,
    settings: RenderSettings,
    file: String,
    stats: SceneStats,
}

/// Geometry of one object before the BVH: world-space triangles.
#[derive(Default)]
struct Soup {
    triangles: Vec<Triangle>,
    object: Vec<u32>,
    material: Vec<u32>,
    normals: Vec<u32>,
    vertex_normals: Vec<[Vec3; 3]>,
}

impl Scene {
    /// Builds the scene: checks the render settings (image size within
    /// [`MAX_SIDE`] and [`MAX_PIXELS`], spp within 1..=[`MAX_SPP`]),
    /// compiles every enabled light (plus the lights mesh files define,
    /// placed by their object's transform), tessellates primitives, loads
    /// meshes, transforms everything to world space, drops degenerate
    /// triangles, records for each object the lights that light it
    /// ([`rig::select::is_lit`]) and builds one BVH ([`BVH_PRESET`]).
    ///
    /// Objects without a material get the default material; mesh parts with
    /// a file color get the default material in that color.
    pub fn from_document(doc: &Document) -> Result<Self, RenderError> {
        let file = file_label(doc);
        check_settings(&doc.render, &file)?;

        // Materials: the document's, then per-color defaults for mesh parts.
        let mut materials: Vec<Material> = doc.materials.iter().map(Material::from_desc).collect();
        let default_material = materials.len() as u32;
        materials.push(Material::default_with_color(
            rig::MaterialDesc::default().color,
        ));

        let geometry_start = Instant::now();
        let mut soup = Soup::default();
        let mut light_descs: Vec<LightDesc> =
            doc.lights.iter().filter(|l| l.enabled).cloned().collect();
        for (index, object) in doc.objects.iter().enumerate() {
            let world_from_object = object.transform.matrix();
            check_transform(&world_from_object).map_err(|what| RenderError::Transform {
                file: file.clone(),
                object: object.name.clone(),
                what,
            })?;
            let material = match &object.material {
                None => None,
                Some(name) => Some(
                    doc.materials
                        .iter()
                        .position(|m| &m.name == name)
                        .ok_or_else(|| RenderError::UnknownMaterial {
                            file: file.clone(),
                            object: object.name.clone(),
                            material: name.clone(),
                        })? as u32,
                ),
            };
            let before = soup.triangles.len();
            let what = match &object.geometry {
                Geometry::Primitive(p) => {
                    let t = tessellate(p);
                    soup.add(
                        &t.positions,
                        None,
                        &t.triangles,
                        &world_from_object,
                        index as u32,
                        material.unwrap_or(default_material),
                    );
                    format!("primitive = \"{}\"", primitive_name(p))
                }
                Geometry::Mesh(path) => {
                    let loaded = mesh::load(path).map_err(|source| RenderError::Mesh {
                        file: file.clone(),
                        object: object.name.clone(),
                        mesh: path.clone(),
                        source,
                    })?;
                    for part in &loaded.parts {
                        let m = match (material, part.color) {
                            (Some(m), _) => m,
                            (None, Some(color)) => {
                                materials.push(Material::default_with_color(color));
                                (materials.len() - 1) as u32
                            }
                            (None, None) => default_material,
                        };
                        soup.add(
                            &part.positions,
                            part.normals.as_deref(),
                            &part.triangles,
                            &world_from_object,
                            index as u32,
                            m,
                        );
                    }
                    for light in loaded.lights {
                        light_descs.push(place_light(light, &world_from_object));
                    }
                    format!("mesh = \"{}\"", path.display())
                }
            };
            if soup.triangles.len() == before {
                return Err(RenderError::NoTriangles {
                    file: file.clone(),
                    object: object.name.clone(),
                    what,
                });
            }
        }
        let geometry = geometry_start.elapsed();

        // Lights: names unique and not reserved, each compiled once.
        for (i, l) in light_descs.iter().enumerate() {
            let what = if rig::RESERVED_NAMES.contains(&l.name.as_str()) {
                Some("the name of a reserved EXR layer (R G B A Z N id ultraviolet fog beauty)")
            } else if l.name.is_empty() {
                Some("a light needs a name (it names its EXR layer)")
            } else if l.name.contains('.') {
                Some("a light's name cannot contain `.` (it separates EXR layer and channel)")
            } else if light_descs[..i].iter().any(|o| o.name == l.name) {
                Some("two lights have this name")
            } else {
                None
            };
            if let Some(what) = what {
                return Err(RenderError::LightName {
                    file,
                    name: l.name.clone(),
                    what: what.into(),
                });
            }
        }
        let objects = doc
            .objects
            .iter()
            .map(|o| SceneObject {
                name: o.name.clone(),
                lights: light_descs
                    .iter()
                    .enumerate()
                    .filter(|(_, l)| l.surfaces && is_lit(l, o))
                    .map(|(i, _)| i as u32)
                    .collect(),
            })
            .collect();

        // One BVH over everything; then triangles and their data reordered
        // into leaf order, so a leaf index is a triangle index.
        let build_start = Instant::now();
        let mut scene = Scene {
            bvh: None,
            triangles: Vec::new(),
            tri_object: Vec::new(),
            tri_material: Vec::new(),
            tri_normals: Vec::new(),
            vertex_normals: soup.vertex_normals,
            objects,
            materials,
            lights: Vec::new(),
            shadows: Shadows::default(),
            fog: None,
            bounds: (Vec3::ZERO, Vec3::ZERO),
            camera: doc.camera.clone(),
            settings: doc.render.clone(),
            file,
            stats: SceneStats::default(),
        };
        if !soup.triangles.is_empty() {
            let bvh = build_bvh2_from_tris(&soup.triangles, BVH_PRESET, &mut Duration::default());
            let order = &bvh.primitive_indices;
            scene.triangles = order
                .iter()
                .map(|&i| RtTriangle::from(&soup.triangles[i as usize]))
                .collect();
            scene.tri_object = order.iter().map(|&i| soup.object[i as usize]).collect();
            scene.tri_material = order.iter().map(|&i| soup.material[i as usize]).collect();
            scene.tri_normals = order.iter().map(|&i| soup.normals[i as usize]).collect();
            scene.bvh = Some(bvh);
        }
        let bvh_build = build_start.elapsed();
        scene.bounds = soup.triangles.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), t| {
                let (a, b, c) = (Vec3::from(t.v0), Vec3::from(t.v1), Vec3::from(t.v2));
                (lo.min(a).min(b).min(c), hi.max(a).max(b).max(c))
            },
        );

        // The shadow pass (before the lights, which reference its maps),
        // then every light compiled with its blockers, textures (images
        // loaded once, shared) and shadows.
        scene.shadows = shadow_pass(&scene, doc, &light_descs, &scene.file)?;
        let images = ImageCache::new();
        let resources = doc.resources(&images, &scene.shadows.maps);
        scene.lights = light_descs
            .iter()
            .map(|l| Light::compile_with(l, &resources))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|source| RenderError::Light {
                file: scene.file.clone(),
                source,
            })?;
        let names: Vec<String> = light_descs.iter().map(|l| l.name.clone()).collect();
        scene.fog = SceneFog::from_document(doc, &names, &scene.file)?;
        scene.stats = SceneStats {
            triangles: soup.triangles.len(),
            bvh_build,
            geometry,
            shadow_pass: scene.shadows.pass_time,
        };
        Ok(scene)
    }

    /// Whether the CPU runs AVX: the ray queries then take their AVX build
    /// (std caches the answer: one load and test per ray).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn has_avx() -> bool {
        std::arch::is_x86_feature_detected!("avx")
    }

    /// The closest triangle along `origin + t * direction`, `t` in
    /// `(t_min, t_max)`; `direction` must be unit length and finite.
    #[inline]
    #[must_use]
    pub fn intersect(&self, origin: Vec3, direction: Vec3, t_min: f32, t_max: f32) -> Option<Hit> {
        self.closest(origin, direction, t_min, t_max, |_| true)
    }

    /// [`Scene::intersect`] against only the objects marked in `mask`
    /// (indexed by object; objects beyond its end are left out): a shadow
    /// camera sees only what casts into its shadow.
    #[inline]
    #[must_use]
    pub fn intersect_masked(
        &self,
        origin: Vec3,
        direction: Vec3,
        t_min: f32,
        t_max: f32,
        mask: &[bool],
    ) -> Option<Hit> {
        self.closest(origin, direction, t_min, t_max, |id| {
            mask.get(self.tri_object[id] as usize)
                .copied()
                .unwrap_or(false)
        })
    }

    /// The closest hit among the triangles (BVH order) that `keep`
    /// accepts, by the AVX build when the CPU has AVX.
    #[inline(always)]
    fn closest(
        &self,
        origin: Vec3,
        direction: Vec3,
        t_min: f32,
        t_max: f32,
        keep: impl Fn(usize) -> bool,
    ) -> Option<Hit> {
        #[cfg(target_arch = "x86_64")]
        if Self::has_avx() {
            // SAFETY: the CPU has AVX (checked at run time).
            return unsafe { self.closest_avx(origin, direction, t_min, t_max, keep) };
        }
        self.closest_impl(origin, direction, t_min, t_max, keep)
    }

    /// [`Scene::closest`] compiled with AVX enabled: the same obvhs
    /// traversal and triangle test, the same SSE operations in VEX encoding,
    /// so the same hits bit for bit (no FMA: nothing is contracted). On
    /// camera and shadow rays it ran 1.3-1.5x faster than the SSE2 build
    /// (`docs/performance.md`, "Camera rays against Embree").
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn closest_avx(
        &self,
        origin: Vec3,
        direction: Vec3,
        t_min: f32,
        t_max: f32,
        keep: impl Fn(usize) -> bool,
    ) -> Option<Hit> {
        self.closest_impl(origin, direction, t_min, t_max, keep)
    }

    #[inline(always)]
    fn closest_impl(
        &self,
        origin: Vec3,
        direction: Vec3,
        t_min: f32,
        t_max: f32,
        keep: impl Fn(usize) -> bool,
    ) -> Option<Hit> {
        let bvh = self.bvh.as_ref()?;
        let ray = Ray::new(origin.into(), direction.into(), t_min, t_max);
        let mut hit = RayHit::none();
        let found = bvh.ray_traverse(ray, &mut hit, |ray, id| {
            if keep(id) {
                self.triangles[id].intersect(ray)
            } else {
                f32::INFINITY
            }
        });
        found.then_some(Hit {
            t: hit.t,
            triangle: hit.primitive_id,
        })
    }

    /// Whether anything among the objects marked in `mask` lies on
    /// `origin + t · direction`, t in (0, t_max) (`direction` unit): an
    /// occlusion ray that stops at the first hit.
    #[inline]
    #[must_use]
    pub fn occluded_masked(
        &self,
        origin: Vec3,
        direction: Vec3,
        t_max: f32,
        mask: &[bool],
    ) -> bool {
        #[cfg(target_arch = "x86_64")]
        if Self::has_avx() {
            // SAFETY: the CPU has AVX (checked at run time).
            return unsafe { self.occluded_masked_avx(origin, direction, t_max, mask) };
        }
        self.occluded_masked_impl(origin, direction, t_max, mask)
    }

    /// [`Scene::occluded_masked`] compiled with AVX (as
    /// [`Scene::closest_avx`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn occluded_masked_avx(
        &self,
        origin: Vec3,
        direction: Vec3,
        t_max: f32,
        mask: &[bool],
    ) -> bool {
        self.occluded_masked_impl(origin, direction, t_max, mask)
    }

    #[inline(always)]
    fn occluded_masked_impl(
        &self,
        origin: Vec3,
        direction: Vec3,
        t_max: f32,
        mask: &[bool],
    ) -> bool {
        let Some(bvh) = self.bvh.as_ref() else {
            return false;
        };
        let ray = Ray::new(origin.into(), direction.into(), 0.0, t_max);
        !bvh.ray_traverse_miss(ray, |ray, id| {
            if mask
                .get(self.tri_object[id] as usize)
                .copied()
                .unwrap_or(false)
            {
                self.triangles[id].intersect(ray)
            } else {
                f32::INFINITY
            }
        })
    }

    /// Where `origin + t · direction` meets triangle `i` (BVH order), by the
    /// same intersection test [`Scene::intersect`] runs (so a hit found
    /// another way, e.g. by rasterization, gets the identical `t`):
    /// `Some(t)` with `t` in `[t_min, t_max]`, `None` when the ray misses
    /// the triangle or the interval.
    #[inline]
    #[must_use]
    pub fn intersect_triangle(
        &self,
        i: u32,
        origin: Vec3,
        direction: Vec3,
        t_min: f32,
        t_max: f32,
    ) -> Option<f32> {
        let ray = Ray::new(origin.into(), direction.into(), t_min, t_max);
        let t = self.triangles.get(i as usize)?.intersect(&ray);
        (t.is_finite() && t >= t_min && t <= t_max).then_some(t)
    }

    /// The BVH, its triangles (leaf order) and each triangle's object, for
    /// the packet traversal (`crate::packet`); `None` for an empty scene.
    #[inline]
    pub(crate) fn bvh_parts(&self) -> Option<(&Bvh2, &[RtTriangle], &[u32])> {
        let bvh = self.bvh.as_ref()?;
        Some((bvh, &self.triangles, &self.tri_object))
    }

    /// Number of triangles (in BVH order).
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The world-space vertices of triangle `i` (BVH order) and the index
    /// of its object.
    #[inline]
    #[must_use]
    pub fn triangle(&self, i: usize) -> ([Vec3; 3], u32) {
        let t = &self.triangles[i];
        let v0 = Vec3::from(t.v0);
        // RtTriangle keeps e1 = v0 − v1 and e2 = v2 − v0.
        (
            [v0, v0 - Vec3::from(t.e1), v0 + Vec3::from(t.e2)],
            self.tri_object[i],
        )
    }

    /// The scene's shadows (maps and ray-traced shadow data).
    #[must_use]
    pub fn shadows(&self) -> &Shadows {
        &self.shadows
    }

    /// The world-space bounding box `(min, max)` of every triangle (min >
    /// max when the scene is empty).
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.bounds
    }

    /// The scene's fog, if it has any.
    #[must_use]
    pub fn fog(&self) -> Option<&SceneFog> {
        self.fog.as_ref()
    }

    /// The distance along a ray from `origin` (unit `direction`) to where
    /// it leaves the scene's bounding box (grown by 1 %), or 0 when it
    /// misses it: how far fog is integrated for a ray that hits nothing.
    #[must_use]
    pub fn exit_distance(&self, origin: Vec3, direction: Vec3) -> f32 {
        let (lo, hi) = self.bounds;
        if !(lo.cmple(hi).all()) {
            return 0.0;
        }
        let pad = (hi - lo) * 0.01 + Vec3::splat(1e-3);
        let (lo, hi) = (lo - pad, hi + pad);
        let inv = direction.recip();
        let t0 = (lo - origin) * inv;
        let t1 = (hi - origin) * inv;
        let near = t0.min(t1).max_element().max(0.0);
        let far = t0.max(t1).min_element();
        if far > near && far.is_finite() {
            far
        } else {
            0.0
        }
    }

    /// The unit geometric normal of a triangle (counter-clockwise winding
    /// faces out), world space.
    #[inline]
    #[must_use]
    pub fn geometric_normal(&self, triangle: u32) -> Vec3 {
        Vec3::from(self.triangles[triangle as usize].compute_normal())
    }

    /// The unit geometric normal and the unit shading normal at a hit of
    /// the ray `origin + t * direction`: the shading normal interpolates
    /// the mesh's vertex normals where it has them and is the geometric
    /// normal otherwise. Neither is face-forwarded.
    #[inline]
    #[must_use]
    pub fn normals(&self, hit: &Hit, origin: Vec3, direction: Vec3) -> (Vec3, Vec3) {
        let ng = self.geometric_normal(hit.triangle);
        let k = self.tri_normals[hit.triangle as usize];
        if k == u32::MAX {
            return (ng, ng);
        }
        let tri = &self.triangles[hit.triangle as usize];
        let (u, v) = barycentric(tri, origin.into(), direction.into());
        let [n0, n1, n2] = self.vertex_normals[k as usize];
        let n = (n0 * (1.0 - u - v) + n1 * u + n2 * v).normalize_or_zero();
        (ng, if n == Vec3::ZERO { ng } else { n })
    }

    /// Index into [`Scene::objects`] of the object a triangle belongs to.
    #[inline]
    #[must_use]
    pub fn object_of(&self, triangle: u32) -> u32 {
        self.tri_object[triangle as usize]
    }

    /// The material of a triangle.
    #[inline]
    #[must_use]
    pub fn material_of(&self, triangle: u32) -> &Material {
        &self.materials[self.tri_material[triangle as usize] as usize]
    }

    /// The objects, in document order (an object's index is its `id`).
    #[must_use]
    pub fn objects(&self) -> &[SceneObject] {
        &self.objects
    }

    /// The compiled lights: the document's enabled lights in order, then
    /// those the mesh files define. Each has an EXR layer.
    #[must_use]
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// The camera table.
    #[must_use]
    pub fn camera(&self) -> &CameraDesc {
        &self.camera
    }

    /// The render settings (size, samples, filter, background).
    #[must_use]
    pub fn settings(&self) -> &RenderSettings {
        &self.settings
    }

    /// The `.rig` file, for messages.
    #[must_use]
    pub fn file(&self) -> &str {
        &self.file
    }

    /// Triangle count and timings.
    #[must_use]
    pub fn stats(&self) -> SceneStats {
        self.stats
    }
}

/// Light selection: whether `light` lights `object`. The one place the
/// renderer asks, so the rule stays in `rig::select`.
fn is_lit(light: &LightDesc, object: &rig::ObjectDesc) -> bool {
    rig::select::is_lit(light, object)
}

/// Barycentric (u, v) of the hit of `origin + t * direction` on `tri`
/// (the weights of v1 and v2).
fn barycentric(tri: &RtTriangle, origin: Vec3A, direction: Vec3A) -> (f32, f32) {
    // Same algebra as RtTriangle::intersect (e1 = v0 - v1, e2 = v2 - v0).
    let c = tri.v0 - origin;
    let r = direction.cross(c);
    let inv_det = 1.0 / tri.ng.dot(direction);
    (r.dot(tri.e2) * inv_det, r.dot(tri.e1) * inv_det)
}

impl Soup {
    /// Adds a mesh in object space, transformed to world space; drops
    /// triangles with out-of-range indices, non-finite vertices or zero
    /// area.
    fn add(
        &mut self,
        positions: &[Vec3],
        normals: Option<&[Vec3]>,
        triangles: &[[u32; 3]],
        world_from_object: &Mat4,
        object: u32,
        material: u32,
    ) {
        let world: Vec<Vec3> = positions
            .iter()
            .map(|&p| world_from_object.transform_point3(p))
            .collect();
        let normal_from_object = Mat3::from_mat4(*world_from_object).inverse().transpose();
        let normals = normals.filter(|n| n.len() == positions.len());
        for &[a, b, c] in triangles {
            let (a, b, c) = (a as usize, b as usize, c as usize);
            if a >= world.len() || b >= world.len() || c >= world.len() {
                continue;
            }
            let (p0, p1, p2) = (world[a], world[b], world[c]);
            let area = (p1 - p0).cross(p2 - p0);
            if !(p0.is_finite() && p1.is_finite() && p2.is_finite()) || area.length_squared() == 0.0
            {
                continue;
            }
            self.triangles.push(Triangle {
                v0: Vec3A::from(p0),
                v1: Vec3A::from(p1),
                v2: Vec3A::from(p2),
            });
            self.object.push(object);
            self.material.push(material);
            let smooth = normals
                .map(|n| [n[a], n[b], n[c]].map(|n| (normal_from_object * n).normalize_or_zero()));
            match smooth {
                Some(n) if n.iter().all(|v| v.is_finite() && *v != Vec3::ZERO) => {
                    self.normals.push(self.vertex_normals.len() as u32);
                    self.vertex_normals.push(n);
                }
                _ => self.normals.push(u32::MAX),
            }
        }
    }
}

/// Places a light from a mesh file by its object's transform.
fn place_light(mut light: LightDesc, world_from_object: &Mat4) -> LightDesc {
    light.params.placement = match light.params.placement {
        Placement::LookAt { from, to, up } => Placement::LookAt {
            from: world_from_object.transform_point3(from),
            to: world_from_object.transform_point3(to),
            up: world_from_object.transform_vector3(up),
        },
        Placement::Matrix(m) => Placement::Matrix(*world_from_object * m),
    };
    light
}

fn check_transform(m: &Mat4) -> Result<(), String> {
    if !m.is_finite() {
        return Err("not finite".into());
    }
    let det = m.determinant();
    if det == 0.0 || !det.is_finite() {
        return Err("the transform is singular (a zero scale)".into());
    }
    Ok(())
}

/// Checks size and samples (also what the command line overrides).
pub(crate) fn check_settings(s: &RenderSettings, file: &str) -> Result<(), RenderError> {
    let resolution = |what: String| RenderError::Resolution {
        file: file.to_string(),
        width: s.width,
        height: s.height,
        what,
    };
    if s.width == 0 || s.height == 0 {
        return Err(resolution("the image has no pixels".into()));
    }
    if s.width > MAX_SIDE || s.height > MAX_SIDE {
        return Err(resolution(format!("at most {MAX_SIDE} pixels per side")));
    }
    if u64::from(s.width) * u64::from(s.height) > MAX_PIXELS {
        return Err(resolution(format!("at most {MAX_PIXELS} pixels in all")));
    }
    if s.spp == 0 || s.spp > MAX_SPP {
        return Err(RenderError::Samples {
            file: file.to_string(),
            spp: s.spp,
        });
    }
    match s.filter {
        PixelFilter::Box => {}
        PixelFilter::Triangle { radius } | PixelFilter::Gaussian { radius } => {
            if !(radius > 0.0 && radius.is_finite() && radius <= 16.0) {
                return Err(RenderError::Filter {
                    file: file.to_string(),
                    radius,
                });
            }
        }
    }
    Ok(())
}

fn primitive_name(p: &Primitive) -> &'static str {
    match p {
        Primitive::Plane { .. } => "plane",
        Primitive::Box { .. } => "box",
        Primitive::Sphere { .. } => "sphere",
        Primitive::Cylinder { .. } => "cylinder",
        Primitive::Cone { .. } => "cone",
        Primitive::Disk { .. } => "disk",
        Primitive::Torus { .. } => "torus",
    }
}
