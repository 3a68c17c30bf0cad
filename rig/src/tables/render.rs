//! `[render]`: image size, sampling, the pixel filter and the frames of
//! the shot. Its values are the same for every frame: keys are an error
//! here (the table is read before the frame is known).

use super::super::error::{Error, ErrorKind};
use super::super::node::{Node, NodeKind};
use super::super::reader::{Arity, Bounds, TableReader, TableSpec, Val};
use crate::anim::{FrameRange, MAX_FRAME};
use crate::document::{PixelFilter, RenderSettings, Shading, Visibility};

/// Why `[render]` values cannot be keyed (the help of that error).
pub(crate) const CONSTANT: &str =
    "the [render] settings are the same for every frame and cannot be animated";

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "render",
    arity: Arity::Single,
    keys: &[
        "width",
        "height",
        "spp",
        "filter",
        "filter_radius",
        "background",
        "visibility",
        "shading",
        "frames",
    ],
    supersedes,
};

/// A later `filter` drops an earlier `filter_radius` (the default radius
/// differs per filter).
fn supersedes(key: &str, _value: &Node) -> &'static [&'static str] {
    match key {
        "filter" => &["filter_radius"],
        _ => &[],
    }
}

#[derive(Clone, Copy)]
enum Filter {
    Box,
    Triangle,
    Gaussian,
}

/// Largest image side, pixels.
const MAX_SIDE: i64 = 16384;
/// Most samples per pixel.
const MAX_SPP: i64 = 4096;

pub(crate) fn read(mut r: TableReader<'_>) -> Result<RenderSettings, Error> {
    let d = RenderSettings::default();
    let side = |r: &mut TableReader<'_>, key: &str, max: i64, default: u32| {
        // The bound keeps the value in u32.
        r.take(key)
            .map(|v| v.int(1, max).map(|i| i as u32))
            .transpose()
            .map(|x| x.unwrap_or(default))
    };
    let width = side(&mut r, "width", MAX_SIDE, d.width)?;
    let height = side(&mut r, "height", MAX_SIDE, d.height)?;
    let spp = side(&mut r, "spp", MAX_SPP, d.spp)?;
    let kind = r.word(
        "filter",
        &[
            ("box", Filter::Box),
            ("triangle", Filter::Triangle),
            ("gaussian", Filter::Gaussian),
        ],
    )?;
    let radius = r.f32("filter_radius", Bounds::POSITIVE)?;
    let filter = match kind.unwrap_or(Filter::Box) {
        Filter::Box => {
            if radius.is_some() {
                return Err(r.conflict(
                    "filter_radius",
                    "filter = \"box\"",
                    "the box filter covers exactly its pixel; use \"triangle\" or \"gaussian\"",
                ));
            }
            PixelFilter::Box
        }
        Filter::Triangle => PixelFilter::Triangle {
            radius: radius.unwrap_or(1.0),
        },
        Filter::Gaussian => PixelFilter::Gaussian {
            radius: radius.unwrap_or(1.5),
        },
    };
    let background = r.color_or("background", d.background)?;
    let visibility = r
        .word(
            "visibility",
            &[("raster", Visibility::Raster), ("trace", Visibility::Trace)],
        )?
        .unwrap_or(d.visibility);
    let shading = r
        .word(
            "shading",
            &[("sample", Shading::Sample), ("pixel", Shading::Pixel)],
        )?
        .unwrap_or(d.shading);
    let frames = r.take("frames").map(|v| read_frames(&v)).transpose()?;
    r.finish()?;
    Ok(RenderSettings {
        width,
        height,
        spp,
        filter,
        background,
        visibility,
        shading,
        frames,
    })
}

/// `frames = "1-48"`, `"1-48:4"`, `"12"`, or one integer.
fn read_frames(v: &Val<'_>) -> Result<FrameRange, Error> {
    let range = match &v.node.kind {
        NodeKind::Int(_) => FrameRange::single(v.int(-MAX_FRAME, MAX_FRAME)?),
        NodeKind::Str(s) => FrameRange::parse(s),
        _ => {
            return Err(v
                .error(
                    ErrorKind::WrongType,
                    format!("expected a frame range, got {}", v.node.kind.type_name()),
                )
                .with_help("write e.g. `frames = \"1-48\"`, `\"1-48:4\"` (every 4th) or `12`"))
        }
    };
    range.map_err(|e| v.error(ErrorKind::InvalidValue, e.message()))
}
