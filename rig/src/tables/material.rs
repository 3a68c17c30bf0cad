//! `[[material]]`: plastic (ambient, diffuse, specular), fluorescence, and
//! the reaction to specific lights by their id (section 2.7).

use super::super::error::{Error, ErrorKind};
use super::super::reader::{supersedes_nothing, Arity, Bounds, TableReader, TableSpec};
use crate::document::{LightResponse, MaterialDesc};
use std::collections::BTreeMap;

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "material",
    arity: Arity::Named,
    keys: &[
        "name",
        "color",
        "ka",
        "kd",
        "ks",
        "roughness",
        "specular_color",
        "fluorescence",
        "light_gain",
        "light_tint",
        "only_light_ids",
    ],
    supersedes: supersedes_nothing,
};

pub(crate) fn read(mut r: TableReader<'_>) -> Result<MaterialDesc, Error> {
    let d = MaterialDesc::default();
    let b = Bounds::NON_NEG;
    let m = MaterialDesc {
        name: r.name().to_owned(),
        color: r.color_or("color", d.color)?,
        ka: r.f32_or("ka", b, d.ka)?,
        kd: r.f32_or("kd", b, d.kd)?,
        ks: r.f32_or("ks", b, d.ks)?,
        roughness: r.f32_or("roughness", Bounds::new(0.0, true, 1.0, false), d.roughness)?,
        specular_color: r.color_or("specular_color", d.specular_color)?,
        fluorescence: r.color_or("fluorescence", d.fluorescence)?,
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
