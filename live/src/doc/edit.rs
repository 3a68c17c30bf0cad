//! TEMPORARY: a minimal edit session over a `.rig` file, until
//! `rig::edit` lands; then this file is deleted and [`crate::doc`]
//! re-exports `rig::edit`. The names are those of `rig::edit`.
//!
//! What it does, and where it falls short of `rig::edit`:
//! - Every edit is written into the **root** file with `toml_edit`
//!   (comments, order and layout kept). A key of a table that the root
//!   does not define (a light of an included file) is written as an
//!   override table of that name appended to the root, which the `.rig`
//!   merge rules read as an override; `rig::edit` writes it into the
//!   included file the value came from instead.
//! - Each edit is validated by reading the whole edited text with
//!   [`rig::parse_str`] (includes from disk), so an edit the file would
//!   reject is rejected with the reader's own error.
//! - Undo and redo keep whole texts of the root file.

use rig::Document;
use std::path::{Path, PathBuf};
use toml_edit::{DocumentMut, Item, Table, Value};

/// One change to a key: `table` is the kind (`"light"`, `"camera"`, ...),
/// `name` the table's `name` (`None` for `[render]`, `[camera]`,
/// `[fog]`), `value` the TOML source text of the new value (`"0.3"`,
/// `"[1, 0.5, 0]"`), or `None` to remove the key.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Edit {
    /// The table kind, as written in the file (`light` for `[[light]]`).
    pub table: String,
    /// The table's `name`; `None` for a single table.
    pub name: Option<String>,
    /// The key.
    pub key: String,
    /// TOML source text of the value; `None` removes the key.
    pub value: Option<String>,
}

/// A `.rig` file open for editing: the current document, undo and redo,
/// and saving back with comments and layout kept.
pub struct EditSession {
    root: PathBuf,
    /// The root file's text as edited.
    text: String,
    /// The root file's text as last read from or written to disk.
    disk: String,
    /// Included files, with their parsed text, in merge precedence
    /// (highest first, the root excluded).
    includes: Vec<(PathBuf, DocumentMut)>,
    doc: Document,
    undo: Vec<String>,
    redo: Vec<String>,
}

impl std::fmt::Debug for EditSession {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EditSession")
            .field("root", &self.root)
            .finish_non_exhaustive()
    }
}

/// Most nested includes followed when listing files.
const MAX_DEPTH: usize = 32;

impl EditSession {
    /// Opens the `.rig` file at `root` (and reads what it includes).
    ///
    /// # Errors
    /// As [`rig::load`].
    pub fn open(root: &Path) -> Result<Self, rig::Error> {
        let doc = rig::load(root)?;
        let text = std::fs::read_to_string(root).unwrap_or_default();
        let includes = read_includes(root, &text);
        Ok(Self {
            root: root.to_path_buf(),
            disk: text.clone(),
            text,
            includes,
            doc,
            undo: Vec::new(),
            redo: Vec::new(),
        })
    }

    /// The current (edited) document.
    #[must_use]
    pub fn document(&self) -> &Document {
        &self.doc
    }

    /// Applies `edits` in order, all or none: the edited text must read as
    /// a valid document, else nothing changes.
    ///
    /// # Errors
    /// The reader's error for the edited text (file, line, column, key).
    pub fn apply(&mut self, edits: &[Edit]) -> Result<&Document, rig::Error> {
        let mut toml: DocumentMut = match self.text.parse() {
            Ok(t) => t,
            Err(_) => return Err(self.read(&self.text).unwrap_err()),
        };
        for edit in edits {
            let Some(value) = &edit.value else {
                if let Some(t) = find_table(&mut toml, &edit.table, edit.name.as_deref(), false) {
                    t.remove(&edit.key);
                }
                continue;
            };
            let Ok(mut value) = value.parse::<Value>() else {
                // Not a value: let the reader say where the text breaks.
                let text = format!("{} = {value}\n=\n", edit.key);
                return Err(self.read(&text).unwrap_err());
            };
            let table = find_table(&mut toml, &edit.table, edit.name.as_deref(), true)
                .expect("created when missing");
            if let Some(old) = table.get(&edit.key).and_then(Item::as_value) {
                *value.decor_mut() = old.decor().clone();
            }
            table.insert(&edit.key, Item::Value(value));
        }
        let text = toml.to_string();
        let doc = self.read(&text)?;
        self.undo.push(std::mem::replace(&mut self.text, text));
        self.redo.clear();
        self.doc = doc;
        Ok(&self.doc)
    }

    fn read(&self, text: &str) -> Result<Document, rig::Error> {
        rig::parse_str(text, Some(&self.root))
    }

    /// Undoes the last [`EditSession::apply`]; `None` when there is
    /// nothing to undo (or the earlier text no longer reads).
    pub fn undo(&mut self) -> Option<&Document> {
        let text = self.undo.pop()?;
        match self.read(&text) {
            Ok(doc) => {
                self.redo.push(std::mem::replace(&mut self.text, text));
                self.doc = doc;
                Some(&self.doc)
            }
            Err(_) => None,
        }
    }

    /// Redoes the last undone edit; `None` when there is none.
    pub fn redo(&mut self) -> Option<&Document> {
        let text = self.redo.pop()?;
        match self.read(&text) {
            Ok(doc) => {
                self.undo.push(std::mem::replace(&mut self.text, text));
                self.doc = doc;
                Some(&self.doc)
            }
            Err(_) => None,
        }
    }

    /// Whether the document has edits not yet saved.
    #[must_use]
    pub fn is_dirty(&self) -> bool {
        self.text != self.disk
    }

    /// Writes the edited files (here: the root) back, each to a temporary
    /// file beside it then renamed over it, and returns the files written.
    ///
    /// # Errors
    /// The I/O error of writing or renaming.
    pub fn save(&mut self) -> Result<Vec<PathBuf>, std::io::Error> {
        if !self.is_dirty() {
            return Ok(Vec::new());
        }
        let tmp = self.root.with_extension("rig.saving");
        std::fs::write(&tmp, &self.text)?;
        std::fs::rename(&tmp, &self.root)?;
        self.disk = self.text.clone();
        Ok(vec![self.root.clone()])
    }

    /// Reads the files again from disk, dropping unsaved edits and the
    /// undo history; on an error the session is left as it was.
    ///
    /// # Errors
    /// As [`rig::load`].
    pub fn reload(&mut self) -> Result<&Document, rig::Error> {
        let doc = rig::load(&self.root)?;
        let text = std::fs::read_to_string(&self.root).unwrap_or_default();
        self.includes = read_includes(&self.root, &text);
        self.disk = text.clone();
        self.text = text;
        self.doc = doc;
        self.undo.clear();
        self.redo.clear();
        Ok(&self.doc)
    }

    /// The files the document reads: the root, then every included file.
    #[must_use]
    pub fn files(&self) -> Vec<PathBuf> {
        let mut out = vec![self.root.clone()];
        out.extend(self.includes.iter().map(|(p, _)| p.clone()));
        out
    }

    /// Where the current value of `key` of a table is written, and its
    /// TOML source text: the file that sets it last in merge order.
    /// `None` when no file sets it.
    #[must_use]
    pub fn value_of(
        &self,
        table: &str,
        name: Option<&str>,
        key: &str,
    ) -> Option<(PathBuf, String)> {
        let root: DocumentMut = self.text.parse().ok()?;
        let found = std::iter::once((&self.root, &root))
            .chain(self.includes.iter().map(|(p, d)| (p, d)))
            .find_map(|(path, doc)| {
                let v = get_table(doc, table, name).and_then(|t| value_text(t, key))?;
                Some((path.clone(), v))
            });
        found
    }
}

/// The table of kind `kind` named `name` (a single table when `name` is
/// `None`), if the document has it.
fn get_table<'a>(doc: &'a DocumentMut, kind: &str, name: Option<&str>) -> Option<&'a Table> {
    match name {
        None => doc.get(kind)?.as_table(),
        Some(name) => doc
            .get(kind)?
            .as_array_of_tables()?
            .iter()
            .find(|t| t.get("name").and_then(Item::as_str) == Some(name)),
    }
}

/// The source text of `key` in `table`, without its comments.
fn value_text(table: &Table, key: &str) -> Option<String> {
    match table.get(key)? {
        Item::Value(v) => {
            let mut v = v.clone();
            v.decor_mut().clear();
            Some(v.to_string().trim().to_string())
        }
        Item::Table(t) => Some(t.clone().into_inline_table().to_string().trim().to_string()),
        _ => None,
    }
}

/// The table of kind `kind` named `name` (a single table when `name` is
/// `None`); with `create`, appended (with its `name`) when missing.
fn find_table<'a>(
    doc: &'a mut DocumentMut,
    kind: &str,
    name: Option<&str>,
    create: bool,
) -> Option<&'a mut Table> {
    match name {
        None => {
            if !doc.contains_key(kind) {
                if !create {
                    return None;
                }
                doc.insert(kind, Item::Table(Table::new()));
            }
            doc.get_mut(kind)?.as_table_mut()
        }
        Some(name) => {
            if !doc.contains_key(kind) {
                if !create {
                    return None;
                }
                doc.insert(kind, Item::ArrayOfTables(toml_edit::ArrayOfTables::new()));
            }
            let array = doc.get_mut(kind)?.as_array_of_tables_mut()?;
            let index = array
                .iter()
                .position(|t| t.get("name").and_then(Item::as_str) == Some(name));
            let index = match index {
                Some(i) => i,
                None if create => {
                    let mut t = Table::new();
                    t.insert("name", toml_edit::value(name));
                    array.push(t);
                    array.len() - 1
                }
                None => return None,
            };
            array.get_mut(index)
        }
    }
}

/// The files `root` includes, parsed, in merge precedence (highest
/// first): for each include in reverse order, the file, then its own
/// includes. Files that cannot be read or parsed are left out.
fn read_includes(root: &Path, text: &str) -> Vec<(PathBuf, DocumentMut)> {
    let mut out = Vec::new();
    collect(root, text, &mut out, 0);
    out
}

fn collect(path: &Path, text: &str, out: &mut Vec<(PathBuf, DocumentMut)>, depth: usize) {
    if depth > MAX_DEPTH {
        return;
    }
    let Ok(doc) = text.parse::<DocumentMut>() else {
        return;
    };
    let dir = path.parent().unwrap_or(Path::new("."));
    let names: Vec<String> = match doc.get("include") {
        Some(Item::Value(Value::String(s))) => vec![s.value().clone()],
        Some(Item::Value(Value::Array(a))) => a
            .iter()
            .filter_map(|v| v.as_str().map(str::to_string))
            .collect(),
        _ => Vec::new(),
    };
    for name in names.iter().rev() {
        let p = dir.join(name);
        if out.iter().any(|(q, _)| q == &p) {
            continue;
        }
        let Ok(t) = std::fs::read_to_string(&p) else {
            continue;
        };
        if let Ok(d) = t.parse::<DocumentMut>() {
            out.push((p.clone(), d));
            collect(&p, &t, out, depth + 1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "[[light]]\nname = \"fill\"\nintensity = 2\n";
    const ROOT: &str = "include = [\"base.rig\"]\n\n# The key.\n[[light]]\nname = \"key\"\nwidth = 0.3   # tan 16.7°\n";

    fn files() -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("base.rig"), BASE).unwrap();
        let root = dir.path().join("shot.rig");
        std::fs::write(&root, ROOT).unwrap();
        (dir, root)
    }

    fn set(table: &str, name: &str, key: &str, value: &str) -> Edit {
        Edit {
            table: table.into(),
            name: Some(name.into()),
            key: key.into(),
            value: Some(value.into()),
        }
    }

    #[test]
    fn edits_keep_comments_and_undo_redo_and_save() {
        let (_dir, root) = files();
        let mut s = EditSession::open(&root).unwrap();
        assert_eq!(s.files().len(), 2);
        assert_eq!(s.value_of("light", Some("key"), "width").unwrap().1, "0.3");
        assert!(s
            .value_of("light", Some("fill"), "intensity")
            .unwrap()
            .0
            .ends_with("base.rig"));
        s.apply(&[set("light", "key", "width", "0.4")]).unwrap();
        assert!(s.is_dirty());
        assert_eq!(s.document().lights[1].params.shape.unwrap().width, 0.4);
        // Out of range: refused with the reader's error, nothing changed.
        let e = s.apply(&[set("light", "key", "width", "-1")]).unwrap_err();
        assert_eq!((e.line(), e.key()), (Some(6), "[[light]] \"key\" → width"));
        assert_eq!(s.value_of("light", Some("key"), "width").unwrap().1, "0.4");
        // A light of the included file: an override table in the root.
        s.apply(&[set("light", "fill", "intensity", "3")]).unwrap();
        assert_eq!(s.document().lights[0].params.intensity, 3.0);
        assert!(s.undo().is_some());
        assert_eq!(s.document().lights[0].params.intensity, 2.0);
        assert!(s.redo().is_some());
        assert!(s.redo().is_none());
        assert_eq!(s.save().unwrap(), vec![root.clone()]);
        assert!(!s.is_dirty());
        let text = std::fs::read_to_string(&root).unwrap();
        assert!(text.starts_with(
            "include = [\"base.rig\"]\n\n# The key.\n[[light]]\nname = \"key\"\nwidth = 0.4   # tan 16.7°\n"
        ), "{text}");
        assert_eq!(
            std::fs::read_to_string(root.with_file_name("base.rig")).unwrap(),
            BASE
        );
        assert_eq!(rig::load(&root).unwrap().lights[0].params.intensity, 3.0);
        // Removing a key.
        let mut remove = set("light", "key", "width", "");
        remove.value = None;
        s.apply(&[remove]).unwrap();
        assert!(s.value_of("light", Some("key"), "width").is_none());
    }

    #[test]
    fn a_broken_file_on_disk_leaves_the_session_as_it_was() {
        let (_dir, root) = files();
        let mut s = EditSession::open(&root).unwrap();
        std::fs::write(&root, ROOT.replace("0.3", "\"wide\"")).unwrap();
        let e = s.reload().unwrap_err();
        assert_eq!(e.line(), Some(6));
        assert_eq!(s.document().lights[1].params.shape.unwrap().width, 0.3);
        std::fs::write(&root, ROOT.replace("0.3", "0.5")).unwrap();
        s.reload().unwrap();
        assert_eq!(s.document().lights[1].params.shape.unwrap().width, 0.5);
    }
}
