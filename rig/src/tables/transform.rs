//! The `transform` key of a placed thing (a light, a shadow camera, a
//! texture frame): a constant 4 × 4 matrix, or keys of matrices that are
//! interpolated as their decomposed parts.
//!
//! A keyed `transform` (`[[1, M1], [24, M2]]`, or `{ keys = ...,
//! interpolation = ... }`) has each key decomposed into translate · rotate
//! · scale (glam's `Mat4::to_scale_rotation_translation`), and a key that is
//! not such a product (it has shear) is an error naming it: interpolating
//! matrix entries would not give rotations, and a decomposition that
//! dropped the shear would move the light. At the frame read:
//!
//! - translation and scale are interpolated component by component, as any
//!   vector is, with the curve's interpolation;
//! - the rotation goes from key to key by `slerp` (the short way, under
//!   180° per pair of keys). Its progress follows the curve's interpolation
//!   applied to the cumulative angle turned through the keys: `"linear"`
//!   slerps at a constant angular speed within each pair of keys, `"step"`
//!   holds the earlier key, `"smooth"` (monotone) keeps the angular speed
//!   continuous across keys and never turns past a key, `"catmull-rom"` as
//!   smooth but its overshoot is clamped to the pair of keys (a rotation
//!   never goes past its keys);
//!
//! and the matrix is `translate · rotate · scale` of the three.

use super::super::error::{Error, ErrorKind};
use super::super::node::NodeKind;
use super::super::reader::{Bounds, Val};
use crate::anim::{Curve, Interpolation, Key};
use glam::{Mat4, Quat, Vec3};

/// The help of a keyed `transform` whose key has shear.
const SHEAR_HELP: &str = "a keyed `transform` interpolates translate · rotate · scale; a sheared \
     light can be placed by a constant `transform`, or animated with `from`, `to`, `up` and `shear`";

/// The `transform` at the frame `t` is read at: `world_from_local`,
/// affine and invertible. A constant may have shear; keys may not.
pub(crate) fn read_transform(t: &Val<'_>) -> Result<Mat4, Error> {
    let m = if written_as_keys(t) {
        keyed(t)?
    } else {
        let m = matrix(t)?;
        if !invertible(&m) {
            return Err(singular(t, None));
        }
        m
    };
    Ok(m)
}

/// Keys (`[[frame, matrix], ...]` or a curve table) rather than 4 rows.
fn written_as_keys(t: &Val<'_>) -> bool {
    match &t.node.kind {
        NodeKind::Table(_) => true,
        NodeKind::Array(items) => items.first().is_some_and(|k| {
            matches!(&k.kind, NodeKind::Array(pair)
                if pair.len() == 2 && matches!(pair[1].kind, NodeKind::Array(_)))
        }),
        _ => false,
    }
}

/// 4 rows of 4 finite numbers, row-major, the last `[0, 0, 0, 1]`.
fn matrix(t: &Val<'_>) -> Result<Mat4, Error> {
    let rows = t.array(4, "4 rows of 4 numbers (world_from_light, row-major)")?;
    let mut m = [[0f32; 4]; 4];
    for (row, v) in m.iter_mut().zip(&rows) {
        for (x, e) in row.iter_mut().zip(v.array(4, "4 numbers")?) {
            *x = e.f32(Bounds::ANY)?;
        }
    }
    if m[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(rows[3].error(
            ErrorKind::InvalidValue,
            "the last row must be [0, 0, 0, 1] (an affine transform)",
        ));
    }
    // The file is row-major; glam's arrays are columns.
    Ok(Mat4::from_cols_array_2d(&m).transpose())
}

/// The three columns of the linear part.
fn columns(m: &Mat4) -> [Vec3; 3] {
    [
        m.x_axis.truncate(),
        m.y_axis.truncate(),
        m.z_axis.truncate(),
    ]
}

/// |det| relative to the column lengths: 1 for a rotation, 0 when the
/// columns are dependent, whatever the overall scale.
fn invertible(m: &Mat4) -> bool {
    let scale: f32 = columns(m).iter().map(|c| c.length()).product();
    let det = m.determinant();
    scale > 0.0 && (det / scale).abs() > 1e-6
}

fn singular(t: &Val<'_>, key_frame: Option<f32>) -> Error {
    let message = match key_frame {
        Some(f) => format!("the transform of the key at frame {f} is singular (not invertible)"),
        None => "the transform is singular (not invertible)".to_owned(),
    };
    t.error(ErrorKind::Degenerate, message)
}

/// One key decomposed.
#[derive(Clone, Copy)]
struct Parts {
    scale: Vec3,
    rotation: Quat,
    translation: Vec3,
}

/// `m` as translate · rotate · scale, or an error at the key's matrix
/// `v` when it is singular or has shear.
fn decompose(v: &Val<'_>, m: &Mat4) -> Result<Parts, Error> {
    if !invertible(m) {
        return Err(v.error(
            ErrorKind::Degenerate,
            "the transform is singular (not invertible)",
        ));
    }
    let (scale, rotation, translation) = m.to_scale_rotation_translation();
    let rotation = rotation.normalize();
    let back = Mat4::from_scale_rotation_translation(scale, rotation, translation);
    // Each column against its own length: a relative error of 1e-4 lets
    // rotations written with five or six decimals through and catches any
    // shear worth the name.
    let sheared = columns(m)
        .iter()
        .zip(columns(&back))
        .any(|(c, b)| (*c - b).length() > 1e-4 * c.length());
    if sheared || !rotation.is_finite() {
        return Err(v
            .error(
                ErrorKind::InvalidValue,
                "the transform is not translate · rotate · scale (it has shear), so it \
                 cannot be keyed",
            )
            .with_help(SHEAR_HELP));
    }
    Ok(Parts {
        scale,
        rotation,
        translation,
    })
}

/// A keyed transform at the frame read (module doc).
fn keyed(t: &Val<'_>) -> Result<Mat4, Error> {
    let keyed = t.keyed(|v| {
        let m = matrix(v)?;
        decompose(v, &m)
    })?;
    let (frame, interpolation, keys) = (keyed.frame, keyed.interpolation, keyed.keys);
    let curve = |value: fn(&Parts) -> [f32; 3]| {
        let keys = keys.iter().map(|(f, p)| Key::new(*f, value(p))).collect();
        // Frames were checked by `keyed`, values are finite.
        Curve::new(keys, interpolation).map_err(|e| t.error(ErrorKind::InvalidValue, e.to_string()))
    };
    let translation = Vec3::from_array(curve(|p| p.translation.to_array())?.eval(frame));
    let scale = Vec3::from_array(curve(|p| p.scale.to_array())?.eval(frame));
    let rotation = rotation_at(&keys, frame, interpolation, t)?;
    let m = Mat4::from_scale_rotation_translation(scale, rotation, translation);
    if !invertible(&m) {
        // A scale that passes through zero between keys of opposite signs.
        return Err(t
            .error(
                ErrorKind::Degenerate,
                "the transform is singular (not invertible)",
            )
            .with_help("the scale passes through zero between keys: key a mirror on its own"));
    }
    Ok(m)
}

/// The rotation at `frame`: slerp between the keys around it, its progress
/// the interpolated cumulative angle (module doc).
fn rotation_at(
    keys: &[(f32, Parts)],
    frame: f32,
    interpolation: Interpolation,
    t: &Val<'_>,
) -> Result<Quat, Error> {
    // Each key's quaternion on the same side as the previous one (the short
    // way), and the angle turned so far, in radians.
    let mut quats: Vec<Quat> = Vec::with_capacity(keys.len());
    let mut turned: Vec<Key<1>> = Vec::with_capacity(keys.len());
    let mut angle = 0.0f64;
    for (f, p) in keys {
        let mut q = p.rotation;
        if let Some(&previous) = quats.last() {
            if previous.dot(q) < 0.0 {
                q = -q;
            }
            let dot = f64::from(previous.dot(q)).min(1.0);
            angle += 2.0 * dot.acos();
        }
        quats.push(q);
        turned.push(Key::new(*f, [angle as f32]));
    }
    // The segment: the last key at or before `frame` (the first before
    // them all, where the first key holds).
    let i = keys.partition_point(|(f, _)| *f <= frame);
    if i == 0 {
        return Ok(quats[0]);
    }
    if i == keys.len() {
        return Ok(quats[i - 1]);
    }
    let (a, b) = (turned[i - 1].value[0], turned[i].value[0]);
    if b <= a {
        return Ok(quats[i - 1]);
    }
    let curve = Curve::new(turned, interpolation)
        .map_err(|e| t.error(ErrorKind::InvalidValue, e.to_string()))?;
    let progress = ((curve.eval(frame)[0] - a) / (b - a)).clamp(0.0, 1.0);
    Ok(quats[i - 1].slerp(quats[i], progress).normalize())
}
