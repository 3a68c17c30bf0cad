//! Placement and projection frames: the `from`/`to`/`up`/`transform` keys
//! every placed thing shares (lights, shadow cameras, texture frames), and
//! the frame keys of `[[shadow]]` and `[[texture]]` (section 2.3's and
//! 2.4's "cheated" origins and directions).

use super::super::error::{Error, ErrorKind};
use super::super::node::{Node, NodeKind};
use super::super::reader::TableReader;
use super::transform::read_transform;
use super::{default_up, error_at_first, parallel};
use crate::keys::default::{vec2, word};
use crate::keys::Group::Placement;
use crate::keys::KeyKind::{Transform, Vec2, Vec3, Word};
use crate::keys::{key, names_of, range, words, KeyInfo, POSITIVE};
use lightrig::{FrameDesc, Projection};

/// What a frame's projection is.
const PROJECTIONS: [(&str, Projection); 2] = [
    ("perspective", Projection::Perspective),
    ("parallel", Projection::Parallel),
];

/// The rows of the frame keys of `[[shadow]]` and `[[texture]]` (one
/// list, in both tables).
pub(crate) const FRAME: [KeyInfo; 9] = [
    key("from", Placement, Vec3, None, "world units",
        "the frame's origin (apex), world; required (or `transform`) once any frame key is set"),
    key("to", Placement, Vec3, None, "world units",
        "aim point, world; != `from`; default `from + [0, -1, 0]` (straight down)"),
    key("up", Placement, Vec3, None, "",
        "roll reference, not parallel to the axis; default [0, 1, 0], or [0, 0, -1] when the axis is vertical"),
    key("transform", Placement, Transform, None, "",
        "`world_from_frame`, 4 rows of 4 numbers, row-major; not with `from`/`to`/`up`"),
    key("projection", Placement, Word(&words(&PROJECTIONS)), word("perspective"), "",
        "rays from the origin, or parallel to the axis"),
    key("width", Placement, POSITIVE, None, "",
        "window half-width, > 0: a tangent for perspective, world units for parallel; default the light's window"),
    key("height", Placement, POSITIVE, None, "",
        "window half-height, > 0, with `width`; default the light's window"),
    key("angle", Placement, range(0.0, false, 90.0, false), None, "degrees",
        "half-angle in (0, 90): `width = height = tan(angle)`; perspective only"),
    key("shear", Placement, Vec2, vec2([0.0, 0.0]), "", "shear of the centre line (dimensionless)"),
];

/// The keys of a frame of its own; any one of them gives the table a
/// frame (`FrameDesc`), none leaves it to its light.
pub(crate) const FRAME_KEYS: [&str; 9] = names_of(&FRAME);

/// The frame keys of a later layer that replace groups of earlier keys:
/// `angle` and `width`/`height`; `transform` and `from`/`to`/`up`;
/// `projection = "parallel"` drops `angle`.
pub(crate) fn frame_supersedes(key: &str, value: &Node) -> &'static [&'static str] {
    match key {
        "angle" => &["width", "height"],
        "width" | "height" => &["angle"],
        "transform" => &["from", "to", "up"],
        "from" | "to" | "up" => &["transform"],
        "projection" if matches!(&value.kind, NodeKind::Str(s) if s == "parallel") => &["angle"],
        _ => &[],
    }
}

/// `from`/`to`/`up` (defaults: the origin, straight down, +Y or −Z for a
/// vertical axis) or `transform` (4 rows, row-major `world_from_local`,
/// affine and invertible; or keys of such matrices without shear, see
/// [`super::transform`]). `what` names the thing placed in the conflict
/// message ("a light").
pub(crate) fn read_placement(
    r: &mut TableReader<'_>,
    what: &str,
) -> Result<lightrig::Placement, Error> {
    let look_at = ["from", "to", "up"];
    if let Some(t) = r.take("transform") {
        if let Some(k) = look_at.iter().find(|k| r.has(k)) {
            return Err(r.conflict(
                "transform",
                k,
                &format!("{what} is placed by `from`/`to`/`up` or by `transform`, not both"),
            ));
        }
        return Ok(lightrig::Placement::Matrix(read_transform(&t)?));
    }
    // A frame's `from` has no default: `read_frame` requires it.
    let from = r.vec3("from")?;
    let to = r.vec3_opt("to")?.unwrap_or(from - glam::Vec3::Y);
    let axis = to - from;
    if axis.try_normalize().is_none() {
        return Err(error_at_first(
            r,
            &["to", "from"],
            ErrorKind::Degenerate,
            format!("`to` is the same point as `from` {from}: {what} has no axis"),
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
                        format!("`up` {up} is parallel to the axis {axis}"),
                    )
                    .with_help("`up` sets the roll: give a direction across the axis"));
            }
            up
        }
    };
    Ok(lightrig::Placement::LookAt { from, to, up })
}

/// The frame keys ([`FRAME_KEYS`]) of a `[[shadow]]` (`what` = "a shadow
/// camera") or `[[texture]]`: `None` when none is set. A frame of its own
/// needs `from` or `transform`; its window is `width` and `height` (both
/// positive: tangents for perspective, world units for parallel) or `angle`
/// (perspective only, a half-angle in degrees), or neither (the light's
/// window); `shear` is `[sx, sy]`.
pub(crate) fn read_frame(r: &mut TableReader<'_>, what: &str) -> Result<Option<FrameDesc>, Error> {
    if !FRAME_KEYS.iter().any(|k| r.has(k)) {
        return Ok(None);
    }
    if !r.has("from") && !r.has("transform") {
        let set = FRAME_KEYS.iter().find(|k| r.has(k)).copied().unwrap_or("");
        return Err(r
            .missing("from", &format!("where {what} sits"))
            .with_help(format!(
                "`{set}` gives {what} of its own, which needs `from` (and `to`) or \
                 `transform`; without any of these keys it is its light's"
            )));
    }
    let placement = read_placement(r, what)?;
    let projection = r.word_or_default("projection", &PROJECTIONS)?;
    if r.has("angle") {
        if let Some(k) = ["width", "height"].iter().find(|k| r.has(k)) {
            return Err(r.conflict(
                "angle",
                k,
                "`angle` sets both width and height (to tan(angle))",
            ));
        }
        if projection == Projection::Parallel {
            return Err(r
                .conflict(
                    "angle",
                    "projection = \"parallel\"",
                    "a parallel projection has no angle",
                )
                .with_help("give the window's half-size in world units: `width` and `height`"));
        }
    }
    let half_size = match r.number_opt("angle")? {
        Some(deg) => Some(glam::Vec2::splat(deg.to_radians().tan())),
        None => match (r.number_opt("width")?, r.number_opt("height")?) {
            (Some(w), Some(h)) => Some(glam::Vec2::new(w, h)),
            (None, None) => None,
            (Some(_), None) => {
                return Err(r.missing("height", "the window's half-height; `width` needs it"))
            }
            (None, Some(_)) => {
                return Err(r.missing("width", "the window's half-width; `height` needs it"))
            }
        },
    };
    let shear = r.vec2("shear")?;
    Ok(Some(FrameDesc {
        placement,
        projection,
        half_size,
        shear,
    }))
}
