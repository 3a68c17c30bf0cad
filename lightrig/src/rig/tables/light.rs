//! `[[light]]`: one light of the model (section 2): placement, shape,
//! cuton/cutoff, dropoff, direction, properties, blockers and selection.

use super::super::error::{Error, ErrorKind};
use super::super::node::{Node, NodeKind};
use super::super::reader::{closest, Arity, Bounds, TableReader, TableSpec};
use super::{default_up, error_at_first, parallel, read_edges, EDGE_CURVES};
use crate::params::{
    BlockerDesc, CutParams, EdgeCurve, LightDesc, LightParams, Placement, Rays, ShapeParams,
    SideEdges,
};
use glam::{Mat4, Vec2, Vec3};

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
const SHAPE_KEYS: [&str; 15] = [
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
        "include",
        "exclude",
    ],
    supersedes,
};

/// Keys of a later layer that replace groups of earlier keys: `angle` and
/// `width`/`height`; `transform` and `from`/`to`/`up`; `rays` and
/// `ray_direction`; `shape = "none"` drops every shape key.
fn supersedes(key: &str, value: &Node) -> &'static [&'static str] {
    match key {
        "angle" => &["width", "height"],
        "width" | "height" => &["angle"],
        "transform" => &["from", "to", "up"],
        "from" | "to" | "up" => &["transform"],
        "rays" => &["ray_direction"],
        "ray_direction" => &["rays"],
        "shape" if matches!(&value.kind, NodeKind::Str(s) if s == "none") => &SHAPE_KEYS,
        _ => &[],
    }
}

pub(crate) fn read(mut r: TableReader<'_>, blockers: &[BlockerDesc]) -> Result<LightDesc, Error> {
    let name = r.name().to_owned();
    check_name(&r, &name)?;
    let enabled = r.bool_or("enabled", true)?;
    let placement = read_placement(&mut r)?;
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
    let blockers = read_blockers(&mut r, blockers)?;
    let include = r.globs_or("include", &["*"])?;
    let exclude = r.globs_or("exclude", &[])?;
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
        ..LightDesc::default()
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

fn read_placement(r: &mut TableReader<'_>) -> Result<Placement, Error> {
    let look_at = ["from", "to", "up"];
    if let Some(t) = r.take("transform") {
        if let Some(k) = look_at.iter().find(|k| r.has(k)) {
            return Err(r.conflict(
                "transform",
                k,
                "a light is placed by `from`/`to`/`up` or by `transform`, not both",
            ));
        }
        let rows = t.array(4, "4 rows of 4 numbers (world_from_light, row-major)")?;
        let mut m = [[0f32; 4]; 4];
        for (row, v) in m.iter_mut().zip(&rows) {
            for (x, e) in row.iter_mut().zip(v.array(4, "4 numbers")?) {
                *x = e.f32(Bounds::ANY)?;
            }
        }
        if m[3] != [0.0, 0.0, 0.0, 1.0] {
            return Err(rows[3].error(
                ErrorKind::InvalidValue,
                "the last row must be [0, 0, 0, 1] (an affine transform)",
            ));
        }
        // The file is row-major; glam's arrays are columns.
        let world_from_light = Mat4::from_cols_array_2d(&m).transpose();
        let columns = [
            world_from_light.x_axis.truncate(),
            world_from_light.y_axis.truncate(),
            world_from_light.z_axis.truncate(),
        ];
        let scale: f32 = columns.iter().map(|c| c.length()).product();
        let det = world_from_light.determinant();
        // |det| relative to the column lengths: 1 for a rotation, 0 when
        // the columns are dependent, whatever the overall scale.
        let invertible = scale > 0.0 && (det / scale).abs() > 1e-6;
        if !invertible {
            return Err(t.error(
                ErrorKind::Degenerate,
                "the transform is singular (not invertible)",
            ));
        }
        return Ok(Placement::Matrix(world_from_light));
    }
    let from = r.vec3("from", Bounds::ANY)?.unwrap_or(Vec3::ZERO);
    let to = r.vec3("to", Bounds::ANY)?.unwrap_or(from - Vec3::Y);
    let axis = to - from;
    if axis.try_normalize().is_none() {
        return Err(error_at_first(
            r,
            &["to", "from"],
            ErrorKind::Degenerate,
            format!("`to` is the same point as `from` {from}: the light has no axis"),
        ));
    }
    let up = match r.take("up") {
        None => default_up(axis),
        Some(v) => {
            let up = v.direction()?;
            if parallel(axis, up) {
                return Err(v
                    .error(
                        ErrorKind::Degenerate,
                        format!("`up` {up} is parallel to the light's axis {axis}"),
                    )
                    .with_help("`up` sets the roll: give a direction across the axis"));
            }
            up
        }
    };
    Ok(Placement::LookAt { from, to, up })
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
    let lamp_width_edge = r.f32_or("lamp_width_edge", n, 0.0)?;
    let lamp_height_edge = r.f32_or("lamp_height_edge", n, 0.0)?;
    Ok(ShapeParams {
        width,
        height,
        edges,
        roundness,
        edge_curve,
        shear,
        lamp_width,
        lamp_height,
        lamp_edges: SideEdges::symmetric(lamp_width_edge, lamp_height_edge),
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
                &["cutoff"],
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

fn read_blockers(r: &mut TableReader<'_>, blockers: &[BlockerDesc]) -> Result<Vec<String>, Error> {
    let Some(v) = r.take("blockers") else {
        return Ok(Vec::new());
    };
    let mut names: Vec<String> = Vec::new();
    for (name, item) in v.strings()? {
        if !blockers.iter().any(|b| b.name == name) {
            let help = match closest(name, blockers.iter().map(|b| b.name.as_str())) {
                Some(best) => format!("did you mean {best:?}?"),
                None if blockers.is_empty() => "define it in a [[blocker]] table".to_owned(),
                None => {
                    let all: Vec<String> =
                        blockers.iter().map(|b| format!("{:?}", b.name)).collect();
                    format!("the blockers are {}", all.join(", "))
                }
            };
            return Err(item
                .error(
                    ErrorKind::UnknownReference,
                    format!("no [[blocker]] named {name:?}"),
                )
                .with_help(help));
        }
        if names.iter().any(|n| n == name) {
            return Err(item.error(
                ErrorKind::DuplicateName,
                format!("blocker {name:?} is listed twice"),
            ));
        }
        names.push(name.to_owned());
    }
    Ok(names)
}
