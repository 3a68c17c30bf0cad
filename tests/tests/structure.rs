//! The structure rule of `../shared/ARCHITECTURE.md`: "Inside a crate,
//! imports do not go in circles." Each test reads every `.rs` file of a
//! crate's `src/`, builds the graph of which module file refers to which,
//! and fails on any circle, naming the files and the lines of the
//! references that close it.
//!
//! A reference is a `use` (`use crate::a::B`, `use super::b::{self, C}`,
//! `use child::D`, globs) or a path in code (`crate::a::f()`,
//! `super::b::C`, `child::E`, and a path through a name a `use` brought in,
//! `tables::render::SPEC`). Each resolves as rustc would, to the module that
//! *defines* the item, following `use` and `pub use` re-exports (so
//! `crate::Document`, re-exported by `lib.rs`, is a reference to
//! `document.rs`, not to `lib.rs`). A `use` of a module alone (`use
//! super::tables;`) is a namespace, not a reference; the paths through it
//! are. Comments, strings and `#[cfg(test)]` items (the `mod tests` of a
//! file) are skipped. The reader is a small tokenizer, not a Rust parser:
//! it knows `mod name;` files (no inline modules and no `#[path]`, which it
//! refuses), and the self-tests at the end check it on a crate made up for
//! them.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[test]
fn rig_modules_import_in_no_circle() {
    assert_no_circle("rig");
}

#[test]
fn render_modules_import_in_no_circle() {
    assert_no_circle("render");
}

#[test]
fn live_modules_import_in_no_circle() {
    assert_no_circle("live");
}

#[test]
fn light_and_math_crates_import_in_no_circle() {
    for krate in [
        "lightrig",
        "superellipse",
        "falloff",
        "projector",
        "shadowmap",
        "fog",
    ] {
        assert_no_circle(krate);
    }
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[track_caller]
fn assert_no_circle(krate: &str) {
    let graph = Graph::of_crate(&workspace().join(krate).join("src"));
    let circles = graph.circles();
    let mut report = String::new();
    for circle in &circles {
        let _ = writeln!(report, "{}", graph.describe(circle));
    }
    assert!(
        circles.is_empty(),
        "{krate}/src: {} import circle(s):\n{report}",
        circles.len()
    );
}

// --- the module graph ------------------------------------------------------

/// A module, as its path from the crate root (`[]` is the root).
type ModPath = Vec<String>;

/// What one module file says: its child modules, the items it defines, the
/// names its `use`s bind, its glob imports, and every path it refers to.
#[derive(Default)]
struct ModuleFile {
    /// The file, relative to `src/`.
    file: String,
    children: BTreeSet<String>,
    defines: BTreeSet<String>,
    /// Name → the path a `use` binds it to, as written.
    uses: HashMap<String, Vec<String>>,
    /// The same, made absolute (only paths into this crate).
    aliases: HashMap<String, ModPath>,
    /// Modules whose items `use ...::*` brings in, as written.
    glob_uses: Vec<Vec<String>>,
    /// The same, made absolute.
    globs: Vec<ModPath>,
    /// Every reference, as written, and its line.
    references: Vec<(Reference, usize)>,
}

/// One reference of a module file to a path, as written.
enum Reference {
    /// A `use` path; `glob` for `...::*`.
    Use { path: Vec<String>, glob: bool },
    /// A path in code.
    Code(Vec<String>),
}

struct Graph {
    modules: BTreeMap<ModPath, ModuleFile>,
    /// From module → to module → the first line of the `from` file that
    /// refers to `to`.
    edges: BTreeMap<ModPath, BTreeMap<ModPath, usize>>,
}

impl Graph {
    /// Reads every module file reachable from `src/lib.rs`.
    fn of_crate(src: &Path) -> Graph {
        let mut modules = BTreeMap::new();
        let mut todo = vec![(ModPath::new(), src.join("lib.rs"))];
        while let Some((path, file)) = todo.pop() {
            let text = std::fs::read_to_string(&file)
                .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
            let mut module = scan(&text, &file);
            module.file = file
                .strip_prefix(src)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            // `mod x;` in lib.rs or a mod.rs is next to it; in a.rs, in a/.
            let dir = match file.file_name().and_then(|n| n.to_str()) {
                Some("lib.rs" | "mod.rs") => file.parent().unwrap().to_path_buf(),
                _ => file.with_extension(""),
            };
            for child in &module.children {
                let flat = dir.join(format!("{child}.rs"));
                let nested = dir.join(child).join("mod.rs");
                let found = if flat.exists() { flat } else { nested };
                let mut p = path.clone();
                p.push(child.clone());
                todo.push((p, found));
            }
            modules.insert(path, module);
        }
        let mut graph = Graph {
            modules,
            edges: BTreeMap::new(),
        };
        graph.link();
        graph
    }

    fn file(&self, m: &ModPath) -> &str {
        &self.modules[m].file
    }

    /// Makes every `use` absolute, then resolves every reference into an
    /// edge.
    fn link(&mut self) {
        let keys: Vec<ModPath> = self.modules.keys().cloned().collect();
        for from in &keys {
            let module = &self.modules[from];
            let aliases: HashMap<String, ModPath> = module
                .uses
                .iter()
                .filter_map(|(name, path)| Some((name.clone(), self.absolute(from, path, 0)?)))
                .collect();
            let globs: Vec<ModPath> = module
                .glob_uses
                .iter()
                .filter_map(|path| self.absolute(from, path, 0))
                .collect();
            let module = self.modules.get_mut(from).unwrap();
            module.aliases = aliases;
            module.globs = globs;
        }
        let mut edges: BTreeMap<ModPath, BTreeMap<ModPath, usize>> = BTreeMap::new();
        for (from, module) in &self.modules {
            for (reference, line) in &module.references {
                let target = match reference {
                    Reference::Use { path, glob: true } => {
                        self.absolute(from, path, 0).map(|p| self.module_of(&p))
                    }
                    // A module imported as a namespace is no reference by
                    // itself; the paths through it are.
                    Reference::Use { path, glob: false } => self
                        .absolute(from, path, 0)
                        .filter(|p| !self.modules.contains_key(p))
                        .map(|p| self.resolve(&p, 0)),
                    Reference::Code(path) => {
                        self.absolute(from, path, 0).map(|p| self.resolve(&p, 0))
                    }
                };
                if let Some(to) = target.filter(|to| to != from) {
                    edges
                        .entry(from.clone())
                        .or_default()
                        .entry(to)
                        .or_insert(*line);
                }
            }
        }
        self.edges = edges;
    }

    /// A path as written in module `from`, made absolute: its first
    /// segment is `crate`, `self`, `super`, a child module or a name a `use`
    /// bound; `None` for anything else (std, other crates, local names,
    /// associated items of a type in scope).
    fn absolute(&self, from: &ModPath, path: &[String], depth: usize) -> Option<ModPath> {
        assert!(depth < 32, "a `use` loop in {from:?} at {path:?}");
        let module = &self.modules[from];
        let first = path.first()?.as_str();
        let (mut base, rest) = match first {
            "crate" | "self" | "super" => relative_start(from, path),
            _ if module.children.contains(first) => {
                let mut p = from.clone();
                p.push(first.to_string());
                (p, &path[1..])
            }
            _ => {
                let bound = module.uses.get(first)?;
                // `use x::y as y;` would bind y to itself.
                if bound.len() == 1 && bound[0] == first {
                    return None;
                }
                (self.absolute(from, bound, depth + 1)?, &path[1..])
            }
        };
        base.extend(rest.iter().cloned());
        Some(base)
    }

    /// The deepest module along `path`.
    fn module_of(&self, path: &[String]) -> ModPath {
        let mut m = ModPath::new();
        for seg in path {
            let mut next = m.clone();
            next.push(seg.clone());
            if self.modules.contains_key(&next) {
                m = next;
            } else {
                break;
            }
        }
        m
    }

    /// The module that defines what the absolute `path` names (a module
    /// names itself), following `use` bindings and globs.
    fn resolve(&self, path: &[String], depth: usize) -> ModPath {
        let m = self.module_of(path);
        if m.len() == path.len() {
            return m;
        }
        self.resolve_item(&m, &path[m.len()], depth).unwrap_or(m)
    }

    /// Where item `name` seen from module `m` is defined, if `m` defines it
    /// or brings it in.
    fn resolve_item(&self, m: &ModPath, name: &str, depth: usize) -> Option<ModPath> {
        assert!(depth < 32, "a `use` loop at {m:?}::{name}");
        let module = &self.modules[m];
        if module.defines.contains(name) {
            return Some(m.clone());
        }
        if let Some(target) = module.aliases.get(name) {
            return Some(self.resolve(target, depth + 1));
        }
        module
            .globs
            .iter()
            .filter(|g| self.modules.contains_key(*g))
            .find_map(|g| self.resolve_item(g, name, depth + 1))
    }

    /// Every strongly connected set of two or more modules (Tarjan).
    fn circles(&self) -> Vec<Vec<ModPath>> {
        struct State<'g> {
            graph: &'g Graph,
            index: HashMap<&'g ModPath, usize>,
            low: HashMap<&'g ModPath, usize>,
            stack: Vec<&'g ModPath>,
            on_stack: BTreeSet<&'g ModPath>,
            out: Vec<Vec<ModPath>>,
        }
        fn visit<'g>(s: &mut State<'g>, v: &'g ModPath) {
            let i = s.index.len();
            s.index.insert(v, i);
            s.low.insert(v, i);
            s.stack.push(v);
            s.on_stack.insert(v);
            let graph = s.graph;
            for w in graph.edges.get(v).into_iter().flat_map(|e| e.keys()) {
                if !s.index.contains_key(w) {
                    visit(s, w);
                    let lw = s.low[w];
                    let lv = s.low.get_mut(v).unwrap();
                    *lv = (*lv).min(lw);
                } else if s.on_stack.contains(w) {
                    let iw = s.index[w];
                    let lv = s.low.get_mut(v).unwrap();
                    *lv = (*lv).min(iw);
                }
            }
            if s.low[v] == s.index[v] {
                let mut component = Vec::new();
                loop {
                    let w = s.stack.pop().unwrap();
                    s.on_stack.remove(w);
                    component.push(w.clone());
                    if w == v {
                        break;
                    }
                }
                if component.len() > 1 {
                    component.sort();
                    s.out.push(component);
                }
            }
        }
        let mut s = State {
            graph: self,
            index: HashMap::new(),
            low: HashMap::new(),
            stack: Vec::new(),
            on_stack: BTreeSet::new(),
            out: Vec::new(),
        };
        for v in self.modules.keys() {
            if !s.index.contains_key(v) {
                visit(&mut s, v);
            }
        }
        s.out
    }

    /// The files of a circle and each reference between them.
    fn describe(&self, circle: &[ModPath]) -> String {
        let files: Vec<&str> = circle.iter().map(|m| self.file(m)).collect();
        let mut text = format!("  {}", files.join(", "));
        for from in circle {
            for (to, line) in self.edges.get(from).into_iter().flatten() {
                if circle.contains(to) {
                    let _ = write!(
                        text,
                        "\n    {}:{line} -> {}",
                        self.file(from),
                        self.file(to)
                    );
                }
            }
        }
        text
    }

    /// Whether module file `from` refers to module file `to` (paths
    /// relative to `src/`).
    fn has_edge(&self, from: &str, to: &str) -> bool {
        self.edges
            .iter()
            .any(|(f, targets)| self.file(f) == from && targets.keys().any(|t| self.file(t) == to))
    }
}

/// The module a `crate::`/`self::`/`super::` path starts from, and the
/// rest of the path.
fn relative_start<'p>(from: &ModPath, path: &'p [String]) -> (ModPath, &'p [String]) {
    let mut base = from.clone();
    let mut rest = path;
    match rest.first().map(String::as_str) {
        Some("crate") => {
            base.clear();
            rest = &rest[1..];
        }
        Some("self") => rest = &rest[1..],
        _ => {}
    }
    while rest.first().map(String::as_str) == Some("super") {
        assert!(!base.is_empty(), "`super` above the crate root");
        base.pop();
        rest = &rest[1..];
    }
    (base, rest)
}

// --- reading a file ---------------------------------------------------------

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Ident(String),
    /// `::`
    PathSep,
    Punct(char),
}

/// The tokens of `text` that matter here, with their lines: identifiers,
/// `::` and punctuation; comments, strings, characters and numbers are
/// dropped.
fn tokenize(text: &str) -> Vec<(Tok, usize)> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let (mut i, mut line) = (0, 1);
    let ident_start = |ch: char| ch.is_alphabetic() || ch == '_';
    let ident_char = |ch: char| ch.is_alphanumeric() || ch == '_';
    while i < c.len() {
        let ch = c[i];
        let next = c.get(i + 1).copied();
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && next == Some('/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && next == Some('*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    line += usize::from(c[i] == '\n');
                    i += 1;
                }
            }
        } else if (ch == 'r' || ch == 'b') && raw_string_at(&c, i).is_some() {
            let (hashes, start) = raw_string_at(&c, i).unwrap();
            i = start;
            loop {
                if c[i] == '"' && (1..=hashes).all(|k| c.get(i + k) == Some(&'#')) {
                    i += 1 + hashes;
                    break;
                }
                line += usize::from(c[i] == '\n');
                i += 1;
            }
        } else if ch == '"' || (ch == 'b' && next == Some('"')) {
            i += if ch == 'b' { 2 } else { 1 };
            while c[i] != '"' {
                if c[i] == '\\' {
                    i += 1;
                }
                line += usize::from(c[i] == '\n');
                i += 1;
            }
            i += 1;
        } else if ch == '\'' || (ch == 'b' && next == Some('\'')) {
            let j = if ch == 'b' { i + 1 } else { i };
            if c.get(j + 1) == Some(&'\\') {
                // An escaped character: to the closing quote.
                i = j + 2;
                while c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if c.get(j + 2) == Some(&'\'') {
                i = j + 3;
            } else {
                // A lifetime: the quote alone; the name reads as an
                // identifier, harmlessly.
                i = j + 1;
            }
        } else if ch.is_ascii_digit() {
            while i < c.len()
                && (ident_char(c[i])
                    || (c[i] == '.' && c.get(i + 1).is_some_and(char::is_ascii_digit)))
            {
                i += 1;
            }
        } else if ident_start(ch) {
            let mut start = i;
            if ch == 'r' && next == Some('#') && c.get(i + 2).is_some_and(|&x| ident_start(x)) {
                start = i + 2;
                i += 2;
            }
            while i < c.len() && ident_char(c[i]) {
                i += 1;
            }
            out.push((Tok::Ident(c[start..i].iter().collect()), line));
        } else if ch == ':' && next == Some(':') {
            out.push((Tok::PathSep, line));
            i += 2;
        } else {
            out.push((Tok::Punct(ch), line));
            i += 1;
        }
    }
    out
}

/// At a raw string (`r"`, `r#"`, `br#"`, ...): its number of `#` and the
/// index after its opening quote.
fn raw_string_at(c: &[char], i: usize) -> Option<(usize, usize)> {
    let mut j = i;
    if c[j] == 'b' {
        j += 1;
    }
    if c.get(j) != Some(&'r') {
        return None;
    }
    // Not the end of an identifier (`for"` is not a raw string).
    if i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_') {
        return None;
    }
    j += 1;
    let mut hashes = 0;
    while c.get(j) == Some(&'#') {
        hashes += 1;
        j += 1;
    }
    (c.get(j) == Some(&'"')).then_some((hashes, j + 1))
}

/// Reads one module file.
fn scan(text: &str, file: &Path) -> ModuleFile {
    let toks = tokenize(text);
    let mut m = ModuleFile::default();
    let ident = |k: usize| match toks.get(k) {
        Some((Tok::Ident(s), _)) => Some(s.as_str()),
        _ => None,
    };
    let punct = |k: usize, p: char| matches!(toks.get(k), Some((Tok::Punct(q), _)) if *q == p);
    let mut depth = 0usize; // brace depth
    let mut skip_next_item = false;
    let mut k = 0;
    while k < toks.len() {
        let line = toks[k].1;
        // Attributes: `#[cfg(test)]` drops the item it is on.
        if punct(k, '#') && (punct(k + 1, '[') || (punct(k + 1, '!') && punct(k + 2, '['))) {
            let open = if punct(k + 1, '[') { k + 1 } else { k + 2 };
            let close = matching(&toks, open);
            let inner: Vec<&Tok> = toks[open + 1..close].iter().map(|(t, _)| t).collect();
            if inner
                == [
                    &Tok::Ident("cfg".into()),
                    &Tok::Punct('('),
                    &Tok::Ident("test".into()),
                    &Tok::Punct(')'),
                ]
            {
                skip_next_item = true;
            }
            assert!(
                !matches!(inner.first(), Some(Tok::Ident(a)) if a == "path"),
                "{}: #[path] is not supported",
                file.display()
            );
            k = close + 1;
            continue;
        }
        if skip_next_item {
            k = end_of_item(&toks, k);
            skip_next_item = false;
            continue;
        }
        match &toks[k].0 {
            Tok::Punct('{') => depth += 1,
            Tok::Punct('}') => depth -= 1,
            Tok::Ident(w) if w == "mod" => {
                if let Some(name) = ident(k + 1) {
                    assert!(
                        punct(k + 2, ';'),
                        "{}:{line}: inline `mod {name}` is not supported",
                        file.display()
                    );
                    m.children.insert(name.to_string());
                    k += 3;
                    continue;
                }
            }
            Tok::Ident(w) if w == "use" => {
                let end = (k..toks.len()).find(|&j| punct(j, ';')).unwrap();
                let mut trees = Vec::new();
                use_tree(&toks[k + 1..end], Vec::new(), &mut trees);
                for (path, binding) in trees {
                    let glob = matches!(binding, Binding::Glob);
                    match binding {
                        Binding::Glob => m.glob_uses.push(path.clone()),
                        Binding::Name(name) => {
                            m.uses.insert(name, path.clone());
                        }
                    }
                    m.references.push((Reference::Use { path, glob }, line));
                }
                k = end + 1;
                continue;
            }
            Tok::Ident(w)
                if depth == 0
                    && [
                        "fn", "struct", "enum", "union", "trait", "type", "const", "static",
                    ]
                    .contains(&w.as_str()) =>
            {
                if let Some(name) = ident(k + 1) {
                    if !["fn", "mut"].contains(&name) {
                        m.defines.insert(name.to_string());
                    }
                }
                if w == "static" && ident(k + 1) == Some("mut") {
                    if let Some(name) = ident(k + 2) {
                        m.defines.insert(name.to_string());
                    }
                }
            }
            Tok::Ident(w) if w == "macro_rules" && punct(k + 1, '!') => {
                if let Some(name) = ident(k + 2) {
                    m.defines.insert(name.to_string());
                }
            }
            Tok::Ident(_) => {
                // A path in code: `a::b::c` not preceded by `::` or `.`.
                let after_sep = k > 0 && matches!(toks[k - 1].0, Tok::PathSep | Tok::Punct('.'));
                if !after_sep {
                    let mut path = Vec::new();
                    let mut j = k;
                    while let Some(seg) = ident(j) {
                        path.push(seg.to_string());
                        if toks.get(j + 1).map(|t| &t.0) == Some(&Tok::PathSep) {
                            j += 2;
                        } else {
                            break;
                        }
                    }
                    if path.len() >= 2 {
                        m.references.push((Reference::Code(path), line));
                    }
                }
            }
            _ => {}
        }
        k += 1;
    }
    m
}

/// The index of the bracket that closes the one at `open`.
fn matching(toks: &[(Tok, usize)], open: usize) -> usize {
    let mut depth = 0i32;
    for (j, (t, _)) in toks.iter().enumerate().skip(open) {
        match t {
            Tok::Punct('(' | '[' | '{') => depth += 1,
            Tok::Punct(')' | ']' | '}') => {
                depth -= 1;
                if depth == 0 {
                    return j;
                }
            }
            _ => {}
        }
    }
    panic!("unbalanced brackets");
}

/// The index after the item starting at `k`: after its `;`, or after the
/// block that ends it.
fn end_of_item(toks: &[(Tok, usize)], k: usize) -> usize {
    let mut j = k;
    while j < toks.len() {
        match toks[j].0 {
            Tok::Punct(';') => return j + 1,
            Tok::Punct('{') => return matching(toks, j) + 1,
            Tok::Punct('(' | '[') => j = matching(toks, j) + 1,
            _ => j += 1,
        }
    }
    j
}

/// What one leaf of a `use` tree binds.
enum Binding {
    Name(String),
    Glob,
}

/// The leaves of a `use` tree (the tokens between `use` and `;`, with
/// `prefix` before them): each full path and what it binds.
fn use_tree(toks: &[(Tok, usize)], prefix: Vec<String>, out: &mut Vec<(Vec<String>, Binding)>) {
    let mut path = prefix;
    let mut k = 0;
    // `pub use`, `pub(crate) use` were consumed before `use`; a leading
    // `::` is an external crate.
    if toks.first().map(|t| &t.0) == Some(&Tok::PathSep) {
        return;
    }
    while k < toks.len() {
        match &toks[k].0 {
            Tok::Ident(s) if s == "as" => {
                if let Some((Tok::Ident(name), _)) = toks.get(k + 1) {
                    if name != "_" {
                        out.push((path.clone(), Binding::Name(name.clone())));
                    }
                }
                return;
            }
            Tok::Ident(s) => {
                path.push(s.clone());
                k += 1;
            }
            Tok::PathSep => k += 1,
            Tok::Punct('*') => {
                out.push((path, Binding::Glob));
                return;
            }
            Tok::Punct('{') => {
                let close = matching(toks, k);
                // Split the group at its top-level commas.
                let mut start = k + 1;
                let mut depth = 0;
                for j in k + 1..=close {
                    match toks[j].0 {
                        Tok::Punct('{') => depth += 1,
                        Tok::Punct('}') if depth > 0 => depth -= 1,
                        Tok::Punct(',') | Tok::Punct('}') if depth == 0 => {
                            let part = &toks[start..j];
                            if part.first().map(|t| &t.0) == Some(&Tok::Ident("self".into()))
                                && part.len() == 1
                            {
                                if let Some(last) = path.last() {
                                    out.push((path.clone(), Binding::Name(last.clone())));
                                }
                            } else if !part.is_empty() {
                                use_tree(part, path.clone(), out);
                            }
                            start = j + 1;
                        }
                        _ => {}
                    }
                }
                return;
            }
            _ => k += 1,
        }
    }
    if let Some(last) = path.last().cloned() {
        out.push((path, Binding::Name(last)));
    }
}

// --- the checker checked ------------------------------------------------------

/// Writes a crate of `(file, text)` into a temporary `src/` and reads it.
fn made_up(files: &[(&str, &str)]) -> (tempfile::TempDir, Graph) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        let path = dir.path().join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    let graph = Graph::of_crate(dir.path());
    (dir, graph)
}

#[test]
fn the_checker_finds_a_circle_through_use_code_paths_and_re_exports() {
    let (_dir, graph) = made_up(&[
        (
            "lib.rs",
            "mod a;\nmod b;\nmod c;\npub use a::A as Aye;\n/// crate::b::B in a comment\n",
        ),
        // a reaches b through a use group.
        ("a.rs", "use crate::b::{self, B};\npub struct A;\n"),
        // b reaches c through a path in code.
        (
            "b.rs",
            "pub struct B;\nfn g() {\n    let _ = super::c::make();\n}\n",
        ),
        // c reaches a through lib.rs's re-export of a's item.
        (
            "c.rs",
            "pub fn make() {}\nfn h() -> crate::Aye {\n    todo!()\n}\n",
        ),
    ]);
    assert!(graph.has_edge("a.rs", "b.rs"));
    assert!(graph.has_edge("b.rs", "c.rs"));
    assert!(graph.has_edge("c.rs", "a.rs"), "crate::Aye is a::A");
    assert!(!graph.has_edge("c.rs", "lib.rs"));
    assert!(graph.has_edge("lib.rs", "a.rs"), "pub use a::A");
    assert!(
        !graph.has_edge("lib.rs", "b.rs"),
        "a comment is no reference"
    );
    let circles = graph.circles();
    assert_eq!(circles.len(), 1);
    let files: Vec<&str> = circles[0].iter().map(|m| graph.file(m)).collect();
    assert_eq!(files, ["a.rs", "b.rs", "c.rs"]);
    let text = graph.describe(&circles[0]);
    assert!(text.contains("b.rs:3 -> c.rs"), "{text}");
    assert!(text.contains("c.rs:2 -> a.rs"), "{text}");
}

#[test]
fn tests_strings_namespaces_and_re_exports_are_no_circle() {
    let (_dir, graph) = made_up(&[
        (
            "lib.rs",
            "mod doc;\nmod read;\npub use doc::*;\npub use read::load;\n",
        ),
        // doc refers to read in a string, a raw string, a char and a test.
        (
            "doc.rs",
            "pub struct Document;\nconst S: &str = \"crate::read::load\";\nconst R: &str = r#\"crate::read::load\"#;\nconst C: char = '\"';\n#[cfg(test)]\nmod tests {\n    use crate::read::load;\n}\n",
        ),
        // read uses doc through lib.rs's glob re-export: an edge to doc.rs,
        // not to lib.rs; and names the folder `tables` as a namespace.
        (
            "read.rs",
            "mod tables;\nuse self::tables;\nuse crate::Document;\npub fn load() -> Document { tables::x::f(); Document }\n",
        ),
        ("read/tables.rs", "pub mod x;\n"),
        ("read/tables/x.rs", "pub fn f() {}\nfn g() { let _ = super::super::super::Document; }\n"),
    ]);
    assert!(
        graph.has_edge("read.rs", "doc.rs"),
        "through `pub use doc::*`"
    );
    assert!(!graph.has_edge("read.rs", "lib.rs"));
    assert!(
        graph.has_edge("read.rs", "read/tables/x.rs"),
        "tables::x::f()"
    );
    assert!(!graph.has_edge("read.rs", "read/tables.rs"), "a namespace");
    assert!(graph.has_edge("read/tables/x.rs", "doc.rs"));
    assert!(!graph.has_edge("doc.rs", "read.rs"), "strings and tests");
    assert!(graph.circles().is_empty(), "{:?}", graph.circles());
}

/// The reader sees the real crates: references that exist are found.
#[test]
fn the_checker_reads_the_real_crates() {
    let render = Graph::of_crate(&workspace().join("render/src"));
    assert!(render.has_edge("render.rs", "visible.rs"));
    assert!(render.has_edge("visible.rs", "window.rs"));
    assert!(render.has_edge("output.rs", "render.rs"));
    assert!(
        render.has_edge("mesh/mod.rs", "mesh/obj.rs"),
        "obj::load(path)"
    );
    // `super::MeshError` in obj.rs is mesh/mod.rs's re-export of file.rs's.
    assert!(render.has_edge("mesh/obj.rs", "mesh/file.rs"));
    assert!(!render.has_edge("mesh/obj.rs", "mesh/mod.rs"));
    assert!(!render.has_edge("visible.rs", "render.rs"));
    let rig = Graph::of_crate(&workspace().join("rig/src"));
    assert!(rig.has_edge("tables/light.rs", "reader.rs"));
    assert!(rig.has_edge("tables/light.rs", "document.rs"));
    assert!(rig.has_edge("lib.rs", "load.rs"));
    assert!(
        rig.has_edge("load.rs", "tables/light.rs"),
        "tables::light::SPEC"
    );
    assert!(rig.modules.len() >= 19, "{}", rig.modules.len());
}
