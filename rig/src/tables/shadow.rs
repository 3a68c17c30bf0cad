//! `[[shadow]]`: one volume of darkness (section 2.3), a shadow map or ray
//! traced, with a camera of its own (or its light's), a density, a color
//! and the objects that cast into it.

use super::super::error::Error;
use super::super::node::{Node, NodeKind};
use super::super::reader::{Arity, TableReader, TableSpec};
use super::frame::{frame_supersedes, read_frame, FRAME};
use super::read_path;
use crate::keys::default::{color, integer, names, number, word};
use crate::keys::Group::Other;
use crate::keys::KeyKind::{Color, Globs, Path, Word};
use crate::keys::{int, join, key, name_key, words, KeyInfo, NON_NEG, UNIT};
use lightrig::{ShadowDesc, ShadowMethod};

/// Keys only a shadow map has.
const MAP_KEYS: [&str; 5] = ["resolution", "blur", "slope_bias", "file", "save"];
/// Keys only a ray-traced shadow has.
const RAYTRACED_KEYS: [&str; 1] = ["soft_radius"];

/// The largest map side, texels.
const MAX_RESOLUTION: i64 = 16384;
/// The most PCF taps or shadow rays per lookup.
const MAX_SAMPLES: i64 = 256;
/// The constant depth bias of a map, world units (its row has no default:
/// a ray-traced shadow's differs).
const MAP_BIAS: f32 = 0.02;
/// The ray offset of a ray-traced shadow, world units.
const RAYTRACED_BIAS: f32 = 1e-3;

#[derive(Clone, Copy, PartialEq, Eq)]
enum Method {
    Map,
    Raytraced,
}

const METHODS: [(&str, Method); 2] = [("map", Method::Map), ("raytraced", Method::Raytraced)];

const HEAD: &[KeyInfo] = &[
    name_key("unique among shadows in a file"),
    key("method", Other, Word(&words(&METHODS)), word("map"), "",
        "a depth map seen from the shadow camera, or occlusion rays through the scene"),
    key("resolution", Other, int(1, MAX_RESOLUTION), integer(1024), "texels",
        "map size, texels per side (map only)"),
    key("blur", Other, NON_NEG, number(0.002), "",
        "PCF filter width as a fraction of the map's width, >= 0 (map only)"),
    key("samples", Other, int(1, MAX_SAMPLES), integer(16), "",
        "PCF taps of a map, or rays per lookup of a soft ray-traced shadow"),
    key("bias", Other, NON_NEG, None, "world units",
        "depth bias of a map (default 0.02), or ray-start offset of a ray-traced shadow (default 0.001), >= 0"),
    key("slope_bias", Other, NON_NEG, number(1.0), "", "slope-scaled depth bias, >= 0 (map only)"),
    key("file", Other, Path, None, "",
        "a depth-map EXR to read instead of rendering the map (map only)"),
    key("save", Other, Path, None, "",
        "also write the rendered map to this EXR; not with `file` (map only)"),
    key("soft_radius", Other, NON_NEG, number(0.0), "world units",
        "radius of the disk around the shadow's origin that rays sample, >= 0 (ray-traced only)"),
];

const TAIL: &[KeyInfo] = &[
    key(
        "density",
        Other,
        UNIT,
        number(1.0),
        "",
        "in [0, 1]: how much light the shadow stops",
    ),
    key(
        "color",
        Other,
        Color,
        color([0.0, 0.0, 0.0]),
        "",
        "what shadowed light turns into, linear RGB",
    ),
    key(
        "include",
        Other,
        Globs,
        names(&["*"]),
        "",
        "object names that cast into this shadow",
    ),
    key(
        "exclude",
        Other,
        Globs,
        names(&[]),
        "",
        "object names left out of this shadow",
    ),
];

const KEYS: [KeyInfo; 23] = join(&[HEAD, &FRAME, TAIL]);

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "shadow",
    arity: Arity::Named,
    keys: &KEYS,
    supersedes,
};

/// A later `method` drops the earlier keys of the other method; the frame
/// keys supersede as a light's do.
fn supersedes(key: &str, value: &Node) -> &'static [&'static str] {
    match (key, &value.kind) {
        ("method", NodeKind::Str(s)) if s == "raytraced" => &MAP_KEYS,
        ("method", NodeKind::Str(s)) if s == "map" => &RAYTRACED_KEYS,
        _ => frame_supersedes(key, value),
    }
}

pub(crate) fn read(mut r: TableReader<'_>) -> Result<ShadowDesc, Error> {
    let written = r.has("method");
    let method = r.word_or_default("method", &METHODS)?;
    let method = match method {
        Method::Map => {
            if let Some(k) = RAYTRACED_KEYS.iter().find(|k| r.has(k)) {
                let other = if written {
                    "method = \"map\""
                } else {
                    "method = \"map\" (the default)"
                };
                return Err(r
                    .conflict(k, other, "it is a key of ray-traced shadows")
                    .with_help("set `method = \"raytraced\"` for soft ray-traced shadows"));
            }
            read_map(&mut r)?
        }
        Method::Raytraced => {
            if let Some(k) = MAP_KEYS.iter().find(|k| r.has(k)) {
                return Err(r
                    .conflict(k, "method = \"raytraced\"", "it is a key of shadow maps")
                    .with_help("remove it, or use `method = \"map\"`"));
            }
            read_raytraced(&mut r)?
        }
    };
    let camera = read_frame(&mut r, "a shadow camera")?;
    let density = r.number("density")?;
    let color = r.color("color")?;
    let include = r.globs("include")?;
    let exclude = r.globs("exclude")?;
    let shadow = ShadowDesc {
        name: r.name().to_owned(),
        method,
        camera,
        density,
        color,
        include,
        exclude,
    };
    r.finish()?;
    Ok(shadow)
}

fn read_map(r: &mut TableReader<'_>) -> Result<ShadowMethod, Error> {
    let resolution = r.count("resolution")?;
    let blur = r.number("blur")?;
    let samples = r.count("samples")?;
    let bias = r.number_opt("bias")?.unwrap_or(MAP_BIAS);
    let slope_bias = r.number("slope_bias")?;
    if r.has("file") && r.has("save") {
        return Err(r
            .conflict(
                "save",
                "file",
                "a map read from `file` is not rendered, so there is nothing to save",
            )
            .with_help("render and save it once with `save`, then read it with `file`"));
    }
    let file = read_path(r, "file")?;
    let save = read_path(r, "save")?;
    Ok(ShadowMethod::Map {
        resolution,
        blur,
        samples,
        bias,
        slope_bias,
        file,
        save,
    })
}

fn read_raytraced(r: &mut TableReader<'_>) -> Result<ShadowMethod, Error> {
    Ok(ShadowMethod::Raytraced {
        soft_radius: r.number("soft_radius")?,
        samples: r.count("samples")?,
        bias: r.number_opt("bias")?.unwrap_or(RAYTRACED_BIAS),
    })
}
