//! The messages between the page and the server, and their validation.
//!
//! The page sends JSON text messages, each an object with a `type`:
//!
//! | `type` | fields | does |
//! |---|---|---|
//! | `edit` | `edits`: `[{table, name, key, value}]`, `group` (optional) | applies the edits in order, all or none; `value` is TOML source text (`"0.3"`, `"[1, 0.5, 0]"`), `null` removes the key; consecutive edits of one `group` (a slider drag) are one undo step |
//! | `undo`, `redo` | | steps through the edit history |
//! | `save` | | writes the edits to the `.rig` files |
//! | `probe` | `x`, `y` (pixels from the top left), or neither to stop | the light meter at that pixel, sent again after every update |
//! | `outline` | `light` (a name, or `null` for none) | draws that light's outline over the image |
//! | `view` | `layer` (a light's name or `null`), `solo` (names), `exposure` (stops) | what the image shows (view only) |
//!
//! Anything else — not JSON, not an object, an unknown `type` or field, a
//! field of the wrong type, too long, too many edits, a value that is not
//! TOML, a key that is not a key — is answered with an `error` message and
//! changes nothing.

use crate::doc::Edit;
use crate::view::View;
use serde::Deserialize;
use serde_json::{json, Value};

/// Largest message the server reads, in bytes.
pub const MAX_MESSAGE_BYTES: usize = 1 << 20;
/// Most edits in one message.
pub const MAX_EDITS: usize = 256;
/// Longest string field (a name, key or value), in bytes.
pub const MAX_FIELD_BYTES: usize = 64 << 10;
/// Most lights in a `solo` list.
pub const MAX_SOLO: usize = 4096;

/// The table kinds an edit may name.
pub const TABLES: [&str; 8] = [
    "light", "blocker", "shadow", "texture", "camera", "fog", "object", "material",
];

/// The kinds that are single tables (edits name no table).
const SINGLE: [&str; 2] = ["camera", "fog"];

/// A message from the page, validated.
#[derive(Clone, Debug, PartialEq)]
pub enum ClientMessage {
    /// Apply these edits, in order, all or none.
    Edit {
        /// The edits.
        edits: Vec<Edit>,
        /// Consecutive edits with the same group replace each other in
        /// the history (one undo step for a slider drag).
        group: Option<String>,
    },
    /// Undo the last edit.
    Undo,
    /// Redo the last undone edit.
    Redo,
    /// Save the edits to the files.
    Save,
    /// Meter this pixel (after every update), or stop.
    Probe(Option<(u32, u32)>),
    /// Draw this light's outline, or none.
    Outline(Option<String>),
    /// Show the frame this way.
    View(View),
}

/// Why a message was refused: one line for the page.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Invalid {
    /// What was wrong.
    pub message: String,
    /// The key of the edit at fault, if any.
    pub key: Option<String>,
}

impl Invalid {
    fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            key: None,
        }
    }

    /// The `error` message the page receives.
    #[must_use]
    pub fn to_json(&self) -> String {
        json!({
            "type": "error",
            "source": "message",
            "file": Value::Null,
            "line": Value::Null,
            "column": Value::Null,
            "key": self.key,
            "message": self.message,
        })
        .to_string()
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EditMessage {
    #[serde(rename = "type")]
    _type: String,
    edits: Vec<EditField>,
    #[serde(default)]
    group: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EditField {
    table: String,
    #[serde(default)]
    name: Option<String>,
    key: String,
    value: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Bare {
    #[serde(rename = "type")]
    _type: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ProbeMessage {
    #[serde(rename = "type")]
    _type: String,
    #[serde(default)]
    x: Option<u32>,
    #[serde(default)]
    y: Option<u32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OutlineMessage {
    #[serde(rename = "type")]
    _type: String,
    light: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ViewMessage {
    #[serde(rename = "type")]
    _type: String,
    #[serde(default)]
    layer: Option<String>,
    #[serde(default)]
    solo: Vec<String>,
    #[serde(default)]
    exposure: f32,
}

fn fields<T: serde::de::DeserializeOwned>(v: Value, what: &str) -> Result<T, Invalid> {
    serde_json::from_value(v).map_err(|e| Invalid::new(format!("a `{what}` message: {e}")))
}

fn check_len(s: &str, what: &str) -> Result<(), Invalid> {
    if s.len() > MAX_FIELD_BYTES {
        return Err(Invalid::new(format!(
            "{what} is {} bytes long, more than {MAX_FIELD_BYTES}",
            s.len()
        )));
    }
    Ok(())
}

fn is_key(s: &str) -> bool {
    !s.is_empty()
        && s.len() <= 64
        && s.bytes()
            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
}

fn edit(e: EditField) -> Result<Edit, Invalid> {
    let with_key = |m: String| Invalid {
        message: m,
        key: Some(e.key.clone()),
    };
    if !TABLES.contains(&e.table.as_str()) {
        return Err(with_key(format!(
            "`{}` is not a table an edit can change (one of: {})",
            e.table,
            TABLES.join(", ")
        )));
    }
    if !is_key(&e.key) {
        return Err(Invalid::new(format!(
            "`{}` is not a key (lowercase letters, digits and `_`)",
            e.key.chars().take(64).collect::<String>()
        )));
    }
    if e.key == "name" {
        return Err(with_key(
            "a table's `name` cannot be edited here (lights, shadows and textures refer to it)"
                .into(),
        ));
    }
    let single = SINGLE.contains(&e.table.as_str());
    match (&e.name, single) {
        (Some(_), true) => {
            return Err(with_key(format!(
                "[{}] is a single table: give no `name`",
                e.table
            )))
        }
        (None, false) => {
            return Err(with_key(format!(
                "an edit of [[{}]] needs the table's `name`",
                e.table
            )))
        }
        (Some(n), false) => check_len(n, "the name")?,
        (None, true) => {}
    }
    if let Some(v) = &e.value {
        check_len(v, "the value").map_err(|i| with_key(i.message))?;
        if let Err(err) = v.parse::<toml_edit::Value>() {
            let why = err.to_string();
            let why = why
                .lines()
                .rev()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("")
                .trim();
            return Err(with_key(format!(
                "`{}` is not a TOML value: {why}",
                shorten(v)
            )));
        }
    }
    Ok(Edit {
        table: e.table,
        name: e.name,
        key: e.key,
        value: e.value,
    })
}

fn shorten(s: &str) -> String {
    let t: String = s.chars().take(40).collect();
    if t.len() < s.len() {
        format!("{t}…")
    } else {
        t
    }
}

/// Reads one text message from the page.
///
/// # Errors
/// [`Invalid`] for anything but a well-formed message (see the [module
/// docs](self)).
pub fn parse(text: &str) -> Result<ClientMessage, Invalid> {
    if text.len() > MAX_MESSAGE_BYTES {
        return Err(Invalid::new(format!(
            "the message is {} bytes long, more than {MAX_MESSAGE_BYTES}",
            text.len()
        )));
    }
    let v: Value =
        serde_json::from_str(text).map_err(|e| Invalid::new(format!("not JSON: {e}")))?;
    let Some(kind) = v.get("type").and_then(Value::as_str).map(str::to_string) else {
        return Err(Invalid::new(
            "a message is a JSON object with a string `type` (edit, undo, redo, save, probe, outline, view)",
        ));
    };
    match kind.as_str() {
        "edit" => {
            let m: EditMessage = fields(v, "edit")?;
            if m.edits.is_empty() {
                return Err(Invalid::new("an `edit` message needs at least one edit"));
            }
            if m.edits.len() > MAX_EDITS {
                return Err(Invalid::new(format!(
                    "{} edits in one message, more than {MAX_EDITS}",
                    m.edits.len()
                )));
            }
            if let Some(g) = &m.group {
                check_len(g, "the group")?;
            }
            let edits = m.edits.into_iter().map(edit).collect::<Result<_, _>>()?;
            Ok(ClientMessage::Edit {
                edits,
                group: m.group,
            })
        }
        "undo" | "redo" | "save" => {
            let _: Bare = fields(v, &kind)?;
            Ok(match kind.as_str() {
                "undo" => ClientMessage::Undo,
                "redo" => ClientMessage::Redo,
                _ => ClientMessage::Save,
            })
        }
        "probe" => {
            let m: ProbeMessage = fields(v, "probe")?;
            match (m.x, m.y) {
                (Some(x), Some(y)) => Ok(ClientMessage::Probe(Some((x, y)))),
                (None, None) => Ok(ClientMessage::Probe(None)),
                _ => Err(Invalid::new(
                    "a `probe` message gives both `x` and `y`, or neither",
                )),
            }
        }
        "outline" => {
            let m: OutlineMessage = fields(v, "outline")?;
            if let Some(l) = &m.light {
                check_len(l, "the light's name")?;
            }
            Ok(ClientMessage::Outline(m.light))
        }
        "view" => {
            let m: ViewMessage = fields(v, "view")?;
            let view = View {
                layer: m.layer,
                solo: m.solo,
                exposure: m.exposure,
            };
            if view.solo.len() > MAX_SOLO {
                return Err(Invalid::new(format!(
                    "more than {MAX_SOLO} lights in `solo`"
                )));
            }
            if !view.exposure.is_finite() || view.exposure.abs() > 16.0 {
                return Err(Invalid::new("`exposure` is in stops, within [-16, 16]"));
            }
            Ok(ClientMessage::View(view))
        }
        other => Err(Invalid::new(format!(
            "unknown message type `{}` (edit, undo, redo, save, probe, outline, view)",
            shorten(other)
        ))),
    }
}

/// A TOML value's source text as JSON (strings, numbers, booleans, arrays
/// and tables; dates as strings); `None` when the text is not a value.
#[must_use]
pub fn toml_to_json(text: &str) -> Option<Value> {
    let v: toml_edit::Value = text.parse().ok()?;
    Some(value_json(&v))
}

fn value_json(v: &toml_edit::Value) -> Value {
    use toml_edit::Value as T;
    match v {
        T::String(s) => json!(s.value()),
        T::Integer(i) => json!(*i.value()),
        T::Float(f) => {
            let x = *f.value();
            if x.is_finite() {
                json!(x)
            } else {
                json!(x.to_string())
            }
        }
        T::Boolean(b) => json!(*b.value()),
        T::Datetime(d) => json!(d.value().to_string()),
        T::Array(a) => Value::Array(a.iter().map(value_json).collect()),
        T::InlineTable(t) => Value::Object(
            t.iter()
                .map(|(k, v)| (k.to_string(), value_json(v)))
                .collect(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        parse(text).unwrap_err().message
    }

    #[test]
    fn reads_every_kind() {
        let m = parse(r#"{"type":"edit","edits":[{"table":"light","name":"key","key":"width_edge","value":"0.3"}],"group":"g1"}"#).unwrap();
        assert_eq!(
            m,
            ClientMessage::Edit {
                edits: vec![Edit {
                    table: "light".into(),
                    name: Some("key".into()),
                    key: "width_edge".into(),
                    value: Some("0.3".into()),
                }],
                group: Some("g1".into()),
            }
        );
        assert_eq!(parse(r#"{"type":"undo"}"#).unwrap(), ClientMessage::Undo);
        assert_eq!(parse(r#"{"type":"redo"}"#).unwrap(), ClientMessage::Redo);
        assert_eq!(parse(r#"{"type":"save"}"#).unwrap(), ClientMessage::Save);
        assert_eq!(
            parse(r#"{"type":"probe","x":3,"y":4}"#).unwrap(),
            ClientMessage::Probe(Some((3, 4)))
        );
        assert_eq!(
            parse(r#"{"type":"probe"}"#).unwrap(),
            ClientMessage::Probe(None)
        );
        assert_eq!(
            parse(r#"{"type":"outline","light":null}"#).unwrap(),
            ClientMessage::Outline(None)
        );
        assert_eq!(
            parse(r#"{"type":"view","layer":"key","solo":["a"],"exposure":1.5}"#).unwrap(),
            ClientMessage::View(View {
                layer: Some("key".into()),
                solo: vec!["a".into()],
                exposure: 1.5
            })
        );
        let m = parse(r#"{"type":"edit","edits":[{"table":"camera","key":"fov","value":null}]}"#)
            .unwrap();
        assert!(matches!(m, ClientMessage::Edit { ref edits, .. } if edits[0].value.is_none()));
    }

    #[test]
    fn refuses_hostile_messages() {
        assert!(err("").starts_with("not JSON"));
        assert!(err("{").starts_with("not JSON"));
        assert!(err("[1,2]").contains("string `type`"));
        assert!(err(r#"{"type":7}"#).contains("string `type`"));
        assert!(err(r#"{"type":"launch"}"#).contains("unknown message type `launch`"));
        assert!(err(r#"{"type":"undo","x":1}"#).contains("unknown field"));
        assert!(err(r#"{"type":"edit","edits":[]}"#).contains("at least one"));
        assert!(err(r#"{"type":"edit"}"#).contains("missing field `edits`"));
        assert!(err(
            r#"{"type":"edit","edits":[{"table":"light","name":"k","key":"w","value":3}]}"#
        )
        .contains("invalid type"));
        assert!(err(
            r#"{"type":"edit","edits":[{"table":"render","name":"k","key":"w","value":"3"}]}"#
        )
        .contains("not a table"));
        assert!(err(
            r#"{"type":"edit","edits":[{"table":"light","name":"k","key":"../x","value":"3"}]}"#
        )
        .contains("not a key"));
        assert!(err(
            r#"{"type":"edit","edits":[{"table":"light","name":"k","key":"name","value":"\"x\""}]}"#
        )
        .contains("cannot be edited"));
        assert!(
            err(r#"{"type":"edit","edits":[{"table":"light","key":"width","value":"3"}]}"#)
                .contains("needs the table's `name`")
        );
        assert!(err(
            r#"{"type":"edit","edits":[{"table":"camera","name":"c","key":"fov","value":"3"}]}"#
        )
        .contains("single table"));
        // A value that would smuggle a table in is not a value.
        let e = parse(r#"{"type":"edit","edits":[{"table":"light","name":"k","key":"width","value":"1\n[[light]]\nname = \"x\""}]}"#).unwrap_err();
        assert!(e.message.contains("is not a TOML value"), "{}", e.message);
        assert_eq!(e.key.as_deref(), Some("width"));
        assert!(err(r#"{"type":"probe","x":1}"#).contains("both"));
        assert!(err(r#"{"type":"probe","x":-1,"y":0}"#).contains("invalid value"));
        assert!(err(r#"{"type":"view","exposure":1e9}"#).contains("stops"));
        let many = format!(
            r#"{{"type":"edit","edits":[{}]}}"#,
            vec![r#"{"table":"light","name":"k","key":"w","value":"1"}"#; MAX_EDITS + 1].join(",")
        );
        assert!(err(&many).contains("more than 256"));
        let long = format!(
            r#"{{"type":"undo","pad":"{}"}}"#,
            "x".repeat(MAX_MESSAGE_BYTES)
        );
        assert!(err(&long).contains("bytes long"));
        let deep = "[".repeat(100_000);
        assert!(err(&deep).starts_with("not JSON"));
    }

    #[test]
    fn toml_values_become_json() {
        assert_eq!(toml_to_json("0.25"), Some(json!(0.25)));
        assert_eq!(toml_to_json("[1, 0.5, 0]"), Some(json!([1, 0.5, 0])));
        assert_eq!(toml_to_json("\"key\""), Some(json!("key")));
        assert_eq!(toml_to_json("true"), Some(json!(true)));
        assert_eq!(
            toml_to_json("{ keys = [[1, 0]] }"),
            Some(json!({"keys": [[1, 0]]}))
        );
        assert_eq!(toml_to_json("nan"), Some(json!("NaN")));
        assert_eq!(toml_to_json("1 2"), None);
    }
}
