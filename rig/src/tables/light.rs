//! `[[light]]`: one light of the model (section 2): placement, shape,
//! cuton/cutoff, dropoff, direction, properties, the blockers, shadows and
//! textures it uses, selection, and its fog and surface switches.

use super::super::error::{Error, ErrorKind};
use super::super::node::{Node, NodeKind};
use super::super::reader::{closest, Arity, TableReader, TableSpec};
use super::frame::read_placement;
use super::{error_at_first, read_edges, read_side_edges, EDGE_CURVES, LAMP_EDGE_KEYS};
use crate::document::Document;
use crate::keys::default::{boolean, color, integer, names, number, vec2, vec3, word};
use crate::keys::Group::*;
use crate::keys::KeyKind::{Bool, Color, Globs, Names, Transform, Vec2, Vec3, Word};
use crate::keys::{int, key, name_key, range, words, KeyInfo, NON_NEG, POSITIVE, UNIT};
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

/// What a shape is: a superellipse, or none (the light fills all of
/// space).
const SHAPES: [(&str, bool); 2] = [("superellipse", true), ("none", false)];

#[derive(Clone, Copy)]
enum RayKind {
    Radial,
    Parallel,
}

const RAYS: [(&str, RayKind); 2] = [("radial", RayKind::Radial), ("parallel", RayKind::Parallel)];

/// Every key of a light, grouped as the paper's sections (and
/// `docs/rig-format.md`'s headings).
const KEYS: &[KeyInfo] = &[
    name_key("unique among lights in a file; not empty, no `.`, not a reserved EXR layer name"),
    key("enabled", Selection, Bool, boolean(true), "", "`false` mutes the light"),
    key("from", Placement, Vec3, vec3([0.0, 0.0, 0.0]), "world units", "the apex, world"),
    key("to", Placement, Vec3, None, "world units",
        "the aim point, world; != `from`; default `from + [0, -1, 0]` (straight down)"),
    key("up", Placement, Vec3, None, "",
        "roll reference, not parallel to the axis; default [0, 1, 0], or [0, 0, -1] when the axis is vertical"),
    key("transform", Placement, Transform, None, "",
        "`world_from_light`, 4 rows of 4 numbers, row-major, affine and invertible; not with `from`/`to`/`up`"),
    key("shape", Shape, Word(&words(&SHAPES)), word("superellipse"), "",
        "`\"none\"` makes a light with no shape, which fills all of space"),
    key("width", Shape, NON_NEG, number(0.5), "",
        "inner half-width at z = 1 (tangent of the half-angle), >= 0"),
    key("height", Shape, NON_NEG, number(0.5), "", "inner half-height at z = 1, >= 0"),
    key("angle", Shape, range(0.0, false, 90.0, false), None, "degrees",
        "half-angle in (0, 90): sets `width = height = tan(angle)`; not with `width`/`height`"),
    key("width_edge", Shape, NON_NEG, number(0.1), "",
        "soft zone outside the inner curve on the left and right, at z = 1, >= 0"),
    key("height_edge", Shape, NON_NEG, number(0.1), "", "soft zone on the top and bottom, >= 0"),
    key("left_edge", Shape, NON_NEG, None, "", "the left (+x) soft zone, >= 0; default `width_edge`"),
    key("right_edge", Shape, NON_NEG, None, "", "the right (-x) soft zone, >= 0; default `width_edge`"),
    key("top_edge", Shape, NON_NEG, None, "", "the top (+y) soft zone, >= 0; default `height_edge`"),
    key("bottom_edge", Shape, NON_NEG, None, "", "the bottom (-y) soft zone, >= 0; default `height_edge`"),
    key("roundness", Shape, UNIT, number(1.0), "", "d in [0, 1]: 1 an ellipse, 0 a rectangle"),
    key("edge_curve", Shape, Word(&words(&EDGE_CURVES)), word("smoothstep"), "",
        "the curve of the soft edges and of the cuton/cutoff zones"),
    key("shear", Shape, Vec2, vec2([0.0, 0.0]), "",
        "centre offset on the z = 1 plane (window and doorway effects)"),
    key("lamp_width", Shape, NON_NEG, number(0.0), "light-space units",
        "half-width of the lamp face at z = 0 (a truncated pyramid), >= 0"),
    key("lamp_height", Shape, NON_NEG, number(0.0), "light-space units",
        "half-height of the lamp face at z = 0, >= 0"),
    key("lamp_width_edge", Shape, NON_NEG, number(0.0), "light-space units",
        "soft zone of the lamp face on the left and right, at z = 0, >= 0"),
    key("lamp_height_edge", Shape, NON_NEG, number(0.0), "light-space units",
        "soft zone of the lamp face on the top and bottom, >= 0"),
    key("lamp_left_edge", Shape, NON_NEG, None, "light-space units",
        "the lamp face's left soft zone, >= 0; default `lamp_width_edge`"),
    key("lamp_right_edge", Shape, NON_NEG, None, "light-space units",
        "the lamp face's right soft zone, >= 0; default `lamp_width_edge`"),
    key("lamp_top_edge", Shape, NON_NEG, None, "light-space units",
        "the lamp face's top soft zone, >= 0; default `lamp_height_edge`"),
    key("lamp_bottom_edge", Shape, NON_NEG, None, "light-space units",
        "the lamp face's bottom soft zone, >= 0; default `lamp_height_edge`"),
    key("cuton", Cut, NON_NEG, None, "light-space units", "near truncation along the axis, >= 0; none when absent"),
    key("cuton_edge", Cut, NON_NEG, number(0.0), "light-space units",
        "width of the soft zone before `cuton`, >= 0"),
    key("cutoff", Cut, POSITIVE, None, "light-space units",
        "far truncation, > 0, beyond `cuton`; none when absent"),
    key("cutoff_edge", Cut, NON_NEG, number(0.0), "light-space units",
        "width of the soft zone after `cutoff`, >= 0"),
    key("beam_distribution", Dropoff, NON_NEG, number(0.0), "",
        "exponent n >= 0 of the normalized cosine across the beam; 0 = none"),
    key("falloff", Dropoff, NON_NEG, number(0.0), "", "distance-falloff exponent alpha >= 0; 0 = none"),
    key("falloff_distance", Dropoff, POSITIVE, number(1.0), "light-space units", "canonical distance L > 0"),
    key("max_intensity", Dropoff, POSITIVE, None, "",
        "M > 0, the smooth clamp's value at distance 0; default 2 × `intensity`"),
    key("intensity", Properties, NON_NEG, number(1.0), "",
        "K >= 0: at distance L with falloff, everywhere without"),
    key("intensity_at", Properties, Vec3, None, "world units",
        "world point that receives exactly `intensity`; none when absent"),
    key("color", Properties, Color, color([1.0, 1.0, 1.0]), "", "linear RGB, >= 0"),
    key("ultraviolet", Properties, NON_NEG, number(0.0), "", "the extra \"ultraviolet\" channel, >= 0"),
    key("id", Properties, int(i64::MIN, i64::MAX), integer(0), "",
        "a light id materials may react to; several lights may share one"),
    key("ambient", Properties, NON_NEG, number(0.0), "", "scale of the ambient effect, >= 0"),
    key("diffuse", Properties, NON_NEG, number(1.0), "", "scale of the diffuse effect, >= 0"),
    key("specular", Properties, NON_NEG, number(1.0), "", "scale of the specular effect, >= 0"),
    key("rays", Direction, Word(&words(&RAYS)), word("radial"), "",
        "rays from the apex, or parallel to the axis"),
    key("ray_direction", Direction, Vec3, None, "",
        "world direction the light travels (non-zero): parallel rays along it; not with `rays = \"radial\"`"),
    key("blockers", Blockers, Names { table: "blocker" }, names(&[]), "",
        "names of `[[blocker]]` tables, applied in order"),
    key("shadows", Shadows, Names { table: "shadow" }, names(&[]), "",
        "names of `[[shadow]]` tables whose volumes of darkness inhibit this light"),
    key("textures", Textures, Names { table: "texture" }, names(&[]), "",
        "names of `[[texture]]` tables projected through this light, in order"),
    key("include", Selection, Globs, names(&["*"]), "", "object names the light lights"),
    key("exclude", Selection, Globs, names(&[]), "", "object names it does not light"),
    key("fog", Fog, Bool, boolean(true), "", "whether the light scatters in the scene's `[fog]`"),
    key("fog_scale", Fog, NON_NEG, number(1.0), "",
        "scale of the light's fog contribution, >= 0; not with `fog = false`"),
    key("surfaces", Fog, Bool, boolean(true), "",
        "whether the light illuminates surfaces; `false` makes a fog-only light"),
];

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "light",
    arity: Arity::Named,
    keys: KEYS,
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
    let enabled = r.boolean("enabled")?;
    let placement = read_placement(&mut r, "a light")?;
    let shaped = r.word_or_default("shape", &SHAPES)?;
    let edge_curve = r.word_or_default("edge_curve", &EDGE_CURVES)?;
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
    let beam_distribution = r.number("beam_distribution")?;
    let falloff = r.number("falloff")?;
    let falloff_distance = r.number("falloff_distance")?;
    let max_intensity = r.number_opt("max_intensity")?;
    let intensity = r.number("intensity")?;
    let intensity_at = r.vec3_opt("intensity_at")?;
    let color = r.color("color")?;
    let ultraviolet = r.number("ultraviolet")?;
    let id = r.integer("id")?;
    let ambient = r.number("ambient")?;
    let diffuse = r.number("diffuse")?;
    let specular = r.number("specular")?;
    let rays = read_rays(&mut r)?;
    let blocker_names: Vec<&str> = doc.blockers.iter().map(|b| b.name.as_str()).collect();
    let blockers = read_refs(&mut r, "blockers", "blocker", &blocker_names)?;
    let shadow_names: Vec<&str> = doc.shadows.iter().map(|s| s.name.as_str()).collect();
    let shadows = read_refs(&mut r, "shadows", "shadow", &shadow_names)?;
    let texture_names: Vec<&str> = doc.textures.iter().map(|t| t.name.as_str()).collect();
    let textures = read_refs(&mut r, "textures", "texture", &texture_names)?;
    let include = r.globs("include")?;
    let exclude = r.globs("exclude")?;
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
    if r.has("angle") {
        if let Some(k) = ["width", "height"].iter().find(|k| r.has(k)) {
            return Err(r.conflict(
                "angle",
                k,
                "`angle` sets both width and height (to tan(angle))",
            ));
        }
    }
    let (width, height) = match r.number_opt("angle")? {
        Some(deg) => {
            let t = deg.to_radians().tan();
            (t, t)
        }
        None => (r.number("width")?, r.number("height")?),
    };
    let edges = read_edges(r)?;
    let roundness = r.number("roundness")?;
    let shear = r.vec2("shear")?;
    let lamp_width = r.number("lamp_width")?;
    let lamp_height = r.number("lamp_height")?;
    let lamp_edges = read_side_edges(r, LAMP_EDGE_KEYS)?;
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
    let cuton = r.number_opt("cuton")?;
    let cuton_edge = r.number("cuton_edge")?;
    let cutoff = r.number_opt("cutoff")?;
    let cutoff_edge = r.number("cutoff_edge")?;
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

fn read_rays(r: &mut TableReader<'_>) -> Result<Rays, Error> {
    let kind = r.word("rays", &RAYS)?;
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
    let fog = r.boolean("fog")?;
    if !fog && r.has("fog_scale") {
        return Err(r.conflict(
            "fog_scale",
            "fog = false",
            "the light does not scatter in fog",
        ));
    }
    let fog_scale = r.number("fog_scale")?;
    let surfaces = r.boolean("surfaces")?;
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
