//! RenderMan's `plastic` surface, one light at a time, plus fluorescence.
//!
//! # The formula
//! For a surface point with unit normal N (face-forwarded toward the viewer),
//! unit direction V toward the viewer, and for each light selected for the
//! object that delivers color `Cl` from unit direction `L` (toward the
//! light), with the light's effect scales `a`, `d`, `s`:
//!
//! ```text
//! ambient   = a · Cl
//! diffuse   = d · Cl · max(0, N·L)
//! specular  = s · Cl · max(0, N·H)^(1/roughness)   when N·L > 0, else 0;   H = normalize(L + V)
//! glow      = fluorescence · d · UV · max(0, N·L)                            (UV: the light's ultraviolet channel)
//! light's share of Ci = Cs · (Ka · ambient + Kd · diffuse) + specularcolor · Ks · specular + glow
//! ```
//!
//! and `Ci` is the sum of the shares over the lights. This is RenderMan's
//! `plastic`, `Ci = Cs·(Ka·ambient() + Kd·diffuse(Nf)) + specularcolor·Ks·
//! specular(Nf, V, roughness)`, with `specular()` as the RenderMan Interface
//! specification defines it (the Blinn-style lobe `pow(max(0, N·H),
//! 1/roughness)`, summed over lights in the hemisphere around N), except that
//! each light's ambient, diffuse and specular parts are scaled by its effect
//! scales (the paper's section 2.7) and any light may contribute ambient.
//! The fluorescent glow (section 2.7's "blue glow of the white shirt")
//! responds to the ultraviolet channel as diffuse light does, cosine-weighted
//! and scaled by the light's diffuse scale, and is emitted in the material's
//! `fluorescence` color regardless of `Cs`.
//!
//! # Reacting to specific lights
//! "An identifier for each light source so that surfaces can react
//! differently to specific lights" (section 2.7): a material's
//! [`LightResponse`] (the `[[material]]` keys `light_gain`, `light_tint`,
//! `only_light_ids`) multiplies the whole share of each light by the factor
//! of that light's `id`,
//!
//! ```text
//! light's share of Ci = response(id) · (the share above)     response(id) = gain(id) · tint(id), or 0
//! ```
//!
//! which is zero for a light that `only_light_ids` leaves out. The share is
//! linear in the light, so a gain of 0.5 for id 2 halves exactly what the
//! lights with id 2 contribute to the surface. Because every term belongs to
//! exactly one light, the per-light layers of the output sum to the beauty.
//!
//! # Radiometric convention
//! RenderMan's, with no 1/π anywhere: a white (`Cs = 1`) `Kd = 1` surface
//! facing a light that delivers `Cl = 1` (intensity 1 at the canonical
//! distance, color white) shades to exactly 1.0.

use glam::Vec3;
use lightrig::{Illumination, Light};
use rig::{LightResponse, MaterialDesc};

/// A material ready for shading (see the module doc for the formula).
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// `Cs`, linear RGB.
    pub color: Vec3,
    /// `Ka`.
    pub ka: f32,
    /// `Kd`.
    pub kd: f32,
    /// `Ks`.
    pub ks: f32,
    /// The specular exponent, 1 / roughness.
    pub exponent: f32,
    /// `specularcolor`, linear RGB.
    pub specular_color: Vec3,
    /// Color emitted per unit of cosine-weighted incident ultraviolet.
    pub fluorescence: Vec3,
    /// The reaction to specific lights by id; `None` for the same reaction
    /// to every light (the factor 1, and no work per light).
    pub light_response: Option<Box<LightResponse>>,
}

impl Material {
    /// From a `[[material]]` table. A roughness of 0 or below (which the
    /// `.rig` reader rejects) is treated as the smallest positive float.
    #[must_use]
    pub fn from_desc(desc: &MaterialDesc) -> Self {
        Self {
            color: desc.color,
            ka: desc.ka,
            kd: desc.kd,
            ks: desc.ks,
            exponent: 1.0 / desc.roughness.max(f32::MIN_POSITIVE),
            specular_color: desc.specular_color,
            fluorescence: desc.fluorescence,
            light_response: (!desc.light_response.is_identity())
                .then(|| Box::new(desc.light_response.clone())),
        }
    }

    /// The default material ([`MaterialDesc::default`]) with color `color`.
    #[must_use]
    pub fn default_with_color(color: Vec3) -> Self {
        Self {
            color,
            ..Self::from_desc(&MaterialDesc::default())
        }
    }

    /// The factor on the share of a light with id `id` (linear RGB, each
    /// >= 0): [`LightResponse::factor`], or 1 without a response.
    #[inline]
    #[must_use]
    pub fn response(&self, id: i64) -> Vec3 {
        self.light_response
            .as_ref()
            .map_or(Vec3::ONE, |r| r.factor(id))
    }

    /// This light's share of the color leaving the surface (the module
    /// doc's formula, with the material's response to the light's `id`).
    /// `n` and `v` are unit vectors, `n` face-forwarded so that
    /// `n · v >= 0`.
    #[inline]
    #[must_use]
    pub fn shade(&self, light: &Light, illumination: &Illumination, n: Vec3, v: Vec3) -> Vec3 {
        match &self.light_response {
            None => self.plastic(light, illumination, n, v),
            Some(r) => {
                let factor = r.factor(light.id);
                if factor == Vec3::ZERO {
                    return Vec3::ZERO;
                }
                factor * self.plastic(light, illumination, n, v)
            }
        }
    }

    /// The share without the response to the light's id.
    #[inline]
    fn plastic(&self, light: &Light, illumination: &Illumination, n: Vec3, v: Vec3) -> Vec3 {
        let cl = illumination.color;
        let l = illumination.to_light;
        let n_dot_l = n.dot(l);
        let cos = n_dot_l.max(0.0);
        let ambient = light.ambient * cl;
        let diffuse = light.diffuse * cos * cl;
        let mut c = self.color * (self.ka * ambient + self.kd * diffuse);
        if self.ks > 0.0 && light.specular > 0.0 && n_dot_l > 0.0 {
            let h = (l + v).normalize_or_zero();
            let lobe = n.dot(h).max(0.0).powf(self.exponent);
            c += self.specular_color * (self.ks * light.specular * lobe) * cl;
        }
        if illumination.ultraviolet > 0.0 && self.fluorescence != Vec3::ZERO {
            c += self.fluorescence * (light.diffuse * illumination.ultraviolet * cos);
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lightrig::{LightDesc, LightParams, Placement};

    fn light(ambient: f32, diffuse: f32, specular: f32) -> Light {
        let desc = LightDesc {
            name: "l".into(),
            enabled: true,
            params: LightParams {
                placement: Placement::LookAt {
                    from: Vec3::new(0.0, 1.0, 0.0),
                    to: Vec3::ZERO,
                    up: Vec3::Z,
                },
                ambient,
                diffuse,
                specular,
                ..LightParams::default()
            },
            blockers: vec![],
            include: vec!["*".into()],
            exclude: vec![],
            ..LightDesc::default()
        };
        Light::compile(&desc, &[]).unwrap()
    }

    fn illum(to_light: Vec3, color: Vec3, ultraviolet: f32) -> Illumination {
        Illumination {
            color,
            ultraviolet,
            to_light: to_light.normalize(),
            distance: 1.0,
        }
    }

    #[test]
    fn white_kd1_facing_a_unit_light_is_one() {
        let m = Material {
            color: Vec3::ONE,
            ka: 1.0,
            kd: 1.0,
            ks: 0.0,
            exponent: 10.0,
            specular_color: Vec3::ONE,
            fluorescence: Vec3::ZERO,
            light_response: None,
        };
        let c = m.shade(
            &light(0.0, 1.0, 1.0),
            &illum(Vec3::Y, Vec3::ONE, 0.0),
            Vec3::Y,
            Vec3::Y,
        );
        assert_eq!(c, Vec3::ONE);
        // Lambert: at 60 degrees, half.
        let c = m.shade(
            &light(0.0, 1.0, 1.0),
            &illum(Vec3::new(3f32.sqrt(), 1.0, 0.0), Vec3::ONE, 0.0),
            Vec3::Y,
            Vec3::Y,
        );
        assert!((c - Vec3::splat(0.5)).abs().max_element() < 1e-6);
    }

    #[test]
    fn effect_scales_and_terms() {
        let m = Material {
            color: Vec3::new(0.5, 0.25, 1.0),
            ka: 0.5,
            kd: 0.8,
            ks: 0.5,
            exponent: 4.0,
            specular_color: Vec3::new(1.0, 0.0, 0.0),
            fluorescence: Vec3::new(0.0, 0.0, 2.0),
            light_response: None,
        };
        let l = illum(Vec3::new(1.0, 1.0, 0.0), Vec3::splat(2.0), 0.5);
        let n = Vec3::Y;
        let v = Vec3::new(-1.0, 1.0, 0.0).normalize();
        // Mirror direction: H = N, lobe = 1.
        let c = m.shade(&light(0.2, 0.5, 3.0), &l, n, v);
        let cos = 0.5f32.sqrt();
        let expected = m.color * (0.5 * 0.2 * 2.0 + 0.8 * 0.5 * 2.0 * cos)
            + Vec3::new(1.0, 0.0, 0.0) * (0.5 * 3.0 * 2.0)
            + Vec3::new(0.0, 0.0, 2.0) * (0.5 * 0.5 * cos);
        assert!(
            (c - expected).abs().max_element() < 1e-5,
            "{c} vs {expected}"
        );
        // From behind: only ambient remains.
        let c = m.shade(&light(0.2, 0.5, 3.0), &l, -n, -v);
        assert!((c - m.color * (0.5 * 0.2 * 2.0)).abs().max_element() < 1e-6);
    }
}
