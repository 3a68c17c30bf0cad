//! `[fog]`: the scene's fog, in which every light scatters (footnote 2 of
//! the paper: "the incident light on hypothetical fog particles along each
//! viewing ray").

use super::super::error::Error;
use super::super::node::{Node, NodeKind};
use super::super::reader::{Arity, Bounds, TableReader, TableSpec};
use crate::document::{FogDesc, FogPhase};

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "fog",
    arity: Arity::Single,
    keys: &[
        "density",
        "color",
        "phase",
        "g",
        "step_length",
        "extinction",
        "height_base",
        "height_rate",
    ],
    supersedes,
};

/// A later `phase = "isotropic"` drops an earlier `g`.
fn supersedes(key: &str, value: &Node) -> &'static [&'static str] {
    match (key, &value.kind) {
        ("phase", NodeKind::Str(s)) if s == "isotropic" => &["g"],
        _ => &[],
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Phase {
    Isotropic,
    HenyeyGreenstein,
}

pub(crate) fn read(mut r: TableReader<'_>) -> Result<FogDesc, Error> {
    let d = FogDesc::default();
    let density = r.f32_or("density", Bounds::NON_NEG, d.density)?;
    let color = r.color_or("color", d.color)?;
    let phase = r
        .word(
            "phase",
            &[
                ("isotropic", Phase::Isotropic),
                ("henyey-greenstein", Phase::HenyeyGreenstein),
            ],
        )?
        .unwrap_or(Phase::Isotropic);
    let phase = match phase {
        Phase::Isotropic => {
            if r.has("g") {
                return Err(r
                    .conflict(
                        "g",
                        "an isotropic phase",
                        "`g` is the anisotropy of the Henyey-Greenstein phase",
                    )
                    .with_help("add `phase = \"henyey-greenstein\"`"));
            }
            FogPhase::Isotropic
        }
        Phase::HenyeyGreenstein => {
            let g = r
                .f32("g", Bounds::new(-1.0, true, 1.0, true))?
                .ok_or_else(|| {
                    r.missing(
                        "g",
                        "the Henyey-Greenstein anisotropy in (−1, 1); > 0 scatters forward",
                    )
                })?;
            FogPhase::HenyeyGreenstein { g }
        }
    };
    let step_length = r.f32_or("step_length", Bounds::POSITIVE, d.step_length)?;
    let extinction = r.bool_or("extinction", d.extinction)?;
    let base = r.f32("height_base", Bounds::ANY)?;
    let rate = r.f32("height_rate", Bounds::NON_NEG)?;
    let height_falloff = match (base, rate) {
        (Some(b), Some(k)) => Some((b, k)),
        (None, None) => None,
        (Some(_), None) => {
            return Err(r.missing(
                "height_rate",
                "the density falls by e every 1/rate world units above `height_base`",
            ))
        }
        (None, Some(_)) => {
            return Err(r.missing(
                "height_base",
                "the world height at and below which the fog has its full `density`",
            ))
        }
    };
    r.finish()?;
    Ok(FogDesc {
        density,
        color,
        phase,
        step_length,
        extinction,
        height_falloff,
    })
}
