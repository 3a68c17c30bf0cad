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
use crate::shadow::{shadow_pass_reusing, SceneOccluder, Shadows};
use glam::Vec3;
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
    /// The lights the mesh files define (placed by their objects).
    mesh_lights: Vec<LightDesc>,
    objects: Vec<SceneObject>,
    /// The descriptions of [`Scene::lights`], in order.
    descs: Vec<LightDesc>,
    lights: Vec<Light>,
    unit_lights: Vec<Light>,
    gains: Vec<Gain>,
    shadows: Shadows,
    fog: Option<SceneFog>,
    images: ImageCache,
    camera: CameraDesc,
    settings: RenderSettings,
    file: String,
    stats: SceneStats,
}

/// What a light's unit layer is multiplied by (Fig. 24's `intensity *
/// color`, and `intensity * ultraviolet` for the fourth channel): the
/// renderer evaluates every light at unit emission
/// ([`Scene::unit_lights`]) and scales its layer by its gain at the end,
/// so that a change of intensity or color re-weights a layer without
/// lighting anything again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gain {
    /// intensity · color, linear RGB, each >= 0.
    pub color: Vec3,
    /// intensity · ultraviolet, >= 0.
    pub ultraviolet: f32,
}

/// `desc` at unit emission, and its gain: intensity 1, color white,
/// ultraviolet 1, and `max_intensity` divided by the intensity (so that
/// appendix B's clamp keeps its shape, `I(d) / K` depending only on `M /
/// K`); the gain is intensity · color and intensity · ultraviolet. For a
/// dark light (intensity 0) the gain is zero and the clamp is dropped.
#[must_use]
pub fn unit_light(desc: &LightDesc) -> (LightDesc, Gain) {
    let p = &desc.params;
    let gain = Gain {
        color: p.color * p.intensity,
        ultraviolet: p.ultraviolet * p.intensity,
    };
    let mut unit = desc.clone();
    unit.params.intensity = 1.0;
    unit.params.color = Vec3::ONE;
    unit.params.ultraviolet = 1.0;
    unit.params.max_intensity = if p.intensity > 0.0 {
        p.max_intensity.map(|m| m / p.intensity)
    } else {
        None
    };
    (unit, gain)
}

/// Which lights a new light side of a scene ([`Scene::set_lights`]) must
/// light again.
#[derive(Clone, Debug, Default)]
pub(crate) struct LightChanges {
    /// Per new light: the index of the old light of the same name whose
    /// evaluation it repeats exactly (only its gain may differ), or `None`
    /// when it must be lit again.
    pub same_as: Vec<Option<usize>>,
    /// The shadows whose maps were rendered or read anew.
    pub maps: Vec<usize>,
}

impl Scene {
    /// Builds the scene: checks the render settings (image size within
    /// [`MAX_SIDE`] and [`MAX_PIXELS`], spp within 1..=[`MAX_SPP`]), builds
    /// the geometry ([`Geometry::from_document`]: primitives, meshes, one
    /// BVH), records for each object the lights that light it
    /// ([`rig::select::is_lit`]), runs the shadow pass over the geometry
    /// and compiles every enabled light (plus the lights mesh files define,
    /// placed by their object's transform) against its maps, as described
    /// ([`Scene::lights`]) and at unit emission ([`Scene::unit_lights`]).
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
        let g = geometry.stats();
        let mut scene = Scene {
            geometry,
            mesh_lights,
            objects: Vec::new(),
            descs: Vec::new(),
            lights: Vec::new(),
            unit_lights: Vec::new(),
            gains: Vec::new(),
            shadows: Shadows::default(),
            fog: None,
            images: ImageCache::new(),
            camera: doc.camera.clone(),
            settings: doc.render.clone(),
            file,
            stats: SceneStats {
                triangles: g.triangles,
                bvh_build: g.bvh_build,
                geometry: g.load,
                shadow_pass: Duration::ZERO,
            },
        };
        scene.set_lights(doc, None)?;
        Ok(scene)
    }

    /// Replaces the camera and render settings (the geometry, shadows and
    /// lights stay).
    ///
    /// # Errors
    /// As [`Scene::from_document`] for the settings.
    pub(crate) fn set_view(&mut self, doc: &Document) -> Result<(), RenderError> {
        check_settings(&doc.render, &self.file)?;
        self.camera = doc.camera.clone();
        self.settings = doc.render.clone();
        Ok(())
    }

    /// Builds everything on the lights' side of `doc` over this scene's
    /// geometry (which must be `doc`'s): the light list, each object's
    /// lights, the shadow pass (keeping the maps of the current pass whose
    /// camera and casters are unchanged, when `old` is given), the compiled
    /// lights and the fog's lights. With `old` (the document the scene was
    /// built from), says which lights repeat an old light's evaluation
    /// exactly. On an error the scene is unchanged.
    ///
    /// # Errors
    /// As [`Scene::from_document`].
    pub(crate) fn set_lights(
        &mut self,
        doc: &Document,
        old: Option<&Document>,
    ) -> Result<LightChanges, RenderError> {
        self.set_lights_with(doc, old, &|_| false)
    }

    /// [`Scene::set_lights`], where `clamp_unused(j)` says that old light
    /// `j` was never evaluated closer than its falloff distance (so that
    /// appendix B's clamp, the one part of a light whose shape depends on
    /// its intensity, never applied): its `max_intensity` at unit emission
    /// then does not count in the comparison.
    pub(crate) fn set_lights_with(
        &mut self,
        doc: &Document,
        old: Option<&Document>,
        clamp_unused: &dyn Fn(usize) -> bool,
    ) -> Result<LightChanges, RenderError> {
        let file = self.file.clone();
        let mut light_descs: Vec<LightDesc> =
            doc.lights.iter().filter(|l| l.enabled).cloned().collect();
        light_descs.extend(self.mesh_lights.iter().cloned());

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
        let objects: Vec<SceneObject> = doc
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
        // loaded once, shared) and shadows: as described, for the probe,
        // and at unit emission, for the renderer.
        let previous = old.map(|_| &self.shadows);
        let (shadows, fresh) =
            shadow_pass_reusing(&self.geometry, doc, &light_descs, &file, previous)?;
        let resources = lightrig::Resources {
            shadow_origins: &shadows.origins,
            ..doc.resources(&self.images, &shadows.maps)
        };
        let compile = |descs: &[LightDesc]| {
            descs
                .iter()
                .map(|l| Light::compile_with(l, &resources))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|source| RenderError::Light {
                    file: file.clone(),
                    source,
                })
        };
        let lights = compile(&light_descs)?;
        let (units, gains): (Vec<LightDesc>, Vec<Gain>) =
            light_descs.iter().map(unit_light).unzip();
        let unit_lights = compile(&units)?;
        let names: Vec<String> = light_descs.iter().map(|l| l.name.clone()).collect();
        let fog = SceneFog::from_document(doc, &names, &file)?;

        let maps: Vec<usize> = (0..fresh.len()).filter(|&i| fresh[i]).collect();
        let same_as = match old {
            None => vec![None; light_descs.len()],
            Some(old) => {
                let new = New {
                    doc,
                    shadows: &shadows,
                    fresh: &fresh,
                    objects: &objects,
                    fog: fog.as_ref(),
                };
                light_descs
                    .iter()
                    .enumerate()
                    .map(|(i, d)| {
                        let j = self.descs.iter().position(|o| o.name == d.name)?;
                        self.repeats(old, j, &new, i, d, clamp_unused(j))
                            .then_some(j)
                    })
                    .collect()
            }
        };
        self.stats.shadow_pass = shadows.pass_time;
        self.objects = objects;
        self.descs = light_descs;
        self.lights = lights;
        self.unit_lights = unit_lights;
        self.gains = gains;
        self.shadows = shadows;
        self.fog = fog;
        Ok(LightChanges { same_as, maps })
    }

    /// Whether new light `i` (`desc`, of `new`) evaluates exactly as old
    /// light `j` (of `old`): the same description at unit emission (but for
    /// `max_intensity` when `clamp_unused`), the same
    /// blockers, textures and shadows (no map of them made anew), the same
    /// objects and the same fog scale.
    fn repeats(
        &self,
        old: &Document,
        j: usize,
        new: &New<'_>,
        i: usize,
        desc: &LightDesc,
        clamp_unused: bool,
    ) -> bool {
        let doc = new.doc;
        let before = &self.descs[j];
        let unit = |d: &LightDesc| {
            let mut u = unit_light(d).0;
            if clamp_unused {
                u.params.max_intensity = None;
            }
            u
        };
        if unit(before) != unit(desc) {
            return false;
        }
        let blockers_same = desc.blockers.iter().all(|n| {
            let find = |d: &Document| d.blockers.iter().find(|b| &b.name == n).cloned();
            find(old) == find(doc)
        });
        let textures_same = desc.textures.iter().all(|n| {
            let find = |d: &Document| d.textures.iter().find(|t| &t.name == n).cloned();
            find(old) == find(doc)
        });
        if !blockers_same || !textures_same {
            return false;
        }
        for name in &desc.shadows {
            let (Some(a), Some(b)) = (
                old.shadows.iter().position(|s| &s.name == name),
                doc.shadows.iter().position(|s| &s.name == name),
            ) else {
                return false;
            };
            if old.shadows[a] != doc.shadows[b]
                || new.fresh[b]
                || self.shadows.origins.get(a) != new.shadows.origins.get(b)
                || self.shadows.casters.get(a) != new.shadows.casters.get(b)
            {
                return false;
            }
        }
        let lit = |objects: &[SceneObject], l: usize| -> Vec<bool> {
            objects
                .iter()
                .map(|o| o.lights.contains(&(l as u32)))
                .collect()
        };
        if self.objects.len() != new.objects.len() || lit(&self.objects, j) != lit(new.objects, i) {
            return false;
        }
        let scale = |fog: Option<&SceneFog>, l: usize| fog.and_then(|f| f.scale_of(l));
        scale(self.fog.as_ref(), j) == scale(new.fog, i)
    }

    /// The lights at unit emission (see [`Gain`]), in [`Scene::lights`]
    /// order: what the renderer evaluates.
    #[must_use]
    pub fn unit_lights(&self) -> &[Light] {
        &self.unit_lights
    }

    /// Each light's gain, in [`Scene::lights`] order.
    #[must_use]
    pub fn gains(&self) -> &[Gain] {
        &self.gains
    }

    /// The descriptions of [`Scene::lights`], in order.
    #[must_use]
    pub fn light_descs(&self) -> &[LightDesc] {
        &self.descs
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

/// The new side of [`Scene::repeats`]'s comparison.
struct New<'a> {
    doc: &'a Document,
    shadows: &'a Shadows,
    fresh: &'a [bool],
    objects: &'a [SceneObject],
    fog: Option<&'a SceneFog>,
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
