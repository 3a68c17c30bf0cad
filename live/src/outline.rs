//! A light's outline on the scene: where its outer and its inner shape
//! meet the surfaces the camera sees.
//!
//! For each pixel that sees a surface, the light's shape factor at the
//! surface point (the superellipse clip of appendix A times the cuton and
//! cutoff factors of section 2.2, without blockers, textures, shadows or
//! dropoff: the light's volume alone). The outer outline is where the
//! factor goes from 0 to above 0 between neighbouring pixels, the inner
//! outline where it goes from below 1 to 1.

use crate::meter;
use lightrig::{Light, LightDesc};
use rayon::prelude::*;
use render::{Frame, Scene};

/// No outline at this pixel.
pub const NONE: u8 = 0;
/// The outer shape meets the surface here.
pub const OUTER: u8 = 1;
/// The inner shape meets the surface here.
pub const INNER: u8 = 2;

/// Factors at least this close to 1 count as inside the inner shape.
const FULL: f32 = 1.0 - 1e-6;

/// The light's volume alone: `desc` compiled without its blockers,
/// shadows and textures.
///
/// # Errors
/// As [`Light::compile`].
pub fn volume(desc: &LightDesc) -> Result<Light, lightrig::LightError> {
    let mut bare = desc.clone();
    bare.blockers.clear();
    bare.shadows.clear();
    bare.textures.clear();
    bare.enabled = true;
    Light::compile(&bare, &[])
}

/// The shape factor (shape × cuton × cutoff, in [0, 1]) of `light` at
/// each pixel's surface point, `None` where a pixel sees no surface.
#[must_use]
pub fn factors(scene: &Scene, frame: &Frame, light: &Light) -> Vec<Option<f32>> {
    let w = frame.window;
    (0..w.pixels())
        .into_par_iter()
        .map(|i| {
            let x = w.x0 + (i as u32 % w.width());
            let y = w.y0 + (i as u32 / w.width());
            let p = meter::surface_point(scene, frame, x, y)?;
            let f = light.probe(p).factors;
            Some(f.shape * f.cuton * f.cutoff)
        })
        .collect()
}

/// The outline of factors over a `width` × `height` grid (row-major):
/// [`OUTER`] at a pixel whose factor is above 0 with a 4-neighbour at 0,
/// [`INNER`] at a pixel whose factor is 1 with a 4-neighbour below 1
/// (both only between pixels that see a surface), [`NONE`] elsewhere.
///
/// # Panics
/// If `factors` does not hold `width × height` values.
#[must_use]
pub fn outline(factors: &[Option<f32>], width: usize, height: usize) -> Vec<u8> {
    assert_eq!(factors.len(), width * height, "one factor per pixel");
    let at = |x: usize, y: usize| factors[y * width + x];
    (0..width * height)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % width, i / width);
            let Some(f) = factors[i] else {
                return NONE;
            };
            let mut neighbours = [None; 4];
            if x > 0 {
                neighbours[0] = at(x - 1, y);
            }
            if x + 1 < width {
                neighbours[1] = at(x + 1, y);
            }
            if y > 0 {
                neighbours[2] = at(x, y - 1);
            }
            if y + 1 < height {
                neighbours[3] = at(x, y + 1);
            }
            let n = neighbours.iter().flatten();
            if f > 0.0 && n.clone().any(|&g| g <= 0.0) {
                OUTER
            } else if f >= FULL && n.clone().any(|&g| g < FULL) {
                INNER
            } else {
                NONE
            }
        })
        .collect()
}

/// The outline of the light named `name` of the document over `frame`:
/// [`volume`], [`factors`], [`outline`]. `None` when the document has no
/// such light or it does not compile alone.
#[must_use]
pub fn light_outline(
    doc: &rig::Document,
    scene: &Scene,
    frame: &Frame,
    name: &str,
) -> Option<Vec<u8>> {
    let desc = doc.lights.iter().find(|l| l.name == name)?;
    let light = volume(desc).ok()?;
    let f = factors(scene, frame, &light);
    Some(outline(
        &f,
        frame.window.width() as usize,
        frame.window.height() as usize,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outline_marks_both_crossings() {
        // A row: no surface, 0, 0, 0.5, 1, 1, 0.5, 0.
        let f = [
            None,
            Some(0.0),
            Some(0.0),
            Some(0.5),
            Some(1.0),
            Some(1.0),
            Some(0.5),
            Some(0.0),
        ];
        let o = outline(&f, f.len(), 1);
        assert_eq!(o, [NONE, NONE, NONE, OUTER, INNER, INNER, OUTER, NONE]);
        // Next to a pixel with no surface, nothing is marked.
        let f = [None, Some(0.5), Some(1.0), None];
        assert_eq!(outline(&f, 2, 2), [NONE, NONE, NONE, NONE]);
    }
}
