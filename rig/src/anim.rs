//! Animation: keyed curves, frame ranges and frame-numbered file names.
//!
//! "All parameters can of course be animated" (Barzel 1997, section 2). A
//! `.rig` file may give any numeric or vector parameter as a list of keys
//! instead of a constant (see [`crate`] and `docs/rig-format.md`,
//! "Animation"); the reader evaluates each curve at the frame it reads, so a
//! [`crate::Document`] always holds plain values of one frame, and every
//! frame is independent of the others.
//!
//! - [`Curve`]: keys `(frame, value)` with an [`Interpolation`]: `step`,
//!   `linear`, `smooth` (monotone cubic Hermite, Fritsch–Carlson: never
//!   overshoots its keys) or `catmull-rom` (may overshoot). Before the first
//!   key and after the last the end values hold.
//! - [`FrameRange`]: `"1-48"`, `"1-48:4"` (every fourth), `"12"`, as written
//!   in `[render] frames` and on the command line.
//! - [`frame_path`]: `rain.####.png` at frame 7 is `rain.0007.png`.
//!
//! ```
//! use lightrig_rig::anim::{Curve, FrameRange, Interpolation, Key};
//! let c = Curve::new(
//!     vec![Key::new(1.0, [0.0]), Key::new(25.0, [2.0])],
//!     Interpolation::Linear,
//! )?;
//! assert_eq!(c.eval(13.0), [1.0]);
//! assert_eq!(c.eval(100.0), [2.0]); // holds after the last key
//! let frames: Vec<i64> = FrameRange::parse("1-12:4")?.iter().collect();
//! assert_eq!(frames, [1, 5, 9]);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// How a [`Curve`] goes from one key to the next.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// Holds the value of the previous key until the next key's frame
    /// (`"step"`).
    Step,
    /// Straight lines between keys (`"linear"`, the default).
    #[default]
    Linear,
    /// Monotone cubic Hermite interpolation (Fritsch and Carlson 1980,
    /// `"smooth"`): continuous with a continuous first derivative, and each
    /// piece between two keys stays between their two values and is
    /// monotone. So the curve never overshoots its keys, monotone keys give
    /// a monotone curve, and a key that is a local extremum (or equal to a
    /// neighbour) has a flat tangent. Vector values are interpolated
    /// component by component.
    Smooth,
    /// Catmull-Rom spline (`"catmull-rom"`): cubic Hermite with the tangent
    /// at each key the slope between its two neighbours (one-sided at the
    /// ends). Continuous with a continuous first derivative, but it may
    /// overshoot its keys: use [`Interpolation::Smooth`] for values that must
    /// stay within their keys.
    CatmullRom,
}

impl Interpolation {
    /// Every interpolation with its name in files, in documentation order.
    pub const ALL: [(&'static str, Interpolation); 4] = [
        ("step", Interpolation::Step),
        ("linear", Interpolation::Linear),
        ("smooth", Interpolation::Smooth),
        ("catmull-rom", Interpolation::CatmullRom),
    ];

    /// The name in files: `"step"`, `"linear"`, `"smooth"`,
    /// `"catmull-rom"`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Interpolation::Step => "step",
            Interpolation::Linear => "linear",
            Interpolation::Smooth => "smooth",
            Interpolation::CatmullRom => "catmull-rom",
        }
    }

    /// The interpolation of that name (exact, as in [`Interpolation::ALL`]).
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().find(|(n, _)| *n == name).map(|&(_, i)| i)
    }
}

impl fmt::Display for Interpolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One key of a [`Curve`]: the value at a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key<const N: usize> {
    /// The frame number (any finite value; fractional frames are allowed).
    pub frame: f32,
    /// The value at that frame, each component finite.
    pub value: [f32; N],
}

impl<const N: usize> Key<N> {
    /// The key `value` at `frame`.
    #[must_use]
    pub const fn new(frame: f32, value: [f32; N]) -> Self {
        Self { frame, value }
    }
}

/// Why a list of keys is not a curve. `index` is the position of the
/// offending key in the list given to [`Curve::new`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CurveError {
    /// There are no keys.
    #[error("a curve needs at least one key")]
    Empty,
    /// A key's frame or a component of its value is NaN or infinite.
    #[error("key {index} has a frame or value that is not finite")]
    NotFinite {
        /// The key's position.
        index: usize,
    },
    /// A key's frame is before the previous key's (keys must be sorted).
    #[error("key {index} comes before the previous key's frame: keys must be sorted by frame")]
    Unsorted {
        /// The key's position.
        index: usize,
    },
    /// A key has the same frame as the previous key.
    #[error("key {index} has the same frame as the previous key")]
    DuplicateFrame {
        /// The key's position.
        index: usize,
    },
}

/// A keyed value of `N` components: `N = 1` for a number, 2 or 3 for a
/// vector or color.
///
/// Keys are sorted by frame, strictly increasing; [`Curve::eval`] passes
/// through every key exactly, and holds the first key's value before it and
/// the last key's value after it.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve<const N: usize> {
    keys: Vec<Key<N>>,
    interpolation: Interpolation,
    /// Per key, the tangent (value per frame) of each component; empty for
    /// step and linear curves.
    tangents: Vec<[f64; N]>,
}

impl<const N: usize> Curve<N> {
    /// A curve through `keys`, which must be non-empty, finite and sorted by
    /// frame with no frame twice.
    ///
    /// # Errors
    /// [`CurveError`] names the first key at fault.
    pub fn new(keys: Vec<Key<N>>, interpolation: Interpolation) -> Result<Self, CurveError> {
        if keys.is_empty() {
            return Err(CurveError::Empty);
        }
        for (index, k) in keys.iter().enumerate() {
            if !k.frame.is_finite() || k.value.iter().any(|x| !x.is_finite()) {
                return Err(CurveError::NotFinite { index });
            }
            if index > 0 {
                let previous = keys[index - 1].frame;
                if k.frame == previous {
                    return Err(CurveError::DuplicateFrame { index });
                }
                if k.frame < previous {
                    return Err(CurveError::Unsorted { index });
                }
            }
        }
        let tangents = match interpolation {
            Interpolation::Step | Interpolation::Linear => Vec::new(),
            Interpolation::Smooth => fritsch_carlson(&keys),
            Interpolation::CatmullRom => catmull_rom(&keys),
        };
        Ok(Self {
            keys,
            interpolation,
            tangents,
        })
    }

    /// A curve with the one key `value` (at frame 1): the same value at
    /// every frame.
    #[must_use]
    pub fn constant(value: [f32; N]) -> Self {
        Self {
            keys: vec![Key::new(1.0, value)],
            interpolation: Interpolation::Linear,
            tangents: Vec::new(),
        }
    }

    /// The keys, sorted by frame.
    #[must_use]
    pub fn keys(&self) -> &[Key<N>] {
        &self.keys
    }

    /// How the curve goes from key to key.
    #[must_use]
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    /// The value at `frame`: a key's value exactly at its frame, the first
    /// key's before it and the last key's after it (and the first key's for
    /// a NaN frame); between keys, as [`Curve::interpolation`] says.
    #[must_use]
    pub fn eval(&self, frame: f32) -> [f32; N] {
        match self.segment(frame) {
            Err(value) => value,
            Ok((i, t)) => {
                let mut out = [0.0; N];
                for (c, o) in out.iter_mut().enumerate() {
                    let y = self.piece(i, t, c);
                    *o = if self.interpolation == Interpolation::Smooth {
                        // Each smooth piece is monotone between its two
                        // keys (tested without this clamp); it only keeps
                        // rounding from stepping outside them.
                        let (a, b) = self.ends(i, c);
                        y.clamp(a.min(b), a.max(b)) as f32
                    } else {
                        y as f32
                    };
                }
                out
            }
        }
    }

    /// The piece `frame` is on, `(i, t)`: between keys `i` and `i + 1`, at
    /// `t` in (0, 1); or the value itself at or outside the keys.
    fn segment(&self, frame: f32) -> Result<(usize, f64), [f32; N]> {
        let keys = &self.keys;
        // The first key after `frame`: 0 before the first key (or NaN).
        let i = keys.partition_point(|k| k.frame <= frame);
        if i == 0 {
            return Err(keys[0].value);
        }
        let a = &keys[i - 1];
        if i == keys.len() || frame == a.frame {
            return Err(a.value);
        }
        let b = &keys[i];
        let t = (f64::from(frame) - f64::from(a.frame)) / (f64::from(b.frame) - f64::from(a.frame));
        if self.interpolation == Interpolation::Step {
            return Err(a.value);
        }
        Ok((i - 1, t))
    }

    fn ends(&self, i: usize, c: usize) -> (f64, f64) {
        (
            f64::from(self.keys[i].value[c]),
            f64::from(self.keys[i + 1].value[c]),
        )
    }

    /// Component `c` of the piece from key `i` to key `i + 1` at `t` in
    /// [0, 1], unclamped (linear or cubic Hermite).
    fn piece(&self, i: usize, t: f64, c: usize) -> f64 {
        let (ya, yb) = self.ends(i, c);
        if self.tangents.is_empty() {
            return ya + t * (yb - ya);
        }
        let h = f64::from(self.keys[i + 1].frame) - f64::from(self.keys[i].frame);
        let (ma, mb) = (self.tangents[i][c], self.tangents[i + 1][c]);
        let t2 = t * t;
        let t3 = t2 * t;
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = t3 - 2.0 * t2 + t;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = t3 - t2;
        h00 * ya + h10 * h * ma + h01 * yb + h11 * h * mb
    }
}

/// The slopes between consecutive keys, per component.
fn secants<const N: usize>(keys: &[Key<N>]) -> Vec<[f64; N]> {
    keys.windows(2)
        .map(|w| {
            let h = f64::from(w[1].frame) - f64::from(w[0].frame);
            let mut d = [0.0; N];
            for (c, d) in d.iter_mut().enumerate() {
                *d = (f64::from(w[1].value[c]) - f64::from(w[0].value[c])) / h;
            }
            d
        })
        .collect()
}

/// Fritsch–Carlson tangents: the mean of the neighbouring slopes (zero at a
/// local extremum or next to a flat piece), one-sided at the ends, then
/// scaled into the circle alpha² + beta² <= 9 of each piece, which makes
/// every piece monotone.
fn fritsch_carlson<const N: usize>(keys: &[Key<N>]) -> Vec<[f64; N]> {
    let n = keys.len();
    let mut m = vec![[0.0; N]; n];
    if n < 2 {
        return m;
    }
    let d = secants(keys);
    for c in 0..N {
        m[0][c] = d[0][c];
        m[n - 1][c] = d[n - 2][c];
        for k in 1..n - 1 {
            let (before, after) = (d[k - 1][c], d[k][c]);
            m[k][c] = if before * after <= 0.0 {
                0.0
            } else {
                0.5 * (before + after)
            };
        }
        for k in 0..n - 1 {
            let delta = d[k][c];
            if delta == 0.0 {
                m[k][c] = 0.0;
                m[k + 1][c] = 0.0;
                continue;
            }
            let alpha = m[k][c] / delta;
            let beta = m[k + 1][c] / delta;
            let s = alpha * alpha + beta * beta;
            if s > 9.0 {
                let tau = 3.0 / s.sqrt();
                m[k][c] = tau * alpha * delta;
                m[k + 1][c] = tau * beta * delta;
            }
        }
    }
    m
}

/// Catmull-Rom tangents for uneven keys: the slope from the previous key to
/// the next, one-sided at the ends.
fn catmull_rom<const N: usize>(keys: &[Key<N>]) -> Vec<[f64; N]> {
    let n = keys.len();
    let mut m = vec![[0.0; N]; n];
    if n < 2 {
        return m;
    }
    let d = secants(keys);
    m[0] = d[0];
    m[n - 1] = d[n - 2];
    for (k, w) in keys.windows(3).enumerate() {
        let (before, after) = (&w[0], &w[2]);
        let h = f64::from(after.frame) - f64::from(before.frame);
        for (c, t) in m[k + 1].iter_mut().enumerate() {
            *t = (f64::from(after.value[c]) - f64::from(before.value[c])) / h;
        }
    }
    m
}

/// The largest frame number (in magnitude) of a [`FrameRange`]: 2^24, so
/// every frame converts to `f32` exactly.
pub const MAX_FRAME: i64 = 1 << 24;

/// An inclusive range of whole frames with a step: `"1-48"` (1 to 48),
/// `"1-48:4"` (1, 5, ..., 45), `"12"` (frame 12 alone). Frames may be
/// negative (`"-5-10"`, `"-10--5"`); every frame is within ±[`MAX_FRAME`].
///
/// Iterating yields `start`, `start + step`, ... up to `end` (which is
/// included only when the step lands on it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FrameRange {
    start: i64,
    end: i64,
    step: u32,
}

/// Why a frame range is not valid; its `Display` is the whole message.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct FrameRangeError {
    message: String,
}

impl FrameRangeError {
    fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }

    /// What is wrong, one line.
    #[must_use]
    pub fn message(&self) -> &str {
        &self.message
    }
}

const RANGE_FORMS: &str = "expected e.g. \"1-48\", \"1-48:4\" (every 4th) or \"12\"";

impl FrameRange {
    /// Frames `start..=end` every `step` frames (a range of one frame gets
    /// step 1).
    ///
    /// # Errors
    /// When `end < start`, `step` is 0, or a frame is beyond ±[`MAX_FRAME`].
    pub fn new(start: i64, end: i64, step: u32) -> Result<Self, FrameRangeError> {
        for f in [start, end] {
            if f.abs() > MAX_FRAME {
                return Err(FrameRangeError::new(format!(
                    "frame {f} is too large (at most ±{MAX_FRAME})"
                )));
            }
        }
        if end < start {
            return Err(FrameRangeError::new(format!(
                "the range ends (at {end}) before it starts (at {start})"
            )));
        }
        if step == 0 {
            return Err(FrameRangeError::new("the step must be at least 1"));
        }
        // One frame has no step: `7` and `7-7:2` are the same range.
        let step = if start == end { 1 } else { step };
        Ok(Self { start, end, step })
    }

    /// The one frame `frame`.
    ///
    /// # Errors
    /// When `frame` is beyond ±[`MAX_FRAME`].
    pub fn single(frame: i64) -> Result<Self, FrameRangeError> {
        Self::new(frame, frame, 1)
    }

    /// Parses `"START-END"`, `"START-END:STEP"` or `"FRAME"` (whole numbers,
    /// spaces around them allowed; STEP >= 1).
    ///
    /// # Errors
    /// A message saying what is wrong with the text.
    pub fn parse(text: &str) -> Result<Self, FrameRangeError> {
        let s = text.trim();
        if s.is_empty() {
            return Err(FrameRangeError::new(format!(
                "the frame range is empty: {RANGE_FORMS}"
            )));
        }
        let (range, step) = match s.split_once(':') {
            Some((r, st)) => (r.trim(), Some(st.trim())),
            None => (s, None),
        };
        let frame = |p: &str| -> Result<i64, FrameRangeError> {
            let p = p.trim();
            p.parse::<i64>().map_err(|_| {
                FrameRangeError::new(format!(
                    "{p:?} is not a whole frame number (in {text:?}): {RANGE_FORMS}"
                ))
            })
        };
        let (start, end) = match split_range(range) {
            Some((a, b)) => (frame(a)?, frame(b)?),
            None => {
                let f = frame(range)?;
                if step.is_some() {
                    return Err(FrameRangeError::new(format!(
                        "a step needs a range START-END:STEP (in {text:?})"
                    )));
                }
                (f, f)
            }
        };
        let step = match step {
            None => 1,
            Some(st) => st.parse::<u32>().ok().filter(|&n| n >= 1).ok_or_else(|| {
                FrameRangeError::new(format!(
                    "the step {st:?} is not a whole number >= 1 (in {text:?})"
                ))
            })?,
        };
        Self::new(start, end, step)
    }

    /// The first frame.
    #[must_use]
    pub fn start(&self) -> i64 {
        self.start
    }

    /// The end of the range as written (inclusive; see [`FrameRange::last`]
    /// for the last frame the step reaches).
    #[must_use]
    pub fn end(&self) -> i64 {
        self.end
    }

    /// Frames between consecutive frames of the range, >= 1.
    #[must_use]
    pub fn step(&self) -> u32 {
        self.step
    }

    /// How many frames the range has (at least 1).
    #[must_use]
    pub fn frame_count(&self) -> u64 {
        // Bounded by MAX_FRAME, so none of this overflows.
        ((self.end - self.start) / i64::from(self.step) + 1) as u64
    }

    /// The last frame the step reaches.
    #[must_use]
    pub fn last(&self) -> i64 {
        self.start + (self.frame_count() as i64 - 1) * i64::from(self.step)
    }

    /// Whether `frame` is one of the range's frames.
    #[must_use]
    pub fn contains(&self, frame: i64) -> bool {
        (self.start..=self.end).contains(&frame) && (frame - self.start) % i64::from(self.step) == 0
    }

    /// The frames, in increasing order.
    #[must_use]
    pub fn iter(&self) -> FrameIter {
        FrameIter {
            next: self.start,
            end: self.end,
            step: i64::from(self.step),
        }
    }
}

/// The `-` between START and END: not a leading sign, and right after a
/// digit (spaces allowed between).
fn split_range(s: &str) -> Option<(&str, &str)> {
    s.char_indices().skip(1).find_map(|(i, c)| {
        let after_digit = s[..i].trim_end().ends_with(|d: char| d.is_ascii_digit());
        (c == '-' && after_digit).then(|| (&s[..i], &s[i + 1..]))
    })
}

impl FromStr for FrameRange {
    type Err = FrameRangeError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}

impl fmt::Display for FrameRange {
    /// `"12"`, `"1-48"` or `"1-48:4"`: what [`FrameRange::parse`] reads back.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.start == self.end {
            write!(f, "{}", self.start)
        } else if self.step == 1 {
            write!(f, "{}-{}", self.start, self.end)
        } else {
            write!(f, "{}-{}:{}", self.start, self.end, self.step)
        }
    }
}

impl IntoIterator for FrameRange {
    type Item = i64;
    type IntoIter = FrameIter;
    fn into_iter(self) -> FrameIter {
        self.iter()
    }
}

impl IntoIterator for &FrameRange {
    type Item = i64;
    type IntoIter = FrameIter;
    fn into_iter(self) -> FrameIter {
        self.iter()
    }
}

/// The frames of a [`FrameRange`], in increasing order.
#[derive(Clone, Debug)]
pub struct FrameIter {
    next: i64,
    end: i64,
    step: i64,
}

impl Iterator for FrameIter {
    type Item = i64;

    fn next(&mut self) -> Option<i64> {
        if self.next > self.end {
            return None;
        }
        let f = self.next;
        // Frames are within ±2^24 and steps within u32: no overflow.
        self.next += self.step;
        Some(f)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = if self.next > self.end {
            0
        } else {
            ((self.end - self.next) / self.step + 1) as usize
        };
        (n, Some(n))
    }
}

impl ExactSizeIterator for FrameIter {}

/// `pattern` with its frame-number patterns replaced by `frame`: each run
/// of `#` becomes the frame zero-padded to the run's length (`####` at
/// frame 7 is `0007`, at frame 12345 `12345`), `%d` the frame unpadded and
/// `%0Nd` (N = 1 to 99) the frame zero-padded to N digits, printf style. A
/// negative frame keeps its sign within the width (`-007` for `####`).
/// Everything else, any other `%` included, is kept; a path that is not
/// UTF-8 is returned unchanged.
///
/// ```
/// use lightrig_rig::anim::frame_path;
/// use std::path::Path;
/// assert_eq!(frame_path(Path::new("rain.####.png"), 7), Path::new("rain.0007.png"));
/// assert_eq!(frame_path(Path::new("map.%03d.exr"), 42), Path::new("map.042.exr"));
/// assert_eq!(frame_path(Path::new("still.png"), 7), Path::new("still.png"));
/// ```
#[must_use]
pub fn frame_path(pattern: &Path, frame: i64) -> PathBuf {
    match pattern.to_str() {
        Some(s) => PathBuf::from(substitute(s, Some(frame)).0),
        None => pattern.to_path_buf(),
    }
}

/// Whether `path` has a frame-number pattern that [`frame_path`] replaces
/// (a `#`, a `%d` or a `%0Nd`).
#[must_use]
pub fn has_frame_pattern(path: &Path) -> bool {
    path.to_str().is_some_and(|s| substitute(s, None).1)
}

/// Replaces the patterns of `s` by `frame` (or finds them when `frame` is
/// `None`); returns the result and whether there was a pattern.
fn substitute(s: &str, frame: Option<i64>) -> (String, bool) {
    let mut out = String::with_capacity(s.len() + 8);
    let mut found = false;
    let mut rest = s;
    while let Some(i) = rest.find(['#', '%']) {
        out.push_str(&rest[..i]);
        rest = &rest[i..];
        let (width, len) = if rest.starts_with('#') {
            let n = rest.len() - rest.trim_start_matches('#').len();
            (n, n)
        } else {
            match printf_width(rest) {
                Some(p) => p,
                None => {
                    out.push('%');
                    rest = &rest[1..];
                    continue;
                }
            }
        };
        found = true;
        if let Some(f) = frame {
            out.push_str(&format!("{f:0width$}"));
        }
        rest = &rest[len..];
    }
    out.push_str(rest);
    (out, found)
}

/// For `s` starting with `%d` or `%0Nd`: the zero-padding width (0 for
/// `%d`) and the pattern's length in bytes.
fn printf_width(s: &str) -> Option<(usize, usize)> {
    let b = s.as_bytes();
    if b.get(1) == Some(&b'd') {
        return Some((0, 2));
    }
    if b.get(1) != Some(&b'0') {
        return None;
    }
    let digits = b[2..].iter().take_while(|c| c.is_ascii_digit()).count();
    if !(1..=2).contains(&digits) || b.get(2 + digits) != Some(&b'd') {
        return None;
    }
    let width = s[2..2 + digits].parse().ok()?;
    Some((width, 3 + digits))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Keys of one component with strictly increasing frames; `monotone`
    /// makes the values non-decreasing (some steps flat).
    fn keys(monotone: bool) -> impl Strategy<Value = Vec<Key<1>>> {
        (
            -50.0f32..50.0,
            prop::collection::vec(
                (0.5f32..20.0, prop_oneof![Just(0.0f32), -30.0f32..30.0]),
                2..9,
            ),
        )
            .prop_map(move |(start, steps)| {
                let (mut frame, mut value) = (start, 0.0f32);
                steps
                    .into_iter()
                    .map(|(gap, rise)| {
                        let k = Key::new(frame, [value]);
                        frame += gap;
                        value += if monotone { rise.abs() } else { rise };
                        k
                    })
                    .collect()
            })
    }

    /// Whether the unclamped pieces of `curve` stay between their two keys
    /// and (for `monotone`) never turn back, sampled in f64.
    fn pieces_are_monotone_and_bounded(curve: &Curve<1>, monotone: bool) -> bool {
        (0..curve.keys.len() - 1).all(|i| {
            let (a, b) = curve.ends(i, 0);
            let tol = 1e-9 * (1.0 + a.abs().max(b.abs()));
            let mut previous = a;
            (0..=200).all(|j| {
                let y = curve.piece(i, f64::from(j) / 200.0, 0);
                let inside = y >= a.min(b) - tol && y <= a.max(b) + tol;
                let forward = !monotone || (y - previous) * (b - a) >= -tol;
                previous = y;
                inside && forward
            })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// Fritsch–Carlson itself, without the clamp of `eval`: every piece
        /// is monotone and within its keys, monotone data or not.
        #[test]
        fn fritsch_carlson_pieces_never_overshoot(keys in keys(false)) {
            let curve = Curve::new(keys, Interpolation::Smooth).unwrap();
            prop_assert!(pieces_are_monotone_and_bounded(&curve, true));
        }

        #[test]
        fn fritsch_carlson_on_monotone_keys(keys in keys(true)) {
            let curve = Curve::new(keys, Interpolation::Smooth).unwrap();
            prop_assert!(pieces_are_monotone_and_bounded(&curve, true));
        }
    }

    #[test]
    fn the_check_catches_an_overshoot() {
        // Catmull-Rom past a flat pair overshoots (10.625 at frame 15), and
        // steep-then-shallow monotone data makes it overshoot too.
        let keys = vec![
            Key::new(0.0, [0.0]),
            Key::new(10.0, [10.0]),
            Key::new(20.0, [10.0]),
        ];
        let cr = Curve::new(keys.clone(), Interpolation::CatmullRom).unwrap();
        assert!(!pieces_are_monotone_and_bounded(&cr, true));
        let keys = vec![
            Key::new(0.0, [0.0]),
            Key::new(1.0, [10.0]),
            Key::new(20.0, [11.0]),
        ];
        let cr = Curve::new(keys.clone(), Interpolation::CatmullRom).unwrap();
        assert!(!pieces_are_monotone_and_bounded(&cr, true));
        let smooth = Curve::new(keys, Interpolation::Smooth).unwrap();
        assert!(pieces_are_monotone_and_bounded(&smooth, true));
    }

    #[test]
    fn printf_patterns() {
        assert_eq!(printf_width("%d"), Some((0, 2)));
        assert_eq!(printf_width("%04d.png"), Some((4, 4)));
        assert_eq!(printf_width("%010d"), Some((10, 5)));
        assert_eq!(printf_width("%4d"), None);
        assert_eq!(printf_width("%0d"), None);
        assert_eq!(printf_width("%"), None);
        assert_eq!(printf_width("%s"), None);
    }

    #[test]
    fn split_range_skips_signs() {
        assert_eq!(split_range("1-48"), Some(("1", "48")));
        assert_eq!(split_range("-5-10"), Some(("-5", "10")));
        assert_eq!(split_range("-10--5"), Some(("-10", "-5")));
        assert_eq!(split_range("1 - 4"), Some(("1 ", " 4")));
        assert_eq!(split_range("-5"), None);
        assert_eq!(split_range("12"), None);
    }
}
