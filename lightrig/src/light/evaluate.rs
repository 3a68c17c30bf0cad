//! [`Light::illuminate`]: the compiled stages evaluated at a world point,
//! as Fig. 24 does it — transform the point into light space, multiply in
//! each stage's factor, stop as soon as nothing arrives, output the color
//! and the direction.

use super::compile::{Light, Stage};
use super::textures::mix;
use crate::resources::{NoOcclusion, Occluder};
use glam::Vec3;
use projector::Frame;
use std::hint::black_box;

/// What a light delivers at a point: Fig. 24's "color and direction of the
/// incident ray", plus the extra channels of section 2.7.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Illumination {
    /// Linear RGB arriving at the point: intensity · color · attenuation
    /// and the colored factors (blockers, slides, noise, shadows).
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

/// The point a stage looks at: P in world space and P1 in light space.
#[derive(Clone, Copy, Debug)]
pub(super) struct At {
    /// P, world space.
    pub(super) world: Vec3,
    /// P1, light space.
    pub(super) light: Vec3,
}

/// One stage's factor: it multiplies the attenuation or filters the color.
#[derive(Clone, Copy, Debug)]
pub(super) enum Factor {
    /// `atten *= f`.
    Atten(f32),
    /// `color *= f` (RGB).
    Color(Vec3),
}

impl Factor {
    /// The factor on the attenuation (1 for a color factor).
    #[inline]
    pub(super) fn atten(self) -> f32 {
        match self {
            Factor::Atten(a) => a,
            Factor::Color(_) => 1.0,
        }
    }

    /// The factor on the color (1 for an attenuation factor).
    #[inline]
    pub(super) fn color(self) -> Vec3 {
        match self {
            Factor::Atten(_) => Vec3::ONE,
            Factor::Color(c) => c,
        }
    }
}

/// What gets through the stages so far: Fig. 24's `atten` and `color` (the
/// filter on the light's color).
#[derive(Clone, Copy, Debug)]
pub(super) struct Through {
    /// The attenuation.
    pub(super) atten: f32,
    /// The color filter, RGB.
    pub(super) color: Vec3,
}

impl Through {
    /// Nothing taken away yet.
    pub(super) const FULL: Through = Through {
        atten: 1.0,
        color: Vec3::ONE,
    };

    /// `atten *= f` or `color *= f`; `true` once nothing gets through any
    /// more: the attenuation, or every channel of the color, is <= 0. Only
    /// the part the factor changed is tested again.
    #[inline(always)]
    pub(super) fn stopped_by(&mut self, factor: Factor) -> bool {
        match factor {
            Factor::Atten(a) => {
                self.atten *= a;
                self.atten <= 0.0
            }
            Factor::Color(c) => {
                self.color *= c;
                self.color.max_element() <= 0.0
            }
        }
    }
}

impl Stage {
    /// This stage's factor at `at` for a light of frame `frame` (through
    /// which textures without a frame of their own project); ray-traced
    /// shadows are answered by `occ`, and for fog (`FOG`) a shadow map is
    /// read with one tap.
    ///
    /// The cut and the plain pyramid, which most points stop at, are
    /// computed inline; every other stage out of line ([`at_point`]), so
    /// that the hot loop carries none of their code. The inline stages read
    /// the light-space point through [`black_box`], which keeps the
    /// compiler from computing their first steps before the stage loop,
    /// for every light, whether it has the stage or not.
    #[inline(always)]
    pub(super) fn factor<const FOG: bool, O: Occluder + ?Sized>(
        &self,
        at: &At,
        frame: &Frame,
        occ: &O,
    ) -> Factor {
        let (p, l) = (at.world, at.light);
        match self {
            Stage::Cut(c) => Factor::Atten(c.eval(black_box(l.z))),
            Stage::Shape(s) => Factor::Atten(s.clip(black_box(l))),
            Stage::Blocker(b) => Factor::Color(at_point(p, move |p| b.factor(p))),
            Stage::Cookie(c) => Factor::Atten(at_point(p, move |p| c.factor(p, frame))),
            Stage::Slide(s) => Factor::Color(at_point(p, move |p| s.filter(p, frame))),
            Stage::Noise(n, k) => Factor::Color(at_point(p, move |p| mix(n.factor(p, frame), *k))),
            Stage::Shadow(s) => Factor::Color(at_point(p, move |p| s.factor::<FOG, O>(p, occ))),
            Stage::Falloff(f) => Factor::Atten(at_point(l, move |l| f.factor(l))),
            Stage::Beam(b) => Factor::Atten(at_point(l, move |l| b.factor(l))),
        }
    }
}

/// `f(p)`, out of line, with `p`'s coordinates passed in registers (see
/// [`Stage::factor`]).
#[inline(always)]
pub(super) fn at_point<T>(p: Vec3, f: impl FnOnce(Vec3) -> T) -> T {
    #[inline(never)]
    fn call<T>(x: f32, y: f32, z: f32, f: impl FnOnce(Vec3) -> T) -> T {
        f(Vec3::new(x, y, z))
    }
    call(p.x, p.y, p.z, f)
}

impl Light {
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

    /// Fig. 24 at world point `p`.
    #[inline]
    fn evaluate<const FOG: bool, O: Occluder + ?Sized>(
        &self,
        p: Vec3,
        occ: &O,
    ) -> Option<Illumination> {
        if !self.enabled {
            return None;
        }
        // P1 = transform P to light's coords.
        let at = At {
            world: p,
            light: self.frame.to_local(p),
        };
        // atten = 1, color = 1; then each stage the light uses, in the
        // order of Fig. 24 (`compile::stages`): atten *= or color *= its
        // factor. Nothing arrives once either reaches 0.
        let mut through = Through::FULL;
        for stage in &self.stages {
            if through.stopped_by(stage.factor::<FOG, O>(&at, &self.frame, occ)) {
                return None;
            }
        }
        // output(color) = intensity * color * atten.
        let Through { atten, color } = through;
        let arriving = self.emission.color(atten, color);
        if self.emission.is_dark(arriving) {
            return None;
        }
        // output(rayDirection) = P (radial) or z (parallel); last, so that
        // the points the light does not reach skip its square root.
        let (to_light, distance) = self.rays.toward(p)?;
        Some(Illumination {
            color: arriving,
            ultraviolet: self.emission.ultraviolet(atten, color),
            to_light,
            distance,
        })
    }
}
