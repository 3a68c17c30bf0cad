//! `[render]`: image size, sampling, the pixel filter and the frames of
//! the shot. Its values are the same for every frame: keys are an error
//! here (the table is read before the frame is known).

use super::super::error::{Error, ErrorKind};
use super::super::node::{Node, NodeKind};
use super::super::reader::{Arity, TableReader, TableSpec, Val};
use crate::anim::{FrameRange, MAX_FRAME};
use crate::document::{PixelFilter, RenderSettings, Shading, Visibility};
use crate::keys::default::{color, integer, word};
use crate::keys::Group::Other;
use crate::keys::KeyKind::{Color, Toml, Word};
use crate::keys::{int, key, words, KeyInfo, POSITIVE};

/// Why `[render]` values cannot be keyed (the help of that error).
pub(crate) const CONSTANT: &str =
    "the [render] settings are the same for every frame and cannot be animated";

#[derive(Clone, Copy)]
enum Filter {
    Box,
    Triangle,
    Gaussian,
}

const FILTERS: [(&str, Filter); 3] = [
    ("box", Filter::Box),
    ("triangle", Filter::Triangle),
    ("gaussian", Filter::Gaussian),
];

const VISIBILITIES: [(&str, Visibility); 2] =
    [("raster", Visibility::Raster), ("trace", Visibility::Trace)];

const SHADINGS: [(&str, Shading); 2] = [("sample", Shading::Sample), ("pixel", Shading::Pixel)];

/// Largest image side, pixels.
const MAX_SIDE: i64 = 16384;
/// Most samples per pixel.
const MAX_SPP: i64 = 4096;
/// The radius of a triangle filter without `filter_radius`, pixels.
const TRIANGLE_RADIUS: f32 = 1.0;
/// The radius of a Gaussian filter without `filter_radius`, pixels.
const GAUSSIAN_RADIUS: f32 = 1.5;

const KEYS: &[KeyInfo] = &[
    key("width", Other, int(1, MAX_SIDE), integer(640), "pixels", "image width"),
    key("height", Other, int(1, MAX_SIDE), integer(360), "pixels", "image height"),
    key("spp", Other, int(1, MAX_SPP), integer(4), "", "samples per pixel"),
    key("filter", Other, Word(&words(&FILTERS)), word("box"), "", "pixel reconstruction filter"),
    key("filter_radius", Other, POSITIVE, None, "pixels",
        "> 0; not with \"box\"; default 1.0 triangle, 1.5 gaussian"),
    key("background", Other, Color, color([0.0, 0.0, 0.0]), "", "linear RGB, >= 0"),
    key("visibility", Other, Word(&words(&VISIBILITIES)), word("raster"), "",
        "how camera samples find their surface: rasterized and confirmed, or traced"),
    key("shading", Other, Word(&words(&SHADINGS)), word("sample"), "",
        "where the lights are evaluated: at every camera sample, or about once per surface per pixel"),
    key("frames", Other, Toml, None, "",
        "the shot's frames: \"1-48\", \"1-48:4\" (every 4th), \"12\" or 12; none is frame 1"),
];

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "render",
    arity: Arity::Single,
    keys: KEYS,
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

pub(crate) fn read(mut r: TableReader<'_>) -> Result<RenderSettings, Error> {
    let width = r.count("width")?;
    let height = r.count("height")?;
    let spp = r.count("spp")?;
    let kind = r.word_or_default("filter", &FILTERS)?;
    let radius = r.number_opt("filter_radius")?;
    let filter = match kind {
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
            radius: radius.unwrap_or(TRIANGLE_RADIUS),
        },
        Filter::Gaussian => PixelFilter::Gaussian {
            radius: radius.unwrap_or(GAUSSIAN_RADIUS),
        },
    };
    let background = r.color("background")?;
    let visibility = r.word_or_default("visibility", &VISIBILITIES)?;
    let shading = r.word_or_default("shading", &SHADINGS)?;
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
