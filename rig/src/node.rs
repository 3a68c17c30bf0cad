//! The loaded files and an owned, spanned tree of their TOML values.
//!
//! `toml` gives a span-preserving tree that borrows the text; it is copied
//! into [`Node`]s here so that values from several files can be merged and
//! still point back at the file (a [`FileId`]) and byte span they came
//! from.

use super::error::{Error, ErrorKind};
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// Index of a file in [`Sources`].
pub(crate) type FileId = usize;

/// One loaded file.
pub(crate) struct SourceFile {
    /// Where it was read from; `None` for a string without a path.
    pub path: Option<PathBuf>,
    /// Its full text.
    pub text: Arc<str>,
}

/// Every file read for one document, in the order they were read.
#[derive(Default)]
pub(crate) struct Sources {
    files: Vec<SourceFile>,
}

impl Sources {
    pub fn add(&mut self, path: Option<PathBuf>, text: Arc<str>) -> FileId {
        self.files.push(SourceFile { path, text });
        self.files.len() - 1
    }

    /// The text of `file` (empty for an unknown id).
    pub fn text(&self, file: FileId) -> Arc<str> {
        self.files
            .get(file)
            .map_or_else(|| Arc::from(""), |f| f.text.clone())
    }

    pub fn path(&self, file: FileId) -> Option<&Path> {
        self.files.get(file).and_then(|f| f.path.as_deref())
    }

    /// The folder that relative paths written in `file` are resolved
    /// against: the file's own folder, or the current directory (an empty
    /// path) for a string without a path.
    pub fn folder(&self, file: FileId) -> PathBuf {
        self.path(file)
            .and_then(Path::parent)
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }

    /// An error at `span` of `file`.
    pub fn error(
        &self,
        kind: ErrorKind,
        file: FileId,
        span: Range<usize>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Error {
        let (path, text) = match self.files.get(file) {
            Some(f) => (f.path.clone(), f.text.clone()),
            None => (None, Arc::from("")),
        };
        Error::at(kind, path, text, span, key, message)
    }

    /// 1-based line of byte `offset` of `file` (for "first defined at
    /// line N" help texts).
    pub fn line_of(&self, file: FileId, offset: usize) -> usize {
        let text = self.files.get(file).map_or("", |f| &f.text);
        let mut offset = offset.min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        text[..offset].matches('\n').count() + 1
    }
}

/// A key as written, with its span.
#[derive(Clone, Debug)]
pub(crate) struct Key {
    pub name: String,
    pub span: Range<usize>,
}

/// A TOML value with its byte span in the file it came from.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub span: Range<usize>,
    pub kind: NodeKind,
}

/// The TOML value types.
#[derive(Clone, Debug)]
pub(crate) enum NodeKind {
    Str(String),
    /// `None`: an integer outside the i64 range.
    Int(Option<i64>),
    /// As parsed; may be NaN or infinite (TOML's `nan`, `inf`).
    Float(f64),
    Bool(bool),
    Datetime,
    Array(Vec<Node>),
    /// Entries in file order.
    Table(Vec<(Key, Node)>),
}

impl NodeKind {
    /// "a string", "an integer", ... for "expected X, got Y".
    pub fn type_name(&self) -> &'static str {
        match self {
            NodeKind::Str(_) => "a string",
            NodeKind::Int(_) => "an integer",
            NodeKind::Float(_) => "a float",
            NodeKind::Bool(_) => "a boolean",
            NodeKind::Datetime => "a date-time",
            NodeKind::Array(_) => "an array",
            NodeKind::Table(_) => "a table",
        }
    }
}

/// Parses a whole document into a table node (entries in file order), or
/// a syntax error in `file`.
pub(crate) fn parse_document(sources: &Sources, file: FileId, text: &str) -> Result<Node, Error> {
    match DeTable::parse(text) {
        Ok(table) => {
            let entries = table_entries(table.get_ref());
            Ok(Node {
                span: 0..text.len(),
                kind: NodeKind::Table(entries),
            })
        }
        Err(err) => {
            let span = err.span().unwrap_or(0..0);
            let mut message = err.message().trim().replace('\n', "; ");
            let mut help = None;
            if message == "duplicate key" {
                if let Some(key) = text.get(span.clone()).filter(|k| k.len() <= 80) {
                    message = format!("duplicate key `{key}`");
                }
                help = Some(
                    "a key may appear once per table; a later file can override an \
                     included table"
                        .to_owned(),
                );
            }
            Err(sources
                .error(ErrorKind::Syntax, file, span, "", message)
                .with_help_opt(help))
        }
    }
}

fn table_entries(table: &DeTable<'_>) -> Vec<(Key, Node)> {
    let mut entries: Vec<(Key, Node)> = table
        .iter()
        .map(|(k, v)| {
            (
                Key {
                    name: k.get_ref().to_string(),
                    span: k.span(),
                },
                node(v),
            )
        })
        .collect();
    entries.sort_by_key(|(k, _)| k.span.start);
    entries
}

fn node(v: &Spanned<DeValue<'_>>) -> Node {
    let kind = match v.get_ref() {
        DeValue::String(s) => NodeKind::Str(s.to_string()),
        DeValue::Integer(i) => NodeKind::Int(i64::from_str_radix(i.as_str(), i.radix()).ok()),
        DeValue::Float(f) => NodeKind::Float(parse_float(f.as_str())),
        DeValue::Boolean(b) => NodeKind::Bool(*b),
        DeValue::Datetime(_) => NodeKind::Datetime,
        DeValue::Array(a) => NodeKind::Array(a.iter().map(node).collect()),
        DeValue::Table(t) => NodeKind::Table(table_entries(t)),
    };
    Node {
        span: v.span(),
        kind,
    }
}

/// TOML float text as decoded by `toml` (`1.5e3`, `nan`, `+inf`, ...).
fn parse_float(s: &str) -> f64 {
    let s = s.replace('_', "");
    match s.as_str() {
        "nan" | "+nan" | "-nan" => f64::NAN,
        "inf" | "+inf" => f64::INFINITY,
        "-inf" => f64::NEG_INFINITY,
        // The parser accepted it, so this succeeds; NaN is rejected by
        // every reader that wants a number anyway.
        _ => s.parse().unwrap_or(f64::NAN),
    }
}
