//! Writing a [`Frame`]: a multi-layer single-part OpenEXR and an 8-bit sRGB
//! PNG, each written to a temporary file in the destination's folder and
//! renamed over the destination only when complete, so a failed or
//! interrupted write never destroys an earlier image.
//!
//! # EXR layout (`../shared/DECISIONS.md`)
//! One part, by default ZIP-compressed single scanlines (measured at 1920 x
//! 1080 with three lights and half-float layers: the same size as 16-line
//! ZIP blocks in 40 % of the time, `docs/performance.md`; the other
//! compressions are in [`ExrCompression`]), channels:
//! - `R G B A`: the beauty, 32-bit float (so every viewer shows it);
//! - `<light>.R <light>.G <light>.B` per light;
//! - `Z`, `N.X N.Y N.Z`, `id` (−1 on a miss), `ultraviolet`;
//! - `fog.R fog.G fog.B`, when the scene has fog: the fog alone, for
//!   compositing. It is already part of each light's layer (a light's
//!   layer is its surface light plus its fog) and of the beauty: do not add
//!   it again.
//!
//! Every channel is a 32-bit float by default, so a light's layer holds any
//! value the beauty can and the layers sum to the beauty to f32 rounding.
//! [`ExrOptions::half`] (`--half`) writes the light layers, `fog.*`, `Z`,
//! `N.*` and `ultraviolet` as 16-bit half floats instead, for files less
//! than half the size with ZIP (24 MB instead of 63 MB, see
//! [`ExrCompression`]): those then keep about 3 significant digits and become
//! infinite above 65,504. The beauty and `id` stay 32-bit (a half float
//! counts objects exactly only to 2,048).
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
/// file size for writing time. The figures below are `examples/fig02.rig`
/// at 1920 x 1080 (three lights and fog, 22 channels) on 2 shared cores,
/// every channel 32-bit, then with [`ExrOptions::half`] in parentheses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ExrCompression {
    /// ZIP (deflate), one scanline per block: the smallest files, 63 MB
    /// (24 MB), written in 3.2 s (2.8 s). The default.
    #[default]
    Zip,
    /// Run-length encoding: about twice as fast to write as ZIP (1.7 s),
    /// about twice the size (138 MB; 57 MB).
    Rle,
    /// PIZ (wavelet and Huffman): slower than ZIP to write (5.4 s; 3.4 s)
    /// and larger (85 MB; 40 MB) on rendered images.
    Piz,
    /// No compression: the fastest to write (1.5 s), 3 times ZIP's size
    /// (182 MB; 112 MB).
    Uncompressed,
}

/// How [`write_exr_with`] writes an EXR. The default is what
/// [`write_exr`] writes: ZIP, every channel 32-bit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ExrOptions {
    /// How the scanlines are compressed (all lossless).
    pub compression: ExrCompression,
    /// Write the light layers, `fog.*`, `Z`, `N.*` and `ultraviolet` as
    /// 16-bit half floats (`--half`): smaller files, about 3 significant
    /// digits, infinite above 65,504, so the layers then sum to the beauty
    /// only to about 1e-3. The beauty and `id` stay 32-bit. `false` (the
    /// default): every channel 32-bit.
    pub half: bool,
}

/// Writes the frame's AOVs as one EXR with the default [`ExrOptions`]
/// (ZIP, every channel 32-bit; layout in the module doc).
pub fn write_exr(frame: &Frame, path: &Path) -> std::result::Result<(), RenderError> {
    write_exr_with(frame, path, ExrOptions::default())
}

/// Writes the frame's AOVs as one EXR (layout in the module doc), with the
/// compression and channel precision of `options`.
pub fn write_exr_with(
    frame: &Frame,
    path: &Path,
    options: ExrOptions,
) -> std::result::Result<(), RenderError> {
    let w = &frame.window;
    let n = w.pixels();
    let mut channels: Vec<AnyChannel<FlatSamples>> = Vec::new();
    let f32s = |f: &dyn Fn(usize) -> f32| FlatSamples::F32((0..n).map(f).collect());
    // The light layers, fog and AOVs: 32-bit, or half floats on request.
    let layer = |f: &dyn Fn(usize) -> f32| {
        if options.half {
            FlatSamples::F16((0..n).map(|i| f16::from_f32(f(i))).collect())
        } else {
            f32s(f)
        }
    };
    for (c, name) in ["R", "G", "B", "A"].iter().enumerate() {
        channels.push(AnyChannel::new(*name, f32s(&|i| frame.beauty[i][c])));
    }
    for light in &frame.lights {
        for (c, suffix) in ["R", "G", "B"].iter().enumerate() {
            let name = format!("{}.{suffix}", light.name);
            let text = Text::new_or_none(&name).ok_or_else(|| RenderError::Output {
                path: path.to_path_buf(),
                message: format!(
                    "light `{}` cannot name an EXR channel (non-ASCII or too long)",
                    light.name
                ),
            })?;
            channels.push(AnyChannel::new(text, layer(&|i| light.pixels[i][c])));
        }
    }
    channels.push(AnyChannel::new("Z", layer(&|i| frame.depth[i])));
    for (c, name) in ["N.X", "N.Y", "N.Z"].iter().enumerate() {
        channels.push(AnyChannel::new(*name, layer(&|i| frame.normal[i][c])));
    }
    channels.push(AnyChannel::new("id", f32s(&|i| frame.id[i])));
    channels.push(AnyChannel::new(
        "ultraviolet",
        layer(&|i| frame.ultraviolet[i]),
    ));
    if !frame.fog.is_empty() {
        for (c, name) in ["fog.R", "fog.G", "fog.B"].iter().enumerate() {
            channels.push(AnyChannel::new(*name, layer(&|i| frame.fog[i][c])));
        }
    }

    let attributes = LayerAttributes {
        layer_position: Vec2(w.x0 as i32, w.y0 as i32),
        ..LayerAttributes::default()
    };
    let part = Layer::new(
        (w.width() as usize, w.height() as usize),
        attributes,
        Encoding {
            compression: match options.compression {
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
        part,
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
