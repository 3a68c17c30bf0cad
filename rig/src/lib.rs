//! The `.rig` scene document of lightrig: a TOML file of `[render]`,
//! `[camera]`, `[fog]`, `[[light]]`, `[[blocker]]`, `[[shadow]]`,
//! `[[texture]]`, `[[object]]` and `[[material]]` tables, read into a
//! validated [`Document`] whose lights are the `lightrig` crate's
//! [`lightrig::LightDesc`]s (Barzel 1997, section 2: every control of the
//! paper's light is a key). `docs/rig-format.md` lists every key with its
//! unit, range and default.
//!
//! The reader is strict on purpose, because a lighting artist's typo should
//! not silently become a default: every key it does not know is an error
//! (with "did you mean" when a known key is close), every number is checked
//! for type, finiteness and range, every reference (a light's `blockers`,
//! `shadows` and `textures`, an object's `material`) must name a table that
//! exists, and keys that
//! cannot be used together are reported as conflicts. Every [`Error`]
//! points at the file, line, column and key of the problem — in an included
//! file when the problem is there — so the CLI can show it against the
//! source.
//!
//! Values are taken from `toml`'s span-preserving tree one key at a time by
//! a small table reader that records which keys it used; each kind of
//! table has its own reader module (`src/tables/`), so a new table or key
//! is a few lines.
//!
//! # Conventions
//! Angles are degrees in files and radians in the [`Document`] (converted
//! here, once). Distances are world units. Colors are linear RGB.
//! Relative paths (`include`, `mesh`, a shadow's `file` and `save`, a
//! texture's `file`) are resolved against the folder of the file that names
//! them; whether an image or map exists is checked by the renderer, which
//! loads it.
//!
//! # Includes and merging
//! `include = ["base.rig", ...]` (or one string) at the top level merges
//! those files first, in order, each with its own includes first; then the
//! including file. `[render]`, `[camera]` and `[fog]` merge key by key; a
//! named table (`[[light]]`, `[[shadow]]`, ...) with the name of an earlier
//! one of its kind overrides only the keys it sets (and drops the earlier
//! keys those supersede: `angle` drops `width`/`height`, `transform` drops
//! `from`/`to`/`up`, a new `primitive` or `mesh` drops the old geometry, a
//! shadow's `method` or a texture's `kind` drops the other's keys, ...);
//! other tables append. A name used twice for one kind of table in
//! one file is an error, and so is an include cycle.
//!
//! # Animation
//! Any number or vector outside `[render]` may be written as keys instead
//! of a constant: `intensity = [[1, 0.0], [24, 1.5]]`, `from = [[1, [0, 5,
//! 0]], [48, [2, 5, 0]]]`, or `{ keys = [...], interpolation = "smooth" }`
//! (see [`crate::anim::Interpolation`]). The table readers do not know: the
//! reader's number and vector getters evaluate keys at the frame being read
//! ([`load_frame`], [`parse_str_frame`], [`Sequence::document`]; [`load`]
//! and [`parse_str`] read the first frame of `[render] frames`, or frame
//! 1), and every check then applies to that frame's value, its errors
//! saying "at frame N" and pointing at the key. A `transform` matrix may
//! be keyed too: each key is decomposed into translation, rotation and
//! scale (no shear), interpolated as vectors and by slerp. Integers,
//! words, strings and `[render]` cannot be keyed. A texture's or shadow
//! map's file name may carry a frame number (`rain.####.png`,
//! [`crate::anim::frame_path`]). Each frame is read independently.
//!
//! # The table of keys, and edits
//! [`keys`] describes every key of every table (group, type, range,
//! default, unit, doc): the reader takes each key's range and default
//! from it, and `lightrig live` builds its panels from it. [`edit`]
//! applies edits written as the file's own keys and values to the files a
//! document is made of (the file each value comes from), keeping their
//! comments and layout, validated by this reader, with undo, redo, atomic
//! saves and reloads.
//!
//! # Light ids
//! A light's `id` is what materials react to (section 2.7): a
//! `[[material]]`'s `light_gain`, `light_tint` and `only_light_ids` become
//! its [`LightResponse`], the factor on each light's share by id.
//!
//! # Example
//! ```
//! let doc = lightrig_rig::parse_str(
//!     r#"
//!     [[light]]
//!     name = "key"
//!     from = [2, 4, 2]
//!     to = [0, 0, 0]
//!     angle = 30          # degrees: width = height = tan(30°)
//!     width_edge = 0.2
//!     "#,
//!     None,
//! )?;
//! let shape = doc.lights[0].params.shape.unwrap();
//! assert!((shape.width - 30f32.to_radians().tan()).abs() < 1e-6);
//!
//! // A material that takes half of the lights with `id = 2`, and none of
//! // the lights whose id is not 1 or 2.
//! let doc = lightrig_rig::parse_str(
//!     r#"
//!     [[material]]
//!     name = "shirt"
//!     light_gain = { 2 = 0.5 }
//!     only_light_ids = [1, 2]
//!     "#,
//!     None,
//! )?;
//! let response = &doc.materials[0].light_response;
//! assert_eq!(response.factor(2), glam::Vec3::splat(0.5));
//! assert_eq!(response.factor(1), glam::Vec3::ONE);
//! assert_eq!(response.factor(0), glam::Vec3::ZERO);
//!
//! let err = lightrig_rig::parse_str("[[light]]\nname = \"key\"\nwidht = 0.3\n", None)
//!     .unwrap_err();
//! assert_eq!(err.kind(), lightrig_rig::ErrorKind::UnknownKey);
//! assert_eq!((err.line(), err.column()), (Some(3), Some(1)));
//! assert_eq!(err.help(), Some("did you mean `width`?"));
//! # Ok::<(), lightrig_rig::Error>(())
//! ```

pub mod anim;
pub mod document;
pub mod edit;
mod error;
pub mod keys;
mod load;
mod node;
mod reader;
pub mod select;
mod tables;

pub use anim::FrameRange;
pub use document::*;
pub use error::{Error, ErrorKind};
pub use load::{key_info, table_keys, table_kinds};
pub use tables::light::RESERVED_NAMES;

use load::{read_text, Loader};
use reader::{TableReader, Time};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The frame read when none is given and `[render]` has no `frames`.
pub const DEFAULT_FRAME: f32 = 1.0;

/// Reads the `.rig` file at `path`, with everything it includes, and
/// returns the validated document at its default frame: the first frame
/// of `[render] frames`, or frame 1 ([`DEFAULT_FRAME`]) without it.
/// [`Document::path`] is `path`.
///
/// # Errors
/// Any problem with the file or one it includes: see [`ErrorKind`].
pub fn load(path: &Path) -> Result<Document, Error> {
    Sequence::load(path)?.document_default()
}

/// Reads the `.rig` file at `path` as [`load`] does, with every keyed
/// value evaluated at `frame` (any finite frame; it need not be in
/// `[render] frames`). Each frame is read independently of every other.
///
/// # Errors
/// As [`load`]; also a keyed value out of its range at `frame` (the error
/// names the key and the frame), and a `frame` that is not finite.
pub fn load_frame(path: &Path, frame: f32) -> Result<Document, Error> {
    Sequence::load(path)?.document(frame)
}

/// Parses `.rig` text at its default frame (as [`load`]). `path` is where
/// it is said to come from: errors name it, and `include` and `mesh` paths
/// resolve against its folder (against the current directory when `path`
/// is `None`).
///
/// # Errors
/// As [`load`].
pub fn parse_str(text: &str, path: Option<&Path>) -> Result<Document, Error> {
    Sequence::parse_str(text, path)?.document_default()
}

/// Parses `.rig` text (as [`parse_str`]) at `frame` (as [`load_frame`]).
///
/// # Errors
/// As [`load_frame`].
pub fn parse_str_frame(text: &str, path: Option<&Path>, frame: f32) -> Result<Document, Error> {
    Sequence::parse_str(text, path)?.document(frame)
}

/// A `.rig` file read and merged once, from which the document of any
/// frame is built: what a renderer of a frame range uses instead of
/// calling [`load_frame`] per frame (same result, one parse). The
/// `[render]` table, which cannot be animated, is validated when the file
/// is read; the other tables each time a frame is built.
pub struct Sequence {
    loader: Loader,
    path: Option<PathBuf>,
    render: RenderSettings,
}

impl fmt::Debug for Sequence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Sequence")
            .field("path", &self.path)
            .field("frames", &self.render.frames)
            .finish_non_exhaustive()
    }
}

impl Sequence {
    /// Reads the file at `path` with everything it includes.
    ///
    /// # Errors
    /// As [`load`], except errors in tables other than `[render]`, which
    /// [`Sequence::document`] reports.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = read_text(path).map_err(|e| Error::io(path, e))?;
        Self::read(Some(path), text)
    }

    /// Reads `.rig` text; `path` as for [`parse_str`].
    ///
    /// # Errors
    /// As [`Sequence::load`].
    pub fn parse_str(text: &str, path: Option<&Path>) -> Result<Self, Error> {
        Self::read(path, Arc::from(text))
    }

    fn read(path: Option<&Path>, text: Arc<str>) -> Result<Self, Error> {
        let mut loader = Loader::new();
        loader.load_root(path, text)?;
        Self::from_loader(loader, path)
    }

    /// The sequence of what `loader` has read (the root from `path`):
    /// reads and checks `[render]`.
    fn from_loader(loader: Loader, path: Option<&Path>) -> Result<Self, Error> {
        let render = match loader.tables("render").first() {
            Some(t) => tables::render::read(TableReader::new(
                &loader.sources,
                t,
                Time::Constant(tables::render::CONSTANT),
            )?)?,
            None => RenderSettings::default(),
        };
        Ok(Self {
            loader,
            path: path.map(Path::to_path_buf),
            render,
        })
    }

    /// `[render] frames`, when the file sets it.
    #[must_use]
    pub fn frames(&self) -> Option<FrameRange> {
        self.render.frames
    }

    /// The frame [`load`] reads: the first of [`Sequence::frames`], else
    /// [`DEFAULT_FRAME`].
    #[must_use]
    pub fn default_frame(&self) -> f32 {
        // Frames of a range are within ±2^24: exact as f32.
        self.frames().map_or(DEFAULT_FRAME, |r| r.start() as f32)
    }

    /// The validated document at `frame` (any finite frame).
    ///
    /// # Errors
    /// As [`load_frame`].
    pub fn document(&self, frame: f32) -> Result<Document, Error> {
        if !frame.is_finite() {
            return Err(Error::without_span(
                ErrorKind::OutOfRange,
                self.path.clone(),
                "frame",
                format!("the frame must be a finite number, got {frame}"),
            ));
        }
        build(&self.loader, self.path.as_deref(), &self.render, frame)
    }

    fn document_default(&self) -> Result<Document, Error> {
        self.document(self.default_frame())
    }
}

/// Reads the merged tables at `frame` into a document: referenced tables
/// first (materials before objects; blockers, shadows and textures before
/// lights).
fn build(
    l: &Loader,
    path: Option<&Path>,
    render: &RenderSettings,
    frame: f32,
) -> Result<Document, Error> {
    let s = &l.sources;
    let at = Time::At(frame);
    let mut doc = Document {
        path: path.map(Path::to_path_buf),
        render: render.clone(),
        ..Document::default()
    };
    if let Some(t) = l.tables("camera").first() {
        doc.camera = tables::camera::read(TableReader::new(s, t, at)?)?;
    }
    if let Some(t) = l.tables("fog").first() {
        doc.fog = Some(tables::fog::read(TableReader::new(s, t, at)?)?);
    }
    for t in l.tables("material") {
        doc.materials
            .push(tables::material::read(TableReader::new(s, t, at)?)?);
    }
    for t in l.tables("object") {
        let object = tables::object::read(TableReader::new(s, t, at)?, &doc.materials)?;
        doc.objects.push(object);
    }
    for t in l.tables("blocker") {
        doc.blockers
            .push(tables::blocker::read(TableReader::new(s, t, at)?)?);
    }
    for t in l.tables("shadow") {
        doc.shadows
            .push(tables::shadow::read(TableReader::new(s, t, at)?)?);
    }
    for t in l.tables("texture") {
        doc.textures
            .push(tables::texture::read(TableReader::new(s, t, at)?)?);
    }
    for t in l.tables("light") {
        let light = tables::light::read(TableReader::new(s, t, at)?, &doc)?;
        doc.lights.push(light);
    }
    Ok(doc)
}
