//! `[fog]`: the scene's fog, in which every light scatters (footnote 2 of
//! the paper: "the incident light on hypothetical fog particles along each
//! viewing ray").

use super::super::error::Error;
use super::super::node::{Node, NodeKind};
use super::super::reader::{Arity, TableReader, TableSpec};
use crate::document::{FogDesc, FogPhase};
use crate::keys::default::{boolean, color, number, word};
use crate::keys::Group::Other;
use crate::keys::KeyKind::{Bool, Color, Word};
use crate::keys::{key, range, words, KeyInfo, ANY, NON_NEG, POSITIVE};

#[derive(Clone, Copy, PartialEq, Eq)]
enum Phase {
    Isotropic,
    HenyeyGreenstein,
}

const PHASES: [(&str, Phase); 2] = [
    ("isotropic", Phase::Isotropic),
    ("henyey-greenstein", Phase::HenyeyGreenstein),
];

const KEYS: &[KeyInfo] = &[
    key("density", Other, NON_NEG, number(0.05), "per world unit", "scattering density, >= 0"),
    key("color", Other, Color, color([1.0, 1.0, 1.0]), "", "tint of the scattered light, linear RGB"),
    key("phase", Other, Word(&words(&PHASES)), word("isotropic"), "", "the phase function"),
    key("g", Other, range(-1.0, false, 1.0, false), None, "",
        "Henyey-Greenstein anisotropy in (−1, 1), > 0 scatters forward; required with \"henyey-greenstein\""),
    key("step_length", Other, POSITIVE, number(0.1), "world units", "march step, > 0"),
    key("extinction", Other, Bool, boolean(false), "", "whether the fog also dims what lies behind it"),
    key("height_base", Other, ANY, None, "world units",
        "world height (Y) at and below which the fog has its full density; with `height_rate`"),
    key("height_rate", Other, NON_NEG, None, "per world unit",
        "above `height_base` the density falls as exp(−rate · (y − base)), >= 0"),
];

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "fog",
    arity: Arity::Single,
    keys: KEYS,
    supersedes,
};

/// A later `phase = "isotropic"` drops an earlier `g`.
fn supersedes(key: &str, value: &Node) -> &'static [&'static str] {
    match (key, &value.kind) {
        ("phase", NodeKind::Str(s)) if s == "isotropic" => &["g"],
        _ => &[],
    }
}

pub(crate) fn read(mut r: TableReader<'_>) -> Result<FogDesc, Error> {
    let density = r.number("density")?;
    let color = r.color("color")?;
    let phase = r.word_or_default("phase", &PHASES)?;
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
            let g = r.number_opt("g")?.ok_or_else(|| {
                r.missing(
                    "g",
                    "the Henyey-Greenstein anisotropy in (−1, 1); > 0 scatters forward",
                )
            })?;
            FogPhase::HenyeyGreenstein { g }
        }
    };
    let step_length = r.number("step_length")?;
    let extinction = r.boolean("extinction")?;
    let base = r.number_opt("height_base")?;
    let rate = r.number_opt("height_rate")?;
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
