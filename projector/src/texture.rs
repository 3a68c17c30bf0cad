//! Projected image textures: [`Texture`] (an image placed over (s, t)),
//! [`Blur`], and the two ways a light uses one, [`Cookie`] and [`Slide`].

use crate::error::TextureError;
use crate::frame::Frame;
use crate::mip::{Channel, ColorPick, MipImage, Pick, Wrap};
use glam::{Vec2, Vec3, Vec4};
use std::fmt;
use std::sync::Arc;

/// An image placed over a frame's texture coordinates: the image, a wrap
/// mode, and a scale and offset.
///
/// A projected point's (s, t) (see [`Projected::st`](crate::Projected))
/// becomes the image coordinate `uv = st · scale + offset` (componentwise)
/// before the lookup, so `scale = (2, 2)` tiles the image twice across the
/// window (with [`Wrap::Repeat`]) and `offset = (0.5, 0)` slides it half a
/// window toward the light's left. Filter widths are given in (s, t)
/// units, fractions of the window, and are multiplied by
/// `max(|scale.x|, |scale.y|)` into image units.
///
/// Where nothing projects (a point at or behind a perspective frame's
/// apex) the lookup is the value *outside* the image: 0 with
/// [`Wrap::Black`]; with [`Wrap::Clamp`] and [`Wrap::Repeat`], the edge
/// value, taken as the mean of the image's outermost ring of texels (a
/// point behind the apex lies in no particular direction outside).
#[derive(Clone, Debug)]
pub struct Texture {
    map: Arc<MipImage>,
    wrap: Wrap,
    scale: Vec2,
    offset: Vec2,
    width_scale: f32,
}

impl Texture {
    /// `map` over the window, unscaled, clamped at its edges.
    #[must_use]
    pub fn new(map: Arc<MipImage>) -> Self {
        Self {
            map,
            wrap: Wrap::Clamp,
            scale: Vec2::ONE,
            offset: Vec2::ZERO,
            width_scale: 1.0,
        }
    }

    /// This texture with another wrap mode (default [`Wrap::Clamp`]).
    #[must_use]
    pub fn with_wrap(mut self, wrap: Wrap) -> Self {
        self.wrap = wrap;
        self
    }

    /// This texture with `uv = st · scale + offset` using `scale`
    /// (dimensionless, default (1, 1); negative values mirror).
    ///
    /// # Errors
    /// A `scale` parameter error unless both components are finite and
    /// non-zero.
    pub fn with_scale(mut self, scale: Vec2) -> Result<Self, TextureError> {
        let ok = scale.is_finite() && scale.x != 0.0 && scale.y != 0.0;
        TextureError::check("scale", ok, "finite and non-zero", scale)?;
        self.scale = scale;
        self.width_scale = scale.abs().max_element();
        Ok(self)
    }

    /// This texture with `uv = st · scale + offset` using `offset` (image
    /// units: 1 = the image's width or height; default (0, 0)).
    ///
    /// # Errors
    /// An `offset` parameter error unless both components are finite.
    pub fn with_offset(mut self, offset: Vec2) -> Result<Self, TextureError> {
        TextureError::check("offset", offset.is_finite(), "finite", offset)?;
        self.offset = offset;
        Ok(self)
    }

    /// The image.
    #[must_use]
    pub fn map(&self) -> &Arc<MipImage> {
        &self.map
    }

    /// The wrap mode.
    #[must_use]
    pub fn wrap(&self) -> Wrap {
        self.wrap
    }

    /// The scale of `uv = st · scale + offset`.
    #[must_use]
    pub fn scale(&self) -> Vec2 {
        self.scale
    }

    /// The offset of `uv = st · scale + offset`.
    #[must_use]
    pub fn offset(&self) -> Vec2 {
        self.offset
    }

    /// The image coordinate of `st`: `st · scale + offset`.
    #[inline]
    #[must_use]
    pub fn uv(&self, st: Vec2) -> Vec2 {
        st * self.scale + self.offset
    }

    /// The (s, t) of image coordinate `uv`: the inverse of
    /// [`Texture::uv`].
    #[inline]
    #[must_use]
    pub fn st(&self, uv: Vec2) -> Vec2 {
        (uv - self.offset) / self.scale
    }

    /// The filtered color at `st` with filter width `width` in (s, t)
    /// units (>= 0; 0 is bilinear at mip level 0), as
    /// [`MipImage::sample`] returns it.
    #[inline]
    #[must_use]
    pub fn sample(&self, st: Vec2, width: f32) -> Vec4 {
        self.map
            .sample(self.uv(st), width * self.width_scale, self.wrap)
    }

    #[inline]
    fn sample_pick(&self, pick: Pick, st: Vec2, width: f32) -> f32 {
        self.map
            .sample_pick(pick, self.uv(st), width * self.width_scale, self.wrap)
    }

    #[inline]
    fn sample_color(&self, pick: ColorPick, st: Vec2, width: f32) -> Vec3 {
        self.map
            .sample_color(pick, self.uv(st), width * self.width_scale, self.wrap)
    }
}

/// A filter width that grows with projection distance, for an unfocused
/// projection (a television set's light on a wall): `near_blur` at
/// `near_depth` and closer, `far_blur` at `far_depth` and farther, linear
/// in depth between.
///
/// Widths are in (s, t) units (fractions of the window; 0 = sharp,
/// bilinear); depths are the frame's depth along its +Z axis
/// ([`Projected::depth`](crate::Projected), frame units). The default is
/// no blur.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Blur {
    near_blur: f32,
    near_depth: f32,
    far_blur: f32,
    far_depth: f32,
}

impl Blur {
    /// No blur at any depth.
    pub const NONE: Blur = Blur {
        near_blur: 0.0,
        near_depth: 0.0,
        far_blur: 0.0,
        far_depth: 0.0,
    };

    /// A blur from `near_blur` at `near_depth` to `far_blur` at
    /// `far_depth`.
    ///
    /// # Errors
    /// A parameter error unless the widths are finite and >= 0, the depths
    /// finite, and `near_depth <= far_depth`.
    pub fn new(
        near_blur: f32,
        near_depth: f32,
        far_blur: f32,
        far_depth: f32,
    ) -> Result<Self, TextureError> {
        for (name, w) in [("near_blur", near_blur), ("far_blur", far_blur)] {
            TextureError::check(name, w.is_finite() && w >= 0.0, "finite and >= 0", w)?;
        }
        for (name, d) in [("near_depth", near_depth), ("far_depth", far_depth)] {
            TextureError::check(name, d.is_finite(), "finite", d)?;
        }
        let ordered = near_depth <= far_depth;
        let expected = format_args!(">= near_depth ({near_depth})");
        TextureError::check("far_depth", ordered, expected, far_depth)?;
        Ok(Self {
            near_blur,
            near_depth,
            far_blur,
            far_depth,
        })
    }

    /// The same blur `width` at every depth.
    ///
    /// # Errors
    /// A `near_blur` parameter error unless `width` is finite and >= 0.
    pub fn constant(width: f32) -> Result<Self, TextureError> {
        Self::new(width, 0.0, width, 0.0)
    }

    /// The filter width at `depth` (a NaN depth gets `near_blur`).
    #[inline]
    #[must_use]
    pub fn width(&self, depth: f32) -> f32 {
        if depth >= self.far_depth && depth > self.near_depth {
            self.far_blur
        } else if depth > self.near_depth {
            let f = (depth - self.near_depth) / (self.far_depth - self.near_depth);
            self.near_blur + (self.far_blur - self.near_blur) * f
        } else {
            // At or before near_depth, or NaN.
            self.near_blur
        }
    }

    /// The width at `near_depth` and closer.
    #[must_use]
    pub fn near_blur(&self) -> f32 {
        self.near_blur
    }

    /// The depth up to which the width is `near_blur`.
    #[must_use]
    pub fn near_depth(&self) -> f32 {
        self.near_depth
    }

    /// The width at `far_depth` and farther.
    #[must_use]
    pub fn far_blur(&self) -> f32 {
        self.far_blur
    }

    /// The depth from which the width is `far_blur`.
    #[must_use]
    pub fn far_depth(&self) -> f32 {
        self.far_depth
    }
}

/// What a [`ProjectedImage`] makes of its image: a matte ([`Matte`], for a
/// [`Cookie`]) or a color filter ([`ColorFilter`], for a [`Slide`]). Sealed:
/// those two are all there is.
pub trait ImageUse: Clone + fmt::Debug + crate::sealed::Sealed {
    /// A lookup's value: the matte in [0, 1] (`f32`) or the color (`Vec3`).
    type Value: Copy + fmt::Debug;

    /// The value where nothing projects, for `texture`'s image and wrap
    /// mode (see [`Texture`]).
    fn outside(&self, texture: &Texture) -> Self::Value;
}

impl crate::sealed::Sealed for Matte {}
impl crate::sealed::Sealed for ColorFilter {}

/// A cookie's use of its image: one channel, clamped to [0, 1], optionally
/// inverted (see [`Cookie`]).
#[derive(Clone, Debug)]
pub struct Matte {
    channel: Channel,
    pick: Pick,
    invert: bool,
}

impl Matte {
    #[inline]
    fn of(&self, raw: f32) -> f32 {
        let v = raw.clamp(0.0, 1.0);
        if self.invert {
            1.0 - v
        } else {
            v
        }
    }
}

impl ImageUse for Matte {
    type Value = f32;

    fn outside(&self, texture: &Texture) -> f32 {
        self.of(texture.map.outside_pick(self.pick, texture.wrap))
    }
}

/// A slide's use of its image: its color, clamped to >= 0 (see [`Slide`]).
#[derive(Clone, Debug)]
pub struct ColorFilter {
    pick: ColorPick,
}

impl ImageUse for ColorFilter {
    type Value = Vec3;

    fn outside(&self, texture: &Texture) -> Vec3 {
        texture
            .map
            .outside_color(self.pick, texture.wrap)
            .max(Vec3::ZERO)
    }
}

/// An image projected from the light (or from a frame of its own) with a
/// strength and a blur that grows with distance: what a [`Cookie`] and a
/// [`Slide`] share, and so their builder methods and accessors. `U` says
/// what the image is used for ([`ImageUse`]).
///
/// Defaults: the light's frame, intensity 1, [`Wrap::Clamp`], scale (1, 1),
/// offset (0, 0), no blur.
#[derive(Clone, Debug)]
pub struct ProjectedImage<U: ImageUse> {
    texture: Texture,
    image_use: U,
    /// `image_use.outside(&texture)`, kept up to date by the builders.
    border: U::Value,
    frame: Option<Frame>,
    intensity: f32,
    blur: Blur,
}

/// A cookie (cucaloris): one channel of an image, projected from the
/// light (or from a frame of its own), that multiplies the light's
/// attenuation — alternate light shapes (the paper's Fig. 17) and fake
/// shadows of offscreen objects (Fig. 18).
///
/// At a world point P the matte value `v` is the filtered lookup of the
/// selected [`Channel`] at P's (s, t) through the cookie's frame, with the
/// [`Blur`] width at P's depth, clamped to [0, 1] and, with `invert`,
/// replaced by `1 − v`. The factor is `1 − intensity · (1 − v)`, in
/// [0, 1]: a white matte (or intensity 0) changes nothing, a black one
/// removes `intensity` of the light. Points that do not project get the
/// outside value of the [`Texture`].
///
/// Defaults: the light's frame, intensity 1, no invert, [`Wrap::Clamp`],
/// scale (1, 1), offset (0, 0), no blur.
pub type Cookie = ProjectedImage<Matte>;

/// A slide: a full-color image projected from the light (or from a frame
/// of its own) that filters the light's color — the slide projector of
/// the paper's Fig. 20; with a [`Blur`], the unfocused light of a
/// television set.
///
/// At a world point P the color `c` is the filtered lookup of the image's
/// `R G B` (or its gray channel) at P's (s, t) with the blur width at P's
/// depth, clamped to >= 0 (values above 1 from EXR files are kept). The
/// filter is `1 + intensity · (c − 1)` per channel: intensity mixes from
/// white (0) to the image (1). Points that do not project get the outside
/// value of the [`Texture`].
///
/// Defaults as for [`Cookie`].
pub type Slide = ProjectedImage<ColorFilter>;

impl<U: ImageUse> ProjectedImage<U> {
    fn with_use(map: Arc<MipImage>, image_use: U) -> Self {
        let texture = Texture::new(map);
        Self {
            border: image_use.outside(&texture),
            texture,
            image_use,
            frame: None,
            intensity: 1.0,
            blur: Blur::NONE,
        }
    }

    /// This image projected from `frame` instead of the light's frame (a
    /// "cheated" origin and direction).
    #[must_use]
    pub fn with_frame(mut self, frame: Frame) -> Self {
        self.frame = Some(frame);
        self
    }

    /// This image applied with strength `intensity`, in [0, 1] (default 1).
    ///
    /// # Errors
    /// An `intensity` parameter error outside [0, 1] (or NaN).
    pub fn with_intensity(mut self, intensity: f32) -> Result<Self, TextureError> {
        TextureError::check(
            "intensity",
            (0.0..=1.0).contains(&intensity),
            "in [0, 1]",
            intensity,
        )?;
        self.intensity = intensity;
        Ok(self)
    }

    /// This image with another wrap mode (see [`Texture::with_wrap`]).
    #[must_use]
    pub fn with_wrap(mut self, wrap: Wrap) -> Self {
        self.texture = self.texture.with_wrap(wrap);
        self.border = self.image_use.outside(&self.texture);
        self
    }

    /// This image with another scale (see [`Texture::with_scale`]).
    ///
    /// # Errors
    /// As [`Texture::with_scale`].
    pub fn with_scale(mut self, scale: Vec2) -> Result<Self, TextureError> {
        self.texture = self.texture.with_scale(scale)?;
        Ok(self)
    }

    /// This image with another offset (see [`Texture::with_offset`]).
    ///
    /// # Errors
    /// As [`Texture::with_offset`].
    pub fn with_offset(mut self, offset: Vec2) -> Result<Self, TextureError> {
        self.texture = self.texture.with_offset(offset)?;
        Ok(self)
    }

    /// This image blurred with distance (see [`Blur`]).
    #[must_use]
    pub fn with_blur(mut self, blur: Blur) -> Self {
        self.blur = blur;
        self
    }

    /// The value at the world point `p_world`: `lookup(st, width)` at its
    /// (s, t) and the blur width at its depth, through the image's own
    /// frame if it has one, else `light_frame`; the outside value where
    /// nothing projects.
    #[inline]
    fn at(
        &self,
        p_world: Vec3,
        light_frame: &Frame,
        lookup: impl FnOnce(Vec2, f32) -> U::Value,
    ) -> U::Value {
        let frame = self.frame.as_ref().unwrap_or(light_frame);
        match frame.project(p_world) {
            Some(q) => lookup(q.st, self.blur.width(q.depth)),
            None => self.border,
        }
    }

    /// The placed image.
    #[must_use]
    pub fn texture(&self) -> &Texture {
        &self.texture
    }

    /// The image's own frame, if it has one.
    #[must_use]
    pub fn frame(&self) -> Option<&Frame> {
        self.frame.as_ref()
    }

    /// The strength, in [0, 1].
    #[must_use]
    pub fn intensity(&self) -> f32 {
        self.intensity
    }

    /// The blur.
    #[must_use]
    pub fn blur(&self) -> Blur {
        self.blur
    }
}

impl ProjectedImage<Matte> {
    /// A cookie reading `channel` of `map`.
    ///
    /// # Errors
    /// [`TextureErrorKind::MissingChannel`](crate::TextureErrorKind::MissingChannel),
    /// naming the image's file, when `map` has no such channel.
    pub fn new(map: Arc<MipImage>, channel: Channel) -> Result<Self, TextureError> {
        let pick = map.pick(&channel)?;
        let matte = Matte {
            channel,
            pick,
            invert: false,
        };
        Ok(Self::with_use(map, matte))
    }

    /// This cookie with its matte inverted (`v` becomes `1 − v`).
    #[must_use]
    pub fn with_invert(mut self, invert: bool) -> Self {
        self.image_use.invert = invert;
        self.border = self.image_use.outside(&self.texture);
        self
    }

    /// The factor the cookie multiplies the light's attenuation by at the
    /// world point `p_world`, in [0, 1]; projected through the cookie's own
    /// frame if it has one, else `light_frame`.
    #[inline]
    #[must_use]
    pub fn factor(&self, p_world: Vec3, light_frame: &Frame) -> f32 {
        if self.intensity == 0.0 {
            return 1.0;
        }
        let v = self.at(p_world, light_frame, |st, width| self.value(st, width));
        1.0 - self.intensity * (1.0 - v)
    }

    /// The matte value `v` in [0, 1] (after channel selection, clamping
    /// and invert; before intensity) at `st` with filter width `width` in
    /// (s, t) units.
    #[inline]
    #[must_use]
    pub fn value(&self, st: Vec2, width: f32) -> f32 {
        let m = &self.image_use;
        m.of(self.texture.sample_pick(m.pick, st, width))
    }

    /// The matte value where nothing projects (see [`Texture`]).
    #[must_use]
    pub fn outside_value(&self) -> f32 {
        self.border
    }

    /// The channel read.
    #[must_use]
    pub fn channel(&self) -> &Channel {
        &self.image_use.channel
    }

    /// Whether the matte is inverted.
    #[must_use]
    pub fn invert(&self) -> bool {
        self.image_use.invert
    }
}

impl ProjectedImage<ColorFilter> {
    /// A slide of `map`'s color.
    ///
    /// # Errors
    /// [`TextureErrorKind::MissingChannel`](crate::TextureErrorKind::MissingChannel)
    /// when `map` has neither `R G B` nor `Y` nor a single channel other
    /// than `A`.
    pub fn new(map: Arc<MipImage>) -> Result<Self, TextureError> {
        let pick = map.color_pick()?;
        Ok(Self::with_use(map, ColorFilter { pick }))
    }

    /// The filter the slide multiplies the light's color by at `p_world`
    /// (each channel >= 0); projected through the slide's own frame if it
    /// has one, else `light_frame`.
    #[inline]
    #[must_use]
    pub fn filter(&self, p_world: Vec3, light_frame: &Frame) -> Vec3 {
        if self.intensity == 0.0 {
            return Vec3::ONE;
        }
        let c = self.at(p_world, light_frame, |st, width| self.color(st, width));
        Vec3::ONE + (c - Vec3::ONE) * self.intensity
    }

    /// The image color `c` (>= 0, before intensity) at `st` with filter
    /// width `width` in (s, t) units.
    #[inline]
    #[must_use]
    pub fn color(&self, st: Vec2, width: f32) -> Vec3 {
        self.texture
            .sample_color(self.image_use.pick, st, width)
            .max(Vec3::ZERO)
    }

    /// The color where nothing projects (see [`Texture`]).
    #[must_use]
    pub fn outside_color(&self) -> Vec3 {
        self.border
    }
}
