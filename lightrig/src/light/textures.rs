//! Textures projected through the light (Fig. 24: "Apply cookies", "Apply
//! slide filters", "Apply noise"; section 2.4): a [`Cookie`] multiplies the
//! attenuation, a [`Slide`] filters the color, a [`Noise`] modifies either,
//! each through the light's frame or one of its own (a cheated origin and
//! direction).

use crate::params::{TextureDesc, TextureKind};
use crate::resources::{frame_of, Resources};
use glam::Vec3;
use projector::{Blur, Cookie, Frame, ImageUse, Noise, ProjectedImage, Slide, TextureError};

/// One compiled texture.
pub(super) enum Texture {
    /// A cookie: multiplies the attenuation.
    Cookie(Box<Cookie>),
    /// A slide: filters the color.
    Slide(Box<Slide>),
    /// Noise, mixed in by its texture's `intensity` in [0, 1].
    Noise(Box<Noise>, f32),
}

/// The texture `td` describes, projected through `light` (the light's
/// window frame) unless it has a frame of its own, its image loaded
/// through `res`'s cache.
///
/// # Errors
/// A message when a parameter is out of range or the image cannot be
/// loaded (it names the file).
pub(super) fn texture(
    td: &TextureDesc,
    light: &Frame,
    res: &Resources<'_>,
) -> Result<Texture, String> {
    let own = td.frame.as_ref().map(|f| frame_of(f, light)).transpose()?;
    let blur = Blur::new(td.near_blur, td.near_depth, td.far_blur, td.far_depth)
        .map_err(|e| e.to_string())?;
    let load = |file: &std::path::Path| {
        let cache = res
            .images
            .ok_or_else(|| format!("cannot load {}: no image cache", file.display()))?;
        cache.load(file, td.color_space).map_err(|e| e.to_string())
    };
    let e = |e: TextureError| e.to_string();
    Ok(match &td.kind {
        TextureKind::Cookie {
            file,
            channel,
            invert,
        } => {
            let cookie = Cookie::new(load(file)?, channel.clone()).map_err(e)?;
            let cookie = cookie.with_invert(*invert);
            Texture::Cookie(Box::new(placed(cookie, td, blur, own).map_err(e)?))
        }
        TextureKind::Slide { file } => {
            let slide = Slide::new(load(file)?).map_err(e)?;
            Texture::Slide(Box::new(placed(slide, td, blur, own).map_err(e)?))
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
            Texture::Noise(Box::new(n), td.intensity.clamp(0.0, 1.0))
        }
    })
}

/// `image` with `td`'s intensity, wrap, scale and offset, `blur`, and its
/// own frame `own` if it has one: what a cookie and a slide share.
fn placed<U: ImageUse>(
    image: ProjectedImage<U>,
    td: &TextureDesc,
    blur: Blur,
    own: Option<Frame>,
) -> Result<ProjectedImage<U>, TextureError> {
    let image = image
        .with_intensity(td.intensity)?
        .with_wrap(td.wrap)
        .with_scale(td.scale)?
        .with_offset(td.offset)?
        .with_blur(blur);
    Ok(match own {
        Some(f) => image.with_frame(f),
        None => image,
    })
}

/// A noise factor mixed toward 1 by `intensity` in [0, 1].
#[inline]
pub(super) fn mix(f: Vec3, intensity: f32) -> Vec3 {
    Vec3::ONE + intensity * (f - Vec3::ONE)
}
