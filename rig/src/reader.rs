//! What a kind of table is ([`TableSpec`]), a table after merging
//! ([`RawTable`]), and a small reader that takes a table's keys one at a
//! time, checking each value's type and range, and remembers which keys it
//! took, so that nothing in the file is silently ignored.
//!
//! The registry of every kind of table is the loader's (`load::TABLES`):
//! the tables' readers use this module, so it cannot know them.

use super::error::{Error, ErrorKind};
use super::node::{FileId, Key as NodeKey, Node, NodeKind, Sources};
use crate::anim::{Curve, Interpolation, Key};
use crate::keys::{DefaultValue, KeyInfo, KeyKind};
use glam::{Vec2, Vec3};
use std::fmt::Write as _;
use std::ops::Range;

/// Whether a table appears once (`[render]`) or as a list of named tables
/// (`[[light]]`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Arity {
    /// `[name]`, at most once per document (merged key by key).
    Single,
    /// `[[name]]`, each with a `name` key (merged by name).
    Named,
}

/// What the loader and reader need to know about one kind of table.
#[derive(Debug)]
pub(crate) struct TableSpec {
    /// The TOML key: `render`, `light`, ...
    pub name: &'static str,
    /// Single or named.
    pub arity: Arity,
    /// Every key the table accepts, with its range and default (the table
    /// of keys, [`crate::keys`]): for unknown-key errors and their
    /// suggestions, and for the getters of [`TableReader`]. `name` included
    /// for named tables.
    pub keys: &'static [KeyInfo],
    /// The keys of earlier layers that a key set in a later layer removes
    /// when tables merge (`angle` removes `width` and `height`, ...).
    pub supersedes: fn(key: &str, value: &Node) -> &'static [&'static str],
}

impl TableSpec {
    /// Whether the table accepts `key`.
    pub fn accepts(&self, key: &str) -> bool {
        self.keys.iter().any(|k| k.name == key)
    }

    /// The row of `key` in the table of keys.
    pub fn key(&self, key: &str) -> Option<&'static KeyInfo> {
        self.keys.iter().find(|k| k.name == key)
    }
}

/// The help of an unknown `key` in a table of kind `spec` (`kinds`: every
/// kind of table): "did you mean" a close key of the table, where a
/// top-level `include` goes, or the other tables that take the key.
pub(crate) fn unknown_key_help(spec: &TableSpec, kinds: &[TableSpec], key: &str) -> Option<String> {
    match closest(key, spec.keys.iter().map(|k| k.name)) {
        Some(best) => Some(format!("did you mean `{best}`?")),
        None if key == "include" => {
            Some("a top-level `include` must come before the first [table] header".to_owned())
        }
        None => elsewhere_except(kinds, key, Some(spec.name))
            .map(|tables| format!("`{key}` is a key of {tables}, not of {}", table_label(spec))),
    }
}

/// Nothing is superseded but the key itself.
pub(crate) fn supersedes_nothing(_key: &str, _value: &Node) -> &'static [&'static str] {
    &[]
}

/// One key of a merged table, with the file it came from.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    pub key: NodeKey,
    pub value: Node,
    pub file: FileId,
}

/// A table after merging every layer that defines it.
#[derive(Clone, Debug)]
pub(crate) struct RawTable {
    pub spec: &'static TableSpec,
    /// Every kind of table the document knows (the loader's registry), so
    /// that an unknown key's help can name the table it belongs to.
    pub kinds: &'static [TableSpec],
    /// The file and header span of its first definition.
    pub file: FileId,
    pub header: Range<usize>,
    /// The `name` of a named table.
    pub name: Option<String>,
    pub entries: Vec<Entry>,
}

/// The candidate closest to `word` when it is close enough to be a likely
/// typo: equal ignoring case; or Jaro-Winkler similarity >= 0.8 with at
/// most max(2, len/3) edits (Damerau-Levenshtein) or the word a prefix of
/// the candidate (`falloff_dist`).
pub(crate) fn closest<'k>(
    word: &str,
    candidates: impl IntoIterator<Item = &'k str>,
) -> Option<&'k str> {
    let lower = word.to_lowercase();
    let max_edits = (lower.chars().count() / 3).max(2);
    let mut best: Option<(&str, f64)> = None;
    for c in candidates {
        let score = if c.eq_ignore_ascii_case(word) {
            2.0
        } else {
            let similar = strsim::jaro_winkler(&lower, c);
            let near = strsim::damerau_levenshtein(&lower, c) <= max_edits
                || (lower.len() >= 3 && c.starts_with(&lower));
            if near {
                similar
            } else {
                0.0
            }
        };
        if best.is_none_or(|(_, s)| score > s) {
            best = Some((c, score));
        }
    }
    best.filter(|&(_, s)| s >= 0.8).map(|(c, _)| c)
}

/// The tables among `kinds` (as `[render]`, `[[blocker]]`) other than
/// `except` that accept `key`, joined with "or"; `None` when there are
/// none.
pub(crate) fn elsewhere_except(
    kinds: &[TableSpec],
    key: &str,
    except: Option<&str>,
) -> Option<String> {
    let found: Vec<String> = kinds
        .iter()
        .filter(|s| Some(s.name) != except && key != "name" && s.accepts(key))
        .map(table_label)
        .collect();
    (!found.is_empty()).then(|| found.join(" or "))
}

fn table_label(spec: &TableSpec) -> String {
    match spec.arity {
        Arity::Single => format!("[{}]", spec.name),
        Arity::Named => format!("[[{}]]", spec.name),
    }
}

/// The allowed range of a number.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bounds {
    lo: f64,
    lo_open: bool,
    hi: f64,
    hi_open: bool,
    unit: &'static str,
}

impl Bounds {
    /// Any finite number.
    pub const ANY: Bounds = Bounds::new(f64::NEG_INFINITY, false, f64::INFINITY, false);
    /// `>= 0`.
    pub const NON_NEG: Bounds = Bounds::new(0.0, false, f64::INFINITY, false);

    /// From `lo` to `hi`, each end open (excluded) or closed.
    pub const fn new(lo: f64, lo_open: bool, hi: f64, hi_open: bool) -> Self {
        Self {
            lo,
            lo_open,
            hi,
            hi_open,
            unit: "",
        }
    }

    /// The same range, described with a unit ("degrees").
    pub const fn unit(mut self, unit: &'static str) -> Self {
        self.unit = unit;
        self
    }

    /// The range of a number key of the table of keys (any finite number
    /// for a key of another kind); a range in degrees says so in its
    /// message.
    pub fn of(key: &KeyInfo) -> Self {
        match key.kind {
            KeyKind::Number {
                min,
                min_inclusive,
                max,
                max_inclusive,
            } => {
                let b = Bounds::new(min, !min_inclusive, max, !max_inclusive);
                if key.unit == "degrees" {
                    b.unit("degrees")
                } else {
                    b
                }
            }
            _ => Bounds::ANY,
        }
    }

    fn contains(&self, x: f64) -> bool {
        let above = if self.lo_open {
            x > self.lo
        } else {
            x >= self.lo
        };
        let below = if self.hi_open {
            x < self.hi
        } else {
            x <= self.hi
        };
        above && below
    }

    fn describe(&self) -> String {
        let mut s = if self.hi == f64::INFINITY {
            format!("{} {}", if self.lo_open { ">" } else { ">=" }, self.lo)
        } else if self.lo == f64::NEG_INFINITY {
            format!("{} {}", if self.hi_open { "<" } else { "<=" }, self.hi)
        } else {
            format!(
                "in {}{}, {}{}",
                if self.lo_open { "(" } else { "[" },
                self.lo,
                self.hi,
                if self.hi_open { ")" } else { "]" }
            )
        };
        if !self.unit.is_empty() {
            let _ = write!(s, " {}", self.unit);
        }
        s
    }
}

fn show_number(x: f64) -> String {
    if x.is_nan() {
        "nan".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        x.to_string()
    }
}

/// The keys of a value that the reader does not interpolate itself
/// ([`Val::keyed`]).
#[derive(Clone, Debug)]
pub(crate) struct Keyed<T> {
    /// The frame being read.
    pub frame: f32,
    /// How the keys are to be interpolated.
    pub interpolation: Interpolation,
    /// `(frame, value)`, frames finite and strictly increasing; at least
    /// one.
    pub keys: Vec<(f32, T)>,
}

/// The frame values are read at, or why they must be constants.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Time {
    /// Keyed values (curves) are evaluated at this frame.
    At(f32),
    /// Keyed values are an error; the text (a help line) says why.
    Constant(&'static str),
}

/// Why an element of a value cannot be keyed on its own.
const ELEMENT_CONSTANT: &str = "key the whole value, not one of its elements";

/// How a constant of a numeric getter is written.
#[derive(Clone, Copy, Debug)]
enum Form {
    /// A number.
    Scalar,
    /// An array of numbers ("3 numbers [x, y, z]").
    Vector(&'static str),
    /// A number (used for every component) or an array of numbers.
    ScalarOrVector(&'static str),
}

/// A frame number as shown in messages: `12`, `12.5`.
fn show_frame(frame: f32) -> String {
    frame.to_string()
}

/// One value of a table, with where it is and how to name it in errors.
#[derive(Clone)]
pub(crate) struct Val<'a> {
    sources: &'a Sources,
    /// The value.
    pub node: &'a Node,
    /// The file it is in.
    pub file: FileId,
    /// Its key path, e.g. `[[light]] "key" → color[1]`.
    pub path: String,
    /// The span of the key it belongs to (for "this key conflicts").
    pub key_span: Range<usize>,
    /// The frame keyed values are read at.
    pub time: Time,
}

impl<'a> Val<'a> {
    /// An error about the value: at the value when it is a constant; at
    /// its key, with "at frame N" added to the message, when it is keyed
    /// (the problem is then the curve's value at the frame being read).
    pub fn error(&self, kind: ErrorKind, message: impl Into<String>) -> Error {
        match self.time {
            Time::At(frame) if self.is_animated() => self.sources.error(
                kind,
                self.file,
                self.key_span.clone(),
                self.path.clone(),
                format!("{} at frame {}", message.into(), show_frame(frame)),
            ),
            _ => self.raw_error(kind, message),
        }
    }

    /// An error pointing at the value as written.
    fn raw_error(&self, kind: ErrorKind, message: impl Into<String>) -> Error {
        self.sources.error(
            kind,
            self.file,
            self.node.span.clone(),
            self.path.clone(),
            message,
        )
    }

    /// Whether the value is written as keys: an inline table (`{ keys =
    /// ..., interpolation = ... }`) or a non-empty array of `[frame, value]`
    /// pairs. (The getters of numbers and vectors also take a malformed
    /// curve for one, to say what is wrong with it.)
    pub fn is_animated(&self) -> bool {
        match &self.node.kind {
            NodeKind::Table(_) => true,
            NodeKind::Array(items) => {
                !items.is_empty()
                    && items.iter().all(|k| {
                        matches!(&k.kind, NodeKind::Array(kv)
                            if kv.len() == 2
                                && matches!(kv[0].kind, NodeKind::Int(_) | NodeKind::Float(_)))
                    })
            }
            _ => false,
        }
    }

    /// An error for a keyed value where only a constant is allowed; `help`
    /// says what to do instead.
    pub fn not_animatable(&self, help: &str) -> Error {
        self.raw_error(
            ErrorKind::WrongType,
            format!("expected a constant, got keys ({})", self.time_word()),
        )
        .with_help(help)
    }

    fn time_word(&self) -> &'static str {
        if matches!(self.node.kind, NodeKind::Table(_)) {
            "a curve table"
        } else {
            "an array of arrays"
        }
    }

    /// An error pointing at the key.
    pub fn key_error(&self, kind: ErrorKind, message: impl Into<String>) -> Error {
        self.sources.error(
            kind,
            self.file,
            self.key_span.clone(),
            self.path.clone(),
            message,
        )
    }

    fn wrong_type(&self, expected: &str) -> Error {
        let e = self.raw_error(
            ErrorKind::WrongType,
            format!("expected {expected}, got {}", self.node.kind.type_name()),
        );
        if self.is_animated() {
            e.with_help("only numbers and vectors can be animated")
        } else {
            e
        }
    }

    fn child(&self, i: usize, node: &'a Node) -> Val<'a> {
        Val {
            sources: self.sources,
            node,
            file: self.file,
            path: format!("{}[{i}]", self.path),
            key_span: self.key_span.clone(),
            time: Time::Constant(ELEMENT_CONSTANT),
        }
    }

    /// A finite number (an integer or a float), constant.
    fn number(&self) -> Result<f64, Error> {
        let x = match &self.node.kind {
            NodeKind::Int(Some(i)) => *i as f64,
            NodeKind::Int(None) => {
                return Err(self.raw_error(ErrorKind::OutOfRange, "integer too large"));
            }
            NodeKind::Float(x) => *x,
            _ => return Err(self.wrong_type("a number")),
        };
        if !x.is_finite() {
            return Err(self.raw_error(
                ErrorKind::OutOfRange,
                format!("expected a finite number, got {}", show_number(x)),
            ));
        }
        Ok(x)
    }

    /// A constant finite number within `bounds`, as an `f32`.
    fn scalar(&self, bounds: Bounds) -> Result<f32, Error> {
        let x = self.number()?;
        let y = x as f32;
        if !y.is_finite() {
            return Err(self.raw_error(
                ErrorKind::OutOfRange,
                format!("{x} is too large for a 32-bit float"),
            ));
        }
        if !bounds.contains(f64::from(y)) {
            return Err(self.raw_error(
                ErrorKind::OutOfRange,
                format!("must be {}, got {}", bounds.describe(), show_number(x)),
            ));
        }
        Ok(y)
    }

    /// A finite number within `bounds`, as an `f32`: a constant, or keys
    /// evaluated at the frame being read.
    pub fn f32(&self, bounds: Bounds) -> Result<f32, Error> {
        let [x] = self.numbers::<1>(Form::Scalar, bounds)?;
        Ok(x)
    }

    /// Whether the value, read as `form`, is written as keys rather than a
    /// constant: any table; for a number any array; for a vector an array
    /// whose first element is an array or a table.
    fn written_as_keys(&self, form: Form) -> bool {
        match (&self.node.kind, form) {
            (NodeKind::Table(_), _) | (NodeKind::Array(_), Form::Scalar) => true,
            (NodeKind::Array(items), _) => items
                .first()
                .is_some_and(|k| matches!(k.kind, NodeKind::Array(_) | NodeKind::Table(_))),
            _ => false,
        }
    }

    /// `N` numbers written as `form` (constant or keyed), each finite and
    /// within `bounds` (a keyed value at the frame being read).
    fn numbers<const N: usize>(&self, form: Form, bounds: Bounds) -> Result<[f32; N], Error> {
        if !self.written_as_keys(form) {
            return self.constant(form, bounds);
        }
        let frame = match self.time {
            Time::At(frame) => frame,
            Time::Constant(why) => return Err(self.not_animatable(why)),
        };
        let curve = self.curve::<N>(form)?;
        let value = curve.eval(frame);
        for (i, &x) in value.iter().enumerate() {
            let path = if N == 1 {
                self.path.clone()
            } else {
                format!("{}[{i}]", self.path)
            };
            let problem = if !x.is_finite() {
                format!("the curve reaches {}", show_number(f64::from(x)))
            } else if !bounds.contains(f64::from(x)) {
                format!("must be {}, got {x}", bounds.describe())
            } else {
                continue;
            };
            let e = self.sources.error(
                ErrorKind::OutOfRange,
                self.file,
                self.key_span.clone(),
                path,
                format!("{problem} at frame {}", show_frame(frame)),
            );
            return Err(if curve.interpolation() == Interpolation::CatmullRom {
                e.with_help(
                    "catmull-rom interpolation can overshoot its keys; \"smooth\" never does",
                )
            } else {
                e
            });
        }
        Ok(value)
    }

    /// `N` constant numbers written as `form`, within `bounds`.
    fn constant<const N: usize>(&self, form: Form, bounds: Bounds) -> Result<[f32; N], Error> {
        let vector = |what: &str| -> Result<[f32; N], Error> {
            let v = self.array(N, what)?;
            let mut out = [0.0; N];
            for (o, e) in out.iter_mut().zip(&v) {
                *o = e.scalar(bounds)?;
            }
            Ok(out)
        };
        match form {
            Form::Scalar => Ok([self.scalar(bounds)?; N]),
            Form::Vector(what) => vector(what),
            Form::ScalarOrVector(what) => match &self.node.kind {
                NodeKind::Array(_) => vector(what),
                NodeKind::Int(_) | NodeKind::Float(_) => Ok([self.scalar(bounds)?; N]),
                _ => Err(self.wrong_type(&format!("a number or an array of {what}"))),
            },
        }
    }

    /// The curve the value's keys describe: `[[frame, value], ...]`
    /// (linear) or `{ keys = [[frame, value], ...], interpolation = "..." }`,
    /// each value a constant written as `form`, frames strictly increasing.
    fn curve<const N: usize>(&self, form: Form) -> Result<Curve<N>, Error> {
        let scalar_help = matches!(form, Form::Scalar).then_some(
            "a number is a constant (`intensity = 1.5`) or keys \
             (`intensity = [[1, 0.0], [24, 1.5]]`)",
        );
        let (keys, interpolation) =
            self.key_list(scalar_help, |v| v.constant::<N>(form, Bounds::ANY))?;
        let keys = keys.into_iter().map(|(f, v)| Key::new(f, v)).collect();
        // The keys were checked by `key_list`, so this does not fail.
        Curve::new(keys, interpolation)
            .map_err(|e| self.raw_error(ErrorKind::InvalidValue, e.to_string()))
    }

    /// Keys of a value that is not a number or vector (a `transform`
    /// matrix), written as a curve is (`[[frame, value], ...]` or a curve
    /// table), each value a constant read by `read`; the caller
    /// interpolates them at [`Keyed::frame`]. An error where the table's
    /// values must be constants.
    pub fn keyed<T>(
        &self,
        read: impl FnMut(&Val<'a>) -> Result<T, Error>,
    ) -> Result<Keyed<T>, Error> {
        let frame = match self.time {
            Time::At(frame) => frame,
            Time::Constant(why) => return Err(self.not_animatable(why)),
        };
        let (keys, interpolation) = self.key_list(None, read)?;
        Ok(Keyed {
            frame,
            interpolation,
            keys,
        })
    }

    /// The keys of a curve, `(frame, value)` with each value read by
    /// `read` (at the key's value), frames finite and strictly increasing,
    /// and the interpolation. `help` is added to the error for an item
    /// that is not a `[frame, value]` pair.
    fn key_list<T>(
        &self,
        help: Option<&str>,
        mut read: impl FnMut(&Val<'a>) -> Result<T, Error>,
    ) -> Result<(Vec<(f32, T)>, Interpolation), Error> {
        let (list, interpolation) = match &self.node.kind {
            NodeKind::Table(entries) => self.curve_table(entries)?,
            _ => (self.clone(), Interpolation::default()),
        };
        let NodeKind::Array(items) = &list.node.kind else {
            return Err(list.wrong_type("an array of keys [[frame, value], ...]"));
        };
        if items.is_empty() {
            return Err(list.raw_error(
                ErrorKind::WrongType,
                "expected keys [[frame, value], ...], got an empty array",
            ));
        }
        let mut keys: Vec<(f32, T)> = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let k = list.child(i, item);
            let pair = match &item.kind {
                NodeKind::Array(pair) if pair.len() == 2 => pair,
                NodeKind::Array(pair) => {
                    return Err(k.raw_error(
                        ErrorKind::WrongType,
                        format!("expected a key [frame, value], got {} elements", pair.len()),
                    ))
                }
                other => {
                    let e = k.raw_error(
                        ErrorKind::WrongType,
                        format!("expected a key [frame, value], got {}", other.type_name()),
                    );
                    return Err(match help {
                        Some(help) => e.with_help(help),
                        None => e,
                    });
                }
            };
            let f = k.child(0, &pair[0]);
            let frame = f.scalar(Bounds::ANY)?;
            let value = read(&k.child(1, &pair[1]))?;
            if let Some(&(previous, _)) = keys.last() {
                if frame == previous {
                    return Err(f.raw_error(
                        ErrorKind::InvalidValue,
                        format!("frame {} is keyed twice", show_frame(frame)),
                    ));
                }
                if frame < previous {
                    return Err(f
                        .raw_error(
                            ErrorKind::InvalidValue,
                            format!(
                                "keys must be in increasing frame order: frame {} comes after \
                                 frame {}",
                                show_frame(frame),
                                show_frame(previous)
                            ),
                        )
                        .with_help("sort the keys by frame"));
                }
            }
            keys.push((frame, value));
        }
        Ok((keys, interpolation))
    }

    /// The `keys` and `interpolation` of a curve table.
    fn curve_table(
        &self,
        entries: &'a [(NodeKey, Node)],
    ) -> Result<(Val<'a>, Interpolation), Error> {
        let mut list = None;
        let mut interpolation = Interpolation::default();
        for (key, node) in entries {
            let v = Val {
                sources: self.sources,
                node,
                file: self.file,
                path: format!("{}.{}", self.path, key.name),
                key_span: key.span.clone(),
                time: Time::Constant(ELEMENT_CONSTANT),
            };
            match key.name.as_str() {
                "keys" => list = Some(v),
                "interpolation" => interpolation = v.word(&Interpolation::ALL)?,
                other => {
                    let known = ["keys", "interpolation"];
                    let help = closest(other, known).map(|k| format!("did you mean `{k}`?"));
                    return Err(self
                        .sources
                        .error(
                            ErrorKind::UnknownKey,
                            self.file,
                            key.span.clone(),
                            v.path.clone(),
                            format!("unknown key `{other}` in a curve (it takes `keys` and `interpolation`)"),
                        )
                        .with_help_opt(help));
                }
            }
        }
        let list = list.ok_or_else(|| {
            self.raw_error(
                ErrorKind::MissingKey,
                "a curve table needs `keys = [[frame, value], ...]`",
            )
        })?;
        Ok((list, interpolation))
    }

    /// An integer in `lo..=hi`, constant (integers cannot be animated).
    pub fn int(&self, lo: i64, hi: i64) -> Result<i64, Error> {
        let i = match &self.node.kind {
            NodeKind::Int(Some(i)) => *i,
            NodeKind::Int(None) => {
                return Err(self.error(ErrorKind::OutOfRange, "integer too large"));
            }
            NodeKind::Array(_) | NodeKind::Table(_) => {
                let help = match self.time {
                    Time::Constant(why) => why,
                    Time::At(_) => "write one integer; only numbers and vectors can be animated",
                };
                return Err(self
                    .raw_error(
                        ErrorKind::WrongType,
                        format!(
                            "an integer cannot be animated: expected a constant integer, got {}",
                            self.node.kind.type_name()
                        ),
                    )
                    .with_help(help));
            }
            _ => return Err(self.wrong_type("an integer")),
        };
        if i < lo || i > hi {
            let range = if hi == i64::MAX {
                format!(">= {lo}")
            } else {
                format!("in {lo}..={hi}")
            };
            return Err(self.error(ErrorKind::OutOfRange, format!("must be {range}, got {i}")));
        }
        Ok(i)
    }

    /// A boolean.
    pub fn bool(&self) -> Result<bool, Error> {
        match &self.node.kind {
            NodeKind::Bool(b) => Ok(*b),
            _ => Err(self.wrong_type("true or false")),
        }
    }

    /// A string.
    pub fn str(&self) -> Result<&'a str, Error> {
        match &self.node.kind {
            NodeKind::Str(s) => Ok(s),
            _ => Err(self.wrong_type("a string")),
        }
    }

    /// One of the allowed words.
    pub fn word<T: Copy>(&self, choices: &[(&'static str, T)]) -> Result<T, Error> {
        let s = self.str()?;
        if let Some(&(_, t)) = choices.iter().find(|(w, _)| *w == s) {
            return Ok(t);
        }
        let list: Vec<String> = choices.iter().map(|(w, _)| format!("{w:?}")).collect();
        let help =
            closest(s, choices.iter().map(|(w, _)| *w)).map(|w| format!("did you mean {w:?}?"));
        Err(self
            .error(
                ErrorKind::InvalidValue,
                format!("expected one of {}, got {s:?}", list.join(", ")),
            )
            .with_help_opt(help))
    }

    /// An array of exactly `n` elements (`what` names it in errors: "3
    /// numbers [x, y, z]").
    pub fn array(&self, n: usize, what: &str) -> Result<Vec<Val<'a>>, Error> {
        let NodeKind::Array(items) = &self.node.kind else {
            return Err(self.wrong_type(&format!("an array of {what}")));
        };
        if items.len() != n {
            return Err(self.raw_error(
                ErrorKind::WrongType,
                format!("expected an array of {what}, got {} elements", items.len()),
            ));
        }
        Ok(self.elements(items))
    }

    fn elements(&self, items: &'a [Node]) -> Vec<Val<'a>> {
        items
            .iter()
            .enumerate()
            .map(|(i, n)| self.child(i, n))
            .collect()
    }

    /// `[x, y, z]`, each finite and within `bounds`: a constant, or keys
    /// evaluated at the frame being read.
    pub fn vec3(&self, bounds: Bounds) -> Result<Vec3, Error> {
        let v = self.numbers::<3>(Form::Vector("3 numbers [x, y, z]"), bounds)?;
        Ok(Vec3::from_array(v))
    }

    /// `[r, g, b]`, each finite and >= 0 (constant or keyed).
    pub fn color(&self) -> Result<Vec3, Error> {
        let v = self.numbers::<3>(Form::Vector("3 numbers [r, g, b]"), Bounds::NON_NEG)?;
        Ok(Vec3::from_array(v))
    }

    /// `[x, y]`, each finite and within `bounds` (constant or keyed).
    pub fn vec2(&self, bounds: Bounds) -> Result<Vec2, Error> {
        let v = self.numbers::<2>(Form::Vector("2 numbers [x, y]"), bounds)?;
        Ok(Vec2::from_array(v))
    }

    /// A non-zero `[x, y, z]` (a direction or normal; constant or keyed).
    pub fn direction(&self) -> Result<Vec3, Error> {
        let v = self.vec3(Bounds::ANY)?;
        if v.try_normalize().is_none() {
            return Err(self.error(ErrorKind::Degenerate, "the direction is zero"));
        }
        Ok(v)
    }

    /// A number (used on all three axes) or `[x, y, z]`, within `bounds`
    /// (constant or keyed; each key may be either form).
    pub fn scalar_or_vec3(&self, bounds: Bounds) -> Result<Vec3, Error> {
        let form = Form::ScalarOrVector("3 numbers [x, y, z]");
        Ok(Vec3::from_array(self.numbers::<3>(form, bounds)?))
    }

    /// A number (used for both) or `[x, y]`, within `bounds` (constant or
    /// keyed; each key may be either form).
    pub fn scalar_or_vec2(&self, bounds: Bounds) -> Result<Vec2, Error> {
        let form = Form::ScalarOrVector("2 numbers [x, y]");
        Ok(Vec2::from_array(self.numbers::<2>(form, bounds)?))
    }

    /// A table keyed by light id, `{ 2 = 0.5, -1 = 2 }` (or a sub-table
    /// under the table): each id with its value, which keeps the frame
    /// being read (so a value may be keyed) and names the id in errors
    /// (`light_gain.2`). Ids are whole numbers (TOML keys, so `02` is 2);
    /// none twice. `example` is a valid value for messages.
    pub fn id_table(&self, example: &str) -> Result<Vec<(i64, Val<'a>)>, Error> {
        let NodeKind::Table(entries) = &self.node.kind else {
            let e = self.raw_error(
                ErrorKind::WrongType,
                format!(
                    "expected a table of light ids, e.g. `{example}`, got {}",
                    self.node.kind.type_name()
                ),
            );
            return Err(if self.is_animated() {
                e.with_help(
                    "key each light id's value on its own, e.g. `{ 2 = [[1, 0.0], [24, 1.0]] }`",
                )
            } else {
                e
            });
        };
        let mut out: Vec<(i64, Val<'a>)> = Vec::with_capacity(entries.len());
        for (key, node) in entries {
            let v = Val {
                sources: self.sources,
                node,
                file: self.file,
                path: format!("{}.{}", self.path, key.name),
                key_span: key.span.clone(),
                time: self.time,
            };
            let Ok(id) = key.name.trim().parse::<i64>() else {
                return Err(v
                    .key_error(
                        ErrorKind::InvalidValue,
                        format!(
                            "`{}` is not a light id: the keys here are the `id`s of lights \
                             (whole numbers)",
                            key.name
                        ),
                    )
                    .with_help(format!(
                        "give the light an `id` in its [[light]] table and write it here, e.g. \
                         `{example}`"
                    )));
            };
            // `2.5 = x` is TOML for the dotted key 2 → 5: a table that is
            // not a curve.
            if let NodeKind::Table(inner) = &node.kind {
                let curve = inner
                    .iter()
                    .any(|(k, _)| k.name == "keys" || k.name == "interpolation");
                if let (false, Some((k, _))) = (curve, inner.first()) {
                    return Err(v.key_error(
                        ErrorKind::InvalidValue,
                        format!(
                            "`{}.{}` is not a light id: light ids are whole numbers",
                            key.name, k.name
                        ),
                    ));
                }
            }
            if out.iter().any(|(other, _)| *other == id) {
                return Err(v.key_error(
                    ErrorKind::DuplicateName,
                    format!("light id {id} is listed twice"),
                ));
            }
            out.push((id, v));
        }
        Ok(out)
    }

    /// One integer or an array of integers, each in `lo..=hi` and constant,
    /// with its value (for errors); `what` names one ("a light id").
    pub fn ints(&self, lo: i64, hi: i64, what: &str) -> Result<Vec<(i64, Val<'a>)>, Error> {
        let items = match &self.node.kind {
            NodeKind::Int(_) => return Ok(vec![(self.int(lo, hi)?, self.clone())]),
            NodeKind::Array(items) => self.elements(items),
            _ => return Err(self.wrong_type(&format!("{what} (an integer) or an array of them"))),
        };
        items
            .into_iter()
            .map(|v| match &v.node.kind {
                NodeKind::Int(_) => Ok((v.int(lo, hi)?, v)),
                other => Err(v
                    .raw_error(
                        ErrorKind::WrongType,
                        format!("expected {what} (an integer), got {}", other.type_name()),
                    )
                    .with_help_opt(
                        matches!(other, NodeKind::Array(_) | NodeKind::Table(_))
                            .then(|| "a list of integers cannot be animated".to_owned()),
                    )),
            })
            .collect()
    }

    /// A string, or an array of strings: each with its value (for errors).
    pub fn strings(&self) -> Result<Vec<(&'a str, Val<'a>)>, Error> {
        let items = match &self.node.kind {
            NodeKind::Str(s) => return Ok(vec![(s.as_str(), self.clone())]),
            NodeKind::Array(items) => self.elements(items),
            _ => return Err(self.wrong_type("a string or an array of strings")),
        };
        items
            .into_iter()
            .map(|v| Ok((v.str()?, v)))
            .collect::<Result<Vec<_>, Error>>()
    }

    /// Like [`Val::strings`], each a valid glob pattern (`*`, `?`, `[...]`).
    pub fn globs(&self) -> Result<Vec<String>, Error> {
        self.strings()?
            .into_iter()
            .map(|(s, v)| match glob::Pattern::new(s) {
                Ok(_) => Ok(s.to_owned()),
                Err(e) => Err(v.error(
                    ErrorKind::InvalidValue,
                    format!("bad glob pattern {s:?}: {}", e.msg),
                )),
            })
            .collect()
    }
}

/// Reads the keys of one merged table. Creating it checks for unknown
/// keys; [`TableReader::finish`] checks that every key present was used.
pub(crate) struct TableReader<'a> {
    sources: &'a Sources,
    table: &'a RawTable,
    label: String,
    used: Vec<bool>,
    time: Time,
}

impl<'a> TableReader<'a> {
    /// A reader over `table` whose keyed values are read at `time`; fails
    /// on the first key its kind does not accept, with a did-you-mean.
    pub fn new(sources: &'a Sources, table: &'a RawTable, time: Time) -> Result<Self, Error> {
        let spec = table.spec;
        let label = match &table.name {
            Some(name) => format!("{} {name:?}", table_label(spec)),
            None => table_label(spec),
        };
        let used = table.entries.iter().map(|e| e.key.name == "name").collect();
        let reader = Self {
            sources,
            table,
            label,
            used,
            time,
        };
        if let Some(e) = table.entries.iter().find(|e| !spec.accepts(&e.key.name)) {
            let key = &e.key.name;
            let help = unknown_key_help(spec, table.kinds, key);
            return Err(sources
                .error(
                    ErrorKind::UnknownKey,
                    e.file,
                    e.key.span.clone(),
                    format!("{} → {key}", reader.label),
                    format!("unknown key `{key}` in {}", table_label(spec)),
                )
                .with_help_opt(help));
        }
        Ok(reader)
    }

    /// The name of a named table (empty for a single table).
    pub fn name(&self) -> &'a str {
        self.table.name.as_deref().unwrap_or("")
    }

    /// The folder relative paths of the file that set `key` resolve
    /// against.
    pub fn folder_of(&self, v: &Val<'_>) -> std::path::PathBuf {
        self.sources.folder(v.file)
    }

    fn index(&self, key: &str) -> Option<usize> {
        // The last one wins, though merging leaves at most one per key.
        self.table.entries.iter().rposition(|e| e.key.name == key)
    }

    /// Whether the table sets `key`.
    pub fn has(&self, key: &str) -> bool {
        self.index(key).is_some()
    }

    /// The value of `key` without marking it used.
    pub fn peek(&self, key: &str) -> Option<Val<'a>> {
        let i = self.index(key)?;
        let e = &self.table.entries[i];
        Some(Val {
            sources: self.sources,
            node: &e.value,
            file: e.file,
            path: format!("{} → {key}", self.label),
            key_span: e.key.span.clone(),
            time: self.time,
        })
    }

    /// The frame keyed values are read at; `None` for a table whose values
    /// are constants.
    pub fn frame(&self) -> Option<f32> {
        match self.time {
            Time::At(frame) => Some(frame),
            Time::Constant(_) => None,
        }
    }

    /// Whether the table sets `key` to keys (a curve).
    pub fn animated(&self, key: &str) -> bool {
        self.peek(key).is_some_and(|v| v.is_animated())
    }

    /// The value of `key`, marking it used.
    pub fn take(&mut self, key: &str) -> Option<Val<'a>> {
        let v = self.peek(key)?;
        for (used, e) in self.used.iter_mut().zip(&self.table.entries) {
            if e.key.name == key {
                *used = true;
            }
        }
        Some(v)
    }

    /// An error pointing at the table's header.
    pub fn header_error(&self, kind: ErrorKind, message: impl Into<String>) -> Error {
        self.sources.error(
            kind,
            self.table.file,
            self.table.header.clone(),
            self.label.clone(),
            message,
        )
    }

    /// A `MissingKey` error at the header.
    pub fn missing(&self, key: &str, what: &str) -> Error {
        self.header_error(ErrorKind::MissingKey, format!("missing `{key}` ({what})"))
            .with_help(format!("add `{key} = ...` to this table"))
    }

    /// A `Conflict` error at `key` (which must be present), saying that it
    /// cannot be used with `other`.
    pub fn conflict(&self, key: &str, other: &str, why: &str) -> Error {
        let message = format!("`{key}` cannot be used with `{other}`: {why}");
        match self.peek(key) {
            Some(v) => v.key_error(ErrorKind::Conflict, message),
            None => self.header_error(ErrorKind::Conflict, message),
        }
    }

    /// Fails on a key that is present but was not used (a key of this
    /// table that does not apply in this case).
    pub fn finish(self) -> Result<(), Error> {
        match self.used.iter().position(|u| !u) {
            None => Ok(()),
            Some(i) => {
                let e = &self.table.entries[i];
                Err(self.sources.error(
                    ErrorKind::Conflict,
                    e.file,
                    e.key.span.clone(),
                    format!("{} → {}", self.label, e.key.name),
                    format!("`{}` has no effect here", e.key.name),
                ))
            }
        }
    }

    // ---- Getters by the table of keys ----
    //
    // Each takes the key's range and default from its row in the table of
    // keys ([`TableSpec::keys`], [`crate::keys`]). The `_opt` getters give
    // the value only when the table sets the key; the others fall back to
    // the row's default. A key that is not in the table, or has no default
    // of its type, is a bug in a reader: an error at the table's header
    // that every read of such a table gives (so tests find it).

    /// The row of `key`.
    pub fn info(&self, key: &str) -> Result<&'static KeyInfo, Error> {
        self.table.spec.key(key).ok_or_else(|| {
            self.header_error(
                ErrorKind::UnknownKey,
                format!("internal error: `{key}` is not in the table of keys of this table"),
            )
        })
    }

    /// The range of the number `key` ([`Bounds::of`] its row).
    pub fn bounds(&self, key: &str) -> Result<Bounds, Error> {
        Ok(Bounds::of(self.info(key)?))
    }

    /// The default of `key`, which must have one.
    fn default_of(&self, key: &str) -> Result<DefaultValue, Error> {
        self.info(key)?.default.ok_or_else(|| self.no_default(key))
    }

    fn no_default(&self, key: &str) -> Error {
        self.header_error(
            ErrorKind::MissingKey,
            format!("internal error: `{key}` has no default of its type in the table of keys"),
        )
    }

    /// `key` as an `f32` within its range, if present.
    pub fn number_opt(&mut self, key: &str) -> Result<Option<f32>, Error> {
        let bounds = self.bounds(key)?;
        self.take(key).map(|v| v.f32(bounds)).transpose()
    }

    /// `key` as an `f32` within its range, or its default.
    pub fn number(&mut self, key: &str) -> Result<f32, Error> {
        match self.number_opt(key)? {
            Some(x) => Ok(x),
            // Defaults are written as the f32 they are (0.002, 0.1).
            None => match self.default_of(key)? {
                DefaultValue::Number(x) => Ok(x as f32),
                _ => Err(self.no_default(key)),
            },
        }
    }

    /// `key` as an integer within its range, or its default.
    pub fn integer(&mut self, key: &str) -> Result<i64, Error> {
        let KeyKind::Integer { min, max } = self.info(key)?.kind else {
            return Err(self.no_default(key));
        };
        match self.take(key) {
            Some(v) => v.int(min, max),
            None => match self.default_of(key)? {
                DefaultValue::Integer(i) => Ok(i),
                _ => Err(self.no_default(key)),
            },
        }
    }

    /// [`TableReader::integer`] for a key whose range is within `u32`.
    pub fn count(&mut self, key: &str) -> Result<u32, Error> {
        // The range keeps the value in u32 (the table's tests check it).
        self.integer(key)
            .map(|i| u32::try_from(i).unwrap_or(u32::MAX))
    }

    /// `key` as `[x, y]` (finite), or its default.
    pub fn vec2(&mut self, key: &str) -> Result<Vec2, Error> {
        self.info(key)?;
        match self.take(key) {
            Some(v) => v.vec2(Bounds::ANY),
            None => self.default_vec2(key),
        }
    }

    /// The default of the `[x, y]` key `key`.
    pub fn default_vec2(&self, key: &str) -> Result<Vec2, Error> {
        match self.default_of(key)? {
            DefaultValue::Vec2(d) => Ok(Vec2::from_array(d)),
            _ => Err(self.no_default(key)),
        }
    }

    /// The default of the `[x, y, z]` key `key`.
    pub fn default_vec3(&self, key: &str) -> Result<Vec3, Error> {
        match self.default_of(key)? {
            DefaultValue::Vec3(d) => Ok(Vec3::from_array(d)),
            _ => Err(self.no_default(key)),
        }
    }

    /// `key` as `[x, y, z]` (finite), if present.
    pub fn vec3_opt(&mut self, key: &str) -> Result<Option<Vec3>, Error> {
        self.info(key)?;
        self.take(key).map(|v| v.vec3(Bounds::ANY)).transpose()
    }

    /// `key` as `[x, y, z]` (finite), or its default.
    pub fn vec3(&mut self, key: &str) -> Result<Vec3, Error> {
        match self.vec3_opt(key)? {
            Some(v) => Ok(v),
            None => self.default_vec3(key),
        }
    }

    /// `key` as a color `[r, g, b]` (each >= 0), or its default.
    pub fn color(&mut self, key: &str) -> Result<Vec3, Error> {
        self.info(key)?;
        match self.take(key) {
            Some(v) => v.color(),
            None => match self.default_of(key)? {
                DefaultValue::Color(d) => Ok(Vec3::from_array(d)),
                _ => Err(self.no_default(key)),
            },
        }
    }

    /// `key` as a non-zero direction, if present.
    pub fn direction(&mut self, key: &str) -> Result<Option<Vec3>, Error> {
        self.info(key)?;
        self.take(key).map(|v| v.direction()).transpose()
    }

    /// `key` as a boolean, or its default.
    pub fn boolean(&mut self, key: &str) -> Result<bool, Error> {
        self.info(key)?;
        match self.take(key) {
            Some(v) => v.bool(),
            None => match self.default_of(key)? {
                DefaultValue::Bool(b) => Ok(b),
                _ => Err(self.no_default(key)),
            },
        }
    }

    /// `key` as one of the allowed words, if present. `choices` are the
    /// words of the key's row with what each means (the row's words are
    /// made from them, so they are one list).
    pub fn word<T: Copy>(
        &mut self,
        key: &str,
        choices: &[(&'static str, T)],
    ) -> Result<Option<T>, Error> {
        self.info(key)?;
        self.take(key).map(|v| v.word(choices)).transpose()
    }

    /// [`TableReader::word`], or the meaning of the row's default word.
    pub fn word_or_default<T: Copy>(
        &mut self,
        key: &str,
        choices: &[(&'static str, T)],
    ) -> Result<T, Error> {
        if let Some(t) = self.word(key, choices)? {
            return Ok(t);
        }
        match self.default_of(key)? {
            DefaultValue::Word(w) => choices
                .iter()
                .find(|(c, _)| *c == w)
                .map(|&(_, t)| t)
                .ok_or_else(|| self.no_default(key)),
            _ => Err(self.no_default(key)),
        }
    }

    /// `key` as a list of glob patterns (one string or an array), or its
    /// default.
    pub fn globs(&mut self, key: &str) -> Result<Vec<String>, Error> {
        self.info(key)?;
        match self.take(key) {
            Some(v) => v.globs(),
            None => match self.default_of(key)? {
                DefaultValue::Names(d) => Ok(d.iter().map(|s| (*s).to_owned()).collect()),
                _ => Err(self.no_default(key)),
            },
        }
    }
}
