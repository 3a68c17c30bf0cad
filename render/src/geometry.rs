//! A document's geometry: every object's triangles in world space under one
//! BVH, with per-triangle object, material and vertex normals, and the
//! per-object facts the shadow pass needs (names and `casts_shadows`).
//!
//! Geometry is the first thing built from a document and borrows nothing:
//! the shadow pass ([`crate::shadow`]) renders its maps from it, and the
//! [`Scene`](crate::Scene) is then made of the geometry, the maps and the
//! lights compiled against them. So a scene is built in one direction,
//! geometry → shadow maps → scene.

use crate::error::RenderError;
use crate::mesh;
use crate::primitive::tessellate;
use crate::shade::Material;
use glam::{Mat3, Mat4, Vec3, Vec3A};
use lightrig::{LightDesc, Placement};
use obvhs::bvh2::builder::build_bvh2_from_tris;
use obvhs::bvh2::Bvh2;
use obvhs::ray::{Ray, RayHit};
use obvhs::rt_triangle::RtTriangle;
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use rig::{Document, Geometry as ObjectGeometry, Primitive};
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

/// A triangle hit by a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the (unit) ray direction.
    pub t: f32,
    /// Index of the triangle, in the geometry's (BVH) order.
    pub triangle: u32,
}

/// What the shadow pass needs to know of one `[[object]]`: which shadows it
/// may cast into.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShadowCaster {
    /// The object's name (matched by a shadow's `include` and `exclude`).
    pub name: String,
    /// The object's `casts_shadows`: false keeps it out of every shadow.
    pub casts_shadows: bool,
}

/// Counts and timings of building the geometry.
#[derive(Clone, Copy, Debug, Default)]
pub struct GeometryStats {
    /// Triangles in the BVH (degenerate ones dropped).
    pub triangles: usize,
    /// Wall time of the BVH build (including the reordering of triangles).
    pub bvh_build: Duration,
    /// Wall time of tessellation and mesh loading.
    pub load: Duration,
}

/// Every object of a document as world-space triangles under one BVH. See
/// [`Geometry::from_document`].
///
/// Triangles are indexed in BVH leaf order: BVH leaf `i` is triangle `i`,
/// and every per-triangle table (object, material, normals) is in that
/// order.
pub struct Geometry {
    bvh: Option<Bvh2>,
    /// Triangles in BVH leaf order: `bvh` leaf index `i` is `triangles[i]`.
    triangles: Vec<RtTriangle>,
    /// Per triangle (BVH order): index into the document's objects.
    tri_object: Vec<u32>,
    /// Per triangle (BVH order): index into `materials`.
    tri_material: Vec<u32>,
    /// Per triangle (BVH order): index into `vertex_normals`, or `u32::MAX`
    /// for flat shading.
    tri_normals: Vec<u32>,
    /// World-space vertex normals of the triangles that have them.
    vertex_normals: Vec<[Vec3; 3]>,
    /// Per object (document order).
    objects: Vec<ShadowCaster>,
    materials: Vec<Material>,
    /// World-space bounding box of every triangle (min, max).
    bounds: (Vec3, Vec3),
    stats: GeometryStats,
}

/// Geometry of the objects before the BVH: world-space triangles.
#[derive(Default)]
struct Soup {
    triangles: Vec<Triangle>,
    object: Vec<u32>,
    material: Vec<u32>,
    normals: Vec<u32>,
    vertex_normals: Vec<[Vec3; 3]>,
}

impl Geometry {
    /// Builds the geometry of `doc` (`file` names it in errors):
    /// tessellates primitives, loads meshes, transforms everything to world
    /// space, drops degenerate triangles and builds one BVH
    /// ([`BVH_PRESET`]). Also returns the lights the mesh files define,
    /// placed by their object's transform, in object order.
    ///
    /// Materials are the document's in order, then the default material,
    /// then one default material per file color of a mesh part without a
    /// material of its own. Objects without a material get the default.
    ///
    /// # Errors
    /// [`RenderError::Transform`] for a singular or non-finite transform,
    /// [`RenderError::UnknownMaterial`], [`RenderError::Mesh`] for a mesh
    /// that cannot be read, [`RenderError::NoTriangles`] for an object with
    /// nothing left to draw.
    pub fn from_document(
        doc: &Document,
        file: &str,
    ) -> Result<(Self, Vec<LightDesc>), RenderError> {
        // Materials: the document's, then per-color defaults for mesh parts.
        let mut materials: Vec<Material> = doc.materials.iter().map(Material::from_desc).collect();
        let default_material = materials.len() as u32;
        materials.push(Material::default_with_color(
            rig::MaterialDesc::default().color,
        ));

        let load_start = Instant::now();
        let mut soup = Soup::default();
        let mut mesh_lights = Vec::new();
        for (index, object) in doc.objects.iter().enumerate() {
            let world_from_object = object.transform.matrix();
            check_transform(&world_from_object).map_err(|what| RenderError::Transform {
                file: file.to_string(),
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
                            file: file.to_string(),
                            object: object.name.clone(),
                            material: name.clone(),
                        })? as u32,
                ),
            };
            let before = soup.triangles.len();
            let what = match &object.geometry {
                ObjectGeometry::Primitive(p) => {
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
                ObjectGeometry::Mesh(path) => {
                    let loaded = mesh::load(path).map_err(|source| RenderError::Mesh {
                        file: file.to_string(),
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
                        mesh_lights.push(place_light(light, &world_from_object));
                    }
                    format!("mesh = \"{}\"", path.display())
                }
            };
            if soup.triangles.len() == before {
                return Err(RenderError::NoTriangles {
                    file: file.to_string(),
                    object: object.name.clone(),
                    what,
                });
            }
        }
        let load = load_start.elapsed();

        // One BVH over everything; then triangles and their data reordered
        // into leaf order, so a leaf index is a triangle index.
        let build_start = Instant::now();
        let mut geometry = Geometry {
            bvh: None,
            triangles: Vec::new(),
            tri_object: Vec::new(),
            tri_material: Vec::new(),
            tri_normals: Vec::new(),
            vertex_normals: Vec::new(),
            objects: doc
                .objects
                .iter()
                .map(|o| ShadowCaster {
                    name: o.name.clone(),
                    casts_shadows: o.casts_shadows,
                })
                .collect(),
            materials,
            bounds: (Vec3::ZERO, Vec3::ZERO),
            stats: GeometryStats::default(),
        };
        if !soup.triangles.is_empty() {
            let bvh = build_bvh2_from_tris(&soup.triangles, BVH_PRESET, &mut Duration::default());
            let order = &bvh.primitive_indices;
            geometry.triangles = order
                .iter()
                .map(|&i| RtTriangle::from(&soup.triangles[i as usize]))
                .collect();
            geometry.tri_object = order.iter().map(|&i| soup.object[i as usize]).collect();
            geometry.tri_material = order.iter().map(|&i| soup.material[i as usize]).collect();
            geometry.tri_normals = order.iter().map(|&i| soup.normals[i as usize]).collect();
            geometry.bvh = Some(bvh);
        }
        let bvh_build = build_start.elapsed();
        geometry.bounds = soup.triangles.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), t| {
                let (a, b, c) = (Vec3::from(t.v0), Vec3::from(t.v1), Vec3::from(t.v2));
                (lo.min(a).min(b).min(c), hi.max(a).max(b).max(c))
            },
        );
        geometry.vertex_normals = soup.vertex_normals;
        geometry.stats = GeometryStats {
            triangles: soup.triangles.len(),
            bvh_build,
            load,
        };
        Ok((geometry, mesh_lights))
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

    /// [`Geometry::intersect`] against only the objects marked in `mask`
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

    /// [`Geometry::closest`] compiled with AVX enabled: the same obvhs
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

    /// [`Geometry::occluded_masked`] compiled with AVX (as
    /// [`Geometry::closest_avx`]).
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
    /// same intersection test [`Geometry::intersect`] runs (so a hit found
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
    /// the packet traversal (`crate::packet`); `None` for empty geometry.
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

    /// The world-space bounding box `(min, max)` of every triangle (min >
    /// max when there are none).
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.bounds
    }

    /// The distance along a ray from `origin` (unit `direction`) to where
    /// it leaves the bounding box (grown by 1 %), or 0 when it misses it:
    /// how far fog is integrated for a ray that hits nothing.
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

    /// Index (in document order) of the object a triangle belongs to.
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

    /// The index into [`Geometry::materials`] of a triangle's material.
    #[inline]
    #[must_use]
    pub fn material_index_of(&self, triangle: u32) -> u32 {
        self.tri_material[triangle as usize]
    }

    /// Every material, in the order of [`Geometry::from_document`]'s doc.
    #[must_use]
    pub fn materials(&self) -> &[Material] {
        &self.materials
    }

    /// Each object's name and `casts_shadows`, in document order.
    #[must_use]
    pub fn objects(&self) -> &[ShadowCaster] {
        &self.objects
    }

    /// Triangle count and timings.
    #[must_use]
    pub fn stats(&self) -> GeometryStats {
        self.stats
    }
}

impl AsRef<Geometry> for Geometry {
    fn as_ref(&self) -> &Geometry {
        self
    }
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
