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
//!
//! # In lanes
//! [`Material::shade_lanes`] shades [`LANES`] points under one light at
//! once, from what [`Light::illuminate_lanes`] delivers there: the same
//! bits per point as [`Material::shade`], with the dot products, the
//! ambient and diffuse terms, the half vector and its normalization, the
//! glow and the response factor in SIMD registers (`wide::f32x8`) and only
//! the specular lobe's `powf` per lane (for the lanes that have a lobe).

use glam::Vec3;
use lightrig::{Illumination, IlluminationLanes, Light};
use rig::{LightResponse, MaterialDesc};
use wide::{f32x8, CmpGt, CmpLt};

/// The number of points [`Material::shade_lanes`] shades together: the
/// lanes of [`Light::illuminate_lanes`] ([`lightrig::LANES`]).
pub const LANES: usize = lightrig::LANES;

/// A bit per lane, lane `i` at bit `i`.
const ALL: u32 = (1 << LANES) - 1;

// `lane_mask` builds the eight lanes from two nibbles.
const _: () = assert!(LANES == 8);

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

    /// [`Material::shade`] at [`LANES`] points under one light at once.
    ///
    /// Lane `i` is shaded when bit `i` is set both in `mask` and in
    /// `illumination.lit` (the lanes `light` reaches); its inputs are
    /// `illumination`'s lane `i` ([`IlluminationLanes::get`]), the unit
    /// shading normal `(n[0][i], n[1][i], n[2][i])`, face-forwarded so that
    /// it faces the viewer, and the unit vector toward the viewer `(v[0][i],
    /// v[1][i], v[2][i])` (world space, both). The result is the light's
    /// share of the color leaving each point, linear RGB per channel then
    /// lane (`out[c][i]`, on the scale of [`Illumination::color`]): for a
    /// shaded lane exactly the bits of [`Material::shade`] there (any NaN
    /// for a NaN), and `0.0` in every other lane. A response of zero to
    /// `light.id` ([`Material::response`]) makes every lane `0.0`. Bits of
    /// `mask` from [`LANES`] up are ignored.
    ///
    /// The lanes do [`Material::shade`]'s operations in its order (no
    /// fused multiply-add, as Rust never contracts), and its `powf` per
    /// lane that has a specular lobe; its `max(0.0)` gives `+0.0` for
    /// `-0.0` and NaN, as it compiles on x86-64 (property-tested against
    /// [`Material::shade`] in `tests/shade_lanes.rs`, in both builds). On
    /// x86-64 a copy compiled for AVX2 is chosen at run time when the
    /// processor has it (the same arithmetic either way).
    #[must_use]
    pub fn shade_lanes(
        &self,
        light: &Light,
        illumination: &IlluminationLanes,
        mask: u32,
        n: &[[f32; LANES]; 3],
        v: &[[f32; LANES]; 3],
    ) -> [[f32; LANES]; 3] {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2 (checked just above).
            return unsafe { self.shade_lanes_avx2(light, illumination, mask, n, v) };
        }
        self.lanes(light, illumination, mask, n, v)
    }

    /// [`Material::shade_lanes`] compiled for the baseline instruction set
    /// only, whatever the processor (for tests of that build).
    #[doc(hidden)]
    #[must_use]
    pub fn shade_lanes_portable(
        &self,
        light: &Light,
        illumination: &IlluminationLanes,
        mask: u32,
        n: &[[f32; LANES]; 3],
        v: &[[f32; LANES]; 3],
    ) -> [[f32; LANES]; 3] {
        self.lanes(light, illumination, mask, n, v)
    }

    /// The fluorescent glow alone at [`LANES`] points under one light, for
    /// a renderer that keeps the glow apart from the rest of the share (it
    /// scales with the light's ultraviolet, the rest with its color):
    /// `response(id) · (fluorescence · ((d · UV) · max(0, N·L)))` per
    /// channel then lane, for the lanes set in both `mask` and
    /// `illumination.lit` whose ultraviolet is above 0, and `0.0`
    /// elsewhere (every lane without fluorescence). `n` as for
    /// [`Material::shade_lanes`].
    #[must_use]
    pub fn glow_lanes(
        &self,
        light: &Light,
        il: &IlluminationLanes,
        mask: u32,
        n: &[[f32; LANES]; 3],
    ) -> [[f32; LANES]; 3] {
        let zero = [[0.0; LANES]; 3];
        let shaded = mask & il.lit & ALL;
        if shaded == 0 || self.fluorescence == Vec3::ZERO {
            return zero;
        }
        let factor = self.response(light.id);
        if factor == Vec3::ZERO {
            return zero;
        }
        let splat = f32x8::splat;
        let [nx, ny, nz] = n.map(f32x8::new);
        let [lx, ly, lz] = il.to_light.map(f32x8::new);
        let cos = max_zero(nx * lx + ny * ly + nz * lz);
        let uv = f32x8::new(il.ultraviolet);
        let glowing = lane_mask(shaded) & uv.cmp_gt(f32x8::ZERO);
        let g = splat(light.diffuse) * uv * cos;
        let (fl, f) = (self.fluorescence.to_array(), factor.to_array());
        std::array::from_fn(|k| {
            glowing
                .blend(splat(f[k]) * (splat(fl[k]) * g), f32x8::ZERO)
                .to_array()
        })
    }

    /// This material without its fluorescence (the rest of the share, for
    /// [`Material::glow_lanes`]'s renderer).
    #[must_use]
    pub fn without_glow(&self) -> Self {
        Self {
            fluorescence: Vec3::ZERO,
            ..self.clone()
        }
    }

    /// [`Material::lanes`] compiled for AVX2.
    ///
    /// # Safety
    /// The processor must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn shade_lanes_avx2(
        &self,
        light: &Light,
        illumination: &IlluminationLanes,
        mask: u32,
        n: &[[f32; LANES]; 3],
        v: &[[f32; LANES]; 3],
    ) -> [[f32; LANES]; 3] {
        self.lanes(light, illumination, mask, n, v)
    }

    /// [`Material::shade`] in every lane: [`Material::plastic`]'s
    /// operations in its order, lane by lane in SIMD registers; where the
    /// scalar code skips a term (no lobe, no ultraviolet) the lane keeps
    /// its value unchanged (adding a zero could flip the sign of a zero).
    #[inline(always)]
    fn lanes(
        &self,
        light: &Light,
        il: &IlluminationLanes,
        mask: u32,
        n: &[[f32; LANES]; 3],
        v: &[[f32; LANES]; 3],
    ) -> [[f32; LANES]; 3] {
        let zero = [[0.0; LANES]; 3];
        let shaded = mask & il.lit & ALL;
        if shaded == 0 {
            return zero;
        }
        let factor = match &self.light_response {
            None => None,
            Some(r) => {
                let factor = r.factor(light.id);
                if factor == Vec3::ZERO {
                    return zero;
                }
                Some(factor)
            }
        };
        let splat = f32x8::splat;
        let live = lane_mask(shaded);
        let [nx, ny, nz] = n.map(f32x8::new);
        let [lx, ly, lz] = il.to_light.map(f32x8::new);
        let cl = il.color.map(f32x8::new);
        let n_dot_l = nx * lx + ny * ly + nz * lz;
        let cos = max_zero(n_dot_l);
        // c = Cs · (Ka · a·Cl + Kd · (d·cos)·Cl)
        let (la, dcos) = (splat(light.ambient), splat(light.diffuse) * cos);
        let (ka, kd) = (splat(self.ka), splat(self.kd));
        let cs = self.color.to_array();
        let mut c: [f32x8; 3] =
            std::array::from_fn(|k| splat(cs[k]) * (ka * (la * cl[k]) + kd * (dcos * cl[k])));
        if self.ks > 0.0 && light.specular > 0.0 {
            let lobed = live & n_dot_l.cmp_gt(f32x8::ZERO);
            let bits = lobed.move_mask() as u32;
            if bits != 0 {
                // H = normalize_or_zero(L + V).
                let [vx, vy, vz] = v.map(f32x8::new);
                let (hx, hy, hz) = (lx + vx, ly + vy, lz + vz);
                let rcp = f32x8::ONE / (hx * hx + hy * hy + hz * hz).sqrt();
                let ok = rcp.cmp_gt(f32x8::ZERO) & rcp.cmp_lt(splat(f32::INFINITY));
                let (hx, hy, hz) = (
                    ok.blend(hx * rcp, f32x8::ZERO),
                    ok.blend(hy * rcp, f32x8::ZERO),
                    ok.blend(hz * rcp, f32x8::ZERO),
                );
                let base = max_zero(nx * hx + ny * hy + nz * hz).to_array();
                let mut lobe = [0.0f32; LANES];
                for i in lanes_of(bits) {
                    lobe[i] = base[i].powf(self.exponent);
                }
                // += specularcolor · ((Ks · s) · lobe) · Cl
                let s = splat(self.ks * light.specular) * f32x8::new(lobe);
                let sc = self.specular_color.to_array();
                for k in 0..3 {
                    c[k] = lobed.blend(c[k] + splat(sc[k]) * s * cl[k], c[k]);
                }
            }
        }
        if self.fluorescence != Vec3::ZERO {
            let uv = f32x8::new(il.ultraviolet);
            let glowing = live & uv.cmp_gt(f32x8::ZERO);
            if glowing.any() {
                // += fluorescence · ((d · UV) · cos)
                let g = splat(light.diffuse) * uv * cos;
                let fl = self.fluorescence.to_array();
                for (k, c) in c.iter_mut().enumerate() {
                    *c = glowing.blend(*c + splat(fl[k]) * g, *c);
                }
            }
        }
        if let Some(f) = factor {
            let f = f.to_array();
            for (k, c) in c.iter_mut().enumerate() {
                *c = splat(f[k]) * *c;
            }
        }
        c.map(|c| live.blend(c, f32x8::ZERO).to_array())
    }
}

/// `x.max(0.0)` (`f32::max` with a literal zero) in each lane, as it
/// compiles on x86-64 (`maxss(x, 0)`): `x` when `x > 0`, else `+0.0`, so
/// NaN and `-0.0` give `+0.0`. `f32::max` leaves the sign of a zero result
/// open, so this is checked against it in this module and through
/// [`Material::shade`] in `tests/shade_lanes.rs`.
#[inline(always)]
fn max_zero(x: f32x8) -> f32x8 {
    x.cmp_gt(f32x8::ZERO).blend(x, f32x8::ZERO)
}

/// All bits set, as an `f32` lane of a mask.
const TRUE: f32 = f32::from_bits(u32::MAX);

/// The lane masks of the 16 values of a nibble (bit `i` for lane `i`).
const NIBBLE: [[f32; 4]; 16] = {
    let mut t = [[0.0; 4]; 16];
    let mut b = 0;
    while b < 16 {
        let mut i = 0;
        while i < 4 {
            if b >> i & 1 == 1 {
                t[b][i] = TRUE;
            }
            i += 1;
        }
        b += 1;
    }
    t
};

/// The lane mask (all bits set in lane `i` when bit `i` of `bits` is) of
/// the low [`LANES`] bits of `bits`.
#[inline(always)]
fn lane_mask(bits: u32) -> f32x8 {
    let lo = NIBBLE[(bits & 15) as usize];
    let hi = NIBBLE[(bits >> 4 & 15) as usize];
    f32x8::new([lo[0], lo[1], lo[2], lo[3], hi[0], hi[1], hi[2], hi[3]])
}

/// The lanes whose bit is set in `bits`, in order.
#[inline(always)]
fn lanes_of(bits: u32) -> impl Iterator<Item = usize> {
    let mut bits = bits & ALL;
    std::iter::from_fn(move || {
        (bits != 0).then(|| {
            let i = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            i
        })
    })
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

    /// The lanes' `max(x, 0)` is `f32::max`'s, NaN and signed zeros
    /// included, on values the optimizer cannot see.
    #[test]
    fn max_zero_is_f32_max() {
        let values = [
            f32::NAN,
            -f32::NAN,
            -0.0,
            0.0,
            -1.0,
            1.0,
            f32::from_bits(1),
            -f32::from_bits(1),
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            f32::MAX,
            f32::MIN,
            0.5,
            -0.5,
        ];
        for chunk in values.chunks(LANES) {
            let x: [f32; LANES] = std::hint::black_box(std::array::from_fn(|i| chunk[i]));
            let m = max_zero(f32x8::new(x)).to_array();
            for (x, m) in x.iter().zip(m) {
                // With the literal `0.0` of `plastic` (LLVM then uses
                // `maxss(x, 0)`; with a zero it cannot see, `-0.0` stays
                // `-0.0`: `f32::max` leaves the sign of a zero open).
                let scalar = std::hint::black_box(*x).max(0.0);
                assert_eq!(scalar.to_bits(), m.to_bits(), "{x}");
            }
        }
    }

    /// Each lane mask sets exactly the lanes of its bits.
    #[test]
    fn lane_masks() {
        for bits in 0..=ALL {
            let m = lane_mask(bits).to_array();
            for (i, m) in m.iter().enumerate() {
                let set = bits >> i & 1 == 1;
                assert_eq!(
                    m.to_bits(),
                    if set { u32::MAX } else { 0 },
                    "{bits:#b} lane {i}"
                );
            }
            assert_eq!(lanes_of(bits).fold(0, |b, i| b | 1 << i), bits);
        }
    }
}
