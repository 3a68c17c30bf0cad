//! One reader per kind of table. Each module has a `SPEC` (its name,
//! arity, keys and merge rule, see [`super::reader::TableSpec`]) and a
//! `read` function that takes the keys one at a time.

pub(crate) mod blocker;
pub(crate) mod camera;
pub(crate) mod fog;
pub(crate) mod frame;
pub(crate) mod light;
pub(crate) mod material;
pub(crate) mod object;
pub(crate) mod render;
pub(crate) mod shadow;
pub(crate) mod texture;
pub(crate) mod transform;

use super::error::{Error, ErrorKind};
use super::reader::TableReader;
use glam::Vec3;
use lightrig::{EdgeCurve, SideEdges};
use std::path::{Path, PathBuf};

/// The edge curves as spelled in files.
pub(crate) const EDGE_CURVES: [(&str, EdgeCurve); 3] = [
    (EdgeCurve::Smoothstep.name(), EdgeCurve::Smoothstep),
    (EdgeCurve::Linear.name(), EdgeCurve::Linear),
    (EdgeCurve::Smootherstep.name(), EdgeCurve::Smootherstep),
];

/// Reads `width_edge`/`height_edge` (both sides of each axis) and the
/// per-side overrides `left_edge`, `right_edge`, `top_edge`,
/// `bottom_edge`; ranges and defaults from the table of keys.
pub(crate) fn read_edges(r: &mut TableReader<'_>) -> Result<SideEdges, Error> {
    read_side_edges(r, EDGE_KEYS)
}

/// The keys of one set of soft edges: both sides of each axis, then the
/// per-side overrides.
pub(crate) struct EdgeKeys {
    pub width: &'static str,
    pub height: &'static str,
    pub left: &'static str,
    pub right: &'static str,
    pub top: &'static str,
    pub bottom: &'static str,
}

/// The edges of a superellipse: `width_edge`, ..., `bottom_edge`.
pub(crate) const EDGE_KEYS: EdgeKeys = EdgeKeys {
    width: "width_edge",
    height: "height_edge",
    left: "left_edge",
    right: "right_edge",
    top: "top_edge",
    bottom: "bottom_edge",
};

/// The edges of a light's lamp face (z = 0): `lamp_width_edge`, ...,
/// `lamp_bottom_edge`.
pub(crate) const LAMP_EDGE_KEYS: EdgeKeys = EdgeKeys {
    width: "lamp_width_edge",
    height: "lamp_height_edge",
    left: "lamp_left_edge",
    right: "lamp_right_edge",
    top: "lamp_top_edge",
    bottom: "lamp_bottom_edge",
};

/// Reads the edges named by `keys`: the two axis keys (with their
/// defaults), then each per-side override (default: its axis key).
pub(crate) fn read_side_edges(r: &mut TableReader<'_>, keys: EdgeKeys) -> Result<SideEdges, Error> {
    let width_edge = r.number(keys.width)?;
    let height_edge = r.number(keys.height)?;
    let mut edges = SideEdges::symmetric(width_edge, height_edge);
    for (key, side) in [
        (keys.left, &mut edges.left),
        (keys.right, &mut edges.right),
        (keys.top, &mut edges.top),
        (keys.bottom, &mut edges.bottom),
    ] {
        if let Some(x) = r.number_opt(key)? {
            *side = x;
        }
    }
    Ok(edges)
}

/// Whether two directions are (nearly) parallel, or either is zero: they
/// define no roll. The tolerance is about 0.006 degrees.
pub(crate) fn parallel(a: Vec3, b: Vec3) -> bool {
    match (a.try_normalize(), b.try_normalize()) {
        (Some(a), Some(b)) => a.cross(b).length() < 1e-4,
        _ => true,
    }
}

/// The default roll reference for an axis: +Y, or −Z when the axis is
/// (nearly) vertical.
pub(crate) fn default_up(axis: Vec3) -> Vec3 {
    if parallel(axis, Vec3::Y) {
        Vec3::NEG_Z
    } else {
        Vec3::Y
    }
}

/// An error at the first of `keys` the table sets, or at its header. When
/// one of `keys` is keyed, the message says at which frame (an error about
/// a keyed value itself also points at its key).
pub(crate) fn error_at_first(
    r: &TableReader<'_>,
    keys: &[&str],
    kind: ErrorKind,
    message: String,
) -> Error {
    match keys.iter().find_map(|k| r.peek(k)) {
        Some(v) if v.is_animated() => v.error(kind, message),
        Some(v) => match r.frame().filter(|_| keys.iter().any(|k| r.animated(k))) {
            Some(frame) => v.error(kind, format!("{message} at frame {frame}")),
            None => v.error(kind, message),
        },
        None => r.header_error(kind, message),
    }
}

/// `key` as a file path, if present: a non-empty string, resolved against
/// the folder of the file that sets it (absolute paths are kept), with its
/// frame-number patterns (`####`, `%04d`) replaced by the frame being read,
/// rounded down ([`crate::anim::frame_path`]; the folder is not searched
/// for patterns). Whether the file exists is for whoever reads it (the
/// renderer names the path when it cannot).
pub(crate) fn read_path(r: &mut TableReader<'_>, key: &str) -> Result<Option<PathBuf>, Error> {
    let Some(v) = r.take(key) else {
        return Ok(None);
    };
    let file = v.str()?;
    if file.is_empty() {
        return Err(v.error(ErrorKind::InvalidValue, "the file name is empty"));
    }
    let file = match r.frame() {
        // Saturates for absurd frames; a frame of a FrameRange is exact.
        Some(frame) => crate::anim::frame_path(Path::new(file), frame.floor() as i64),
        None => PathBuf::from(file),
    };
    Ok(Some(r.folder_of(&v).join(file)))
}
