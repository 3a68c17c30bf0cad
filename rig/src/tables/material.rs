//! `[[material]]`: plastic (ambient, diffuse, specular), fluorescence, and
//! the reaction to specific lights by their id (section 2.7).

use super::super::error::{Error, ErrorKind};
use super::super::reader::{supersedes_nothing, Arity, Bounds, TableReader, TableSpec};
use crate::document::{LightResponse, MaterialDesc};
use crate::keys::default::{color, number};
use crate::keys::Group::Other;
use crate::keys::KeyKind::{Color, Toml};
use crate::keys::{key, name_key, range, KeyInfo, NON_NEG};
use std::collections::BTreeMap;

const KEYS: &[KeyInfo] = &[
    name_key("unique among materials in a file"),
    key(
        "color",
        Other,
        Color,
        color([0.8, 0.8, 0.8]),
        "",
        "surface color, >= 0",
    ),
    key(
        "ka",
        Other,
        NON_NEG,
        number(1.0),
        "",
        "ambient coefficient, >= 0",
    ),
    key(
        "kd",
        Other,
        NON_NEG,
        number(1.0),
        "",
        "diffuse coefficient, >= 0",
    ),
    key(
        "ks",
        Other,
        NON_NEG,
        number(0.0),
        "",
        "specular coefficient, >= 0",
    ),
    key(
        "roughness",
        Other,
        range(0.0, false, 1.0, true),
        number(0.1),
        "",
        "specular roughness, in (0, 1]",
    ),
    key(
        "specular_color",
        Other,
        Color,
        color([1.0, 1.0, 1.0]),
        "",
        "color of the highlight, >= 0",
    ),
    key(
        "fluorescence",
        Other,
        Color,
        color([0.0, 0.0, 0.0]),
        "",
        "color emitted per unit of incident ultraviolet, >= 0",
    ),
    key(
        "light_gain",
        Other,
        Toml,
        None,
        "",
        "table of light id → gain >= 0, `{ 2 = 0.5 }`; none is 1 for every id",
    ),
    key(
        "light_tint",
        Other,
        Toml,
        None,
        "",
        "table of light id → [r, g, b] >= 0, `{ 2 = [1, 0.6, 0.4] }`; none is white",
    ),
    key(
        "only_light_ids",
        Other,
        Toml,
        None,
        "",
        "an integer or an array of integers: the material responds only to lights with these ids",
    ),
];

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "material",
    arity: Arity::Named,
    keys: KEYS,
    supersedes: supersedes_nothing,
};

pub(crate) fn read(mut r: TableReader<'_>) -> Result<MaterialDesc, Error> {
    let m = MaterialDesc {
        name: r.name().to_owned(),
        color: r.color("color")?,
        ka: r.number("ka")?,
        kd: r.number("kd")?,
        ks: r.number("ks")?,
        roughness: r.number("roughness")?,
        specular_color: r.color("specular_color")?,
        fluorescence: r.color("fluorescence")?,
        light_response: read_light_response(&mut r)?,
    };
    r.finish()?;
    Ok(m)
}

/// `light_gain = { ID = gain }` (each >= 0), `light_tint = { ID = [r, g,
/// b] }` (each >= 0), `only_light_ids = ID | [ID, ...]`. An id with a gain
/// or tint that `only_light_ids` leaves out is a conflict (the material
/// does not respond to it at all).
fn read_light_response(r: &mut TableReader<'_>) -> Result<LightResponse, Error> {
    let only = match r.take("only_light_ids") {
        None => None,
        Some(v) => {
            let mut ids: Vec<i64> = Vec::new();
            for (id, item) in v.ints(i64::MIN, i64::MAX, "a light id")? {
                if ids.contains(&id) {
                    return Err(item.error(
                        ErrorKind::DuplicateName,
                        format!("light id {id} is listed twice"),
                    ));
                }
                ids.push(id);
            }
            Some(ids)
        }
    };
    let left_out = |id: i64| only.as_ref().is_some_and(|ids| !ids.contains(&id));
    let conflict = |key: &str, id: i64| {
        format!(
            "light id {id} has a `{key}` but is not in `only_light_ids`, so the material does \
             not respond to it"
        )
    };
    let mut gain = BTreeMap::new();
    if let Some(v) = r.take("light_gain") {
        for (id, value) in v.id_table("light_gain = { 2 = 0.5 }")? {
            if left_out(id) {
                return Err(value
                    .key_error(ErrorKind::Conflict, conflict("light_gain", id))
                    .with_help(format!("add {id} to `only_light_ids`, or remove its gain")));
            }
            gain.insert(id, value.f32(Bounds::NON_NEG)?);
        }
    }
    let mut tint = BTreeMap::new();
    if let Some(v) = r.take("light_tint") {
        for (id, value) in v.id_table("light_tint = { 2 = [1, 0.5, 0.5] }")? {
            if left_out(id) {
                return Err(value
                    .key_error(ErrorKind::Conflict, conflict("light_tint", id))
                    .with_help(format!("add {id} to `only_light_ids`, or remove its tint")));
            }
            tint.insert(id, value.color()?);
        }
    }
    Ok(LightResponse { gain, tint, only })
}
