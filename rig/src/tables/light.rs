//! `[[light]]`: one light of the model (section 2): placement, shape,
//! cuton/cutoff, dropoff, direction, properties, the blockers, shadows and
//! textures it uses, selection, and its fog and surface switches.

use super::super::error::{Error, ErrorKind};
use super::super::node::{Node, NodeKind};
use super::super::reader::{closest, Arity, Bounds, TableReader, TableSpec};
use super::frame::read_placement;
use super::{error_at_first, read_edges, read_side_edges, EDGE_CURVES, LAMP_EDGE_KEYS};
use crate::document::Document;
use glam::Vec2;
use lightrig::{CutParams, EdgeCurve, LightDesc, LightParams, Rays, ShapeParams};

/// Names a light may not have: the EXR layers of the output
/// (case-sensitive, exact).
pub const RESERVED_NAMES: [&str; 10] = [
    "R",
    "G",
    "B",
    "A",
    "Z",
    "N",
    "id",
    "ultraviolet",
    "fog",
    "beauty",
];

/// Keys that describe the shape; an error on a light with
/// `shape = "none"`.
const SHAPE_KEYS: [&str; 19] = [
    "width",
    "height",
    "angle",
    "width_edge",
    "height_edge",
    "left_edge",
    "right_edge",
    "top_edge",
    "bottom_edge",
    "roundness",
    "shear",
    "lamp_width",
    "lamp_height",
    "lamp_width_edge",
    "lamp_height_edge",
    "lamp_left_edge",
    "lamp_right_edge",
    "lamp_top_edge",
    "lamp_bottom_edge",
];

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "light",
    arity: Arity::Named,
    keys: &[
        "name",
        "enabled",
        "from",
        "to",
        "up",
        "transform",
        "shape",
        "width",
        "height",
        "angle",
        "width_edge",
        "height_edge",
        "left_edge",
        "right_edge",
        "top_edge",
        "bottom_edge",
        "roundness",
        "edge_curve",
        "shear",
        "lamp_width",
        "lamp_height",
        "lamp_width_edge",
        "lamp_height_edge",
        "lamp_left_edge",
        "lamp_right_edge",
        "lamp_top_edge",
        "lamp_bottom_edge",
        "cuton",
        "cuton_edge",
        "cutoff",
        "cutoff_edge",
        "beam_distribution",
        "falloff",
        "falloff_distance",
        "max_intensity",
        "intensity",
        "intensity_at",
        "color",
        "ultraviolet",
        "id",
        "ambient",
        "diffuse",
        "specular",
        "rays",
        "ray_direction",
        "blockers",
        "shadows",
        "textures",
        "include",
        "exclude",
        "fog",
        "fog_scale",
        "surfaces",
    ],
    supersedes,
};

/// Keys of a later layer that replace groups of earlier keys: `angle` and
/// `width`/`height`; `transform` and `from`/`to`/`up`; `rays` and
/// `ray_direction`; `shape = "none"` drops every shape key; `fog = false`
/// drops `fog_scale`.
fn supersedes(key: &str, value: &Node) -> &'static [&'static str] {
    match key {
        "angle" => &["width", "height"],
        "width" | "height" => &["angle"],
        "transform" => &["from", "to", "up"],
        "from" | "to" | "up" => &["transform"],
        "rays" => &["ray_direction"],
        "ray_direction" => &["rays"],
        "shape" if matches!(&value.kind, NodeKind::Str(s) if s == "none") => &SHAPE_KEYS,
        "fog" if matches!(value.kind, NodeKind::Bool(false)) => &["fog_scale"],
        _ => &[],
    }
}

/// Reads a light; `doc` holds the blockers, shadows and textures it may
/// reference.
pub(crate) fn read(mut r: TableReader<'_>, doc: &Document) -> Result<LightDesc, Error> {
    let name = r.name().to_owned();
    check_name(&r, &name)?;
    let enabled = r.bool_or("enabled", true)?;
    let placement = read_placement(&mut r, "a light")?;
    let shaped = r
        .word("shape", &[("superellipse", true), ("none", false)])?
        .unwrap_or(true);
    let edge_curve = r.word("edge_curve", &EDGE_CURVES)?.unwrap_or_default();
    let shape = if shaped {
        Some(read_shape(&mut r, edge_curve)?)
    } else {
        if let Some(k) = SHAPE_KEYS.iter().find(|k| r.has(k)) {
            return Err(r
                .conflict(
                    k,
                    "shape = \"none\"",
                    "a shapeless light fills all of space",
                )
                .with_help("remove it, or drop `shape = \"none\"`"));
        }
        None
    };
    let cut = read_cut(&mut r, edge_curve)?;
    let d = LightParams::default();
    let n = Bounds::NON_NEG;
    let beam_distribution = r.f32_or("beam_distribution", n, d.beam_distribution)?;
    let falloff = r.f32_or("falloff", n, d.falloff)?;
    let falloff_distance = r.f32_or("falloff_distance", Bounds::POSITIVE, d.falloff_distance)?;
    let max_intensity = r.f32("max_intensity", Bounds::POSITIVE)?;
    let intensity = r.f32_or("intensity", n, d.intensity)?;
    let intensity_at = r.vec3("intensity_at", Bounds::ANY)?;
    let color = r.color_or("color", d.color)?;
    let ultraviolet = r.f32_or("ultraviolet", n, d.ultraviolet)?;
    let id = r
        .take("id")
        .map(|v| v.int(i64::MIN, i64::MAX))
        .transpose()?
        .unwrap_or(d.id);
    let ambient = r.f32_or("ambient", n, d.ambient)?;
    let diffuse = r.f32_or("diffuse", n, d.diffuse)?;
    let specular = r.f32_or("specular", n, d.specular)?;
    let rays = read_rays(&mut r)?;
    let blocker_names: Vec<&str> = doc.blockers.iter().map(|b| b.name.as_str()).collect();
    let blockers = read_refs(&mut r, "blockers", "blocker", &blocker_names)?;
    let shadow_names: Vec<&str> = doc.shadows.iter().map(|s| s.name.as_str()).collect();
    let shadows = read_refs(&mut r, "shadows", "shadow", &shadow_names)?;
    let texture_names: Vec<&str> = doc.textures.iter().map(|t| t.name.as_str()).collect();
    let textures = read_refs(&mut r, "textures", "texture", &texture_names)?;
    let include = r.globs_or("include", &["*"])?;
    let exclude = r.globs_or("exclude", &[])?;
    let (fog, fog_scale, surfaces) = read_fog_switches(&mut r)?;
    r.finish()?;
    Ok(LightDesc {
        name,
        enabled,
        params: LightParams {
            placement,
            shape,
            cut,
            beam_distribution,
            falloff,
            falloff_distance,
            max_intensity,
            intensity,
            intensity_at,
            color,
            ultraviolet,
            id,
            ambient,
            diffuse,
            specular,
            rays,
        },
        blockers,
        include,
        exclude,
        shadows,
        textures,
        fog,
        fog_scale,
        surfaces,
    })
}

/// Light names become EXR layer names: not a reserved layer, no `.`.
fn check_name(r: &TableReader<'_>, name: &str) -> Result<(), Error> {
    let at_name = |message: String| match r.peek("name") {
        Some(v) => v.error(ErrorKind::ReservedName, message),
        None => r.header_error(ErrorKind::ReservedName, message),
    };
    if RESERVED_NAMES.contains(&name) {
        let list = RESERVED_NAMES.join(" ");
        return Err(
            at_name(format!("{name:?} is a reserved EXR layer name ({list})"))
                .with_help(format!("call it e.g. \"{name}_light\"")),
        );
    }
    if name.contains('.') {
        return Err(at_name(format!(
            "{name:?} contains `.`, which separates EXR layer names from channels"
        )));
    }
    Ok(())
}

fn read_shape(r: &mut TableReader<'_>, edge_curve: EdgeCurve) -> Result<ShapeParams, Error> {
    let d = ShapeParams::default();
    let n = Bounds::NON_NEG;
    if r.has("angle") {
        if let Some(k) = ["width", "height"].iter().find(|k| r.has(k)) {
            return Err(r.conflict(
                "angle",
                k,
                "`angle` sets both width and height (to tan(angle))",
            ));
        }
    }
    let (width, height) =
        match r.f32("angle", Bounds::new(0.0, true, 90.0, true).unit("degrees"))? {
            Some(deg) => {
                let t = deg.to_radians().tan();
                (t, t)
            }
            None => (
                r.f32_or("width", n, d.width)?,
                r.f32_or("height", n, d.height)?,
            ),
        };
    let edges = read_edges(r, d.edges.left)?;
    let roundness = r.f32_or("roundness", Bounds::UNIT, d.roundness)?;
    let shear = r
        .take("shear")
        .map(|v| v.vec2(Bounds::ANY))
        .transpose()?
        .unwrap_or(Vec2::ZERO);
    let lamp_width = r.f32_or("lamp_width", n, d.lamp_width)?;
    let lamp_height = r.f32_or("lamp_height", n, d.lamp_height)?;
    let lamp_edges = read_side_edges(r, LAMP_EDGE_KEYS, 0.0)?;
    Ok(ShapeParams {
        width,
        height,
        edges,
        roundness,
        edge_curve,
        shear,
        lamp_width,
        lamp_height,
        lamp_edges,
    })
}

fn read_cut(r: &mut TableReader<'_>, edge_curve: EdgeCurve) -> Result<CutParams, Error> {
    let n = Bounds::NON_NEG;
    let cuton = r.f32("cuton", n)?;
    let cuton_edge = r.f32_or("cuton_edge", n, 0.0)?;
    let cutoff = r.f32("cutoff", Bounds::POSITIVE)?;
    let cutoff_edge = r.f32_or("cutoff_edge", n, 0.0)?;
    if let (Some(on), Some(off)) = (cuton, cutoff) {
        if off <= on {
            return Err(error_at_first(
                r,
                &["cutoff", "cuton"],
                ErrorKind::OutOfRange,
                format!("`cutoff` ({off}) must be greater than `cuton` ({on})"),
            ));
        }
    }
    Ok(CutParams {
        cuton,
        cuton_edge,
        cutoff,
        cutoff_edge,
        edge_curve,
    })
}

#[derive(Clone, Copy)]
enum RayKind {
    Radial,
    Parallel,
}

fn read_rays(r: &mut TableReader<'_>) -> Result<Rays, Error> {
    let kind = r.word(
        "rays",
        &[("radial", RayKind::Radial), ("parallel", RayKind::Parallel)],
    )?;
    let direction = r.direction("ray_direction")?;
    Ok(match (kind, direction) {
        (Some(RayKind::Radial), Some(_)) => {
            return Err(r.conflict(
                "ray_direction",
                "rays = \"radial\"",
                "a ray direction makes the rays parallel",
            ))
        }
        (_, Some(d)) => Rays::ParallelTo(d),
        (Some(RayKind::Parallel), None) => Rays::Parallel,
        (Some(RayKind::Radial) | None, None) => Rays::Radial,
    })
}

/// `fog`, `fog_scale` and `surfaces`. A light that lights neither
/// surfaces nor fog is a conflict (`enabled = false` mutes a light), and so
/// is a fog scale on a light that does not scatter in fog.
fn read_fog_switches(r: &mut TableReader<'_>) -> Result<(bool, f32, bool), Error> {
    let d = LightDesc::default();
    let fog = r.bool_or("fog", d.fog)?;
    if !fog && r.has("fog_scale") {
        return Err(r.conflict(
            "fog_scale",
            "fog = false",
            "the light does not scatter in fog",
        ));
    }
    let fog_scale = r.f32_or("fog_scale", Bounds::NON_NEG, d.fog_scale)?;
    let surfaces = r.bool_or("surfaces", d.surfaces)?;
    if !fog && !surfaces {
        return Err(r
            .conflict(
                "surfaces",
                "fog = false",
                "the light would light neither surfaces nor fog",
            )
            .with_help("to mute a light, write `enabled = false`"));
    }
    Ok((fog, fog_scale, surfaces))
}

/// A list of names under `key` (one string or an array), each naming a
/// `[[kind]]` table of `existing`, none twice.
fn read_refs(
    r: &mut TableReader<'_>,
    key: &str,
    kind: &str,
    existing: &[&str],
) -> Result<Vec<String>, Error> {
    let Some(v) = r.take(key) else {
        return Ok(Vec::new());
    };
    let mut names: Vec<String> = Vec::new();
    for (name, item) in v.strings()? {
        if !existing.contains(&name) {
            let help = match closest(name, existing.iter().copied()) {
                Some(best) => format!("did you mean {best:?}?"),
                None if existing.is_empty() => format!("define it in a [[{kind}]] table"),
                None => {
                    let all: Vec<String> = existing.iter().map(|n| format!("{n:?}")).collect();
                    format!("the {kind}s are {}", all.join(", "))
                }
            };
            return Err(item
                .error(
                    ErrorKind::UnknownReference,
                    format!("no [[{kind}]] named {name:?}"),
                )
                .with_help(help));
        }
        if names.iter().any(|n| n == name) {
            return Err(item.error(
                ErrorKind::DuplicateName,
                format!("{kind} {name:?} is listed twice"),
            ));
        }
        names.push(name.to_owned());
    }
    Ok(names)
}
