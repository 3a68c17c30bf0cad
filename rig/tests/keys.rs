//! The table of keys (`lightrig_rig::keys`) against what the reader does
//! and what `docs/rig-format.md` says: every key the doc lists is in the
//! table and no other, with the doc's default where it states one and the
//! light's keys in the doc's groups; every default, written in the file,
//! reads the same as the key left out; the light's defaults are the
//! `lightrig` crate's; every range and list of words is the reader's.

use lightrig::LightDesc;
use lightrig_rig::keys::{DefaultValue, Group, KeyInfo, KeyKind};
use lightrig_rig::{CameraDesc, Document, ErrorKind, FogDesc, MaterialDesc, RenderSettings};
use std::collections::{BTreeMap, BTreeSet, HashSet};

fn parse(text: &str) -> Document {
    lightrig_rig::parse_str(text, None).unwrap_or_else(|e| panic!("{text}\n{e}"))
}

/// The smallest valid table of kind `table` in which `key` applies (the
/// keys it needs: a ray-traced shadow's `soft_radius`, a noise's
/// `amplitude`, the frame keys' `from`, ...). `key` is not in it.
fn context(table: &str, key: &str) -> String {
    let mut text = match table {
        "render" | "camera" | "fog" => format!("[{table}]\n"),
        _ => format!("[[{table}]]\nname = \"n\"\n"),
    };
    let mut add = |line: &str| {
        let k = line.split(" = ").next().unwrap();
        if k != key {
            text.push_str(line);
            text.push('\n');
        }
    };
    match (table, key) {
        ("camera", "ortho_height") => add("projection = \"orthographic\""),
        ("fog", "g") => add("phase = \"henyey-greenstein\""),
        ("fog", "height_base") => add("height_rate = 1"),
        ("fog", "height_rate") => add("height_base = 0"),
        ("object", "radius") => add("primitive = \"sphere\""),
        ("object", "height") => add("primitive = \"cylinder\""),
        ("object", "major_radius" | "minor_radius") => add("primitive = \"torus\""),
        ("object", "mesh") => {}
        ("object", _) => add("primitive = \"box\""),
        ("blocker", _) => {
            for line in [
                "center = [0, 2, 0]",
                "normal = [0, 1, 0]",
                "width = 1",
                "height = 1",
            ] {
                add(line);
            }
        }
        ("shadow", "soft_radius") => add("method = \"raytraced\""),
        ("texture", k) => {
            let noise = [
                "amplitude",
                "frequency",
                "octaves",
                "seed",
                "mode",
                "file",
                "kind",
            ];
            if noise.contains(&k) && k != "file" && k != "kind" {
                add("kind = \"noise\"");
            } else {
                add("kind = \"cookie\"");
                add("file = \"a.png\"");
            }
        }
        _ => {}
    }
    let frame_keys = [
        "to",
        "up",
        "projection",
        "width",
        "height",
        "angle",
        "shear",
    ];
    if matches!(table, "shadow" | "texture") && frame_keys.contains(&key) {
        text.push_str("from = [0, 5, 0]\n");
    }
    if (table, key) == ("shadow", "width") || (table, key) == ("texture", "width") {
        text.push_str("height = 1\n");
    }
    if (table, key) == ("shadow", "height") || (table, key) == ("texture", "height") {
        text.push_str("width = 1\n");
    }
    text
}

/// Every default, written in the file as [`DefaultValue::to_toml`] says,
/// gives the same document as the key left out: the table's default is
/// the reader's.
#[test]
fn a_default_written_out_reads_as_the_key_left_out() {
    let mut checked = 0;
    for (table, _, rows) in lightrig_rig::table_kinds() {
        for k in rows {
            let Some(text) = k.default_toml() else {
                continue;
            };
            let absent = context(table, k.name);
            let written = format!("{absent}{} = {text}\n", k.name);
            assert_eq!(
                parse(&absent),
                parse(&written),
                "{table}.{}: the default {text} is not what the reader uses",
                k.name
            );
            checked += 1;
        }
    }
    assert!(checked >= 90, "{checked}");
}

/// The light's defaults are the `lightrig` crate's (`LightDesc::default()`,
/// the truth of the light model), and the other tables' are the document
/// crate's own `Default`s.
#[test]
fn defaults_are_the_structs_defaults() {
    let light = parse("[[light]]\nname = \"light\"\n").lights.remove(0);
    assert_eq!(light, LightDesc::default());
    let doc = parse("[render]\n[camera]\n[fog]\n");
    assert_eq!(doc.render, RenderSettings::default());
    assert_eq!(doc.camera, CameraDesc::default());
    assert_eq!(doc.fog, Some(FogDesc::default()));
}

#[test]
fn material_defaults_are_the_structs() {
    let m = parse("[[material]]\nname = \"m\"\n").materials.remove(0);
    assert_eq!(
        m,
        MaterialDesc {
            name: "m".into(),
            ..MaterialDesc::default()
        }
    );
}

/// A required key left out is a `MissingKey` error.
#[test]
fn a_required_key_left_out_is_missing() {
    let mut checked = 0;
    for (table, _, rows) in lightrig_rig::table_kinds() {
        for k in rows.iter().filter(|k| k.required) {
            let text = context(table, k.name);
            let text = if k.name == "name" {
                text.replace("name = \"n\"\n", "")
            } else {
                text
            };
            let e = lightrig_rig::parse_str(&text, None).unwrap_err();
            assert_eq!(e.kind(), ErrorKind::MissingKey, "{table}.{}: {e}", k.name);
            checked += 1;
        }
    }
    assert!(checked >= 10, "{checked}");
}

/// What the reader says of a number outside `kind`, derived from the row
/// alone: `>= 0`, `> 0`, `in [0, 1]`, `in (0, 90) degrees`.
fn describe(k: &KeyInfo) -> String {
    let KeyKind::Number {
        min,
        min_inclusive,
        max,
        max_inclusive,
    } = k.kind
    else {
        unreachable!()
    };
    let unit = if k.unit == "degrees" { " degrees" } else { "" };
    if max.is_infinite() {
        format!("{} {min}{unit}", if min_inclusive { ">=" } else { ">" })
    } else if min.is_infinite() {
        format!("{} {max}{unit}", if max_inclusive { "<=" } else { "<" })
    } else {
        format!(
            "in {}{min}, {max}{}{unit}",
            if min_inclusive { "[" } else { "(" },
            if max_inclusive { "]" } else { ")" }
        )
    }
}

/// Each bounded number key: its ends are accepted exactly when the row
/// includes them, and a value past an end is an `OutOfRange` error that
/// states the row's range.
#[test]
fn every_range_is_the_readers() {
    // Keys whose ends another check of the table rejects as well.
    let skip = [("texture", "far_depth"), ("light", "cutoff")];
    let mut checked = 0;
    for (table, _, rows) in lightrig_rig::table_kinds() {
        for k in rows {
            let KeyKind::Number {
                min,
                min_inclusive,
                max,
                max_inclusive,
            } = k.kind
            else {
                continue;
            };
            if skip.contains(&(table, k.name)) {
                continue;
            }
            let base = context(table, k.name);
            let read =
                |x: f64| lightrig_rig::parse_str(&format!("{base}{} = {x:?}\n", k.name), None);
            for (end, inclusive, past) in [(min, min_inclusive, -1.0), (max, max_inclusive, 1.0)] {
                if end.is_infinite() {
                    continue;
                }
                match read(end) {
                    Ok(_) => assert!(inclusive, "{table}.{} accepts {end}", k.name),
                    Err(e) => {
                        assert!(!inclusive, "{table}.{} rejects {end}: {e}", k.name);
                        assert_eq!(e.kind(), ErrorKind::OutOfRange, "{e}");
                    }
                }
                let e = read(end + past).expect_err(&format!("{table}.{} past {end}", k.name));
                assert_eq!(e.kind(), ErrorKind::OutOfRange, "{e}");
                assert_eq!(
                    e.message(),
                    format!("must be {}, got {}", describe(k), end + past),
                    "{table}.{}",
                    k.name
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 60, "{checked}");
}

/// Each word key accepts exactly its row's words: each one reads, and
/// another word is an error that lists them.
#[test]
fn every_word_list_is_the_readers() {
    let mut checked = 0;
    for (table, _, rows) in lightrig_rig::table_kinds() {
        for k in rows {
            let KeyKind::Word(words) = k.kind else {
                continue;
            };
            let base = context(table, k.name);
            for w in words {
                let mut text = format!("{base}{} = {w:?}\n", k.name);
                // The keys a word leaves without meaning.
                if (table, k.name, *w) == ("texture", "kind", "noise") {
                    text = text.replace("file = \"a.png\"\n", "");
                }
                if (table, k.name, *w) == ("camera", "projection", "orthographic") {
                    text.push_str("ortho_height = 2\n");
                }
                if (table, k.name, *w) == ("fog", "phase", "henyey-greenstein") {
                    text.push_str("g = 0.5\n");
                }
                if let Err(e) = lightrig_rig::parse_str(&text, None) {
                    panic!("{table}.{} = {w:?}: {e}", k.name);
                }
            }
            let e = lightrig_rig::parse_str(&format!("{base}{} = \"zzz\"\n", k.name), None)
                .unwrap_err();
            let list: Vec<String> = words.iter().map(|w| format!("{w:?}")).collect();
            assert_eq!(
                e.message(),
                format!("expected one of {}, got \"zzz\"", list.join(", ")),
                "{table}.{}",
                k.name
            );
            checked += 1;
        }
    }
    assert!(checked >= 15, "{checked}");
}

/// Every key of the table is accepted by the reader's unknown-key check,
/// and a near miss suggests the right one.
#[test]
fn every_key_is_known_and_suggested() {
    for (table, _, rows) in lightrig_rig::table_kinds() {
        for k in rows.iter().filter(|k| k.name.len() >= 5) {
            // Swap two letters in the middle: a typo.
            let mut chars: Vec<char> = k.name.chars().collect();
            let i = chars.len() / 2;
            chars.swap(i - 1, i);
            let typo: String = chars.iter().collect();
            if rows.iter().any(|r| r.name == typo) {
                continue;
            }
            let text = format!("{}{typo} = 1\n", context(table, k.name));
            let e = lightrig_rig::parse_str(&text, None).unwrap_err();
            assert_eq!(e.kind(), ErrorKind::UnknownKey, "{e}");
            assert!(
                e.help().is_some_and(|h| h.starts_with("did you mean `")),
                "{table}.{typo}: {e}"
            );
        }
    }
}

// ---- docs/rig-format.md ----

/// One row of a key table of the doc.
#[derive(Debug)]
struct DocRow {
    names: Vec<String>,
    /// The default cell, when it is a plain TOML value.
    default: Option<toml::Value>,
    /// The unit / range cell.
    range: String,
    /// The `###` heading above it.
    heading: String,
}

/// The key tables of `docs/rig-format.md` by table kind (`"light"`, ...;
/// `"frame"` for the Frames section), and which kinds list "frame keys".
fn doc_tables() -> (BTreeMap<String, Vec<DocRow>>, BTreeSet<String>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/rig-format.md");
    let text = std::fs::read_to_string(path).unwrap();
    let mut tables: BTreeMap<String, Vec<DocRow>> = BTreeMap::new();
    let mut with_frames = BTreeSet::new();
    let mut section: Option<String> = None;
    let mut heading = String::new();
    let mut columns: Vec<String> = Vec::new();
    for line in text.lines() {
        if let Some(h) = line.strip_prefix("## ") {
            let h = h.trim_matches('`').trim_matches(['[', ']']);
            section = match h {
                "Frames" => Some("frame".to_owned()),
                _ if lightrig_rig::table_keys(h).is_some() => Some(h.to_owned()),
                _ => None,
            };
            heading.clear();
            columns.clear();
            continue;
        }
        if let Some(h) = line.strip_prefix("### ") {
            heading = h.to_owned();
            columns.clear();
            continue;
        }
        let Some(table) = &section else { continue };
        if !line.starts_with('|') {
            columns.clear();
            continue;
        }
        let cells = split_row(line);
        if columns.is_empty() {
            columns = cells.iter().map(|c| c.trim().to_owned()).collect();
            continue;
        }
        if cells.iter().all(|c| c.trim().chars().all(|ch| ch == '-')) {
            continue;
        }
        // A column by its name, or by its first word (`keys (all > 0)`).
        let cell = |name: &str| {
            columns
                .iter()
                .position(|c| c == name || c.split(' ').next() == Some(name) && name == "keys")
                .map(|i| cells[i].trim().to_owned())
        };
        // The primitive sizes of [[object]]: names in a `keys` column.
        let (key_cell, default) = match (cell("key"), cell("keys")) {
            (Some(k), _) => (k, cell("default").and_then(|d| plain_value(&d))),
            (None, Some(k)) => (k, None),
            (None, None) => continue,
        };
        if key_cell == "frame keys" {
            with_frames.insert(table.clone());
            continue;
        }
        let names = backticked(&key_cell);
        assert!(!names.is_empty(), "no key in {line}");
        tables.entry(table.clone()).or_default().push(DocRow {
            names,
            default,
            range: cell("unit / range").unwrap_or_default(),
            heading: heading.clone(),
        });
    }
    (tables, with_frames)
}

/// The cells of a markdown table row (`\|` is a `|` inside a cell).
fn split_row(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|').trim_end_matches('|');
    let mut cells = vec![String::new()];
    let mut chars = inner.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                cells.last_mut().unwrap().push('|');
                chars.next();
            }
            '|' => cells.push(String::new()),
            c => cells.last_mut().unwrap().push(c),
        }
    }
    cells
}

/// The identifiers in backticks: `` `left_edge`, `right_edge` ``.
fn backticked(cell: &str) -> Vec<String> {
    cell.split('`')
        .skip(1)
        .step_by(2)
        .filter(|s| !s.is_empty() && s.chars().all(|c| c.is_ascii_lowercase() || c == '_'))
        .map(str::to_owned)
        .collect()
}

/// A default cell that is one TOML value, possibly in backticks and
/// followed by a remark in parentheses (`0 (a rectangle)`); `None` for
/// a default the doc describes in words (`from + [0, −1, 0]`, `none`,
/// `2 × intensity`).
fn plain_value(cell: &str) -> Option<toml::Value> {
    let mut s = cell.trim();
    if s.ends_with(')') {
        if let Some(i) = s.rfind(" (") {
            s = s[..i].trim();
        }
    }
    if s.len() >= 2 && s.starts_with('`') && s.ends_with('`') && s.matches('`').count() == 2 {
        s = &s[1..s.len() - 1];
    }
    let s = s.replace('−', "-");
    let table: toml::Table = format!("x = {s}").parse().ok()?;
    table.get("x").cloned()
}

/// Whether the doc's value `v` is the default `d`.
fn same_default(v: &toml::Value, d: &DefaultValue) -> bool {
    let number = |v: &toml::Value| match v {
        toml::Value::Integer(i) => Some(*i as f64),
        toml::Value::Float(x) => Some(*x),
        _ => None,
    };
    let numbers = |v: &toml::Value| -> Option<Vec<f32>> {
        v.as_array()?
            .iter()
            .map(|x| number(x).map(|x| x as f32))
            .collect()
    };
    match d {
        DefaultValue::Number(x) => number(v) == Some(*x),
        DefaultValue::Integer(i) => v.as_integer() == Some(*i),
        DefaultValue::Bool(b) => v.as_bool() == Some(*b),
        DefaultValue::Color(c) | DefaultValue::Vec3(c) => numbers(v).as_deref() == Some(&c[..]),
        DefaultValue::Vec2(c) => numbers(v).as_deref() == Some(&c[..]),
        DefaultValue::Word(w) | DefaultValue::Text(w) => v.as_str() == Some(*w),
        DefaultValue::Names(n) => v.as_array().is_some_and(|a| {
            a.iter().map(|x| x.as_str()).collect::<Vec<_>>()
                == n.iter().map(|s| Some(*s)).collect::<Vec<_>>()
        }),
    }
}

#[test]
fn the_doc_lists_exactly_the_tables_keys() {
    let (doc, with_frames) = doc_tables();
    let frame = &doc["frame"];
    for (table, _, rows) in lightrig_rig::table_kinds() {
        let mut doc_rows: Vec<&DocRow> = doc
            .get(table)
            .unwrap_or_else(|| panic!("docs/rig-format.md has no table of [{table}] keys"))
            .iter()
            .collect();
        if with_frames.contains(table) {
            doc_rows.extend(frame.iter());
        }
        let in_doc: BTreeSet<&str> = doc_rows
            .iter()
            .flat_map(|r| r.names.iter().map(String::as_str))
            .collect();
        let in_table: BTreeSet<&str> = rows.iter().map(|k| k.name).collect();
        assert_eq!(
            in_doc, in_table,
            "[{table}]: the doc's keys and the table's"
        );
        for k in rows {
            let mine: Vec<&&DocRow> = doc_rows
                .iter()
                .filter(|r| r.names.iter().any(|n| n == k.name))
                .collect();
            let stated: Vec<&toml::Value> =
                mine.iter().filter_map(|r| r.default.as_ref()).collect();
            match &k.default {
                Some(d) => {
                    assert!(
                        !stated.is_empty(),
                        "{table}.{}: the doc states no default, the table {d:?}",
                        k.name
                    );
                    for v in &stated {
                        assert!(
                            same_default(v, d),
                            "{table}.{}: the doc says {v}, the table {d:?}",
                            k.name
                        );
                    }
                    assert_eq!(
                        stated.len(),
                        mine.len(),
                        "{table}.{}: a row states no default",
                        k.name
                    );
                }
                None => {
                    // A default the doc states in every row alike must be
                    // in the table; rows that differ (a shadow's `bias`)
                    // are a default that depends on another key.
                    let alike =
                        stated.len() == mine.len() && stated.windows(2).all(|w| w[0] == w[1]);
                    assert!(
                        !alike,
                        "{table}.{}: the doc says {:?}, the table has no default",
                        k.name, stated
                    );
                }
            }
            if k.required {
                assert!(
                    mine.iter().all(|r| r.range.contains("**required**")),
                    "{table}.{}: required, and the doc does not say so",
                    k.name
                );
            }
        }
    }
}

/// The light's keys are in the groups of the doc's headings (the paper's
/// sections).
#[test]
fn the_lights_groups_are_the_docs_headings() {
    let (doc, _) = doc_tables();
    let groups = |heading: &str| -> Vec<Group> {
        let h = heading.to_lowercase();
        let table: [(&str, &[Group]); 9] = [
            (
                "identity and selection",
                &[Group::Identity, Group::Selection],
            ),
            ("placement", &[Group::Placement]),
            ("shape", &[Group::Shape]),
            ("cuton and cutoff", &[Group::Cut]),
            ("dropoff", &[Group::Dropoff]),
            ("direction", &[Group::Direction]),
            ("properties", &[Group::Properties]),
            (
                "shadowing and textures",
                &[Group::Blockers, Group::Shadows, Group::Textures],
            ),
            ("fog and surfaces", &[Group::Fog]),
        ];
        table
            .iter()
            .find(|(prefix, _)| h.starts_with(prefix))
            .map(|(_, g)| g.to_vec())
            .unwrap_or_else(|| panic!("a heading of [[light]] keys: {heading}"))
    };
    let light = lightrig_rig::table_keys("light").unwrap();
    let mut seen = HashSet::new();
    for row in &doc["light"] {
        for name in &row.names {
            let k = light.iter().find(|k| k.name == name).unwrap();
            assert!(
                groups(&row.heading).contains(&k.group),
                "{name} is in {:?}, the doc has it under {:?}",
                k.group,
                row.heading
            );
            seen.insert(k.group);
        }
    }
    // Every group of the light is used; the section of 2.1 names its keys.
    assert_eq!(seen.len(), 12, "{seen:?}");
    assert!(matches!(
        lightrig_rig::key_info("light", "enabled").unwrap().group,
        Group::Selection
    ));
    assert!(matches!(
        lightrig_rig::key_info("light", "blockers").unwrap().group,
        Group::Blockers
    ));
}
