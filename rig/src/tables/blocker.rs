//! `[[blocker]]`: a soft superellipse card that stops light (section 2.3).

use super::super::error::{Error, ErrorKind};
use super::super::node::Node;
use super::super::reader::{Arity, TableReader, TableSpec};
use super::{parallel, read_edges, EDGE_CURVES};
use crate::keys::default::{color, number, word};
use crate::keys::Group::{Other, Placement, Shape};
use crate::keys::KeyKind::{Color, Vec3, Word};
use crate::keys::{key, name_key, required, words, KeyInfo, NON_NEG, UNIT};
use lightrig::{BlockerDesc, BlockerParams, BlockerSource};

const KEYS: &[KeyInfo] = &[
    name_key("unique among blockers in a file"),
    required("center", Placement, Vec3, "world units", "the card's centre, world"),
    required("normal", Placement, Vec3, "", "the card's normal, non-zero; its sign does not matter"),
    key("up", Placement, Vec3, None, "",
        "roll reference, not parallel to `normal`; default [0, 1, 0], or [0, 0, 1] when the normal is vertical"),
    required("width", Shape, NON_NEG, "world units", "inner (opaque) half-width, >= 0"),
    required("height", Shape, NON_NEG, "world units", "inner half-height, >= 0"),
    key("width_edge", Shape, NON_NEG, number(0.0), "world units", "soft zone on the left and right, >= 0"),
    key("height_edge", Shape, NON_NEG, number(0.0), "world units", "soft zone on the top and bottom, >= 0"),
    key("left_edge", Shape, NON_NEG, None, "world units", "the left soft zone, >= 0; default `width_edge`"),
    key("right_edge", Shape, NON_NEG, None, "world units", "the right soft zone, >= 0; default `width_edge`"),
    key("top_edge", Shape, NON_NEG, None, "world units", "the top soft zone, >= 0; default `height_edge`"),
    key("bottom_edge", Shape, NON_NEG, None, "world units",
        "the bottom soft zone, >= 0; default `height_edge`"),
    key("roundness", Shape, UNIT, number(0.0), "", "d in [0, 1]: 0 a rectangle, 1 an ellipse"),
    key("edge_curve", Shape, Word(&words(&EDGE_CURVES)), word("smoothstep"), "", "the curve of the soft edge"),
    key("density", Other, UNIT, number(1.0), "", "in [0, 1]: 1 opaque, less is translucent"),
    key("color", Other, Color, color([0.0, 0.0, 0.0]), "", "what blocked light turns into, linear RGB"),
    key("origin", Placement, Vec3, None, "world units",
        "cast the shadow from this world point instead of the light"),
    key("direction", Placement, Vec3, None, "",
        "cast along this world direction (non-zero); not with `origin`"),
];

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "blocker",
    arity: Arity::Named,
    keys: KEYS,
    supersedes,
};

/// A later `origin` replaces an earlier `direction` and vice versa.
fn supersedes(key: &str, _value: &Node) -> &'static [&'static str] {
    match key {
        "origin" => &["direction"],
        "direction" => &["origin"],
        _ => &[],
    }
}

pub(crate) fn read(mut r: TableReader<'_>) -> Result<BlockerDesc, Error> {
    let center = r
        .vec3_opt("center")?
        .ok_or_else(|| r.missing("center", "the card's centre, world space"))?;
    let normal = r
        .direction("normal")?
        .ok_or_else(|| r.missing("normal", "the card's normal, world space"))?;
    let up = match r.take("up") {
        Some(v) => {
            let up = v.direction()?;
            if parallel(up, normal) {
                return Err(v.error(
                    ErrorKind::Degenerate,
                    format!("`up` {up} is parallel to the normal {normal}"),
                ));
            }
            up
        }
        None if parallel(normal, glam::Vec3::Y) => glam::Vec3::Z,
        None => glam::Vec3::Y,
    };
    let width = r
        .number_opt("width")?
        .ok_or_else(|| r.missing("width", "the card's inner half-width, world units"))?;
    let height = r
        .number_opt("height")?
        .ok_or_else(|| r.missing("height", "the card's inner half-height, world units"))?;
    let edges = read_edges(&mut r)?;
    let roundness = r.number("roundness")?;
    let edge_curve = r.word_or_default("edge_curve", &EDGE_CURVES)?;
    let density = r.number("density")?;
    let color = r.color("color")?;
    let origin = r.vec3_opt("origin")?;
    let direction = r.direction("direction")?;
    let source = match (origin, direction) {
        (Some(_), Some(_)) => {
            return Err(r.conflict(
                "direction",
                "origin",
                "a blocker casts from a point or along a direction",
            ))
        }
        (Some(o), None) => BlockerSource::Point(o),
        (None, Some(d)) => BlockerSource::Direction(d),
        (None, None) => BlockerSource::Light,
    };
    let blocker = BlockerDesc {
        name: r.name().to_owned(),
        params: BlockerParams {
            center,
            normal,
            up,
            width,
            height,
            edges,
            roundness,
            edge_curve,
            density,
            color,
            source,
        },
    };
    r.finish()?;
    Ok(blocker)
}
