//! [`Error`]: why a depth map could not be built, written or read.

use std::fmt;
use std::path::{Path, PathBuf};

/// Why a depth map could not be built, written or read: an [`ErrorKind`]
/// and, for file operations, the path of the file.
///
/// `Display` prints `path: what went wrong` (or just what went wrong when
/// no file is involved).
#[derive(Debug)]
pub struct Error {
    kind: ErrorKind,
    path: Option<PathBuf>,
}

/// What went wrong.
#[derive(Debug)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A side of the map is 0 or larger than [`MAX_SIZE`](crate::MAX_SIZE).
    BadSize {
        /// The width asked for, in pixels.
        width: u64,
        /// The height asked for, in pixels.
        height: u64,
    },
    /// The number of depths is not `width · height`.
    DepthCount {
        /// `width · height`.
        expected: usize,
        /// The length of the depth vector.
        found: usize,
    },
    /// A depth is NaN (row-major index, row 0 at the top).
    NanDepth {
        /// Index into the depth vector.
        index: usize,
    },
    /// A [`ShadowFilter`](crate::ShadowFilter) field is out of its range.
    BadFilter {
        /// The field's name (`blur`, `samples`, `bias`, `slope_bias`).
        field: &'static str,
        /// What the field must be.
        expected: &'static str,
    },
    /// The file could not be opened, written or renamed.
    Io(std::io::Error),
    /// The file is not a readable OpenEXR file, or the encoder failed.
    Exr(String),
    /// The file has no single 32-bit float channel named `Z` in a single
    /// part.
    Channel(String),
    /// A camera attribute (`shadowmap.*`) is missing, of the wrong type, or
    /// describes no valid frame.
    Camera {
        /// The attribute's name.
        attribute: &'static str,
        /// What is wrong with it.
        problem: String,
    },
    /// The map in the file is not of the size the caller expected.
    SizeMismatch {
        /// (width, height) expected, pixels.
        expected: (u32, u32),
        /// (width, height) in the file, pixels.
        found: (u32, u32),
    },
}

impl Error {
    /// An error not tied to a file.
    #[must_use]
    pub(crate) fn new(kind: ErrorKind) -> Self {
        Self { kind, path: None }
    }

    /// An error about the file at `path`.
    #[must_use]
    pub(crate) fn at(path: &Path, kind: ErrorKind) -> Self {
        Self {
            kind,
            path: Some(path.to_path_buf()),
        }
    }

    /// What went wrong, without the path.
    #[must_use]
    pub fn into_kind(self) -> ErrorKind {
        self.kind
    }

    /// What went wrong.
    #[must_use]
    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    /// The file involved, if any.
    #[must_use]
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ErrorKind::BadSize { width, height } => write!(
                f,
                "a depth map of {width}x{height} pixels: each side must be in 1..={}",
                crate::MAX_SIZE
            ),
            ErrorKind::DepthCount { expected, found } => {
                write!(
                    f,
                    "expected {expected} depths (width x height), got {found}"
                )
            }
            ErrorKind::NanDepth { index } => write!(f, "depth {index} is NaN"),
            ErrorKind::BadFilter { field, expected } => {
                write!(f, "shadow filter `{field}` must be {expected}")
            }
            ErrorKind::Io(e) => write!(f, "{e}"),
            ErrorKind::Exr(e) => write!(f, "not a readable EXR depth map: {e}"),
            ErrorKind::Channel(e) => write!(f, "{e}"),
            ErrorKind::Camera { attribute, problem } => {
                write!(f, "camera attribute `{attribute}`: {problem}")
            }
            ErrorKind::SizeMismatch { expected, found } => write!(
                f,
                "the map is {}x{} pixels, expected {}x{}",
                found.0, found.1, expected.0, expected.1
            ),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.path {
            Some(path) => write!(f, "{}: {}", path.display(), self.kind),
            None => write!(f, "{}", self.kind),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            ErrorKind::Io(e) => Some(e),
            _ => None,
        }
    }
}
