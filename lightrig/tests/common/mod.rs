//! Helpers shared by the light's test binaries (and its bench).
#![allow(dead_code)]

use glam::{Vec2, Vec3};
use lightrig::{
    ColorSpace, LightDesc, LightParams, Placement, Rays, ShadowDesc, ShadowMethod, TextureDesc,
    TextureKind, Wrap,
};

/// A `[[texture]]` table of `kind` with the format's defaults for an image
/// texture: intensity 1, black outside the window, unscaled, sharp, the
/// file's own color space, the light's frame.
pub fn texture(name: &str, kind: TextureKind) -> TextureDesc {
    TextureDesc {
        name: name.into(),
        kind,
        frame: None,
        intensity: 1.0,
        wrap: Wrap::Black,
        scale: Vec2::ONE,
        offset: Vec2::ZERO,
        near_blur: 0.0,
        far_blur: 0.0,
        near_depth: 0.0,
        far_depth: 10.0,
        color_space: ColorSpace::Auto,
    }
}

/// A light named `key` that lights every object, at `from` looking at `to`
/// with roll `up` (world space), otherwise `params`.
pub fn key_light(from: Vec3, to: Vec3, up: Vec3, params: LightParams) -> LightDesc {
    LightDesc {
        name: "key".into(),
        params: LightParams {
            placement: Placement::LookAt { from, to, up },
            ..params
        },
        ..LightDesc::default()
    }
}

/// A `[[shadow]]` table of `method` that every object casts into.
pub fn shadow(name: &str, method: ShadowMethod, density: f32, color: Vec3) -> ShadowDesc {
    ShadowDesc {
        name: name.into(),
        method,
        camera: None,
        density,
        color,
        include: vec!["*".into()],
        exclude: vec![],
    }
}

/// A depth map of `resolution`² texels read with one bilinear tap, a
/// constant bias of 0.01 and no slope bias.
pub fn map(resolution: u32) -> ShadowMethod {
    ShadowMethod::Map {
        resolution,
        blur: 0.0,
        samples: 1,
        bias: 0.01,
        slope_bias: 0.0,
        file: None,
        save: None,
    }
}

/// Distance falloff with exponent `alpha` (M = 3), beam exponent `beam`,
/// radial or parallel rays; the rest `LightParams`' defaults.
pub fn dropoff(alpha: f32, beam: f32, parallel: bool) -> LightParams {
    LightParams {
        falloff: alpha,
        max_intensity: Some(3.0),
        beam_distribution: beam,
        rays: if parallel {
            Rays::Parallel
        } else {
            Rays::Radial
        },
        ..LightParams::default()
    }
}
