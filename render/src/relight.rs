//! The relighting engine: a view rendered once, then re-lit edit by edit.
//!
//! After the first render of a view the engine keeps what does not depend
//! on the lights — the shading points of every tile, the BVH, each light's
//! layer, each shadow map — and an edit re-runs only what it touches
//! ([`Change`]): a change of intensity, color or a layer's gain recombines
//! the layers; any other change to a light re-evaluates that light over the
//! cached points; a change that moves a shadow camera re-renders that map
//! first; a change of camera, object, material or render settings renders
//! again, coarse first ([`Relighter::update`]).
//!
//! A relit frame equals a full [`crate::render`] of the edited document bit
//! for bit.

use crate::error::RenderError;
use crate::render::{
    compose, relight_view, render_view, thread_pool, Frame, LightSums, RenderOptions, View,
};
use crate::scene::Scene;
use rig::Document;
use std::time::{Duration, Instant};

/// How the engine renders (what the document does not say).
#[derive(Clone, Debug)]
pub struct RelightOptions {
    /// Worker threads, as [`RenderOptions::threads`] (0: one per core).
    pub threads: usize,
    /// The coarse image of a re-render is rendered at 1/`coarse` of the
    /// width and height, one sample per pixel, then shown at full size;
    /// 1 renders no coarse image. Default 4; at least 1.
    pub coarse: u32,
}

impl Default for RelightOptions {
    fn default() -> Self {
        Self {
            threads: 0,
            coarse: 4,
        }
    }
}

/// What an edit re-ran, from the least work to the most.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Change {
    /// The edited document renders the same frame (nothing re-ran).
    Nothing,
    /// Only intensities, colors or layer gains changed: the cached layers
    /// were recombined.
    Recombine,
    /// These lights (by name) were re-evaluated over the cached points;
    /// `maps` shadow maps (indices into `Document::shadows`) were
    /// re-rendered first.
    Lights {
        /// The lights re-evaluated, in light order.
        lights: Vec<String>,
        /// The shadow maps re-rendered, by index into `Document::shadows`.
        maps: Vec<usize>,
    },
    /// The camera, an object, a material, the fog or a render setting
    /// changed: the view was rendered again.
    Rerender,
}

/// What [`Relighter::update`] did.
#[derive(Clone, Debug)]
pub struct Update {
    /// What re-ran.
    pub change: Change,
    /// Wall time of the update, from the call to the new frame (the coarse
    /// frame's time is in `coarse_time`).
    pub time: Duration,
    /// Wall time to the coarse frame of a [`Change::Rerender`], if one was
    /// shown.
    pub coarse_time: Option<Duration>,
}

/// A view kept for relighting. See the [module docs](self).
pub struct Relighter {
    doc: Document,
    scene: Scene,
    view: View,
    /// Per light: whether no point of the view lies closer to it than its
    /// falloff distance (see [`clamp_free_of`]).
    clamp_free: Vec<bool>,
    frame: Frame,
    options: RelightOptions,
    pool: Option<rayon::ThreadPool>,
}

/// How far apart two documents are, for [`Relighter::update`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Distance {
    /// Only the lights' side (lights, blockers, shadows, textures).
    Lights,
    /// The camera or the render settings too: the same scene, seen anew.
    View,
    /// The objects, materials or fog: a new scene.
    Scene,
}

fn distance(old: &Document, new: &Document) -> Distance {
    if old.path != new.path
        || old.objects != new.objects
        || old.materials != new.materials
        || old.fog != new.fog
    {
        Distance::Scene
    } else if old.render != new.render || old.camera != new.camera {
        Distance::View
    } else {
        Distance::Lights
    }
}

impl Relighter {
    /// Renders the first frame of `doc` and keeps what relighting needs.
    ///
    /// # Errors
    /// As [`Scene::from_document`] and [`crate::render`], and
    /// [`RenderError::Threads`] for a thread count above
    /// [`crate::MAX_THREADS`].
    pub fn new(doc: Document, options: RelightOptions) -> Result<Self, RenderError> {
        let pool = thread_pool(options.threads)?;
        let scene = Scene::from_document(&doc)?;
        let (frame, view) = render_view(&scene, &Self::render_options(&options), true)?;
        let view = view.expect("kept");
        Ok(Self {
            doc,
            clamp_free: clamp_free_all(&scene, &view),
            scene,
            view,
            frame,
            options,
            pool,
        })
    }

    fn render_options(options: &RelightOptions) -> RenderOptions {
        RenderOptions {
            threads: options.threads,
            ..RenderOptions::default()
        }
    }

    /// The current frame: a full render of [`Relighter::document`].
    #[must_use]
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// The current scene (compiled lights, shadow maps, geometry).
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The document the current frame shows.
    #[must_use]
    pub fn document(&self) -> &Document {
        &self.doc
    }

    /// Applies an edited document: re-runs what the edit touches and
    /// leaves [`Relighter::frame`] equal to a full render of `doc`, bit
    /// for bit. A change of the camera, an object, a material, the fog or
    /// the render settings ([`Change::Rerender`]) first calls `on_coarse`
    /// with a coarse frame of the full size (1/[`RelightOptions::coarse`]
    /// of the resolution, one sample per pixel, each coarse pixel
    /// repeated), unless `coarse` is 1.
    ///
    /// # Errors
    /// As [`Relighter::new`]; on an error the engine keeps its previous
    /// document and frame.
    pub fn update(
        &mut self,
        doc: Document,
        mut on_coarse: impl FnMut(&Frame),
    ) -> Result<Update, RenderError> {
        let start = Instant::now();
        match distance(&self.doc, &doc) {
            Distance::Lights => {
                let change = self.relight(&doc)?;
                self.doc = doc;
                Ok(Update {
                    change,
                    time: start.elapsed(),
                    coarse_time: None,
                })
            }
            d => {
                let options = Self::render_options(&self.options);
                let coarse = self.options.coarse;
                let mut fresh = match d {
                    Distance::Scene => Some(Scene::from_document(&doc)?),
                    _ => None,
                };
                // A new scene, or the kept one (geometry, maps and lights)
                // seen anew.
                let scene = fresh.as_mut().unwrap_or(&mut self.scene);
                let mut coarse_time = None;
                let mut run = || {
                    if coarse > 1 {
                        let mut small = doc.clone();
                        small.render.width = doc.render.width.div_ceil(coarse);
                        small.render.height = doc.render.height.div_ceil(coarse);
                        small.render.spp = 1;
                        scene.set_view(&small)?;
                        let (frame, _) = render_view(scene, &options, false)?;
                        on_coarse(&upscale(
                            &frame,
                            doc.render.width,
                            doc.render.height,
                            coarse,
                        ));
                        coarse_time = Some(start.elapsed());
                    }
                    scene.set_view(&doc)?;
                    render_view(scene, &options, true)
                };
                match run() {
                    Ok((frame, view)) => {
                        if let Some(scene) = fresh {
                            self.scene = scene;
                        }
                        self.frame = frame;
                        self.view = view.expect("kept");
                        self.clamp_free = clamp_free_all(&self.scene, &self.view);
                        self.doc = doc;
                        Ok(Update {
                            change: Change::Rerender,
                            time: start.elapsed(),
                            coarse_time,
                        })
                    }
                    Err(e) => {
                        // The kept scene goes back to the old view.
                        self.scene.set_view(&self.doc).ok();
                        Err(e)
                    }
                }
            }
        }
    }

    /// The lights' side of an edit: the scene's lights rebuilt (keeping
    /// the maps whose cameras did not move), every light that does not
    /// repeat its old evaluation lit again over the kept points, the
    /// layers whose gain changed recombined.
    fn relight(&mut self, doc: &Document) -> Result<Change, RenderError> {
        let old_names: Vec<String> = self.scene.lights().iter().map(|l| l.name.clone()).collect();
        let old_gains = self.scene.gains().to_vec();
        let clamp_free = std::mem::take(&mut self.clamp_free);
        let changes = self.scene.set_lights_with(doc, Some(&self.doc), &|j| {
            clamp_free.get(j).copied().unwrap_or(false)
        });
        let changes = match changes {
            Ok(c) => c,
            Err(e) => {
                self.clamp_free = clamp_free;
                return Err(e);
            }
        };
        let mut old_sums: Vec<Option<LightSums>> = std::mem::take(&mut self.view.sums)
            .into_iter()
            .map(Some)
            .collect();
        let mut old_layers: Vec<Option<Vec<glam::Vec3>>> = std::mem::take(&mut self.frame.lights)
            .into_iter()
            .map(|l| Some(l.pixels))
            .collect();
        let n = self.view.window.pixels();
        let lights = self.scene.lights();
        let mut relit = Vec::new();
        let mut dirty = Vec::new();
        let mut layers = Vec::with_capacity(lights.len());
        for (i, light) in lights.iter().enumerate() {
            let kept = changes.same_as[i].and_then(|j| Some((j, old_sums[j].take()?)));
            let pixels = match kept {
                Some((j, sums)) => {
                    self.view.sums.push(sums);
                    if old_gains[j] != self.scene.gains()[i] {
                        dirty.push(i);
                    }
                    old_layers[j]
                        .take()
                        .unwrap_or_else(|| vec![glam::Vec3::ZERO; n])
                }
                None => {
                    self.view.sums.push(LightSums::default());
                    relit.push(i);
                    dirty.push(i);
                    vec![glam::Vec3::ZERO; n]
                }
            };
            layers.push(crate::render::LightLayer {
                name: light.name.clone(),
                pixels,
            });
        }
        self.frame.lights = layers;
        let pool = self.pool.as_ref();
        if !relit.is_empty() {
            relight_view(&self.scene, &mut self.view, &relit, pool)?;
        }
        // Which lights never meet appendix B's clamp in this view: the kept
        // answers of the lights not lit again, fresh ones for the others.
        self.clamp_free = (0..self.scene.lights().len())
            .map(|i| match changes.same_as[i] {
                Some(j) if !relit.contains(&i) => clamp_free.get(j).copied().unwrap_or(false),
                _ => clamp_free_of(&self.scene, &self.view, i),
            })
            .collect();
        let names: Vec<String> = self.scene.lights().iter().map(|l| l.name.clone()).collect();
        let same_set = names == old_names;
        if dirty.is_empty() && same_set {
            return Ok(Change::Nothing);
        }
        let (frame, view, gains) = (&mut self.frame, &self.view, self.scene.gains());
        crate::render::in_pool(pool, || {
            compose(frame, &view.sums, gains, &view.view, Some(&dirty))
        });
        Ok(if relit.is_empty() {
            Change::Recombine
        } else {
            Change::Lights {
                lights: relit.iter().map(|&i| names[i].clone()).collect(),
                maps: changes.maps,
            }
        })
    }
}

/// `frame` (rendered at 1/`factor` of `width` × `height`) at full size,
/// each pixel repeated over its `factor` × `factor` block.
fn upscale(frame: &Frame, width: u32, height: u32, factor: u32) -> Frame {
    let (w, h) = (width as usize, height as usize);
    let sw = frame.window.width() as usize;
    let f = factor as usize;
    let at = |i: usize| {
        let (x, y) = (i % w, i / w);
        (y / f).min(frame.window.height() as usize - 1) * sw + (x / f).min(sw - 1)
    };
    fn map<T: Copy>(n: usize, src: &[T], at: impl Fn(usize) -> usize) -> Vec<T> {
        if src.is_empty() {
            return Vec::new();
        }
        (0..n).map(|i| src[at(i)]).collect()
    }
    let n = w * h;
    Frame {
        width,
        height,
        window: crate::Window {
            x0: 0,
            y0: 0,
            x1: width,
            y1: height,
        },
        beauty: map(n, &frame.beauty, at),
        lights: frame
            .lights
            .iter()
            .map(|l| crate::render::LightLayer {
                name: l.name.clone(),
                pixels: map(n, &l.pixels, at),
            })
            .collect(),
        depth: map(n, &frame.depth, at),
        normal: map(n, &frame.normal, at),
        id: map(n, &frame.id, at),
        ultraviolet: map(n, &frame.ultraviolet, at),
        fog: map(n, &frame.fog, at),
        stats: frame.stats,
    }
}

/// [`clamp_free_of`] for every light of the scene.
fn clamp_free_all(scene: &Scene, view: &View) -> Vec<bool> {
    (0..scene.lights().len())
        .map(|i| clamp_free_of(scene, view, i))
        .collect()
}

/// Whether light `i` of `scene` never meets appendix B's clamp in `view`:
/// it has no falloff or no `max_intensity` of its own (then its unit
/// emission does not depend on its intensity anyway), or it does not
/// scatter in fog and every surface of the view lies farther from it than
/// its falloff distance (with a margin of 1e-4 of it for rounding), so
/// that `I(d) = K (L/d)^α` everywhere (its `intensity_at` target too) and
/// a change of intensity only scales the layer.
fn clamp_free_of(scene: &Scene, view: &View, i: usize) -> bool {
    let desc = &scene.light_descs()[i];
    let p = &desc.params;
    if !(p.falloff > 0.0 && p.intensity > 0.0) || p.max_intensity.is_none() {
        return true;
    }
    if scene.fog().is_some_and(|f| f.scale_of(i).is_some()) {
        return false;
    }
    let light = &scene.unit_lights()[i];
    let frame = light.frame();
    let parallel = light.is_parallel();
    let near = p.falloff_distance * (1.0 + 1e-4);
    let far_enough = |q: glam::Vec3| {
        let l = frame.to_local(q);
        let d = if parallel { l.z.max(0.0) } else { l.length() };
        d > near
    };
    // `intensity_at` divides by the light's attenuation at its target,
    // falloff included.
    if p.intensity_at.is_some_and(|t| !far_enough(t)) {
        return false;
    }
    view.strips
        .iter()
        .flatten()
        .all(|strip| strip.all_points(&far_enough))
}
