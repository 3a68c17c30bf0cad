//! Fog as in Barzel's "Lighting Controls for Computer Cinematography" (JGT
//! 1997), footnote 2: "The fog is calculated by computing the incident light
//! on hypothetical fog particles along each viewing ray, and accumulating
//! the total light scattered back to the viewer. The fog has no effect on
//! the light incident on the objects." That is single scattering: for one
//! light and one view ray segment, [`Fog::integrate`] marches the segment,
//! asks the light (a closure: this crate knows nothing of lights) what
//! arrives at each sample, and sums it weighted by the fog's density, its
//! [`Phase`] function and, optionally, the extinction between the sample
//! and the eye. Every figure of the paper shows its lights this way.
//!
//! The key design decision is that the caller also says *where* along the
//! ray the light can be non-zero: a list of spans of `t`, which a light
//! model computes conservatively from its pyramid and cuton/cutoff. The
//! march samples only inside those spans, with the same step in each, so a
//! light costs in proportion to the length of the ray it can reach and
//! nothing where it is provably zero. Each light sample is weighted by the
//! exact integral of the density (and transmittance) over its stratum, so
//! constant and height-graded fog are integrated exactly wherever the light
//! itself is constant, whatever the step.
//!
//! # Conventions
//!
//! - World space is the caller's; `y` is up (for [`HeightFalloff`]).
//! - A ray is `origin + t·dir` with `dir` a unit vector, so `t` is in world
//!   units; segments are `[0, t_max]`.
//! - Density σ is per world unit; optical depth is dimensionless.
//! - Colors are linear RGB.
//! - The phase angle θ is between the direction toward the light and the
//!   direction toward the viewer (`−dir`); `cos θ = −1` looking straight
//!   into the light. [`Fog::integrate`] uses the phase normalized to a
//!   **mean of 1 over the sphere** ([`Phase::factor`], 4π times the
//!   physicists' [`Phase::eval`]), so isotropic fog scatters exactly "the
//!   light arriving": σ·s·L·color for a constant light `L` over a length
//!   `s` of thin fog.
//!
//! # Example
//!
//! A constant white light from above, in constant fog, matches the closed
//! form with and without extinction:
//!
//! ```
//! use lightrig_fog::{Fog, Sampling, WHOLE_RAY};
//! use glam::Vec3;
//!
//! # fn main() -> Result<(), lightrig_fog::Error> {
//! let (sigma, s) = (0.05, 8.0);
//! let color = Vec3::new(0.9, 0.8, 0.7);
//! let fog = Fog::new(sigma, color)?.with_sampling(Sampling::StepLength(0.25))?;
//! let light = |_p: Vec3| Some((Vec3::splat(2.0), Vec3::Y));
//!
//! let (origin, dir) = (Vec3::ZERO, Vec3::Z);
//! let thin = fog.integrate(origin, dir, s, WHOLE_RAY, 0.5, light);
//! let want = sigma * s * 2.0 * color;
//! assert!((thin - want).abs().max_element() < 1e-5);
//!
//! // With extinction: L·color·(1 − e^{−σs}), and the surface behind is
//! // dimmed by e^{−σs}.
//! let fog = fog.with_extinction(true);
//! let dim = fog.integrate(origin, dir, s, WHOLE_RAY, 0.5, light);
//! let t = (-sigma * s).exp();
//! assert!((dim - 2.0 * color * (1.0 - t)).abs().max_element() < 1e-5);
//! assert!((fog.transmittance(origin, dir, s) - t).abs() < 1e-6);
//!
//! // The light only reaches t in [2, 3]: sampled there alone.
//! let mut calls = 0;
//! let lit = fog.integrate(origin, dir, s, &[(2.0, 3.0)], 0.5, |_| {
//!     calls += 1;
//!     light(Vec3::ZERO)
//! });
//! assert_eq!(calls, 4); // 1 unit / 0.25
//! let want = 2.0 * color * ((-2.0 * sigma).exp() - (-3.0 * sigma).exp());
//! assert!((lit - want).abs().max_element() < 1e-5);
//! # Ok(())
//! # }
//! ```
#![deny(missing_docs)]

mod fog;
mod height;
mod phase;
mod sampling;
mod spans;

/// The parameter error of every constructor here: `falloff`'s, shared by
/// the math crates (one error shape; see `docs/conventions.md`).
pub use falloff::{Error, ErrorKind};
pub use fog::Fog;
pub use height::HeightFalloff;
pub use phase::Phase;
pub use sampling::Sampling;
pub use spans::{clip_spans, WHOLE_RAY};
