//! `[[blocker]]`: a soft superellipse card that stops light (section 2.3).

use super::super::error::{Error, ErrorKind};
use super::super::node::Node;
use super::super::reader::{Arity, Bounds, TableReader, TableSpec};
use super::{parallel, read_edges, EDGE_CURVES};
use glam::Vec3;
use lightrig::{BlockerDesc, BlockerParams, BlockerSource};

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "blocker",
    arity: Arity::Named,
    keys: &[
        "name",
        "center",
        "normal",
        "up",
        "width",
        "height",
        "width_edge",
        "height_edge",
        "left_edge",
        "right_edge",
        "top_edge",
        "bottom_edge",
        "roundness",
        "edge_curve",
        "density",
        "color",
        "origin",
        "direction",
    ],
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
        .vec3("center", Bounds::ANY)?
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
        None if parallel(normal, Vec3::Y) => Vec3::Z,
        None => Vec3::Y,
    };
    let width = r
        .f32("width", Bounds::NON_NEG)?
        .ok_or_else(|| r.missing("width", "the card's inner half-width, world units"))?;
    let height = r
        .f32("height", Bounds::NON_NEG)?
        .ok_or_else(|| r.missing("height", "the card's inner half-height, world units"))?;
    let edges = read_edges(&mut r, 0.0)?;
    let roundness = r.f32_or("roundness", Bounds::UNIT, 0.0)?;
    let edge_curve = r.word("edge_curve", &EDGE_CURVES)?.unwrap_or_default();
    let density = r.f32_or("density", Bounds::UNIT, 1.0)?;
    let color = r.color_or("color", Vec3::ZERO)?;
    let origin = r.vec3("origin", Bounds::ANY)?;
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
