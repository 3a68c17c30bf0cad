//! Cuton and cutoff (Fig. 24: "Clip to near/far planes"; section 2.2):
//! soft near and far truncation along light-space z, from `falloff`'s
//! [`CutOnOff`].

use crate::params::CutParams;
use falloff::CutOnOff;
use glam::Vec3;

/// The cuton/cutoff of `cut`, or `None` when it has neither.
///
/// # Errors
/// `falloff`'s message when an edge or a distance is out of range.
pub(super) fn cut_on_off(cut: &CutParams) -> Result<Option<CutOnOff>, String> {
    if cut.cuton.is_none() && cut.cutoff.is_none() {
        return Ok(None);
    }
    CutOnOff::new(
        cut.cuton.unwrap_or(f32::NEG_INFINITY),
        cut.cuton_edge,
        cut.cutoff.unwrap_or(f32::INFINITY),
        cut.cutoff_edge,
        cut.edge_curve,
    )
    .map(Some)
    .map_err(|e| e.to_string())
}

/// The half-spaces `a · l + c <= 0` of light space outside which `c` is 0:
/// z >= cuton − cuton_edge and z <= cutoff + cutoff_edge, where finite.
pub(super) fn bounds(c: &CutOnOff) -> impl Iterator<Item = (Vec3, f32)> {
    let (lo, hi) = c.support();
    [(-Vec3::Z, lo, lo), (Vec3::Z, -hi, hi)]
        .into_iter()
        .filter(|&(_, _, at)| at.is_finite())
        .map(|(a, c, _)| (a, c))
}
