//! `[[shadow]]`: one volume of darkness (section 2.3), a shadow map or ray
//! traced, with a camera of its own (or its light's), a density, a color
//! and the objects that cast into it.

use super::super::error::Error;
use super::super::node::{Node, NodeKind};
use super::super::reader::{Arity, Bounds, TableReader, TableSpec};
use super::frame::{frame_supersedes, read_frame};
use super::read_path;
use glam::Vec3;
use lightrig::{ShadowDesc, ShadowMethod};

/// Keys only a shadow map has.
const MAP_KEYS: [&str; 5] = ["resolution", "blur", "slope_bias", "file", "save"];
/// Keys only a ray-traced shadow has.
const RAYTRACED_KEYS: [&str; 1] = ["soft_radius"];

/// The largest map side, texels.
const MAX_RESOLUTION: u32 = 16384;
/// The most PCF taps or shadow rays per lookup.
const MAX_SAMPLES: u32 = 256;

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "shadow",
    arity: Arity::Named,
    keys: &[
        "name",
        "method",
        "resolution",
        "blur",
        "samples",
        "bias",
        "slope_bias",
        "file",
        "save",
        "soft_radius",
        "from",
        "to",
        "up",
        "transform",
        "projection",
        "width",
        "height",
        "angle",
        "shear",
        "density",
        "color",
        "include",
        "exclude",
    ],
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

#[derive(Clone, Copy, PartialEq, Eq)]
enum Method {
    Map,
    Raytraced,
}

pub(crate) fn read(mut r: TableReader<'_>) -> Result<ShadowDesc, Error> {
    let written = r.has("method");
    let method = r
        .word(
            "method",
            &[("map", Method::Map), ("raytraced", Method::Raytraced)],
        )?
        .unwrap_or(Method::Map);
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
    let density = r.f32_or("density", Bounds::UNIT, 1.0)?;
    let color = r.color_or("color", Vec3::ZERO)?;
    let include = r.globs_or("include", &["*"])?;
    let exclude = r.globs_or("exclude", &[])?;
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
    let n = Bounds::NON_NEG;
    let resolution = r.u32_or("resolution", 1, MAX_RESOLUTION, 1024)?;
    let blur = r.f32_or("blur", n, 0.002)?;
    let samples = r.u32_or("samples", 1, MAX_SAMPLES, 16)?;
    let bias = r.f32_or("bias", n, 0.02)?;
    let slope_bias = r.f32_or("slope_bias", n, 1.0)?;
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
    let n = Bounds::NON_NEG;
    Ok(ShadowMethod::Raytraced {
        soft_radius: r.f32_or("soft_radius", n, 0.0)?,
        samples: r.u32_or("samples", 1, MAX_SAMPLES, 16)?,
        bias: r.f32_or("bias", n, 1e-3)?,
    })
}
