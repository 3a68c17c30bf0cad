//! The `.rig` scene format: a TOML file of `[render]`, `[camera]`, `[fog]`,
//! `[[light]]`, `[[blocker]]`, `[[shadow]]`, `[[texture]]`, `[[object]]`
//! and `[[material]]` tables, read into a validated [`Document`] (`docs/rig-format.md` lists every key with
//! its unit, range and default).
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
//! table has its own reader module (`rig/tables/`), so a new table or key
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
//! # Example
//! ```
//! let doc = lightrig::rig::parse_str(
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
//! let err = lightrig::rig::parse_str("[[light]]\nname = \"key\"\nwidht = 0.3\n", None)
//!     .unwrap_err();
//! assert_eq!(err.kind(), lightrig::rig::ErrorKind::UnknownKey);
//! assert_eq!((err.line(), err.column()), (Some(3), Some(1)));
//! assert_eq!(err.help(), Some("did you mean `width`?"));
//! # Ok::<(), lightrig::rig::Error>(())
//! ```

mod error;
mod load;
mod node;
mod reader;
mod tables;

pub use error::{Error, ErrorKind};
pub use tables::light::RESERVED_NAMES;

use crate::params::Document;
use load::{read_text, Loader};
use reader::TableReader;
use std::path::Path;
use std::sync::Arc;

/// Reads the `.rig` file at `path`, with everything it includes, and
/// returns the validated document. [`Document::path`] is `path`.
///
/// # Errors
/// Any problem with the file or one it includes: see [`ErrorKind`].
pub fn load(path: &Path) -> Result<Document, Error> {
    let text = read_text(path).map_err(|e| Error::io(path, e))?;
    read(Some(path), text)
}

/// Parses `.rig` text. `path` is where it is said to come from: errors name
/// it, and `include` and `mesh` paths resolve against its folder (against
/// the current directory when `path` is `None`).
///
/// # Errors
/// As [`load`].
pub fn parse_str(text: &str, path: Option<&Path>) -> Result<Document, Error> {
    read(path, Arc::from(text))
}

fn read(path: Option<&Path>, text: Arc<str>) -> Result<Document, Error> {
    let mut loader = Loader::new();
    loader.load_root(path, text)?;
    build(&loader, path)
}

/// Reads the merged tables into a document: referenced tables first
/// (materials before objects; blockers, shadows and textures before
/// lights).
fn build(l: &Loader, path: Option<&Path>) -> Result<Document, Error> {
    let s = &l.sources;
    let mut doc = Document {
        path: path.map(Path::to_path_buf),
        ..Document::default()
    };
    if let Some(t) = l.tables("render").first() {
        doc.render = tables::render::read(TableReader::new(s, t)?)?;
    }
    if let Some(t) = l.tables("camera").first() {
        doc.camera = tables::camera::read(TableReader::new(s, t)?)?;
    }
    if let Some(t) = l.tables("fog").first() {
        doc.fog = Some(tables::fog::read(TableReader::new(s, t)?)?);
    }
    for t in l.tables("material") {
        doc.materials
            .push(tables::material::read(TableReader::new(s, t)?)?);
    }
    for t in l.tables("object") {
        let object = tables::object::read(TableReader::new(s, t)?, &doc.materials)?;
        doc.objects.push(object);
    }
    for t in l.tables("blocker") {
        doc.blockers
            .push(tables::blocker::read(TableReader::new(s, t)?)?);
    }
    for t in l.tables("shadow") {
        doc.shadows
            .push(tables::shadow::read(TableReader::new(s, t)?)?);
    }
    for t in l.tables("texture") {
        doc.textures
            .push(tables::texture::read(TableReader::new(s, t)?)?);
    }
    for t in l.tables("light") {
        let light = tables::light::read(TableReader::new(s, t)?, &doc)?;
        doc.lights.push(light);
    }
    Ok(doc)
}
