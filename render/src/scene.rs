//! A renderable scene: the document's [`Geometry`] (triangles under one
//! BVH), its shadows, the compiled lights and the light selection of each
//! object.
//!
//! Built in one direction: the geometry first, then the shadow pass over
//! it ([`crate::shadow::shadow_pass`] borrows the geometry), then the
//! lights compiled against the maps, and the scene owns all three.

use crate::error::{file_label, RenderError, MAX_PIXELS, MAX_SIDE, MAX_SPP};
use crate::fogpass::SceneFog;
use crate::geometry::Geometry;
pub use crate::geometry::{Hit, BVH_PRESET};
use crate::shadow::{shadow_pass, SceneOccluder, Shadows};
use lightrig::{ImageCache, Light, LightDesc};
use rig::{CameraDesc, Document, PixelFilter, RenderSettings};
use std::time::Duration;

/// One `[[object]]` as the renderer sees it.
#[derive(Clone, Debug)]
pub struct SceneObject {
    /// The object's name.
    pub name: String,
    /// Indices into [`Scene::lights`] of the lights that light it, in
    /// light order.
    pub lights: Vec<u32>,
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
///
/// Ray queries go to its [`Geometry`] ([`Scene::geometry`]); the scene adds
/// the shadow maps, the compiled lights, the camera and the settings.
pub struct Scene {
    geometry: Geometry,
    objects: Vec<SceneObject>,
    lights: Vec<Light>,
    shadows: Shadows,
    fog: Option<SceneFog>,
    camera: CameraDesc,
    settings: RenderSettings,
    file: String,
    stats: SceneStats,
}

impl Scene {
    /// Builds the scene: checks the render settings (image size within
    /// [`MAX_SIDE`] and [`MAX_PIXELS`], spp within 1..=[`MAX_SPP`]), builds
    /// the geometry ([`Geometry::from_document`]: primitives, meshes, one
    /// BVH), records for each object the lights that light it
    /// ([`rig::select::is_lit`]), runs the shadow pass over the geometry
    /// and compiles every enabled light (plus the lights mesh files define,
    /// placed by their object's transform) against its maps.
    ///
    /// Objects without a material get the default material; mesh parts with
    /// a file color get the default material in that color.
    ///
    /// # Errors
    /// The [`RenderError`] of the first thing that fails, naming the file
    /// and the table at fault.
    pub fn from_document(doc: &Document) -> Result<Self, RenderError> {
        let file = file_label(doc);
        check_settings(&doc.render, &file)?;

        let (geometry, mesh_lights) = Geometry::from_document(doc, &file)?;
        let mut light_descs: Vec<LightDesc> =
            doc.lights.iter().filter(|l| l.enabled).cloned().collect();
        light_descs.extend(mesh_lights);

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

        // The shadow pass over the geometry (before the lights, which
        // reference its maps and the origins of its ray-traced shadows),
        // then every light compiled with its blockers, textures (images
        // loaded once, shared) and shadows.
        let shadows = shadow_pass(&geometry, doc, &light_descs, &file)?;
        let images = ImageCache::new();
        let resources = lightrig::Resources {
            shadow_origins: &shadows.origins,
            ..doc.resources(&images, &shadows.maps)
        };
        let lights = light_descs
            .iter()
            .map(|l| Light::compile_with(l, &resources))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|source| RenderError::Light {
                file: file.clone(),
                source,
            })?;
        let names: Vec<String> = light_descs.iter().map(|l| l.name.clone()).collect();
        let fog = SceneFog::from_document(doc, &names, &file)?;
        let g = geometry.stats();
        let stats = SceneStats {
            triangles: g.triangles,
            bvh_build: g.bvh_build,
            geometry: g.load,
            shadow_pass: shadows.pass_time,
        };
        Ok(Scene {
            geometry,
            objects,
            lights,
            shadows,
            fog,
            camera: doc.camera.clone(),
            settings: doc.render.clone(),
            file,
            stats,
        })
    }

    /// The triangles, their BVH and per-object data.
    #[must_use]
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// The BVH, its triangles (leaf order) and each triangle's object, for
    /// the packet traversal (`crate::packet`); `None` for an empty scene.
    #[inline]
    pub(crate) fn bvh_parts(
        &self,
    ) -> Option<(
        &obvhs::bvh2::Bvh2,
        &[obvhs::rt_triangle::RtTriangle],
        &[u32],
    )> {
        self.geometry.bvh_parts()
    }

    /// The scene's shadows (maps and ray-traced shadow data).
    #[must_use]
    pub fn shadows(&self) -> &Shadows {
        &self.shadows
    }

    /// The ray-traced shadows' occluder over this scene's geometry and
    /// shadows (for a point with no surface; see
    /// [`SceneOccluder::with_normal`]).
    #[must_use]
    pub fn occluder(&self) -> SceneOccluder<'_> {
        SceneOccluder::new(&self.geometry, &self.shadows)
    }

    /// The scene's fog, if it has any.
    #[must_use]
    pub fn fog(&self) -> Option<&SceneFog> {
        self.fog.as_ref()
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

impl AsRef<Geometry> for Scene {
    fn as_ref(&self) -> &Geometry {
        &self.geometry
    }
}

/// Light selection: whether `light` lights `object`. The one place the
/// renderer asks, so the rule stays in `rig::select`.
fn is_lit(light: &LightDesc, object: &rig::ObjectDesc) -> bool {
    rig::select::is_lit(light, object)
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
