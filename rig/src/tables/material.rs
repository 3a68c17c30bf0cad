//! `[[material]]`: plastic (ambient, diffuse, specular) and fluorescence.

use super::super::error::Error;
use super::super::reader::{supersedes_nothing, Arity, Bounds, TableReader, TableSpec};
use crate::document::MaterialDesc;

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
    };
    r.finish()?;
    Ok(m)
}
