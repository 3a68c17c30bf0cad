//! The table of keys: every key of every kind of table, with the paper's
//! grouping, its type and range, its default, its unit and one line of
//! documentation.
//!
//! This is the one source of what a key is. The reader takes each key's
//! range and default from here (a table reader asks for `"falloff"` and
//! gets the bounds and the default of this table's row), the unknown-key
//! errors and their "did you mean" come from these names, and `lightrig
//! live` builds its panels from the same rows, so a key added or changed
//! here is added or changed everywhere. `docs/rig-format.md` lists the
//! same keys; a test checks that the two agree (names, groups and
//! defaults).
//!
//! # Defaults
//! [`KeyInfo::default`] is the value a table has when the key is absent,
//! written as the file would write it (degrees for angles). `None` means
//! that absent is "off" or "unset" (no `cuton`, no `ray_direction`), that
//! the key is required ([`KeyInfo::required`]), or that the default
//! depends on another key; [`KeyInfo::doc`] then says what it is (a
//! shadow's `bias` is 0.02 for a map and 0.001 ray-traced, a light's
//! `left_edge` is its `width_edge`, `max_intensity` is twice the
//! intensity). The defaults of the light equal the `lightrig` crate's
//! (`LightDesc::default()`); tests check it.
//!
//! # Groups
//! The keys of `[[light]]` are grouped by the paper's sections, as
//! `docs/rig-format.md` heads them: [`Group::Identity`] (`name`),
//! [`Group::Selection`] (2.1), [`Group::Placement`], [`Group::Shape`] and
//! [`Group::Cut`] (2.2), [`Group::Dropoff`] (2.5), [`Group::Direction`]
//! (2.6), [`Group::Properties`] (2.7), [`Group::Blockers`] and
//! [`Group::Shadows`] (2.3), [`Group::Textures`] (2.4) and [`Group::Fog`]
//! (footnote 2). Other tables use [`Group::Identity`] for `name`,
//! [`Group::Placement`] for where the thing sits (a blocker's `center`,
//! `normal`, `up`, `origin` and `direction`; a shadow's or texture's frame
//! keys), [`Group::Shape`] for a blocker's superellipse, and
//! [`Group::Other`] for the rest.
//!
//! # JSON
//! Every type serializes with serde. A [`KeyInfo`] is an object:
//!
//! ```json
//! { "name": "falloff", "group": "dropoff",
//!   "kind": { "type": "number", "min": 0.0, "min_inclusive": true,
//!             "max": null, "max_inclusive": true },
//!   "default": 0.0, "required": false, "unit": "",
//!   "doc": "distance-falloff exponent alpha >= 0; 0 = none" }
//! ```
//!
//! - `group` is the [`Group`] in snake case (`"identity"`, `"cut"`, ...).
//! - `kind` is an object with a `"type"` in snake case and the variant's
//!   fields: `{"type": "number", "min", "min_inclusive", "max",
//!   "max_inclusive"}` (an infinite end is `null`: no bound on that side),
//!   `{"type": "integer", "min", "max"}`, `{"type": "word", "words":
//!   ["radial", "parallel"]}`, `{"type": "names", "table": "blocker"}`,
//!   and `{"type": "bool"}`, `"color"`, `"vec2"`, `"vec3"`, `"globs"`,
//!   `"text"`, `"transform"`, `"path"`, `"toml"` with no other field.
//! - `default` is the value as it would be written in the file, as JSON
//!   (`0.5`, `true`, `[1.0, 1.0, 1.0]`, `"smoothstep"`, `["*"]`), or
//!   `null`.
//!
//! # Example
//! ```
//! use lightrig_rig::keys::{DefaultValue, Group, KeyKind};
//!
//! let light = lightrig_rig::table_keys("light").unwrap();
//! let falloff = light.iter().find(|k| k.name == "falloff").unwrap();
//! assert!(matches!(falloff.group, Group::Dropoff));
//! assert!(matches!(falloff.kind, KeyKind::Number { min: 0.0, min_inclusive: true, .. }));
//! assert!(matches!(falloff.default, Some(DefaultValue::Number(0.0))));
//!
//! let rays = lightrig_rig::key_info("light", "rays").unwrap();
//! assert!(matches!(rays.kind, KeyKind::Word(&["radial", "parallel"])));
//! assert_eq!(rays.default.unwrap().to_toml(), "\"radial\"");
//! assert!(lightrig_rig::table_keys("lamp").is_none());
//! ```

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

/// One key of a table: what the file calls it, what it means and what it
/// accepts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct KeyInfo {
    /// The key as written in a `.rig` file, e.g. `"width_edge"`.
    pub name: &'static str,
    /// The paper's grouping (module doc, "Groups").
    pub group: Group,
    /// Its type and range.
    pub kind: KeyKind,
    /// The value used when the key is absent, as the file writes it;
    /// `None` when absent means "off" or "unset", the key is required, or
    /// the default depends on other keys ([`KeyInfo::doc`] says).
    pub default: Option<DefaultValue>,
    /// Whether every table of its kind must set it (`name`, a blocker's
    /// `center`, a texture's `kind`, ...). Keys required only in some
    /// cases (a cookie's `file`) say so in [`KeyInfo::doc`].
    pub required: bool,
    /// The unit of the value, `""` when it has none: `"degrees"`, `"world
    /// units"`, `"pixels"`, ... (a range error names the unit when it is
    /// degrees).
    pub unit: &'static str,
    /// One line, as `docs/rig-format.md` says it.
    pub doc: &'static str,
}

/// The paper's grouping of a light's keys (module doc, "Groups").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Group {
    /// The table's `name`.
    Identity,
    /// Which objects a light lights and whether it is on (section 2.1).
    Selection,
    /// Where the light (or the thing) sits and looks.
    Placement,
    /// The light's cross-section, a superellipse (section 2.2).
    Shape,
    /// Cuton and cutoff along the axis (section 2.2).
    Cut,
    /// Beam distribution and distance falloff (section 2.5).
    Dropoff,
    /// Radial or parallel rays (section 2.6).
    Direction,
    /// Intensity, color and the other properties (section 2.7).
    Properties,
    /// The shadows the light names (section 2.3).
    Shadows,
    /// The textures the light projects (section 2.4).
    Textures,
    /// The blockers the light names (section 2.3).
    Blockers,
    /// Fog and surfaces (footnote 2).
    Fog,
    /// Any key of a table other than `[[light]]` that is not its name, its
    /// placement or a blocker's shape.
    Other,
}

/// What a key accepts. Any number or vector may also be animated (keys
/// per frame) where its table allows it; see `docs/rig-format.md`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum KeyKind {
    /// A finite number from `min` to `max`, each end included or not; an
    /// infinite end is no bound on that side.
    Number {
        /// The lower end (may be `-inf`).
        min: f64,
        /// Whether `min` itself is allowed.
        min_inclusive: bool,
        /// The upper end (may be `inf`).
        max: f64,
        /// Whether `max` itself is allowed.
        max_inclusive: bool,
    },
    /// An integer in `min..=max`.
    Integer {
        /// The smallest allowed.
        min: i64,
        /// The largest allowed.
        max: i64,
    },
    /// `true` or `false`.
    Bool,
    /// `[r, g, b]`, linear RGB, each >= 0.
    Color,
    /// `[x, y]` of finite numbers (a `scale` also takes one number).
    Vec2,
    /// `[x, y, z]` of finite numbers (a `scale` also takes one number).
    Vec3,
    /// One of these words (a string).
    Word(&'static [&'static str]),
    /// The names of tables of this kind (`"blocker"`), one string or an
    /// array of strings.
    Names {
        /// The table kind named, e.g. `"blocker"`.
        table: &'static str,
    },
    /// Glob patterns of object or light names, one string or an array.
    Globs,
    /// A string (a name, a channel name).
    Text,
    /// A 4 × 4 row-major `world_from_local` matrix.
    Transform,
    /// A file name, relative to the `.rig` file that writes it.
    Path,
    /// A value of a shape of its own that [`KeyInfo::doc`] describes (a
    /// frame range, a table of light ids): edited as TOML text.
    Toml,
}

/// A key's default, as the file would write it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum DefaultValue {
    /// A number.
    Number(f64),
    /// An integer.
    Integer(i64),
    /// A boolean.
    Bool(bool),
    /// A color `[r, g, b]`.
    Color([f32; 3]),
    /// `[x, y]`.
    Vec2([f32; 2]),
    /// `[x, y, z]`.
    Vec3([f32; 3]),
    /// One of the key's words.
    Word(&'static str),
    /// A string.
    Text(&'static str),
    /// Names or globs.
    Names(&'static [&'static str]),
}

impl DefaultValue {
    /// The value as TOML source text, as a `.rig` file would write it:
    /// `0.5`, `1`, `true`, `[1, 0.8, 0.6]`, `"radial"`, `["*"]`.
    #[must_use]
    pub fn to_toml(&self) -> String {
        fn list<T: std::fmt::Display>(items: &[T]) -> String {
            let items: Vec<String> = items.iter().map(ToString::to_string).collect();
            format!("[{}]", items.join(", "))
        }
        match self {
            DefaultValue::Number(x) => x.to_string(),
            DefaultValue::Integer(i) => i.to_string(),
            DefaultValue::Bool(b) => b.to_string(),
            DefaultValue::Color(v) | DefaultValue::Vec3(v) => list(v),
            DefaultValue::Vec2(v) => list(v),
            DefaultValue::Word(w) | DefaultValue::Text(w) => format!("{w:?}"),
            DefaultValue::Names(names) => {
                let quoted: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
                list(&quoted)
            }
        }
    }
}

impl KeyInfo {
    /// [`KeyInfo::default`] as TOML source text ([`DefaultValue::to_toml`]).
    #[must_use]
    pub fn default_toml(&self) -> Option<String> {
        self.default.map(|d| d.to_toml())
    }
}

/// `x` when finite, else `None` (JSON `null`: no bound).
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

impl Serialize for KeyKind {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut m = serializer.serialize_map(None)?;
        let name = match self {
            KeyKind::Number { .. } => "number",
            KeyKind::Integer { .. } => "integer",
            KeyKind::Bool => "bool",
            KeyKind::Color => "color",
            KeyKind::Vec2 => "vec2",
            KeyKind::Vec3 => "vec3",
            KeyKind::Word(_) => "word",
            KeyKind::Names { .. } => "names",
            KeyKind::Globs => "globs",
            KeyKind::Text => "text",
            KeyKind::Transform => "transform",
            KeyKind::Path => "path",
            KeyKind::Toml => "toml",
        };
        m.serialize_entry("type", name)?;
        match *self {
            KeyKind::Number {
                min,
                min_inclusive,
                max,
                max_inclusive,
            } => {
                m.serialize_entry("min", &finite(min))?;
                m.serialize_entry("min_inclusive", &min_inclusive)?;
                m.serialize_entry("max", &finite(max))?;
                m.serialize_entry("max_inclusive", &max_inclusive)?;
            }
            KeyKind::Integer { min, max } => {
                m.serialize_entry("min", &min)?;
                m.serialize_entry("max", &max)?;
            }
            KeyKind::Word(words) => m.serialize_entry("words", words)?,
            KeyKind::Names { table } => m.serialize_entry("table", table)?,
            _ => {}
        }
        m.end()
    }
}

// ---- Building the rows (crate-private) ----

/// Any finite number.
pub(crate) const ANY: KeyKind = range(f64::NEG_INFINITY, true, f64::INFINITY, true);
/// `>= 0`.
pub(crate) const NON_NEG: KeyKind = range(0.0, true, f64::INFINITY, true);
/// `> 0`.
pub(crate) const POSITIVE: KeyKind = range(0.0, false, f64::INFINITY, true);
/// `[0, 1]`.
pub(crate) const UNIT: KeyKind = range(0.0, true, 1.0, true);

/// A number from `min` to `max`, each end included or not.
pub(crate) const fn range(min: f64, min_inclusive: bool, max: f64, max_inclusive: bool) -> KeyKind {
    KeyKind::Number {
        min,
        min_inclusive,
        max,
        max_inclusive,
    }
}

/// An integer in `min..=max`.
pub(crate) const fn int(min: i64, max: i64) -> KeyKind {
    KeyKind::Integer { min, max }
}

/// A row of a table of keys.
pub(crate) const fn key(
    name: &'static str,
    group: Group,
    kind: KeyKind,
    default: Option<DefaultValue>,
    unit: &'static str,
    doc: &'static str,
) -> KeyInfo {
    KeyInfo {
        name,
        group,
        kind,
        default,
        required: false,
        unit,
        doc,
    }
}

/// A row of a key that every table of its kind must set.
pub(crate) const fn required(
    name: &'static str,
    group: Group,
    kind: KeyKind,
    unit: &'static str,
    doc: &'static str,
) -> KeyInfo {
    KeyInfo {
        required: true,
        ..key(name, group, kind, None, unit, doc)
    }
}

/// The `name` row of a named table.
pub(crate) const fn name_key(doc: &'static str) -> KeyInfo {
    required("name", Group::Identity, KeyKind::Text, "", doc)
}

/// The words of a reader's choices, in order.
pub(crate) const fn words<T, const N: usize>(
    choices: &[(&'static str, T); N],
) -> [&'static str; N] {
    let mut out = [""; N];
    let mut i = 0;
    while i < N {
        out[i] = choices[i].0;
        i += 1;
    }
    out
}

/// The names of `rows`, in order.
pub(crate) const fn names_of<const N: usize>(rows: &[KeyInfo; N]) -> [&'static str; N] {
    let mut out = [""; N];
    let mut i = 0;
    while i < N {
        out[i] = rows[i].name;
        i += 1;
    }
    out
}

/// The rows of `parts`, one after the other (tables that share rows: the
/// frame keys of `[[shadow]]` and `[[texture]]`). Fails to compile unless
/// they are `N` rows.
pub(crate) const fn join<const N: usize>(parts: &[&[KeyInfo]]) -> [KeyInfo; N] {
    const EMPTY: KeyInfo = key("", Group::Other, KeyKind::Toml, None, "", "");
    let mut out = [EMPTY; N];
    let mut n = 0;
    let mut p = 0;
    while p < parts.len() {
        let part = parts[p];
        let mut i = 0;
        while i < part.len() {
            out[n] = part[i];
            n += 1;
            i += 1;
        }
        p += 1;
    }
    assert!(n == N, "join: the parts are not N rows");
    out
}

/// Shorthands for defaults.
pub(crate) mod default;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::key_info;

    /// Every default has its key's type, lies in its range and is one of
    /// its words; names are unique per table; `name` is the first key of
    /// every named table and required.
    #[test]
    fn every_default_fits_its_kind() {
        for (table, named, keys) in crate::table_kinds() {
            let mut seen = std::collections::HashSet::new();
            for k in keys {
                assert!(seen.insert(k.name), "{table}: `{}` twice", k.name);
                assert!(!k.doc.is_empty(), "{table}.{} has no doc", k.name);
                assert!(
                    !(k.required && k.default.is_some()),
                    "{table}.{}: required with a default",
                    k.name
                );
                let Some(d) = k.default else { continue };
                let fits = match (k.kind, d) {
                    (
                        KeyKind::Number {
                            min,
                            min_inclusive,
                            max,
                            max_inclusive,
                        },
                        DefaultValue::Number(x),
                    ) => {
                        (x > min || (min_inclusive && x == min))
                            && (x < max || (max_inclusive && x == max))
                    }
                    (KeyKind::Integer { min, max }, DefaultValue::Integer(i)) => {
                        (min..=max).contains(&i)
                    }
                    (KeyKind::Bool, DefaultValue::Bool(_))
                    | (KeyKind::Vec2, DefaultValue::Vec2(_))
                    | (KeyKind::Vec3, DefaultValue::Vec3(_))
                    | (KeyKind::Text, DefaultValue::Text(_))
                    | (KeyKind::Globs, DefaultValue::Names(_))
                    | (KeyKind::Names { .. }, DefaultValue::Names(&[])) => true,
                    (KeyKind::Color, DefaultValue::Color(c)) => c.iter().all(|x| *x >= 0.0),
                    (KeyKind::Word(words), DefaultValue::Word(w)) => words.contains(&w),
                    _ => false,
                };
                assert!(fits, "{table}.{}: default {d:?} for {:?}", k.name, k.kind);
            }
            if named {
                assert_eq!(keys[0].name, "name", "{table}");
                assert!(keys[0].required, "{table}");
            }
        }
    }

    #[test]
    fn json_shape_is_as_documented() {
        let falloff = key_info("light", "falloff").unwrap();
        let json = serde_json::to_value(falloff).unwrap();
        assert_eq!(
            json,
            serde_json::json!({
                "name": "falloff", "group": "dropoff",
                "kind": { "type": "number", "min": 0.0, "min_inclusive": true,
                          "max": null, "max_inclusive": true },
                "default": 0.0, "required": false, "unit": "",
                "doc": falloff.doc,
            })
        );
        let j = |table, key| serde_json::to_value(key_info(table, key).unwrap()).unwrap();
        assert_eq!(
            j("light", "rays")["kind"],
            serde_json::json!({"type": "word", "words": ["radial", "parallel"]})
        );
        assert_eq!(j("light", "rays")["default"], "radial");
        assert_eq!(
            j("light", "blockers")["kind"],
            serde_json::json!({"type": "names", "table": "blocker"})
        );
        assert_eq!(j("light", "blockers")["default"], serde_json::json!([]));
        assert_eq!(j("light", "include")["default"], serde_json::json!(["*"]));
        assert_eq!(
            j("light", "color")["default"],
            serde_json::json!([1.0, 1.0, 1.0])
        );
        assert_eq!(
            j("light", "color")["kind"],
            serde_json::json!({"type": "color"})
        );
        assert_eq!(j("light", "enabled")["default"], true);
        assert_eq!(j("light", "cuton")["default"], serde_json::Value::Null);
        assert_eq!(
            j("shadow", "resolution")["kind"],
            serde_json::json!({"type": "integer", "min": 1, "max": 16384})
        );
        assert_eq!(j("shadow", "resolution")["default"], 1024);
        assert_eq!(
            j("light", "angle")["kind"],
            serde_json::json!({"type": "number", "min": 0.0, "min_inclusive": false,
                               "max": 90.0, "max_inclusive": false})
        );
        assert_eq!(j("light", "name")["required"], true);
    }

    #[test]
    fn defaults_print_as_toml() {
        let t = |table, key| key_info(table, key).unwrap().default_toml().unwrap();
        assert_eq!(t("light", "width_edge"), "0.1");
        assert_eq!(t("light", "id"), "0");
        assert_eq!(t("light", "color"), "[1, 1, 1]");
        assert_eq!(t("light", "shear"), "[0, 0]");
        assert_eq!(t("light", "include"), "[\"*\"]");
        assert_eq!(t("light", "exclude"), "[]");
        assert_eq!(t("light", "fog"), "true");
        assert_eq!(t("texture", "channel"), "\"luminance\"");
        assert_eq!(t("material", "color"), "[0.8, 0.8, 0.8]");
        // Every default parses back as the TOML it claims to be.
        for (table, _, keys) in crate::table_kinds() {
            for k in keys {
                if let Some(text) = k.default_toml() {
                    let doc = format!("x = {text}");
                    assert!(
                        doc.parse::<toml::Table>().is_ok(),
                        "{table}.{}: {text}",
                        k.name
                    );
                }
            }
        }
    }
}
