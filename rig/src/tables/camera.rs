//! `[camera]`: where the eye is and how it projects.

use super::super::error::{Error, ErrorKind};
use super::super::node::{Node, NodeKind};
use super::super::reader::{Arity, Bounds, TableReader, TableSpec};
use super::{default_up, error_at_first, parallel};
use crate::document::{CameraDesc, CameraProjection};

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "camera",
    arity: Arity::Single,
    keys: &["from", "to", "up", "fov", "projection", "ortho_height"],
    supersedes,
};

/// A later `projection` drops the earlier key of the other projection.
fn supersedes(key: &str, value: &Node) -> &'static [&'static str] {
    match (key, &value.kind) {
        ("projection", NodeKind::Str(s)) if s == "orthographic" => &["fov"],
        ("projection", NodeKind::Str(s)) if s == "perspective" => &["ortho_height"],
        _ => &[],
    }
}

#[derive(Clone, Copy)]
enum Projection {
    Perspective,
    Orthographic,
}

pub(crate) fn read(mut r: TableReader<'_>) -> Result<CameraDesc, Error> {
    let d = CameraDesc::default();
    let from = r.vec3("from", Bounds::ANY)?.unwrap_or(d.from);
    let to = r.vec3("to", Bounds::ANY)?.unwrap_or(d.to);
    let up_given = r.direction("up")?;
    let axis = to - from;
    if axis.try_normalize().is_none() {
        return Err(error_at_first(
            &r,
            &["to", "from"],
            ErrorKind::Degenerate,
            format!("the camera looks from {from} to the same point"),
        ));
    }
    // Without an explicit `up`, a camera looking straight up or down rolls
    // so that −Z is up in the image (as a light's default does).
    let up = up_given.unwrap_or_else(|| {
        if parallel(axis, d.up) {
            default_up(axis)
        } else {
            d.up
        }
    });
    if parallel(axis, up) {
        return Err(error_at_first(
            &r,
            &["up", "to", "from"],
            ErrorKind::Degenerate,
            format!("`up` {up} is parallel to the view direction {axis}"),
        )
        .with_help("set `up` to a direction across the view, e.g. [0, 1, 0] or [0, 0, -1]"));
    }
    let kind = r.word(
        "projection",
        &[
            ("perspective", Projection::Perspective),
            ("orthographic", Projection::Orthographic),
        ],
    )?;
    let fov = r.f32("fov", Bounds::new(0.0, true, 180.0, true).unit("degrees"))?;
    let ortho_height = r.f32("ortho_height", Bounds::POSITIVE)?;
    let projection = match kind.unwrap_or(Projection::Perspective) {
        Projection::Perspective => {
            if ortho_height.is_some() {
                return Err(r.conflict(
                    "ortho_height",
                    "a perspective projection",
                    "it sets the view height of an orthographic camera",
                ));
            }
            match fov {
                Some(deg) => CameraProjection::Perspective {
                    fov_y: deg.to_radians(),
                },
                None => d.projection,
            }
        }
        Projection::Orthographic => {
            if fov.is_some() {
                return Err(r.conflict(
                    "fov",
                    "projection = \"orthographic\"",
                    "an orthographic camera has no field of view; use `ortho_height`",
                ));
            }
            let Some(height) = ortho_height else {
                return Err(r.missing(
                    "ortho_height",
                    "the height of an orthographic view, world units",
                ));
            };
            CameraProjection::Orthographic { height }
        }
    };
    r.finish()?;
    Ok(CameraDesc {
        from,
        to,
        up,
        projection,
    })
}
