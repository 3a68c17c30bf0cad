//! Cuton and cutoff: near and far truncation of the light along its axis
//! (section 2.2, Figs. 9 and 10; the first two steps of Fig. 24).

use crate::{EdgeCurve, Error};

/// Near and far truncation of a light along its axis, each with a soft zone
/// of adjustable width (section 2.2, "Cuton and cutoff").
///
/// For a depth `z` (light-space units along +Z), the factor is
///
/// ```text
/// cuton_factor(z)  = curve.step(cuton - cuton_edge, cuton, z)
/// cutoff_factor(z) = 1 - curve.step(cutoff, cutoff + cutoff_edge, z)
/// eval(z)          = cuton_factor(z) * cutoff_factor(z)
/// ```
///
/// as in Fig. 24. The cuton's soft zone lies *before* `cuton` (the light is
/// at full strength from `cuton` on), the cutoff's *after* `cutoff` (full
/// strength up to `cutoff`). An edge of 0 is a hard step: the light is on
/// for `cuton <= z < cutoff`.
///
/// Invariants, checked by [`CutOnOff::new`]: no parameter is NaN; the edges
/// are finite and >= 0; `cuton` is finite or −∞ (no cuton), `cutoff` is
/// finite or +∞ (no cutoff). `cuton > cutoff` is allowed and lights
/// nothing but the overlap of the soft zones, if any.
///
/// The [`Default`] is [`CutOnOff::NONE`]: neither cuton nor cutoff, factor 1
/// everywhere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CutOnOff {
    cuton: f32,
    cuton_edge: f32,
    cutoff: f32,
    cutoff_edge: f32,
    curve: EdgeCurve,
}

impl Default for CutOnOff {
    /// [`CutOnOff::NONE`].
    fn default() -> Self {
        Self::NONE
    }
}

impl CutOnOff {
    /// Neither cuton nor cutoff: the factor is exactly 1 for every `z`.
    /// `cuton = −∞`, `cutoff = +∞`, both edges 0, smoothstep.
    pub const NONE: CutOnOff = CutOnOff {
        cuton: f32::NEG_INFINITY,
        cuton_edge: 0.0,
        cutoff: f32::INFINITY,
        cutoff_edge: 0.0,
        curve: EdgeCurve::Smoothstep,
    };

    /// A cuton at `cuton` whose soft zone starts `cuton_edge` before it, and
    /// a cutoff at `cutoff` whose soft zone ends `cutoff_edge` after it,
    /// both shaped by `curve`.
    ///
    /// - `cuton`: light-space units along +Z; finite, or `f32::NEG_INFINITY`
    ///   for no cuton.
    /// - `cuton_edge`, `cutoff_edge`: widths in the same units, finite and
    ///   >= 0; 0 is a hard step.
    /// - `cutoff`: finite, or `f32::INFINITY` for no cutoff.
    ///
    /// # Errors
    ///
    /// [`ErrorKind::NotANumber`](crate::ErrorKind::NotANumber) if any value is NaN, [`ErrorKind::OutOfRange`](crate::ErrorKind::OutOfRange) if
    /// an edge is negative or infinite, `cuton` is +∞ or `cutoff` is −∞.
    /// Never panics.
    pub fn new(
        cuton: f32,
        cuton_edge: f32,
        cutoff: f32,
        cutoff_edge: f32,
        curve: EdgeCurve,
    ) -> Result<Self, Error> {
        Error::check("cuton", cuton, cuton < f32::INFINITY, "finite or -inf")?;
        Error::check(
            "cuton_edge",
            cuton_edge,
            cuton_edge.is_finite() && cuton_edge >= 0.0,
            "finite and >= 0",
        )?;
        Error::check(
            "cutoff",
            cutoff,
            cutoff > f32::NEG_INFINITY,
            "finite or +inf",
        )?;
        Error::check(
            "cutoff_edge",
            cutoff_edge,
            cutoff_edge.is_finite() && cutoff_edge >= 0.0,
            "finite and >= 0",
        )?;
        Ok(Self {
            cuton,
            cuton_edge,
            cutoff,
            cutoff_edge,
            curve,
        })
    }

    /// [`CutOnOff::new`] with `None` for "no cuton" and "no cutoff", the way
    /// optional parameters usually arrive. The edge of an absent end is
    /// still checked.
    ///
    /// # Errors
    ///
    /// As [`CutOnOff::new`].
    pub fn from_options(
        cuton: Option<f32>,
        cuton_edge: f32,
        cutoff: Option<f32>,
        cutoff_edge: f32,
        curve: EdgeCurve,
    ) -> Result<Self, Error> {
        Self::new(
            cuton.unwrap_or(f32::NEG_INFINITY),
            cuton_edge,
            cutoff.unwrap_or(f32::INFINITY),
            cutoff_edge,
            curve,
        )
    }

    /// The cuton distance; −∞ when there is no cuton.
    #[inline]
    #[must_use]
    pub fn cuton(&self) -> f32 {
        self.cuton
    }

    /// The width of the cuton's soft zone, >= 0.
    #[inline]
    #[must_use]
    pub fn cuton_edge(&self) -> f32 {
        self.cuton_edge
    }

    /// The cutoff distance; +∞ when there is no cutoff.
    #[inline]
    #[must_use]
    pub fn cutoff(&self) -> f32 {
        self.cutoff
    }

    /// The width of the cutoff's soft zone, >= 0.
    #[inline]
    #[must_use]
    pub fn cutoff_edge(&self) -> f32 {
        self.cutoff_edge
    }

    /// The curve of both soft zones.
    #[inline]
    #[must_use]
    pub fn curve(&self) -> EdgeCurve {
        self.curve
    }

    /// Whether there is a cuton (`cuton` is finite).
    #[inline]
    #[must_use]
    pub fn has_cuton(&self) -> bool {
        self.cuton > f32::NEG_INFINITY
    }

    /// Whether there is a cutoff (`cutoff` is finite).
    #[inline]
    #[must_use]
    pub fn has_cutoff(&self) -> bool {
        self.cutoff < f32::INFINITY
    }

    /// The cuton factor at depth `z`: `curve.step(cuton − cuton_edge, cuton,
    /// z)`, in [0, 1] and non-decreasing in `z`. Exactly 1 for every `z`
    /// (infinite ones included) when there is no cuton. A NaN `z` gives NaN
    /// (or 1 without a cuton). Never panics.
    #[inline]
    #[must_use]
    pub fn cuton_factor(&self, z: f32) -> f32 {
        if self.has_cuton() {
            self.curve.step(self.cuton - self.cuton_edge, self.cuton, z)
        } else {
            1.0
        }
    }

    /// The cutoff factor at depth `z`: `1 − curve.step(cutoff, cutoff +
    /// cutoff_edge, z)`, in [0, 1] and non-increasing in `z`. Exactly 1 for
    /// every `z` (infinite ones included) when there is no cutoff. A NaN `z`
    /// gives NaN (or 1 without a cutoff). Never panics.
    #[inline]
    #[must_use]
    pub fn cutoff_factor(&self, z: f32) -> f32 {
        if self.has_cutoff() {
            1.0 - self
                .curve
                .step(self.cutoff, self.cutoff + self.cutoff_edge, z)
        } else {
            1.0
        }
    }

    /// The whole factor at depth `z` (light-space units along +Z):
    /// `cuton_factor(z) · cutoff_factor(z)`, in [0, 1]. Never panics.
    #[inline]
    #[must_use]
    pub fn eval(&self, z: f32) -> f32 {
        self.cuton_factor(z) * self.cutoff_factor(z)
    }

    /// The depths where [`CutOnOff::eval`] can be non-zero, as `(start,
    /// end)`: it is 0 for `z < start` and for `z >= end`, except that an
    /// infinite end (no cuton, no cutoff) excludes nothing. `start =
    /// cuton − cuton_edge` (−∞ without a cuton), `end = cutoff +
    /// cutoff_edge` (+∞ without a cutoff). The range is empty when `start >=
    /// end`. A conservative bound for clipping rays (fog spans, say).
    #[inline]
    #[must_use]
    pub fn support(&self) -> (f32, f32) {
        (self.cuton - self.cuton_edge, self.cutoff + self.cutoff_edge)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ErrorKind;

    #[test]
    fn worked_example_smoothstep() {
        // Cuton at 2 with a zone of width 1, cutoff at 5 with a zone of 2.
        let c = CutOnOff::new(2.0, 1.0, 5.0, 2.0, EdgeCurve::Smoothstep).unwrap();
        assert_eq!(c.eval(0.5), 0.0);
        assert_eq!(c.eval(1.0), 0.0);
        // Halfway through the cuton zone: smoothstep(0.5) = 0.5.
        assert_eq!(c.eval(1.5), 0.5);
        // A quarter through: 3/16 - 2/64 = 0.15625.
        assert!((c.eval(1.25) - 0.15625).abs() < 1e-7);
        assert_eq!(c.eval(2.0), 1.0);
        assert_eq!(c.eval(5.0), 1.0);
        // Three quarters through the cutoff zone: 1 - 0.84375.
        assert!((c.eval(6.5) - 0.15625).abs() < 1e-7);
        assert_eq!(c.eval(7.0), 0.0);
        assert_eq!(c.eval(100.0), 0.0);
        assert_eq!(c.support(), (1.0, 7.0));
    }

    #[test]
    fn linear_cutoff_is_a_ramp() {
        let c = CutOnOff::new(f32::NEG_INFINITY, 0.0, 1.0, 4.0, EdgeCurve::Linear).unwrap();
        assert_eq!(c.eval(2.0), 0.75);
        assert_eq!(c.eval(3.0), 0.5);
        assert_eq!(c.eval(-1e30), 1.0);
    }

    #[test]
    fn hard_steps_with_zero_edges() {
        let c = CutOnOff::new(1.0, 0.0, 3.0, 0.0, EdgeCurve::Smoothstep).unwrap();
        assert_eq!(c.eval(0.999_999), 0.0);
        assert_eq!(c.eval(1.0), 1.0);
        assert_eq!(c.eval(2.999_999), 1.0);
        assert_eq!(c.eval(3.0), 0.0);
    }

    #[test]
    fn none_is_one_even_at_infinity() {
        for c in [CutOnOff::NONE, CutOnOff::default()] {
            assert!(!c.has_cuton() && !c.has_cutoff());
            for z in [f32::NEG_INFINITY, -1e30, 0.0, 1e30, f32::INFINITY] {
                assert_eq!(c.eval(z), 1.0, "z = {z}");
            }
            assert_eq!(c.support(), (f32::NEG_INFINITY, f32::INFINITY));
        }
        let c = CutOnOff::from_options(None, 2.0, None, 3.0, EdgeCurve::Linear).unwrap();
        assert_eq!(c.eval(f32::INFINITY), 1.0);
        assert_eq!(c.eval(f32::NEG_INFINITY), 1.0);
    }

    #[test]
    fn new_rejects_bad_parameters() {
        let s = EdgeCurve::Smoothstep;
        let bad = [
            (CutOnOff::new(0.0, -1.0, 1.0, 0.0, s), "cuton_edge"),
            (CutOnOff::new(0.0, f32::NAN, 1.0, 0.0, s), "cuton_edge"),
            (CutOnOff::new(0.0, f32::INFINITY, 1.0, 0.0, s), "cuton_edge"),
            (CutOnOff::new(0.0, 0.0, 1.0, -0.5, s), "cutoff_edge"),
            (CutOnOff::new(f32::NAN, 0.0, 1.0, 0.0, s), "cuton"),
            (CutOnOff::new(f32::INFINITY, 0.0, 1.0, 0.0, s), "cuton"),
            (CutOnOff::new(0.0, 0.0, f32::NAN, 0.0, s), "cutoff"),
            (CutOnOff::new(0.0, 0.0, f32::NEG_INFINITY, 0.0, s), "cutoff"),
        ];
        for (result, parameter) in bad {
            assert_eq!(result.unwrap_err().parameter(), parameter);
        }
        assert!(matches!(
            CutOnOff::new(0.0, f32::NAN, 1.0, 0.0, s),
            Err(e) if *e.kind() == ErrorKind::NotANumber
        ));
        // A negative zero edge is an edge of zero.
        assert!(CutOnOff::new(0.0, -0.0, 1.0, 0.0, s).is_ok());
    }

    #[test]
    fn crossed_cuton_and_cutoff_light_only_the_overlap() {
        let c = CutOnOff::new(5.0, 0.0, 2.0, 0.0, EdgeCurve::Smoothstep).unwrap();
        for z in [0.0, 2.0, 3.0, 5.0, 6.0] {
            assert_eq!(c.eval(z), 0.0);
        }
    }
}
