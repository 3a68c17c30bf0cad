//! The light model: a light compiled into the stages it uses and evaluated
//! at world points, in the order of Fig. 24 of the paper.
//!
//! ```text
//! P1 = transform P to light's coords
//! atten = 1
//! atten *= cuton/cutoff(z)         // section 2.2
//! atten *= clipSuperellipse(P1)    // section 2.2, appendix A
//! color *= each blocker            // section 2.3
//! (cookies, slides, noise, shadows: later stages, same list)
//! atten *= Falloff(distance)       // section 2.5, appendix B
//! atten *= BeamDistribution(P1)    // section 2.5
//! output color = intensity * color * atten, direction radial or parallel
//! ```
//!
//! A light that does not use a feature has no stage for it (the paper's
//! section 3: specialized shaders), and evaluation returns as soon as the
//! attenuation reaches zero.

use crate::params::{
    BlockerDesc, BlockerParams, BlockerSource, LightDesc, LightParams, Placement, Rays, ShadowDesc,
    ShadowMethod, ShapeParams, SideEdges, TextureDesc, TextureKind,
};
use crate::resources::{frame_of, NoOcclusion, Occluder, Resources, ShadowTarget};
use falloff::{CutOnOff, DistanceFalloff, EdgeCurve};
use glam::{Vec2, Vec3};
use projector::{Blur, Cookie, Frame, Noise, Projection, Slide};
use shadowmap::{DepthMap, ShadowFilter};
use std::f32::consts::FRAC_PI_2;
use std::sync::Arc;
use superellipse::{Edges, Superellipse};

mod lanes;
pub use lanes::{IlluminationLanes, PointLanes, LANES};

/// What a light delivers at a point: Fig. 24's "color and direction of the
/// incident ray", plus the extra channels of section 2.7.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Illumination {
    /// Linear RGB arriving at the point: intensity · color · attenuation
    /// (and colored factors: blockers, later slides and shadows).
    pub color: Vec3,
    /// The ultraviolet channel arriving: intensity · ultraviolet ·
    /// attenuation (colored factors are averaged into it).
    pub ultraviolet: f32,
    /// Unit vector from the point toward where the light comes from
    /// (toward the apex for radial rays, against the ray direction for
    /// parallel rays): RenderMan's `-L`, normalized.
    pub to_light: Vec3,
    /// World distance to the apex along `to_light` for radial rays,
    /// `f32::INFINITY` for parallel rays: how far a shadow ray goes.
    pub distance: f32,
}

/// Every factor of Fig. 24 at one point, each computed on its own (no early
/// exit), for `lightrig probe`. A factor whose stage the light does not use
/// is exactly 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Factors {
    /// Cuton factor in [0, 1].
    pub cuton: f32,
    /// Cutoff factor in [0, 1].
    pub cutoff: f32,
    /// Shape (superellipse clip) factor in [0, 1].
    pub shape: f32,
    /// Product of all blockers' RGB factors, each channel in [0, 1]
    /// (when blocker colors are <= 1).
    pub blockers: Vec3,
    /// Product of all cookies' factors, in [0, 1].
    pub cookies: f32,
    /// Product of all slides' RGB filters.
    pub slides: Vec3,
    /// Product of all noise factors (RGB; equal channels in intensity
    /// mode), >= 0.
    pub noise: Vec3,
    /// Product of all shadows' RGB factors (translucent and colored
    /// shadows), each channel in [0, 1] for colors <= 1.
    pub shadow: Vec3,
    /// Distance falloff relative to the nominal intensity, I(d)/K, in
    /// [0, max(M/K, 1)].
    pub falloff: f32,
    /// Beam distribution in [0, 1].
    pub beam: f32,
}

/// The probe's answer for one light at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probe {
    /// What arrives: equal to [`Light::illuminate`]'s color (zero when
    /// nothing arrives).
    pub color: Vec3,
    /// Ultraviolet arriving.
    pub ultraviolet: f32,
    /// Unit direction toward the light (zero at the apex itself).
    pub to_light: Vec3,
    /// World distance to the apex (infinite for parallel rays).
    pub distance: f32,
    /// The point in light space (apex at the origin, looking down +Z).
    pub light_space: Vec3,
    /// Each factor.
    pub factors: Factors,
}

/// Why a light could not be compiled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LightError {
    /// The placement is degenerate (from == to, up parallel to the axis,
    /// a singular matrix).
    #[error("light `{light}`: {what}")]
    Placement {
        /// The light's name.
        light: String,
        /// What is wrong.
        what: String,
    },
    /// A referenced blocker is not defined.
    #[error("light `{light}`: no blocker named `{blocker}`")]
    UnknownBlocker {
        /// The light's name.
        light: String,
        /// The missing blocker.
        blocker: String,
    },
    /// Anything else that makes the light unusable (a parameter out of
    /// range, an `intensity_at` point that receives no light).
    #[error("light `{light}`: {what}")]
    Invalid {
        /// The light's name.
        light: String,
        /// What is wrong.
        what: String,
    },
}

/// The light's section swept into a (possibly truncated) pyramid.
#[derive(Clone, Debug)]
struct Shape {
    /// The section on the plane z = 1 (used when there is no lamp face).
    unit: Superellipse,
    /// Lamp face half-sizes (z = 0), light-space units.
    lamp: Vec2,
    lamp_edges: SideEdges,
    slope: Vec2,
    edges: SideEdges,
    shear: Vec2,
    roundness: f32,
    curve: EdgeCurve,
    truncated: bool,
}

impl Shape {
    fn new(s: &ShapeParams) -> Result<Self, String> {
        let unit = Superellipse::new(s.width, s.height, edges(s.edges), s.roundness, s.edge_curve)
            .or_else(|e| {
                // A truncated light may have a zero slope (parallel sides);
                // the unit section is then unused.
                if s.lamp_width > 0.0 || s.lamp_height > 0.0 {
                    Superellipse::new(1.0, 1.0, Edges::uniform(0.0), s.roundness, s.edge_curve)
                } else {
                    Err(e)
                }
            })
            .map_err(|e| e.to_string())?;
        let truncated =
            s.lamp_width > 0.0 || s.lamp_height > 0.0 || s.lamp_edges != SideEdges::default();
        if truncated {
            let outer = |lamp: f32, edge_a: f32, edge_b: f32, slope: f32, e_a: f32, e_b: f32| {
                lamp + edge_a.min(edge_b) > 0.0 || slope + e_a.min(e_b) > 0.0
            };
            let ok_x = outer(
                s.lamp_width,
                s.lamp_edges.left,
                s.lamp_edges.right,
                s.width,
                s.edges.left,
                s.edges.right,
            );
            let ok_y = outer(
                s.lamp_height,
                s.lamp_edges.top,
                s.lamp_edges.bottom,
                s.height,
                s.edges.top,
                s.edges.bottom,
            );
            if !(ok_x && ok_y) {
                return Err("the light's outer shape has zero size".into());
            }
        }
        Ok(Self {
            unit,
            lamp: Vec2::new(s.lamp_width, s.lamp_height),
            lamp_edges: s.lamp_edges,
            slope: Vec2::new(s.width, s.height),
            edges: s.edges,
            shear: s.shear,
            roundness: s.roundness,
            curve: s.edge_curve,
            truncated,
        })
    }

    /// Inner and outer radii at depth `z` in the quadrant of `offset`.
    #[inline]
    fn radii_at(&self, z: f32, offset: Vec2) -> (Vec2, Vec2) {
        let inner = self.lamp + z * self.slope;
        let (lamp_x, slope_x) = if offset.x >= 0.0 {
            (self.lamp_edges.left, self.edges.left)
        } else {
            (self.lamp_edges.right, self.edges.right)
        };
        let (lamp_y, slope_y) = if offset.y >= 0.0 {
            (self.lamp_edges.top, self.edges.top)
        } else {
            (self.lamp_edges.bottom, self.edges.bottom)
        };
        let outer = inner + Vec2::new(lamp_x + z * slope_x, lamp_y + z * slope_y);
        (inner, outer)
    }

    /// The clip factor at light-space point `l`: 0 at or behind the apex.
    #[inline]
    fn clip(&self, l: Vec3) -> f32 {
        if l.z <= 0.0 {
            return 0.0;
        }
        if self.truncated {
            self.truncated_clip(l)
        } else {
            self.unit.clip(Vec2::new(l.x, l.y) / l.z - self.shear)
        }
    }

    /// The clip of a truncated pyramid (a lamp face), whose radii depend on
    /// z (out of line: the common shape is the plain pyramid).
    #[inline(never)]
    fn truncated_clip(&self, l: Vec3) -> f32 {
        let offset = Vec2::new(l.x, l.y) - l.z * self.shear;
        let (inner, outer) = self.radii_at(l.z, offset);
        superellipse::soft_clip(offset.abs(), inner, outer, self.roundness, self.curve)
    }

    /// `(rho, r)` at light-space point `l` (z > 0): rho the distance from
    /// the sheared centre on the plane z = 1 and r the ray parameter of the
    /// outer curve, so that `rho · r` is the centre-to-edge distance in the
    /// same direction and `1 / r` the point's fraction of it.
    #[inline]
    fn edge_ratio(&self, l: Vec3) -> (f32, f32) {
        if self.truncated {
            let offset = Vec2::new(l.x, l.y) - l.z * self.shear;
            let (_, outer) = self.radii_at(l.z, offset);
            let a = offset.abs();
            let r = superellipse::ray_param(a.x, a.y, outer.x, outer.y, self.roundness);
            (offset.length() / l.z, r)
        } else {
            let w = Vec2::new(l.x, l.y) / l.z - self.shear;
            (w.length(), self.unit.outer_ray_param(w))
        }
    }
}

fn edges(e: SideEdges) -> Edges {
    Edges {
        left: e.left,
        right: e.right,
        top: e.top,
        bottom: e.bottom,
    }
}

/// Where light is cast from, for blockers and directions.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Source {
    /// From this world point.
    Point(Vec3),
    /// Along this unit world direction (the direction light travels).
    Direction(Vec3),
}

/// A compiled blocker card.
#[derive(Clone, Debug)]
struct Blocker {
    center: Vec3,
    normal: Vec3,
    card: Frame,
    shape: Superellipse,
    density: f32,
    /// `1 − color`, so the factor is `1 − density · clip · one_minus_color`.
    one_minus_color: Vec3,
    source: Source,
}

impl Blocker {
    fn new(p: &BlockerParams, light_source: Source) -> Result<Self, String> {
        let normal = p.normal.normalize_or_zero();
        if normal == Vec3::ZERO || !normal.is_finite() {
            return Err("the blocker's normal must be non-zero".into());
        }
        let card = Frame::look_at(p.center, p.center + normal, p.up).map_err(|e| e.to_string())?;
        let shape = Superellipse::new(p.width, p.height, edges(p.edges), p.roundness, p.edge_curve)
            .map_err(|e| e.to_string())?;
        let source = match p.source {
            BlockerSource::Light => light_source,
            BlockerSource::Point(o) => Source::Point(o),
            BlockerSource::Direction(d) => {
                let d = d.normalize_or_zero();
                if d == Vec3::ZERO || !d.is_finite() {
                    return Err("the blocker's direction must be non-zero".into());
                }
                Source::Direction(d)
            }
        };
        Ok(Self {
            center: p.center,
            normal,
            card,
            shape,
            density: p.density,
            one_minus_color: Vec3::ONE - p.color,
            source,
        })
    }

    /// The blocker's RGB factor at world point `p`: the segment from `p`
    /// toward the source crosses the card's plane inside the card.
    #[inline]
    fn factor(&self, p: Vec3) -> Vec3 {
        let (dir, t_max) = match self.source {
            Source::Point(o) => (o - p, 1.0),
            Source::Direction(d) => (-d, f32::INFINITY),
        };
        let denom = self.normal.dot(dir);
        if denom == 0.0 {
            return Vec3::ONE;
        }
        let t = self.normal.dot(self.center - p) / denom;
        if !(t > 0.0 && t < t_max) {
            return Vec3::ONE;
        }
        let hit = self.card.to_local(p + t * dir);
        let clip = self.shape.clip(Vec2::new(hit.x, hit.y));
        if clip <= 0.0 {
            return Vec3::ONE;
        }
        Vec3::ONE - (self.density * clip) * self.one_minus_color
    }
}

/// A compiled shadow-map stage.
#[derive(Clone, Debug)]
struct MapShadow {
    map: Arc<DepthMap>,
    /// The shadow's filter, validated (so its own clamp).
    filter: ShadowFilter,
    /// The one-tap filter of fog lookups, with the same biases.
    fog_filter: ShadowFilter,
    density: f32,
    color: Vec3,
}

/// A compiled ray-traced shadow stage.
#[derive(Clone, Copy, Debug)]
struct RayShadow {
    index: usize,
    target: Source,
    density: f32,
    color: Vec3,
}

impl RayShadow {
    #[inline]
    fn factor<O: Occluder + ?Sized>(&self, p: Vec3, occ: &O) -> Vec3 {
        let target = match self.target {
            Source::Point(o) => ShadowTarget::Point(o),
            Source::Direction(d) => ShadowTarget::Direction(d),
        };
        let v = occ.visibility(self.index, p, target).clamp(0.0, 1.0);
        shadowmap::shadow_factor(v, self.density, self.color)
    }
}

/// One compiled stage of Fig. 24.
#[derive(Clone, Debug)]
enum Stage {
    /// Cuton and cutoff along light-space z.
    Cut(CutOnOff),
    /// The superellipse pyramid.
    Shape,
    /// A blocker (index into `Light::blockers`).
    Blocker(usize),
    /// A cookie: multiplies the attenuation.
    Cookie(Box<Cookie>),
    /// A slide: filters the color.
    Slide(Box<Slide>),
    /// Noise, mixed in by `intensity`.
    Noise(Box<Noise>, f32),
    /// A shadow-map lookup.
    ShadowMap(Box<MapShadow>),
    /// A ray-traced shadow, answered by the caller's [`Occluder`].
    ShadowRay(RayShadow),
    /// Distance falloff (light-space distance, or z for parallel rays).
    Falloff(DistanceFalloff),
    /// Beam distribution with exponent n > 0.
    Beam(f32),
}

/// A light compiled into the stages it uses, ready to evaluate.
///
/// Build one with [`Light::compile`]; evaluate with [`Light::illuminate`]
/// (the renderer's hot path) or [`Light::probe`] (every factor, for the
/// light meter).
#[derive(Clone, Debug)]
pub struct Light {
    /// The light's name.
    pub name: String,
    /// Whether the light is on (`enabled` in the file); a disabled light
    /// delivers nothing.
    pub enabled: bool,
    /// Ambient effect scale, >= 0.
    pub ambient: f32,
    /// Diffuse effect scale, >= 0.
    pub diffuse: f32,
    /// Specular effect scale, >= 0.
    pub specular: f32,
    /// Integer light id (section 2.7).
    pub id: i64,
    frame: Frame,
    rays: Source,
    parallel: bool,
    /// intensity · color (after `intensity_at` scaling).
    intensity: Vec3,
    /// intensity · ultraviolet.
    ultraviolet: f32,
    shape: Option<Shape>,
    blockers: Vec<Blocker>,
    stages: Vec<Stage>,
    /// `stages` laid out for [`Light::illuminate`].
    kernel: Kernel,
}

/// The compiled stages laid out for the hot path, in the same order as
/// `Light::stages` (Fig. 24's): the cut, the shape (`Light::shape`) and the
/// blockers (`Light::blockers`) are tested inline, the textures and shadows
/// (the `middle`) dispatched, the falloff and the beam inline again. So a
/// light pays a branch per feature it does not use, and nothing else.
#[derive(Clone, Debug, Default)]
struct Kernel {
    /// The cuton/cutoff stage, if any.
    cut: Option<CutOnOff>,
    /// Cookies, slides, noise and shadows, in their stage order.
    middle: Vec<Stage>,
    /// The distance falloff, if any.
    falloff: Option<DistanceFalloff>,
    /// The beam exponent n > 0, if any.
    beam: Option<f32>,
}

impl Kernel {
    /// The layout of `stages`, which must be in the order `compile_with`
    /// builds them.
    fn new(stages: &[Stage]) -> Self {
        let mut k = Kernel::default();
        for stage in stages {
            match stage {
                Stage::Cut(c) => k.cut = Some(*c),
                Stage::Shape | Stage::Blocker(_) => {}
                Stage::Falloff(f) => k.falloff = Some(*f),
                Stage::Beam(n) => k.beam = Some(*n),
                s => k.middle.push(s.clone()),
            }
        }
        k
    }
}

impl Light {
    /// Compiles a light from its description and the document's blockers
    /// (no textures or shadows: see [`Light::compile_with`]).
    ///
    /// # Errors
    /// As [`Light::compile_with`].
    pub fn compile(desc: &LightDesc, blockers: &[BlockerDesc]) -> Result<Self, LightError> {
        Self::compile_with(desc, &Resources::blockers(blockers))
    }

    /// Compiles a light with everything it may reference: blockers,
    /// textures (their images loaded through the resources' cache) and
    /// shadows (maps built beforehand, or ray-traced).
    ///
    /// # Errors
    /// [`LightError`] when the placement is degenerate, a referenced
    /// blocker, texture or shadow is missing or malformed, an image cannot
    /// be loaded (the message names the file), a map shadow has no map, a
    /// parameter is out of range, or the `intensity_at` point receives no
    /// light.
    pub fn compile_with(desc: &LightDesc, res: &Resources<'_>) -> Result<Self, LightError> {
        let blockers = res.blockers;
        let name = &desc.name;
        let invalid = |what: String| LightError::Invalid {
            light: name.clone(),
            what,
        };
        let p: &LightParams = &desc.params;
        let frame = window_frame(desc)?;
        let (rays, parallel) = match p.rays {
            Rays::Radial => (Source::Point(frame.origin()), false),
            Rays::Parallel => (Source::Direction(frame.axis()), true),
            Rays::ParallelTo(d) => {
                let d = d.normalize_or_zero();
                if d == Vec3::ZERO || !d.is_finite() {
                    return Err(invalid("`ray_direction` must be non-zero".into()));
                }
                (Source::Direction(d), true)
            }
        };
        check_nonneg(name, "intensity", p.intensity)?;
        check_nonneg(name, "ultraviolet", p.ultraviolet)?;
        check_nonneg(name, "beam_distribution", p.beam_distribution)?;
        check_nonneg(name, "falloff", p.falloff)?;
        if !(p.color.is_finite() && p.color.min_element() >= 0.0) {
            return Err(invalid("`color` must be finite and >= 0".into()));
        }

        let shape = p
            .shape
            .as_ref()
            .map(Shape::new)
            .transpose()
            .map_err(invalid)?;
        let mut stages = Vec::new();

        // Cuton and cutoff (Fig. 24: "Clip to near/far planes").
        let cut = &p.cut;
        if cut.cuton.is_some() || cut.cutoff.is_some() {
            let c = CutOnOff::new(
                cut.cuton.unwrap_or(f32::NEG_INFINITY),
                cut.cuton_edge,
                cut.cutoff.unwrap_or(f32::INFINITY),
                cut.cutoff_edge,
                cut.edge_curve,
            )
            .map_err(|e| invalid(e.to_string()))?;
            stages.push(Stage::Cut(c));
        }
        // The shape boundary.
        if shape.is_some() {
            stages.push(Stage::Shape);
        }
        // Blockers.
        let mut compiled_blockers = Vec::new();
        for b in &desc.blockers {
            let Some(bd) = blockers.iter().find(|x| &x.name == b) else {
                return Err(LightError::UnknownBlocker {
                    light: name.clone(),
                    blocker: b.clone(),
                });
            };
            let blocker = Blocker::new(&bd.params, rays)
                .map_err(|e| invalid(format!("blocker `{b}`: {e}")))?;
            stages.push(Stage::Blocker(compiled_blockers.len()));
            compiled_blockers.push(blocker);
        }
        // Cookies, then slides, then noise (Fig. 24's order), each in the
        // order the light lists them.
        let mut cookies = Vec::new();
        let mut slides = Vec::new();
        let mut noises = Vec::new();
        for t in &desc.textures {
            let Some(td) = res.textures.iter().find(|x| &x.name == t) else {
                return Err(invalid(format!("no texture named `{t}`")));
            };
            match texture_stage(td, &frame, res)
                .map_err(|e| invalid(format!("texture `{t}`: {e}")))?
            {
                s @ Stage::Cookie(_) => cookies.push(s),
                s @ Stage::Slide(_) => slides.push(s),
                s => noises.push(s),
            }
        }
        stages.extend(cookies);
        stages.extend(slides);
        stages.extend(noises);
        // Shadows: each referenced volume of darkness.
        for sname in &desc.shadows {
            let Some(index) = res.shadows.iter().position(|x| &x.name == sname) else {
                return Err(invalid(format!("no shadow named `{sname}`")));
            };
            let sd = &res.shadows[index];
            let stage = shadow_stage(sd, index, &frame, rays, res)
                .map_err(|e| invalid(format!("shadow `{sname}`: {e}")))?;
            stages.push(stage);
        }
        // Intensity dropoff.
        if p.falloff > 0.0 && p.intensity > 0.0 {
            let m = p.max_intensity.unwrap_or(2.0 * p.intensity);
            let f = DistanceFalloff::new(p.intensity, m, p.falloff_distance, p.falloff)
                .map_err(|e| invalid(e.to_string()))?;
            stages.push(Stage::Falloff(f));
        }
        if p.beam_distribution > 0.0 {
            stages.push(Stage::Beam(p.beam_distribution));
        }

        let mut light = Self {
            name: name.clone(),
            enabled: desc.enabled,
            ambient: p.ambient,
            diffuse: p.diffuse,
            specular: p.specular,
            id: p.id,
            frame,
            rays,
            parallel,
            intensity: p.color * p.intensity,
            ultraviolet: p.ultraviolet * p.intensity,
            shape,
            blockers: compiled_blockers,
            kernel: Kernel::new(&stages),
            stages,
        };

        // "The nominal intensity is specified at its origin or at a target
        // point within the shape": scale so the target gets exactly K.
        if let Some(target) = p.intensity_at {
            let f = light.probe(target).factors;
            let atten = f.cuton * f.cutoff * f.shape * f.falloff * f.beam;
            if !(atten > 0.0 && atten.is_finite()) {
                return Err(invalid(format!(
                    "`intensity_at` = [{}, {}, {}] receives no light from it",
                    target.x, target.y, target.z
                )));
            }
            light.intensity /= atten;
            light.ultraviolet /= atten;
        }
        Ok(light)
    }

    /// The light's placement: light space is this frame's space.
    #[must_use]
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// Whether the rays are parallel (along the axis or a cheated
    /// direction) rather than radial from the apex.
    #[must_use]
    pub fn is_parallel(&self) -> bool {
        self.parallel
    }

    /// The number of compiled stages (features in use).
    #[must_use]
    pub fn stage_count(&self) -> usize {
        self.stages.len()
    }

    /// The light arriving at world point `p`, or `None` when nothing
    /// arrives (the attenuation reached 0, the light is disabled or dark,
    /// or `p` is the apex of a radial light). Ray-traced shadows count as
    /// lit here: see [`Light::illuminate_with`].
    #[inline]
    #[must_use]
    pub fn illuminate(&self, p: Vec3) -> Option<Illumination> {
        self.illuminate_with(p, &NoOcclusion)
    }

    /// [`Light::illuminate`], with ray-traced shadows answered by `occ`.
    #[inline]
    #[must_use]
    pub fn illuminate_with<O: Occluder + ?Sized>(&self, p: Vec3, occ: &O) -> Option<Illumination> {
        self.evaluate::<false, O>(p, occ)
    }

    /// [`Light::illuminate_with`] for a fog particle: the same stages, but
    /// shadow maps are read with one bilinear tap instead of their
    /// percentage-closer filter. The march along the view ray and the
    /// pixel's samples already average the volume of darkness's boundary,
    /// so the filter's taps would only multiply the fog's cost.
    #[inline]
    #[must_use]
    pub fn illuminate_fog<O: Occluder + ?Sized>(&self, p: Vec3, occ: &O) -> Option<Illumination> {
        self.evaluate::<true, O>(p, occ)
    }

    #[inline]
    fn evaluate<const FOG: bool, O: Occluder + ?Sized>(
        &self,
        p: Vec3,
        occ: &O,
    ) -> Option<Illumination> {
        if !self.enabled {
            return None;
        }
        // The stages of `self.stages` in their order, laid out by
        // `Kernel`; after each one, nothing arrives once the attenuation or
        // every channel of the filter is 0. (A stage that leaves one of
        // them alone need not test it again.)
        let k = &self.kernel;
        let l = self.frame.to_local(p);
        let mut atten = 1.0f32;
        let mut filter = Vec3::ONE;
        if let Some(c) = &k.cut {
            atten *= c.eval(l.z);
            if atten <= 0.0 {
                return None;
            }
        }
        if let Some(s) = &self.shape {
            atten *= s.clip(l);
            if atten <= 0.0 {
                return None;
            }
        }
        if !(self.blockers.is_empty() && k.middle.is_empty()) {
            (atten, filter) = self.filter_stages::<FOG, O>(p, occ, atten)?;
        }
        if let Some(f) = &k.falloff {
            atten *= falloff_factor(f, self.falloff_distance(l));
            if atten <= 0.0 {
                return None;
            }
        }
        if let Some(n) = k.beam {
            atten *= self.beam_factor_outlined(l, n);
            if atten <= 0.0 {
                return None;
            }
        }
        let color = self.intensity * filter * atten;
        if color.max_element() <= 0.0 && self.ultraviolet <= 0.0 {
            return None;
        }
        // The direction last: most points a light does not reach leave
        // through a stage above without paying for the square root.
        let (to_light, distance) = self.direction(p)?;
        Some(Illumination {
            color,
            ultraviolet: self.ultraviolet * atten * filter.element_sum() / 3.0,
            to_light,
            distance,
        })
    }

    /// The blockers, then the middle stages (cookies, slides, noise,
    /// shadows) of [`Light::evaluate`], starting from attenuation `atten`
    /// and a filter of 1: the new attenuation and filter, or `None` as soon
    /// as either reaches 0. Out of line, so that a light without them does
    /// not carry their code (or its registers) in its hot path.
    #[inline(never)]
    fn filter_stages<const FOG: bool, O: Occluder + ?Sized>(
        &self,
        p: Vec3,
        occ: &O,
        atten: f32,
    ) -> Option<(f32, Vec3)> {
        let mut filter = Vec3::ONE;
        for b in &self.blockers {
            filter *= b.factor(p);
            if filter.max_element() <= 0.0 {
                return None;
            }
        }
        self.middle_stages::<FOG, O>(p, occ, atten, filter)
    }

    /// The middle stages (cookies, slides, noise, shadows) of
    /// [`Light::filter_stages`], from attenuation `atten` and filter
    /// `filter`.
    #[inline(always)]
    fn middle_stages<const FOG: bool, O: Occluder + ?Sized>(
        &self,
        p: Vec3,
        occ: &O,
        mut atten: f32,
        mut filter: Vec3,
    ) -> Option<(f32, Vec3)> {
        for stage in &self.kernel.middle {
            match stage {
                Stage::Cookie(c) => atten *= c.factor(p, &self.frame),
                Stage::Slide(s) => filter *= s.filter(p, &self.frame),
                Stage::Noise(n, k) => filter *= mix(n.factor(p, &self.frame), *k),
                Stage::ShadowMap(m) if FOG => filter *= m.fog_factor(p),
                Stage::ShadowMap(m) => filter *= m.factor(p),
                Stage::ShadowRay(r) => filter *= r.factor(p, occ),
                Stage::Cut(_)
                | Stage::Shape
                | Stage::Blocker(_)
                | Stage::Falloff(_)
                | Stage::Beam(_) => {}
            }
            if atten <= 0.0 || filter.max_element() <= 0.0 {
                return None;
            }
        }
        Some((atten, filter))
    }

    /// [`Light::beam_factor`], out of line (see [`Light::filter_stages`]).
    #[inline(never)]
    fn beam_factor_outlined(&self, l: Vec3, n: f32) -> f32 {
        self.beam_factor(l, n)
    }

    /// Every factor at world point `p`, each computed on its own, and what
    /// arrives (the same color as [`Light::illuminate`]).
    #[must_use]
    pub fn probe(&self, p: Vec3) -> Probe {
        self.probe_with(p, &NoOcclusion)
    }

    /// [`Light::probe`], with ray-traced shadows answered by `occ`.
    #[must_use]
    pub fn probe_with<O: Occluder + ?Sized>(&self, p: Vec3, occ: &O) -> Probe {
        let l = self.frame.to_local(p);
        let mut f = Factors {
            cuton: 1.0,
            cutoff: 1.0,
            shape: 1.0,
            blockers: Vec3::ONE,
            cookies: 1.0,
            slides: Vec3::ONE,
            noise: Vec3::ONE,
            shadow: Vec3::ONE,
            falloff: 1.0,
            beam: 1.0,
        };
        for stage in &self.stages {
            match stage {
                Stage::Cut(c) => {
                    f.cuton = c.cuton_factor(l.z);
                    f.cutoff = c.cutoff_factor(l.z);
                }
                Stage::Shape => f.shape = self.shape_factor(l),
                Stage::Blocker(i) => f.blockers *= self.blockers[*i].factor(p),
                Stage::Cookie(c) => f.cookies *= c.factor(p, &self.frame),
                Stage::Slide(s) => f.slides *= s.filter(p, &self.frame),
                Stage::Noise(n, k) => f.noise *= mix(n.factor(p, &self.frame), *k),
                Stage::ShadowMap(m) => f.shadow *= m.factor(p),
                Stage::ShadowRay(r) => f.shadow *= r.factor(p, occ),
                Stage::Falloff(x) => f.falloff = x.factor(self.falloff_distance(l)),
                Stage::Beam(n) => f.beam = self.beam_factor(l, *n),
            }
        }
        let (to_light, distance) = self.direction(p).unwrap_or((Vec3::ZERO, 0.0));
        let atten = f.cuton * f.cutoff * f.shape * f.cookies * f.falloff * f.beam;
        let filter = f.blockers * f.slides * f.noise * f.shadow;
        let lit = self.enabled && distance > 0.0;
        let (color, ultraviolet) = if lit && atten > 0.0 && filter.max_element() > 0.0 {
            (
                self.intensity * filter * atten,
                self.ultraviolet * atten * filter.element_sum() / 3.0,
            )
        } else {
            (Vec3::ZERO, 0.0)
        };
        Probe {
            color,
            ultraviolet,
            to_light,
            distance,
            light_space: l,
            factors: f,
        }
    }

    /// A conservative bound of where along a ray this light can be
    /// non-zero: the sub-interval of `[0, t_max]` of the ray `origin + t ·
    /// dir` (world space, `dir` need not be unit; t in units of `dir`)
    /// inside the light's outer pyramid (its bounding rectangle, which
    /// contains the superellipse for every roundness) and between cuton −
    /// cuton_edge and cutoff + cutoff_edge. `None` when the ray misses the
    /// light entirely. Fog integrates only there (issue on fog; DECISIONS.md:
    /// the light answers "on which span can it be non-zero").
    #[must_use]
    pub fn ray_span(&self, origin: Vec3, dir: Vec3, t_max: f32) -> Option<(f32, f32)> {
        if !self.enabled || t_max.is_nan() || t_max <= 0.0 {
            return None;
        }
        let o = self.frame.to_local(origin);
        let d = self.frame.dir_to_local(dir);
        let mut t0 = 0.0f32;
        let mut t1 = t_max;
        // Keep the part of the ray where a·p + c <= 0 (p on the ray).
        let mut clip = |a: Vec3, c: f32| -> bool {
            let num = a.dot(o) + c;
            let den = a.dot(d);
            if den == 0.0 {
                return num <= 0.0;
            }
            let t = -num / den;
            if den > 0.0 {
                t1 = t1.min(t);
            } else {
                t0 = t0.max(t);
            }
            t0 <= t1
        };
        for stage in &self.stages {
            if let Stage::Cut(c) = stage {
                let (lo, hi) = c.support();
                if lo.is_finite() && !clip(-Vec3::Z, lo) {
                    return None;
                }
                if hi.is_finite() && !clip(Vec3::Z, -hi) {
                    return None;
                }
            }
        }
        if let Some(s) = &self.shape {
            // z >= 0, and |offset| within the outer rectangle per side:
            //  x − z·shear_x <= lamp_out_left + z·slope_out_left, etc.
            if !clip(-Vec3::Z, 0.0) {
                return None;
            }
            let left = (s.lamp.x + s.lamp_edges.left, s.slope.x + s.edges.left);
            let right = (s.lamp.x + s.lamp_edges.right, s.slope.x + s.edges.right);
            let top = (s.lamp.y + s.lamp_edges.top, s.slope.y + s.edges.top);
            let bottom = (s.lamp.y + s.lamp_edges.bottom, s.slope.y + s.edges.bottom);
            let sh = s.shear;
            let planes = [
                (Vec3::new(1.0, 0.0, -sh.x - left.1), -left.0),
                (Vec3::new(-1.0, 0.0, sh.x - right.1), -right.0),
                (Vec3::new(0.0, 1.0, -sh.y - top.1), -top.0),
                (Vec3::new(0.0, -1.0, sh.y - bottom.1), -bottom.0),
            ];
            for (a, c) in planes {
                if !clip(a, c) {
                    return None;
                }
            }
        }
        (t0 < t1).then_some((t0, t1))
    }

    /// Unit direction toward the light and the distance to go there.
    #[inline]
    fn direction(&self, p: Vec3) -> Option<(Vec3, f32)> {
        match self.rays {
            Source::Point(apex) => {
                let d = apex - p;
                let distance = d.length();
                (distance > 0.0).then(|| (d / distance, distance))
            }
            Source::Direction(dir) => Some((-dir, f32::INFINITY)),
        }
    }

    #[inline]
    fn shape_factor(&self, l: Vec3) -> f32 {
        self.shape.as_ref().map_or(1.0, |s| s.clip(l))
    }

    /// The distance the falloff is measured at: Euclidean from the apex
    /// in light space for radial rays, along the axis for parallel rays.
    #[inline]
    fn falloff_distance(&self, l: Vec3) -> f32 {
        if self.parallel {
            l.z.max(0.0)
        } else {
            l.length()
        }
    }

    /// The beam distribution (DECISIONS.md): `cos(pi/2 · min(theta /
    /// theta_edge, 1))^n` with the angles measured on the plane z = 1 for
    /// radial rays, and `cos(pi/2 · min(rho / rho_edge, 1))^n` for parallel
    /// rays; a shapeless light has theta_edge = 90 degrees.
    #[inline]
    fn beam_factor(&self, l: Vec3, n: f32) -> f32 {
        match &self.shape {
            None => {
                let theta = Vec2::new(l.x, l.y).length().atan2(l.z);
                falloff::shapeless_beam(theta, n)
            }
            Some(shape) => {
                if l.z <= 0.0 {
                    return 0.0;
                }
                let (rho, r) = shape.edge_ratio(l);
                if rho <= 0.0 {
                    return 1.0;
                }
                if self.parallel {
                    falloff::beam_ratio(1.0 / r, n)
                } else {
                    let theta_edge = (rho * r).atan();
                    if theta_edge <= 0.0 {
                        return 0.0;
                    }
                    falloff::beam(rho.atan(), theta_edge.min(FRAC_PI_2), n)
                }
            }
        }
    }
}

fn check_nonneg(light: &str, key: &str, v: f32) -> Result<(), LightError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(LightError::Invalid {
            light: light.to_string(),
            what: format!("`{key}` must be finite and >= 0, got {v}"),
        })
    }
}

/// [`DistanceFalloff::factor`], out of line (see `Light::filter_stages`).
#[inline(never)]
fn falloff_factor(f: &DistanceFalloff, d: f32) -> f32 {
    f.factor(d)
}

/// Mixes a factor toward 1 by `intensity` in [0, 1].
#[inline]
fn mix(f: Vec3, intensity: f32) -> Vec3 {
    Vec3::ONE + intensity * (f - Vec3::ONE)
}

impl MapShadow {
    /// Its filter for fog: one bilinear tap, same biases.
    fn fog_filter(filter: &ShadowFilter) -> ShadowFilter {
        ShadowFilter {
            blur: 0.0,
            samples: 1,
            ..*filter
        }
        .clamped()
    }

    #[inline]
    fn factor(&self, p: Vec3) -> Vec3 {
        let v = self.map.visibility_clamped(p, &self.filter);
        shadowmap::shadow_factor(v, self.density, self.color)
    }

    /// One bilinear tap, same biases (for fog).
    #[inline]
    fn fog_factor(&self, p: Vec3) -> Vec3 {
        let v = self.map.visibility_clamped(p, &self.fog_filter);
        shadowmap::shadow_factor(v, self.density, self.color)
    }
}

/// The light's frame with its window: the frame textures project through
/// by default and the default shadow camera of the shadows it references
/// first. Perspective with the outer extents of the shape's section on
/// z = 1 and its shear; parallel with the lamp face's outer extents for a
/// parallel-sided shape; perspective 1 × 1 (90 degrees) for a shapeless
/// light.
///
/// # Errors
/// [`LightError::Placement`] when the placement is degenerate.
pub fn window_frame(desc: &LightDesc) -> Result<Frame, LightError> {
    let p = &desc.params;
    let placement_error = |e: projector::FrameError| LightError::Placement {
        light: desc.name.clone(),
        what: e.to_string(),
    };
    let frame = match p.placement {
        Placement::LookAt { from, to, up } => Frame::look_at(from, to, up),
        Placement::Matrix(m) => Frame::from_matrix(m),
    }
    .map_err(placement_error)?;
    let (projection, half, shear) = match &p.shape {
        None => (Projection::Perspective, Vec2::ONE, Vec2::ZERO),
        Some(s) => {
            let slope = Vec2::new(
                s.width + s.edges.left.max(s.edges.right),
                s.height + s.edges.top.max(s.edges.bottom),
            );
            let lamp = Vec2::new(
                s.lamp_width + s.lamp_edges.left.max(s.lamp_edges.right),
                s.lamp_height + s.lamp_edges.top.max(s.lamp_edges.bottom),
            );
            if slope.min_element() <= 0.0 && lamp.min_element() > 0.0 {
                (Projection::Parallel, lamp, s.shear)
            } else {
                (Projection::Perspective, slope, s.shear)
            }
        }
    };
    frame
        .with_window(projection, half.max(Vec2::splat(1e-6)))
        .map(|f| f.with_shear(shear))
        .map_err(placement_error)
}

/// The camera of a shadow: its own frame when it has one (a cheated
/// shadow), else `light_window` — the [`window_frame`] of the first light
/// that references it. A map seen from a shapeless light needs a camera of
/// its own (a single map cannot see all of space).
///
/// # Errors
/// A message when the camera is degenerate or missing.
pub fn shadow_camera(shadow: &ShadowDesc, light_window: &Frame) -> Result<Frame, String> {
    match &shadow.camera {
        Some(c) => frame_of(c, light_window),
        None => Ok(*light_window),
    }
}

fn texture_stage(td: &TextureDesc, light: &Frame, res: &Resources<'_>) -> Result<Stage, String> {
    let own = td.frame.as_ref().map(|f| frame_of(f, light)).transpose()?;
    let blur = Blur::new(td.near_blur, td.near_depth, td.far_blur, td.far_depth)
        .map_err(|e| e.to_string())?;
    let load = |file: &std::path::Path| {
        let cache = res
            .images
            .ok_or_else(|| format!("cannot load {}: no image cache", file.display()))?;
        cache.load(file, td.color_space).map_err(|e| e.to_string())
    };
    let e = |e: projector::TextureError| e.to_string();
    Ok(match &td.kind {
        TextureKind::Cookie {
            file,
            channel,
            invert,
        } => {
            let mut c = Cookie::new(load(file)?, channel.clone())
                .map_err(e)?
                .with_invert(*invert)
                .with_intensity(td.intensity)
                .map_err(e)?
                .with_wrap(td.wrap)
                .with_scale(td.scale)
                .map_err(e)?
                .with_offset(td.offset)
                .map_err(e)?
                .with_blur(blur);
            if let Some(f) = own {
                c = c.with_frame(f);
            }
            Stage::Cookie(Box::new(c))
        }
        TextureKind::Slide { file } => {
            let mut s = Slide::new(load(file)?)
                .map_err(e)?
                .with_intensity(td.intensity)
                .map_err(e)?
                .with_wrap(td.wrap)
                .with_scale(td.scale)
                .map_err(e)?
                .with_offset(td.offset)
                .map_err(e)?
                .with_blur(blur);
            if let Some(f) = own {
                s = s.with_frame(f);
            }
            Stage::Slide(Box::new(s))
        }
        TextureKind::Noise {
            amplitude,
            frequency,
            offset,
            octaves,
            seed,
            mode,
        } => {
            let mut n = Noise::new(*mode, *seed)
                .with_amplitude(*amplitude)
                .map_err(e)?
                .with_frequency(*frequency)
                .map_err(e)?
                .with_offset(*offset + td.offset)
                .map_err(e)?
                .with_octaves(*octaves)
                .map_err(e)?;
            if let Some(f) = own {
                n = n.with_frame(f);
            }
            Stage::Noise(Box::new(n), td.intensity.clamp(0.0, 1.0))
        }
    })
}

fn shadow_stage(
    sd: &ShadowDesc,
    index: usize,
    light: &Frame,
    rays: Source,
    res: &Resources<'_>,
) -> Result<Stage, String> {
    match &sd.method {
        ShadowMethod::Map {
            blur,
            samples,
            bias,
            slope_bias,
            ..
        } => {
            let map = res
                .maps
                .get(index)
                .and_then(Option::as_ref)
                .ok_or_else(|| "its depth map has not been built".to_string())?;
            let filter = ShadowFilter {
                blur: *blur,
                samples: *samples,
                bias: *bias,
                slope_bias: *slope_bias,
            };
            filter.validate().map_err(|e| e.to_string())?;
            // A valid filter is its own clamp; clamped anyway, so that the
            // lookups' `visibility_clamped` is `visibility` for certain.
            let filter = filter.clamped();
            Ok(Stage::ShadowMap(Box::new(MapShadow {
                map: Arc::clone(map),
                fog_filter: MapShadow::fog_filter(&filter),
                filter,
                density: sd.density,
                color: sd.color,
            })))
        }
        ShadowMethod::Raytraced { .. } => {
            let target = match (res.shadow_origins.get(index).copied().flatten(), &sd.camera) {
                (Some(ShadowTarget::Point(o)), _) => Source::Point(o),
                (Some(ShadowTarget::Direction(d)), _) => Source::Direction(d),
                (None, None) => rays,
                (None, Some(c)) => {
                    let f = frame_of(c, light)?;
                    match f.projection() {
                        Projection::Perspective => Source::Point(f.origin()),
                        Projection::Parallel => Source::Direction(f.axis()),
                    }
                }
            };
            Ok(Stage::ShadowRay(RayShadow {
                index,
                target,
                density: sd.density,
                color: sd.color,
            }))
        }
    }
}
