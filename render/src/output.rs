//! Writing a [`Frame`]: a multi-layer single-part OpenEXR and an 8-bit sRGB
//! PNG, each written to a temporary file in the destination's folder and
//! renamed over the destination only when complete, so a failed or
//! interrupted write never destroys an earlier image.
//!
//! # EXR layout (`../shared/DECISIONS.md`)
//! One part, by default ZIP-compressed single scanlines (measured at 1920 x
//! 1080 with three lights: the same 31 MB as 16-line ZIP blocks in 40 % of
//! the time; PIZ was as slow as 16-line ZIP and larger, RLE twice the size
//! and about 3 times faster to write: see [`ExrCompression`]), channels:
//! - `R G B A`: the beauty, 32-bit float (so every viewer shows it);
//! - `<light>.R <light>.G <light>.B` per light, 16-bit half float;
//! - `Z` (32-bit), `N.X N.Y N.Z` (32-bit), `id` (32-bit float, −1 on a
//!   miss), `ultraviolet` (32-bit);
//! - `fog.R fog.G fog.B` (16-bit), when the scene has fog: the fog alone,
//!   for compositing. It is already part of each light's layer (a light's
//!   layer is its surface light plus its fog) and of the beauty: do not add
//!   it again.
//!
//! The display window is the full image; the data window is the render
//! window (the crop, or all of it).

use crate::error::RenderError;
use crate::render::Frame;
use exr::prelude::*;
use std::io::{BufWriter, Write};
use std::path::Path;

/// How [`write_exr_with`] compresses the EXR's scanlines. Every choice is
/// lossless and opens in Nuke, Blender and OpenEXR's own tools; they trade
/// file size for writing time (measured at 1920 x 1080 with three lights,
/// 22 channels, on 2 cores: `docs/performance.md`, "Writing the EXR").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ExrCompression {
    /// ZIP (deflate), one scanline per block: the smallest files (31 MB
    /// there) and the slowest to write. The default.
    #[default]
    Zip,
    /// Run-length encoding: about 3 times faster to write than ZIP, about
    /// twice the size (60 MB).
    Rle,
    /// PIZ (wavelet and Huffman): as slow as ZIP to write, a little larger
    /// (40 MB) on rendered images.
    Piz,
    /// No compression: the fastest to write, 4 times ZIP's size (120 MB).
    Uncompressed,
}

/// Writes the frame's AOVs as one ZIP-compressed EXR (layout in the module
/// doc): [`write_exr_with`] and [`ExrCompression::Zip`].
pub fn write_exr(frame: &Frame, path: &Path) -> std::result::Result<(), RenderError> {
    write_exr_with(frame, path, ExrCompression::Zip)
}

/// Writes the frame's AOVs as one EXR (layout in the module doc), its
/// scanlines compressed by `compression`.
pub fn write_exr_with(
    frame: &Frame,
    path: &Path,
    compression: ExrCompression,
) -> std::result::Result<(), RenderError> {
    let w = &frame.window;
    let n = w.pixels();
    let mut channels: Vec<AnyChannel<FlatSamples>> = Vec::new();
    let f32s = |f: &dyn Fn(usize) -> f32| FlatSamples::F32((0..n).map(f).collect());
    let f16s =
        |f: &dyn Fn(usize) -> f32| FlatSamples::F16((0..n).map(|i| f16::from_f32(f(i))).collect());
    for (c, name) in ["R", "G", "B", "A"].iter().enumerate() {
        channels.push(AnyChannel::new(*name, f32s(&|i| frame.beauty[i][c])));
    }
    for layer in &frame.lights {
        for (c, suffix) in ["R", "G", "B"].iter().enumerate() {
            let name = format!("{}.{suffix}", layer.name);
            let text = Text::new_or_none(&name).ok_or_else(|| RenderError::Output {
                path: path.to_path_buf(),
                message: format!(
                    "light `{}` cannot name an EXR channel (non-ASCII or too long)",
                    layer.name
                ),
            })?;
            channels.push(AnyChannel::new(text, f16s(&|i| layer.pixels[i][c])));
        }
    }
    channels.push(AnyChannel::new("Z", f32s(&|i| frame.depth[i])));
    for (c, name) in ["N.X", "N.Y", "N.Z"].iter().enumerate() {
        channels.push(AnyChannel::new(*name, f32s(&|i| frame.normal[i][c])));
    }
    channels.push(AnyChannel::new("id", f32s(&|i| frame.id[i])));
    channels.push(AnyChannel::new(
        "ultraviolet",
        f32s(&|i| frame.ultraviolet[i]),
    ));
    if !frame.fog.is_empty() {
        for (c, name) in ["fog.R", "fog.G", "fog.B"].iter().enumerate() {
            channels.push(AnyChannel::new(*name, f16s(&|i| frame.fog[i][c])));
        }
    }

    let attributes = LayerAttributes {
        layer_position: Vec2(w.x0 as i32, w.y0 as i32),
        ..LayerAttributes::default()
    };
    let layer = Layer::new(
        (w.width() as usize, w.height() as usize),
        attributes,
        Encoding {
            compression: match compression {
                ExrCompression::Zip => Compression::ZIP1,
                ExrCompression::Rle => Compression::RLE,
                ExrCompression::Piz => Compression::PIZ,
                ExrCompression::Uncompressed => Compression::Uncompressed,
            },
            blocks: Blocks::ScanLines,
            line_order: LineOrder::Increasing,
        },
        AnyChannels::sort(channels.into_iter().collect()),
    );
    let image = Image::new(
        ImageAttributes::new(IntegerBounds::from_dimensions((
            frame.width as usize,
            frame.height as usize,
        ))),
        layer,
    );
    write_atomically(path, |file| {
        image
            .write()
            .to_buffered(BufWriter::new(file))
            .map_err(|e| e.to_string())
    })
}

/// Writes the beauty of the render window (the crop alone) as an 8-bit
/// RGB PNG, sRGB-encoded, clamped to [0, 1], alpha dropped (the beauty
/// already includes the background).
pub fn write_png(frame: &Frame, path: &Path) -> std::result::Result<(), RenderError> {
    let w = &frame.window;
    let mut bytes = Vec::with_capacity(w.pixels() * 3);
    for p in &frame.beauty {
        for &c in &p[..3] {
            bytes.push(to_srgb8(c));
        }
    }
    write_atomically(path, |file| {
        use image::ImageEncoder;
        let mut out = BufWriter::new(file);
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(
                &bytes,
                w.width(),
                w.height(),
                image::ExtendedColorType::Rgb8,
            )
            .map_err(|e| e.to_string())?;
        out.flush().map_err(|e| e.to_string())
    })
}

/// Linear [0, 1] to 8-bit sRGB (the IEC 61966-2-1 curve), rounding to
/// nearest; NaN goes to 0.
#[must_use]
pub fn to_srgb8(linear: f32) -> u8 {
    let c = if linear.is_nan() {
        0.0
    } else {
        linear.clamp(0.0, 1.0)
    };
    let s = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

/// Writes through `write` into a temporary file next to `path`, then renames
/// it onto `path`. On any error the temporary file is removed and `path` is
/// untouched.
fn write_atomically(
    path: &Path,
    write: impl FnOnce(&std::fs::File) -> std::result::Result<(), String>,
) -> std::result::Result<(), RenderError> {
    let fail = |message: String| RenderError::Output {
        path: path.to_path_buf(),
        message,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| fail("not a file name".into()))?
        .to_string_lossy();
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(|e| {
            fail(format!(
                "cannot create a temporary file in {}: {e}",
                dir.display()
            ))
        })?;
    write(tmp.as_file()).map_err(fail)?;
    tmp.as_file().sync_all().map_err(|e| fail(e.to_string()))?;
    // tempfile creates the file private (0600); give the image the mode of
    // the file it replaces, or the usual 0644.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let permissions = std::fs::metadata(path)
            .map(|m| m.permissions())
            .unwrap_or_else(|_| std::fs::Permissions::from_mode(0o644));
        tmp.as_file()
            .set_permissions(permissions)
            .map_err(|e| fail(e.to_string()))?;
    }
    tmp.persist(path).map_err(|e| fail(e.error.to_string()))?;
    Ok(())
}
