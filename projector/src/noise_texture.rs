//! [`Noise`]: 2D fractal noise projected like a texture, for "dirty"
//! lights.

use crate::error::TextureError;
use crate::frame::Frame;
use ::noise::{Fbm, MultiFractal, NoiseFn, Perlin};
use glam::{Vec2, Vec3};

/// What a [`Noise`] modifies.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum NoiseMode {
    /// The light's intensity: the same factor in R, G and B (the default).
    #[default]
    Intensity,
    /// The light's color: three decorrelated noises, one per channel.
    Color,
}

/// The most octaves a [`Noise`] may have.
pub const MAX_OCTAVES: u32 = 32;

/// Per-channel shifts of the noise domain (noise cells): Perlin noise is 0
/// at every lattice point whatever its seed, so the three color channels
/// are moved off each other's lattice as well as seeded differently.
const CHANNEL_SHIFT: [[f64; 2]; 3] = [[0.0, 0.0], [0.371, 0.713], [0.593, 0.229]];

/// A 2D noise function projected from the light (or from a frame of its
/// own) that modifies its intensity or color: the paper's "dirty" lights
/// (section 2.4).
///
/// # Definition
/// At a world point P with (s, t) through the frame, the noise coordinate
/// is `q = (st + offset) · frequency`, and `n(q)` is fractal Brownian
/// motion of 2D Perlin gradient noise from the `noise` crate: `octaves`
/// octaves, each of `lacunarity` ≈ 2.09 (2π/3, so octaves do not share a
/// lattice) times the frequency and half the amplitude of the last,
/// normalized so that `n` lies in [−1, 1]. Gradient noise is symmetric
/// (its distribution is unchanged by negation), so its mean is 0; most
/// values lie within ±0.5.
///
/// The factor per channel is `max(0, 1 + amplitude · n)`: mean 1 over
/// space (while `amplitude <= 1` keeps the clamp from acting), range
/// `[max(0, 1 − amplitude), 1 + amplitude]`. [`NoiseMode::Intensity`]
/// uses one `n` for R, G and B; [`NoiseMode::Color`] three independent
/// ones (seeds and domain shifts of their own). `amplitude` is the
/// noise's intensity: 0 changes nothing. Points that do not project (at
/// or behind a perspective frame's apex) get factor 1.
///
/// Units: `frequency` in noise cells per (s, t) unit (4 = four cells
/// across the window), `offset` in (s, t) units (animate it to make the
/// dirt drift). Defaults: amplitude 0.5, frequency 4, offset (0, 0),
/// 4 octaves, the light's frame.
#[derive(Clone, Debug)]
pub struct Noise {
    mode: NoiseMode,
    seed: u32,
    amplitude: f32,
    frequency: f32,
    offset: Vec2,
    octaves: u32,
    frame: Option<Frame>,
    fbm: [Fbm<Perlin>; 3],
}

/// A well-mixed 32-bit hash (a round of splitmix-style mixing), so that the
/// seeds of the octaves and channels of nearby user seeds do not overlap.
fn mix(mut x: u32) -> u32 {
    x = (x ^ (x >> 16)).wrapping_mul(0x7feb_352d);
    x = (x ^ (x >> 15)).wrapping_mul(0x846c_a68b);
    x ^ (x >> 16)
}

fn build(seed: u32, channel: u32, octaves: u32) -> Fbm<Perlin> {
    let base = mix(seed ^ mix(channel.wrapping_add(0x9e37_79b9)));
    // The sources are made here, with wrapping seeds, rather than by
    // `Fbm::new(seed)`, which adds octave numbers to the seed unchecked.
    let sources = (0..octaves)
        .map(|k| Perlin::new(mix(base.wrapping_add(k))))
        .collect();
    Fbm::<Perlin>::new(0)
        .set_octaves(octaves as usize)
        .set_sources(sources)
}

impl Noise {
    /// A noise of `mode` with `seed` (any value; the same seed gives the
    /// same pattern) and the default controls.
    #[must_use]
    pub fn new(mode: NoiseMode, seed: u32) -> Self {
        let octaves = 4;
        Self {
            mode,
            seed,
            amplitude: 0.5,
            frequency: 4.0,
            offset: Vec2::ZERO,
            octaves,
            frame: None,
            fbm: [0, 1, 2].map(|c| build(seed, c, octaves)),
        }
    }

    /// This noise with another amplitude (dimensionless, >= 0; default 0.5).
    ///
    /// # Errors
    /// An `amplitude` parameter error unless finite and >= 0.
    pub fn with_amplitude(mut self, amplitude: f32) -> Result<Self, TextureError> {
        let ok = amplitude.is_finite() && amplitude >= 0.0;
        TextureError::check("amplitude", ok, "finite and >= 0", amplitude)?;
        self.amplitude = amplitude;
        Ok(self)
    }

    /// This noise with another base frequency (noise cells per (s, t)
    /// unit, > 0; default 4).
    ///
    /// # Errors
    /// A `frequency` parameter error unless finite and > 0.
    pub fn with_frequency(mut self, frequency: f32) -> Result<Self, TextureError> {
        let ok = frequency.is_finite() && frequency > 0.0;
        TextureError::check("frequency", ok, "finite and > 0", frequency)?;
        self.frequency = frequency;
        Ok(self)
    }

    /// This noise with another offset ((s, t) units; default (0, 0)).
    ///
    /// # Errors
    /// An `offset` parameter error unless finite.
    pub fn with_offset(mut self, offset: Vec2) -> Result<Self, TextureError> {
        TextureError::check("offset", offset.is_finite(), "finite", offset)?;
        self.offset = offset;
        Ok(self)
    }

    /// This noise with another number of octaves (1 to [`MAX_OCTAVES`];
    /// default 4).
    ///
    /// # Errors
    /// An `octaves` parameter error outside that range.
    pub fn with_octaves(mut self, octaves: u32) -> Result<Self, TextureError> {
        let ok = (1..=MAX_OCTAVES).contains(&octaves);
        TextureError::check(
            "octaves",
            ok,
            format_args!("in [1, {MAX_OCTAVES}]"),
            octaves,
        )?;
        self.octaves = octaves;
        self.fbm = [0, 1, 2].map(|c| build(self.seed, c, octaves));
        Ok(self)
    }

    /// This noise projected from `frame` instead of the light's frame.
    #[must_use]
    pub fn with_frame(mut self, frame: Frame) -> Self {
        self.frame = Some(frame);
        self
    }

    /// The raw noise `n` in [−1, 1] at `st`, per channel (all three equal
    /// in [`NoiseMode::Intensity`]).
    #[inline]
    #[must_use]
    pub fn value(&self, st: Vec2) -> Vec3 {
        let q = (st + self.offset) * self.frequency;
        let (x, y) = (f64::from(q.x), f64::from(q.y));
        let at = |c: usize| {
            let [dx, dy] = CHANNEL_SHIFT[c];
            self.fbm[c].get([x + dx, y + dy]) as f32
        };
        match self.mode {
            NoiseMode::Intensity => Vec3::splat(at(0)),
            NoiseMode::Color => Vec3::new(at(0), at(1), at(2)),
        }
    }

    /// The factor at the world point `p_world`: per channel
    /// `max(0, 1 + amplitude · n)`; projected through the noise's own
    /// frame if it has one, else `light_frame`. Multiplies the light's
    /// attenuation ([`NoiseMode::Intensity`], all three equal) or color
    /// ([`NoiseMode::Color`]).
    #[inline]
    #[must_use]
    pub fn factor(&self, p_world: Vec3, light_frame: &Frame) -> Vec3 {
        if self.amplitude == 0.0 {
            return Vec3::ONE;
        }
        let frame = self.frame.as_ref().unwrap_or(light_frame);
        match frame.project(p_world) {
            Some(q) if q.st.is_finite() => {
                (Vec3::ONE + self.amplitude * self.value(q.st)).max(Vec3::ZERO)
            }
            _ => Vec3::ONE,
        }
    }

    /// The mode.
    #[must_use]
    pub fn mode(&self) -> NoiseMode {
        self.mode
    }

    /// The seed.
    #[must_use]
    pub fn seed(&self) -> u32 {
        self.seed
    }

    /// The amplitude.
    #[must_use]
    pub fn amplitude(&self) -> f32 {
        self.amplitude
    }

    /// The base frequency, cells per (s, t) unit.
    #[must_use]
    pub fn frequency(&self) -> f32 {
        self.frequency
    }

    /// The offset, (s, t) units.
    #[must_use]
    pub fn offset(&self) -> Vec2 {
        self.offset
    }

    /// The number of octaves.
    #[must_use]
    pub fn octaves(&self) -> u32 {
        self.octaves
    }

    /// The noise's own frame, if it has one.
    #[must_use]
    pub fn frame(&self) -> Option<&Frame> {
        self.frame.as_ref()
    }
}
