//! The one error type of the crate.

use crate::mesh::MeshError;
use std::path::PathBuf;

/// Largest image side the renderer accepts, in pixels (`render.width`,
/// `render.height`, and their command-line overrides).
pub const MAX_SIDE: u32 = 16_384;

/// Largest number of pixels the renderer accepts (2^26, e.g. 8192 x 8192):
/// every pixel costs about 40 bytes of AOVs plus 12 bytes per light, so this
/// bounds memory at a few GB.
pub const MAX_PIXELS: u64 = 1 << 26;

/// Largest number of samples per pixel (`render.spp`).
pub const MAX_SPP: u32 = 4096;

/// Why a scene could not be built, rendered or written.
///
/// Every message names the `.rig` file (or `<document>` for a document built
/// in code) and the table and key at fault, so it can be shown as is.
/// [`RenderError::kind`] sorts the variants into the broad classes of
/// [`ErrorKind`], as `rig::Error::kind` does for the document's errors.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// An object's `mesh` file is missing, unreadable or corrupt.
    #[error("{file}: object `{object}`: mesh = \"{}\": {source}", mesh.display())]
    Mesh {
        /// The `.rig` file.
        file: String,
        /// The object's name.
        object: String,
        /// The mesh file.
        mesh: PathBuf,
        /// What went wrong while reading it.
        #[source]
        source: MeshError,
    },
    /// An object has no triangles (an empty mesh file, or a primitive so
    /// degenerate that nothing is left).
    #[error("{file}: object `{object}`: {what} has no triangles")]
    NoTriangles {
        /// The `.rig` file.
        file: String,
        /// The object's name.
        object: String,
        /// `mesh = "..."` or `primitive = "..."`.
        what: String,
    },
    /// An object names a material that no `[[material]]` table defines.
    #[error(
        "{file}: object `{object}`: material = \"{material}\": no [[material]] table has that name"
    )]
    UnknownMaterial {
        /// The `.rig` file.
        file: String,
        /// The object's name.
        object: String,
        /// The missing material.
        material: String,
    },
    /// An object's transform is not finite or not invertible.
    #[error("{file}: object `{object}`: translate/rotate/scale: {what}")]
    Transform {
        /// The `.rig` file.
        file: String,
        /// The object's name.
        object: String,
        /// What is wrong.
        what: String,
    },
    /// A light could not be compiled.
    #[error("{file}: [[light]] {source}")]
    Light {
        /// The `.rig` file.
        file: String,
        /// The light model's error (it names the light).
        #[source]
        source: lightrig::LightError,
    },
    /// A `[[shadow]]` cannot be built: its camera is degenerate, a map
    /// file is missing, corrupt or of the wrong size, or a map cannot be
    /// written.
    #[error("{file}: [[shadow]] \"{shadow}\": {what}")]
    Shadow {
        /// The `.rig` file.
        file: String,
        /// The shadow's name.
        shadow: String,
        /// What is wrong (names the map file when there is one).
        what: String,
    },
    /// The `[fog]` table has a value the fog cannot use.
    #[error("{file}: [fog]: {what}")]
    Fog {
        /// The `.rig` file.
        file: String,
        /// What is wrong.
        what: String,
    },
    /// Two lights share a name, or a light's name is empty, contains `.`,
    /// or is a reserved EXR layer ([`rig::RESERVED_NAMES`]).
    #[error("{file}: [[light]] name = \"{name}\": {what}")]
    LightName {
        /// The `.rig` file.
        file: String,
        /// The light's name.
        name: String,
        /// What is wrong.
        what: String,
    },
    /// The image size is zero, or above [`MAX_SIDE`] per side or
    /// [`MAX_PIXELS`] in all.
    #[error("{file}: render.width/height = {width}x{height}: {what}")]
    Resolution {
        /// The `.rig` file.
        file: String,
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// What is wrong.
        what: String,
    },
    /// Samples per pixel outside 1..=[`MAX_SPP`].
    #[error("{file}: render.spp = {spp}: must be in 1..={MAX_SPP}")]
    Samples {
        /// The `.rig` file.
        file: String,
        /// Requested samples.
        spp: u32,
    },
    /// A pixel filter whose radius is not in (0, 16] pixels.
    #[error("{file}: render.filter: radius {radius} must be in (0, 16] pixels")]
    Filter {
        /// The `.rig` file.
        file: String,
        /// The radius given.
        radius: f32,
    },
    /// The crop window is empty or leaves the image.
    #[error("crop {x0},{y0},{x1},{y1}: {what} (image is {width}x{height}; the window is half-open pixels X0,Y0,X1,Y1)")]
    Crop {
        /// Left column (inclusive).
        x0: u32,
        /// Top row (inclusive).
        y0: u32,
        /// Right column (exclusive).
        x1: u32,
        /// Bottom row (exclusive).
        y1: u32,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
        /// What is wrong.
        what: String,
    },
    /// The camera is degenerate (`from == to`, `up` parallel to the view,
    /// a non-finite value, a field of view outside (0, 180) degrees).
    #[error("{file}: [camera] {what}")]
    Camera {
        /// The `.rig` file.
        file: String,
        /// What is wrong.
        what: String,
    },
    /// The thread pool could not be created.
    #[error("cannot start {threads} render threads: {message}")]
    Threads {
        /// Requested thread count.
        threads: usize,
        /// The reason.
        message: String,
    },
    /// An output file could not be written; any earlier file at that path is
    /// left as it was.
    #[error("cannot write {}: {message}", path.display())]
    Output {
        /// The output file.
        path: PathBuf,
        /// The reason.
        message: String,
    },
}

/// What a [`RenderError`] is about, in broad classes: the part of the
/// document (or of the call) at fault. The error's message says exactly
/// what.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// An object's mesh file is missing, unreadable or corrupt
    /// ([`RenderError::Mesh`]).
    Mesh,
    /// An object cannot be built: no triangles, an unknown material, a
    /// transform that is not finite or not invertible.
    Object,
    /// A light cannot be compiled, or its name cannot name an EXR layer.
    Light,
    /// A `[[shadow]]` cannot be built: a degenerate camera, or a map file
    /// missing, corrupt, of the wrong size or not writable.
    Shadow,
    /// The `[fog]` table has a value the fog cannot use.
    Fog,
    /// The `[camera]` is degenerate.
    Camera,
    /// A `[render]` setting is out of range: the image size, the samples
    /// per pixel, the filter radius.
    Settings,
    /// A [`RenderOptions`](crate::RenderOptions) value is unusable: a crop
    /// window outside the image, a thread count above the limit or a pool
    /// that cannot start.
    Options,
    /// An output file could not be written.
    Output,
}

impl RenderError {
    /// The broad class of the error.
    #[must_use]
    pub fn kind(&self) -> ErrorKind {
        match self {
            RenderError::Mesh { .. } => ErrorKind::Mesh,
            RenderError::NoTriangles { .. }
            | RenderError::UnknownMaterial { .. }
            | RenderError::Transform { .. } => ErrorKind::Object,
            RenderError::Light { .. } | RenderError::LightName { .. } => ErrorKind::Light,
            RenderError::Shadow { .. } => ErrorKind::Shadow,
            RenderError::Fog { .. } => ErrorKind::Fog,
            RenderError::Camera { .. } => ErrorKind::Camera,
            RenderError::Resolution { .. }
            | RenderError::Samples { .. }
            | RenderError::Filter { .. } => ErrorKind::Settings,
            RenderError::Crop { .. } | RenderError::Threads { .. } => ErrorKind::Options,
            RenderError::Output { .. } => ErrorKind::Output,
        }
    }
}

/// How a document is named in messages: its path, or `<document>`.
pub(crate) fn file_label(doc: &rig::Document) -> String {
    doc.path
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|| "<document>".to_string())
}
