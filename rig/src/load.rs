//! Reading files, resolving `include`, and merging tables by name; the
//! registry of every kind of table ([`TABLES`]), which says what a
//! top-level key of a file may be.
//!
//! Merge rules (documented in `docs/rig-format.md`): the files a document
//! includes are merged first, in order (each with its own includes first),
//! then the document itself. A single table (`[render]`, `[camera]`)
//! merges key by key; a named table (`[[light]]`, ...) merges with the
//! earlier table of the same `name`, key by key, and otherwise appends. A
//! key set by a later layer also removes the earlier keys it supersedes
//! (see [`TableSpec::supersedes`]), so that `angle` overrides an included
//! `width`, `transform` an included `from`, and so on.

use super::error::{Error, ErrorKind};
use super::node::{parse_document, FileId, Key, Node, NodeKind, Sources};
use super::reader::{closest, elsewhere_except, Arity, Entry, RawTable, TableSpec};
use super::tables;
use std::collections::HashMap;
use std::io::Read as _;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// How deep includes may nest before it is taken for a runaway.
const MAX_INCLUDE_DEPTH: usize = 32;
/// The largest file the reader accepts, in bytes.
const MAX_FILE_BYTES: u64 = 64 << 20;

/// Every kind of table, in the order the document is assembled. Adding a
/// table: a module in `tables/` with a `SPEC` and a reader, a line here,
/// and a line in `build` (`lib.rs`).
pub(crate) static TABLES: &[TableSpec] = &[
    tables::render::SPEC,
    tables::camera::SPEC,
    tables::fog::SPEC,
    tables::material::SPEC,
    tables::object::SPEC,
    tables::blocker::SPEC,
    tables::shadow::SPEC,
    tables::texture::SPEC,
    tables::light::SPEC,
];

/// The keys of the table kind `table` (`"light"`, `"blocker"`,
/// `"shadow"`, `"texture"`, `"camera"`, `"render"`, `"fog"`,
/// `"material"`, `"object"`), in the reader's order; `None` for any other
/// name.
#[must_use]
pub fn table_keys(table: &str) -> Option<&'static [crate::keys::KeyInfo]> {
    TABLES.iter().find(|s| s.name == table).map(|s| s.keys)
}

/// The row of `key` in [`table_keys`]`(table)`.
#[must_use]
pub fn key_info(table: &str, key: &str) -> Option<&'static crate::keys::KeyInfo> {
    table_keys(table)?.iter().find(|k| k.name == key)
}

/// Every kind of table with its keys, in the order the document is
/// assembled (`render`, `camera`, `fog`, `material`, `object`, `blocker`,
/// `shadow`, `texture`, `light`), and whether it is a named table
/// (`[[light]]`, `true`) or a single one (`[render]`, `false`).
#[must_use]
pub fn table_kinds() -> Vec<(&'static str, bool, &'static [crate::keys::KeyInfo])> {
    TABLES
        .iter()
        .map(|s| (s.name, s.arity == Arity::Named, s.keys))
        .collect()
}

/// Reads the root text and everything it includes into merged tables.
pub(crate) struct Loader {
    pub sources: Sources,
    /// Per entry of [`TABLES`], its merged tables in order of first
    /// definition (at most one for a single table).
    pub tables: Vec<Vec<RawTable>>,
    /// The canonical path of each file of `sources` (by [`FileId`]); `None`
    /// for a text without a path, or whose path does not resolve.
    pub canonical: Vec<Option<PathBuf>>,
    /// Canonical paths of the files being read, outermost first.
    stack: Vec<PathBuf>,
    /// Texts read instead of the disk's, by canonical path (the unsaved
    /// texts of an edit session).
    overlay: HashMap<PathBuf, Arc<str>>,
}

impl Loader {
    pub fn new() -> Self {
        Self::with_overlay(HashMap::new())
    }

    /// A loader that reads an included file from `overlay` (by canonical
    /// path) when it is there, from the disk otherwise.
    pub fn with_overlay(overlay: HashMap<PathBuf, Arc<str>>) -> Self {
        Self {
            sources: Sources::default(),
            tables: TABLES.iter().map(|_| Vec::new()).collect(),
            canonical: Vec::new(),
            stack: Vec::new(),
            overlay,
        }
    }

    /// The merged tables of that name (see [`TABLES`]).
    pub fn tables(&self, name: &str) -> &[RawTable] {
        TABLES
            .iter()
            .position(|s| s.name == name)
            .and_then(|i| self.tables.get(i))
            .map_or(&[], Vec::as_slice)
    }

    /// Reads the root document.
    pub fn load_root(&mut self, path: Option<&Path>, text: Arc<str>) -> Result<(), Error> {
        let canonical = path.and_then(|p| p.canonicalize().ok());
        if let Some(c) = &canonical {
            self.stack.push(c.clone());
        }
        self.load_text(path.map(Path::to_path_buf), canonical, text)
    }

    fn load_text(
        &mut self,
        path: Option<PathBuf>,
        canonical: Option<PathBuf>,
        text: Arc<str>,
    ) -> Result<(), Error> {
        let file = self.sources.add(path, text.clone());
        self.canonical.push(canonical);
        let root = parse_document(&self.sources, file, &text)?;
        let NodeKind::Table(entries) = root.kind else {
            return Ok(());
        };
        if let Some((key, value)) = entries.iter().find(|(k, _)| k.name == "include") {
            self.includes(file, key, value)?;
        }
        // Names seen in this file, per table kind: (spec index, name) → span.
        let mut seen: HashMap<(usize, String), Range<usize>> = HashMap::new();
        for (key, value) in entries {
            if key.name == "include" {
                continue;
            }
            let Some(index) = TABLES.iter().position(|s| s.name == key.name) else {
                return Err(self.unknown_top_level(file, &key));
            };
            let spec = &TABLES[index];
            match spec.arity {
                Arity::Single => {
                    let NodeKind::Table(table) = value.kind else {
                        return Err(self
                            .sources
                            .error(
                                ErrorKind::WrongType,
                                file,
                                value.span,
                                key.name.clone(),
                                format!("expected a table, got {}", value.kind.type_name()),
                            )
                            .with_help(format!(
                                "write a `[{0}]` header line and the keys under it",
                                spec.name
                            )));
                    };
                    self.merge(index, file, value.span, None, table);
                }
                Arity::Named => {
                    let NodeKind::Array(items) = value.kind else {
                        return Err(self
                            .sources
                            .error(
                                ErrorKind::WrongType,
                                file,
                                value.span,
                                key.name.clone(),
                                format!(
                                    "expected an array of tables, got {}",
                                    value.kind.type_name()
                                ),
                            )
                            .with_help(format!(
                                "each {0} starts with a `[[{0}]]` header line",
                                spec.name
                            )));
                    };
                    for (i, item) in items.into_iter().enumerate() {
                        let NodeKind::Table(table) = item.kind else {
                            return Err(self.sources.error(
                                ErrorKind::WrongType,
                                file,
                                item.span,
                                format!("{}[{i}]", key.name),
                                format!("expected a table, got {}", item.kind.type_name()),
                            ));
                        };
                        let (name, name_span) =
                            self.table_name(spec, file, &item.span, i, &table)?;
                        if let Some(first) = seen.get(&(index, name.clone())) {
                            let line = self.sources.line_of(file, first.start);
                            return Err(self
                                .sources
                                .error(
                                    ErrorKind::DuplicateName,
                                    file,
                                    name_span,
                                    format!("[[{}]] {name:?} → name", spec.name),
                                    format!(
                                        "a second [[{}]] named {name:?} in this file",
                                        spec.name
                                    ),
                                )
                                .with_help(format!(
                                    "the first is at line {line}; names are unique within a \
                                     file (a file may override a table it includes)"
                                )));
                        }
                        seen.insert((index, name.clone()), name_span);
                        self.merge(index, file, item.span, Some(name), table);
                    }
                }
            }
        }
        Ok(())
    }

    /// The `name` of the `i`-th table of a named kind in `file`.
    fn table_name(
        &self,
        spec: &TableSpec,
        file: FileId,
        header: &Range<usize>,
        i: usize,
        table: &[(Key, Node)],
    ) -> Result<(String, Range<usize>), Error> {
        let label = format!("[[{}]] #{}", spec.name, i + 1);
        let Some((_, node)) = table.iter().find(|(k, _)| k.name == "name") else {
            return Err(self
                .sources
                .error(
                    ErrorKind::MissingKey,
                    file,
                    header.clone(),
                    label,
                    format!("this [[{}]] has no `name`", spec.name),
                )
                .with_help("add a line `name = \"...\"` under the header"));
        };
        match &node.kind {
            NodeKind::Str(s) if s.trim().is_empty() => Err(self.sources.error(
                ErrorKind::InvalidValue,
                file,
                node.span.clone(),
                format!("{label} → name"),
                "the name is empty",
            )),
            NodeKind::Str(s) => Ok((s.clone(), node.span.clone())),
            other => Err(self.sources.error(
                ErrorKind::WrongType,
                file,
                node.span.clone(),
                format!("{label} → name"),
                format!("expected a string, got {}", other.type_name()),
            )),
        }
    }

    fn unknown_top_level(&self, file: FileId, key: &Key) -> Error {
        let names = TABLES.iter().map(|s| s.name).chain(["include"]);
        let help = if let Some(best) = closest(&key.name, names) {
            let shown = match TABLES.iter().find(|s| s.name == best) {
                Some(s) if s.arity == Arity::Named => format!("[[{best}]]"),
                Some(_) => format!("[{best}]"),
                None => best.to_owned(),
            };
            Some(format!("did you mean `{shown}`?"))
        } else {
            elsewhere_except(TABLES, &key.name, None).map(|tables| {
                format!(
                    "`{}` is a key of {tables}: put it under that header",
                    key.name
                )
            })
        };
        self.sources
            .error(
                ErrorKind::UnknownKey,
                file,
                key.span.clone(),
                key.name.clone(),
                format!("unknown top-level key `{}`", key.name),
            )
            .with_help_opt(help)
    }

    /// Merges one table of one file into the tables read so far.
    fn merge(
        &mut self,
        index: usize,
        file: FileId,
        header: Range<usize>,
        name: Option<String>,
        table: Vec<(Key, Node)>,
    ) {
        let spec = &TABLES[index];
        let list = &mut self.tables[index];
        let existing = match spec.arity {
            Arity::Single => list.first_mut(),
            Arity::Named => list.iter_mut().find(|t| t.name == name),
        };
        let new_entries = table
            .into_iter()
            .map(|(key, value)| Entry { key, value, file });
        match existing {
            None => list.push(RawTable {
                spec,
                kinds: TABLES,
                file,
                header,
                name,
                entries: new_entries.collect(),
            }),
            Some(old) => {
                let new_entries: Vec<Entry> = new_entries.collect();
                for new in &new_entries {
                    let gone = (spec.supersedes)(&new.key.name, &new.value);
                    old.entries.retain(|e| {
                        e.key.name != new.key.name && !gone.contains(&e.key.name.as_str())
                    });
                }
                old.entries.extend(new_entries);
            }
        }
    }

    /// Reads the files named by the top-level `include` of `file`.
    fn includes(&mut self, file: FileId, key: &Key, value: &Node) -> Result<(), Error> {
        let items: Vec<(String, &Node)> = match &value.kind {
            NodeKind::Str(_) => vec![(key.name.clone(), value)],
            NodeKind::Array(items) => items
                .iter()
                .enumerate()
                .map(|(i, n)| (format!("include[{i}]"), n))
                .collect(),
            other => {
                return Err(self.sources.error(
                    ErrorKind::WrongType,
                    file,
                    value.span.clone(),
                    "include",
                    format!(
                        "expected a file name or an array of file names, got {}",
                        other.type_name()
                    ),
                ))
            }
        };
        for (label, item) in items {
            let NodeKind::Str(name) = &item.kind else {
                return Err(self.sources.error(
                    ErrorKind::WrongType,
                    file,
                    item.span.clone(),
                    label,
                    format!("expected a file name, got {}", item.kind.type_name()),
                ));
            };
            let err = |kind, message: String| {
                self.sources
                    .error(kind, file, item.span.clone(), label.clone(), message)
            };
            if name.is_empty() {
                return Err(err(
                    ErrorKind::InvalidValue,
                    "the file name is empty".into(),
                ));
            }
            let path = self.sources.folder(file).join(name);
            let canonical = path.canonicalize().map_err(|e| {
                err(
                    ErrorKind::Io,
                    format!("cannot read `{}`: {e}", path.display()),
                )
                .with_io(e)
            })?;
            if let Some(pos) = self.stack.iter().position(|p| *p == canonical) {
                let chain: Vec<String> = self.stack[pos..]
                    .iter()
                    .chain([&canonical])
                    .map(|p| short_name(p))
                    .collect();
                return Err(err(
                    ErrorKind::IncludeCycle,
                    format!("include cycle: {}", chain.join(" → ")),
                ));
            }
            if self.stack.len() >= MAX_INCLUDE_DEPTH {
                return Err(err(
                    ErrorKind::IncludeCycle,
                    format!("includes nested more than {MAX_INCLUDE_DEPTH} deep"),
                ));
            }
            let text = match self.overlay.get(&canonical) {
                Some(text) => text.clone(),
                None => read_text(&path).map_err(|e| {
                    err(
                        ErrorKind::Io,
                        format!("cannot read `{}`: {e}", path.display()),
                    )
                    .with_io(e)
                })?,
            };
            self.stack.push(canonical.clone());
            let result = self.load_text(Some(path), Some(canonical), text);
            self.stack.pop();
            result?;
        }
        Ok(())
    }
}

fn short_name(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Reads a regular, UTF-8 file of at most [`MAX_FILE_BYTES`].
pub(crate) fn read_text(path: &Path) -> std::io::Result<Arc<str>> {
    use std::io::{Error as IoError, ErrorKind as IoKind};
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(IoError::new(IoKind::InvalidInput, "not a regular file"));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(IoError::new(
            IoKind::InvalidData,
            format!("larger than {} MiB", MAX_FILE_BYTES >> 20),
        ));
    }
    let mut text = String::new();
    std::fs::File::open(path)?
        .take(MAX_FILE_BYTES + 1)
        .read_to_string(&mut text)?;
    Ok(Arc::from(text))
}
