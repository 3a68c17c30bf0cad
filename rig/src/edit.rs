//! Edits to a `.rig` document and the files it is made of, as `lightrig
//! live` makes them: an [`Edit`] names a table, a key and the value as the
//! file would write it; an [`EditSession`] applies it to the text of the
//! file the value comes from, reads the whole document again through the
//! normal reader, and keeps the result only when the reader accepts it.
//!
//! # Where a value is written
//! An edit of a key changes the file its effective value comes from: the
//! last layer of the include merge that sets that key for that table (so
//! a light defined in `base.rig` and overridden in `shot.rig` has its
//! `intensity` edited in `shot.rig` when `shot.rig` sets it, in
//! `base.rig` when only `base.rig` does). A key that no layer sets is
//! added at the end of the table in the root file when the root file has
//! that table, else in the last layer that defines the table; a `[render]`,
//! `[camera]` or `[fog]` table that no file has is added at the end of the
//! root file. Removing a key (`value: None`) removes it from the file its
//! value comes from, so that an included value, if any, shows through.
//!
//! Everything else in the files is kept byte for byte: comments, order,
//! blank lines, indentation, line endings and the way other values are
//! written. `toml_edit` finds the tables, keys and values and their byte
//! ranges, and the edit replaces, inserts or removes exactly those bytes
//! (a removed key takes its line, with its trailing comment, and nothing
//! else; an added key copies the indentation of the table's last key).
//!
//! # Validation
//! After the texts are edited, the document is read again from them (the
//! edited texts stand in for the files on disk) by the same reader as
//! [`crate::load`], so an edit that the file would reject is rejected with
//! exactly the error the file would give, naming the file, line and key of
//! the edited text. A rejected batch changes nothing. The session also
//! rejects, with an error naming the file, line and key where it can: a
//! value that is not one TOML value, an unknown table, name or key (with
//! the reader's "did you mean"), an edit of a table's `name`, and an edit
//! of a value that is animated (keys per frame): those are edited in the
//! file.
//!
//! # Files
//! Paths the session returns ([`EditSession::files`],
//! [`EditSession::save`], [`EditSession::value_of`]) are canonical
//! (absolute, symlinks resolved): what a file watcher reports. Errors name
//! files as the document does (the root as given, includes relative to
//! the file that includes them).
//!
//! # Example
//! ```
//! use lightrig_rig::edit::{Edit, EditSession};
//!
//! let dir = tempfile::tempdir()?;
//! let root = dir.path().join("shot.rig");
//! std::fs::write(&root, "[[light]]\nname = \"key\"\nintensity = 2  # bright\n")?;
//!
//! let mut session = EditSession::open(&root)?;
//! let edit = |value: &str| Edit {
//!     table: "light".into(),
//!     name: Some("key".into()),
//!     key: "intensity".into(),
//!     value: Some(value.into()),
//! };
//! let doc = session.apply(&[edit("0.5")])?;
//! assert_eq!(doc.lights[0].params.intensity, 0.5);
//!
//! // The file would reject -1, and so does the session, with its message.
//! let err = session.apply(&[edit("-1")]).unwrap_err();
//! assert_eq!(err.message(), "must be >= 0, got -1");
//! assert_eq!(err.line(), Some(3));
//!
//! session.save()?;
//! let text = std::fs::read_to_string(&root)?;
//! assert_eq!(text, "[[light]]\nname = \"key\"\nintensity = 0.5  # bright\n");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::error::{Error, ErrorKind};
use crate::load::{read_text, Loader, TABLES};
use crate::node::{FileId, Node, NodeKind};
use crate::reader::{closest, unknown_key_help, Arity, RawTable, TableSpec};
use crate::{Document, Sequence};
use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One change to a document: set `key` of a table to `value`, or remove it.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Edit {
    /// The kind of table: `"light"`, `"blocker"`, `"shadow"`, `"texture"`,
    /// `"object"`, `"material"`, `"camera"`, `"render"` or `"fog"`.
    pub table: String,
    /// The `name` of a named table (`[[light]]`, ...); `None` for
    /// `[render]`, `[camera]` and `[fog]`.
    pub name: Option<String>,
    /// The key, as the file writes it (`"width_edge"`).
    pub key: String,
    /// The value as TOML source text, as the file would write it: `"0.3"`,
    /// `"[1, 0.8, 0.6]"`, `"\"radial\""`, `"true"`. `None` removes the key.
    pub value: Option<String>,
}

/// A document being edited: the texts of its files (possibly unsaved),
/// the document they read as, and the history of applied edits.
pub struct EditSession {
    /// The root file as given.
    root: PathBuf,
    current: State,
    /// Each file's text as last read from or written to the disk, by
    /// canonical path.
    disk: HashMap<PathBuf, Arc<str>>,
    undo: Vec<State>,
    redo: Vec<State>,
}

impl std::fmt::Debug for EditSession {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EditSession")
            .field("root", &self.root)
            .field("files", &self.files())
            .field("dirty", &self.is_dirty())
            .field("undo", &self.undo.len())
            .field("redo", &self.redo.len())
            .finish_non_exhaustive()
    }
}

/// The texts of every file and what they read as.
struct State {
    /// Every file read, by canonical path, root first, each once.
    texts: Vec<(PathBuf, Arc<str>)>,
    sequence: Sequence,
    document: Document,
}

impl State {
    /// Reads the document at `root` with `overlay` (canonical path → text)
    /// in place of the disk's files.
    fn read(root: &Path, overlay: HashMap<PathBuf, Arc<str>>) -> Result<Self, Error> {
        let loader = merge(root, overlay)?;
        let texts = texts_of(&loader);
        let sequence = Sequence::from_loader(loader, Some(root))?;
        let document = sequence.document_default()?;
        Ok(Self {
            texts,
            sequence,
            document,
        })
    }

    fn overlay(&self) -> HashMap<PathBuf, Arc<str>> {
        self.texts.iter().cloned().collect()
    }

    fn text(&self, path: &Path) -> Option<&Arc<str>> {
        self.texts.iter().find(|(p, _)| p == path).map(|(_, t)| t)
    }
}

/// The merged tables of the document at `root`, with `overlay` in place
/// of the disk's files.
fn merge(root: &Path, overlay: HashMap<PathBuf, Arc<str>>) -> Result<Loader, Error> {
    let canonical = root.canonicalize().map_err(|e| Error::io(root, e))?;
    let text = match overlay.get(&canonical) {
        Some(text) => text.clone(),
        None => read_text(root).map_err(|e| Error::io(root, e))?,
    };
    let mut loader = Loader::with_overlay(overlay);
    loader.load_root(Some(root), text)?;
    Ok(loader)
}

/// Every file `loader` read, by canonical path, each once, in reading
/// order.
fn texts_of(loader: &Loader) -> Vec<(PathBuf, Arc<str>)> {
    let mut texts: Vec<(PathBuf, Arc<str>)> = Vec::new();
    for (file, canonical) in loader.canonical.iter().enumerate() {
        if let Some(c) = canonical {
            if !texts.iter().any(|(p, _)| p == c) {
                texts.push((c.clone(), loader.sources.text(file)));
            }
        }
    }
    texts
}

impl EditSession {
    /// Reads the root file and every file it includes, and the document
    /// they make (at its default frame, as [`crate::load`]).
    ///
    /// # Errors
    /// As [`crate::load`].
    pub fn open(root: &Path) -> Result<Self, Error> {
        let current = State::read(root, HashMap::new())?;
        let disk = current.overlay();
        Ok(Self {
            root: root.to_path_buf(),
            current,
            disk,
            undo: Vec::new(),
            redo: Vec::new(),
        })
    }

    /// The document of the current texts (saved or not), at its default
    /// frame (the first of `[render] frames`, or frame 1).
    #[must_use]
    pub fn document(&self) -> &Document {
        &self.current.document
    }

    /// The current texts read once, for the document of any frame
    /// ([`Sequence::document`]).
    #[must_use]
    pub fn sequence(&self) -> &Sequence {
        &self.current.sequence
    }

    /// Applies `edits`, in order, as one step of the history: all of them
    /// or, on any error, none (the session, its texts and the disk are
    /// unchanged). Returns the new document. A batch that changes no text
    /// (a value set to what it already is) adds no step.
    ///
    /// # Errors
    /// The reader's error for the edited texts (file, line and key of the
    /// edited text), or one for an edit that cannot be made: see the
    /// module doc, "Validation".
    pub fn apply(&mut self, edits: &[Edit]) -> Result<&Document, Error> {
        let mut texts: Vec<(PathBuf, Arc<str>)> = self.current.texts.clone();
        for edit in edits {
            let overlay: HashMap<PathBuf, Arc<str>> = texts.iter().cloned().collect();
            let loader = merge(&self.root, overlay)?;
            if let Some((path, text)) = edit_text(&loader, &self.root, edit)? {
                match texts.iter_mut().find(|(p, _)| *p == path) {
                    Some(entry) => entry.1 = Arc::from(text),
                    None => texts.push((path, Arc::from(text))),
                }
            }
        }
        if texts == self.current.texts {
            return Ok(&self.current.document);
        }
        let next = State::read(&self.root, texts.into_iter().collect())?;
        self.push(next);
        Ok(&self.current.document)
    }

    /// Makes `next` the current state, one step after the current one.
    fn push(&mut self, next: State) {
        let previous = std::mem::replace(&mut self.current, next);
        self.undo.push(previous);
        self.redo.clear();
    }

    /// Goes back one step (an applied batch, or a reload that changed the
    /// texts); `None` when there is none. The disk is not touched.
    pub fn undo(&mut self) -> Option<&Document> {
        let previous = self.undo.pop()?;
        let current = std::mem::replace(&mut self.current, previous);
        self.redo.push(current);
        Some(&self.current.document)
    }

    /// Goes forward one step that [`EditSession::undo`] went back; `None`
    /// when there is none (an apply after an undo clears them).
    pub fn redo(&mut self) -> Option<&Document> {
        let next = self.redo.pop()?;
        let current = std::mem::replace(&mut self.current, next);
        self.undo.push(current);
        Some(&self.current.document)
    }

    /// Whether some file's text differs from what is on the disk (as last
    /// read or saved).
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.current
            .texts
            .iter()
            .any(|(p, t)| self.disk.get(p) != Some(t))
    }

    /// Writes every file whose text differs from the disk's, each
    /// atomically (a temporary file in the same folder, then renamed over
    /// it, with the file's permissions), and returns the files written
    /// (canonical paths). The texts are a document the reader accepted,
    /// so what is written is always valid.
    ///
    /// # Errors
    /// A file that changed on the disk since the session read it (it is
    /// not overwritten: [`EditSession::reload`] first), or one that cannot
    /// be written (it keeps its old content, and no temporary file is
    /// left). Files written before the error stay written and count as
    /// saved.
    pub fn save(&mut self) -> Result<Vec<PathBuf>, Error> {
        let mut written = Vec::new();
        let changed: Vec<(PathBuf, Arc<str>)> = self
            .current
            .texts
            .iter()
            .filter(|(p, t)| self.disk.get(p) != Some(t))
            .cloned()
            .collect();
        for (path, text) in changed {
            if let Some(read) = self.disk.get(&path) {
                let now = read_text(&path).ok();
                if now.as_ref() != Some(read) {
                    return Err(Error::without_span(
                        ErrorKind::Io,
                        Some(path.clone()),
                        "",
                        "the file changed on the disk since it was read: reload it before saving",
                    ));
                }
            }
            write_atomic(&path, &text).map_err(|e| {
                Error::without_span(
                    ErrorKind::Io,
                    Some(path.clone()),
                    "",
                    format!("cannot write the file: {e}"),
                )
                .with_io(e)
            })?;
            self.disk.insert(path.clone(), text);
            written.push(path);
        }
        Ok(written)
    }

    /// Reads the files again from the disk (what a file watcher calls when
    /// one changes). A file that changed on the disk since the session read
    /// or saved it is taken from the disk; a file that did not keeps the
    /// session's text, unsaved edits included. When the texts change this
    /// is a step of the history (undo goes back to the texts before).
    /// [`EditSession::files`] may change (an `include` added or removed).
    ///
    /// # Errors
    /// The reader's error for the files as they are on the disk; the
    /// session then keeps its last good state.
    pub fn reload(&mut self) -> Result<&Document, Error> {
        let mut overlay = HashMap::new();
        for (path, text) in &self.current.texts {
            let unchanged = match (read_text(path), self.disk.get(path)) {
                (Ok(now), Some(read)) => now == *read,
                _ => false,
            };
            if unchanged {
                overlay.insert(path.clone(), text.clone());
            }
        }
        let next = State::read(&self.root, overlay.clone())?;
        for (path, text) in &next.texts {
            if !overlay.contains_key(path) {
                self.disk.insert(path.clone(), text.clone());
            }
        }
        if next.texts != self.current.texts {
            self.push(next);
        }
        Ok(&self.current.document)
    }

    /// Every file the document is read from, root first (canonical paths):
    /// what a watcher watches.
    #[must_use]
    pub fn files(&self) -> Vec<PathBuf> {
        self.current.texts.iter().map(|(p, _)| p.clone()).collect()
    }

    /// Where the effective value of `key` of a table is written (canonical
    /// path) and its TOML text as written there (`"0.5"`, `"[1, 1, 1]"`,
    /// `"[[1, 0.0], [24, 1.5]]"` for keys); `None` when no file sets it
    /// (its default applies) or there is no such table. `name` as for
    /// [`Edit::name`].
    #[must_use]
    pub fn value_of(
        &self,
        table: &str,
        name: Option<&str>,
        key: &str,
    ) -> Option<(PathBuf, String)> {
        let loader = &self.current.sequence.loader;
        let raw = find_raw(loader, table, name)?;
        let entry = raw.entries.iter().rev().find(|e| e.key.name == key)?;
        let path = loader.canonical.get(entry.file)?.clone()?;
        let text = loader.sources.text(entry.file);
        let value = text.get(entry.value.span.clone())?.to_owned();
        Some((path, value))
    }

    /// The current text of `path` (a canonical path of
    /// [`EditSession::files`]), saved or not.
    #[must_use]
    pub fn text(&self, path: &Path) -> Option<&str> {
        self.current.text(path).map(|t| &**t)
    }
}

/// The merged table of kind `table` named `name`.
fn find_raw<'l>(loader: &'l Loader, table: &str, name: Option<&str>) -> Option<&'l RawTable> {
    let tables = loader.tables(table);
    match name {
        Some(n) => tables.iter().find(|t| t.name.as_deref() == Some(n)),
        None => tables.first(),
    }
}

/// The key path of a key of a table in errors, as the reader writes it:
/// `[[light]] "key" → intensity`, `[render] → spp`.
fn key_path(spec: &TableSpec, name: Option<&str>, key: &str) -> String {
    let label = match spec.arity {
        Arity::Single => format!("[{}]", spec.name),
        Arity::Named => format!("[[{}]]", spec.name),
    };
    match name {
        Some(n) => format!("{label} {n:?} → {key}"),
        None => format!("{label} → {key}"),
    }
}

/// What an edit does to one file's text.
enum Change {
    /// Replace the value of the key.
    Set(String),
    /// Remove the key.
    Remove,
}

/// The file `edit` changes (canonical path) and its new text; `None` when
/// it changes nothing (removing a key no file sets).
fn edit_text(
    loader: &Loader,
    root: &Path,
    edit: &Edit,
) -> Result<Option<(PathBuf, String)>, Error> {
    let no_span = |kind, key: String, message: String| {
        Error::without_span(kind, Some(root.to_path_buf()), key, message)
    };
    let Some(spec) = TABLES.iter().find(|s| s.name == edit.table) else {
        let names = TABLES.iter().map(|s| s.name);
        return Err(no_span(
            ErrorKind::UnknownKey,
            edit.table.clone(),
            format!("unknown table `{}`", edit.table),
        )
        .with_help_opt(closest(&edit.table, names).map(|b| format!("did you mean `{b}`?"))));
    };
    let name = match (spec.arity, &edit.name) {
        (Arity::Named, Some(n)) => Some(n.as_str()),
        (Arity::Single, None) => None,
        (Arity::Named, None) => {
            return Err(no_span(
                ErrorKind::MissingKey,
                format!("[[{}]]", spec.name),
                format!("a [[{}]] is named: the edit needs its `name`", spec.name),
            ))
        }
        (Arity::Single, Some(n)) => {
            return Err(no_span(
                ErrorKind::InvalidValue,
                format!("[{}]", spec.name),
                format!("[{}] has no name, got {n:?}", spec.name),
            ))
        }
    };
    let path_of_key = key_path(spec, name, &edit.key);
    let raw = find_raw(loader, spec.name, name);
    if let (Some(n), None) = (name, raw) {
        let names: Vec<&str> = loader
            .tables(spec.name)
            .iter()
            .filter_map(|t| t.name.as_deref())
            .collect();
        let help = match closest(n, names.iter().copied()) {
            Some(best) => Some(format!("did you mean {best:?}?")),
            None if names.is_empty() => None,
            None => {
                let all: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
                Some(format!("the {}s are {}", spec.name, all.join(", ")))
            }
        };
        return Err(no_span(
            ErrorKind::UnknownReference,
            format!("[[{}]] {n:?}", spec.name),
            format!("no [[{}]] named {n:?}", spec.name),
        )
        .with_help_opt(help));
    }
    let Some(info) = spec.key(&edit.key) else {
        let message = format!("unknown key `{}` in {}", edit.key, label(spec));
        let help = unknown_key_help(spec, TABLES, &edit.key);
        let e = match raw {
            Some(t) => loader.sources.error(
                ErrorKind::UnknownKey,
                t.file,
                t.header.clone(),
                path_of_key,
                message,
            ),
            None => no_span(ErrorKind::UnknownKey, path_of_key, message),
        };
        return Err(e.with_help_opt(help));
    };
    let entry = raw.and_then(|t| t.entries.iter().rev().find(|e| e.key.name == edit.key));
    if let Some(e) = entry {
        if edit.key == "name" {
            return Err(loader
                .sources
                .error(
                    ErrorKind::InvalidValue,
                    e.file,
                    e.value.span.clone(),
                    path_of_key,
                    "a table's `name` is not edited here (overrides and references use it)",
                )
                .with_help("rename it in the file"));
        }
        if animated(&e.value, info.kind) {
            return Err(loader
                .sources
                .error(
                    ErrorKind::InvalidValue,
                    e.file,
                    e.key.span.clone(),
                    path_of_key,
                    format!("`{}` is animated (keys per frame)", edit.key),
                )
                .with_help("edit its keys in the file"));
        }
    }
    // The file to change: where the value is, else where the table is.
    let file = match (entry, raw) {
        (Some(e), _) => e.file,
        (None, _) if edit.value.is_none() => return Ok(None),
        (None, Some(t)) => insertion_file(loader, t),
        (None, None) => 0,
    };
    let Some(path) = loader.canonical.get(file).cloned().flatten() else {
        return Err(no_span(
            ErrorKind::Io,
            path_of_key,
            "the file of this value has no path".to_owned(),
        ));
    };
    let text = loader.sources.text(file);
    // Where errors about the value point: at it, else at the table.
    let at = |kind, span: Range<usize>, message: String| {
        loader
            .sources
            .error(kind, file, span, path_of_key.clone(), message)
    };
    let anchor = entry
        .map(|e| e.value.span.clone())
        .or_else(|| table_span(&text, spec, name))
        .unwrap_or(text.len()..text.len());
    let change = match &edit.value {
        None => Change::Remove,
        Some(source) => {
            let source = source.trim();
            // One TOML value and nothing else (no comment, no second line,
            // no surrounding space): written as it is.
            match source.parse::<toml_edit::Value>() {
                Ok(_) => Change::Set(source.to_owned()),
                Err(e) => {
                    let why = e.to_string();
                    let why = why
                        .lines()
                        .rev()
                        .find(|l| !l.trim().is_empty())
                        .unwrap_or("");
                    return Err(at(
                        ErrorKind::Syntax,
                        anchor,
                        format!("`{source}` is not a TOML value: {}", why.trim()),
                    ));
                }
            }
        }
    };
    let new = rewrite(&text, spec, name, &edit.key, &change)
        .map_err(|why| at(ErrorKind::InvalidValue, anchor.clone(), why))?;
    Ok(Some((path, new)))
}

/// `[render]`, `[[light]]`.
fn label(spec: &TableSpec) -> String {
    match spec.arity {
        Arity::Single => format!("[{}]", spec.name),
        Arity::Named => format!("[[{}]]", spec.name),
    }
}

/// The file a key that no layer sets is added to: the root file when it
/// has the table, else the last layer that defines it.
fn insertion_file(loader: &Loader, raw: &RawTable) -> FileId {
    let root_has = {
        let text = loader.sources.text(0);
        toml_edit::Document::parse(&*text)
            .ok()
            .is_some_and(|doc| find_table(&doc, raw.spec, raw.name.as_deref()).is_some())
    };
    if root_has {
        return 0;
    }
    // A named table's `name` is set by every layer that defines it, and
    // merging keeps the last layer's; a single table's last key is the
    // last layer's that sets one.
    raw.entries
        .iter()
        .rev()
        .find(|e| e.key.name == "name")
        .or_else(|| raw.entries.last())
        .map_or(raw.file, |e| e.file)
}

/// Whether `value`, for a key of `kind`, is written as keys (a curve)
/// rather than a constant (as the reader's getters decide).
fn animated(value: &Node, kind: crate::keys::KeyKind) -> bool {
    use crate::keys::KeyKind as K;
    let first_is_list = |items: &[Node]| {
        items
            .first()
            .is_some_and(|k| matches!(k.kind, NodeKind::Array(_) | NodeKind::Table(_)))
    };
    match (&value.kind, kind) {
        (NodeKind::Table(_), K::Number { .. } | K::Vec2 | K::Vec3 | K::Color | K::Transform) => {
            true
        }
        (NodeKind::Array(_), K::Number { .. }) => true,
        (NodeKind::Array(items), K::Vec2 | K::Vec3 | K::Color) => first_is_list(items),
        // Keys of a matrix: [[frame, [[row], ...]], ...].
        (NodeKind::Array(items), K::Transform) => items.first().is_some_and(|k| {
            matches!(&k.kind, NodeKind::Array(pair)
                if pair.len() == 2 && matches!(pair[1].kind, NodeKind::Array(_)))
        }),
        _ => false,
    }
}

/// A table of a file as `toml_edit` parsed it.
enum Found<'d> {
    /// `[name]` or `[[name]]` with its keys on the lines below (or dotted
    /// keys `name.key = ...` at the top level).
    Standard(&'d toml_edit::Table),
    /// `name = { ... }` or an element of `name = [{ ... }, ...]`.
    Inline(&'d toml_edit::InlineTable),
}

/// The table of kind `spec` named `name` in a parsed file.
fn find_table<'d>(
    doc: &'d toml_edit::Document<&str>,
    spec: &TableSpec,
    name: Option<&str>,
) -> Option<Found<'d>> {
    let item = doc.as_table().get(spec.name)?;
    let named = |get: Option<&toml_edit::Value>| get.and_then(|v| v.as_str()) == name;
    match spec.arity {
        Arity::Single => match item {
            toml_edit::Item::Table(t) => Some(Found::Standard(t)),
            toml_edit::Item::Value(toml_edit::Value::InlineTable(t)) => Some(Found::Inline(t)),
            _ => None,
        },
        Arity::Named => match item {
            toml_edit::Item::ArrayOfTables(a) => a
                .iter()
                .find(|t| named(t.get("name").and_then(|i| i.as_value())))
                .map(Found::Standard),
            toml_edit::Item::Value(toml_edit::Value::Array(a)) => a
                .iter()
                .filter_map(|v| v.as_inline_table())
                .find(|t| named(t.get("name")))
                .map(Found::Inline),
            _ => None,
        },
    }
}

/// Where the table of kind `spec` named `name` is in `text` (its header,
/// or the braces of an inline table), for errors about a key it lacks.
fn table_span(text: &str, spec: &TableSpec, name: Option<&str>) -> Option<Range<usize>> {
    let doc = toml_edit::Document::parse(text).ok()?;
    match find_table(&doc, spec, name)? {
        Found::Standard(t) => t.span(),
        Found::Inline(t) => t.span(),
    }
}

/// `text` with `key` of the table of kind `spec` named `name` changed:
/// its value replaced, the key added at the end of the table (the table
/// added at the end of the file, for a single table the file lacks), or
/// the key removed with its line. Every other byte is kept. `Err` says
/// why the change cannot be made.
fn rewrite(
    text: &str,
    spec: &TableSpec,
    name: Option<&str>,
    key: &str,
    change: &Change,
) -> Result<String, String> {
    let doc = toml_edit::Document::parse(text).map_err(|e| e.to_string())?;
    let newline = if text.contains("\r\n") { "\r\n" } else { "\n" };
    let splice = |range: Range<usize>, with: &str| {
        let mut out = String::with_capacity(text.len() + with.len());
        out.push_str(&text[..range.start]);
        out.push_str(with);
        out.push_str(&text[range.end..]);
        out
    };
    let Some(found) = find_table(&doc, spec, name) else {
        return match (change, spec.arity) {
            (Change::Set(value), Arity::Single) => {
                let mut out = text.to_owned();
                if !out.is_empty() && !out.ends_with('\n') {
                    out.push_str(newline);
                }
                if !out.trim().is_empty() {
                    out.push_str(newline);
                }
                out.push_str(&format!("[{}]{newline}{key} = {value}{newline}", spec.name));
                Ok(out)
            }
            _ => Err(format!("the file has no {}", label(spec))),
        };
    };
    match found {
        Found::Standard(table) => {
            let entry = table.get(key).zip(table.key(key));
            match (change, entry) {
                (_, Some((item, _))) if !item.is_value() => Err(format!(
                    "`{key}` is written as a table of its own; edit it in the file"
                )),
                (Change::Set(value), Some((item, _))) => {
                    let span = item.span().ok_or("no span")?;
                    Ok(splice(span, value))
                }
                (Change::Remove, Some((item, k))) => {
                    let (k, v) = (k.span().ok_or("no span")?, item.span().ok_or("no span")?);
                    Ok(splice(line_of(text, k.start, v.end), ""))
                }
                (Change::Remove, None) => Ok(text.to_owned()),
                (Change::Set(value), None) => {
                    if table.is_dotted() {
                        return Err(format!(
                            "{} is written with dotted keys (`{}.key = ...`); add `{key}` in the file",
                            label(spec),
                            spec.name
                        ));
                    }
                    // After the table's last key (and its line), else
                    // after its header line.
                    let last = table
                        .iter()
                        .filter(|(_, item)| item.is_value())
                        .filter_map(|(k, item)| Some((table.key(k)?.span()?, item.span()?)))
                        .max_by_key(|(_, v)| v.end);
                    let (indent, after) = match last {
                        Some((k, v)) => (indent_of(text, k.start), v.end),
                        None => ("", table.span().ok_or("no span")?.end),
                    };
                    let at = end_of_line(text, after);
                    let lead = if at == text.len() && !text.ends_with('\n') {
                        newline
                    } else {
                        ""
                    };
                    Ok(splice(
                        at..at,
                        &format!("{lead}{indent}{key} = {value}{newline}"),
                    ))
                }
            }
        }
        Found::Inline(table) => {
            let entry = table.get(key).zip(table.key(key));
            match (change, entry) {
                (Change::Set(value), Some((v, _))) => Ok(splice(v.span().ok_or("no span")?, value)),
                (Change::Remove, Some((v, k))) => {
                    let (k, v) = (k.span().ok_or("no span")?, v.span().ok_or("no span")?);
                    Ok(splice(inline_entry(text, k.start, v.end), ""))
                }
                (Change::Remove, None) => Ok(text.to_owned()),
                (Change::Set(value), None) => {
                    let last = table
                        .iter()
                        .filter_map(|(_, v)| v.span())
                        .map(|s| s.end)
                        .max();
                    match last {
                        Some(end) => Ok(splice(end..end, &format!(", {key} = {value}"))),
                        None => {
                            let open = table.span().ok_or("no span")?.start + 1;
                            let pad = if text[open..].starts_with('}') {
                                " "
                            } else {
                                ""
                            };
                            Ok(splice(open..open, &format!(" {key} = {value}{pad}")))
                        }
                    }
                }
            }
        }
    }
}

/// The byte just past the end of the line holding byte `at` (past its
/// newline; the end of the text on the last line).
fn end_of_line(text: &str, at: usize) -> usize {
    text[at..].find('\n').map_or(text.len(), |i| at + i + 1)
}

/// The whitespace before byte `at` on its line ("" when something else
/// precedes it).
fn indent_of(text: &str, at: usize) -> &str {
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let before = &text[start..at];
    if before.chars().all(|c| c == ' ' || c == '\t') {
        before
    } else {
        ""
    }
}

/// The bytes of a `key = value` entry of a standard table, from `start`
/// (its key) to `end` (its value): its whole line, trailing comment and
/// newline included, when only whitespace precedes the key and only
/// whitespace or a comment follows the value; else just the entry.
fn line_of(text: &str, start: usize, end: usize) -> Range<usize> {
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let before_blank = text[line_start..start]
        .chars()
        .all(|c| c == ' ' || c == '\t');
    let line_end = end_of_line(text, end);
    let rest = text[end..line_end].trim();
    let after_blank = rest.is_empty() || rest.starts_with('#');
    if before_blank && after_blank {
        line_start..line_end
    } else {
        start..end
    }
}

/// The bytes of a `key = value` entry of an inline table, with the comma
/// that separates it from the next entry (or, for the last, the previous
/// one).
fn inline_entry(text: &str, start: usize, end: usize) -> Range<usize> {
    let after = &text[end..];
    let spaces = after.len() - after.trim_start().len();
    if after[spaces..].starts_with(',') {
        let rest = &after[spaces + 1..];
        let more = rest.len() - rest.trim_start_matches([' ', '\t']).len();
        return start..end + spaces + 1 + more;
    }
    let before = text[..start].trim_end_matches([' ', '\t']);
    if before.ends_with(',') {
        return before.len() - 1..end;
    }
    start..end
}

/// Writes `text` to `path` through a temporary file in the same folder,
/// renamed over `path` (with `path`'s permissions when it exists). On any
/// failure `path` keeps its old content and the temporary file is
/// removed.
fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    use std::io::Write as _;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map_or_else(|| "rig".into(), |n| n.to_string_lossy().into_owned());
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".tmp")
        .tempfile_in(dir)?;
    tmp.write_all(text.as_bytes())?;
    if let Ok(meta) = std::fs::metadata(path) {
        tmp.as_file().set_permissions(meta.permissions())?;
    }
    tmp.as_file().sync_all()?;
    // On failure the error holds the temporary file, which is removed when
    // it is dropped here.
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light() -> &'static TableSpec {
        TABLES.iter().find(|s| s.name == "light").unwrap()
    }

    fn render() -> &'static TableSpec {
        TABLES.iter().find(|s| s.name == "render").unwrap()
    }

    fn set(v: &str) -> Change {
        Change::Set(v.to_owned())
    }

    #[test]
    fn replaces_exactly_the_value() {
        let text = "[[light]]\nname = \"a\"\n  intensity = 2   # bright\ncolor = [1, 1, 1]\n";
        let out = rewrite(text, light(), Some("a"), "intensity", &set("0.5")).unwrap();
        assert_eq!(out, text.replace("2   #", "0.5   #"));
    }

    #[test]
    fn adds_after_the_last_key_with_its_indent_and_line_ending() {
        let text = "[[light]]\r\n  name = \"a\"  # x\r\n\r\n# next\r\n[[light]]\r\nname = \"b\"";
        let out = rewrite(text, light(), Some("a"), "falloff", &set("2")).unwrap();
        assert_eq!(
            out,
            "[[light]]\r\n  name = \"a\"  # x\r\n  falloff = 2\r\n\r\n# next\r\n[[light]]\r\nname = \"b\""
        );
        let out = rewrite(text, light(), Some("b"), "falloff", &set("2")).unwrap();
        assert_eq!(out, format!("{text}\r\nfalloff = 2\r\n"));
    }

    #[test]
    fn adds_a_missing_single_table_at_the_end() {
        let out = rewrite("include = \"a.rig\"", render(), None, "spp", &set("16")).unwrap();
        assert_eq!(out, "include = \"a.rig\"\n\n[render]\nspp = 16\n");
        let out = rewrite("[render]\n", render(), None, "spp", &set("16")).unwrap();
        assert_eq!(out, "[render]\nspp = 16\n");
    }

    #[test]
    fn removes_the_line_and_keeps_the_comments_around_it() {
        let text =
            "[[light]]\nname = \"a\"\n# the power\nintensity = 2 # bright\ncolor = [1, 1, 1]\n";
        let out = rewrite(text, light(), Some("a"), "intensity", &Change::Remove).unwrap();
        assert_eq!(
            out,
            "[[light]]\nname = \"a\"\n# the power\ncolor = [1, 1, 1]\n"
        );
    }

    #[test]
    fn edits_inline_tables() {
        let text = "light = [{ name = \"a\", intensity = 2 }, { name = \"b\" }]\nfog = {}\n";
        let out = rewrite(text, light(), Some("a"), "intensity", &set("3")).unwrap();
        assert_eq!(out, text.replace("= 2", "= 3"));
        let out = rewrite(text, light(), Some("b"), "falloff", &set("1")).unwrap();
        assert_eq!(out, text.replace("\"b\" }", "\"b\", falloff = 1 }"));
        let out = rewrite(text, light(), Some("a"), "intensity", &Change::Remove).unwrap();
        assert_eq!(out, text.replace(", intensity = 2", ""));
        let out = rewrite(text, light(), Some("a"), "name", &Change::Remove).unwrap();
        assert_eq!(out, text.replace("name = \"a\", ", ""));
        let fog = TABLES.iter().find(|s| s.name == "fog").unwrap();
        let out = rewrite(text, fog, None, "density", &set("0.2")).unwrap();
        assert_eq!(out, text.replace("{}", "{ density = 0.2 }"));
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        // The target is a folder (with a file in it): the rename fails.
        let target = dir.path().join("shot.rig");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("keep"), "x").unwrap();
        assert!(write_atomic(&target, "new").is_err());
        assert!(target.join("keep").exists());
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("shot.rig")]);
    }

    #[cfg(unix)]
    #[test]
    fn a_write_keeps_the_permissions() {
        use std::os::unix::fs::PermissionsExt as _;
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("shot.rig");
        std::fs::write(&target, "old").unwrap();
        std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_atomic(&target, "new").unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        let mode = std::fs::metadata(&target).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o640);
    }
}
