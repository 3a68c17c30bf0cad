//! [`MipImage`]: a linear float image with a mip pyramid, and its filtered
//! lookup; [`Wrap`] and [`Channel`].

use crate::error::{TextureError, TextureErrorKind};
use crate::limits::MAX_SAMPLES;
use glam::{Vec2, Vec4};
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// Rec. 709 luminance weights of linear R and B (G's is 1 − both).
const LUMA_R: f32 = 0.2126;
const LUMA_B: f32 = 0.0722;

/// What a lookup returns outside the image, in texture coordinates
/// `uv` (after a texture's scale and offset, see
/// [`Texture`](crate::Texture)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// The edge texels extend outward forever (the default).
    #[default]
    Clamp,
    /// The image tiles the plane with period 1 in u and v.
    Repeat,
    /// Every channel is 0 outside the image (filters fade to 0 across the
    /// edge).
    Black,
}

/// Which channel of an image a cookie reads as its matte.
///
/// Resolved by name against the image's channels (PNG/JPEG images have
/// `Y` or `R, G, B`, plus `A` when they carry alpha; EXR channels keep
/// their names):
/// - `R`, `G`, `B`: the channel of that name; in a gray image (one channel
///   `Y`, or a single channel of any name) the gray channel.
/// - `A`: the channel `A`; an image without one is an error.
/// - `Luminance`: Rec. 709 luminance 0.2126 R + 0.7152 G + 0.0722 B of the
///   linear channels; else the channel `Y`; else a single channel.
/// - `Named(name)`: the channel with exactly that name (EXR names such as
///   `leaf.mask`).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Red.
    R,
    /// Green.
    G,
    /// Blue.
    B,
    /// Alpha.
    A,
    /// Linear luminance (the default).
    #[default]
    Luminance,
    /// A channel by its exact name.
    Named(String),
}

impl fmt::Display for Channel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Channel::R => "R",
            Channel::G => "G",
            Channel::B => "B",
            Channel::A => "A",
            Channel::Luminance => "luminance",
            Channel::Named(n) => n,
        })
    }
}

impl FromStr for Channel {
    type Err = std::convert::Infallible;

    /// `r`, `g`, `b`, `a` (either case) and `luminance` name the built-in
    /// selections; anything else is [`Channel::Named`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match s {
            "R" | "r" => Channel::R,
            "G" | "g" => Channel::G,
            "B" | "b" => Channel::B,
            "A" | "a" => Channel::A,
            "luminance" => Channel::Luminance,
            other => Channel::Named(other.to_owned()),
        })
    }
}

/// A resolved single-channel selection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Pick {
    /// One stored channel.
    One(usize),
    /// Luminance of three stored channels (R, G, B).
    Luma([usize; 3]),
}

/// A resolved color selection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ColorPick {
    /// One stored channel, used for R, G and B.
    Gray(usize),
    /// Three stored channels.
    Rgb([usize; 3]),
}

/// Per-channel statistics of mip level 0.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Stats {
    min: f32,
    max: f32,
    /// Mean of the outermost ring of texels.
    border: f32,
}

/// One level of the pyramid, interleaved, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
struct Level {
    width: usize,
    height: usize,
    data: Vec<f32>,
}

/// A linear float image with named channels and a mip pyramid, ready for
/// filtered lookups at any blur width in constant time.
///
/// This is the crate's image type: built from pixels
/// ([`MipImage::from_pixels`]) or loaded from a PNG, JPEG or EXR file
/// ([`MipImage::load`], or shared through an
/// [`ImageCache`](crate::ImageCache)). PNG and JPEG images have 1 to 4
/// channels (`Y`, `Y A`, `R G B`, `R G B A`); EXR images any number, by
/// name.
///
/// # Why mipmaps and not summed-area tables
/// Both give a lookup whose cost does not grow with the blur width.
/// Trilinear mipmapping (bilinear lookups in the two levels that bracket
/// the width, blended) reads 8 texels per channel, stores `f32` at 4/3 of
/// the image (5.3 bytes a sample), and its width-0 lookup is plain
/// bilinear. A summed-area table gives an exact box blur with 4 reads
/// (16 with bilinear corners), but its entries grow to width × height ×
/// max: for a 512² image of values up to 1 they reach 2<sup>18</sup>, where
/// an `f32` is only good to 2<sup>−6</sup>, and a narrow box divides that
/// error by its small area — several 8-bit levels for a one-texel box. It
/// needs `f64` (8 bytes a sample, and more for larger images), plus a
/// separate bilinear path for small widths. The blur of an unfocused
/// projection need not be an exact box, so the pyramid wins.
///
/// # Invariants
/// Width and height are > 0; there is at least one channel, names are
/// unique and non-empty; every sample is finite (non-finite input samples
/// are stored as 0). Level *k + 1* is a box-filtered reduction of level
/// *k* to `max(1, size / 2)` in each dimension (an exact area average for
/// odd sizes too), down to 1 × 1; each level covers the whole unit square.
///
/// # Lookups
/// Texture coordinates `uv` run over [0, 1]² across the image: u to the
/// right, v **up**, so image row 0 is at v = 1 (as in the crate's
/// conventions). A filter `width` is in the same units (1 = the whole
/// image); the level is `log2(width × max(width_px, height_px))`, so a
/// width of one texel or less is bilinear at level 0. Every lookup is
/// clamped to the channel's `[min, max]` over the image (extended to 0
/// for [`Wrap::Black`]), which filtering can only leave through rounding:
/// a constant image looks up exactly as that constant.
#[derive(Clone, Debug, PartialEq)]
pub struct MipImage {
    channels: Vec<String>,
    levels: Vec<Level>,
    stats: Vec<Stats>,
    max_dim: f32,
    color: (ColorPick, Option<usize>),
    path: Option<PathBuf>,
}

impl MipImage {
    /// An image from interleaved pixels: `data[(row · width + column) ·
    /// channels.len() + channel]`, row 0 at the top, linear values.
    /// Non-finite samples are stored as 0.
    ///
    /// # Errors
    /// [`TextureErrorKind::Empty`] for a zero width or height,
    /// [`TextureErrorKind::BadChannels`] for no channels or empty or
    /// duplicate names, [`TextureErrorKind::PixelCount`] when `data` has
    /// the wrong length, [`TextureErrorKind::TooLarge`] beyond
    /// [`MAX_SAMPLES`].
    pub fn from_pixels<S: AsRef<str>>(
        width: usize,
        height: usize,
        channels: &[S],
        mut data: Vec<f32>,
    ) -> Result<Self, TextureError> {
        let names: Vec<String> = channels.iter().map(|s| s.as_ref().to_owned()).collect();
        if names.is_empty() {
            return Err(TextureError::new(TextureErrorKind::BadChannels(
                "an image needs at least one channel".into(),
            )));
        }
        for (i, n) in names.iter().enumerate() {
            if n.is_empty() {
                return Err(TextureError::new(TextureErrorKind::BadChannels(
                    "a channel name is empty".into(),
                )));
            }
            if names[..i].contains(n) {
                return Err(TextureError::new(TextureErrorKind::BadChannels(format!(
                    "`{n}` appears twice"
                ))));
            }
        }
        if width == 0 || height == 0 {
            return Err(TextureError::new(TextureErrorKind::Empty));
        }
        let c = names.len();
        let expected = width
            .checked_mul(height)
            .and_then(|n| n.checked_mul(c))
            .filter(|&n| n <= MAX_SAMPLES)
            .ok_or_else(|| {
                TextureError::new(TextureErrorKind::TooLarge {
                    width,
                    height,
                    channels: c,
                })
            })?;
        if data.len() != expected {
            return Err(TextureError::new(TextureErrorKind::PixelCount {
                expected,
                actual: data.len(),
            }));
        }
        for v in &mut data {
            if !v.is_finite() {
                *v = 0.0;
            }
        }
        let stats = (0..c)
            .map(|k| stats_of(&data, width, height, c, k))
            .collect();
        let mut levels = vec![Level {
            width,
            height,
            data,
        }];
        while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            let next = downsample(last, c);
            levels.push(next);
        }
        let color = color_view(&names);
        Ok(Self {
            channels: names,
            levels,
            stats,
            max_dim: width.max(height) as f32,
            color,
            path: None,
        })
    }

    /// This image, recorded as loaded from `path` (errors about its
    /// channels then name the file).
    #[must_use]
    pub fn with_path(mut self, path: impl Into<PathBuf>) -> Self {
        self.path = Some(path.into());
        self
    }

    /// The file the image was loaded from, if any.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Width of level 0, pixels.
    #[must_use]
    pub fn width(&self) -> usize {
        self.levels[0].width
    }

    /// Height of level 0, pixels.
    #[must_use]
    pub fn height(&self) -> usize {
        self.levels[0].height
    }

    /// The channel names, in storage order.
    #[must_use]
    pub fn channels(&self) -> &[String] {
        &self.channels
    }

    /// The storage index of the channel named `name`.
    #[must_use]
    pub fn channel_index(&self, name: &str) -> Option<usize> {
        self.channels.iter().position(|n| n == name)
    }

    /// Number of pyramid levels (1 for a 1 × 1 image;
    /// `1 + floor(log2(max(width, height)))` in general).
    #[must_use]
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// Width and height of pyramid level `level`, pixels.
    ///
    /// # Panics
    /// When `level >= self.levels()`.
    #[must_use]
    pub fn level_size(&self, level: usize) -> (usize, usize) {
        let l = &self.levels[level];
        (l.width, l.height)
    }

    /// The stored value of one texel of one level (no filtering; row 0 at
    /// the top).
    ///
    /// # Panics
    /// When the level, position or channel index is out of range.
    #[must_use]
    pub fn texel(&self, level: usize, x: usize, y: usize, channel: usize) -> f32 {
        let l = &self.levels[level];
        let c = self.channels.len();
        assert!(
            x < l.width && y < l.height && channel < c,
            "texel out of range"
        );
        l.data[(y * l.width + x) * c + channel]
    }

    /// The smallest and largest value of storage channel `channel` over the
    /// image.
    ///
    /// # Panics
    /// When `channel >= self.channels().len()`.
    #[must_use]
    pub fn range(&self, channel: usize) -> (f32, f32) {
        (self.stats[channel].min, self.stats[channel].max)
    }

    /// The filtered color at `uv` (see the type's *Lookups*): `(R, G, B,
    /// A)` from channels `R G B` (else `Y`, else the first channel, for all
    /// three) and `A` (1 when absent). `width` is the filter width in
    /// `uv` units, >= 0 (0, negative or NaN: bilinear at level 0; infinite:
    /// the 1 × 1 level). A non-finite `uv` looks up as outside the image
    /// (see [`Texture`](crate::Texture) for what that means per wrap mode).
    #[must_use]
    pub fn sample(&self, uv: Vec2, width: f32, wrap: Wrap) -> Vec4 {
        match self.color {
            (ColorPick::Rgb(rgb), Some(a)) => {
                Vec4::from_array(self.sample_k(uv, width, wrap, &[rgb[0], rgb[1], rgb[2], a]))
            }
            (ColorPick::Rgb(rgb), None) => Vec4::from((
                glam::Vec3::from_array(self.sample_k(uv, width, wrap, &rgb)),
                1.0,
            )),
            (ColorPick::Gray(y), Some(a)) => {
                let [y, a] = self.sample_k(uv, width, wrap, &[y, a]);
                Vec4::new(y, y, y, a)
            }
            (ColorPick::Gray(y), None) => {
                let [y] = self.sample_k(uv, width, wrap, &[y]);
                Vec4::new(y, y, y, 1.0)
            }
        }
    }

    /// Resolves a matte channel.
    pub(crate) fn pick(&self, channel: &Channel) -> Result<Pick, TextureError> {
        let find = |n: &str| self.channel_index(n);
        let gray = find("Y").or((self.channels.len() == 1).then_some(0));
        let rgb = match (find("R"), find("G"), find("B")) {
            (Some(r), Some(g), Some(b)) => Some([r, g, b]),
            _ => None,
        };
        let found = match channel {
            Channel::R => find("R").or(gray).map(Pick::One),
            Channel::G => find("G").or(gray).map(Pick::One),
            Channel::B => find("B").or(gray).map(Pick::One),
            Channel::A => find("A").map(Pick::One),
            Channel::Luminance => rgb.map(Pick::Luma).or(gray.map(Pick::One)),
            Channel::Named(n) => find(n).map(Pick::One),
        };
        found.ok_or_else(|| self.missing(&channel.to_string()))
    }

    /// Resolves the color channels for a slide: `R G B`, else `Y`, else a
    /// single channel.
    pub(crate) fn color_pick(&self) -> Result<ColorPick, TextureError> {
        strict_color(&self.channels).ok_or_else(|| self.missing("R, G, B"))
    }

    fn missing(&self, channel: &str) -> TextureError {
        let e = TextureError::new(TextureErrorKind::MissingChannel {
            channel: channel.to_owned(),
            available: self.channels.clone(),
        });
        match &self.path {
            Some(p) => e.with_path(p),
            None => e,
        }
    }

    /// The value of a matte pick at `uv` (see [`MipImage::sample`]).
    #[inline]
    pub(crate) fn sample_pick(&self, pick: Pick, uv: Vec2, width: f32, wrap: Wrap) -> f32 {
        match pick {
            Pick::One(k) => self.sample_k(uv, width, wrap, &[k])[0],
            Pick::Luma(rgb) => luma(self.sample_k(uv, width, wrap, &rgb)),
        }
    }

    /// The color of a color pick at `uv`.
    #[inline]
    pub(crate) fn sample_color(
        &self,
        pick: ColorPick,
        uv: Vec2,
        width: f32,
        wrap: Wrap,
    ) -> glam::Vec3 {
        match pick {
            ColorPick::Gray(k) => glam::Vec3::splat(self.sample_k(uv, width, wrap, &[k])[0]),
            ColorPick::Rgb(rgb) => glam::Vec3::from_array(self.sample_k(uv, width, wrap, &rgb)),
        }
    }

    /// The value a matte pick takes where nothing projects: 0 for
    /// [`Wrap::Black`], the mean of the image's border otherwise.
    pub(crate) fn outside_pick(&self, pick: Pick, wrap: Wrap) -> f32 {
        match pick {
            Pick::One(k) => self.outside_k(wrap, &[k])[0],
            Pick::Luma(rgb) => luma(self.outside_k(wrap, &rgb)),
        }
    }

    /// The color a color pick takes where nothing projects.
    pub(crate) fn outside_color(&self, pick: ColorPick, wrap: Wrap) -> glam::Vec3 {
        match pick {
            ColorPick::Gray(k) => glam::Vec3::splat(self.outside_k(wrap, &[k])[0]),
            ColorPick::Rgb(rgb) => glam::Vec3::from_array(self.outside_k(wrap, &rgb)),
        }
    }

    fn outside_k<const K: usize>(&self, wrap: Wrap, ch: &[usize; K]) -> [f32; K] {
        match wrap {
            Wrap::Black => [0.0; K],
            Wrap::Clamp | Wrap::Repeat => ch.map(|k| self.stats[k].border),
        }
    }

    /// Trilinear lookup of `K` stored channels.
    #[inline]
    fn sample_k<const K: usize>(
        &self,
        uv: Vec2,
        width: f32,
        wrap: Wrap,
        ch: &[usize; K],
    ) -> [f32; K] {
        if !uv.is_finite() {
            return self.outside_k(wrap, ch);
        }
        let (u, v) = match wrap {
            Wrap::Clamp => (uv.x.clamp(0.0, 1.0), uv.y.clamp(0.0, 1.0)),
            Wrap::Repeat => (fract(uv.x), fract(uv.y)),
            Wrap::Black => {
                // No texel of any level reaches farther than one image
                // width beyond the edge.
                if uv.x <= -1.0 || uv.x >= 2.0 || uv.y <= -1.0 || uv.y >= 2.0 {
                    return [0.0; K];
                }
                (uv.x, uv.y)
            }
        };
        let footprint = width * self.max_dim;
        let last = self.levels.len() - 1;
        // NaN or <= 1 texel: level 0.
        let raw = if footprint > 1.0 {
            let lod = footprint.log2();
            if lod >= last as f32 {
                self.bilinear(last, u, v, wrap, ch)
            } else {
                let l0 = lod as usize;
                let f = lod - l0 as f32;
                let a = self.bilinear(l0, u, v, wrap, ch);
                let b = self.bilinear(l0 + 1, u, v, wrap, ch);
                each(|i| a[i] + (b[i] - a[i]) * f)
            }
        } else {
            self.bilinear(0, u, v, wrap, ch)
        };
        let black = wrap == Wrap::Black;
        each(|i| {
            let s = &self.stats[ch[i]];
            let (lo, hi) = if black {
                (s.min.min(0.0), s.max.max(0.0))
            } else {
                (s.min, s.max)
            };
            raw[i].clamp(lo, hi)
        })
    }

    /// Bilinear lookup in one level; `u`, `v` already wrapped (in [0, 1]
    /// for clamp and repeat, (−1, 2) for black).
    #[inline(always)]
    fn bilinear<const K: usize>(
        &self,
        level: usize,
        u: f32,
        v: f32,
        wrap: Wrap,
        ch: &[usize; K],
    ) -> [f32; K] {
        self.bilinear_with::<K, true>(level, u, v, wrap, ch)
    }

    /// [`MipImage::bilinear`], with (`INTERIOR`) or without the direct
    /// read of four texels all inside the image (the test compares both).
    #[inline(always)]
    fn bilinear_with<const K: usize, const INTERIOR: bool>(
        &self,
        level: usize,
        u: f32,
        v: f32,
        wrap: Wrap,
        ch: &[usize; K],
    ) -> [f32; K] {
        let l = &self.levels[level];
        let (w, h) = (l.width as i64, l.height as i64);
        let x = u * l.width as f32 - 0.5;
        let y = (1.0 - v) * l.height as f32 - 0.5;
        let (x0, y0) = (floor(x), floor(y));
        let (fx, fy) = (x - x0 as f32, y - y0 as f32);
        let c = self.channels.len();
        // Lerps in the form a + (b − a)·f, exact when a = b.
        let lerp2 = |t00: f32, t10: f32, t01: f32, t11: f32| {
            let top = t00 + (t10 - t00) * fx;
            let bottom = t01 + (t11 - t01) * fx;
            top + (bottom - top) * fy
        };
        if INTERIOR && x0 >= 0 && y0 >= 0 && x0 + 1 < w && y0 + 1 < h {
            // All four texels inside the image: every wrap mode reads
            // exactly these (the general code below gives the same).
            let i = (y0 as usize * l.width + x0 as usize) * c;
            let (top, bottom) = (&l.data[i..i + 2 * c], &l.data[i + l.width * c..][..2 * c]);
            return each(|i| {
                let k = ch[i];
                lerp2(top[k], top[c + k], bottom[k], bottom[c + k])
            });
        }
        // The two columns and rows to read, in range, and (for black)
        // whether each is inside the image.
        let (xa, xb, ya, yb, inside) = match wrap {
            Wrap::Clamp => (
                x0.clamp(0, w - 1),
                (x0 + 1).clamp(0, w - 1),
                y0.clamp(0, h - 1),
                (y0 + 1).clamp(0, h - 1),
                [true; 4],
            ),
            Wrap::Repeat => {
                // u, v in [0, 1]: x0, y0 >= −1 and x0 + 1 <= w, y0 + 1 <= h.
                let xa = if x0 < 0 { x0 + w } else { x0 };
                let xb = if x0 + 1 >= w { x0 + 1 - w } else { x0 + 1 };
                let ya = if y0 < 0 { y0 + h } else { y0 };
                let yb = if y0 + 1 >= h { y0 + 1 - h } else { y0 + 1 };
                (xa, xb, ya, yb, [true; 4])
            }
            Wrap::Black => (
                x0.clamp(0, w - 1),
                (x0 + 1).clamp(0, w - 1),
                y0.clamp(0, h - 1),
                (y0 + 1).clamp(0, h - 1),
                [
                    (0..w).contains(&x0),
                    (0..w).contains(&(x0 + 1)),
                    (0..h).contains(&y0),
                    (0..h).contains(&(y0 + 1)),
                ],
            ),
        };
        let (ra, rb) = (ya as usize * l.width, yb as usize * l.width);
        let at = |row: usize, col: i64, keep: bool| -> [f32; K] {
            let base = (row + col as usize) * c;
            each(|i| if keep { l.data[base + ch[i]] } else { 0.0 })
        };
        let [ia, ib, ja, jb] = inside;
        let (t00, t10) = (at(ra, xa, ia && ja), at(ra, xb, ib && ja));
        let (t01, t11) = (at(rb, xa, ia && jb), at(rb, xb, ib && jb));
        each(|i| lerp2(t00[i], t10[i], t01[i], t11[i]))
    }
}

/// `[f(0), .., f(K - 1)]` by a plain loop, which always inlines (in the
/// lookups, `std::array::from_fn` and `map` left calls per element).
#[inline(always)]
fn each<const K: usize>(mut f: impl FnMut(usize) -> f32) -> [f32; K] {
    let mut out = [0.0; K];
    for (i, o) in out.iter_mut().enumerate() {
        *o = f(i);
    }
    out
}

/// `x.floor()` as an integer, for the bounded coordinates of a lookup
/// (|x| < 2<sup>31</sup>): `f32::floor` is a library call on baseline
/// x86-64.
#[inline(always)]
fn floor(x: f32) -> i64 {
    let i = x as i64;
    if (i as f32) > x {
        i - 1
    } else {
        i
    }
}

/// `x − floor(x)`, in [0, 1] (1 only by rounding, for tiny negative `x`);
/// 0 for |x| >= 2<sup>23</sup>, where every `f32` is an integer.
#[inline(always)]
fn fract(x: f32) -> f32 {
    if x.abs() < 8_388_608.0 {
        x - floor(x) as f32
    } else {
        0.0
    }
}

/// Luminance in a form that is exact for gray (r = g = b).
#[inline]
fn luma([r, g, b]: [f32; 3]) -> f32 {
    g + (r - g) * LUMA_R + (b - g) * LUMA_B
}

/// The color channels of an image: `R G B`, else `Y`, else its one
/// channel other than `A`; `None` when that is ambiguous.
fn strict_color(names: &[String]) -> Option<ColorPick> {
    let find = |n: &str| names.iter().position(|c| c == n);
    if let (Some(r), Some(g), Some(b)) = (find("R"), find("G"), find("B")) {
        return Some(ColorPick::Rgb([r, g, b]));
    }
    if let Some(y) = find("Y") {
        return Some(ColorPick::Gray(y));
    }
    let mut others = (0..names.len()).filter(|&i| names[i] != "A");
    match (others.next(), others.next()) {
        (Some(only), None) => Some(ColorPick::Gray(only)),
        _ => None,
    }
}

/// The color view of [`MipImage::sample`]: the strict color channels, else
/// the first channel; and alpha.
fn color_view(names: &[String]) -> (ColorPick, Option<usize>) {
    let alpha = names.iter().position(|c| c == "A");
    (strict_color(names).unwrap_or(ColorPick::Gray(0)), alpha)
}

fn stats_of(data: &[f32], width: usize, height: usize, c: usize, k: usize) -> Stats {
    let mut min = f32::INFINITY;
    let mut max = f32::NEG_INFINITY;
    for px in data.chunks_exact(c) {
        min = min.min(px[k]);
        max = max.max(px[k]);
    }
    let at = |x: usize, y: usize| f64::from(data[(y * width + x) * c + k]);
    let mut sum = 0.0f64;
    let mut n = 0usize;
    for y in 0..height {
        if y == 0 || y == height - 1 {
            for x in 0..width {
                sum += at(x, y);
                n += 1;
            }
        } else {
            sum += at(0, y);
            n += 1;
            if width > 1 {
                sum += at(width - 1, y);
                n += 1;
            }
        }
    }
    let border = ((sum / n as f64) as f32).clamp(min, max);
    Stats { min, max, border }
}

/// Box taps reducing `n` samples to `m` (<= n): for each output sample,
/// the input samples its interval covers and their area weights.
fn box_taps(n: usize, m: usize) -> Vec<Vec<(usize, f64)>> {
    let r = n as f64 / m as f64;
    (0..m)
        .map(|i| {
            let a = i as f64 * r;
            let b = ((i + 1) as f64 * r).min(n as f64);
            let mut taps = Vec::with_capacity(3);
            let mut j = a.floor() as usize;
            while j < n && (j as f64) < b {
                let overlap = b.min(j as f64 + 1.0) - a.max(j as f64);
                if overlap > 0.0 {
                    taps.push((j, overlap / r));
                }
                j += 1;
            }
            taps
        })
        .collect()
}

/// The next level: an exact area average down to `max(1, size / 2)`.
fn downsample(src: &Level, c: usize) -> Level {
    let (w2, h2) = ((src.width / 2).max(1), (src.height / 2).max(1));
    let taps_x = box_taps(src.width, w2);
    let taps_y = box_taps(src.height, h2);
    let mut rows = vec![0.0f64; src.height * w2 * c];
    for y in 0..src.height {
        for (i, taps) in taps_x.iter().enumerate() {
            let out = &mut rows[(y * w2 + i) * c..][..c];
            for &(j, wgt) in taps {
                let px = &src.data[(y * src.width + j) * c..][..c];
                for (o, &p) in out.iter_mut().zip(px) {
                    *o += wgt * f64::from(p);
                }
            }
        }
    }
    let mut data = vec![0.0f32; h2 * w2 * c];
    for (i, taps) in taps_y.iter().enumerate() {
        for x in 0..w2 {
            for k in 0..c {
                let acc: f64 = taps
                    .iter()
                    .map(|&(j, wgt)| wgt * rows[(j * w2 + x) * c + k])
                    .sum();
                data[(i * w2 + x) * c + k] = acc as f32;
            }
        }
    }
    Level {
        width: w2,
        height: h2,
        data,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Textures are shared between the renderer's threads: a type that
    // stopped being Send + Sync would fail to compile here.
    const _: () = {
        const fn shared<T: Send + Sync>() {}
        shared::<MipImage>();
        shared::<crate::Cookie>();
        shared::<crate::Slide>();
        shared::<crate::Noise>();
        shared::<crate::ImageCache>();
        shared::<crate::TextureError>();
    };

    /// The direct read of four interior texels gives the general code's
    /// bits, for every wrap mode, at every level, everywhere (edges and
    /// beyond included), for one and several channels.
    #[test]
    fn interior_bilinear_is_the_general_one() {
        let (w, h) = (7usize, 5usize);
        let mut state = 1u32;
        let data: Vec<f32> = (0..w * h * 3)
            .map(|_| {
                state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                (state >> 8) as f32 / (1u32 << 24) as f32
            })
            .collect();
        let image = MipImage::from_pixels(w, h, &["R", "G", "B"], data).unwrap();
        for wrap in [Wrap::Black, Wrap::Clamp, Wrap::Repeat] {
            for level in 0..image.levels.len() {
                for i in 0..=120 {
                    for j in 0..=120 {
                        let (u, v) = (i as f32 / 60.0 - 0.5, j as f32 / 60.0 - 0.5);
                        let (u, v) = match wrap {
                            Wrap::Black => (u, v),
                            _ => (u.clamp(0.0, 1.0), v.clamp(0.0, 1.0)),
                        };
                        let fast = image.bilinear_with::<2, true>(level, u, v, wrap, &[2, 0]);
                        let slow = image.bilinear_with::<2, false>(level, u, v, wrap, &[2, 0]);
                        assert_eq!(
                            fast.map(f32::to_bits),
                            slow.map(f32::to_bits),
                            "{wrap:?} {level} {u} {v}"
                        );
                        let fast = image.bilinear_with::<1, true>(level, u, v, wrap, &[1]);
                        let slow = image.bilinear_with::<1, false>(level, u, v, wrap, &[1]);
                        assert_eq!(fast[0].to_bits(), slow[0].to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn box_taps_cover_each_input_with_equal_total_weight() {
        for n in 1..20 {
            let m = (n / 2).max(1);
            let taps = box_taps(n, m);
            let mut total = vec![0.0; n];
            for t in &taps {
                let s: f64 = t.iter().map(|&(_, w)| w).sum();
                assert!((s - 1.0).abs() < 1e-12, "n={n}");
                for &(j, w) in t {
                    total[j] += w;
                }
            }
            for t in total {
                assert!((t - m as f64 / n as f64).abs() < 1e-12, "n={n}");
            }
        }
    }

    #[test]
    fn pyramid_goes_down_to_one_texel() {
        let img = MipImage::from_pixels(5, 3, &["Y"], vec![0.5; 15]).unwrap();
        let sizes: Vec<_> = (0..img.levels()).map(|l| img.level_size(l)).collect();
        assert_eq!(sizes, vec![(5, 3), (2, 1), (1, 1)]);
    }

    #[test]
    fn bad_pixels_are_errors() {
        let e = MipImage::from_pixels(0, 3, &["Y"], vec![]).unwrap_err();
        assert!(matches!(e.kind(), TextureErrorKind::Empty));
        let e = MipImage::from_pixels(2, 2, &["Y"], vec![0.0; 3]).unwrap_err();
        assert!(matches!(
            e.kind(),
            TextureErrorKind::PixelCount {
                expected: 4,
                actual: 3
            }
        ));
        let e = MipImage::from_pixels(1, 1, &["R", "R"], vec![0.0; 2]).unwrap_err();
        assert!(matches!(e.kind(), TextureErrorKind::BadChannels(_)));
        let e = MipImage::from_pixels::<&str>(1, 1, &[], vec![]).unwrap_err();
        assert!(matches!(e.kind(), TextureErrorKind::BadChannels(_)));
        let e = MipImage::from_pixels(1 << 20, 1 << 20, &["Y"], vec![]).unwrap_err();
        assert!(matches!(e.kind(), TextureErrorKind::TooLarge { .. }));
    }

    #[test]
    fn non_finite_samples_are_stored_as_zero() {
        let img = MipImage::from_pixels(2, 1, &["Y"], vec![f32::NAN, f32::INFINITY]).unwrap();
        assert_eq!(img.texel(0, 0, 0, 0), 0.0);
        assert_eq!(img.texel(0, 1, 0, 0), 0.0);
    }

    #[test]
    fn channel_resolution() {
        let rgba =
            MipImage::from_pixels(1, 1, &["R", "G", "B", "A"], vec![0.1, 0.2, 0.3, 0.4]).unwrap();
        assert_eq!(rgba.pick(&Channel::A).unwrap(), Pick::One(3));
        assert_eq!(
            rgba.pick(&Channel::Luminance).unwrap(),
            Pick::Luma([0, 1, 2])
        );
        let gray = MipImage::from_pixels(1, 1, &["Y"], vec![0.5]).unwrap();
        assert_eq!(gray.pick(&Channel::G).unwrap(), Pick::One(0));
        let e = gray
            .clone()
            .with_path("g.png")
            .pick(&Channel::A)
            .unwrap_err();
        assert_eq!(e.to_string(), "g.png: no channel `A` (the image has Y)");
        let named = MipImage::from_pixels(1, 1, &["leaf.mask", "depth"], vec![0.5, 2.0]).unwrap();
        assert_eq!(
            named.pick(&Channel::Named("depth".into())).unwrap(),
            Pick::One(1)
        );
        assert!(named.pick(&Channel::Luminance).is_err());
        assert!(named.color_pick().is_err());
        assert_eq!(gray.color_pick().unwrap(), ColorPick::Gray(0));
    }
}
