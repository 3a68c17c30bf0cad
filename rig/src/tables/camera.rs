//! `[camera]`: where the eye is and how it projects.

use super::super::error::{Error, ErrorKind};
use super::super::node::{Node, NodeKind};
use super::super::reader::{Arity, TableReader, TableSpec};
use super::{default_up, error_at_first, parallel};
use crate::document::{CameraDesc, CameraProjection};
use crate::keys::default::{number, vec3, word};
use crate::keys::Group::Other;
use crate::keys::KeyKind::{Vec3, Word};
use crate::keys::{key, range, words, KeyInfo, POSITIVE};

#[derive(Clone, Copy)]
enum Projection {
    Perspective,
    Orthographic,
}

const PROJECTIONS: [(&str, Projection); 2] = [
    ("perspective", Projection::Perspective),
    ("orthographic", Projection::Orthographic),
];

const KEYS: &[KeyInfo] = &[
    key("from", Other, Vec3, vec3([0.0, 1.7, 6.0]), "world units", "eye position, world"),
    key("to", Other, Vec3, vec3([0.0, 1.0, 0.0]), "world units", "aim point, world; != `from`"),
    key("up", Other, Vec3, None, "",
        "roll reference, not parallel to `to − from`; default [0, 1, 0], or [0, 0, -1] when the view is vertical"),
    key("fov", Other, range(0.0, false, 180.0, false), number(40.0), "degrees",
        "vertical field of view, in (0, 180); perspective only"),
    key("projection", Other, Word(&words(&PROJECTIONS)), word("perspective"), "", "how the camera projects"),
    key("ortho_height", Other, POSITIVE, None, "world units",
        "full view height, > 0; required for orthographic, not allowed for perspective"),
];

pub(crate) const SPEC: TableSpec = TableSpec {
    name: "camera",
    arity: Arity::Single,
    keys: KEYS,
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

pub(crate) fn read(mut r: TableReader<'_>) -> Result<CameraDesc, Error> {
    // The default roll reference (the row of `up` has none: it depends on
    // the view).
    let default_roll = CameraDesc::default().up;
    let from = r.vec3("from")?;
    let to = r.vec3("to")?;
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
        if parallel(axis, default_roll) {
            default_up(axis)
        } else {
            default_roll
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
    let kind = r.word_or_default("projection", &PROJECTIONS)?;
    let fov = r.number_opt("fov")?;
    let ortho_height = r.number_opt("ortho_height")?;
    let projection = match kind {
        Projection::Perspective => {
            if ortho_height.is_some() {
                return Err(r.conflict(
                    "ortho_height",
                    "a perspective projection",
                    "it sets the view height of an orthographic camera",
                ));
            }
            let deg = match fov {
                Some(deg) => deg,
                None => r.number("fov")?,
            };
            CameraProjection::Perspective {
                fov_y: deg.to_radians(),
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
