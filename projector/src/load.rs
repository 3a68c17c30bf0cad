//! Reading PNG, JPEG and EXR files into [`MipImage`]s, and the
//! [`ImageCache`] that reads each file once.

use crate::error::{TextureError, TextureErrorKind};
use crate::limits::MAX_SAMPLES;
use crate::mip::MipImage;
use std::collections::HashMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// How the stored values of an image file map to linear values.
///
/// Alpha channels (`A`, or EXR channels whose name ends in `.A`) are
/// always linear.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ColorSpace {
    /// Follow the file (the default): EXR is linear; PNG follows its
    /// `cICP` chunk (linear or sRGB transfer), else its `sRGB` chunk
    /// (sRGB), else its `gAMA` chunk (1.0: linear; 1/2.2: sRGB; any other
    /// γ: `linear = stored^(1/γ)`), and is sRGB without any of them (an
    /// ICC profile is not interpreted); JPEG is sRGB.
    #[default]
    Auto,
    /// The stored values are linear.
    Linear,
    /// The stored values are sRGB-encoded (IEC 61966-2-1) and are decoded.
    Srgb,
}

/// The sRGB decoding curve (IEC 61966-2-1): encoded value in [0, 1] to
/// linear; `srgb_to_linear(128.0 / 255.0)` ≈ 0.2158.
#[inline]
#[must_use]
pub fn srgb_to_linear(encoded: f32) -> f32 {
    if encoded <= 0.040_45 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}

/// The decoding a file's color channels get.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Transfer {
    Linear,
    Srgb,
    /// `linear = stored^exponent`.
    Power(f32),
}

impl Transfer {
    fn apply(self, v: f32) -> f32 {
        match self {
            Transfer::Linear => v,
            Transfer::Srgb => srgb_to_linear(v),
            Transfer::Power(p) => v.max(0.0).powf(p),
        }
    }
}

fn is_alpha(name: &str) -> bool {
    name == "A" || name.ends_with(".A")
}

const PNG_MAGIC: &[u8] = b"\x89PNG\r\n\x1a\n";
const JPEG_MAGIC: &[u8] = &[0xFF, 0xD8, 0xFF];
const EXR_MAGIC: &[u8] = &[0x76, 0x2F, 0x31, 0x01];

impl MipImage {
    /// Reads a PNG (8 or 16 bits per channel), JPEG or EXR file (known by
    /// its contents, not its name) into a linear image, decoded as
    /// `color_space` says, and builds its pyramid. PNG and JPEG channels
    /// are `Y`, `Y A`, `R G B` or `R G B A`; EXR channels keep their names
    /// (prefixed by `layer.` when the part is named), from the first part,
    /// over its data window.
    ///
    /// # Errors
    /// A [`TextureError`] naming `path`: [`TextureErrorKind::NotFound`],
    /// [`TextureErrorKind::Io`], [`TextureErrorKind::Corrupt`] (also for
    /// truncated files), [`TextureErrorKind::Unsupported`],
    /// [`TextureErrorKind::Empty`], [`TextureErrorKind::TooLarge`]. Bad
    /// input never panics.
    pub fn load(path: impl AsRef<Path>, color_space: ColorSpace) -> Result<Self, TextureError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| io_error(e).with_path(path))?;
        Self::decode(&bytes, color_space)
            .map(|img| img.with_path(path))
            .map_err(|e| e.with_path(path))
    }

    /// [`MipImage::load`] from the bytes of a file.
    ///
    /// # Errors
    /// As [`MipImage::load`], without a path.
    pub fn decode(bytes: &[u8], color_space: ColorSpace) -> Result<Self, TextureError> {
        // The decoders are third-party code fed untrusted bytes: a panic in
        // one becomes an error, never a crash of the renderer.
        let decoded = std::panic::catch_unwind(|| decode_raw(bytes, color_space))
            .unwrap_or_else(|_| Err(corrupt("the decoder failed on this file")))?;
        let (width, height, names, data) = decoded;
        MipImage::from_pixels(width, height, &names, data)
    }
}

type Raw = (usize, usize, Vec<String>, Vec<f32>);

fn corrupt(m: impl Into<String>) -> TextureError {
    TextureError::new(TextureErrorKind::Corrupt(m.into()))
}

fn unsupported(m: impl Into<String>) -> TextureError {
    TextureError::new(TextureErrorKind::Unsupported(m.into()))
}

fn io_error(e: std::io::Error) -> TextureError {
    if e.kind() == std::io::ErrorKind::NotFound {
        TextureError::new(TextureErrorKind::NotFound)
    } else {
        TextureError::new(TextureErrorKind::Io(e))
    }
}

fn too_large(width: usize, height: usize, channels: usize) -> Result<(), TextureError> {
    match width
        .checked_mul(height)
        .and_then(|n| n.checked_mul(channels))
    {
        Some(n) if n <= MAX_SAMPLES => Ok(()),
        _ => Err(TextureError::new(TextureErrorKind::TooLarge {
            width,
            height,
            channels,
        })),
    }
}

fn decode_raw(bytes: &[u8], color_space: ColorSpace) -> Result<Raw, TextureError> {
    if bytes.is_empty() {
        return Err(corrupt("the file is empty"));
    }
    if bytes.starts_with(PNG_MAGIC) {
        decode_png(bytes, color_space)
    } else if bytes.starts_with(JPEG_MAGIC) {
        let transfer = match color_space {
            ColorSpace::Linear => Transfer::Linear,
            ColorSpace::Auto | ColorSpace::Srgb => Transfer::Srgb,
        };
        let img = image::ImageReader::with_format(Cursor::new(bytes), image::ImageFormat::Jpeg)
            .decode()
            .map_err(image_error)?;
        from_dynamic(img, transfer)
    } else if bytes.starts_with(EXR_MAGIC) {
        decode_exr(bytes, color_space)
    } else {
        Err(unsupported("not a PNG, JPEG or EXR file"))
    }
}

fn image_error(e: image::ImageError) -> TextureError {
    use image::ImageError as E;
    match e {
        E::Unsupported(u) => unsupported(u.to_string()),
        E::Limits(l) => unsupported(l.to_string()),
        other => corrupt(other.to_string()),
    }
}

fn decode_png(bytes: &[u8], color_space: ColorSpace) -> Result<Raw, TextureError> {
    // IHDR is the first chunk: width and height at bytes 16..24.
    if let (Some(w), Some(h)) = (bytes.get(16..20), bytes.get(20..24)) {
        let dim = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
        if dim(w) == 0 || dim(h) == 0 {
            return Err(TextureError::new(TextureErrorKind::Empty));
        }
    }
    let decoder =
        image::codecs::png::PngDecoder::with_limits(Cursor::new(bytes), image::Limits::default())
            .map_err(image_error)?;
    let transfer = match color_space {
        ColorSpace::Linear => Transfer::Linear,
        ColorSpace::Srgb => Transfer::Srgb,
        ColorSpace::Auto => png_transfer(bytes),
    };
    let img = image::DynamicImage::from_decoder(decoder).map_err(image_error)?;
    from_dynamic(img, transfer)
}

/// The transfer a PNG declares, from the chunks before its pixel data (the
/// `image` crate does not pass the `gAMA` value on): `cICP` with linear
/// (8) or sRGB (13) transfer, else `sRGB`, else `gAMA` (1.0: linear,
/// 1/2.2: sRGB, other γ: a power law); sRGB when none says otherwise.
fn png_transfer(bytes: &[u8]) -> Transfer {
    let mut gamma = None;
    let mut srgb = false;
    let mut at = PNG_MAGIC.len();
    while let Some(head) = bytes.get(at..at + 8) {
        let len = u32::from_be_bytes([head[0], head[1], head[2], head[3]]) as usize;
        let kind = &head[4..8];
        let Some(data) = bytes.get(at + 8..(at + 8).saturating_add(len)) else {
            break;
        };
        match kind {
            b"IDAT" | b"IEND" => break,
            b"cICP" if data.len() == 4 && data[1] == 8 => return Transfer::Linear,
            b"cICP" if data.len() == 4 && data[1] == 13 => return Transfer::Srgb,
            b"sRGB" => srgb = true,
            b"gAMA" if data.len() == 4 => {
                let g = u32::from_be_bytes([data[0], data[1], data[2], data[3]]);
                if g > 0 {
                    gamma = Some(f64::from(g) / 100_000.0);
                }
            }
            _ => {}
        }
        at = at.saturating_add(12).saturating_add(len);
    }
    match gamma {
        _ if srgb => Transfer::Srgb,
        Some(g) if (g - 1.0).abs() < 1e-3 => Transfer::Linear,
        Some(g) if (g - 1.0 / 2.2).abs() < 0.01 => Transfer::Srgb,
        Some(g) => Transfer::Power((1.0 / g) as f32),
        None => Transfer::Srgb,
    }
}

/// Names for 1–4 channel PNG/JPEG images.
fn names(channels: usize) -> Vec<String> {
    let n: &[&str] = match channels {
        1 => &["Y"],
        2 => &["Y", "A"],
        3 => &["R", "G", "B"],
        _ => &["R", "G", "B", "A"],
    };
    n.iter().map(|s| (*s).to_owned()).collect()
}

/// Integer samples to linear floats through a table per channel kind.
fn convert_int<T: Copy + Into<u32>>(
    raw: &[T],
    max: u32,
    channels: usize,
    transfer: Transfer,
) -> Vec<f32> {
    let scale = 1.0 / max as f32;
    let color: Vec<f32> = (0..=max)
        .map(|i| transfer.apply(i as f32 * scale))
        .collect();
    let alpha_at = if channels == 2 || channels == 4 {
        Some(channels - 1)
    } else {
        None
    };
    raw.iter()
        .enumerate()
        .map(|(i, &v)| {
            let v: u32 = v.into();
            if Some(i % channels) == alpha_at {
                v as f32 * scale
            } else {
                color[v as usize]
            }
        })
        .collect()
}

fn from_dynamic(img: image::DynamicImage, transfer: Transfer) -> Result<Raw, TextureError> {
    use image::DynamicImage as D;
    let (w, h) = (img.width() as usize, img.height() as usize);
    let c = usize::from(img.color().channel_count());
    too_large(w, h, c)?;
    let data = match img {
        D::ImageLuma8(b) => convert_int(b.as_raw(), 255, 1, transfer),
        D::ImageLumaA8(b) => convert_int(b.as_raw(), 255, 2, transfer),
        D::ImageRgb8(b) => convert_int(b.as_raw(), 255, 3, transfer),
        D::ImageRgba8(b) => convert_int(b.as_raw(), 255, 4, transfer),
        D::ImageLuma16(b) => convert_int(b.as_raw(), 65535, 1, transfer),
        D::ImageLumaA16(b) => convert_int(b.as_raw(), 65535, 2, transfer),
        D::ImageRgb16(b) => convert_int(b.as_raw(), 65535, 3, transfer),
        D::ImageRgba16(b) => convert_int(b.as_raw(), 65535, 4, transfer),
        other => {
            let rgba = other.to_rgba32f();
            let data = rgba
                .as_raw()
                .iter()
                .enumerate()
                .map(|(i, &v)| if i % 4 == 3 { v } else { transfer.apply(v) })
                .collect();
            return Ok((w, h, names(4), data));
        }
    };
    Ok((w, h, names(c), data))
}

fn exr_error(e: exr::error::Error) -> TextureError {
    use exr::error::Error as E;
    match e {
        E::NotSupported(m) => unsupported(m.to_string()),
        E::Invalid(m) => corrupt(m.to_string()),
        E::Io(io) => corrupt(io.to_string()),
        E::Aborted => corrupt("reading was aborted"),
    }
}

fn decode_exr(bytes: &[u8], color_space: ColorSpace) -> Result<Raw, TextureError> {
    use exr::prelude::*;
    // The header first: refuse empty, huge or unsupported images before
    // any pixel memory is allocated.
    let meta =
        exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false).map_err(exr_error)?;
    let header = meta
        .headers
        .iter()
        .find(|h| !h.deep)
        .ok_or_else(|| unsupported("deep EXR images are not read"))?;
    let (w, h) = (header.layer_size.0, header.layer_size.1);
    if w == 0 || h == 0 {
        return Err(TextureError::new(TextureErrorKind::Empty));
    }
    too_large(w, h, header.channels.list.len())?;
    if header
        .channels
        .list
        .iter()
        .any(|c| c.sampling != Vec2(1, 1))
    {
        return Err(unsupported("subsampled EXR channels are not read"));
    }
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .non_parallel()
        .from_buffered(Cursor::new(bytes))
        .map_err(exr_error)?;
    let layer = image.layer_data;
    let (w, h) = (layer.size.0, layer.size.1);
    let prefix = layer
        .attributes
        .layer_name
        .as_ref()
        .map(|n| n.to_string())
        .filter(|n| !n.is_empty());
    let list = &layer.channel_data.list;
    let c = list.len();
    too_large(w, h, c)?;
    let mut data = vec![0.0f32; w * h * c];
    let mut names = Vec::with_capacity(c);
    for (k, channel) in list.iter().enumerate() {
        let name = channel.name.to_string();
        let name = match &prefix {
            Some(p) if !name.starts_with(&format!("{p}.")) => format!("{p}.{name}"),
            _ => name,
        };
        let transfer = match color_space {
            ColorSpace::Srgb if !is_alpha(&name) => Transfer::Srgb,
            _ => Transfer::Linear,
        };
        if channel.sample_data.len() != w * h {
            return Err(corrupt(format!(
                "channel `{name}` has the wrong number of samples"
            )));
        }
        for (i, v) in channel.sample_data.values_as_f32().enumerate() {
            data[i * c + k] = transfer.apply(v);
        }
        names.push(name);
    }
    Ok((w, h, names, data))
}

/// Loads each image file once and shares it between every texture that
/// uses it.
///
/// Keys are the canonical path and the [`ColorSpace`]: `./a.png` and
/// `a.png` are one entry; the same file read as linear and as sRGB are
/// two. Failed loads are not remembered (a fixed file loads on the next
/// call). The cache is `Sync`: lights built on several threads may share
/// it (files are decoded one at a time, under its lock).
#[derive(Debug, Default)]
pub struct ImageCache {
    entries: Mutex<HashMap<(PathBuf, ColorSpace), Arc<MipImage>>>,
}

impl ImageCache {
    /// An empty cache.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The image at `path`, read and decoded as `color_space` says the
    /// first time it is asked for; the same [`Arc`] afterwards.
    ///
    /// # Errors
    /// As [`MipImage::load`].
    pub fn load(
        &self,
        path: impl AsRef<Path>,
        color_space: ColorSpace,
    ) -> Result<Arc<MipImage>, TextureError> {
        let path = path.as_ref();
        let key = std::fs::canonicalize(path).map_err(|e| io_error(e).with_path(path))?;
        let mut entries = self
            .entries
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(img) = entries.get(&(key.clone(), color_space)) {
            return Ok(Arc::clone(img));
        }
        let img = Arc::new(MipImage::load(path, color_space)?);
        entries.insert((key, color_space), Arc::clone(&img));
        Ok(img)
    }

    /// Number of images held.
    #[must_use]
    pub fn len(&self) -> usize {
        self.entries.lock().unwrap_or_else(|p| p.into_inner()).len()
    }

    /// Whether the cache holds no image.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
