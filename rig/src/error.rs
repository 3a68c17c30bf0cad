//! The one error type of the `.rig` reader.

use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What went wrong, in broad classes (the message says exactly what).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A file could not be read (the `.rig` file itself, or one it
    /// includes).
    Io,
    /// The text is not valid TOML.
    Syntax,
    /// A key (or top-level table) the format does not know.
    UnknownKey,
    /// A value of the wrong TOML type ("expected a number, got a string"),
    /// or an array of the wrong length.
    WrongType,
    /// A number outside its range, or not finite (`nan`, `inf`).
    OutOfRange,
    /// A string that is not one of the allowed words, an empty name, a bad
    /// glob pattern, a mesh file of an unknown kind.
    InvalidValue,
    /// A required key is absent.
    MissingKey,
    /// A name that refers to a table that does not exist (a light's
    /// `blockers`, `shadows` or `textures`, an object's `material`).
    UnknownReference,
    /// The same name used twice for tables of one kind in one file, or
    /// listed twice in one reference list.
    DuplicateName,
    /// A light named like a reserved EXR layer (`R`, `G`, `B`, `A`, `Z`,
    /// `N`, `id`, `ultraviolet`, `fog`, `beauty`), or containing `.`.
    ReservedName,
    /// Keys that cannot be used together (`angle` with `width`,
    /// `transform` with `from`, shape keys on a shapeless light, ...).
    Conflict,
    /// A placement or direction that defines no frame: `from == to`, `up`
    /// parallel to the axis, a zero normal, a singular transform.
    Degenerate,
    /// A file includes itself, directly or through others (or includes
    /// are nested absurdly deep).
    IncludeCycle,
}

impl ErrorKind {
    /// A short lowercase name for the kind, e.g. `"unknown key"`.
    #[must_use]
    pub fn describe(self) -> &'static str {
        match self {
            ErrorKind::Io => "i/o error",
            ErrorKind::Syntax => "syntax error",
            ErrorKind::UnknownKey => "unknown key",
            ErrorKind::WrongType => "wrong type",
            ErrorKind::OutOfRange => "out of range",
            ErrorKind::InvalidValue => "invalid value",
            ErrorKind::MissingKey => "missing key",
            ErrorKind::UnknownReference => "unknown reference",
            ErrorKind::DuplicateName => "duplicate name",
            ErrorKind::ReservedName => "reserved name",
            ErrorKind::Conflict => "conflicting keys",
            ErrorKind::Degenerate => "degenerate",
            ErrorKind::IncludeCycle => "include cycle",
        }
    }
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.describe())
    }
}

/// An error in a `.rig` document, with everything needed to show it
/// against its source: the file it is in (an included file when the
/// problem is there), that file's full text, the byte span, the 1-based
/// line and column of the span's start, the key path (for example
/// `[[light]] "key" → width_edge`), a message and an optional help.
///
/// `Display` prints `file:line:column: key: message`, then the help on a
/// second line (`  help: ...`) when there is one; a string parsed without a
/// path is called `<string>`.
#[derive(Clone, Debug, thiserror::Error)]
#[error("{}", self.render())]
pub struct Error {
    /// Boxed, so that `Result<_, Error>` stays small.
    inner: Box<Inner>,
    #[source]
    io: Option<Arc<std::io::Error>>,
}

#[derive(Clone, Debug)]
struct Inner {
    kind: ErrorKind,
    file: Option<PathBuf>,
    source_text: Arc<str>,
    span: Option<Range<usize>>,
    line_column: Option<(usize, usize)>,
    key: String,
    message: String,
    help: Option<String>,
}

impl Error {
    /// An error at `span` of `source_text`. Line and column are computed
    /// here; a span past the end of the text is clamped to it.
    pub(crate) fn at(
        kind: ErrorKind,
        file: Option<PathBuf>,
        source_text: Arc<str>,
        span: Range<usize>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        let start = span.start.min(source_text.len());
        let end = span.end.clamp(start, source_text.len());
        let line_column = line_column(&source_text, start);
        Self {
            inner: Box::new(Inner {
                kind,
                file,
                source_text,
                span: Some(start..end),
                line_column: Some(line_column),
                key: key.into(),
                message: message.into(),
                help: None,
            }),
            io: None,
        }
    }

    /// A file that could not be read at all: no span, no text.
    pub(crate) fn io(path: &Path, err: std::io::Error) -> Self {
        Self {
            inner: Box::new(Inner {
                kind: ErrorKind::Io,
                file: Some(path.to_path_buf()),
                source_text: Arc::from(""),
                span: None,
                line_column: None,
                key: String::new(),
                message: format!("cannot read the file: {err}"),
                help: None,
            }),
            io: Some(Arc::new(err)),
        }
    }

    /// An error about no place in the text (a bad argument, such as a frame
    /// that is not finite).
    pub(crate) fn without_span(
        kind: ErrorKind,
        file: Option<PathBuf>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            inner: Box::new(Inner {
                kind,
                file,
                source_text: Arc::from(""),
                span: None,
                line_column: None,
                key: key.into(),
                message: message.into(),
                help: None,
            }),
            io: None,
        }
    }

    /// Adds (or replaces) the help line.
    #[must_use]
    pub(crate) fn with_help(mut self, help: impl Into<String>) -> Self {
        self.inner.help = Some(help.into());
        self
    }

    /// Adds the help line when there is one.
    #[must_use]
    pub(crate) fn with_help_opt(mut self, help: Option<String>) -> Self {
        if help.is_some() {
            self.inner.help = help;
        }
        self
    }

    /// Keeps the underlying I/O error as this error's `source()`.
    #[must_use]
    pub(crate) fn with_io(mut self, err: std::io::Error) -> Self {
        self.io = Some(Arc::new(err));
        self
    }

    /// The broad class of the error.
    #[must_use]
    pub fn kind(&self) -> ErrorKind {
        self.inner.kind
    }

    /// The file the problem is in (an included file when it is there);
    /// `None` for a string parsed without a path.
    #[must_use]
    pub fn file(&self) -> Option<&Path> {
        self.inner.file.as_deref()
    }

    /// The full text of that file (empty when it could not be read).
    #[must_use]
    pub fn source_text(&self) -> &Arc<str> {
        &self.inner.source_text
    }

    /// The byte range in [`Error::source_text`] the error points at (on
    /// character boundaries). `None` when the whole file is at fault (it
    /// could not be read) or the error is about an argument rather than the
    /// text (a frame that is not finite).
    #[must_use]
    pub fn span(&self) -> Option<Range<usize>> {
        self.inner.span.clone()
    }

    /// 1-based line of the span's start; `None` when there is no span.
    #[must_use]
    pub fn line(&self) -> Option<usize> {
        self.inner.line_column.map(|(l, _)| l)
    }

    /// 1-based column (in characters) of the span's start; `None` when
    /// there is no span.
    #[must_use]
    pub fn column(&self) -> Option<usize> {
        self.inner.line_column.map(|(_, c)| c)
    }

    /// The key path, e.g. `[[light]] "key" → width_edge`, `[render] → spp`,
    /// `include[1]`; empty when the error is about no key (a syntax error).
    #[must_use]
    pub fn key(&self) -> &str {
        &self.inner.key
    }

    /// What is wrong, one line, without file or key.
    #[must_use]
    pub fn message(&self) -> &str {
        &self.inner.message
    }

    /// A suggestion, e.g. ``did you mean `width_edge`?``.
    #[must_use]
    pub fn help(&self) -> Option<&str> {
        self.inner.help.as_deref()
    }

    fn render(&self) -> String {
        use fmt::Write as _;
        let mut s = match &self.inner.file {
            Some(p) => p.display().to_string(),
            None => "<string>".to_owned(),
        };
        if let Some((line, column)) = self.inner.line_column {
            let _ = write!(s, ":{line}:{column}");
        }
        s.push_str(": ");
        if !self.inner.key.is_empty() {
            s.push_str(&self.inner.key);
            s.push_str(": ");
        }
        s.push_str(&self.inner.message);
        if let Some(help) = &self.inner.help {
            s.push_str("\n  help: ");
            s.push_str(help);
        }
        s
    }
}

/// 1-based line and column (in chars) of byte `offset` of `text`; an
/// offset inside a character counts as that character.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_column_counts_from_one() {
        assert_eq!(line_column("abc", 0), (1, 1));
        assert_eq!(line_column("abc\ndef", 5), (2, 2));
        assert_eq!(line_column("é = 1\nx", 3), (1, 3));
        assert_eq!(line_column("ab\n", 99), (2, 1));
        // Inside a multi-byte character: that character.
        assert_eq!(line_column("aé", 2), (1, 2));
    }
}
