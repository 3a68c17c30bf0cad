//! [`TextureError`]: why an image could not be loaded or a texture built.

use std::fmt;
use std::path::{Path, PathBuf};

/// Why an image could not be loaded, or a texture could not be built from
/// it: a [`TextureErrorKind`] and, when a file is involved, its path.
///
/// Its `Display` names the file first (`leaves.png: no channel `A` (the
/// image has Y)`), so that a caller can add the `.rig` key and print it.
#[derive(Debug)]
pub struct TextureError {
    path: Option<PathBuf>,
    kind: TextureErrorKind,
}

/// What went wrong (see [`TextureError`]).
#[derive(Debug)]
#[non_exhaustive]
pub enum TextureErrorKind {
    /// The file does not exist.
    NotFound,
    /// The file exists but could not be read.
    Io(std::io::Error),
    /// The file is damaged or truncated: the decoder's message.
    Corrupt(String),
    /// The file is not a PNG, JPEG or EXR image, or uses a feature this
    /// crate does not read (subsampled or deep EXR channels, 1-, 2- or
    /// 4-bit PNGs, ...).
    Unsupported(String),
    /// The image has zero width or height.
    Empty,
    /// The image holds more samples than [`MAX_SAMPLES`](crate::MAX_SAMPLES).
    TooLarge {
        /// Width, pixels.
        width: usize,
        /// Height, pixels.
        height: usize,
        /// Number of channels.
        channels: usize,
    },
    /// The image lacks the channel a texture asked for.
    MissingChannel {
        /// The channel asked for.
        channel: String,
        /// The channels the image has.
        available: Vec<String>,
    },
    /// Pixel data whose length is not width × height × channels.
    PixelCount {
        /// width × height × channels.
        expected: usize,
        /// The length given.
        actual: usize,
    },
    /// Channel names that are empty, duplicated, or none at all.
    BadChannels(String),
    /// A texture parameter outside its range.
    Parameter {
        /// The parameter, as the builder method names it (`intensity`,
        /// `scale`, `near_blur`, ...).
        name: &'static str,
        /// What it must be, and what it was.
        reason: String,
    },
}

impl TextureError {
    /// An error of `kind`, about no file in particular.
    #[must_use]
    pub fn new(kind: TextureErrorKind) -> Self {
        Self { path: None, kind }
    }

    /// This error, about the file at `path`.
    #[must_use]
    pub fn with_path(mut self, path: impl Into<PathBuf>) -> Self {
        self.path = Some(path.into());
        self
    }

    /// `Ok` when `ok` (the builder's range test of parameter `name`) holds,
    /// else a [`TextureErrorKind::Parameter`] error whose reason reads
    /// "must be `expected`, got `got`".
    pub(crate) fn check(
        name: &'static str,
        ok: bool,
        expected: impl fmt::Display,
        got: impl fmt::Display,
    ) -> Result<(), Self> {
        if ok {
            return Ok(());
        }
        Err(Self::new(TextureErrorKind::Parameter {
            name,
            reason: format!("must be {expected}, got {got}"),
        }))
    }

    /// What went wrong.
    #[must_use]
    pub fn kind(&self) -> &TextureErrorKind {
        &self.kind
    }

    /// The file the error is about, if any.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }
}

impl fmt::Display for TextureErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TextureErrorKind::NotFound => f.write_str("no such file"),
            TextureErrorKind::Io(e) => write!(f, "cannot read the file: {e}"),
            TextureErrorKind::Corrupt(m) => write!(f, "corrupt or truncated image: {m}"),
            TextureErrorKind::Unsupported(m) => write!(f, "unsupported image: {m}"),
            TextureErrorKind::Empty => f.write_str("the image has zero width or height"),
            TextureErrorKind::TooLarge {
                width,
                height,
                channels,
            } => write!(
                f,
                "the image is too large ({width} × {height} × {channels} samples, at most {} allowed)",
                crate::MAX_SAMPLES
            ),
            TextureErrorKind::MissingChannel { channel, available } => write!(
                f,
                "no channel `{channel}` (the image has {})",
                available.join(", ")
            ),
            TextureErrorKind::PixelCount { expected, actual } => write!(
                f,
                "expected {expected} samples (width × height × channels), got {actual}"
            ),
            TextureErrorKind::BadChannels(m) => write!(f, "bad channel names: {m}"),
            TextureErrorKind::Parameter { name, reason } => write!(f, "`{name}` {reason}"),
        }
    }
}

impl fmt::Display for TextureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.path {
            Some(p) => write!(f, "{}: {}", p.display(), self.kind),
            None => self.kind.fmt(f),
        }
    }
}

impl std::error::Error for TextureError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            TextureErrorKind::Io(e) => Some(e),
            _ => None,
        }
    }
}
